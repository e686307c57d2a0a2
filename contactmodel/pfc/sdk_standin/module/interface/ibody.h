// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 plug-in SDK header "module/interface/ibody.h". It declares the members the
// hertzmorph adapter and its contract test reach (a subset of the interface), with the SDK's
// signatures (see docs/pfc.md, "The stand-in SDK"). In Itasca's plug-in project the SDK's real
// header at this same include path is used instead and this file is not compiled.
#pragma once

#include "dim.h"

namespace itascaxd {
class IPiece;

// A body made of pieces: a ball (one piece) or a clump (its pebbles). Its position is its
// centroid, its orientation the rotation from its body frame to global axes.
class IBody {
 public:
  virtual IPiece* getFirstPiece() = 0;
  virtual const IPiece* getFirstPiece() const = 0;
  virtual Quat getOrient() const = 0;
  virtual DVect getPosition() const = 0;

 protected:
  virtual ~IBody() = default;
};
}  // namespace itascaxd
