// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 plug-in SDK header "base/src/quat.h". It declares what the hertzmorph adapter
// and its contract test reach, with the SDK's signatures and the SDK's behaviour where that can
// bite (see docs/pfc.md, "The stand-in SDK"). In Itasca's plug-in project the SDK's real header
// at this same include path is used instead and this file is not compiled.
#pragma once

#include "base/src/vect.h"

// A quaternion w + i x + j y + k z: a body's orientation (IBody::getOrient), taking body-frame
// components to global ones. As in the SDK, the DEFAULT CONSTRUCTOR IS ALL ZEROS (not the
// identity): identity() gives (1, 0, 0, 0).
class Quat3 {
 public:
  Quat3() : w_(0), i_(0), j_(0), k_(0) {}
  Quat3(double w, double i, double j, double k) : w_(w), i_(i), j_(j), k_(k) {}
  const double& w() const { return w_; }
  const double& i() const { return i_; }
  const double& j() const { return j_; }
  const double& k() const { return k_; }
  double& rw() { return w_; }
  double& ri() { return i_; }
  double& rj() { return j_; }
  double& rk() { return k_; }
  void reset() { w_ = i_ = j_ = k_ = 0.0; }
  void resetToIdentity() { w_ = 1.0; i_ = j_ = k_ = 0.0; }
  static Quat3 identity() { return Quat3(1.0, 0.0, 0.0, 0.0); }
  void conj() { i_ = -i_; j_ = -j_; k_ = -k_; }
  Quat3 getConj() const { return Quat3(w_, -i_, -j_, -k_); }

 private:
  double w_, i_, j_, k_;
};
