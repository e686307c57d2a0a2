// Regression tests for defects the fuzz targets (tests/fuzz/) found: one test per defect, named
// after it, with the input that triggered it. The plugin is loaded with dlopen, as the harness
// loads it.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "hertzmorph/input_error.h"
#include "host/plugin_library.h"
#include "io/inputs.h"

using namespace hertzmorph;
using namespace hertzmorph::plugin;
using host::ModelPtr;

namespace {

const host::PluginLibrary& library() {
  static const host::PluginLibrary loaded(HERTZMORPH_TEST_PLUGIN_PATH);
  return loaded;
}

void set(ContactModelMechanical& model, const char* name, const PropertyValue& value) {
  const unsigned index = model.getPropertyIndex(name);
  REQUIRE(index != 0);
  model.setProperty(index, value);
}

// Table 1 material on two spheres of radius 2 mm given by the host's curvatures.
ModelPtr table1_model() {
  ModelPtr model = host::make_contact_model(*library().create_instance());
  set(*model, "young_modulus_1", 1.0e10);
  set(*model, "young_modulus_2", 1.0e10);
  set(*model, "poisson_ratio_1", 0.3);
  set(*model, "poisson_ratio_2", 0.3);
  set(*model, "friction", 0.3);
  set(*model, "normal_damping_ratio", 0.02);
  set(*model, "shear_damping_ratio", 0.02);
  return model;
}

ContactState sphere_state(double gap) {
  ContactState state;
  state.gap = gap;
  for (EndGeometry* end : {&state.end1, &state.end2}) end->principal_curvature[0] = end->principal_curvature[1] = 500.0;
  state.relative_translation_increment = {-1e-8, 2e-8, 0.0};
  state.effective_mass = 1e-4;
  state.energy_tracking = true;
  return state;
}

}  // namespace

// fuzz_plugin_properties, the empty input: a model whose Young's moduli are still unset (0, the
// default, e.g. a prototype) archived to a text that restore refused with "young_modulus_1 = 0 is
// out of range", because restore went through setProperty, which refuses 0.
TEST_CASE("fuzz regression: the archive of a model with unset Young's moduli restores") {
  const ModelPtr fresh = library().create_instance();
  const std::string archived = fresh->archive();
  const ModelPtr restored = library().create_instance();
  set(*restored, "young_modulus_1", 2e9);  // the restore must put the unset value back
  REQUIRE_NOTHROW(restored->restore(archived));
  CHECK(restored->archive() == archived);
  CHECK(std::get<double>(restored->getProperty(restored->getPropertyIndex("young_modulus_1"))) == 0.0);
  // Unset is still unusable: validate says so, as before.
  ContactState state = sphere_state(-1e-6);
  CHECK_THROWS_WITH(restored->validate(state, 1e-8), Catch::Contains("young_modulus_1 is not set"));
}

// fuzz_plugin_properties: reference_gap = 1e300 with gap = -1e-6 (both finite, both accepted)
// gave an overlap of 1e300, an infinite Hertz force and a NaN shear force, which the model stored
// and returned; its archive then held nulls and could not be restored. Overflowing results are
// now refused with InputError and the model is left unchanged.
TEST_CASE("fuzz regression: forceDisplacementLaw refuses a step whose force overflows") {
  const ModelPtr model = table1_model();
  set(*model, "reference_gap", 1e300);
  ContactState state = sphere_state(-1e-6);
  REQUIRE(model->validate(state, 1e-8));
  const std::string before = model->archive();
  CHECK_THROWS_AS(model->forceDisplacementLaw(state, 1e-8), InputError);
  CHECK_THROWS_WITH(model->forceDisplacementLaw(state, 1e-8),
                    Catch::Contains("forceDisplacementLaw: hertz_force = inf") &&
                        Catch::Contains("reference_gap = 1e+300 m") && Catch::Contains("valid range is"));
  CHECK(model->archive() == before);
  CHECK(model->getForce().allFinite());
  // An ordinary step afterwards still works.
  set(*model, "reference_gap", 0.0);
  REQUIRE(model->forceDisplacementLaw(state, 1e-8));
  CHECK(model->getForce().allFinite());
  CHECK(model->getForce().x() > 0.0);
  CHECK(std::isfinite(model->getEnergy(3)));
}

// Found while triaging the fuzzers' reports on tiny diameters: setProperty took an equivalent
// diameter in (0, 1e-9) m (its range was [0, 1e3]), which validate then refused through Eq 5's
// range [1e-9, 1e3] m; a bad value must be refused where it is set.
TEST_CASE("fuzz regression: setProperty refuses an equivalent diameter that Eq 5 refuses") {
  const ModelPtr model = table1_model();
  const std::string before = model->archive();
  CHECK_THROWS_WITH(model->setProperty(model->getPropertyIndex("equivalent_diameter_1"), 1e-12),
                    Catch::Contains("equivalent_diameter_1 = 1e-12 is out of range") &&
                        Catch::Contains("0 (no shape") && Catch::Contains("[1e-09, 1000] m"));
  CHECK(model->archive() == before);
  CHECK_NOTHROW(set(*model, "equivalent_diameter_1", 0.0));
  CHECK_NOTHROW(set(*model, "equivalent_diameter_1", 1e-9));
  CHECK_NOTHROW(set(*model, "equivalent_diameter_2", 0.0063));
}

// fuzz_archive_restore (seed version_wraps_to_1): archive_version 4294967297 was read with
// get<int>(), which wraps it to 1, so an archive of an unknown version was accepted.
TEST_CASE("fuzz regression: restore refuses an archive_version that wraps to a valid one as an int") {
  const ModelPtr model = table1_model();
  const std::string archived = model->archive();
  std::string wrapped = archived;
  const std::string version = "\"archive_version\":2";
  const auto at = wrapped.find(version);
  REQUIRE(at != std::string::npos);
  // 4294967298 = 2^32 + 2 wraps to 2 (the current version) as a 32-bit int.
  wrapped.replace(at, version.size(), "\"archive_version\":4294967298");
  const ModelPtr target = library().create_instance();
  const std::string unchanged = target->archive();
  CHECK_THROWS_WITH(target->restore(wrapped), Catch::Contains("archive_version = 4294967298 is not supported"));
  CHECK(target->archive() == unchanged);
  CHECK_NOTHROW(target->restore(archived));  // version 2 itself still restores
}

// A directed input for fuzz_json_inputs (libFuzzer's 4096-byte inputs cannot nest deeply enough):
// a material file whose friction is an array nested 200,000 deep. The error message held
// value.dump(), which recurses once per level and overflowed the stack (a segfault from 1e5
// levels in a Release build). An array or object is now named by its type.
TEST_CASE("fuzz regression: a deeply nested value in a material file is refused, not a stack overflow") {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "hertzmorph_fuzz_regression_deep.json";
  {
    std::ofstream out(path);
    out << "{\"friction\": " << std::string(200000, '[') << std::string(200000, ']') << "}";
  }
  CHECK_THROWS_WITH(io::load_material(path.string()),
                    Catch::Contains("friction must be a number in [0, inf), got a JSON array"));
  // Scalars are still quoted in full.
  {
    std::ofstream out(path);
    out << R"({"friction": "high"})";
  }
  CHECK_THROWS_WITH(io::load_material(path.string()), Catch::Contains(R"(friction must be a number in [0, inf), got "high")"));
  std::filesystem::remove(path);
}

// fuzz_plugin_properties and fuzz_json_inputs (known_defects/*format_number_subnormal): an error
// about a subnormal value escaped as std::out_of_range, because format_number checked its
// rounding with std::stod, which throws on subnormals. It now uses std::strtod.
TEST_CASE("fuzz regression: a subnormal value is named in the error, not thrown as out_of_range") {
  CHECK(std::strtod(format_number(-4.9e-324).c_str(), nullptr) == -4.9e-324);
  CHECK_THROWS_AS(require("friction", -1e-310, friction_range()), InputError);
  const ModelPtr model = table1_model();
  CHECK_THROWS_AS(model->setProperty(model->getPropertyIndex("friction"), -4.9e-324), InputError);
}
