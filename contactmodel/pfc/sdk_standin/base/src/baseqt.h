// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 3D plug-in SDK header "base/src/baseqt.h". It declares only what the
// hertzmorph adapter and its contract test use, so that the adapter compiles and runs here
// without a PFC licence. In Itasca's plug-in project the SDK's real header at this same include
// path is used instead and this file is not compiled. See docs/pfc.md.
#pragma once

#include <QtCore/QList>
#include <QtCore/QString>
#include <QtCore/QStringList>
#include <QtCore/QVariant>
#include <QtCore/QVector>
#include <QtCore/QtGlobal>

using UInt = quint32;  // Itasca's unsigned integer type (getMajorVersion's return type)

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
