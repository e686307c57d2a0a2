// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 plug-in SDK header "module/interface/ifishcalllist.h". It declares what the hertzmorph adapter
// and its contract test reach, with the SDK's signatures and the SDK's behaviour where that can
// bite (see docs/pfc.md, "The stand-in SDK"). In Itasca's plug-in project the SDK's real header
// at this same include path is used instead and this file is not compiled.
#pragma once

#include <vector>

namespace fish {
class Parameter;
}

namespace itascaxd {
class IContact;
// Queues a FISH callback of a contact-model event: the contact, the callback's arguments, and
// the event's slot (the value the host gave the model with ContactModel::setEventVal).
class IFishCallList {
 public:
  virtual void setCMFishCallArguments(const IContact*, const std::vector<fish::Parameter>& arg, int) = 0;
};
}  // namespace itascaxd
