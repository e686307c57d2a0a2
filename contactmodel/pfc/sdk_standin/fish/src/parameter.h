// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 plug-in SDK header "fish/src/parameter.h". It declares what the hertzmorph adapter
// and its contract test reach, with the SDK's signatures and the SDK's behaviour where that can
// bite (see docs/pfc.md, "The stand-in SDK"). In Itasca's plug-in project the SDK's real header
// at this same include path is used instead and this file is not compiled.
#pragma once

#include <QtCore/QtGlobal>

#include "utility/interface/ithing.h"

namespace fish {
using itasca::IThing;
// A FISH value handed to a callback (the stand-in: integers, doubles and object pointers).
class Parameter {
 public:
  enum class Type { Bool = 0, Int, Double, String, Pointer = 18 };
  Parameter() : type_(Type::Int), int_(0) {}
  explicit Parameter(bool b) : type_(Type::Bool), int_(b ? 1 : 0) {}
  explicit Parameter(qint64 i) : type_(Type::Int), int_(i) {}
  explicit Parameter(qint32 i) : type_(Type::Int), int_(i) {}
  explicit Parameter(double d) : type_(Type::Double), double_(d) {}
  explicit Parameter(const IThing* t) : type_(Type::Pointer), pointer_(const_cast<IThing*>(t)) {}
  Type type() const { return type_; }
  bool isInt() const { return type_ == Type::Int; }
  bool isPoint() const { return type_ == Type::Pointer; }
  qint64 toInt() const { return type_ == Type::Pointer ? 0 : int_; }
  IThing* toPoint() const { return type_ == Type::Pointer ? pointer_ : nullptr; }

 private:
  Type type_;
  union {
    qint64 int_;
    double double_;
    IThing* pointer_;
  };
};
}  // namespace fish
