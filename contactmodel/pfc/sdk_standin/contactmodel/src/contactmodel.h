// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 plug-in SDK header "contactmodel/src/contactmodel.h". It declares what the hertzmorph adapter
// and its contract test reach, with the SDK's signatures and the SDK's behaviour where that can
// bite (see docs/pfc.md, "The stand-in SDK"). In Itasca's plug-in project the SDK's real header
// at this same include path is used instead and this file is not compiled.
#pragma once

#include <cstddef>
#include <utility>

#include "contactmodel/interface/icontactmodel.h"
#include "contactmodel_global.h"

#include "base/src/farray.h"
#include "shared/src/archivestream.h"

#if DIM == 2
#define cmodelsxd cmodels2d
#else
#define cmodelsxd cmodels3d
#endif

namespace itasca {
class IProgram;
}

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
  virtual ~ContactModelState() {}
  // The running program (through which a model finds e.g. the FISH callback list).
  virtual const IProgram* getProgram() const = 0;
  bool setActive(bool b = true) {
    if (b) activeState_ |= ACTIVE_IS;
    else activeState_ &= ~ACTIVE_IS;
    return isActive();
  }
  bool setCouldBeActive(bool b = true) {
    if (b) activeState_ |= ACTIVE_COULDBE;
    else activeState_ &= ~ACTIVE_COULDBE;
    return couldBeActive();
  }
  bool setActivated(bool b = true) {
    if (b) activeState_ |= ACTIVATED;
    else activeState_ &= ~ACTIVATED;
    return activated();
  }
  bool isActive() const { return activeState_ & ACTIVE_IS; }
  bool isInactive() const { return !isActive(); }
  // True on the first call after the contact became active.
  bool activated() const { return activeState_ & ACTIVATED; }
  bool couldBeActive() const { return activeState_ & ACTIVE_COULDBE; }
  quint32 activeState_;
  bool trackEnergy_;  // energy tracking is on (`model energy mechanical on`)
};

class CONTACTMODEL_EXPORT ContactModel : public IContactModel {
 public:
  ContactModel();
  virtual ~ContactModel();

  virtual ContactModel* clone() const = 0;
  virtual bool isOKToDelete() const { return true; }
  virtual void archive(ArchiveStream&) {}
  // Copy cm's properties (same model type); derived classes call this first. As in the SDK it
  // is inline and copies the FISH callback event slots.
  virtual void copy(const ContactModel* cm) { cmEvents_ = cm->cmEvents_; }

  virtual IContactModel* getContactModel() { return this; }
  virtual const IContactModel* getContactModel() const { return this; }
  virtual QString getName() const = 0;
  virtual QString getPluginName() const { return getName(); }
  virtual QString getProperties() const = 0;
  virtual QVariant getProperty(uint i, const IContact* con = 0) const = 0;
  virtual bool getPropertyGlobal(uint) const { return true; }
  virtual int isProperty(const QString& c, Qt::CaseSensitivity cs = Qt::CaseInsensitive) const;
  virtual bool setProperty(uint i, const QVariant& v, IContact* con = 0) = 0;
  virtual bool getPropertyReadOnly(uint) const { return false; }
  virtual bool supportsInheritance(uint) const { return false; }
  virtual bool getInheritance(uint) const { return false; }
  virtual void setInheritance(uint, bool) {}

  virtual QString getMethods() const { return QString(); }
  virtual int isMethod(const QString& c, Qt::CaseSensitivity cs = Qt::CaseInsensitive) const;
  virtual QString getMethodArguments(uint) const { return QString(); }
  virtual bool setMethod(uint, const QVector<QVariant>&, IContact* = 0) { return false; }

  virtual QString getEnergies() const { return QString(); }
  virtual int isEnergy(const QString& c, Qt::CaseSensitivity cs = Qt::CaseInsensitive) const;
  virtual double getEnergy(uint) const { return 0.0; }
  virtual bool getEnergyAccumulate(uint) const { return false; }
  virtual void setEnergy(uint, const double&) {}
  virtual void activateEnergy() {}
  virtual bool getEnergyActivated() const { return false; }

  virtual uint getMinorVersion() const = 0;
  virtual void destroy() { delete this; }

  virtual void getSphereList(const IContact* con, std::vector<DVect>* pos, std::vector<double>* rad,
                             std::vector<double>* val) = 0;
#ifdef THREED
  virtual void getDiskList(const IContact* con, std::vector<DVect>* pos, std::vector<DVect>* normal,
                           std::vector<double>* radius, std::vector<double>* val) = 0;
#endif
  virtual void getCylinderList(const IContact* con, std::vector<DVect>* bot, std::vector<DVect>* top,
                               std::vector<double>* radlow, std::vector<double>* radhi, std::vector<double>* val) = 0;

  // Comma-separated FISH callback event names; their order is the slot index i of setEventVal.
  virtual QString getFishCallEvents() const { return QString(); }
  // The host (its contact-model list) sets slot i to the callback list's index j of the event;
  // a slot never set holds -1 (no FISH function registered for that event).
  void setEventVal(int i, int j);
  void setFromParent(const ContactModel* cm);
  virtual void setNonForcePropsFrom(IContactModel*) {}

  uint getPropertyIndex(const QString& name, Qt::CaseSensitivity cs = Qt::CaseInsensitive) const;
  QString getPropertyName(uint index) const;
  static UInt getMajorVersion();

  // Models are allocated and freed by the host's functions (so that PFC can free a model a
  // plugin made, and the other way round).
  void* operator new(size_t size);
  void* operator new(size_t size, const char* name, const char* file, unsigned line);
  void operator delete(void* v);
  void operator delete(void* v, const char* name, const char* file, unsigned line);
  typedef void* (*NewFunction)(size_t, const char*, const char*, unsigned);
  typedef void (*DeleteFunction)(void*, const char*, const char*, unsigned);
  typedef std::pair<NewFunction, DeleteFunction> AllocFunctions;
  static AllocFunctions setAllocFunctions(AllocFunctions afunc);
  static AllocFunctions getDefaultAllocFunctions();
  static AllocFunctions getAllocFunctions() { return AllocFunctions(newFunc_, deleteFunc_); }

 protected:
  static NewFunction newFunc_;
  static DeleteFunction deleteFunc_;

  FArray<int, 5> cmEvents_;  // event slots: index into the host's FISH callback list, -1 none
};
}  // namespace cmodelsxd
