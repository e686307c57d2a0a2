// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 3D plug-in SDK header "contactmodel/interface/icontactmodel.h". It declares only what the
// hertzmorph adapter and its contract test use, so that the adapter compiles and runs here
// without a PFC licence. In Itasca's plug-in project the SDK's real header at this same include
// path is used instead and this file is not compiled. See docs/pfc.md.
#pragma once

#include "module/interface/dim.h"

namespace itascaxd {
class IContact;

// What PFC sees of any contact model. Properties, energies and methods are addressed by their
// 1-based position in the comma-separated lists getProperties() / getEnergies() return.
class IContactModel {
 public:
  virtual IContactModel* getContactModel() = 0;
  virtual const IContactModel* getContactModel() const = 0;
  virtual QString getName() const = 0;
  virtual QString getPluginName() const = 0;
  virtual void setIndex(int i) = 0;
  virtual int getIndex() const = 0;
  virtual QString getProperties() const = 0;
  virtual QVariant getProperty(uint i, const IContact* con = nullptr) const = 0;
  virtual bool setProperty(uint i, const QVariant& v, IContact* con = nullptr) = 0;
  virtual bool getPropertyGlobal(uint i) const = 0;
  virtual bool getPropertyReadOnly(uint i) const = 0;
  virtual int isProperty(const QString& c, Qt::CaseSensitivity cs = Qt::CaseInsensitive) const = 0;
  virtual bool supportsInheritance(uint i) const = 0;
  virtual bool getInheritance(uint i) const = 0;
  virtual void setInheritance(uint i, bool b) = 0;
  virtual QString getEnergies() const = 0;
  virtual int isEnergy(const QString& c, Qt::CaseSensitivity cs = Qt::CaseInsensitive) const = 0;
  virtual double getEnergy(uint i) const = 0;
  virtual bool getEnergyAccumulate(uint i) const = 0;
  virtual void setEnergy(uint i, const double& d) = 0;
  virtual void activateEnergy() = 0;
  virtual bool getEnergyActivated() const = 0;
  virtual uint getMinorVersion() const = 0;
  virtual void setNonForcePropsFrom(IContactModel* old) = 0;
  virtual void destroy() = 0;

 protected:
  virtual ~IContactModel() = default;
};
}  // namespace itascaxd
