// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 plug-in SDK header "base/src/export.h". It declares what the hertzmorph adapter
// and its contract test reach, with the SDK's signatures and the SDK's behaviour where that can
// bite (see docs/pfc.md, "The stand-in SDK"). In Itasca's plug-in project the SDK's real header
// at this same include path is used instead and this file is not compiled.
#pragma once

// Visibility of the SDK's shared classes (Itasca's EXPORT_TAG / IMPORT_TAG; dllexport/dllimport
// on Windows). On Linux the stand-in marks them default-visible so that RTTI works across the
// plugin boundary.
#if defined(_WIN32)
#define EXPORT_TAG __declspec(dllexport)
#define IMPORT_TAG __declspec(dllimport)
#else
#define EXPORT_TAG __attribute__((visibility("default")))
#define IMPORT_TAG __attribute__((visibility("default")))
#endif

// The stand-in's base, shared and contactmodel libraries are one: libpfc_sdk_standin.
#if defined(CONTACTMODEL_LIB)
#define BASE_EXPORT EXPORT_TAG
#else
#define BASE_EXPORT IMPORT_TAG
#endif
