// The host runs PFC's contact lifecycle: the order of the model calls for creation, a property
// change, a new run of cycles and deletion; contacts inheriting their ends' materials (a mixed
// pair against a hand calculation); the hand-over of a contact's state when its axes are replaced.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "engine/scene.h"
#include "hertzmorph/rotation.h"
#include "host/plugin_library.h"

using namespace hertzmorph;

namespace {

const host::PluginLibrary& library() {
  static const host::PluginLibrary loaded(HERTZMORPH_TEST_PLUGIN_PATH);
  return loaded;
}

Material material(double young, double poisson, double density, double friction, double damping = 0.0) {
  Material m;
  m.young_modulus = young;
  m.poisson_ratio = poisson;
  m.density = density;
  m.friction = friction;
  m.normal_damping_ratio = damping;
  m.shear_damping_ratio = damping;
  return m;
}

double property(const engine::ContactRecord& c, const char* name) {
  const unsigned index = c.model->getPropertyIndex(name);
  REQUIRE(index != 0);
  return std::get<double>(c.model->getProperty(index));
}

// The recording plugin's log, runs of the same call collapsed into one ("clone,copy,setProperty,...").
std::vector<std::string> collapsed_calls(const host::PluginLibrary& library) {
  using Recorded = const char* (*)();
  const auto recorded = reinterpret_cast<Recorded>(library.symbol("recordedCalls"));
  REQUIRE(recorded != nullptr);
  std::vector<std::string> calls;
  for (const std::string& call : plugin::split_names(recorded()))
    if (calls.empty() || calls.back() != call) calls.push_back(call);
  return calls;
}

}  // namespace

TEST_CASE("the host calls the model in PFC's order: creation, property change, new cycles, deletion") {
  const host::PluginLibrary recording(HERTZMORPH_TEST_RECORDING_PLUGIN_PATH);
  // Its extra entry points, from the loaded library itself (the host loads a private copy, so a
  // second dlopen of the file would be another library with another record).
  const auto clear = reinterpret_cast<void (*)()>(recording.symbol("clearRecordedCalls"));
  REQUIRE(clear != nullptr);
  {
    const host::ModelPtr prototype = recording.create_instance();
    clear();
    engine::Scene scene(*prototype, material(1e10, 0.3, 2500, 0.3), Convention::paper);
    // Two spheres of radius 1 mm, 2 um apart, closing at 0.1 m/s; no gravity, no damping.
    const ShapeParameters sphere{1.0, 1.0, 0.002};
    scene.bodies.add(sphere, 2500.0, Eigen::Vector3d::Zero());
    const std::size_t b = scene.bodies.add(sphere, 2500.0, Eigen::Vector3d(0.0, 0.0, 0.002 + 2e-6));
    scene.bodies.velocity[b] = Eigen::Vector3d(0.0, 0.0, -0.1);
    const double dt = 1e-7;
    scene.initialise(dt);  // the contact is created here (inside the detection margin), still open
    // Creation and the first law calls: run until the contact has been active for 20 steps.
    int active_steps = 0;
    for (int step = 0; step < 1000 && active_steps < 20; ++step) {
      scene.step(dt);
      if (scene.active_contacts() == 1) ++active_steps;
    }
    REQUIRE(active_steps == 20);
    scene.set_particle_friction(0.2);  // this model's setProperty asks for a validate
    for (int step = 0; step < 5; ++step) scene.step(dt);
    scene.begin_cycles();  // a new run of cycles
    for (int step = 0; step < 5; ++step) scene.step(dt);
    // Until the bodies have parted beyond the detection margin and the contact is deleted.
    for (int step = 0; step < 100000 && !scene.contacts().empty(); ++step) scene.step(dt);
    REQUIRE(scene.contacts().empty());
    const std::vector<std::string> expected = {
        "clone", "copy", "setProperty",            // creation: clone + copy of the prototype, its ends' properties
        "validate",                                // before the first law call, with the contact's state
        "forceDisplacementLaw",                    // every step once the gap closes
        "setProperty", "validate",                 // a property change that asked for it
        "forceDisplacementLaw", "validate",        // a new run of cycles
        "forceDisplacementLaw",
        "resetForcesAndMoments",                   // inactive (apart, inside the margin)
        "isOKToDelete", "resetForcesAndMoments",   // deletion: asked, retired, freed
        "destroy"};
    CHECK(collapsed_calls(recording) == expected);
  }
}

TEST_CASE("a mixed pair: each end's material and shape, the force against a hand calculation") {
  // A P5 ellipsoid (material B) standing on its tip at the origin, long axis along z, under a
  // P1 sphere (material A); both held; overlap 5 um, frictionless approach, no damping.
  const host::ModelPtr prototype = library().create_instance();
  const Material rock = material(1e10, 0.3, 2500, 0.3, 0.02);   // material A (the scene's own)
  const Material glass = material(7e10, 0.22, 2650, 0.5, 0.06);  // material B
  engine::Scene scene(*prototype, rock, Convention::paper);
  const std::uint32_t b_index = scene.add_material(glass);
  // P5: Omega 0.33, S 0.11, D_e 6.3 mm; Eq 5: c = (D_e^3 / (8 S))^(1/3) = 6.3e-3 / 0.88^(1/3)
  //   = 6.3e-3 / 0.9582840 = 6.574252e-3 m, a = 0.33 c = 2.169503e-3 m, b = (0.11/0.33) c = 2.191417e-3 m.
  const ShapeParameters p5{0.33, 0.11, 0.0063}, p1{1.0, 1.0, 0.0063};
  const std::size_t lower = scene.bodies.add(p5, glass.density, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), b_index);
  const double c = 6.3e-3 / std::cbrt(0.88), radius = 3.15e-3, overlap = 5e-6;
  const std::size_t upper = scene.bodies.add(p1, rock.density, Eigen::Vector3d(0.0, 0.0, c + radius - overlap));
  scene.bodies.fix(lower, engine::kFixAll);
  scene.bodies.fix(upper, engine::kFixAll);
  scene.initialise(1e-8);
  REQUIRE(scene.contacts().size() == 1);
  const engine::ContactRecord& contact = scene.contacts().front();
  // The ends' inheritance: E, nu of each; friction the smaller (0.3); damping the mean (0.04).
  CHECK(property(contact, "young_modulus_1") == 7e10);
  CHECK(property(contact, "poisson_ratio_1") == 0.22);
  CHECK(property(contact, "young_modulus_2") == 1e10);
  CHECK(property(contact, "friction") == 0.3);
  CHECK(property(contact, "normal_damping_ratio") == Approx(0.04));
  CHECK(property(contact, "equivalent_diameter_1") == 0.0063);
  CHECK(property(contact, "aspect_ratio_1") == 0.33);
  // Eq 14: 1/E_e = (1 - 0.22^2)/7e10 + (1 - 0.3^2)/1e10 = 1.3594286e-11 + 9.1e-11 = 1.0459429e-10
  //   -> E_e = 9.560752e9 Pa.
  // Eq 13: the P5 tip's curvature sum c/a^2 + c/b^2 = 6.574252e-3 (1/2.169503e-3^2 + 1/2.191417e-3^2)
  //   = 1396.773 + 1368.977 = 2765.750 1/m; the sphere's 2/R = 634.9206 1/m; R_m = 4 / 3400.671 = 1.176239e-3 m.
  // Eq 15 (paper): F = (4/3) E_e sqrt(R_m) delta^1.5 = 1.274767e10 * 0.03429633 * 1.118034e-8 = 4.888026 N.
  const double a_axis = 0.33 * c, b_axis = c / 3.0;
  const double curvature_sum = c / (a_axis * a_axis) + c / (b_axis * b_axis) + 2.0 / radius;
  const double e_e = 1.0 / ((1.0 - 0.22 * 0.22) / 7e10 + (1.0 - 0.09) / 1e10);
  const double expected = 4.0 / 3.0 * e_e * std::sqrt(4.0 / curvature_sum) * std::pow(overlap, 1.5);
  CHECK(expected == Approx(4.888026).epsilon(1e-6));
  CHECK(property(contact, "effective_radius") == Approx(1.176239e-3).epsilon(1e-6));
  CHECK(scene.contact_samples().front().normal_force == Approx(expected).epsilon(1e-6));
  // The same pair with one material (the rock for both) gives 5.494505e9 / 9.560752e9 of it.
  engine::Scene one(*prototype, rock, Convention::paper);
  one.bodies.add(p5, rock.density, Eigen::Vector3d::Zero());
  one.bodies.add(p1, rock.density, Eigen::Vector3d(0.0, 0.0, c + radius - overlap));
  one.bodies.fix(0, engine::kFixAll);
  one.bodies.fix(1, engine::kFixAll);
  one.initialise(1e-8);
  CHECK(one.contact_samples().front().normal_force / scene.contact_samples().front().normal_force ==
        Approx(5.494505e9 / 9.560752e9).epsilon(1e-6));
}

TEST_CASE("replacing a contact's axes hands its state to a new model (PFC's propagateStateInformation)") {
  // Two held spheres (radius 2 mm) overlapping 4 um; the upper one is dragged along x for 10 steps
  // at 0.05 m/s, building a shear force, then stops. Moved in one step a quarter turn around the
  // lower one (same overlap), the contact's normal jumps by 90 degrees: the host replaces the axes,
  // and the new model holds the old shear force turned by the minimal rotation between the normals.
  const host::ModelPtr prototype = library().create_instance();
  engine::Scene scene(*prototype, material(1e10, 0.3, 2500, 0.3), Convention::paper);
  const ShapeParameters sphere{1.0, 1.0, 0.004};
  const double distance = 0.004 - 4e-6, dt = 1e-8;
  scene.bodies.add(sphere, 2500.0, Eigen::Vector3d::Zero());
  scene.bodies.add(sphere, 2500.0, Eigen::Vector3d(0.0, 0.0, distance));
  scene.bodies.fix(0, engine::kFixAll);
  scene.bodies.fix(1, engine::kFixAll, Eigen::Vector3d(0.05, 0.0, 0.0));
  scene.initialise(dt);
  for (int step = 0; step < 10; ++step) scene.step(dt);
  scene.bodies.prescribed_velocity[1].setZero();
  scene.step(dt);
  REQUIRE(scene.contacts().size() == 1);
  const engine::ContactSample before = scene.contact_samples().front();
  const Eigen::Vector3d shear_before = before.force - before.normal_force * before.normal;
  REQUIRE(shear_before.norm() > 1e-3);
  REQUIRE(scene.axes_replacements() == 0);

  // A quarter turn about y: the new normal is the old one turned to +x (nearly: the drag moved it).
  const Eigen::Vector3d centre = scene.bodies.position[1];
  scene.bodies.position[1] = Eigen::AngleAxisd(0.5 * kPi, Eigen::Vector3d::UnitY()) * centre;
  scene.step(dt);
  CHECK(scene.axes_replacements() == 1);
  const engine::ContactSample after = scene.contact_samples().front();
  const Eigen::Vector3d shear_after = after.force - after.normal_force * after.normal;
  const Eigen::Vector3d turned = rotate_between(before.normal, after.normal, shear_before);
  CHECK(after.normal.dot(before.normal) == Approx(0.0).margin(1e-3));
  CHECK(after.normal_force == Approx(before.normal_force).epsilon(1e-9));
  CHECK((shear_after - turned).norm() == Approx(0.0).margin(1e-12 * shear_before.norm()));
  // The hand-over did not lose or double it: one contact, the same magnitude.
  CHECK(scene.contacts().size() == 1);
  CHECK(shear_after.norm() == Approx(shear_before.norm()).epsilon(1e-12));
}
