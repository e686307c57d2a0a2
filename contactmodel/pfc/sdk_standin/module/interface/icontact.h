// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 plug-in SDK header "module/interface/icontact.h". It declares the members the
// hertzmorph adapter and its contract test reach (a subset of the interface), with the SDK's
// signatures (see docs/pfc.md, "The stand-in SDK"). In Itasca's plug-in project the SDK's real
// header at this same include path is used instead and this file is not compiled.
#pragma once

#include "dim.h"
#include "utility/interface/ithing.h"

namespace itascaxd {
using namespace itasca;
class IPiece;
class IContactModel;

// A contact between two pieces. The local system's e1 is the contact normal, directed from
// end 1 to end 2; e2, e3 span the contact plane.
class IContact {
 public:
  virtual IThing* getIThing() = 0;
  virtual const IThing* getIThing() const = 0;
  virtual QString getTypeName() const = 0;
  virtual IPiece* getEnd1() = 0;
  virtual const IPiece* getEnd1() const = 0;
  virtual IPiece* getEnd2() = 0;
  virtual const IPiece* getEnd2() const = 0;
  virtual CAxes getLocalSystem() const = 0;
  virtual DVect getPosition() const = 0;
  virtual DVect3 getNormal() const = 0;
  virtual double getGap() const = 0;
  virtual IContactModel* getModel() = 0;
  virtual const IContactModel* getModel() const = 0;

 protected:
  virtual ~IContact() = default;
};
}  // namespace itascaxd
