// The plugin against its contract, loaded with dlopen exactly as the harness loads it.
#include <catch2/catch.hpp>
#include <cmath>

#include "hertzmorph/ellipsoid.h"
#include "hertzmorph/input_error.h"
#include "host/contact_axes.h"
#include "host/plugin_library.h"

using namespace hertzmorph;
using namespace hertzmorph::plugin;
using host::ModelPtr;

namespace {

const host::PluginLibrary& library() {
  static const host::PluginLibrary loaded(HERTZMORPH_TEST_PLUGIN_PATH);
  return loaded;
}

unsigned index_of(const ContactModelMechanical& model, const char* name) {
  const unsigned index = model.getPropertyIndex(name);
  REQUIRE(index != 0);
  return index;
}

void set(ContactModelMechanical& model, const char* name, const PropertyValue& value) {
  model.setProperty(index_of(model, name), value);
}

double number(const ContactModelMechanical& model, const char* name) {
  return std::get<double>(model.getProperty(index_of(model, name)));
}

// A contact model with Table 1 material, spheres of radius 2 mm set by shape.
ModelPtr table1_model(const ContactModelMechanical& prototype, double damping = 0.0, double friction = 0.3) {
  ModelPtr model = host::make_contact_model(prototype);
  set(*model, "young_modulus_1", 1.0e10);
  set(*model, "young_modulus_2", 1.0e10);
  set(*model, "poisson_ratio_1", 0.3);
  set(*model, "poisson_ratio_2", 0.3);
  set(*model, "friction", friction);
  set(*model, "normal_damping_ratio", damping);
  set(*model, "shear_damping_ratio", damping);
  return model;
}

ContactState sphere_state(double gap, double radius) {
  ContactState state;
  state.gap = gap;
  for (EndGeometry* end : {&state.end1, &state.end2}) {
    end->principal_curvature[0] = 1.0 / radius;
    end->principal_curvature[1] = 1.0 / radius;
  }
  state.effective_mass = 1e-4;
  return state;
}

}  // namespace

TEST_CASE("plugin exports: name, versions, createInstance") {
  const host::PluginLibrary& lib = library();
  CHECK(lib.name() == "contactmodelmechanical3dhertzmorph");
  CHECK(lib.major_version() == kInterfaceMajorVersion);
  CHECK(lib.minor_version() == 0);
  const ModelPtr prototype = lib.create_instance();
  CHECK(prototype->getName() == "hertzmorph");
  CHECK(prototype->getEnergies() == "strain,slip,dashpot");
}

TEST_CASE("properties by name and 1-based index, read-only ones refused") {
  const ModelPtr model = library().create_instance();
  const auto names = split_names(model->getProperties());
  REQUIRE(names.size() == 28);
  CHECK(names.front() == "convention");
  for (unsigned i = 1; i <= names.size(); ++i) CHECK(model->getPropertyIndex(names[i - 1]) == i);
  CHECK(model->getPropertyIndex("no_such_property") == 0);
  for (const char* read_only : {"force", "normal_force", "hertz_force", "effective_radius", "normal_stiffness",
                                "shear_stiffness", "slip", "shear_force"}) {
    INFO(read_only);
    CHECK(model->getPropertyReadOnly(index_of(*model, read_only)));
    CHECK_THROWS_WITH(model->setProperty(index_of(*model, read_only), 1.0), Catch::Contains("read-only"));
  }
  CHECK_FALSE(model->getPropertyReadOnly(index_of(*model, "friction")));
  CHECK_THROWS_WITH(model->getProperty(0), Catch::Contains("property index 0 is unknown"));
  CHECK_THROWS_WITH(model->setProperty(99, 1.0), Catch::Contains("valid range is [1, 28]"));
}

TEST_CASE("set/get round trip of every settable property") {
  const ModelPtr model = library().create_instance();
  set(*model, "convention", std::string("hertz"));
  CHECK(std::get<std::string>(model->getProperty(index_of(*model, "convention"))) == "hertz");
  const std::pair<const char*, double> values[] = {
      {"young_modulus_1", 7e10}, {"poisson_ratio_1", 0.25}, {"young_modulus_2", 2e11}, {"poisson_ratio_2", 0.29},
      {"friction", 0.45},        {"normal_damping_ratio", 0.1}, {"shear_damping_ratio", 0.2}, {"reference_gap", -1e-9},
      {"aspect_ratio_1", 0.5},   {"sphericity_1", 0.25},    {"equivalent_diameter_1", 0.0063}, {"aspect_ratio_2", 0.4},
      {"sphericity_2", 0.16},    {"equivalent_diameter_2", 0.005}};
  for (const auto& [name, value] : values) {
    INFO(name);
    // The return value asks the host to recompute its timestep for stiffness-changing properties.
    const bool timestep_changes = model->setProperty(index_of(*model, name), value);
    CHECK(timestep_changes == (std::string(name) != "friction" && std::string(name) != "reference_gap"));
    CHECK(number(*model, name) == value);
  }
  // PFC's dp_mode numbering; the default is 2 (no shear dashpot while slipping), the article's.
  CHECK(std::get<long long>(model->getProperty(index_of(*model, "dashpot_mode"))) == 2);
  set(*model, "dashpot_mode", 3LL);
  CHECK(std::get<long long>(model->getProperty(index_of(*model, "dashpot_mode"))) == 3);
  CHECK(std::get<std::string>(model->getProperty(index_of(*model, "shear_combination"))) == "mean");
  set(*model, "shear_combination", std::string("pfc"));
  CHECK(std::get<std::string>(model->getProperty(index_of(*model, "shear_combination"))) == "pfc");
  // An integer is accepted where a number is expected.
  set(*model, "young_modulus_1", 5000000000LL);
  CHECK(number(*model, "young_modulus_1") == 5e9);
}

TEST_CASE("bad property values throw naming property, value and range, and change nothing") {
  const ModelPtr model = table1_model(*library().create_instance());
  const std::string before = model->archive();
  struct Bad {
    const char* name;
    PropertyValue value;
    const char* message;
  };
  const Bad bad[] = {
      {"young_modulus_1", -1.0, "young_modulus_1 = -1 is out of range; valid range is (0, inf) Pa"},
      {"young_modulus_2", 0.0, "young_modulus_2 = 0 is out of range"},
      {"poisson_ratio_1", 0.5, "poisson_ratio_1 = 0.5 is out of range; valid range is [0, 0.5)"},
      {"friction", std::nan(""), "friction = nan is not a finite number"},
      {"friction", INFINITY, "friction = inf is not a finite number"},
      {"normal_damping_ratio", 1.5, "normal_damping_ratio = 1.5 is out of range; valid range is [0, 1]"},
      {"aspect_ratio_1", 0.0, "aspect_ratio_1 = 0 is out of range; valid range is (0, 1]"},
      {"sphericity_2", 1.01, "sphericity_2 = 1.01 is out of range"},
      {"equivalent_diameter_1", -0.001, "equivalent_diameter_1 = -0.001 is out of range"},
      {"friction", std::string("high"), "friction expects a number in [0, inf), got a string"},
      {"friction", true, "got a bool"},
      {"convention", std::string("classic"), "convention = 'classic' is unknown; valid values are paper, hertz"},
      {"convention", 1.0, "convention expects a string"},
      {"dashpot_mode", 4LL, "dashpot_mode expects an integer in [0, 3]"},
      {"dashpot_mode", -1LL, "dashpot_mode expects an integer in [0, 3]"},
      {"shear_combination", std::string("harmonic"), "shear_combination expects 'mean'"},
      {"reference_gap", Eigen::Vector3d(1, 2, 3), "reference_gap expects a number"},
  };
  for (const Bad& b : bad) {
    INFO(b.name);
    CHECK_THROWS_WITH(model->setProperty(index_of(*model, b.name), b.value), Catch::Contains(b.message));
    CHECK_THROWS_AS(model->setProperty(index_of(*model, b.name), b.value), std::invalid_argument);
  }
  CHECK(model->archive() == before);
}

TEST_CASE("validate refuses unset materials; checkActivity uses the reference gap") {
  const ModelPtr model = host::make_contact_model(*library().create_instance());
  ContactState state = sphere_state(-1e-6, 2e-3);
  CHECK_THROWS_WITH(model->validate(state, 1e-8), Catch::Contains("young_modulus_1 is not set"));
  const ModelPtr ready = table1_model(*library().create_instance());
  CHECK(ready->validate(state, 1e-8));
  CHECK(ready->checkActivity(0.0));
  CHECK_FALSE(ready->checkActivity(1e-12));
  set(*ready, "reference_gap", 1e-6);
  CHECK(ready->checkActivity(5e-7));
}

TEST_CASE("force-displacement law with host curvatures: two 2 mm spheres, by hand") {
  const ModelPtr model = table1_model(*library().create_instance());
  ContactState state = sphere_state(-4e-6, 2e-3);
  REQUIRE(model->validate(state, 1e-8));
  REQUIRE(model->forceDisplacementLaw(state, 1e-8));
  // R_m = 2 mm (Eq 13), E_e = 5.494505e9 Pa, F = (4/3) E_e sqrt(2e-3) (4e-6)^1.5
  //   = 7.326007e9 * 0.04472136 * 8e-9 = 2.621032 N (paper convention).
  CHECK(number(*model, "effective_radius") == Approx(2e-3));
  CHECK(number(*model, "hertz_force") == Approx(2.621032).epsilon(1e-6));
  CHECK(number(*model, "overlap") == Approx(4e-6));
  // k_n = E_e sqrt(2 R_m delta) = 5.494505e9 * sqrt(1.6e-8) = 5.494505e9 * 1.264911e-4 = 695006.1 N/m
  CHECK(number(*model, "normal_stiffness") == Approx(695006.1).epsilon(1e-6));
  // The timestep stiffness is the tangent dF/d(delta) = 1.5 F / delta = 1.5 * 2.621032 / 4e-6 = 982887 N/m
  // (sqrt(2) k_n under `paper`), with no dashpot here.
  CHECK(model->getEffectiveTranslationalStiffness().normal == Approx(982887).epsilon(1e-6));
  // A dashpot of ratio 0.5 raises it by 1/(sqrt(1.25) - 0.5)^2 = 1/0.618034^2 = 2.618034.
  set(*model, "normal_damping_ratio", 0.5);
  model->forceDisplacementLaw(state, 1e-8);
  CHECK(model->getEffectiveTranslationalStiffness().normal == Approx(982887 * 2.618034).epsilon(1e-6));
  set(*model, "normal_damping_ratio", 0.0);
  // hertz convention: divided by sqrt(2) -> 1.853350 N
  set(*model, "convention", std::string("hertz"));
  model->validate(state, 1e-8);
  model->forceDisplacementLaw(state, 1e-8);
  CHECK(number(*model, "hertz_force") == Approx(1.853350).epsilon(1e-6));
  // Open the contact: inactive, forces reset.
  state.gap = 1e-7;
  CHECK_FALSE(model->forceDisplacementLaw(state, 1e-8));
  CHECK(model->getForce().norm() == 0.0);
  CHECK(model->getEffectiveTranslationalStiffness().normal == 0.0);
  CHECK(model->isOKToDelete());
}

TEST_CASE("curvature from the end's shape at the body-frame point (the article's way)") {
  // A P3 ellipsoid's tip against a flat wall (end 2 has no shape, curvature 0 from the host).
  const ModelPtr model = table1_model(*library().create_instance());
  set(*model, "aspect_ratio_1", 0.5);
  set(*model, "sphericity_1", 0.25);
  set(*model, "equivalent_diameter_1", 0.0063);
  ContactState state;
  state.gap = -2e-6;
  state.end1.has_surface_point = true;
  const SemiAxes axes = semi_axes_eq5({0.5, 0.25, 0.0063});
  state.end1.surface_point_body = {0.0, 0.0, axes.c};
  state.end1.principal_curvature[0] = 1e6;  // deliberately wrong: must be ignored when a shape is set
  REQUIRE(model->validate(state, 1e-8));
  model->forceDisplacementLaw(state, 1e-8);
  // Tip curvatures c/a^2 twice, wall 0: 1/R_m = (1/4)(2c/a^2) -> R_m = 2 a^2 / c = 2.500157 mm.
  CHECK(number(*model, "effective_radius") == Approx(2.0 * axes.a * axes.a / axes.c).epsilon(1e-12));
  CHECK(number(*model, "effective_radius") == Approx(2.500157e-3).epsilon(1e-6));
  // On the equator (a, 0, 0): curvatures 1/a and a/c^2; 1/R_m = (1/4)(1/a + a/c^2).
  state.end1.surface_point_body = {axes.a, 0.0, 0.0};
  model->forceDisplacementLaw(state, 1e-8);
  CHECK(number(*model, "effective_radius") == Approx(4.0 / (1.0 / axes.a + axes.a / (axes.c * axes.c))).epsilon(1e-12));
  // An ellipsoid end needs its body-frame point on the surface; a clear error otherwise, and the
  // model keeps its last results.
  const double before = number(*model, "hertz_force");
  state.end1.surface_point_body = {0.0, 0.0, 10.0 * axes.c};
  CHECK_THROWS_WITH(model->forceDisplacementLaw(state, 1e-8), Catch::Contains("is not on its surface"));
  state.end1.has_surface_point = false;
  CHECK_THROWS_WITH(model->forceDisplacementLaw(state, 1e-8), Catch::Contains("gave no contact point"));
  CHECK(number(*model, "hertz_force") == before);
  // Without a shape the host's curvatures are used: a ball of radius 2.5 mm on the wall.
  set(*model, "equivalent_diameter_1", 0.0);
  state.end1.principal_curvature[0] = 400.0;
  state.end1.principal_curvature[1] = 400.0;
  model->forceDisplacementLaw(state, 1e-8);
  CHECK(number(*model, "effective_radius") == Approx(4.0 / 800.0));
  state.end1.principal_curvature[1] = -500.0;  // negative curvatures would cancel: refused
  CHECK_THROWS_WITH(model->forceDisplacementLaw(state, 1e-8), Catch::Contains("principal curvatures"));
  // Two flat ends have no effective radius: a clear error, not a NaN.
  ModelPtr flat = table1_model(*library().create_instance());
  ContactState walls;
  walls.gap = -1e-6;
  flat->validate(walls, 1e-8);
  CHECK_THROWS_WITH(flat->forceDisplacementLaw(walls, 1e-8), Catch::Contains("two flat ends"));
}

TEST_CASE("shear: increments, Coulomb slip, dashpots opposing the rates") {
  const ModelPtr model = table1_model(*library().create_instance(), 0.0, 0.3);
  ContactState state = sphere_state(-4e-6, 2e-3);
  model->validate(state, 1e-8);
  // F_n = 2.621032 N (above); k_s = 2 G^(2/3)/(2 - nu) [3 (1 - nu) R_m F]^(1/3)
  //   = 2 * 2.454809e6 / 1.7 * (2.1 * 2e-3 * 2.621032)^(1/3) = 2.888011e6 * 0.2224542 = 642450 N/m
  state.relative_translation_increment = {0.0, 1e-8, 0.0};
  model->forceDisplacementLaw(state, 1e-8);
  CHECK(number(*model, "shear_stiffness") == Approx(642450).epsilon(1e-6));
  const Eigen::Vector3d shear = std::get<Eigen::Vector3d>(model->getProperty(index_of(*model, "shear_force")));
  CHECK(shear.y() == Approx(-642450 * 1e-8).epsilon(1e-6));
  CHECK(shear.z() == 0.0);
  CHECK_FALSE(std::get<bool>(model->getProperty(index_of(*model, "slip"))));
  // Push along t until the cap mu F_n = 0.3 * 2.621032 = 0.7863096 N is reached.
  for (int i = 0; i < 200; ++i) {
    state.relative_translation_increment = {0.0, 0.0, 1e-8};
    model->forceDisplacementLaw(state, 1e-8);
  }
  CHECK(std::get<bool>(model->getProperty(index_of(*model, "slip"))));
  CHECK(model->getForce().tail<2>().norm() == Approx(0.7863096).epsilon(1e-6));
  CHECK(model->getForce().z() < 0.0);  // opposes end 2's motion along +t

  // Dashpots: C_n = 2 beta sqrt(m* k_n) = 2 * 0.1 * sqrt(1e-4 * 695006.1) = 0.2 * 8.336703 = 1.667341 N s/m;
  // closing at 1e-8 m per 1e-8 s = 1 m/s gives +1.667341 N (compressive).
  const ModelPtr damped = table1_model(*library().create_instance(), 0.1, 0.3);
  ContactState closing = sphere_state(-4e-6, 2e-3);
  closing.relative_translation_increment = {-1e-8, 0.0, 0.0};
  damped->validate(closing, 1e-8);
  damped->forceDisplacementLaw(closing, 1e-8);
  CHECK(number(*damped, "normal_dashpot_force") == Approx(1.667341).epsilon(1e-6));
  CHECK(number(*damped, "normal_force") == Approx(2.621032 + 1.667341).epsilon(1e-6));
  // Fast opening with dashpot_mode 1: the total normal force is clamped at zero, never tensile.
  set(*damped, "dashpot_mode", 1LL);
  closing.relative_translation_increment = {1e-6, 0.0, 0.0};  // 100 m/s opening
  damped->forceDisplacementLaw(closing, 1e-8);
  CHECK(number(*damped, "normal_force") == Approx(0.0).margin(1e-12));
  // The shear dashpot opposes the shear rate: C_s = 2 beta sqrt(m* k_s) = 0.2 sqrt(1e-4 * 642450)
  // = 0.2 * 8.015298 = 1.603060 N s/m; moving +s at 2 m/s gives -3.206119 N along s.
  closing.relative_translation_increment = {0.0, 2e-8, 0.0};
  set(*damped, "dashpot_mode", 0LL);
  damped->forceDisplacementLaw(closing, 1e-8);
  const Eigen::Vector3d shear_dashpot =
      std::get<Eigen::Vector3d>(damped->getProperty(index_of(*damped, "shear_dashpot_force")));
  CHECK(shear_dashpot.y() == Approx(-3.206119).epsilon(1e-6));
  CHECK(shear_dashpot.z() == 0.0);
  // dt <= 0 with dashpots is refused; so are a non-finite increment and a missing effective mass.
  CHECK_THROWS_WITH(damped->forceDisplacementLaw(closing, 0.0), Catch::Contains("timestep = 0"));
  closing.relative_translation_increment = {0.0, std::nan(""), 0.0};
  CHECK_THROWS_WITH(damped->forceDisplacementLaw(closing, 1e-8), Catch::Contains("is not finite"));
  closing.relative_translation_increment = {0.0, 0.0, 0.0};
  closing.effective_mass = 0.0;
  CHECK_THROWS_WITH(damped->forceDisplacementLaw(closing, 1e-8), Catch::Contains("effective_mass = 0"));
  // Non-finite gaps and curvatures are refused by name; a failed call changes nothing.
  closing.effective_mass = 1e-4;
  const std::string before = damped->archive();
  const double hertz_before = number(*damped, "hertz_force");
  closing.gap = std::nan("");
  CHECK_THROWS_WITH(damped->forceDisplacementLaw(closing, 1e-8), Catch::Contains("gap = nan is not a finite number"));
  closing.gap = -INFINITY;
  CHECK_THROWS_WITH(damped->forceDisplacementLaw(closing, 1e-8), Catch::Contains("gap = -inf"));
  closing.gap = -1e-6;
  closing.end1.principal_curvature[0] = std::nan("");
  CHECK_THROWS_WITH(damped->forceDisplacementLaw(closing, 1e-8), Catch::Contains("principal curvatures"));
  CHECK(damped->archive() == before);
  CHECK(number(*damped, "hertz_force") == hertz_before);
}

TEST_CASE("energies: storage only when tracking, strain and dashpot by hand") {
  const ModelPtr model = table1_model(*library().create_instance(), 0.1, 0.3);
  ContactState state = sphere_state(-4e-6, 2e-3);
  state.relative_translation_increment = {-1e-8, 0.0, 0.0};
  model->validate(state, 1e-8);
  model->forceDisplacementLaw(state, 1e-8);
  CHECK(model->getEnergy(1) == 0.0);  // not tracking: nothing stored
  CHECK(model->archive().find("energies") == std::string::npos);
  state.energy_tracking = true;
  model->forceDisplacementLaw(state, 1e-8);
  // strain = (2/5) F delta = 0.4 * 2.621032 * 4e-6 = 4.193651e-6 J
  CHECK(model->getEnergy(1) == Approx(4.193651e-6).epsilon(1e-6));
  // dashpot dissipation = C_n v^2 dt = 1.667341 * 1 * 1e-8 J
  CHECK(model->getEnergy(3) == Approx(1.667341e-8).epsilon(1e-6));
  CHECK_FALSE(model->getEnergyAccumulate(1));
  CHECK(model->getEnergyAccumulate(2));
  CHECK(model->getEnergyAccumulate(3));
  CHECK_THROWS_WITH(model->getEnergy(4), Catch::Contains("energy index 4"));

  // Slip: with the shear force at the cap mu F_n = 0.7863096 N, a further increment du along t
  // slips almost entirely and dissipates about mu F_n du.
  const ModelPtr sliding = table1_model(*library().create_instance(), 0.0, 0.3);
  ContactState shear = sphere_state(-4e-6, 2e-3);
  shear.energy_tracking = true;
  sliding->validate(shear, 1e-8);
  shear.relative_translation_increment = {0.0, 0.0, 2e-6};  // k_s du = 1.28 N > cap: slips at once
  sliding->forceDisplacementLaw(shear, 1e-8);
  const double first_slip = sliding->getEnergy(2);
  // Elastic part: 0.7863096 / 642450 = 1.22392e-6 m, slip part 0.77608e-6 m at a mean force
  // (0 + 0.7863096)/2: 0.5 * 0.7863096 * 0.77608e-6 = 3.05123e-7 J.
  CHECK(first_slip == Approx(3.05123e-7).epsilon(1e-4));
  shear.relative_translation_increment = {0.0, 0.0, 1e-6};
  sliding->forceDisplacementLaw(shear, 1e-8);
  CHECK(sliding->getEnergy(2) - first_slip == Approx(0.7863096e-6).epsilon(1e-6));
}

TEST_CASE("archive and restore round trip; bad archives refused with the model unchanged") {
  const ModelPtr model = table1_model(*library().create_instance(), 0.05, 0.4);
  set(*model, "convention", std::string("hertz"));
  set(*model, "aspect_ratio_2", 0.5);
  set(*model, "sphericity_2", 0.25);
  set(*model, "equivalent_diameter_2", 0.0063);
  ContactState state = sphere_state(-4e-6, 2e-3);
  state.end2.has_surface_point = true;
  state.end2.surface_point_body = {0.0, 0.0, semi_axes_eq5({0.5, 0.25, 0.0063}).c};
  state.relative_translation_increment = {0.0, 2e-8, -1e-8};
  state.energy_tracking = true;
  model->validate(state, 1e-8);
  model->forceDisplacementLaw(state, 1e-8);
  const std::string saved = model->archive();

  const ModelPtr restored = library().create_instance();
  restored->restore(saved);
  CHECK(restored->archive() == saved);
  CHECK(std::get<std::string>(restored->getProperty(index_of(*restored, "convention"))) == "hertz");
  CHECK(std::get<Eigen::Vector3d>(restored->getProperty(index_of(*restored, "shear_force"))) ==
        std::get<Eigen::Vector3d>(model->getProperty(index_of(*model, "shear_force"))));
  // The restored contact continues exactly like the original.
  model->forceDisplacementLaw(state, 1e-8);
  restored->forceDisplacementLaw(state, 1e-8);
  CHECK(restored->getForce() == model->getForce());

  const std::string unchanged = restored->archive();
  for (const std::string& bad : {std::string("not json"), saved.substr(0, saved.size() / 2), std::string("{}"),
                                 std::string(R"({"model":"hertzmorph","archive_version":99})"),
                                 std::string(R"({"model":"linear","archive_version":1})")}) {
    INFO(bad);
    CHECK_THROWS_AS(restored->restore(bad), InputError);
    CHECK(restored->archive() == unchanged);
  }
  std::string wrong_value = saved;
  const auto at = wrong_value.find("\"friction\":");
  REQUIRE(at != std::string::npos);
  wrong_value.replace(at, std::string("\"friction\":0.4").size(), "\"friction\":-3.0");
  CHECK_THROWS_WITH(restored->restore(wrong_value), Catch::Contains("friction = -3"));
  CHECK(restored->archive() == unchanged);
  // A partial archive, or a non-integer version, is refused too.
  CHECK_THROWS_WITH(restored->restore(R"({"model":"hertzmorph","archive_version":1,"properties":{},"history":{}})"),
                    Catch::Contains("lacks property 'convention'"));
  std::string fractional = saved;
  fractional.replace(fractional.find("\"archive_version\":2"), std::string("\"archive_version\":2").size(),
                     "\"archive_version\":1.5");
  CHECK_THROWS_WITH(restored->restore(fractional), Catch::Contains("archive_version must be an integer"));
  CHECK(restored->archive() == unchanged);

  // A version 1 archive (before PFC's dashpot numbering): no shear_combination (it restores as
  // "mean"), and its dashpot_mode 0 / 1 were what PFC calls 2 / 3.
  std::string version_1 = saved;
  version_1.replace(version_1.find("\"archive_version\":2"), std::string("\"archive_version\":2").size(),
                    "\"archive_version\":1");
  version_1.replace(version_1.find("\"dashpot_mode\":2"), std::string("\"dashpot_mode\":2").size(),
                    "\"dashpot_mode\":1");
  version_1.replace(version_1.find(",\"shear_combination\":\"mean\""), std::string(",\"shear_combination\":\"mean\"").size(), "");
  const ModelPtr old = library().create_instance();
  old->restore(version_1);
  CHECK(std::get<long long>(old->getProperty(index_of(*old, "dashpot_mode"))) == 3);
  CHECK(std::get<std::string>(old->getProperty(index_of(*old, "shear_combination"))) == "mean");
}

TEST_CASE("clone and copy: properties travel, history does not") {
  const ModelPtr prototype = table1_model(*library().create_instance(), 0.0, 0.25);
  ContactState state = sphere_state(-4e-6, 2e-3);
  state.relative_translation_increment = {0.0, 1e-8, 0.0};
  prototype->validate(state, 1e-8);
  prototype->forceDisplacementLaw(state, 1e-8);
  const ModelPtr contact = host::make_contact_model(*prototype);
  CHECK(number(*contact, "friction") == 0.25);
  CHECK(number(*contact, "young_modulus_2") == 1e10);
  CHECK(contact->getForce().norm() == 0.0);
}

TEST_CASE("propagateStateInformation turns the old shear force into the new axes, adds it and zeroes the old") {
  // A contact with shear force +k_s 1e-8 along s, and energies tracked.
  const auto sheared_model = [] {
    ModelPtr model = table1_model(*library().create_instance());
    ContactState state = sphere_state(-4e-6, 2e-3);
    state.relative_translation_increment = {0.0, -1e-8, 0.0};
    state.energy_tracking = true;
    model->validate(state, 1e-8);
    model->forceDisplacementLaw(state, 1e-8);
    return model;
  };
  const auto shear_of = [](const ContactModelMechanical& model) {
    return std::get<Eigen::Vector3d>(model.getProperty(index_of(model, "shear_force")));
  };
  ModelPtr old_model = sheared_model();
  const double magnitude = old_model->getForce().y();
  REQUIRE(magnitude > 0.0);
  const double old_strain = old_model->getEnergy(1);
  REQUIRE(old_strain > 0.0);

  // Old axes: n = x, s = y, t = z. New normal n' = y (a quarter turn about z): the old s = y
  // turns into -x. The new axes' s' = -x, t' = z, so the force is +magnitude along s'.
  LocalAxes old_axes;  // defaults: x, y, z
  LocalAxes new_axes{{0.0, 1.0, 0.0}, {-1.0, 0.0, 0.0}, {0.0, 0.0, 1.0}};
  ModelPtr new_model = table1_model(*library().create_instance());
  new_model->propagateStateInformation(*old_model, old_axes, new_axes);
  CHECK(shear_of(*new_model).y() == Approx(magnitude));
  CHECK(shear_of(*new_model).z() == Approx(0.0).margin(1e-15));
  // PFC's semantics: the old model's shear force and energies are zeroed, the new one has them.
  CHECK(shear_of(*old_model).norm() == 0.0);
  CHECK(old_model->getEnergy(1) == 0.0);
  CHECK(new_model->getEnergy(1) == old_strain);
  // A second hand-over ADDS: another old contact with the same force, same axes, doubles it.
  ModelPtr second_old = sheared_model();
  new_model->propagateStateInformation(*second_old, old_axes, new_axes);
  CHECK(shear_of(*new_model).y() == Approx(2.0 * magnitude));
  CHECK(new_model->getEnergy(1) == Approx(2.0 * old_strain));

  // Same normal turn, new in-plane axes rotated by 30 degrees: components (cos 30, -sin 30).
  const double angle = kPi / 6.0;
  LocalAxes tilted;
  tilted.normal = {0.0, 1.0, 0.0};
  tilted.shear_s = Eigen::Vector3d(-std::cos(angle), 0.0, std::sin(angle));
  tilted.shear_t = tilted.normal.cross(tilted.shear_s);
  old_model = sheared_model();
  new_model = table1_model(*library().create_instance());
  new_model->propagateStateInformation(*old_model, old_axes, tilted);
  CHECK(shear_of(*new_model).y() == Approx(magnitude * std::cos(angle)));
  CHECK(shear_of(*new_model).z() == Approx(-magnitude * std::sin(angle)));
  CHECK(shear_of(*new_model).tail<2>().norm() == Approx(magnitude));

  // Antiparallel normals (the contact flipped): a half turn about an axis normal to the old
  // normal; the shear vector keeps its magnitude and stays in the new shear plane.
  LocalAxes flipped{{-1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, -1.0}};
  old_model = sheared_model();
  new_model = table1_model(*library().create_instance());
  new_model->propagateStateInformation(*old_model, old_axes, flipped);
  CHECK(shear_of(*new_model).tail<2>().norm() == Approx(magnitude));
  // Axes that are not orthonormal, or NaN, are refused, and neither model changes.
  old_model = sheared_model();
  LocalAxes broken{{std::nan(""), 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}};
  CHECK_THROWS_WITH(new_model->propagateStateInformation(*old_model, old_axes, broken),
                    Catch::Contains("not finite orthonormal"));
  CHECK(shear_of(*old_model).y() == Approx(magnitude));
}

TEST_CASE("dashpot modes 0-3 as PFC's dp_mode, and the pfc shear combination for two materials") {
  // A slipping contact (friction 0.001: the trial 642450 N/m x 2e-8 m = 0.0128 N exceeds 0.001 x 2.621 N)
  // with shear dashpots: modes 0 and 1 keep the shear dashpot while
  // slipping, modes 2 (the default) and 3 drop it. C_s = 2 beta sqrt(m* k_s) with k_s = 642450 N/m (the
  // sphere case above), beta 0.1, m* 1e-4: 1.603060 N s/m; at 2 m/s along s: -3.206119 N.
  for (long long mode : {0LL, 1LL, 2LL, 3LL}) {
    INFO("dashpot_mode " << mode);
    const ModelPtr model = table1_model(*library().create_instance(), 0.1, 0.001);
    set(*model, "dashpot_mode", mode);
    ContactState state = sphere_state(-4e-6, 2e-3);
    state.relative_translation_increment = {0.0, 2e-8, 0.0};
    model->validate(state, 1e-8);
    model->forceDisplacementLaw(state, 1e-8);
    REQUIRE(model->isSliding());
    const double dashpot_s =
        std::get<Eigen::Vector3d>(model->getProperty(index_of(*model, "shear_dashpot_force"))).y();
    if (mode < 2) CHECK(dashpot_s == Approx(-3.206119).epsilon(1e-6));
    else CHECK(dashpot_s == 0.0);
  }
  // Two materials, rock (10 GPa, 0.3) on steel (200 GPa, 0.25): Eq 21's prefactor
  // P = 2 G^(2/3) (3 (1 - nu))^(1/3) / (2 - nu) with Eq 22's means (G 4.1923077e10, nu 0.275) is
  // 1.8128537e7, with PFC's rule (G 7.3394495e9, nu 0.29770642; tests/test_force_law.cpp) 5.6883264e6:
  // the same contact's k_s differs by the ratio 0.31377747, and the normal force not at all.
  double shear_stiffness[2], normal_force[2];
  int i = 0;
  for (const char* rule : {"mean", "pfc"}) {
    const ModelPtr model = table1_model(*library().create_instance());
    set(*model, "young_modulus_2", 2e11);
    set(*model, "poisson_ratio_2", 0.25);
    set(*model, "shear_combination", std::string(rule));
    ContactState state = sphere_state(-4e-6, 2e-3);
    model->validate(state, 1e-8);
    model->forceDisplacementLaw(state, 1e-8);
    shear_stiffness[i] = number(*model, "shear_stiffness");
    normal_force[i++] = number(*model, "hertz_force");
  }
  CHECK(shear_stiffness[1] / shear_stiffness[0] == Approx(0.31377747).epsilon(1e-7));
  CHECK(normal_force[1] == normal_force[0]);
}

TEST_CASE("can_fail false (PFC's solve elastic): the shear spring without the Coulomb cap") {
  // The sliding case above: friction 0.001 caps |F_s| at 0.001 x 2.621 N; without failure the
  // spring gives k_s du = 642450 N/m x 2e-8 m = 0.012849 N and nothing slips.
  const ModelPtr model = table1_model(*library().create_instance(), 0.0, 0.001);
  ContactState state = sphere_state(-4e-6, 2e-3);
  state.relative_translation_increment = {0.0, 2e-8, 0.0};
  state.can_fail = false;
  model->validate(state, 1e-8);
  model->forceDisplacementLaw(state, 1e-8);
  CHECK(!model->isSliding());
  CHECK(model->getForce().y() == Approx(-0.012849).epsilon(1e-4));
  state.can_fail = true;  // failure allowed again: the next step caps it
  state.relative_translation_increment.setZero();
  model->forceDisplacementLaw(state, 1e-8);
  CHECK(model->isSliding());
  CHECK(model->getForce().tail<2>().norm() == Approx(0.001 * 2.621032).epsilon(1e-5));
}

TEST_CASE("setForce sets the shear history and moves the reference gap to give the normal force") {
  ModelPtr model = table1_model(*library().create_instance());
  ContactState state = sphere_state(-4e-6, 2e-3);
  model->validate(state, 1e-8);
  model->forceDisplacementLaw(state, 1e-8);
  // Spheres of radius 2 mm: R_m = 2 mm (Eq 13), E_e = 1e10 / (2 (1 - 0.09)) = 5.494505e9 Pa, paper
  // convention F = (4/3) E_e sqrt(R_m) delta^1.5. A force of 1 N needs
  // delta = (1 / (4/3 * 5.494505e9 * sqrt(2e-3)))^(2/3) = (1 / 3.276290e8)^(2/3) = 2.104158e-6 m, so at
  // gap -4e-6 m the reference gap becomes -4e-6 + 2.104158e-6 = -1.895842e-6 m.
  model->setForce(Eigen::Vector3d(1.0, 0.1, -0.2), -4e-6);  // |F_s| 0.224 N < 0.3 x 1 N
  CHECK(number(*model, "reference_gap") == Approx(-1.895842e-6).epsilon(1e-6));
  CHECK(model->getActivityDistance() == Approx(-1.895842e-6).epsilon(1e-6));
  CHECK(model->getForce().x() == 1.0);
  CHECK(model->getForce().y() == 0.1);
  CHECK(model->getForce().z() == -0.2);
  // The next step at the same gap gives the same normal force and builds on the shear history.
  model->forceDisplacementLaw(state, 1e-8);
  CHECK(model->getForce().x() == Approx(1.0).epsilon(1e-9));
  CHECK(model->getForce().y() == Approx(0.1).epsilon(1e-12));
  CHECK(!model->isSliding());
  CHECK_THROWS_WITH(model->setForce(Eigen::Vector3d(std::nan(""), 0, 0), -4e-6), Catch::Contains("not finite"));
}

TEST_CASE("host axes transport keeps the frame orthonormal and turns minimally") {
  plugin::LocalAxes axes = host::initial_axes({0.0, 0.0, 1.0});
  CHECK(std::abs(axes.normal.dot(axes.shear_s)) < 1e-15);
  const Eigen::Vector3d tilted = Eigen::Vector3d(0.01, 0.0, 1.0).normalized();
  const plugin::LocalAxes next = host::transport_axes(axes, tilted);
  CHECK(next.normal.dot(next.shear_s) == Approx(0.0).margin(1e-15));
  CHECK(next.shear_t.norm() == Approx(1.0));
  CHECK(next.shear_s.dot(axes.shear_s) == Approx(1.0).epsilon(1e-4));  // barely turned
}

TEST_CASE("the host refuses a library that is not a contact-model plugin") {
  CHECK_THROWS_AS(host::PluginLibrary("/nonexistent/contactmodel.so"), host::PluginError);
  // A real shared library without the entry points (built by tests/CMakeLists.txt).
  CHECK_THROWS_WITH(host::PluginLibrary(HERTZMORPH_TEST_NOT_A_PLUGIN_PATH), Catch::Contains("does not export"));
}
