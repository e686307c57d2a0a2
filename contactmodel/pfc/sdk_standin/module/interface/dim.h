// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 plug-in SDK header "module/interface/dim.h". It declares what the hertzmorph adapter
// and its contract test reach, with the SDK's signatures and the SDK's behaviour where that can
// bite (see docs/pfc.md, "The stand-in SDK"). In Itasca's plug-in project the SDK's real header
// at this same include path is used instead and this file is not compiled.
#pragma once

#include "base/src/base.h"

// As in the SDK: DIM must be given; nothing here stops DIM=2 (the 2D branch declares the 2D
// names, so 3D code fails wherever it uses a 3D member). The adapter's own header has the guard.
#ifndef DIM
#error DIM must be defined as 2 or 3 to compile this module.
#endif

#if DIM == 2
using DVect = DVect2;
using DAVect = double;
#ifndef TWOD
#define TWOD
#endif
#define DIMSTR "2d"
#undef itascaxd
#define itascaxd itasca2d
#else
using DVect = DVect3;
using DAVect = DAVect3;
using CAxes = CAxes3D;
using Quat = Quat3;
#ifndef THREED
#define THREED
#endif
#define DIMSTR "3d"
#undef itascaxd
#define itascaxd itasca3d
#endif

static constexpr unsigned int dim = DIM;
