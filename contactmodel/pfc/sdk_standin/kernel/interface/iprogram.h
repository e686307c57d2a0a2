// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 plug-in SDK header "kernel/interface/iprogram.h". It declares what the hertzmorph adapter
// and its contract test reach, with the SDK's signatures and the SDK's behaviour where that can
// bite (see docs/pfc.md, "The stand-in SDK"). In Itasca's plug-in project the SDK's real header
// at this same include path is used instead and this file is not compiled.
#pragma once

#include <typeinfo>

#include <QtCore/QString>

namespace itasca {
// The running program: a model finds the program's interfaces by type name.
class IProgram {
 public:
  virtual void* findInterface(const QString& name) = 0;
  virtual const void* findInterface(const QString& name) const = 0;
  template <class T>
  T* findInterface() {
    return reinterpret_cast<T*>(findInterface(typeid(T).name()));
  }
  template <class T>
  const T* findInterface() const {
    return reinterpret_cast<const T*>(findInterface(typeid(T).name()));
  }

 protected:
  virtual ~IProgram() = default;
};
}  // namespace itasca
