// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 3D plug-in SDK header "module/interface/dim.h". It declares only what the
// hertzmorph adapter and its contract test use, so that the adapter compiles and runs here
// without a PFC licence. In Itasca's plug-in project the SDK's real header at this same include
// path is used instead and this file is not compiled. See docs/pfc.md.
#pragma once

// This adapter is written for the 3D code only (PFC3D).
#ifndef DIM
#define DIM 3
#endif
#if DIM != 3
#error "hertzmorph's PFC adapter is 3D only (DIM 3)"
#endif
#ifndef THREED
#define THREED
#endif

#include "base/src/axes.h"
#include "base/src/baseexception.h"
#include "base/src/baseqt.h"
#include "base/src/quat.h"
#include "base/src/vect.h"
#include "utility/src/convert_getcast.h"

using TType = quint32;  // Itasca's interface type id

namespace itascaxd {
using namespace itasca;
static const unsigned dim = 3;
using DVect = DVect3;
using DAVect = DAVect3;
using CAxes = Axes3D;
}  // namespace itascaxd
