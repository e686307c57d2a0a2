// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 3D plug-in SDK header "base/src/axes.h". It declares only what the
// hertzmorph adapter and its contract test use, so that the adapter compiles and runs here
// without a PFC licence. In Itasca's plug-in project the SDK's real header at this same include
// path is used instead and this file is not compiled. See docs/pfc.md.
#pragma once

#include "base/src/vect.h"

// An orthonormal axis system: e1, e2, e3 in global components. For a contact's local system
// (IContact::getLocalSystem) e1 is the contact normal and e2, e3 span the contact plane.
class Axes3D {
 public:
  Axes3D() : e1_(1.0, 0.0, 0.0), e2_(0.0, 1.0, 0.0), e3_(0.0, 0.0, 1.0) {}
  Axes3D(const DVect3& e1, const DVect3& e2, const DVect3& e3) : e1_(e1), e2_(e2), e3_(e3) {}
  const DVect3& e1() const { return e1_; }
  const DVect3& e2() const { return e2_; }
  const DVect3& e3() const { return e3_; }
  // Components of a global vector in these axes, and back.
  DVect3 toLocal(const DVect3& v) const { return {e1_ | v, e2_ | v, e3_ | v}; }
  DVect3 toGlobal(const DVect3& v) const { return e1_ * v.x() + e2_ * v.y() + e3_ * v.z(); }

 private:
  DVect3 e1_, e2_, e3_;
};
