// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 plug-in SDK header "module/interface/ipiece.h". It declares the members the
// hertzmorph adapter and its contract test reach (a subset of the interface), with the SDK's
// signatures (see docs/pfc.md, "The stand-in SDK"). In Itasca's plug-in project the SDK's real
// header at this same include path is used instead and this file is not compiled.
#pragma once

#include "dim.h"

namespace itascaxd {
class IBody;

// A piece of a body (a ball, a clump's pebble, a wall facet). Surface properties set on it
// (`ball property`, `clump property`, `wall property`) are read by name; an unknown name gives
// an invalid QVariant. Contact models inherit their properties from these.
class IPiece {
 public:
  virtual IBody* getIBody() = 0;
  virtual const IBody* getIBody() const = 0;
  virtual bool setProperty(const QString& name, const QVariant& v) = 0;
  virtual QVariant getProperty(const QString& name) const = 0;
  virtual QStringList getAllProperties() const = 0;
  virtual bool isProperty(const QString& name) const = 0;

 protected:
  virtual ~IPiece() = default;
};
}  // namespace itascaxd
