// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 plug-in SDK header "module/interface/icontactmechanical.h". It declares the members the
// hertzmorph adapter and its contract test reach (a subset of the interface), with the SDK's
// signatures (see docs/pfc.md, "The stand-in SDK"). In Itasca's plug-in project the SDK's real
// header at this same include path is used instead and this file is not compiled.
#pragma once

#include "dim.h"

namespace itascaxd {
class IContact;
class IContactModelMechanical;
class IPiece;
class IPieceMechanical;

// A mechanical contact. The contact model's force is the force on end 2 in the local system
// (normal component > 0 in compression); the contact turns it into global forces and moments.
class IContactMechanical {
 public:
  virtual const IContact* getContact() const = 0;
  virtual IContact* getContact() = 0;
  virtual const IPiece* getEnd1() const = 0;
  virtual IPiece* getEnd1() = 0;
  virtual const IPieceMechanical* getEnd1Mechanical() const = 0;
  virtual IPieceMechanical* getEnd1Mechanical() = 0;
  virtual const IPiece* getEnd2() const = 0;
  virtual IPiece* getEnd2() = 0;
  virtual const IPieceMechanical* getEnd2Mechanical() const = 0;
  virtual IPieceMechanical* getEnd2Mechanical() = 0;
  // Principal curvatures of each end at the contact (min, max): a ball or pebble 1/R, a facet 0.
  virtual DVect2 getEnd1Curvature() const = 0;
  virtual DVect2 getEnd2Curvature() const = 0;
  virtual const IContactModelMechanical* getModelMechanical() const = 0;
  virtual IContactModelMechanical* getModelMechanical() = 0;
  virtual DVect getLocalForce() const = 0;
  // Negative gap: overlap.
  virtual double getGap() const = 0;
  // Given the force on end 2 (local system), add the torque it exerts about end 1's (end 2's)
  // centre to *ret, in the local system.
  virtual void updateResultingTorqueOn1Local(const DVect& forceOn2, DAVect* ret) const = 0;
  virtual void updateResultingTorqueOn2Local(const DVect& forceOn2, DAVect* ret) const = 0;
  virtual DVect inGlobal(const DVect& vin) const = 0;
  virtual DVect inLocal(const DVect& vin) const = 0;

 protected:
  virtual ~IContactMechanical() = default;
};
}  // namespace itascaxd
