// Triaxial compression: the sample-scale measures against hand calculations, a small test to a
// short strain (the issue's acceptance criteria), and checkpoints (bit-for-bit resume, refusal
// of damaged files). Over 600 lines on purpose: the cases share the small sample built once here.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <iostream>
#include <sstream>
#include <unistd.h>

#include "scratch_directory.h"
#include "analysis/micromechanics.h"
#include "experiments/campaign.h"
#include "experiments/lattice_pack.h"
#include "experiments/random_pack.h"
#include "experiments/triaxial.h"
#include "hertzmorph/input_error.h"
#include "host/plugin_library.h"
#include "io/checkpoint.h"

using namespace hertzmorph;

namespace {

const host::PluginLibrary& library() {
  static const host::PluginLibrary lib(HERTZMORPH_TEST_PLUGIN_PATH);
  return lib;
}

engine::ContactSample pair(int a, int b, Eigen::Vector3d normal, double force, double radius = 0.0, double overlap = 0.0) {
  engine::ContactSample c;
  c.a = a;
  c.b = b;
  c.normal = normal.normalized();
  c.normal_force = force;
  c.force = force * c.normal;
  c.effective_radius = radius;
  c.overlap = overlap;
  return c;
}

std::string temp_dir(const std::string& name) { return testing::scratch_directory("hertzmorph_test_" + name); }

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("fabric tensor (Eq 27) and its x-z anisotropy (Eqs 28-29) by hand") {
  // Normals along z and x: F = diag(1/2, 0, 1/2); theta = 0 and 90 deg: cos 2theta = +1, -1 -> Delta = 0.
  std::vector<engine::ContactSample> c = {pair(0, 1, {0, 0, 1}, 1.0), pair(1, 2, {1, 0, 0}, 1.0)};
  const Eigen::Matrix3d f = analysis::fabric_tensor(c);
  CHECK(f(0, 0) == Approx(0.5));
  CHECK(f(2, 2) == Approx(0.5));
  CHECK(f(1, 1) == Approx(0.0).margin(1e-15));
  CHECK(f.trace() == Approx(1.0));
  CHECK(analysis::fabric_anisotropy_xz(c) == Approx(0.0).margin(1e-15));
  // All vertical: Delta = 1. At 45 deg in x-z: cos 2theta = 0, sin 2theta = 1 -> Delta = 1 too.
  CHECK(analysis::fabric_anisotropy_xz({pair(0, 1, {0, 0, 1}, 1.0), pair(0, 2, {0, 0, -1}, 1.0)}) == Approx(1.0));
  CHECK(analysis::fabric_anisotropy_xz({pair(0, 1, {1, 0, 1}, 1.0)}) == Approx(1.0));
  // Three vertical, one horizontal: (1/4) sqrt((3 - 1)^2 + 0) = 0.5. A y normal does not count.
  CHECK(analysis::fabric_anisotropy_xz({pair(0, 1, {0, 0, 1}, 1), pair(0, 2, {0, 0, 1}, 1), pair(0, 3, {0, 0, 1}, 1),
                                        pair(0, 4, {1, 0, 0}, 1), pair(0, 5, {0, 1, 0}, 1)}) == Approx(0.5));
  // The y normal still counts in Eq 27's N.
  CHECK(analysis::fabric_tensor({pair(0, 1, {0, 0, 1}, 1), pair(0, 5, {0, 1, 0}, 1)})(1, 1) == Approx(0.5));
}

TEST_CASE("average stress by hand: a pair along z and a body on a wall") {
  // Bodies 0 at z = 0 and 1 at z = 0.01 m pressed with 10 N: sigma_zz = F L / V = 10 * 0.01 / 1e-6 = 1e5 Pa.
  const std::vector<Eigen::Vector3d> x = {{0, 0, 0}, {0, 0, 0.01}};
  std::vector<engine::ContactSample> c = {pair(0, 1, {0, 0, 1}, 10.0)};
  Eigen::Matrix3d s = analysis::average_stress(c, x, 1e-6);
  CHECK(s(2, 2) == Approx(1e5));
  CHECK(s(0, 0) == Approx(0.0).margin(1e-9));
  // Body 1 on a wall below it: contact point 0.004 m under its centre, 5 N up on the body:
  // sigma_zz = -(x_c - x_b) f / V = 0.004 * 5 / 1e-6 = 2e4 Pa.
  engine::ContactSample w = pair(-1, 1, {0, 0, 1}, 5.0);
  w.wall = 4;
  w.point = {0, 0, 0.006};
  s = analysis::average_stress({w}, x, 1e-6);
  CHECK(s(2, 2) == Approx(2e4));
  // An oblique force is symmetrised: branch along z, force along x -> sigma_xz = sigma_zx = F L / (2 V).
  engine::ContactSample shear = pair(0, 1, {0, 0, 1}, 0.0);
  shear.force = {3.0, 0.0, 0.0};
  s = analysis::average_stress({shear}, x, 1e-6);
  CHECK(s(0, 2) == Approx(0.5 * 3.0 * 0.01 / 1e-6));
  CHECK(s(2, 0) == Approx(s(0, 2)));
}

TEST_CASE("p and q (Eqs 30-31), coordination, strong contacts and K_mor (Eq 33) by hand") {
  CHECK(analysis::mean_stress_eq30(700e3, 400e3) == Approx(500e3));
  CHECK(analysis::deviatoric_stress_eq31(700e3, 400e3) == Approx(300e3));
  CHECK(analysis::coordination_number(300, 100) == Approx(6.0));
  // Normal forces 1, 2, 3, 6 N: mean 3, strong (above the mean) 1 of 4.
  // Radii 2 mm, overlaps 10, 20, 30, 60 um: A = pi R delta = pi * 2e-3 * {1, 2, 3, 6} e-5 m^2, so F/A is
  // the same for all: sigma_max = 1 / (pi 2e-8) and <A> = pi 2e-3 * 3e-5, <F> = 3 ->
  // K_mor = <A> sigma_max / <F> = (pi 6e-8) / (pi 2e-8) / 3 = 1.
  std::vector<engine::ContactSample> c = {pair(0, 1, {0, 0, 1}, 1.0, 2e-3, 1e-5), pair(0, 2, {0, 0, 1}, 2.0, 2e-3, 2e-5),
                                          pair(0, 3, {0, 0, 1}, 3.0, 2e-3, 3e-5), pair(0, 4, {0, 0, 1}, 6.0, 2e-3, 6e-5)};
  analysis::ForceStatistics f = analysis::force_statistics(c);
  CHECK(f.mean_normal_force == Approx(3.0));
  CHECK(f.strong_fraction == Approx(0.25));
  CHECK(f.stress_concentration_factor == Approx(1.0));
  // Make the 6 N contact's area 6 times smaller (overlap 10 um): sigma_max = 6 / (pi 2e-8);
  // <A> = pi 2e-3 (1 + 2 + 3 + 1) e-5 / 4 = pi 3.5e-8; K = 3.5e-8 * 6 / 2e-8 / 3 = 3.5.
  c[3].overlap = 1e-5;
  f = analysis::force_statistics(c);
  CHECK(f.stress_concentration_factor == Approx(3.5));
  CHECK(f.mean_contact_area == Approx(M_PI * 3.5e-8));
}

TEST_CASE("empirical CDF: ranks and probabilities") {
  const auto cdf = analysis::empirical_cdf({4.0, 1.0, 3.0, 2.0, 5.0}, 3);
  REQUIRE(cdf.size() == 3);
  CHECK(cdf[0].value == 1.0);
  CHECK(cdf[0].probability == Approx(0.2));
  CHECK(cdf[1].value == 3.0);
  CHECK(cdf[1].probability == Approx(0.6));
  CHECK(cdf[2].value == 5.0);
  CHECK(cdf[2].probability == Approx(1.0));
}

TEST_CASE("random packing: no overlaps, inside the box, seeded") {
  experiments::RandomPackConfig pack;
  pack.kinds = {{"P3", {0.5, 0.25, 0.0063}, 0.5, std::nullopt}, {"P1", {1.0, 1.0, 0.004}, 0.5, std::nullopt}};
  pack.count = 80;
  pack.box_max = Eigen::Vector3d::Constant(0.045);
  engine::Bodies bodies, again;
  const auto kinds = experiments::random_pack(bodies, pack);
  experiments::random_pack(again, pack);
  REQUIRE(bodies.size() == 80);
  CHECK(std::count(kinds.begin(), kinds.end(), 0u) == 40);
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    CHECK(bodies.position[i] == again.position[i]);  // the same seed, the same sample
    const Eigen::Matrix3d r = bodies.rotation(i);
    for (int k = 0; k < 3; ++k) {
      const double half = half_width(bodies.axes[i], r.transpose().col(k));
      CHECK(bodies.position[i][k] - half >= 0.0);
      CHECK(bodies.position[i][k] + half <= 0.045);
    }
    for (std::size_t j = 0; j < i; ++j) {
      const auto g = geometry::ellipsoid_contact({bodies.position[j], bodies.rotation(j), bodies.axes[j]},
                                                 {bodies.position[i], r, bodies.axes[i]});
      if (g.status == geometry::ContactStatus::ok) CHECK(g.gap > 0.0);
    }
  }
  pack.count = 2000;  // cannot fit: a clear error, not a hang
  engine::Bodies full;
  CHECK_THROWS_AS(experiments::random_pack(full, pack), InputError);
}

TEST_CASE("scene state saved and restored continues bit for bit") {
  const host::ModelPtr prototype = library().create_instance();
  auto build = [&](engine::Scene& scene) {
    experiments::LatticePackConfig lattice;
    lattice.shape = {0.5, 0.25, 0.0063};
    lattice.count = 27;
    lattice.squeeze = 3e-3;
    experiments::build_lattice_pack(scene, lattice);
    scene.settings.gravity = {0.0, 0.0, -9.81};
  };
  const double dt = 1e-6;
  engine::Scene straight(*prototype, Material{}, Convention::paper);
  build(straight);
  straight.initialise(dt);
  for (int k = 0; k < 400; ++k) straight.step(dt);

  engine::Scene first(*prototype, Material{}, Convention::paper);
  build(first);
  first.initialise(dt);
  for (int k = 0; k < 150; ++k) first.step(dt);
  const std::string saved = first.save_state().dump();
  engine::Scene second(*prototype, Material{}, Convention::paper);
  build(second);
  second.restore_state(nlohmann::json::parse(saved));
  // The contacts as the analysis sees them, straight after the restore, are those before the save
  // (the forces too: the models' archives hold the shear history, not the Hertz force).
  const auto before = first.contact_samples(), after = second.contact_samples();
  REQUIRE(before.size() == after.size());
  REQUIRE_FALSE(before.empty());
  for (std::size_t i = 0; i < before.size(); ++i) {
    CHECK(after[i].force == before[i].force);
    CHECK(after[i].normal_force == before[i].normal_force);
  }
  for (int k = 150; k < 400; ++k) second.step(dt);
  REQUIRE(straight.active_contacts() > 0);
  CHECK(second.save_state().dump() == straight.save_state().dump());
  // A state for another convention is refused (bad input: a checkpoint's, InputError).
  engine::Scene other(*prototype, Material{}, Convention::hertz);
  CHECK_THROWS_AS(other.restore_state(nlohmann::json::parse(saved)), InputError);
}

namespace {

experiments::TriaxialConfig small_config(const std::string& out, std::size_t particles, double strain) {
  experiments::TriaxialConfig c;
  c.sample = "Shape3";
  c.kinds = {{"P3", {0.5, 0.25, 0.0063}, 1.0, std::nullopt}};
  c.particles = particles;
  c.final_axial_strain = strain;
  c.output_interval = 0.001;
  c.out_dir = out;
  c.vtu = false;
  c.plots = false;
  c.progress = false;
  c.checkpoint_interval = 0.0;
  c.boundary = experiments::TriaxialBoundary::walls;  // the walled box (the periodic cases say so)
  return c;
}

const nlohmann::ordered_json& small_triaxial() {
  static const nlohmann::ordered_json summary = [] {
    const host::ModelPtr prototype = library().create_instance();
    const auto outcome = experiments::run_triaxial(*prototype, small_config(temp_dir("triaxial"), 100, 0.03));
    REQUIRE(outcome.completed);
    return outcome.summary;
  }();
  return summary;
}

}  // namespace

// One run serves all the acceptance checks (ctest runs each TEST_CASE in its own process).
TEST_CASE("small triaxial: sigma_3 within 2 %, wall and contact stress within 5 %, q > 0, growing anisotropy") {
  const auto& s = small_triaxial();
  CHECK(s["sample"]["particles"] == 100);
  CHECK(s["lateral_stress_error_max"].get<double>() < 0.02);
  CHECK(s["wall_contact_stress_difference_max"].get<double>() < 0.05);
  // Both preparation stages reached equilibrium at the confining stress.
  for (const auto& stage : s["stages"]) {
    CHECK(stage["ended_by"] == "equilibrium");
    CHECK(stage["mean_stress"].get<double>() == Approx(4e5).epsilon(0.01));
  }
  CHECK(s["inertial_number_max"].get<double>() < 1e-3);
  // A frictional dense sample under 400 kPa: the peak q is of the order of the confining stress.
  CHECK(s["peak"]["deviatoric_stress"].get<double>() > 0.2 * 4e5);
  const auto& fabric = s["fabric_anisotropy"];
  REQUIRE(fabric.size() == 6);
  CHECK(fabric.front()["axial_strain"].get<double>() < 1e-4);
  CHECK(fabric.back()["axial_strain"].get<double>() == Approx(0.03).epsilon(0.01));
  // Delta (Eq 29) is a magnitude: it starts at the sample's noise level (about 1/sqrt(contacts), in
  // whatever direction compaction left), may first fall while shearing turns the fabric toward the
  // loading axis, then grows. So the end value is compared with the run's smallest, not the first.
  double smallest = fabric.front()["value"].get<double>();
  for (const auto& f : fabric) smallest = std::min(smallest, f["value"].get<double>());
  CHECK(fabric.back()["value"].get<double>() > 1.5 * smallest);
  // Porosity one particle length inside the walls: 100 P3 compact to a box of about 28 mm, so the
  // region is about 28 - 4 x 5.0 = 8 mm wide (thin: the plumbing, not the statistics; those are
  // test_analysis's). The whole box counts the loose layers along the walls, the region does not.
  const auto& sample = s["sample"];
  REQUIRE(sample["porosity_interior_initial"].is_number());
  REQUIRE(sample["porosity_interior_final"].is_number());
  CHECK(sample["porosity_interior_initial"].get<double>() > 0.2);
  CHECK(sample["porosity_interior_initial"].get<double>() < sample["porosity_initial"].get<double>());
  CHECK(sample["porosity_interior_final"].get<double>() < sample["porosity_final"].get<double>());
  // The critical-state window of a 3 % run: from 0 (the run is shorter than the 5 % window), its
  // slopes reported; a 3 % run of a dense sample is still hardening or dilating.
  CHECK(s["critical_state_window"][0].get<double>() == 0.0);
  CHECK(s["critical_state"]["rows"].get<std::size_t>() >= 3u);
  CHECK(std::isfinite(s["critical_state"]["stress_ratio_slope"].get<double>()));
  CHECK_FALSE(s["critical_state"]["levelled"].get<bool>());
}

TEST_CASE("triaxial resumed from a checkpoint ends bit for bit as an uninterrupted run") {
  const host::ModelPtr prototype = library().create_instance();
  auto config = small_config(temp_dir("straight"), 40, 0.008);
  const auto straight = experiments::run_triaxial(*prototype, config);
  REQUIRE(straight.completed);
  REQUIRE(straight.summary["peak"]["deviatoric_stress"].get<double>() > 1e5);  // a loaded sample, not a gas
  const std::uint64_t steps = straight.summary["steps"];
  std::uint64_t shearing_from = 0;
  for (const auto& stage : straight.summary["stages"]) shearing_from += stage["steps"].get<std::uint64_t>();
  REQUIRE(steps > shearing_from + 3000);

  config.out_dir = temp_dir("split");
  config.stop_at_step = shearing_from + 2000;  // while shearing
  const auto first = experiments::run_triaxial(*prototype, config);
  REQUIRE_FALSE(first.completed);
  REQUIRE(std::filesystem::exists(config.out_dir + "/checkpoint.hmc"));
  const auto resumed = experiments::resume_triaxial(*prototype, config.out_dir, nullptr, 0, false);
  REQUIRE(resumed.completed);
  CHECK(resumed.summary["state_checksum"] == straight.summary["state_checksum"]);
  CHECK(resumed.summary["steps"] == straight.summary["steps"]);
  CHECK(resumed.summary["peak"]["deviatoric_stress"].get<double>() == straight.summary["peak"]["deviatoric_stress"].get<double>());
  CHECK(read(config.out_dir + "/history.csv") == read(straight.out_dir + "/history.csv"));
  CHECK_FALSE(std::filesystem::exists(config.out_dir + "/checkpoint.hmc"));  // removed when done
}

TEST_CASE("checkpoints: a truncated or altered file is refused with a clear message") {
  const std::string dir = temp_dir("checkpoint");
  const std::string path = dir + "/c.hmc";
  io::write_checkpoint(path, {{"kind", "triaxial"}, {"value", 1.25}});
  CHECK(io::read_checkpoint(path)["value"] == 1.25);
  const std::string good = read(path);
  auto expect_refusal = [&](const std::string& contents, const std::string& what) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << contents;
    try {
      io::read_checkpoint(path);
      FAIL("accepted a damaged checkpoint: " << what);
    } catch (const InputError& e) {
      CHECK_THAT(e.what(), Catch::Contains(what));
      CHECK_THAT(e.what(), Catch::Contains(path));
    }
  };
  expect_refusal(good.substr(0, good.size() - 3), "truncated");
  std::string altered = good;
  altered[altered.size() - 3] = altered[altered.size() - 3] == '2' ? '3' : '2';
  expect_refusal(altered, "checksum mismatch");
  expect_refusal("garbage\n{}", "not a hertzmorph checkpoint");
  std::string other = good;
  other.replace(other.find("version=") + 8, 1, "9");
  expect_refusal(other, "resumes only with the version");
  CHECK_THROWS_AS(io::read_checkpoint(dir + "/missing.hmc"), InputError);
}

// Fuzz findings (defects 7 and 8; their reproducers are the seeds regression_* of
// tests/fuzz/corpus/fuzz_json_inputs/): a mix file whose name is not a string threw a JSON
// type_error, and integer fields given as huge doubles (1e300) were undefined behaviour in the
// conversion. Both are now InputError.
TEST_CASE("fuzz regression: a mix name that is not a string, and huge integer fields in a configuration") {
  const std::string dir = temp_dir("mix");
  {
    std::ofstream(dir + "/mix.json") << R"({"name": 5, "particles": [{"aspect_ratio": 0.5, "sphericity": 0.25, "equivalent_diameter": 0.0063, "number_fraction": 1}]})";
  }
  std::string name;
  CHECK_THROWS_AS(experiments::load_mix(dir + "/mix.json", io::ShapeLibrary{}, name), InputError);
  auto config = nlohmann::json::parse(experiments::triaxial_config_json(small_config(dir, 10, 0.01)).dump());
  CHECK_NOTHROW(experiments::triaxial_config_from_json(config));
  for (const char* key : {"particles", "seed", "max_stage_steps", "clump_spheres"}) {
    auto bad = config;
    bad[key] = 1e300;
    CHECK_THROWS_AS(experiments::triaxial_config_from_json(bad), InputError);
    bad[key] = -5.5;
    CHECK_THROWS_AS(experiments::triaxial_config_from_json(bad), InputError);
  }
}

TEST_CASE("triaxial on the plugin's batch law and on PFC's per-contact calls: the same bits, also resumed across") {
  // The checked prototype carries the batch law (the harness's way): a run on each path, and a run
  // begun on the batch path and resumed on the per-contact one, end in the same state.
  const host::ModelPtr prototype = library().create_checked_instance();
  auto config = small_config(temp_dir("kernel-batch"), 40, 0.008);
  config.kernel = engine::ContactKernel::batch;
  const auto batch = experiments::run_triaxial(*prototype, config);
  REQUIRE(batch.completed);
  CHECK(batch.summary["kernel"] == "batch");
  config.out_dir = temp_dir("kernel-pfc");
  config.kernel = engine::ContactKernel::pfc;
  const auto pfc = experiments::run_triaxial(*prototype, config);
  REQUIRE(pfc.completed);
  CHECK(pfc.summary["kernel"] == "pfc");
  CHECK(pfc.summary["state_checksum"] == batch.summary["state_checksum"]);
  CHECK(read(config.out_dir + "/history.csv") == read(batch.out_dir + "/history.csv"));

  const std::uint64_t steps = batch.summary["steps"];
  config.out_dir = temp_dir("kernel-switch");
  config.kernel = engine::ContactKernel::batch;
  config.stop_at_step = steps / 2;
  REQUIRE_FALSE(experiments::run_triaxial(*prototype, config).completed);
  const auto resumed = experiments::resume_triaxial(*prototype, config.out_dir, nullptr, 0, false, 1, nullptr,
                                                    engine::ContactKernel::pfc);
  REQUIRE(resumed.completed);
  CHECK(resumed.summary["state_checksum"] == batch.summary["state_checksum"]);
}

namespace {

// history.csv's last row by column name (the stage column as its index in kStageNames order is not needed).
std::map<std::string, double> last_history_row(const std::string& path) {
  std::istringstream in(read(path));
  std::string line, header, last;
  std::getline(in, line);  // provenance
  std::getline(in, header);
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  std::map<std::string, double> row;
  std::istringstream h(header), v(last);
  std::string name, value;
  while (std::getline(h, name, ',') && std::getline(v, value, ',')) {
    try {
      row[name] = std::stod(value);
    } catch (const std::exception&) {
      row[name] = std::nan("");  // the stage's name
    }
  }
  return row;
}

}  // namespace

// Issue 13: the stress-controlled periodic cell (no walls). One straight run and the same run
// split mid-shearing serve every check (a small sample to a short strain: fast; run in the
// Release stage only: scripts/test-sanitize.sh leaves it out).
TEST_CASE("periodic triaxial: sigma_11 and sigma_22 within 1 %, symmetric stress, bodies in the cell, bit-for-bit resume") {
  const host::ModelPtr prototype = library().create_instance();
  auto config = small_config(temp_dir("periodic_straight"), 60, 0.006);
  config.boundary = experiments::TriaxialBoundary::periodic;
  const auto straight = experiments::run_triaxial(*prototype, config);
  REQUIRE(straight.completed);
  const auto& s = straight.summary;
  CHECK(s["inputs"]["boundary"] == "periodic");
  for (const auto& stage : s["stages"]) {
    CHECK(stage["ended_by"] == "equilibrium");
    CHECK(stage["mean_stress"].get<double>() == Approx(4e5).epsilon(0.005));
  }
  // The servo: sigma_11 and sigma_22 within 1 % of the confining stress at every step of shearing
  // and at its end; the axial stress well above them (q > 0).
  CHECK(s["lateral_stress_error_max"].get<double>() < 0.01);
  CHECK(s["lateral_wall_stress_error_max"].is_null());  // no walls
  CHECK(s["wall_contact_stress_difference_max"].is_null());
  const auto end = last_history_row(straight.out_dir + "/history.csv");
  CHECK(end.at("axial_strain") == Approx(0.006).epsilon(0.01));
  CHECK(end.at("sigma_xx_wall") == Approx(4e5).epsilon(0.01));
  CHECK(end.at("sigma_yy_wall") == Approx(4e5).epsilon(0.01));
  CHECK(end.at("deviatoric_stress") > 0.2 * 4e5);
  CHECK(s["peak"]["deviatoric_stress"].get<double>() > 0.2 * 4e5);
  // Strains and porosity are the cell's.
  CHECK(end.at("porosity") > 0.2);
  CHECK(end.at("porosity") < 0.5);
  CHECK(end.at("box_z") < s["sample"]["box"][2].get<double>());
  // The porosity at the end, 1 - V_solid / V_cell (60 P3 of (4/3) pi 3.15^3 mm^3 each) in the cell
  // as it ends (a cell has no walls: its interior porosity is this one).
  const double solid = 60.0 * (4.0 / 3.0) * M_PI * std::pow(0.00315, 3);
  CHECK(s["sample"]["porosity_final"].get<double>() ==
        Approx(1.0 - solid / (end.at("box_x") * end.at("box_y") * end.at("box_z"))).epsilon(1e-6));

  // Split mid-shearing, resumed: the same bits.
  const std::uint64_t steps = s["steps"];
  std::uint64_t shearing_from = 0;
  for (const auto& stage : s["stages"]) shearing_from += stage["steps"].get<std::uint64_t>();
  REQUIRE(steps > shearing_from + 1000);
  config.out_dir = temp_dir("periodic_split");
  config.stop_at_step = shearing_from + 1000;
  const auto first = experiments::run_triaxial(*prototype, config);
  REQUIRE_FALSE(first.completed);
  const std::string checkpoint_path = config.out_dir + "/checkpoint.hmc";
  REQUIRE(std::filesystem::exists(checkpoint_path));

  // The scene mid-shearing, from the checkpoint: a cell and no walls, every body inside [0, L)
  // (wrapped at the last force computation), the contacts' stress tensor symmetric before the
  // symmetrisation (sum of branch (x) force / V), its diagonal the servo's.
  {
    const nlohmann::json checkpoint = io::read_checkpoint(checkpoint_path);
    CHECK(checkpoint.at("config").at("boundary") == "periodic");
    engine::Scene scene(*prototype, config.material, config.convention);
    scene.restore_state(checkpoint.at("scene"));
    REQUIRE(scene.cell);
    // One step on, as the resumed run takes it: the contacts' forces are then the live ones.
    scene.step(checkpoint.at("driver").at("timestep").get<double>());
    CHECK(scene.walls.empty());
    const Eigen::Vector3d L = scene.cell->lengths;
    for (std::size_t i = 0; i < scene.bodies.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        CHECK(scene.bodies.position[i][k] >= 0.0);
        CHECK(scene.bodies.position[i][k] < L[k]);
      }
    const std::vector<engine::ContactSample> samples = scene.contact_samples();
    REQUIRE(!samples.empty());
    Eigen::Matrix3d raw = Eigen::Matrix3d::Zero();
    for (const engine::ContactSample& c : samples) raw += c.branch * c.force.transpose();
    raw /= scene.cell->volume();
    const double scale = raw.diagonal().cwiseAbs().maxCoeff();
    // A compressed sample: the diagonal carries the stress (all three compressive, each at least
    // the confining 400 kPa less 10 %; the shear stresses a small fraction of it).
    CHECK(raw.diagonal().minCoeff() > 0.9 * 4e5);
    Eigen::Matrix3d off_diagonal = raw;
    off_diagonal.diagonal().setZero();
    CAPTURE(raw);
    CHECK(off_diagonal.cwiseAbs().maxCoeff() < 0.1 * raw.diagonal().minCoeff());
    CHECK((raw - raw.transpose()).cwiseAbs().maxCoeff() < 1e-4 * scale);  // measured: 2.5e-5
    const Eigen::Matrix3d sym = analysis::love_weber_stress(samples, scene.cell->volume());
    CHECK(sym(0, 0) == Approx(4e5).epsilon(0.01));
    CHECK(sym(1, 1) == Approx(4e5).epsilon(0.01));
    CHECK(sym(2, 2) > sym(0, 0));
  }

  const auto resumed = experiments::resume_triaxial(*prototype, config.out_dir, nullptr, 0, false);
  REQUIRE(resumed.completed);
  CHECK(resumed.summary["state_checksum"] == s["state_checksum"]);
  CHECK(resumed.summary["steps"] == s["steps"]);
  CHECK(read(config.out_dir + "/history.csv") == read(straight.out_dir + "/history.csv"));
}

TEST_CASE("triaxial configuration: boundary saved, read back, and walls when the key is absent") {
  CHECK(experiments::TriaxialConfig{}.boundary == experiments::TriaxialBoundary::periodic);  // the default (issue 13)
  auto config = small_config("unused", 60, 0.006);
  CHECK(experiments::triaxial_config_json(config).at("boundary") == "walls");
  config.boundary = experiments::TriaxialBoundary::periodic;
  nlohmann::json j = experiments::triaxial_config_json(config);
  CHECK(j.at("boundary") == "periodic");
  CHECK(experiments::triaxial_config_from_json(j).boundary == experiments::TriaxialBoundary::periodic);
  j.erase("boundary");  // a configuration or checkpoint from before issue 13
  CHECK(experiments::triaxial_config_from_json(j).boundary == experiments::TriaxialBoundary::walls);
  j["boundary"] = "bogus";
  CHECK_THROWS_AS(experiments::triaxial_config_from_json(j), InputError);
  // Every enum of the configuration: a name not in its table is refused (nlohmann's reader would
  // give the table's first entry: a hand-edited "scale": "Paper" ran at the quick scale).
  j["boundary"] = "periodic";
  for (const char* key : {"scale", "loading"}) {
    nlohmann::json bad = j;
    bad[key] = "bogus";
    CHECK_THROWS_WITH(experiments::triaxial_config_from_json(bad),
                      Catch::Contains(std::string(key) + " must be") && Catch::Contains("got \"bogus\""));
    bad[key] = 3;
    CHECK_THROWS_AS(experiments::triaxial_config_from_json(bad), InputError);
  }
  j["scale"] = "paper";
  CHECK(experiments::triaxial_config_from_json(j).scale == experiments::TriaxialScale::paper);
}

TEST_CASE("triaxial particle count: 500 quick, the jammed 70 mm cell at paper scale, or as given") {
  experiments::TriaxialConfig config;
  config.kinds = {{"P1", ShapeParameters{1.0, 1.0, 0.0063}, 1.0, std::nullopt}};
  CHECK(experiments::triaxial_particle_count(config) == 500);
  config.scale = experiments::TriaxialScale::paper;
  // (1 - 0.36) 0.07^3 / (pi/6 0.0063^3) = 0.64 x 3.43e-4 / 1.30924e-7 = 1676.7
  CHECK(experiments::triaxial_particle_count(config) == 1677);
  // Twice the diameter: an eighth as many, 209.6. Half 6.3 mm and half 12.6 mm by number: the mean
  // volume is 4.5 x the small one's, 372.6.
  config.kinds[0].shape.equivalent_diameter = 0.0126;
  CHECK(experiments::triaxial_particle_count(config) == 210);
  config.kinds = {{"P1", ShapeParameters{1.0, 1.0, 0.0063}, 0.5, std::nullopt},
                  {"big", ShapeParameters{1.0, 1.0, 0.0126}, 0.5, std::nullopt}};
  CHECK(experiments::triaxial_particle_count(config) == 373);
  // The shape does not matter at one equivalent diameter (Eq 5 keeps the volume): P5's 0.35, 0.15.
  config.kinds = {{"P5", ShapeParameters{0.35, 0.15, 0.0063}, 1.0, std::nullopt}};
  CHECK(experiments::triaxial_particle_count(config) == 1677);
  config.particles = 42;
  CHECK(experiments::triaxial_particle_count(config) == 42);
}

namespace {

// A finished run's summary.json as a campaign reads it: the numbers by hand, the inputs as given.
void write_run(const std::string& dir, double peak, double m, const std::string& boundary, double prep_friction) {
  std::filesystem::create_directories(dir);
  const nlohmann::json s = {
      {"sample", {{"particles", 500}, {"seed", 7}, {"porosity_initial", 0.36}, {"aspect_ratio", 1.0},
                  {"sphericity", 1.0}, {"equivalent_diameter", 0.0063}}},
      {"peak", {{"deviatoric_stress", peak}, {"axial_strain", 0.05}}},
      {"critical_state_ratio", m},
      {"critical_state", {{"levelled", m > 0.7}}},
      {"stress_concentration_factor", 1.7},
      {"strong_contact_fraction", 0.4},
      {"mean_contact_force", 22.0},
      {"fabric_anisotropy", nlohmann::json::array({{{"axial_strain", 0.25}, {"value", 0.13}}})},
      {"wall_time", 70.0},
      {"inputs", {{"boundary", boundary}, {"generation_friction", prep_friction}, {"final_axial_strain", 0.25},
                  {"scale", "quick"}, {"convention", "paper"}, {"clump_spheres", 0}, {"particles", 0}}}};
  std::ofstream(dir + "/summary.json") << s.dump();
}

}  // namespace

TEST_CASE("campaign report: a damaged or incomplete summary is left out with a warning naming it, the rest reported") {
  experiments::CampaignConfig config;
  config.out_dir = temp_dir("campaign_report_damaged");
  config.replicates = 3;
  config.samples = {"Shape1"};
  config.prep_friction = 0.0;
  write_run(config.out_dir + "/Shape1/rep1", 600e3, 0.70, "periodic", 0.0);
  write_run(config.out_dir + "/Shape1/rep2", 640e3, 0.76, "periodic", 0.0);
  // rep3: a summary without its peak (a raw json type_error 302 ended the report before, naming no file).
  std::filesystem::create_directories(config.out_dir + "/Shape1/rep3");
  std::ofstream(config.out_dir + "/Shape1/rep3/summary.json") << R"({"peak": null, "critical_state_ratio": "x"})";
  std::ostringstream warnings;
  std::streambuf* saved = std::cerr.rdbuf(warnings.rdbuf());
  const auto report = experiments::campaign_report(config);
  std::cerr.rdbuf(saved);
  CHECK(report.runs == 3);
  CHECK(report.completed == 2);
  CHECK_THAT(warnings.str(), Catch::Contains("run summary " + config.out_dir + "/Shape1/rep3/summary.json is damaged or incomplete") &&
                                 Catch::Contains("left out of the report"));
  // The report of the two good runs, as by hand: M (0.70 + 0.76) / 2 = 0.73.
  const auto j = nlohmann::json::parse(read(config.out_dir + "/campaign.json"));
  CHECK(j.at("samples").at(0).at("critical_state_ratio").at("mean").get<double>() == Approx(0.73));
  CHECK(j.at("samples").at(0).at("critical_state_ratio").at("n") == 2);
}

TEST_CASE("campaign report: the selected samples' runs, their mean and sd, and a directory of other settings refused") {
  experiments::CampaignConfig config;
  config.out_dir = temp_dir("campaign_report");
  config.replicates = 2;
  config.samples = {"Shape1"};
  config.prep_friction = 0.0;
  write_run(config.out_dir + "/Shape1/rep1", 600e3, 0.70, "periodic", 0.0);
  write_run(config.out_dir + "/Shape1/rep2", 640e3, 0.76, "periodic", 0.0);
  const auto report = experiments::campaign_report(config);
  CHECK(report.runs == 2);
  CHECK(report.completed == 2);
  // campaign.json: one object per selected sample (the names of the selection beside them).
  const auto j = nlohmann::json::parse(read(config.out_dir + "/campaign.json"));
  REQUIRE(j.at("samples").is_array());
  REQUIRE(j.at("samples").size() == 1u);
  const auto& shape1 = j.at("samples").at(0);
  CHECK(shape1.at("name") == "Shape1");
  // mean (0.70 + 0.76) / 2 = 0.73, sd |0.76 - 0.70| / sqrt(2) = 0.042426; peak 620 kPa, sd 28.284.
  CHECK(shape1.at("critical_state_ratio").at("mean").get<double>() == Approx(0.73));
  CHECK(shape1.at("critical_state_ratio").at("sd").get<double>() == Approx(0.0424264));
  CHECK(shape1.at("peak_deviatoric_stress_kPa").at("mean").get<double>() == Approx(620.0));
  CHECK(shape1.at("peak_deviatoric_stress_kPa").at("sd").get<double>() == Approx(28.2843));
  CHECK(shape1.at("critical_state_levelled_runs") == 1);
  CHECK(j.at("selected_samples") == nlohmann::json::array({"Shape1"}));
  CHECK(j.at("boundary") == "periodic");
  // Shape5 was not run: no trend, "-" rather than a ratio of 0.
  CHECK(report.markdown.find("Shape5 / Shape1: - ") != std::string::npos);
  // Continuing the directory with other settings (the runs were made at preparation friction 0):
  // refused before anything is launched, naming the run and the setting.
  config.prep_friction = 0.1;
  CHECK_THROWS_WITH(experiments::run_campaign(config),
                    Catch::Contains("Shape1/rep1/summary.json is a run with preparation friction 0") &&
                        Catch::Contains("asks for 0.1"));
  // A campaign of clumps by ridge angle asks each sample for its own pebble count: these runs are
  // exact ellipsoids (clump_spheres 0), so a count of 8 for Shape1 is refused in the same way.
  config.prep_friction = 0.0;
  config.clump_ridge_angle = 150.0;
  config.clump_spheres_of["Shape1"] = 8;
  CHECK(experiments::sample_clump_spheres(config, "Shape1") == 8);
  CHECK(experiments::sample_clump_spheres(config, "Shape2") == 0);  // not resolved: clump_spheres
  CHECK_THROWS_WITH(experiments::run_campaign(config),
                    Catch::Contains("is a run with pebbles per clump 0") && Catch::Contains("asks for 8"));
  (void)experiments::campaign_report(config);
  const auto rewritten = nlohmann::json::parse(read(config.out_dir + "/campaign.json"));
  CHECK(rewritten.at("clump_ridge_angle") == 150.0);
  CHECK(rewritten.at("samples").at(0).at("clump_spheres") == 8);
  std::filesystem::remove_all(config.out_dir);
}
