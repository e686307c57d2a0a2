// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 3D plug-in SDK header "contactmodel/src/contactmodel_global.h". It declares only what the
// hertzmorph adapter and its contract test use, so that the adapter compiles and runs here
// without a PFC licence. In Itasca's plug-in project the SDK's real header at this same include
// path is used instead and this file is not compiled. See docs/pfc.md.
#pragma once

#include "base/src/baseqt.h"

// The SDK's contact-model base classes live in Itasca's contactmodel library, which every
// contact-model DLL links against (the stand-in: libpfc_sdk_standin).
#if defined(CONTACTMODEL_LIB)
#define CONTACTMODEL_EXPORT EXPORT_TAG
#else
#define CONTACTMODEL_EXPORT IMPORT_TAG
#endif
