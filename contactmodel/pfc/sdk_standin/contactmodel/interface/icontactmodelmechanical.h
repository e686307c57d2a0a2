// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 3D plug-in SDK header "contactmodel/interface/icontactmodelmechanical.h". It declares only what the
// hertzmorph adapter and its contract test use, so that the adapter compiles and runs here
// without a PFC licence. In Itasca's plug-in project the SDK's real header at this same include
// path is used instead and this file is not compiled. See docs/pfc.md.
#pragma once

#include "module/interface/dim.h"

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
  // Hands the state of the contact's old model over when its local system is replaced (a ball
  // moving from one wall facet to the next with full facet resolution).
  virtual void propagateStateInformation(IContactModelMechanical* oldCm, const CAxes& oldSystem = CAxes(),
                                         const CAxes& newSystem = CAxes()) = 0;
  // Activity is decided by distance only: the contact is active while gap <= this.
  virtual double getActivityDistance() const = 0;
  virtual void resetForcesAndMoments() = 0;
  // Set the force (local system).
  virtual void setForce(const DVect& v, IContact* c) = 0;
  virtual void setArea(const double& d) = 0;
  virtual double getArea() const = 0;

 protected:
  virtual ~IContactModelMechanical() = default;
};
}  // namespace itascaxd
