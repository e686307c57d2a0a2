// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 plug-in SDK header "contactmodel/src/contactmodel_global.h". It declares what the hertzmorph adapter
// and its contract test reach, with the SDK's signatures and the SDK's behaviour where that can
// bite (see docs/pfc.md, "The stand-in SDK"). In Itasca's plug-in project the SDK's real header
// at this same include path is used instead and this file is not compiled.
#pragma once

#include "base/src/export.h"

// The SDK's contact-model base classes live in Itasca's contactmodel library, which every
// contact-model DLL links against (the stand-in: libpfc_sdk_standin).
#ifdef CONTACTMODEL_LIB
#define CONTACTMODEL_EXPORT EXPORT_TAG
#else
#define CONTACTMODEL_EXPORT IMPORT_TAG
#endif
