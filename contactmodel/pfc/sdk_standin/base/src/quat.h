// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 3D plug-in SDK header "base/src/quat.h". It declares only what the
// hertzmorph adapter and its contract test use, so that the adapter compiles and runs here
// without a PFC licence. In Itasca's plug-in project the SDK's real header at this same include
// path is used instead and this file is not compiled. See docs/pfc.md.
#pragma once

#include "base/src/vect.h"

// A unit quaternion w + i x + j y + k z: the orientation of a body (IBody::getOrient), taking
// body-frame components to global ones. The adapter reads only the four components.
class Quat {
 public:
  Quat() : w_(1.0), i_(0.0), j_(0.0), k_(0.0) {}
  Quat(double w, double i, double j, double k) : w_(w), i_(i), j_(j), k_(k) {}
  double w() const { return w_; }
  double i() const { return i_; }
  double j() const { return j_; }
  double k() const { return k_; }

 private:
  double w_, i_, j_, k_;
};
