// Regression tests for defects the fuzz targets (tests/fuzz/) found: one test per defect, named
// after it, with the input that triggered it. The plugin is loaded with dlopen, as the harness
// loads it.
#include <catch2/catch.hpp>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <unistd.h>

#include "engine/scene.h"
#include "experiments/lattice_pack.h"
#include "experiments/triaxial.h"
#include "hertzmorph/input_error.h"
#include "host/plugin_library.h"
#include "io/checkpoint.h"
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
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("hertzmorph_fuzz_regression_deep_" + std::to_string(::getpid()) + ".json");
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

// fuzz_plugin_properties and fuzz_json_inputs (their seeds regression_format_number_subnormal): an error
// about a subnormal value escaped as std::out_of_range, because format_number checked its
// rounding with std::stod, which throws on subnormals. It now uses std::strtod.
TEST_CASE("fuzz regression: a subnormal value is named in the error, not thrown as out_of_range") {
  CHECK(std::strtod(format_number(-4.9e-324).c_str(), nullptr) == -4.9e-324);
  CHECK_THROWS_AS(require("friction", -1e-310, friction_range()), InputError);
  const ModelPtr model = table1_model();
  CHECK_THROWS_AS(model->setProperty(model->getPropertyIndex("friction"), -4.9e-324), InputError);
}

// ---- fuzz_json_inputs loader 7: structured mutations of a valid checkpoint, then the restore of
// `harness triaxial --resume` (tests/fuzz/README.md). Its seeds resume_* are the inputs below.

namespace {

// A small dense pack (lattice, squeezed: contacts from the start) with its walls, 150 steps on.
nlohmann::json saved_scene_state(const plugin::ContactModelMechanical& prototype) {
  engine::Scene scene(prototype, Material{}, Convention::paper);
  experiments::LatticePackConfig lattice;
  lattice.shape = {0.5, 0.25, 0.0063};
  lattice.count = 8;
  lattice.squeeze = 3e-3;
  experiments::build_lattice_pack(scene, lattice);
  scene.initialise(1e-6);
  for (int k = 0; k < 150; ++k) scene.step(1e-6);
  return scene.save_state();
}

// What restoring `edit`ed state says; the scene is left as it was.
std::string scene_refusal(const plugin::ContactModelMechanical& prototype, const nlohmann::json& good,
                          const std::function<void(nlohmann::json&)>& edit) {
  engine::Scene scene(prototype, Material{}, Convention::paper);
  scene.restore_state(good);
  const std::string before = scene.save_state().dump();
  nlohmann::json bad = good;
  edit(bad);
  std::string message = "accepted";
  try {
    scene.restore_state(bad);
  } catch (const InputError& e) {
    message = e.what();
  }
  CHECK(scene.save_state().dump() == before);
  return message;
}

}  // namespace

// fuzz_json_inputs loader 7, within seconds (e.g. "scene": 1): Scene::restore_state refused a
// malformed scene state with engine::EngineError ("the run stopped", exit 1) where a hand-made
// checkpoint is bad input (InputError, exit 2), and a refused archive or material the same way.
TEST_CASE("fuzz regression: a malformed scene state in a checkpoint is refused with InputError") {
  const ModelPtr prototype = library().create_checked_instance();
  const nlohmann::json good = saved_scene_state(*prototype);
  REQUIRE(good.at("contacts").size() > 0);
  auto refused = [&](const std::function<void(nlohmann::json&)>& edit) { return scene_refusal(*prototype, good, edit); };
  CHECK_THAT(refused([](nlohmann::json& s) { s = 1; }), Catch::Contains("checkpoint scene state: must be a JSON object"));
  CHECK_THAT(refused([](nlohmann::json& s) { s["convention"] = 3; }), Catch::Contains("convention must be a string, got 3"));
  CHECK_THAT(refused([](nlohmann::json& s) { s["convention"] = "hertz"; }), Catch::Contains("differs from this scene's"));
  CHECK_THAT(refused([](nlohmann::json& s) { s["bodies"]["position"][0][1] = nullptr; }),
             Catch::Contains("bodies.position[0] must be a number") && Catch::Contains("got null"));
  CHECK_THAT(refused([](nlohmann::json& s) { s["bodies"].erase("torque"); }), Catch::Contains("malformed") && Catch::Contains("torque"));
  CHECK_THAT(refused([](nlohmann::json& s) { s["bodies"]["aspect_ratio"].erase(0); }),
             Catch::Contains("bodies.aspect_ratio must be an array of"));
  CHECK_THAT(refused([](nlohmann::json& s) { s["materials"] = nlohmann::json::array(); }), Catch::Contains("materials must be a non-empty array"));
  // A contact's archive that the model refuses.
  CHECK_THAT(refused([](nlohmann::json& s) { s["contacts"][0]["model"] = "{}"; }),
             Catch::Contains("contacts[0]: the contact model refuses its archive"));
}

// fuzz_json_inputs loader 7 (seeds resume_scene_steps_1e300, resume_contact_a_1e19), UBSan:
// counts and indices were converted with nlohmann's get<integer>, a static_cast that is undefined
// for 1e300 or 1e19 ("1e+300 is outside the range of representable values of type 'unsigned
// long'") and wraps -1 to 2^64 - 1. They must be JSON integers in range.
TEST_CASE("fuzz regression: the counts and indices of a scene state are JSON integers in range") {
  const ModelPtr prototype = library().create_checked_instance();
  const nlohmann::json good = saved_scene_state(*prototype);
  auto refused = [&](const std::function<void(nlohmann::json&)>& edit) { return scene_refusal(*prototype, good, edit); };
  CHECK_THAT(refused([](nlohmann::json& s) { s["steps"] = 1e300; }), Catch::Contains("steps must be an integer") && Catch::Contains("got 1e+300"));
  CHECK_THAT(refused([](nlohmann::json& s) { s["steps"] = -1; }), Catch::Contains("steps must be an integer") && Catch::Contains("got -1"));
  CHECK_THAT(refused([](nlohmann::json& s) { s["steps"] = 150.0; }), Catch::Contains("steps must be an integer"));
  CHECK_THAT(refused([](nlohmann::json& s) { s["contacts"][0]["a"] = 1e19; }), Catch::Contains("contacts[0].a must be an integer in [0, 7]"));
  CHECK_THAT(refused([](nlohmann::json& s) { s["bodies"]["clump"][1] = 2147483647; }),
             Catch::Contains("bodies.clump[1] = 2147483647: this scene has 0 clump templates"));
  CHECK_THAT(refused([](nlohmann::json& s) { s["bodies"]["fixity"][0] = 64; }), Catch::Contains("bodies.fixity[0] must be an integer in [0, 63]"));
  CHECK_THAT(refused([](nlohmann::json& s) { s["unbalanced"][2] = std::numeric_limits<std::uint64_t>::max(); }),
             Catch::Contains("unbalanced[2] (free bodies) must be an integer in [0, 8]"));
  CHECK_THAT(refused([](nlohmann::json& s) { s["contacts"][0]["seen"] = -3; }), Catch::Contains("contacts[0].seen must be an integer"));
}

// fuzz_json_inputs loader 7 (seed resume_contact_pebble_int32_max), UBSan: a contact's pebble
// index 2147483647 was accepted and its key, pebble + 1 (engine/scene.cpp), overflowed an int
// ("signed integer overflow: 2147483647 + 1"). A pebble index is -1 for an exact ellipsoid and one
// of its clump's pebbles otherwise.
TEST_CASE("fuzz regression: a contact's pebble index is one of its body's") {
  const ModelPtr prototype = library().create_checked_instance();
  const nlohmann::json good = saved_scene_state(*prototype);
  auto refused = [&](const std::function<void(nlohmann::json&)>& edit) { return scene_refusal(*prototype, good, edit); };
  CHECK_THAT(refused([](nlohmann::json& s) { s["contacts"][0]["pebble_b"] = 2147483647; }),
             Catch::Contains("contacts[0].pebble_b must be an integer in [-1, 4093]"));
  CHECK_THAT(refused([](nlohmann::json& s) { s["contacts"][0]["pebble_b"] = 0; }),
             Catch::Contains("contacts[0].pebble_b = 0") && Catch::Contains("an exact ellipsoid"));
}

// fuzz_json_inputs loader 7 (seeds resume_contact_duplicated, resume_wall_normal_zero,
// resume_material_density_minus_1, ...): states no run can reach were restored: a contact twice
// (two records for one key), a wall's zero normal, a material of density -1, a non-unit
// quaternion, local damping 1, semi-axes that are not the shape's. Restored is as strict as new.
TEST_CASE("fuzz regression: a restored scene state is as valid as a new one") {
  const ModelPtr prototype = library().create_checked_instance();
  const nlohmann::json good = saved_scene_state(*prototype);
  auto refused = [&](const std::function<void(nlohmann::json&)>& edit) { return scene_refusal(*prototype, good, edit); };
  CHECK_THAT(refused([](nlohmann::json& s) { s["contacts"].push_back(s["contacts"][0]); }), Catch::Contains("repeats the contact"));
  CHECK_THAT(refused([](nlohmann::json& s) { s["walls"][0]["normal"] = {0.0, 0.0, 0.0}; }),
             Catch::Contains("walls[0].normal = (0, 0, 0) must be a unit vector"));
  CHECK_THAT(refused([](nlohmann::json& s) { s["materials"][0]["density"] = -1; }),
             Catch::Contains("materials[0]: density = -1 is out of range"));
  CHECK_THAT(refused([](nlohmann::json& s) { s["bodies"]["orientation"][2][0] = 2.0; }), Catch::Contains("bodies.orientation[2] must be a unit quaternion"));
  CHECK_THAT(refused([](nlohmann::json& s) { s["settings"]["local_damping"] = 1; }), Catch::Contains("settings.local_damping = 1 is out of range"));
  CHECK_THAT(refused([](nlohmann::json& s) { s["bodies"]["semi_axes"][0][0] = 0.0; }), Catch::Contains("bodies.semi_axes[0] = 0 is out of range"));
  CHECK_THAT(refused([](nlohmann::json& s) { s["bodies"]["semi_axes"][0][0] = 0.004; }), Catch::Contains("do not match its shape"));
  CHECK_THAT(refused([](nlohmann::json& s) { s["bodies"]["aspect_ratio"][0] = 7.0; }), Catch::Contains("aspect"));
  CHECK_THAT(refused([](nlohmann::json& s) { s["bodies"]["mass"][0] = 0.0; }), Catch::Contains("bodies.mass[0] = 0 is out of range"));
  CHECK_THAT(refused([](nlohmann::json& s) { s["walls"][0]["servo"]["enabled"] = 1; }), Catch::Contains("walls[0].servo.enabled must be true or false"));
  // The state as saved still restores, to the same state.
  engine::Scene scene(*prototype, Material{}, Convention::paper);
  scene.restore_state(good);
  CHECK(scene.save_state() == good);
}

// The same through the restore of `harness triaxial --resume` with a hand-made checkpoint (valid
// header and checksum): an InputError (exit 2), not engine::EngineError (exit 1).
TEST_CASE("fuzz regression: a resumed checkpoint with a malformed scene is refused as bad input") {
  const ModelPtr prototype = library().create_checked_instance();
  const auto dir = std::filesystem::temp_directory_path() / ("hertzmorph_fuzz_regression_resume_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  experiments::TriaxialConfig c;
  c.kinds = {{"P3", {0.5, 0.25, 0.0063}, 1.0, std::nullopt}};
  c.particles = 8;
  c.boundary = experiments::TriaxialBoundary::walls;
  c.initial_solid_fraction = 0.15;
  c.final_axial_strain = 0.004;
  c.max_stage_steps = 100;
  c.out_dir = dir.string();
  c.vtu = c.plots = c.progress = false;
  c.checkpoint_interval = 0.0;
  c.stop_at_step = 150;
  REQUIRE_FALSE(experiments::run_triaxial(*prototype, c).completed);
  const std::string checkpoint = c.out_dir + "/checkpoint.hmc";
  const nlohmann::json good = io::read_checkpoint(checkpoint);
  nlohmann::json bad = good;
  bad["scene"]["convention"] = 3;
  io::write_checkpoint(checkpoint, bad);
  CHECK_THROWS_WITH(experiments::resume_triaxial(*prototype, c.out_dir, nullptr, 0, false),
                    Catch::Contains("checkpoint scene state: convention must be a string, got 3"));
  bad = good;
  bad["scene"]["steps"] = 1e300;
  io::write_checkpoint(checkpoint, bad);
  CHECK_THROWS_AS(experiments::resume_triaxial(*prototype, c.out_dir, nullptr, 0, false), InputError);
  // The checkpoint as written resumes (stopped at once, as a signal stops it).
  io::write_checkpoint(checkpoint, good);
  const std::atomic<bool> stop{true};
  CHECK_FALSE(experiments::resume_triaxial(*prototype, c.out_dir, &stop, 0, false).completed);
  std::filesystem::remove_all(dir);
}
