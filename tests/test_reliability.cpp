// Issue 15's classes of failure, one test case (or more) per class, each against the root fix
// (over 600 lines on purpose: the table of docs/reliability.md points at this one file, class by class):
//   1 bounded, regular-file-only input reading (io/input_file.h)
//   3 run directories: ownership, identity of a checkpoint against its directory
//   4 the plugin boundary: complete shared objects only, everything caught, returned values
//     checked, relative paths, the plugin's identity (host/checked_model.h)
//   5 step budgets computed before a run (twoparticle, triaxial)
// And (docs/reliability.md, classes 10 and 11):
//   live runs: a run directory's lock, truthful refusals, temporary files of one's own
//   damaged plugins: the dynamic section checked before dlopen, the private copy loaded
// The command-line classes (2 signals, 6 standard output, 3's options, and the races of live runs,
// campaigns and plugin files) are cli.reliability_* tests in tests/CMakeLists.txt.
// docs/reliability.md lists them all.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <elf.h>
#include <optional>
#include <thread>
#include <functional>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

#include "scratch_directory.h"
#include "experiments/collide.h"
#include "experiments/triaxial.h"
#include "experiments/twoparticle.h"
#include "hertzmorph/input_error.h"
#include "host/checked_model.h"
#include "host/plugin_library.h"
#include "io/atomic_file.h"
#include "io/checkpoint.h"
#include "io/input_file.h"
#include "io/inputs.h"
#include "io/run_directory.h"

using namespace hertzmorph;

namespace {

std::string temp_dir(const std::string& name) { return testing::scratch_directory("hertzmorph_rel_" + name); }

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

template <typename Call>
std::string refusal(Call&& call) {
  try {
    call();
  } catch (const InputError& e) {
    return e.what();
  }
  FAIL("the input was accepted");
  return {};
}

// The hostile plugin's mode (tests/hostile_plugin.cpp) for the scope of one check.
struct HostileMode {
  explicit HostileMode(const char* mode) { ::setenv("HERTZMORPH_HOSTILE", mode, 1); }
  ~HostileMode() { ::unsetenv("HERTZMORPH_HOSTILE"); }
};

experiments::TriaxialConfig tiny_config(const std::string& out) {
  experiments::TriaxialConfig c;
  c.sample = "Shape3";
  c.kinds = {{"P3", {0.5, 0.25, 0.0063}, 1.0, std::nullopt}};
  c.particles = 30;
  c.final_axial_strain = 0.004;
  c.max_stage_steps = 2000;
  c.out_dir = out;
  c.vtu = false;
  c.plots = false;
  c.progress = false;
  c.checkpoint_interval = 0.0;
  c.boundary = experiments::TriaxialBoundary::walls;  // the walled box (the periodic cases say so)
  c.check_confinement = false;  // 30 bodies in 2,000 steps a stage never reach 400 kPa: these runs test the machinery
  return c;
}

}  // namespace

// ---- class 1 ----

TEST_CASE("class 1: a device, a FIFO or a directory as an input file is refused at once, naming the file") {
  const std::string dir = temp_dir("inputs");
  const std::string fifo = dir + "/fifo.json";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);  // no writer: a plain open() would block for ever
  for (const std::string& path : {std::string("/dev/zero"), fifo, dir}) {
    const std::string kind = path == fifo ? "FIFO" : path == dir ? "a directory" : "character device";
    CHECK_THAT(refusal([&] { io::load_material(path); }), Catch::Contains("material file " + path) && Catch::Contains(kind));
    CHECK_THAT(refusal([&] { io::load_shapes(path); }), Catch::Contains("shape file " + path) && Catch::Contains(kind));
    std::string name;
    CHECK_THAT(refusal([&] { experiments::load_mix(path, io::ShapeLibrary{}, name); }),
               Catch::Contains("mix file " + path) && Catch::Contains(kind));
    CHECK_THAT(refusal([&] { io::read_checkpoint(path); }), Catch::Contains("checkpoint " + path) && Catch::Contains(kind));
  }
  // /dev/zero as a run's checkpoint (a symbolic link named checkpoint.hmc): refused, not read.
  std::filesystem::create_directories(dir + "/run");
  std::filesystem::create_symlink("/dev/zero", dir + "/run/checkpoint.hmc");
  CHECK_THAT(refusal([&] { io::read_checkpoint(dir + "/run/checkpoint.hmc"); }), Catch::Contains("character device"));
}

TEST_CASE("class 1: an input file above its size limit is refused before it is read") {
  const std::string dir = temp_dir("sizes");
  const std::string big = dir + "/big.json";
  { std::ofstream(big) << "{}"; }
  std::filesystem::resize_file(big, io::kMaxJsonInputBytes + 1);  // sparse: costs no disk
  CHECK_THAT(refusal([&] { io::load_material(big); }), Catch::Contains("material file " + big) && Catch::Contains("above the limit"));
  CHECK_THAT(refusal([&] { io::read_input_file(big, "input", 1000); }), Catch::Contains("above the limit of 1000 bytes"));
  CHECK(io::read_input_file(big, "input", io::kMaxJsonInputBytes + 1).size() == io::kMaxJsonInputBytes + 1);
  CHECK_THAT(refusal([&] { io::read_input_file("", "material file", 10); }), Catch::Contains("empty"));
  CHECK_THAT(refusal([&] { io::load_material(dir + "/missing.json"); }), Catch::Contains("cannot open input file"));
}

// ---- class 4 ----

TEST_CASE("class 4: a truncated plugin, or a file that is not a shared object, is refused before dlopen") {
  const std::string dir = temp_dir("plugins");
  const std::string whole = read(HERTZMORPH_TEST_PLUGIN_PATH);
  for (const std::size_t keep : {whole.size() / 2, whole.size() - 1, std::size_t{64}, std::size_t{10}}) {
    const std::string cut = dir + "/cut_" + std::to_string(keep) + ".so";
    std::ofstream(cut, std::ios::binary) << whole.substr(0, keep);
    try {
      host::PluginLibrary library(cut);
      FAIL("a plugin cut to " << keep << " bytes was loaded");
    } catch (const host::PluginError& e) {
      CHECK_THAT(e.what(), Catch::Contains(cut) && (Catch::Contains("truncated") || Catch::Contains("no ELF header")));
    }
  }
  { std::ofstream(dir + "/text.so") << "not a library\n"; }
  CHECK_THROWS_WITH(host::PluginLibrary(dir + "/text.so"), Catch::Contains("not a shared library"));
  CHECK_THROWS_WITH(host::PluginLibrary("/dev/zero"), Catch::Contains("character device"));
  CHECK_THROWS_WITH(host::PluginLibrary(dir), Catch::Contains("a directory"));
}

TEST_CASE("class 4: a relative --model path is the current directory's, and the identity names the file") {
  const std::filesystem::path plugin(HERTZMORPH_TEST_PLUGIN_PATH);
  const std::filesystem::path before = std::filesystem::current_path();
  std::filesystem::current_path(plugin.parent_path());
  struct Back {
    std::filesystem::path to;
    ~Back() { std::filesystem::current_path(to); }
  } back{before};
  // A bare file name: dlopen would search the system's library path and not find it.
  const host::PluginLibrary library(plugin.filename().string());
  CHECK(std::filesystem::path(library.path()).is_absolute());
  CHECK(std::filesystem::equivalent(library.path(), plugin));
  const host::PluginIdentity& id = library.identity();
  CHECK(id.name == "contactmodelmechanical3dhertzmorph");
  CHECK(id.hash.size() == 16);
  CHECK(id.hash == fmt::format("{:016x}", io::fnv1a64(read(plugin.string()))));
  CHECK(id.to_json().at("version") == fmt::format("{}.{}", library.major_version(), library.minor_version()));
}

TEST_CASE("class 4: whatever a plugin throws or returns is caught and checked at the boundary, naming plugin and call") {
  const host::PluginLibrary library(HERTZMORPH_TEST_HOSTILE_PLUGIN_PATH);
  const host::ModelPtr prototype = library.create_checked_instance();
  experiments::CollideConfig config;  // an impact through the engine, which reads what the model returns
  config.a = {0.5, 0.25, 0.0063};
  config.b = std::nullopt;
  CHECK_NOTHROW(experiments::run_collide(*prototype, config));  // well-behaved when not told otherwise
  const struct {
    const char* mode;
    const char* call;
    const char* what;
  } cases[] = {{"throw_int", "forceDisplacementLaw()", "not a std::exception"},
               {"throw_std", "forceDisplacementLaw()", "failed on purpose"},
               {"huge_force", "getForce()", "1e+300"},
               {"nan_force", "getForce()", "not a finite number"},
               {"negative_stiffness", "getEffectiveTranslationalStiffness()", "negative"},
               {"null_clone", "clone()", "null"}};
  for (const auto& c : cases) {
    const HostileMode mode(c.mode);
    try {
      experiments::run_collide(*prototype, config);
      FAIL("mode " << c.mode << ": the run went on");
    } catch (const host::PluginCallError& e) {
      INFO(c.mode << ": " << e.what());
      CHECK_THAT(e.what(), Catch::Contains("contactmodelmechanical3dhostile") && Catch::Contains(library.path()) &&
                               Catch::Contains(c.call) && Catch::Contains(c.what));
    }
  }
  // Energies and moments, read directly.
  const host::ModelPtr model = host::make_contact_model(*prototype);
  {
    const HostileMode mode("nan_energy");
    CHECK_THROWS_AS(model->getEnergy(1), host::PluginCallError);
  }
  {
    const HostileMode mode("huge_moment");
    CHECK_THROWS_WITH(model->getMomentOn2(), Catch::Contains("getMomentOn2()") && Catch::Contains("above 1e+24"));
  }
  {
    const HostileMode mode("throw_create");
    CHECK_THROWS_WITH(library.create_checked_instance(), Catch::Contains("createInstance()") &&
                                                             Catch::Contains("not a std::exception"));
  }
  // A refusal of the interface's own kind (InputError) passes through as bad input.
  CHECK_THROWS_AS(model->setProperty(model->getPropertyIndex("friction"), plugin::PropertyValue{-1.0}), InputError);
}

// ---- class 5 ----

TEST_CASE("class 5: a run that cannot finish is refused before it starts, with the estimate") {
  experiments::TwoParticleConfig two;
  two.shape = {0.5, 0.25, 0.0063};
  two.timestep = 1e-16;  // was: an int overflow, one step, PASSED
  const host::PluginLibrary library(HERTZMORPH_TEST_PLUGIN_PATH);
  const host::ModelPtr prototype = library.create_checked_instance();
  CHECK_THAT(refusal([&] { experiments::run_twoparticle(*prototype, two); }),
             Catch::Contains("timestep = 1e-16") && Catch::Contains("7e+10 steps") && Catch::Contains("budget"));
  experiments::TriaxialConfig tri = tiny_config(temp_dir("budget"));
  tri.loading = experiments::LoadingControl::wall_speed;
  tri.loading_value = 1e-308;  // was: 0 % for ever
  CHECK_THAT(refusal([&] { experiments::check_triaxial_config(tri); }),
             Catch::Contains("wall_speed = 1e-308") && Catch::Contains("budget"));
  tri.loading = experiments::LoadingControl::strain_rate;
  tri.loading_value = 1e-6;
  CHECK_THAT(refusal([&] { experiments::check_triaxial_config(tri); }), Catch::Contains("strain_rate = 1e-06") && Catch::Contains("steps"));
  tri.loading_value = 1.0;
  CHECK_NOTHROW(experiments::check_triaxial_config(tri));
  tri.max_stage_steps = 1000000000000ULL;
  CHECK_THAT(refusal([&] { experiments::check_triaxial_config(tri); }), Catch::Contains("max_stage_steps = 1000000000000"));
}

// Issue 33, class 4: budgets in work. The estimates by hand (P3 at 6.3 mm: dt = 1.45e-6 s, the
// quick scale's preparation caps 2 x 40,000 steps): shearing 0.25 at 1 /s takes 0.25 / 1.45e-6 =
// 172,400 steps, 252,400 with the preparation.
TEST_CASE("class 4: budgets count the work, name the fields and yield to exceed_budget") {
  experiments::TriaxialConfig c = tiny_config(temp_dir("work"));
  c.max_stage_steps = 0;  // the quick scale's cap, 40,000
  c.loading = experiments::LoadingControl::strain_rate;
  c.loading_value = 1.0;
  c.final_axial_strain = 0.25;
  c.particles = 500;
  const experiments::WorkEstimate w = experiments::triaxial_work(c);
  CHECK(w.steps == Approx(80000.0 + 0.25 / 1.45e-6).epsilon(0.003));  // dt = 1.45e-6 s to three digits (docs/validation.md)
  CHECK(w.body_steps() == Approx(500.0 * w.steps));
  // Rows: 0.25 / 0.0025 + 1 while shearing, 80,000 / 2,000 while preparing, 3 stage ends.
  CHECK(w.history_rows == Approx(144.0));
  CHECK(w.checkpoint_bytes == Approx(500.0 * 5000.0 + 144.0 * 250.0));
  CHECK_NOTHROW(experiments::check_triaxial_config(c));
  c.particles = 100000;
  c.loading_value = 1e-3;  // 1.72e8 steps x 1e5 bodies
  CHECK_THAT(refusal([&] { experiments::check_triaxial_config(c); }),
             Catch::StartsWith("particles = 100000: the run would take about 1.72e13 body-steps") &&
                 Catch::Contains("at most 580 particles") && Catch::Contains("give exceed_budget"));
  c.exceed_budget = true;
  CHECK_NOTHROW(experiments::check_triaxial_config(c));
  // A checkpoint read back is not held to the budgets (they are checked before a new run).
  c.exceed_budget = false;
  CHECK_NOTHROW(experiments::check_triaxial_config(c, false));
  c.particles = 500;
  c.loading_value = 1.0;
  c.checkpoint_interval = 0.1;  // 2.536e6 bytes / 0.1 s = 2.5e7 bytes per second, over 1e7
  CHECK_THAT(refusal([&] { experiments::check_triaxial_config(c); }),
             Catch::StartsWith("checkpoint_interval = 0.1 s: a checkpoint of about 2.54e6 bytes") &&
                 Catch::Contains("at least 0.254 s"));
  c.checkpoint_interval = 0.3;
  CHECK_NOTHROW(experiments::check_triaxial_config(c));
}

// Issue 33, class 7: the confinement check is saved with the run, and read as on when a
// configuration from before it lacks the key.
TEST_CASE("class 7: check_confinement is saved, and on when absent") {
  experiments::TriaxialConfig c = tiny_config(temp_dir("confine"));
  nlohmann::json j = experiments::triaxial_config_json(c);
  CHECK(j.at("check_confinement") == false);
  CHECK_FALSE(experiments::triaxial_config_from_json(j).check_confinement);
  j.erase("check_confinement");
  CHECK(experiments::triaxial_config_from_json(j).check_confinement);
  j["check_confinement"] = "no";
  CHECK_THAT(refusal([&] { experiments::triaxial_config_from_json(j); }), Catch::Contains("check_confinement must be true or false"));
}

// ---- class 3 ----

TEST_CASE("class 3: a directory belongs to one run") {
  const std::string dir = temp_dir("owner");
  io::RunFiles files;
  files.markers = {"run.json", "checkpoint.hmc", "summary.json"};
  files.files = {"run.json", "checkpoint.hmc", "summary.json", "history.csv"};
  files.subdirectories = {"vtu"};
  CHECK_NOTHROW(io::claim_run_directory(dir + "/fresh", "--out", false, files));
  { std::ofstream(dir + "/fresh/checkpoint.hmc") << "x"; }
  { std::ofstream(dir + "/fresh/history.csv") << "x"; }
  { std::ofstream(dir + "/fresh/notes.txt") << "mine"; }
  CHECK_THAT(refusal([&] { (void)io::claim_run_directory(dir + "/fresh", "--out", false, files); }),
             Catch::Contains("already holds a run") && Catch::Contains("--resume") && Catch::Contains("--overwrite"));
  CHECK_NOTHROW(io::claim_run_directory(dir + "/fresh", "--out", true, files));
  CHECK_FALSE(std::filesystem::exists(dir + "/fresh/checkpoint.hmc"));
  CHECK_FALSE(std::filesystem::exists(dir + "/fresh/history.csv"));
  CHECK(std::filesystem::exists(dir + "/fresh/notes.txt"));  // not the run's: left alone
  CHECK_THAT(refusal([&] { io::check_writable_directory("", "--out"); }), Catch::Contains("--out") && Catch::Contains("empty"));
  CHECK_THAT(refusal([&] { io::check_writable_directory(dir + "/fresh/notes.txt", "--out"); }),
             Catch::Contains("not a directory"));
  if (::geteuid() != 0) {  // root writes anywhere
    std::filesystem::create_directories(dir + "/locked");
    std::filesystem::permissions(dir + "/locked", std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
    CHECK_THAT(refusal([&] { io::check_writable_directory(dir + "/locked", "--out"); }), Catch::Contains("not writable"));
  }
  CHECK_THAT(refusal([&] { io::check_writable_directory("/proc/hertzmorph_cannot_be_here", "--out"); }),
             Catch::Contains("cannot create"));
}

TEST_CASE("class 3: a checkpoint copied from another run is refused in this run's directory") {
  const host::PluginLibrary library(HERTZMORPH_TEST_PLUGIN_PATH);
  const host::ModelPtr prototype = library.create_checked_instance();
  const std::string root = temp_dir("identity");
  auto interrupted = [&](const std::string& name, std::uint64_t seed, Convention convention) {
    experiments::TriaxialConfig c = tiny_config(root + "/" + name);
    c.seed = seed;
    c.convention = convention;
    c.stop_at_step = 200;
    c.plugin = library.identity().to_json();
    REQUIRE_FALSE(experiments::run_triaxial(*prototype, c).completed);
    return c.out_dir;
  };
  const std::string a = interrupted("a", 1, Convention::paper), b = interrupted("b", 2, Convention::paper),
                    c = interrupted("c", 1, Convention::hertz);
  const std::string own = read(a + "/checkpoint.hmc");
  for (const std::string& other : {b, c}) {
    std::filesystem::copy_file(other + "/checkpoint.hmc", a + "/checkpoint.hmc",
                               std::filesystem::copy_options::overwrite_existing);
    CHECK_THAT(refusal([&] { experiments::resume_triaxial(*prototype, a, nullptr, 0, false, 1, library.identity().to_json()); }),
               Catch::Contains("belongs to another run") && Catch::Contains(other == b ? "seed" : "convention"));
  }
  // Another plugin (here: the same file under another hash) is refused.
  std::ofstream(a + "/checkpoint.hmc", std::ios::binary) << own;
  nlohmann::json other_plugin = library.identity().to_json();
  other_plugin["hash"] = "0123456789abcdef";
  CHECK_THAT(refusal([&] { experiments::resume_triaxial(*prototype, a, nullptr, 0, false, 1, other_plugin); }),
             Catch::Contains("began with the plugin") && Catch::Contains("0123456789abcdef"));
  // A stop step the checkpoint (at step 200) has reached is refused: it would never be reached.
  for (std::uint64_t stop : {100u, 200u})
    CHECK_THAT(refusal([&] { experiments::resume_triaxial(*prototype, a, nullptr, stop, false, 1, library.identity().to_json()); }),
               Catch::Contains(fmt::format("--stop-at-step = {}", stop)) && Catch::Contains("at step 200 already") &&
                   Catch::Contains("valid values are above 200"));
  // Its own checkpoint resumes.
  CHECK(experiments::resume_triaxial(*prototype, a, nullptr, 0, false, 1, library.identity().to_json()).completed);
}

// ---- class 9 ----

TEST_CASE("class 9: a hand-made checkpoint with a recomputed checksum is validated as strictly as a new state") {
  const host::PluginLibrary library(HERTZMORPH_TEST_PLUGIN_PATH);
  const host::ModelPtr prototype = library.create_checked_instance();
  experiments::TriaxialConfig c = tiny_config(temp_dir("restore"));
  c.stop_at_step = 200;
  REQUIRE_FALSE(experiments::run_triaxial(*prototype, c).completed);
  const nlohmann::json good = io::read_checkpoint(c.out_dir + "/checkpoint.hmc");
  auto refused = [&](const std::function<void(nlohmann::json&)>& edit, const std::string& what) {
    nlohmann::json bad = good;
    edit(bad);
    io::write_checkpoint(c.out_dir + "/checkpoint.hmc", bad);  // a valid header and checksum
    INFO(what);
    CHECK_THAT(refusal([&] { experiments::resume_triaxial(*prototype, c.out_dir, nullptr, 0, false); }),
               Catch::Contains(what));
  };
  refused([](nlohmann::json& j) { j["driver"]["stage"] = 7; }, "stage = 7 is out of range");
  refused([](nlohmann::json& j) { j["driver"]["stage"] = -1; }, "stage must be an integer");
  refused([](nlohmann::json& j) { j["driver"]["stage_steps"] = -5; }, "stage_steps must be an integer");
  refused([](nlohmann::json& j) { j["driver"]["timestep"] = 0.0; }, "timestep = 0 is out of range");
  // Within (0, 1] s but no run's: 1e-300 s ran on into "contact force 1e293"; 1 s is far above the
  // critical timestep of the 6.3 mm P3 (about 1e-6 s). Each refusal names the field and the range.
  refused([](nlohmann::json& j) { j["driver"]["timestep"] = 1e-300; },
          "checkpoint driver.timestep = 1e-300 s: the run would take about");
  refused([](nlohmann::json& j) { j["driver"]["timestep"] = 1.0; },
          "checkpoint driver.timestep = 1 s is above the critical timestep");
  refused([](nlohmann::json& j) { j["driver"]["rows"][0][2] = 9.0; }, "rows[0][stage] = 9 is out of range");  // history_csv indexed the stage names with it
  refused([](nlohmann::json& j) { j["driver"]["rows"][0] = {1.0, 2.0}; }, "rows[0] must hold");
  refused([](nlohmann::json& j) { j["driver"]["frames"] = {{{"time", 0.0}, {"file", "../../x"}, {"part", 0}}}; },
          "must be a file name");
  refused([](nlohmann::json& j) { j["config"]["kinds"][0]["equivalent_diameter"] = 0.0; }, "equivalent");
  // The restored state: zero semi-axes in a body (the scene's own JSON), whatever its layout.
  std::function<bool(nlohmann::json&)> zero_axes = [&](nlohmann::json& v) -> bool {
    if (v.is_object()) {
      for (const char* key : {"axes", "semi_axes"})
        if (v.contains(key) && v[key].is_array() && !v[key].empty()) {
          nlohmann::json& first = v[key][0];
          if (first.is_array()) first[0] = 0.0;
          else if (first.is_number()) first = 0.0;
          else continue;
          return true;
        }
      for (auto& item : v.items())
        if (zero_axes(item.value())) return true;
    } else if (v.is_array()) {
      for (auto& item : v)
        if (zero_axes(item)) return true;
    }
    return false;
  };
  nlohmann::json bad = good;
  REQUIRE(zero_axes(bad["scene"]));
  io::write_checkpoint(c.out_dir + "/checkpoint.hmc", bad);
  CHECK_THROWS_AS(experiments::resume_triaxial(*prototype, c.out_dir, nullptr, 0, false), InputError);
  // The untouched checkpoint still resumes.
  io::write_checkpoint(c.out_dir + "/checkpoint.hmc", good);
  CHECK(experiments::resume_triaxial(*prototype, c.out_dir, nullptr, 0, false).completed);
}

// ---- inputs: no key both accepted and ignored, no name twice, names safe as path parts ----

namespace {
std::string write_file(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}
}  // namespace

TEST_CASE("inputs: a key given twice, an unknown key, an ignored key or an unsafe name is refused by name") {
  const std::string dir = temp_dir("input_keys");
  const std::string particle = R"({"aspect_ratio": 0.5, "sphericity": 0.25, "equivalent_diameter": 0.0063})";
  // A shape library defining P3 twice (the second won) and a sample twice.
  const std::string twice = write_file(dir + "/twice.json", R"({"particles": {"P3": )" + particle + R"(, "P3": )" +
                                                                particle + "}}");
  CHECK_THAT(refusal([&] { io::load_shapes(twice); }),
             Catch::Contains("shape file " + twice) && Catch::Contains("the key 'P3' is given twice in 'particles'"));
  const std::string top_twice = write_file(dir + "/top_twice.json", R"({"particles": {}, "particles": {}})");
  CHECK_THAT(refusal([&] { io::load_shapes(top_twice); }), Catch::Contains("the key 'particles' is given twice at the top level"));
  // A material key twice: {"friction": 0.3, "friction": 0.9} ran with 0.9.
  const std::string material_twice = write_file(dir + "/material_twice.json", R"({"friction": 0.3, "friction": 0.9})");
  CHECK_THAT(refusal([&] { io::load_material(material_twice); }), Catch::Contains("the key 'friction' is given twice"));
  // Unknown keys in a shape library's particle and sample, and in a mix file's entry.
  const std::string typo = write_file(dir + "/typo.json", R"({"particles": {"P3": {"aspect_ratio": 0.5, "sphericity": 0.25,
      "equivalent_diameter": 0.0063, "aspect": 2}}})");
  CHECK_THAT(refusal([&] { io::load_shapes(typo); }), Catch::Contains("particle P3: unknown key 'aspect'"));
  const std::string sample_typo = write_file(dir + "/sample_typo.json", R"({"particles": {"P3": )" + particle +
                                                                            R"(}, "samples": {"S": {"particle": "P3", "porosity": 0.3}}})");
  CHECK_THAT(refusal([&] { io::load_shapes(sample_typo); }), Catch::Contains("sample S: unknown key 'porosity'"));
  const io::ShapeLibrary library = io::load_shapes(write_file(dir + "/good.json", R"({"particles": {"P3": )" + particle + "}}"));
  std::string name;
  const std::string mix_typo = write_file(dir + "/mix_typo.json", R"({"particles": [{"shape": "P3", "fraction": 1.0}]})");
  CHECK_THAT(refusal([&] { experiments::load_mix(mix_typo, library, name); }),
             Catch::Contains("particles[0]: unknown key 'fraction'"));
  // The Section 4.1 conditions in a material file were checked and ignored: now refused, naming the option.
  const std::string conditions = write_file(dir + "/conditions.json", R"({"friction": 0.3, "confining_pressure": 1e5})");
  CHECK_THAT(refusal([&] { io::load_material(conditions); }),
             Catch::Contains("'confining_pressure' is a condition of the triaxial test") && Catch::Contains("--confining-pressure"));
  const std::string prep = write_file(dir + "/prep.json", R"({"generation_friction": 0.2})");
  CHECK_THAT(refusal([&] { io::load_material(prep); }), Catch::Contains("--prep-friction"));
  // Names that become path components: a sample "/../../x" wrote above the working directory.
  const std::string escape = write_file(dir + "/escape.json", R"({"particles": {"P3": )" + particle +
                                                                  R"(}, "samples": {"/../../x": {"particle": "P3"}}})");
  CHECK_THAT(refusal([&] { io::load_shapes(escape); }),
             Catch::Contains("the name '/../../x' is not a safe name for files"));
  const std::string dotted = write_file(dir + "/dotted.json", R"({"particles": {"..": )" + particle + "}}");
  CHECK_THAT(refusal([&] { io::load_shapes(dotted); }), Catch::Contains("the name '..' is not a safe name"));
  const std::string mix_name = write_file(dir + "/mix_name.json", R"({"name": "a/b", "particles": [{"shape": "P3", "number_fraction": 1.0}]})");
  CHECK_THAT(refusal([&] { experiments::load_mix(mix_name, library, name); }), Catch::Contains("the name 'a/b' is not a safe name"));
  // The shipped files pass every check.
  CHECK_NOTHROW(io::load_shapes(io::default_data_directory() + "/shapes.json"));
  CHECK_NOTHROW(io::load_material(io::default_data_directory() + "/material_table1.json"));
  CHECK_NOTHROW(experiments::load_mix(io::default_data_directory() + "/mix_p1_p5_glass.json",
                                      io::load_shapes(io::default_data_directory() + "/shapes.json"), name));
  CHECK_NOTHROW(experiments::load_mix(io::default_data_directory() + "/mix_spheres_polydisperse.json",
                                      io::load_shapes(io::default_data_directory() + "/shapes.json"), name));
  std::filesystem::remove_all(dir);
}

// ---- live runs: a run directory belongs to one live process (io/run_directory.h) ----

TEST_CASE("live runs: a directory's lock is held by one live run, and a refusal says whether its run is running, "
          "interrupted, finished or stopped") {
  const std::string dir = temp_dir("live");
  io::RunFiles files;
  files.markers = {"run.json", "checkpoint.hmc", "summary.json"};
  files.files = {"run.json", "checkpoint.hmc", "summary.json", "history.csv"};
  const std::string run = dir + "/run";
  CHECK(io::running_process(run) == 0);  // no directory, no lock file
  {
    const io::RunLock lock = io::claim_run_directory(run, "--out", false, files);
    REQUIRE(lock.held());
    CHECK(io::running_process(run) == static_cast<long>(::getpid()));
    // A second claim (another open of the lock file: flock locks conflict within one process too)
    // is refused while the first holds it, with or without --overwrite, and so is a --resume.
    for (const bool overwrite : {false, true})
      CHECK_THAT(refusal([&] { (void)io::claim_run_directory(run, "--out", overwrite, files); }),
                 Catch::Contains("--out " + run + ": a run is running in it (process " + std::to_string(::getpid()) + ")"));
    CHECK_THAT(refusal([&] { (void)io::lock_run_directory(run, "--resume", "a run"); }),
               Catch::Contains("--resume " + run + ": a run is running in it"));
    { std::ofstream(run + "/run.json") << "{}"; }
  }
  CHECK(io::running_process(run) == 0);  // released with the lock
  CHECK(std::filesystem::exists(run + "/" + io::kLockFileName));  // never removed (see run_directory.h)
  // No process runs it now: what the directory holds is said as it is.
  CHECK_THAT(refusal([&] { (void)io::claim_run_directory(run, "--out", false, files); }),
             Catch::Contains("no process is running it") && Catch::Contains("stopped before it wrote a checkpoint or a summary"));
  { std::ofstream(run + "/summary.json") << "{}"; }
  CHECK_THAT(refusal([&] { (void)io::claim_run_directory(run, "--out", false, files); }), Catch::Contains("it finished (summary.json)"));
  { std::ofstream(run + "/checkpoint.hmc") << "x"; }
  CHECK_THAT(refusal([&] { (void)io::claim_run_directory(run, "--out", false, files); }),
             Catch::Contains("it was interrupted (checkpoint.hmc): continue it with --resume " + run));
  // --overwrite removes the run's files and the temporary files a killed run's writes left.
  { std::ofstream(run + "/summary.json.12345-0.tmp") << "half"; }
  { std::ofstream(run + "/notes.txt") << "mine"; }
  {
    const io::RunLock lock = io::claim_run_directory(run, "--out", true, files);
    CHECK(lock.held());
  }
  for (const char* gone : {"run.json", "summary.json", "checkpoint.hmc", "summary.json.12345-0.tmp"})
    CHECK_FALSE(std::filesystem::exists(run + "/" + gone));
  CHECK(std::filesystem::exists(run + "/notes.txt"));
}

TEST_CASE("live runs: a write's temporary file is its own, never another writer's") {
  const std::string dir = temp_dir("temporaries");
  const std::string target = dir + "/summary.json";
  // Another process's write in progress (the one fixed name every process used): left alone.
  { std::ofstream(target + ".tmp") << "another writer's"; }
  io::write_file_atomically(target, "mine\n");
  CHECK(read(target) == "mine\n");
  CHECK(read(target + ".tmp") == "another writer's");
  // Two writers of one target at once (two runs in one directory used to fail "cannot rename
  // summary.json.tmp"): every write succeeds and the file is always one writer's whole text.
  std::atomic<int> failures{0};
  auto writer = [&](char c) {
    const std::string text(4096, c);
    for (int k = 0; k < 300; ++k) try {
        io::write_file_atomically(target, text);
      } catch (const std::exception&) {
        ++failures;
      }
  };
  std::thread a(writer, 'a'), b(writer, 'b');
  a.join();
  b.join();
  CHECK(failures.load() == 0);
  const std::string last = read(target);
  CHECK((last == std::string(4096, 'a') || last == std::string(4096, 'b')));
  std::size_t left = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".tmp" && entry.path().filename() != "summary.json.tmp") ++left;
  CHECK(left == 0);
}

// ---- damaged plugins: checked before dlopen, loaded from a private copy (host/plugin_library.h) ----

namespace {

// The plugin's bytes with its dynamic section (the PT_DYNAMIC segment) changed by `damage`, which
// gets the bytes, the section's file offset and its size; or its PT_DYNAMIC header zeroed.
std::string damaged_plugin(const std::string& dir, const std::string& name,
                           const std::function<void(std::string&, std::size_t, std::size_t)>& damage) {
  std::string bytes = read(HERTZMORPH_TEST_PLUGIN_PATH);
  Elf64_Ehdr header;
  std::memcpy(&header, bytes.data(), sizeof header);
  for (unsigned k = 0; k < header.e_phnum; ++k) {
    Elf64_Phdr segment;
    const std::size_t at = header.e_phoff + std::size_t{k} * header.e_phentsize;
    std::memcpy(&segment, bytes.data() + at, sizeof segment);
    if (segment.p_type != PT_DYNAMIC) continue;
    if (name == "header_zeroed")
      std::memset(bytes.data() + at, 0, sizeof segment);
    else
      damage(bytes, segment.p_offset, segment.p_filesz);
    const std::string path = dir + "/" + name + ".so";
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }
  FAIL("the plugin has no PT_DYNAMIC");
  return {};
}

// Sets the value of the first dynamic entry with `tag`.
void set_dynamic(std::string& bytes, std::size_t offset, std::size_t size, std::int64_t tag, std::uint64_t value) {
  for (std::size_t at = offset; at + sizeof(Elf64_Dyn) <= offset + size; at += sizeof(Elf64_Dyn)) {
    Elf64_Dyn entry;
    std::memcpy(&entry, bytes.data() + at, sizeof entry);
    if (entry.d_tag != tag) continue;
    entry.d_un.d_val = value;
    std::memcpy(bytes.data() + at, &entry, sizeof entry);
    return;
  }
  FAIL("no dynamic entry with tag " << tag);
}

// Sets an environment variable for a scope, then puts back what was there.
struct ScopedEnvironment {
  ScopedEnvironment(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnvironment() {
    if (old_) ::setenv(name_, old_->c_str(), 1);
    else ::unsetenv(name_);
  }
  const char* name_;
  std::optional<std::string> old_;
};

}  // namespace

TEST_CASE("damaged plugins: what the dynamic loader would trust is checked before dlopen, naming the file and the fault") {
  // Each of these crashed inside dlopen (SIGSEGV) or was refused only by it.
  const std::string dir = temp_dir("damaged");
  const auto fill = [](char c) {
    return [c](std::string& b, std::size_t offset, std::size_t size) { std::memset(b.data() + offset, c, size); };
  };
  const auto set = [](std::int64_t tag, std::uint64_t value) {
    return [tag, value](std::string& b, std::size_t offset, std::size_t size) { set_dynamic(b, offset, size, tag, value); };
  };
  // The DT_NULL terminator overwritten: the last entry of the section becomes a DT_FLAGS.
  const auto unterminated = [](std::string& b, std::size_t offset, std::size_t size) {
    for (std::size_t at = offset; at + sizeof(Elf64_Dyn) <= offset + size; at += sizeof(Elf64_Dyn)) {
      Elf64_Dyn entry{};
      entry.d_tag = DT_FLAGS;
      Elf64_Dyn old;
      std::memcpy(&old, b.data() + at, sizeof old);
      if (old.d_tag == DT_NULL) std::memcpy(b.data() + at, &entry, sizeof entry);
    }
  };
  const struct {
    const char* name;
    std::function<void(std::string&, std::size_t, std::size_t)> damage;
    const char* fault;
  } cases[] = {
      {"header_zeroed", nullptr, "no dynamic section (no PT_DYNAMIC program header)"},
      {"zeroed", fill('\0'), "has no DT_STRSZ"},
      {"filled", fill('\xff'), "entry 0 has the tag -1, which is not a dynamic tag"},
      {"unterminated", unterminated, "is DT_NULL: the section does not end within itself"},
      {"strtab_outside", set(DT_STRTAB, std::uint64_t{1} << 40), "DT_STRTAB (address 0x10000000000"},
      {"strsz_huge", set(DT_STRSZ, std::uint64_t{1} << 40), "DT_STRTAB"},
      {"symtab_outside", set(DT_SYMTAB, std::uint64_t{1} << 40), "DT_SYMTAB"},
      {"relasz_ragged", set(DT_RELASZ, 25), "not a whole number of relocations"},
      {"init_array_outside", set(DT_INIT_ARRAY, std::uint64_t{1} << 40), "DT_INIT_ARRAY"},
  };
  for (const auto& c : cases) {
    const std::string path = damaged_plugin(dir, c.name, c.damage);
    INFO(c.name);
    try {
      host::check_shared_object(path);
      FAIL("accepted");
    } catch (const host::PluginError& e) {
      CHECK_THAT(e.what(), Catch::Contains("contact-model plugin " + path + " is damaged") && Catch::Contains(c.fault) &&
                               Catch::Contains("not loaded"));
    }
    CHECK_THROWS_AS(host::PluginLibrary(path), host::PluginError);
  }
  // The undamaged plugin passes the same checks.
  CHECK_NOTHROW(host::check_shared_object(HERTZMORPH_TEST_PLUGIN_PATH));
  CHECK_NOTHROW(host::check_shared_object(HERTZMORPH_TEST_HOSTILE_PLUGIN_PATH));
}

TEST_CASE("damaged plugins: the library runs from a private copy of the bytes it hashed, removed at once") {
  const std::string dir = temp_dir("private_copy");
  const std::string temporary = temp_dir("private_copy_tmp");
  const ScopedEnvironment tmpdir("TMPDIR", temporary);
  const std::string plugin = dir + "/plugin.so";
  std::filesystem::copy_file(HERTZMORPH_TEST_PLUGIN_PATH, plugin);
  const std::string bytes = read(plugin);
  const host::PluginLibrary library(plugin);
  CHECK(library.identity().path == plugin);
  CHECK(library.identity().hash == fmt::format("{:016x}", io::fnv1a64(bytes)));
  CHECK(std::filesystem::is_empty(temporary));  // the private copy's name is gone already
  // The file the plugin came from is truncated, then rewritten in place (`cp new.so` over it): the
  // loaded library is not that file, so nothing faults (the old mapping of the file gave SIGBUS).
  { std::ofstream(plugin, std::ios::binary | std::ios::trunc) << "rewritten\n"; }
  host::ModelPtr model = library.create_checked_instance();
  CHECK(model->getName() == "hertzmorph");
  host::ModelPtr copy = host::make_contact_model(*model);
  CHECK(copy->getProperties() == model->getProperties());
  CHECK(library.identity().hash == fmt::format("{:016x}", io::fnv1a64(bytes)));  // what was loaded
  // A second library of the same file is its own copy, and the file as it is now is refused.
  CHECK_THROWS_WITH(host::PluginLibrary(plugin), Catch::Contains("not a shared library"));
  // Where the private copy cannot be made, the refusal names the place and how to change it.
  const ScopedEnvironment nowhere("TMPDIR", dir + "/no/such/directory");
  std::filesystem::copy_file(HERTZMORPH_TEST_PLUGIN_PATH, dir + "/again.so");
  CHECK_THROWS_WITH(host::PluginLibrary(dir + "/again.so"),
                    Catch::Contains("cannot create its private copy in " + dir + "/no/such/directory ($TMPDIR)"));
}
