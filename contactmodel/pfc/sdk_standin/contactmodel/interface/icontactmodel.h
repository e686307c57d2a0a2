// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 plug-in SDK header "contactmodel/interface/icontactmodel.h". It declares what the hertzmorph adapter
// and its contract test reach, with the SDK's signatures and the SDK's behaviour where that can
// bite (see docs/pfc.md, "The stand-in SDK"). In Itasca's plug-in project the SDK's real header
// at this same include path is used instead and this file is not compiled.
#pragma once

#include <vector>

#include "module/interface/dim.h"
#include "base/src/baseqt.h"

namespace itascaxd {
class IContact;

// What PFC sees of any contact model. Properties, methods and energies are addressed by their
// 1-based position in the comma-separated lists getProperties(), getMethods(), getEnergies().
class IContactModel {
 public:
  virtual IContactModel* getContactModel() = 0;
  virtual const IContactModel* getContactModel() const = 0;
  virtual QString getName() const = 0;
  virtual int getIndex() const = 0;
  virtual void setIndex(int i) = 0;
  virtual double getActivityDistance() const = 0;
  virtual QString getProperties() const = 0;
  virtual int isProperty(const QString& c, Qt::CaseSensitivity cs = Qt::CaseInsensitive) const = 0;
  virtual QVariant getProperty(uint i, const IContact* con = 0) const = 0;
  virtual bool getPropertyGlobal(uint i) const = 0;
  virtual bool setProperty(uint i, const QVariant& v, IContact* con = 0) = 0;
  virtual bool getPropertyReadOnly(uint i) const = 0;
  virtual bool supportsInheritance(uint i) const = 0;
  virtual bool getInheritance(uint i) const = 0;
  virtual void setInheritance(uint i, bool b) = 0;

  virtual QString getMethods() const = 0;
  virtual int isMethod(const QString& c, Qt::CaseSensitivity cs = Qt::CaseInsensitive) const = 0;
  virtual QString getMethodArguments(uint i) const = 0;
  virtual bool setMethod(uint i, const QVector<QVariant>& vl, IContact* con = 0) = 0;

  virtual QString getEnergies() const = 0;
  virtual int isEnergy(const QString& c, Qt::CaseSensitivity cs = Qt::CaseInsensitive) const = 0;
  virtual double getEnergy(uint i) const = 0;
  virtual bool getEnergyAccumulate(uint i) const = 0;
  virtual void setEnergy(uint i, const double& d) = 0;
  virtual void activateEnergy() = 0;

  virtual uint getMinorVersion() const = 0;
  virtual void setNonForcePropsFrom(IContactModel* oldCM) = 0;

  virtual void destroy() = 0;

  virtual void getSphereList(const IContact* con, std::vector<DVect>* pos, std::vector<double>* rad,
                             std::vector<double>* val) = 0;
#ifdef THREED
  virtual void getDiskList(const IContact* con, std::vector<DVect>* pos, std::vector<DVect>* normal,
                           std::vector<double>* radius, std::vector<double>* val) = 0;
#endif
  virtual void getCylinderList(const IContact* con, std::vector<DVect>* bot, std::vector<DVect>* top,
                               std::vector<double>* radlow, std::vector<double>* radhi, std::vector<double>* val) = 0;
};
}  // namespace itascaxd
