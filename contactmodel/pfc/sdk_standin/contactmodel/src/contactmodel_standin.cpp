// STAND-IN, not Itasca's code: the out-of-line part of the SDK's contact-model base classes
// (Itasca's contactmodel library, which a PFC contact-model DLL links against), written for
// hertzmorph from the published signatures of contactmodel/src/contactmodel.h and
// contactmodelmechanical.h (PFC 7, 3D), so that the adapter and its contract test run without
// a PFC licence. Built as the shared library libpfc_sdk_standin; never part of a PFC DLL.
#include "contactmodel/src/contactmodel.h"
#include "contactmodel/src/contactmodelmechanical.h"

#include <new>

#include "version.txt"

namespace cmodelsxd {
namespace {

void* default_new(std::size_t size, const char*, const char*, unsigned) { return ::operator new(size); }
void default_delete(void* v, const char*, const char*, unsigned) { ::operator delete(v); }

// The 1-based position of name in a comma-separated list, 0 if absent.
int position_in(const QString& list, const QString& name, Qt::CaseSensitivity cs) {
  const QStringList names = list.simplified().remove(' ').split(',', Qt::SkipEmptyParts);
  for (int i = 0; i < names.size(); ++i)
    if (names[i].compare(name, cs) == 0) return i + 1;
  return 0;
}

}  // namespace

ContactModel::NewFunction ContactModel::newFunc_ = default_new;
ContactModel::DeleteFunction ContactModel::deleteFunc_ = default_delete;

ContactModel::ContactModel() = default;
ContactModel::~ContactModel() = default;

void ContactModel::copy(const ContactModel*) {}

int ContactModel::isProperty(const QString& c, Qt::CaseSensitivity cs) const {
  return position_in(getProperties(), c, cs);
}

int ContactModel::isEnergy(const QString& c, Qt::CaseSensitivity cs) const {
  return position_in(getEnergies(), c, cs);
}

uint ContactModel::getPropertyIndex(const QString& name, Qt::CaseSensitivity cs) const {
  return static_cast<uint>(position_in(getProperties(), name, cs));
}

QString ContactModel::getPropertyName(uint index) const {
  const QStringList names = getProperties().simplified().remove(' ').split(',', Qt::SkipEmptyParts);
  if (index < 1 || index > static_cast<uint>(names.size())) return QString();
  return names[static_cast<int>(index) - 1];
}

UInt ContactModel::getMajorVersion() { return MAJOR_VERSION; }

void* ContactModel::operator new(std::size_t size) { return newFunc_(size, "ContactModel", __FILE__, __LINE__); }
void* ContactModel::operator new(std::size_t size, const char* name, const char* file, unsigned line) {
  return newFunc_(size, name, file, line);
}
void ContactModel::operator delete(void* v) { deleteFunc_(v, "ContactModel", __FILE__, __LINE__); }
void ContactModel::operator delete(void* v, const char* name, const char* file, unsigned line) {
  deleteFunc_(v, name, file, line);
}

ContactModel::AllocFunctions ContactModel::setAllocFunctions(AllocFunctions afunc) {
  const AllocFunctions old(newFunc_, deleteFunc_);
  newFunc_ = afunc.first;
  deleteFunc_ = afunc.second;
  return old;
}

ContactModel::AllocFunctions ContactModel::getDefaultAllocFunctions() {
  return AllocFunctions(default_new, default_delete);
}

ContactModelMechanical::ContactModelMechanical() = default;
ContactModelMechanical::~ContactModelMechanical() = default;

}  // namespace cmodelsxd
