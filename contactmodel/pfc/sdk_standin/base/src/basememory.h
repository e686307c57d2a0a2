// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 plug-in SDK header "base/src/basememory.h". It declares what the hertzmorph adapter
// and its contract test reach, with the SDK's signatures and the SDK's behaviour where that can
// bite (see docs/pfc.md, "The stand-in SDK"). In Itasca's plug-in project the SDK's real header
// at this same include path is used instead and this file is not compiled.
#pragma once

// NEWC(x): allocate through the class's operator new(size, name, file, line), i.e. the host's
// allocator for a contact model. As in the SDK it is defined only for _WIN32 or __LINUX: a GCC
// build without -D__LINUX does not know NEWC.
#if defined(_WIN32) || defined(__LINUX)
#define NEWC(x) new (#x, __FILE__, __LINE__) x
#endif
