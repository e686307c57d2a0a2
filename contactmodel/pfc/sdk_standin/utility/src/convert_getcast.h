// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 3D plug-in SDK header "utility/src/convert_getcast.h". It declares only what the
// hertzmorph adapter and its contract test use, so that the adapter compiles and runs here
// without a PFC licence. In Itasca's plug-in project the SDK's real header at this same include
// path is used instead and this file is not compiled. See docs/pfc.md.
#pragma once

// Itasca's cast between a PFC object's interfaces (IContact -> IContactMechanical, ...). PFC
// goes through IThing's type ids; the stand-in uses dynamic_cast on the same objects.
namespace itasca {
template <class T, class U>
const T* convert_getcast(const U* from) {
  return dynamic_cast<const T*>(from);
}
template <class T, class U>
T* convert_getcast(U* from) {
  return dynamic_cast<T*>(from);
}
}  // namespace itasca
