// contactmodelhertzmorph_exports.cpp: the four C entry points PFC resolves when it loads
// contactmodelmechanical3dhertzmorph<version>.dll (`program load contactmodelmechanical ...`).
#include "contactmodelhertzmorph.h"
#include "version.txt"

#ifdef HERTZMORPH_LIB
#ifdef _WIN32
int __stdcall DllMain(void*, unsigned, void*) { return 1; }
#endif

extern "C" EXPORT_TAG const char* getName() { return "contactmodelmechanical3dhertzmorph"; }

extern "C" EXPORT_TAG unsigned getMajorVersion() { return MAJOR_VERSION; }

extern "C" EXPORT_TAG unsigned getMinorVersion() { return UPDATE_VERSION; }

// The prototype PFC registers under the model name; contacts get clone() + copy() of it.
extern "C" EXPORT_TAG void* createInstance() {
  cmodelsxd::ContactModelHertzMorph* m = NEWC(cmodelsxd::ContactModelHertzMorph());
  return static_cast<void*>(m);
}
#endif  // HERTZMORPH_LIB
