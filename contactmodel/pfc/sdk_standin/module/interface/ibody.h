// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 3D plug-in SDK header "module/interface/ibody.h". It declares only what the
// hertzmorph adapter and its contract test use, so that the adapter compiles and runs here
// without a PFC licence. In Itasca's plug-in project the SDK's real header at this same include
// path is used instead and this file is not compiled. See docs/pfc.md.
#pragma once

#include "dim.h"

namespace itascaxd {
class IPiece;

// A body made of pieces: a ball (one piece) or a clump (its pebbles). Its position is its
// centroid, its orientation the rotation from its body frame to global axes.
class IBody {
 public:
  virtual const IPiece* getFirstPiece() const = 0;
  virtual Quat getOrient() const = 0;
  virtual DVect getPosition() const = 0;

 protected:
  virtual ~IBody() = default;
};
}  // namespace itascaxd
