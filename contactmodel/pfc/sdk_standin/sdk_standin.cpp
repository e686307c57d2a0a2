// STAND-IN, not Itasca's code: the out-of-line part of the SDK classes the adapter imports
// (Itasca's base, shared and contactmodel libraries, which a PFC contact-model DLL links
// against): ::Exception, CAxes3D, ArchiveBuffer/ArchiveStream, ContactModel,
// ContactModelMechanical. Written for hertzmorph from the published signatures (PFC 7, 3D),
// so that the adapter and its contract test run without a PFC licence. Built as the shared
// library libpfc_sdk_standin; never part of a PFC DLL.
#include "contactmodel/src/contactmodel.h"
#include "contactmodel/src/contactmodelmechanical.h"

#include <QtCore/QDataStream>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <new>

#include "version.txt"

// ---- ::Exception --------------------------------------------------------------------------
Exception::Exception(const QString& s_, const QVariant& v1, const QVariant& v2, const QVariant& v3,
                     const QVariant& v4, const QVariant& v5, const QVariant& v6) {
  QString message = s_;
  const QVariant* args[] = {&v1, &v2, &v3, &v4, &v5, &v6};
  for (int i = 0; i < 6; ++i)
    if (args[i]->isValid()) message.replace(QString("%") + QString::number(i + 1), args[i]->toString());
  setMessage(message);
}

void Exception::setMessage(const QString& s) {
  const QByteArray utf8 = s.toUtf8();
  const int n = std::min<int>(utf8.size(), maxExceptionMessageLength_ - 1);
  std::memcpy(message_, utf8.constData(), static_cast<std::size_t>(n));
  message_[n] = '\0';
}

// ---- CAxes3D --------------------------------------------------------------------------------
DVect3 CAxes3D::toLocal(const DVect3& v) const { return DVect3(d1_ | v, d2_ | v, e3() | v); }
DVect3 CAxes3D::toGlobal(const DVect3& v) const { return d1_ * v.x() + d2_ * v.y() + e3() * v.z(); }

// ---- ArchiveBuffer / ArchiveStream ----------------------------------------------------------
ArchiveBufferResources::ArchiveBufferResources(size_t s) : bfptr_(nullptr), size_(0), inisize_(s) { reallocbuf(s); }
ArchiveBufferResources::~ArchiveBufferResources() { std::free(bfptr_); }
void ArchiveBufferResources::reset(size_t s) {
  inisize_ = s;
  reallocbuf(s);
}
char* ArchiveBufferResources::reallocbuf(size_t s) {
  char* p = static_cast<char*>(std::realloc(bfptr_, std::max<size_t>(s, 1)));
  if (p == nullptr) throw std::bad_alloc();
  bfptr_ = p;
  size_ = s;
  return bfptr_;
}

ArchiveBuffer::ArchiveBuffer(size_t s) : ArchiveBufferResources(s) {
  setpp(bfptr_, bfptr_, bfptr_ + size_);
  setg(bfptr_, bfptr_, bfptr_);
}
size_t ArchiveBuffer::shrinkToFit() { return static_cast<size_t>(pptr() - pbase()); }
void ArchiveBuffer::reset(size_t s) {
  ArchiveBufferResources::reset(s);
  setpp(bfptr_, bfptr_, bfptr_ + size_);
  setg(bfptr_, bfptr_, bfptr_);
}
streamsize ArchiveBuffer::writeToStream(QDataStream& ds, streamsize n) {
  n = std::min<streamsize>(n, pptr() - pbase());
  return ds.writeRawData(pbase(), static_cast<int>(n));
}
streamsize ArchiveBuffer::readFromStream(QDataStream& ds, streamsize n) {
  ArchiveBufferResources::reallocbuf(static_cast<size_t>(n));
  const int got = ds.readRawData(bfptr_, static_cast<int>(n));
  setpp(bfptr_, bfptr_, bfptr_);
  setg(bfptr_, bfptr_, bfptr_ + std::max(got, 0));
  return got;
}
ArchiveBuffer* ArchiveBuffer::setbuf(char*, streamsize) { return this; }
char* ArchiveBuffer::reallocbuf() {
  const std::ptrdiff_t used = pptr() - pbase();
  ArchiveBufferResources::reallocbuf(std::max<size_t>(2 * size_, 64));
  setpp(bfptr_, bfptr_ + used, bfptr_ + size_);
  return bfptr_;
}
void ArchiveBuffer::setpp(char_type* first, char_type* next, char_type* last) {
  setp(first, last);
  pbump(static_cast<int>(next - first));
}
ArchiveBuffer::int_type ArchiveBuffer::underflow() { return traits_type::eof(); }
ArchiveBuffer::int_type ArchiveBuffer::overflow(int_type ch) {
  if (traits_type::eq_int_type(ch, traits_type::eof())) return traits_type::not_eof(ch);
  reallocbuf();
  *pptr() = traits_type::to_char_type(ch);
  pbump(1);
  return ch;
}

ArchiveStream::ArchiveStream(size_t s, ArchiveState state)
    : ArchiveBuffer(s), iostream(static_cast<streambuf*>(this)), state_(state), restoreVersion_(0), count_(0) {}
void ArchiveStream::reset(size_t s, ArchiveState state) {
  ArchiveBuffer::reset(s);
  clear();
  state_ = state;
  count_ = 0;
}

// ---- ContactModel, ContactModelMechanical ---------------------------------------------------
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

// Five event slots, none registered.
ContactModel::ContactModel() { cmEvents_.resize(5, -1); }
ContactModel::~ContactModel() = default;

void ContactModel::setEventVal(int i, int j) {
  if (i < 0) return;
  if (static_cast<uint64>(i) >= cmEvents_.size()) cmEvents_.resize(static_cast<uint64>(i) + 1, -1);
  cmEvents_[static_cast<uint64>(i)] = j;
}

void ContactModel::setFromParent(const ContactModel* cm) { cmEvents_ = cm->cmEvents_; }

int ContactModel::isProperty(const QString& c, Qt::CaseSensitivity cs) const {
  return position_in(getProperties(), c, cs);
}

int ContactModel::isMethod(const QString& c, Qt::CaseSensitivity cs) const { return position_in(getMethods(), c, cs); }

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
