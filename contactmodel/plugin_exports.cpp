// The C entry points a host resolves after loading the library: PFC's four, and the optional
// batch law (include/hertzmorph/batch_law.h).
#include "hertzmorph/batch_law.h"
#include "hertzmorph/contact_model_mechanical.h"
#include "hertzmorph_law.h"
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

// The law of many contacts per call, their state in the host's arrays.
HERTZMORPH_PLUGIN_EXPORT const hertzmorph::plugin::BatchLaw* getBatchLaw() {
  return &hertzmorph::plugin::hertzmorph_batch_law();
}
}
