// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 plug-in SDK header "base/src/base.h". It declares what the hertzmorph adapter
// and its contract test reach, with the SDK's signatures and the SDK's behaviour where that can
// bite (see docs/pfc.md, "The stand-in SDK"). In Itasca's plug-in project the SDK's real header
// at this same include path is used instead and this file is not compiled.
#pragma once

// One include for the base types.
#include "base/src/basedef.h"
#include "base/src/basememory.h"
#include "base/src/basestring.h"
#include "base/src/baseqt.h"
#include "base/src/caxes.h"
#include "base/src/limit.h"
#include "base/src/quat.h"
#include "base/src/vect.h"
