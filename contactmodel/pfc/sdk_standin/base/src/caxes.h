// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 plug-in SDK header "base/src/caxes.h". It declares what the hertzmorph adapter
// and its contract test reach, with the SDK's signatures and the SDK's behaviour where that can
// bite (see docs/pfc.md, "The stand-in SDK"). In Itasca's plug-in project the SDK's real header
// at this same include path is used instead and this file is not compiled.
#pragma once

#include "base/src/export.h"
#include "base/src/vect.h"

// A compact orthonormal axis system: e1 and e2 stored, e3 = e1 x e2. For a contact's local
// system (IContact::getLocalSystem) e1 is the contact normal. The SDK's default constructor
// leaves the axes UNINITIALISED; the stand-in fills them with NaN so that any use shows.
class CAxes3D {
 public:
  BASE_EXPORT CAxes3D() : d1_(qQNaN()), d2_(qQNaN()) {}
  BASE_EXPORT CAxes3D(const CAxes3D& a) : d1_(a.d1_), d2_(a.d2_) {}
  BASE_EXPORT CAxes3D(const DVect3& vx, const DVect3& vy) : d1_(vx), d2_(vy) {}
  CAxes3D& operator=(const CAxes3D& a) = default;
  BASE_EXPORT const DVect3& e1() const { return d1_; }
  BASE_EXPORT const DVect3& e2() const { return d2_; }
  BASE_EXPORT DVect3 e3() const { return d1_ & d2_; }
  BASE_EXPORT DVect3& re1() { return d1_; }
  BASE_EXPORT DVect3& re2() { return d2_; }
  // Components of a global vector in these axes, and back (out of line, as in the SDK).
  BASE_EXPORT DVect3 toLocal(const DVect3& v) const;
  BASE_EXPORT DVect3 toGlobal(const DVect3& v) const;

 private:
  DVect3 d1_, d2_;
};
