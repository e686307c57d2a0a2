// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 plug-in SDK header "module/interface/ipiecemechanical.h". It declares the members the
// hertzmorph adapter and its contract test reach (a subset of the interface), with the SDK's
// signatures (see docs/pfc.md, "The stand-in SDK"). In Itasca's plug-in project the SDK's real
// header at this same include path is used instead and this file is not compiled.
#pragma once

#include "dim.h"

namespace itascaxd {
class IPiece;

// The mechanical side of a piece: its centre (a pebble's centre for a clump's pebble) and motion.
class IPieceMechanical {
 public:
  virtual const IPiece* getIPiece() const = 0;
  virtual IPiece* getIPiece() = 0;
  virtual DVect getVelocity() const = 0;
  virtual DAVect getAngVelocity() const = 0;
  virtual DVect getPosition() const = 0;

 protected:
  virtual ~IPieceMechanical() = default;
};
}  // namespace itascaxd
