// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 3D plug-in SDK header "contactmodel/src/contactmodel.h". It declares only what the
// hertzmorph adapter and its contract test use, so that the adapter compiles and runs here
// without a PFC licence. In Itasca's plug-in project the SDK's real header at this same include
// path is used instead and this file is not compiled. See docs/pfc.md.
#pragma once

#include <cstddef>
#include <utility>

#include "contactmodel/interface/icontactmodel.h"
#include "contactmodel_global.h"
#include "shared/src/archivestream.h"

#if DIM == 2
#define cmodelsxd cmodels2d
#else
#define cmodelsxd cmodels3d
#endif

// Allocate a contact model through the host's allocator (ContactModel::operator new with a
// name, file and line): how a model's clone() must allocate.
#define NEWC(x) new (#x, __FILE__, __LINE__) x

namespace cmodelsxd {
using namespace itasca;
using namespace itascaxd;

static const quint32 ACTIVE_IS = 0x000001;
static const quint32 ACTIVATED = 0x000002;
static const quint32 ACTIVE_COULDBE = 0x000004;

// What the code hands the model each call (base of ContactModelMechanicalState).
class ContactModelState {
 public:
  ContactModelState() : activeState_(0), trackEnergy_(false) {}
  virtual ~ContactModelState() = default;
  bool setActivated(bool b = true) {
    if (b) activeState_ |= ACTIVATED;
    else activeState_ &= ~ACTIVATED;
    return activated();
  }
  bool isActive() const { return activeState_ & ACTIVE_IS; }
  // True on the first call after the contact became active.
  bool activated() const { return activeState_ & ACTIVATED; }
  quint32 activeState_;
  bool trackEnergy_;  // energy tracking is on (`model energy mechanical on`)
};

class CONTACTMODEL_EXPORT ContactModel : public IContactModel {
 public:
  ContactModel();
  ~ContactModel() override;

  virtual ContactModel* clone() const = 0;
  virtual bool isOKToDelete() const { return true; }
  virtual void archive(ArchiveStream&) {}
  // Copy the properties of cm (same model type); derived classes call this first.
  virtual void copy(const ContactModel* cm);

  IContactModel* getContactModel() override { return this; }
  const IContactModel* getContactModel() const override { return this; }
  QString getPluginName() const override { return getName(); }
  bool getPropertyGlobal(uint) const override { return true; }
  int isProperty(const QString& c, Qt::CaseSensitivity cs = Qt::CaseInsensitive) const override;
  bool getPropertyReadOnly(uint) const override { return false; }
  bool supportsInheritance(uint) const override { return false; }
  bool getInheritance(uint) const override { return false; }
  void setInheritance(uint, bool) override {}
  QString getEnergies() const override { return QString(); }
  int isEnergy(const QString& c, Qt::CaseSensitivity cs = Qt::CaseInsensitive) const override;
  double getEnergy(uint) const override { return 0.0; }
  bool getEnergyAccumulate(uint) const override { return false; }
  void setEnergy(uint, const double&) override {}
  void activateEnergy() override {}
  bool getEnergyActivated() const override { return false; }
  void setNonForcePropsFrom(IContactModel*) override {}
  void destroy() override { delete this; }

  // 1-based index of a property name (case-insensitive by default), 0 if there is none.
  uint getPropertyIndex(const QString& name, Qt::CaseSensitivity cs = Qt::CaseInsensitive) const;
  QString getPropertyName(uint index) const;
  static UInt getMajorVersion();

  // Models are allocated and freed by the host's functions (so that PFC can free a model a
  // plugin made, and the other way round).
  static void* operator new(std::size_t size);
  static void* operator new(std::size_t size, const char* name, const char* file, unsigned line);
  static void operator delete(void* v);
  static void operator delete(void* v, const char* name, const char* file, unsigned line);
  using NewFunction = void* (*)(std::size_t, const char*, const char*, unsigned);
  using DeleteFunction = void (*)(void*, const char*, const char*, unsigned);
  using AllocFunctions = std::pair<NewFunction, DeleteFunction>;
  static AllocFunctions setAllocFunctions(AllocFunctions afunc);
  static AllocFunctions getDefaultAllocFunctions();
  static AllocFunctions getAllocFunctions() { return AllocFunctions(newFunc_, deleteFunc_); }

 protected:
  static NewFunction newFunc_;
  static DeleteFunction deleteFunc_;
};
}  // namespace cmodelsxd
