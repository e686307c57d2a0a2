// Fuzzes HertzMorphModel::restore (contactmodel/hertzmorph_model.cpp) with arbitrary archive
// text (truncated, wrong version, wrong types, garbage) on a configured model that has history
// (a shear force and energies from one forceDisplacementLaw step).
//
// Invariants (any violation aborts; so does any exception other than hertzmorph::InputError):
//   - restore either succeeds or throws InputError, and a failed restore leaves archive() unchanged;
//   - what it accepts is a "hertzmorph" archive whose archive_version is the integer 1;
//   - after a successful restore, archive() restores into a fresh clone to the identical text;
//   - the restored model then either refuses a normal contact step with InputError or computes
//     finite forces from it.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "fuzz_input.h"
#include "hertzmorph/input_error.h"
#include "hertzmorph_model.h"

using namespace hertzmorph;
using namespace hertzmorph::plugin;

namespace {

struct Owned {
  ContactModelMechanical* model;
  ~Owned() { model->destroy(); }
};

ContactState sphere_contact() {
  ContactState state;
  state.gap = -1e-6;
  for (EndGeometry* end : {&state.end1, &state.end2})
    end->principal_curvature[0] = end->principal_curvature[1] = 500.0;  // R = 2 mm
  state.relative_translation_increment = {-1e-8, 2e-8, -1e-8};
  state.effective_mass = 1e-4;
  state.energy_tracking = true;
  return state;
}

// Table 1 material, spheres by the host's curvatures, one step taken with energy tracking: every
// part of an archive is present.
void configure(ContactModelMechanical& model) {
  const auto set = [&model](const char* name, const PropertyValue& value) {
    model.setProperty(model.getPropertyIndex(name), value);
  };
  for (const char* name : {"young_modulus_1", "young_modulus_2"}) set(name, 1e10);
  for (const char* name : {"poisson_ratio_1", "poisson_ratio_2"}) set(name, 0.3);
  set("friction", 0.3);
  set("normal_damping_ratio", 0.02);
  set("shear_damping_ratio", 0.02);
  ContactState state = sphere_contact();
  model.validate(state, 1e-8);
  model.forceDisplacementLaw(state, 1e-8);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  Owned model{new HertzMorphModel()};
  configure(*model.model);
  const std::string before = model.model->archive();
  try {
    model.model->restore(text);
  } catch (const std::exception& error) {
    if (!hertzmorph::fuzz::is_refusal(error)) throw;  // uncaught: the fuzzer reports it
    HERTZMORPH_FUZZ_CHECK(model.model->archive() == before, text);
    return 0;
  }
  // What was accepted is a hertzmorph archive of version 1, exactly.
  const nlohmann::json accepted = nlohmann::json::parse(text);
  HERTZMORPH_FUZZ_CHECK(accepted.at("archive_version").is_number_integer() && accepted.at("archive_version") == 1 &&
                            accepted.at("model") == "hertzmorph",
                        text);
  const std::string restored = model.model->archive();
  Owned copy{model.model->clone()};
  try {
    copy.model->restore(restored);
  } catch (const std::exception& error) {
    hertzmorph::fuzz::fail("a restored model's archive restores", std::string(error.what()) + "\n" + restored);
  }
  HERTZMORPH_FUZZ_CHECK(copy.model->archive() == restored, restored);

  ContactState state = sphere_contact();
  try {
    model.model->validate(state, 1e-8);
    if (model.model->forceDisplacementLaw(state, 1e-8)) {
      HERTZMORPH_FUZZ_CHECK(model.model->getForce().allFinite(), restored);
      for (unsigned i = 1; i <= 3; ++i) HERTZMORPH_FUZZ_CHECK(std::isfinite(model.model->getEnergy(i)), restored);
    }
  } catch (const std::exception& error) {
    if (!hertzmorph::fuzz::is_refusal(error)) throw;
  }
  return 0;
}
