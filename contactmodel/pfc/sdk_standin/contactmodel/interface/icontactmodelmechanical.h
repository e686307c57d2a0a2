// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 plug-in SDK header "contactmodel/interface/icontactmodelmechanical.h". It declares what the hertzmorph adapter
// and its contract test reach, with the SDK's signatures and the SDK's behaviour where that can
// bite (see docs/pfc.md, "The stand-in SDK"). In Itasca's plug-in project the SDK's real header
// at this same include path is used instead and this file is not compiled.
#pragma once

#include "module/interface/dim.h"
#include "base/src/baseqt.h"

namespace itascaxd {
class IContactModel;
class IContact;

// What PFC sees of a mechanical contact model, beyond IContactModel.
class IContactModelMechanical {
 public:
  virtual IContactModel* getContactModel() = 0;
  virtual const IContactModel* getContactModel() const = 0;
  virtual bool isOKToDelete() const = 0;

  virtual bool isSliding() const = 0;
  virtual bool isBonded() const = 0;
  virtual void unbond() = 0;
  virtual bool hasNormal() const = 0;
  virtual DVect3 getNormal() const = 0;
  // Hands the state of the contact's old model over when its local system is replaced (a ball
  // moving from one wall facet to the next with full facet resolution).
  virtual void propagateStateInformation(IContactModelMechanical* oldCm, const CAxes& oldSystem = CAxes(),
                                         const CAxes& newSystem = CAxes()) = 0;
  virtual double getActivityDistance() const = 0;
  virtual void resetForcesAndMoments() = 0;
  virtual void setForce(const DVect&, IContact*) = 0;
  virtual void setArea(const double&) = 0;
  virtual double getArea() const = 0;
};
}  // namespace itascaxd
