// The four C entry points a host resolves after loading the library (PFC's names).
#include "hertzmorph/contact_model_mechanical.h"
#include "hertzmorph_model.h"

extern "C" {

HERTZMORPH_PLUGIN_EXPORT const char* getName() { return "contactmodelmechanical3dhertzmorph"; }

HERTZMORPH_PLUGIN_EXPORT int getMajorVersion() { return hertzmorph::plugin::kInterfaceMajorVersion; }

HERTZMORPH_PLUGIN_EXPORT int getMinorVersion() { return hertzmorph::plugin::kModelMinorVersion; }

// A new model, used by the host as the prototype that every contact clones.
HERTZMORPH_PLUGIN_EXPORT void* createInstance() {
  hertzmorph::plugin::ContactModelMechanical* model = new hertzmorph::plugin::HertzMorphModel();
  return model;
}
}
