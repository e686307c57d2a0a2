// Fuzzes the harness's input files: the first byte picks the loader, the rest is the file.
// Over 600 lines on purpose: one libFuzzer target (one LLVMFuzzerTestOneInput) for every loader,
// so that one corpus and one run cover them all (scripts/fuzz.sh).
//   0 io::load_material (harness/io/inputs.cpp)          material files (data/material_table1.json)
//   1 io::load_shapes (harness/io/inputs.cpp)            particle and sample definitions (data/shapes.json)
//   2 experiments::load_mix (harness/experiments/triaxial_config.cpp)  mix files, against data/shapes.json
//   3 experiments::triaxial_config_from_json (triaxial_config.cpp)     a run's configuration (checkpoints, summaries)
//   4 io::read_checkpoint (harness/io/checkpoint.cpp)     checksummed checkpoint files
//   5 io::read_input_file (harness/io/inputs.cpp), the bounded reader behind every loader: the
//     next byte picks what the path is (a regular file of the rest, a FIFO with no writer, a
//     directory, a link to /dev/zero, a sparse file just above the limit) and the limit
//   6 the plugin boundary (host::CheckedModel, harness/host/checked_model.cpp) around a hostile
//     in-process model whose every return (forces, moments, stiffnesses, energies, properties,
//     activity distance, clone) and throw (an int, a std::exception, an InputError) the bytes pick
//   7 the restore of `harness triaxial --resume DIR` (experiments::resume_triaxial: the driver's
//     state, engine::Scene::restore_state, the contacts' model archives, the run identity) on a
//     valid checkpoint changed by structured mutations and written with a valid header and
//     checksum (io::write_checkpoint), so that every input gets past the file's checks. The
//     checkpoint is made once per process by a tiny triaxial run (8 bodies, stopped in shearing:
//     walls, contacts with archives, stage records, history rows, VTU frames; about 0.2 s). The
//     bytes: a flags byte (mutations, 0-8; whether the directory has its run.json), then per
//     mutation a walk from the root to a node (an object's keys in sorted order) and what to do
//     there: another number (0, -0.0, -1, 1e308, a subnormal, the limits of int32, uint64, ...), a
//     nudged one (the next double, x 1e6, +-1, an integer for a double and back), a string, null,
//     a boolean, an empty container, a wrapped value, delete, duplicate, truncate or swap array
//     elements, a splice of another subtree, an extra key, or a mutation inside a string that holds
//     JSON (a contact's model archive). The resume is stopped before its first step (as by a
//     signal: it writes the restored state back as its checkpoint).
// Files are written to a per-process path under /tmp (loader 7: /dev/shm) and removed after use.
//
// Invariants (any violation aborts): the only exception a loader throws is hertzmorph::InputError
// (for 3, the bytes are parsed with nlohmann::json first, and a parse error there, or a number
// beyond double's range, is fine); no sanitizer report; what a loader accepts is in range (a
// material's numbers are finite and positive where they must be, every shape and mix kind valid
// for Eq 5, every sample's particle in the library). For 7, a state that resume accepts is valid:
// the checkpoint it writes back holds no non-finite number, semi-axes and masses > 0, the stage
// 0-2, non-negative integer step counts, the stage's steps within the scene's; and it resumes
// again. The three defects of the triaxial driver it found (R1-R3 below, tests/fuzz/README.md) are
// fixed; their reproducers are seeds.
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <iterator>
#include <limits>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <unistd.h>
#include <utility>

#include "experiments/triaxial.h"
#include "fuzz_input.h"
#include "hertzmorph_model.h"
#include "hertzmorph/input_error.h"
#include "hertzmorph/material.h"
#include "host/checked_model.h"
#include "host/plugin_library.h"
#include "io/checkpoint.h"
#include "io/input_file.h"
#include "io/inputs.h"
#include <filesystem>
#include <memory>
#include <sys/stat.h>

using namespace hertzmorph;

namespace {

const std::string& scratch_path() {
  static const std::string path = "/tmp/hertzmorph_fuzz_json_" + std::to_string(::getpid()) + ".json";
  return path;
}

void write_file(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) hertzmorph::fuzz::fail("the scratch file can be written", path);
}

const io::ShapeLibrary& shipped_shapes() {
  static const io::ShapeLibrary library = io::load_shapes(std::string(HERTZMORPH_FUZZ_DATA_DIR) + "/shapes.json");
  return library;
}

// An accepted shape is a valid one: Eq 5 takes it and gives finite, positive semi-axes.
void check_shape(const std::string& name, const ShapeParameters& shape) {
  try {
    const SemiAxes axes = semi_axes_eq5(shape);
    HERTZMORPH_FUZZ_CHECK(std::isfinite(axes.a) && std::isfinite(axes.b) && std::isfinite(axes.c) && axes.a > 0.0 &&
                              axes.b > 0.0 && axes.c > 0.0,
                          name);
  } catch (const InputError& error) {
    hertzmorph::fuzz::fail("an accepted shape is valid", name + ": " + error.what());
  }
}

void check_shapes(const io::ShapeLibrary& library) {
  HERTZMORPH_FUZZ_CHECK(library.names.size() == library.particles.size(), "");
  for (const auto& [name, shape] : library.particles) check_shape(name, shape);
  for (const auto& [name, sample] : library.samples)
    HERTZMORPH_FUZZ_CHECK(library.particles.count(sample.particle) == 1, name);
}

// ---- loader 5: the bounded reader against each kind of path ----

void fuzz_reader(hertzmorph::fuzz::Input& in, const std::uint8_t* data, std::size_t size) {
  const std::string base = "/tmp/hertzmorph_fuzz_reader_" + std::to_string(::getpid());
  std::error_code ec;
  std::filesystem::remove_all(base, ec);
  std::filesystem::create_directories(base, ec);
  struct Clean {
    std::string dir;
    ~Clean() {
      std::error_code ignored;
      std::filesystem::remove_all(dir, ignored);
    }
  } clean{base};
  const int kind = in.byte() % 5;
  const std::uint64_t limit = 1 + in.u16();
  const std::string path = base + "/input";
  std::string contents(reinterpret_cast<const char*>(data), size);
  switch (kind) {
    case 0: std::ofstream(path, std::ios::binary) << contents; break;
    case 1: HERTZMORPH_FUZZ_CHECK(::mkfifo(path.c_str(), 0600) == 0, path); break;
    case 2: std::filesystem::create_directories(path, ec); break;
    case 3: std::filesystem::create_symlink("/dev/zero", path, ec); break;
    default:
      std::ofstream(path, std::ios::binary) << contents;
      std::filesystem::resize_file(path, limit + 1 + contents.size() % 7, ec);
      break;
  }
  try {
    const std::string got = io::read_input_file(path, "fuzzed file", limit);
    HERTZMORPH_FUZZ_CHECK(kind == 0 && contents.size() <= limit && got == contents, "accepted a bad file");
  } catch (const InputError& error) {
    const std::string message = error.what();
    HERTZMORPH_FUZZ_CHECK(message.find(path) != std::string::npos, message);
    HERTZMORPH_FUZZ_CHECK(kind != 0 || contents.size() > limit, "refused a good file: " + message);
  }
}

// ---- loader 6: the plugin boundary around a hostile model ----

struct HostileError {};  // not a std::exception

class FuzzedModel final : public plugin::ContactModelMechanical {
 public:
  explicit FuzzedModel(std::shared_ptr<hertzmorph::fuzz::Input> in) : in_(std::move(in)) {}
  std::string getName() const override { return "fuzzed"; }
  int getMinorVersion() const override { return 0; }
  ContactModelMechanical* clone() const override {
    misbehave();
    return in_->byte() % 8 == 0 ? nullptr : new FuzzedModel(in_);
  }
  void copy(const ContactModelMechanical&) override { misbehave(); }
  void destroy() override { delete this; }
  std::string getProperties() const override { return "a,b"; }
  plugin::PropertyValue getProperty(unsigned) const override {
    misbehave();
    if (in_->flag()) return plugin::PropertyValue{in_->number()};
    return plugin::PropertyValue{Eigen::Vector3d(in_->number(), in_->number(), in_->number())};
  }
  bool setProperty(unsigned, const plugin::PropertyValue&) override { return misbehave(), in_->flag(); }
  bool getPropertyReadOnly(unsigned) const override { return misbehave(), false; }
  unsigned getPropertyIndex(std::string_view) const override { return misbehave(), 1; }
  bool validate(plugin::ContactState&, double) override { return misbehave(), true; }
  bool checkActivity(double) const override { return misbehave(), true; }
  double getActivityDistance() const override { return misbehave(), in_->number(); }
  bool isSliding() const override { return misbehave(), false; }
  bool forceDisplacementLaw(plugin::ContactState&, double) override { return misbehave(), true; }
  void propagateStateInformation(ContactModelMechanical&, const plugin::LocalAxes&, const plugin::LocalAxes&) override {
    misbehave();
  }
  void setForce(const Eigen::Vector3d&, double) override { misbehave(); }
  void resetForcesAndMoments() override { misbehave(); }
  bool isOKToDelete() const override { return misbehave(), true; }
  Eigen::Vector3d getForce() const override { return misbehave(), vector(); }
  Eigen::Vector3d getMomentOn1() const override { return misbehave(), vector(); }
  Eigen::Vector3d getMomentOn2() const override { return misbehave(), vector(); }
  plugin::EffectiveStiffness getEffectiveTranslationalStiffness() const override {
    return misbehave(), plugin::EffectiveStiffness{in_->number(), in_->number()};
  }
  plugin::EffectiveStiffness getEffectiveRotationalStiffness() const override {
    return misbehave(), plugin::EffectiveStiffness{in_->number(), in_->number()};
  }
  std::string getEnergies() const override { return "strain"; }
  double getEnergy(unsigned) const override { return misbehave(), in_->number(); }
  bool getEnergyAccumulate(unsigned) const override { return false; }
  void setEnergy(unsigned, double) override { misbehave(); }
  std::string archive() const override { return misbehave(), std::string("{}"); }
  void restore(const std::string&) override { misbehave(); }

 private:
  ~FuzzedModel() override = default;
  void misbehave() const {
    switch (in_->byte() % 16) {
      case 0: throw HostileError{};
      case 1: throw std::runtime_error("fuzzed failure");
      case 2: throw InputError("fuzzed refusal");
      case 3: throw 42;
      default: return;
    }
  }
  Eigen::Vector3d vector() const { return {in_->number(), in_->number(), in_->number()}; }
  std::shared_ptr<hertzmorph::fuzz::Input> in_;
};

bool bounded(double v, double max) { return std::isfinite(v) && std::abs(v) <= max; }

void fuzz_boundary(std::shared_ptr<hertzmorph::fuzz::Input> in) {
  std::unique_ptr<plugin::ContactModelMechanical, host::ModelDeleter> checked(
      new host::CheckedModel(new FuzzedModel(in), std::make_shared<const std::string>("fuzzed plugin")));
  plugin::ContactState state;
  for (int call = 0; call < 64 && !in->exhausted(); ++call) {
    try {
      switch (in->byte() % 12) {
        case 0: {
          const Eigen::Vector3d f = checked->getForce();
          for (int k = 0; k < 3; ++k) HERTZMORPH_FUZZ_CHECK(bounded(f[k], host::kMaxPluginForce), "force");
          break;
        }
        case 1: {
          const Eigen::Vector3d m = in->flag() ? checked->getMomentOn1() : checked->getMomentOn2();
          for (int k = 0; k < 3; ++k) HERTZMORPH_FUZZ_CHECK(bounded(m[k], host::kMaxPluginMoment), "moment");
          break;
        }
        case 2: {
          const auto k = in->flag() ? checked->getEffectiveTranslationalStiffness() : checked->getEffectiveRotationalStiffness();
          HERTZMORPH_FUZZ_CHECK(bounded(k.normal, host::kMaxPluginStiffness) && k.normal >= 0.0 &&
                                    bounded(k.shear, host::kMaxPluginStiffness) && k.shear >= 0.0,
                                "stiffness");
          break;
        }
        case 3: HERTZMORPH_FUZZ_CHECK(bounded(checked->getEnergy(1), host::kMaxPluginEnergy), "energy"); break;
        case 4: {
          const double d = checked->getActivityDistance();
          HERTZMORPH_FUZZ_CHECK(bounded(d, host::kMaxPluginActivityDistance) && d >= 0.0, "activity distance");
          break;
        }
        case 5: {
          const plugin::PropertyValue v = checked->getProperty(1);
          if (const double* x = std::get_if<double>(&v)) HERTZMORPH_FUZZ_CHECK(std::isfinite(*x), "property");
          if (const Eigen::Vector3d* x = std::get_if<Eigen::Vector3d>(&v)) HERTZMORPH_FUZZ_CHECK(x->allFinite(), "property");
          break;
        }
        case 6: {
          std::unique_ptr<plugin::ContactModelMechanical, host::ModelDeleter> copy(checked->clone());
          HERTZMORPH_FUZZ_CHECK(copy != nullptr && dynamic_cast<host::CheckedModel*>(copy.get()) != nullptr, "clone");
          copy->copy(*checked);
          break;
        }
        case 7: (void)checked->forceDisplacementLaw(state, 1e-8); break;
        case 8: (void)checked->validate(state, 1e-8); break;
        case 9: checked->resetForcesAndMoments(); break;
        case 10: (void)checked->archive(); break;
        default: (void)checked->setProperty(1, plugin::PropertyValue{1.0}); break;
      }
    } catch (const host::PluginCallError& error) {
      HERTZMORPH_FUZZ_CHECK(std::string(error.what()).find("fuzzed plugin") != std::string::npos, error.what());
    } catch (const InputError&) {
    }
  }
}

// ---- loader 7: structured mutations of a valid checkpoint, then the restore of --resume ----

// A checked HertzMorphModel linked in (as PluginLibrary::create_checked_instance gives it), the
// run directory the checkpoints are restored in, and a valid checkpoint's payload written there by
// a tiny triaxial run stopped in its shearing stage: bodies, walls and contacts with their
// model archives, the driver's stage records, history rows, fabric and VTU frames. Small on purpose
// (4 bodies, 9 contacts, 19 kB): parsing and writing the payload is most of an input's time.
constexpr std::uint64_t kResumeSetupSteps = 600;

struct ResumeSetup {
  host::ModelPtr prototype;
  std::string dir;
  nlohmann::json payload;
  std::string run_json;  // the directory's run.json, as the run wrote it
};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

const ResumeSetup& resume_setup() {
  static const ResumeSetup setup = [] {
    ResumeSetup s;
    static struct RemoveAtExit {
      std::string dir;
      ~RemoveAtExit() {
        std::error_code ignored;
        if (!dir.empty()) std::filesystem::remove_all(dir, ignored);
      }
    } remove_at_exit;
    s.prototype = host::ModelPtr(new host::CheckedModel(
        new plugin::HertzMorphModel(), std::make_shared<const std::string>("contact-model plugin hertzmorph (linked in)")));
    std::error_code ec;
    // In memory where there is /dev/shm: each input writes a checkpoint (fsync, rename).
    const std::string base = std::filesystem::is_directory("/dev/shm", ec) ? "/dev/shm" : "/tmp";
    s.dir = base + "/hertzmorph_fuzz_resume_" + std::to_string(::getpid());
    std::filesystem::remove_all(s.dir, ec);
    remove_at_exit.dir = s.dir;
    experiments::TriaxialConfig c;
    c.sample = "Shape3";
    c.kinds = {{"P3", {0.5, 0.25, 0.0063}, 1.0, std::nullopt}};
    c.particles = 4;
    c.boundary = experiments::TriaxialBoundary::walls;  // the walls close on the sample (wall_speed below)
    c.initial_solid_fraction = 0.1;
    c.max_stage_steps = 100;  // compaction and isotropic end on their cap at steps 100 and 200
    c.loading = experiments::LoadingControl::wall_speed;
    c.loading_value = 3.0;  // m/s: the top and bottom walls reach the sample within a few hundred steps
    c.final_axial_strain = 0.2;
    c.output_interval = 0.05;
    c.out_dir = s.dir;
    c.vtu = true;  // the 0 % snapshot's frames
    c.plots = false;
    c.progress = false;
    c.checkpoint_interval = 0.0;
    c.stop_at_step = kResumeSetupSteps;
    if (experiments::run_triaxial(*s.prototype, c).completed)
      hertzmorph::fuzz::fail("the set-up run stops at its step", std::to_string(c.stop_at_step));
    s.payload = io::read_checkpoint(s.dir + "/checkpoint.hmc");
    s.payload["driver"]["wall_time"] = 0.0;  // the one value that differs from run to run
    s.run_json = read_text(s.dir + "/run.json");
    // What the mutations start from (an engine change could take it away unnoticed).
    HERTZMORPH_FUZZ_CHECK(s.payload["driver"]["stage"] == 2 && !s.payload["scene"]["contacts"].empty() &&
                              !s.payload["driver"]["frames"].empty() && !s.payload["driver"]["stages"].empty(),
                          "loader 7's set-up: a shearing state with contacts, stage records and frames");
    if (const char* dump = std::getenv("HERTZMORPH_FUZZ_RESUME_SETUP"); dump != nullptr && dump[0] == '/')
      std::ofstream(dump) << s.payload.dump(1) << "\n";
    if (std::getenv("HERTZMORPH_FUZZ_RESUME_SETUP") != nullptr)
      std::fprintf(stderr, "loader 7 set-up: stage %d, %zu contacts, %zu walls, %zu rows, %zu frames, %zu payload bytes\n",
                   s.payload["driver"]["stage"].get<int>(), s.payload["scene"]["contacts"].size(),
                   s.payload["scene"]["walls"].size(), s.payload["driver"]["rows"].size(),
                   s.payload["driver"]["frames"].size(), s.payload.dump().size());
    return s;
  }();
  return setup;
}

// A node of the tree: from the root, while the node is a non-empty container and the next byte is
// below 0xE0 (7 in 8), into its child u16 % size (an object's keys in their sorted order). A leaf
// ends the walk without reading a byte. Templated for the payload being mutated and the constant
// original (the source of a splice).
template <class J>
struct Picked {
  J* node;
  J* parent = nullptr;  // null: the root
  std::string key;      // in an object parent
  std::size_t index = 0;  // in an array parent
};

template <class J>
Picked<J> pick(J& root, hertzmorph::fuzz::Input& in) {
  Picked<J> p{&root, nullptr, {}, 0};
  for (int depth = 0; depth < 32; ++depth) {
    J& node = *p.node;
    if (!node.is_structured() || node.empty() || in.byte() >= 0xE0) break;
    const std::size_t i = in.u16() % node.size();
    p.parent = p.node;
    if (node.is_object()) {
      auto it = node.begin();
      std::advance(it, static_cast<std::ptrdiff_t>(i));
      p.key = it.key();
      p.node = &it.value();
    } else {
      p.index = i;
      p.node = &node[i];
    }
  }
  return p;
}

// Numbers that break restore code: zeros of both signs, -1, the limits of double (huge, the
// smallest normal, a subnormal), integers at the edges of int32, uint32, int64 and uint64, and
// values just past the ranges of the driver's and the scene's fields.
nlohmann::json special_number(std::uint8_t which) {
  static const nlohmann::json kNumbers[] = {
      0, 0.0, -0.0, 1, -1, -1.0, 0.5, 2, 3, 4, 6, 7, 64, 65, 1e308, -1e308, 5e-324, -5e-324,
      2.2250738585072014e-308, 1e-300, 1e300, 1.0000000000000002, 0.9999999999999999, 0.49999999999999994, 2147483647,
      2147483648, -2147483649LL, 4294967295LL, 4294967296LL, std::numeric_limits<std::int64_t>::max(),
      std::numeric_limits<std::int64_t>::min(), std::uint64_t(1) << 63, std::numeric_limits<std::uint64_t>::max(),
      1e9, 1000000001, 1e12, 1e19, -1e19, 4095, 4096, 1048511, 1048576, 3.5, -5.5, 100.0, 1e-12};
  return kNumbers[which % (sizeof kNumbers / sizeof kNumbers[0])];
}

nlohmann::json special_string(std::uint8_t which) {
  static const char* const kStrings[] = {"", "x", "triaxial", "paper", "hertz", "elliptic", "quick", "compaction",
                                         "shearing", "cap", "../x", "a/b", "bodies_00.vtu", "1", "-1", "null", "{}",
                                         "[]", "1e300", "\xc3\xa9"};
  if (which % 32 == 31) return std::string(4096, 'a');
  return kStrings[which % (sizeof kStrings / sizeof kStrings[0])];
}

// An integer of the JSON type for `value` if it has one (a double with an integral value in
// range), else the value.
nlohmann::json as_integer(double value) {
  if (std::isfinite(value) && value == std::floor(value)) {
    if (value >= -0x1p63 && value < 0x1p63) return static_cast<std::int64_t>(value);
    if (value >= 0 && value < 0x1p64) return static_cast<std::uint64_t>(value);
  }
  return value;
}

void mutate(nlohmann::json& root, const nlohmann::json& original, hertzmorph::fuzz::Input& in, int depth = 0);

// A number nudged: past a range's end (next double either way, x 1e6, / 1e6, +-1, negated), or
// changed in JSON type with the same value (3 -> 3.0, 3.0 -> 3), or an unsigned wrapped (-v).
nlohmann::json nudged(const nlohmann::json& v, std::uint8_t how) {
  if (v.is_number_integer()) {
    const bool is_unsigned = v.is_number_unsigned();
    const std::uint64_t u = v.get<std::uint64_t>();
    const std::int64_t i = v.get<std::int64_t>();
    switch (how % 7) {
      case 0: return is_unsigned ? nlohmann::json(u + 1) : nlohmann::json(i == std::numeric_limits<std::int64_t>::max() ? i : i + 1);
      case 1: return is_unsigned ? (u == 0 ? nlohmann::json(-1) : nlohmann::json(u - 1)) : nlohmann::json(i == std::numeric_limits<std::int64_t>::min() ? i : i - 1);
      case 2: return nlohmann::json(is_unsigned ? static_cast<double>(u) : static_cast<double>(i));  // the same, as a double
      case 3: return is_unsigned ? nlohmann::json(-static_cast<double>(u)) : nlohmann::json(i == std::numeric_limits<std::int64_t>::min() ? i : -i);
      case 4: return nlohmann::json(std::uint64_t(0) - u);  // -1 as an unsigned count
      case 5: return nlohmann::json(static_cast<double>(is_unsigned ? static_cast<double>(u) : static_cast<double>(i)) + 0.5);
      default: return nlohmann::json(static_cast<std::uint64_t>(u) << 32);
    }
  }
  const double x = v.get<double>();
  switch (how % 8) {
    case 0: return std::nextafter(x, std::numeric_limits<double>::infinity());
    case 1: return std::nextafter(x, -std::numeric_limits<double>::infinity());
    case 2: return -x;
    case 3: return x * 1e6;
    case 4: return x / 1e6;
    case 5: return x + 1.0;
    case 6: return x - 1.0;
    default: return as_integer(std::trunc(x));  // an integer where a double was
  }
}

void mutate(nlohmann::json& root, const nlohmann::json& original, hertzmorph::fuzz::Input& in, int depth) {
  Picked<nlohmann::json> p = pick(root, in);
  nlohmann::json& node = *p.node;
  const std::uint8_t op = in.byte();
  switch (op % 16) {
    case 0: node = special_number(in.byte()); break;
    case 1:
      if (node.is_number()) node = nudged(node, in.byte());
      else node = special_number(in.byte());
      break;
    case 2: node = special_string(in.byte()); break;
    case 3: node = nullptr; break;
    case 4: node = node.is_boolean() ? nlohmann::json(!node.get<bool>()) : nlohmann::json(in.flag()); break;
    case 5: node = in.flag() ? nlohmann::json::array() : nlohmann::json::object(); break;
    case 6: node = in.flag() ? nlohmann::json::array({node}) : nlohmann::json{{"x", node}}; break;
    case 7:  // delete
      if (p.parent == nullptr) node = nullptr;
      else if (p.parent->is_object()) p.parent->erase(p.key);
      else p.parent->erase(p.index);
      break;
    case 8: {  // duplicate an element of this array (or of the array holding this node)
      nlohmann::json* array = node.is_array() && !node.empty() ? &node : p.parent != nullptr && p.parent->is_array() ? p.parent : nullptr;
      if (array == nullptr) break;
      const std::size_t i = node.is_array() && !node.empty() ? in.u16() % array->size() : p.index;
      const nlohmann::json copy = (*array)[i];
      array->insert(array->begin() + static_cast<std::ptrdiff_t>(i), copy);
      break;
    }
    case 9: {  // truncate
      nlohmann::json* array = node.is_array() ? &node : p.parent != nullptr && p.parent->is_array() ? p.parent : nullptr;
      if (array == nullptr) break;
      const std::size_t keep = array->empty() ? 0 : in.u16() % array->size();
      array->erase(array->begin() + static_cast<std::ptrdiff_t>(keep), array->end());
      break;
    }
    case 10: {  // swap two elements
      nlohmann::json* array = node.is_array() && node.size() > 1 ? &node : p.parent != nullptr && p.parent->is_array() ? p.parent : nullptr;
      if (array == nullptr || array->size() < 2) break;
      const std::size_t i = in.u16() % array->size(), j = in.u16() % array->size();
      std::swap((*array)[i], (*array)[j]);
      break;
    }
    case 11: node = *pick(original, in).node; break;  // a subtree of the valid payload, elsewhere
    case 12:  // inside a string that holds JSON (a contact's model archive)
      if (node.is_string() && depth < 2) {
        nlohmann::json inner = nlohmann::json::parse(node.get<std::string>(), nullptr, false);
        if (!inner.is_discarded()) {
          const nlohmann::json inner_original = inner;
          mutate(inner, inner_original, in, depth + 1);
          node = inner.dump();
          break;
        }
      }
      node = special_string(in.byte());
      break;
    case 13:  // the same number in the other JSON type
      if (node.is_number_integer()) node = nudged(node, 2);
      else if (node.is_number()) node = as_integer(node.get<double>());
      break;
    case 14: node = node.is_string() ? nlohmann::json(std::string(node.get<std::string>()).append(1, 'x')) : nlohmann::json(node.dump()); break;
    default:  // an element or key more
      if (node.is_array()) node.push_back(node.empty() ? nlohmann::json(0) : node.back());
      else if (node.is_object()) node["unknown_key"] = special_number(in.byte());
      else node = nlohmann::json::array({node, node});
      break;
  }
}

// Defects this loader found in the triaxial driver (harness/experiments/triaxial*.cpp) and the material reader, fixed
// (their reproducers are seeds, corpus/fuzz_json_inputs/regression_R*): R1 a payload that is not an
// object, a "kind" that is not a string or a missing part escaped as nlohmann's exceptions; R2 five,
// seven or reordered walls were accepted (five then read past the end of Scene::walls); R3 the run's
// material was read without its ranges (friction -1 resumed); R4 a stage with no interior region
// (a walled box too small for one) wrote its porosity_interior as null, which reads as non-finite.

// The numbers of a written checkpoint are finite (a non-finite one is written as null) and the
// restored state is a valid one: each body's semi-axes and mass > 0, its pose and momenta finite,
// the stage 0-2, step counts non-negative integers, the stage's steps within the scene's, the
// driver's six walls in their layout (R2), the run's material in its ranges (R3).
void check_written_checkpoint(const nlohmann::json& j) {
  std::string path;  // of the value being looked at, e.g. /scene/bodies/position/3/1
  std::function<void(const nlohmann::json&)> finite = [&](const nlohmann::json& v) {
    if (v.is_null()) HERTZMORPH_FUZZ_CHECK(path == "/config/plugin" || path == "/identity/plugin", "null (non-finite) at " + path);
    if (v.is_number_float()) HERTZMORPH_FUZZ_CHECK(std::isfinite(v.get<double>()), path);
    if (!v.is_structured()) return;
    const std::size_t length = path.size();
    std::size_t i = 0;
    for (auto it = v.begin(); it != v.end(); ++it, ++i) {
      path.append("/").append(v.is_object() ? it.key() : std::to_string(i));
      finite(it.value());
      path.resize(length);
    }
  };
  finite(j);
  const nlohmann::json& d = j.at("driver");
  const nlohmann::json& scene = j.at("scene");
  HERTZMORPH_FUZZ_CHECK(d.at("stage").is_number_unsigned() && d.at("stage").get<std::uint64_t>() <= 2, d.at("stage").dump());
  HERTZMORPH_FUZZ_CHECK(d.at("stage_steps").is_number_unsigned() && scene.at("steps").is_number_unsigned() &&
                            d.at("stage_steps").get<std::uint64_t>() <= scene.at("steps").get<std::uint64_t>(),
                        d.at("stage_steps").dump() + " " + scene.at("steps").dump());
  HERTZMORPH_FUZZ_CHECK(d.at("timestep").get<double>() > 0.0, d.at("timestep").dump());
  const nlohmann::json& b = scene.at("bodies");
  for (std::size_t i = 0; i < b.at("position").size(); ++i) {
    for (int k = 0; k < 3; ++k) HERTZMORPH_FUZZ_CHECK(b.at("semi_axes")[i][k].get<double>() > 0.0, "semi-axes of body " + std::to_string(i));
    HERTZMORPH_FUZZ_CHECK(b.at("mass")[i].get<double>() > 0.0, "mass of body " + std::to_string(i));
  }
  for (const nlohmann::json& st : d.at("stages")) HERTZMORPH_FUZZ_CHECK(st.at("steps").is_number_unsigned(), st.dump());
  const nlohmann::json& walls = scene.at("walls");
  bool driver_walls = walls.size() == 6;
  for (std::size_t w = 0; w < 6 && driver_walls; ++w)
    for (std::size_t k = 0; k < 3; ++k)
      driver_walls = driver_walls && walls[w].at("normal")[k].get<double>() == (k == w / 2 ? (w % 2 == 0 ? 1.0 : -1.0) : 0.0);
  HERTZMORPH_FUZZ_CHECK(driver_walls, "the driver's six walls (+x, -x, +y, -y, +z, -z): " + walls.dump());
  const nlohmann::json& m = j.at("config").at("material");
  auto within = [&](const char* key, const Range& range) { return range.contains(m.at(key).get<double>()); };
  const bool material_ok = within("young_modulus", young_modulus_range()) && within("poisson_ratio", poisson_ratio_range()) &&
                           within("density", density_range()) && within("friction", friction_range()) &&
                           within("normal_damping_ratio", damping_ratio_range()) &&
                           within("shear_damping_ratio", damping_ratio_range());
  HERTZMORPH_FUZZ_CHECK(material_ok, "the run's material " + m.dump());
}

void fuzz_resume(hertzmorph::fuzz::Input& in) {
  const ResumeSetup& setup = resume_setup();
  const std::uint8_t flags = in.byte();
  const int mutations = (flags >> 2) % 9;  // 0: the valid checkpoint as it is
  const bool without_run_json = (flags & 3) == 3;  // a directory from before run.json (resume writes it)
  nlohmann::json payload = setup.payload;
  for (int m = 0; m < mutations && !in.exhausted(); ++m) mutate(payload, setup.payload, in);
  // The directory as the run left it, then the checkpoint with a valid header and checksum.
  const std::string checkpoint = setup.dir + "/checkpoint.hmc", run_json = setup.dir + "/run.json";
  if (without_run_json) std::remove(run_json.c_str());
  else std::ofstream(run_json, std::ios::binary | std::ios::trunc) << setup.run_json;
  io::write_checkpoint(checkpoint, payload);
  // The restore of `harness triaxial --resume DIR` (cli/triaxial_command.cpp), stopped before its
  // first step as a signal would stop it: it writes the restored state back as its checkpoint.
  std::atomic<bool> stop{true};
  try {
    const experiments::TriaxialOutcome outcome = experiments::resume_triaxial(*setup.prototype, setup.dir, &stop, 0, false, 1);
    HERTZMORPH_FUZZ_CHECK(!outcome.completed, "a stopped resume completed");
  } catch (const InputError& error) {
    if (std::getenv("HERTZMORPH_FUZZ_RESUME_SETUP") != nullptr) std::fprintf(stderr, "REFUSED %.100s\n", error.what());
    return;  // refused: the only exception allowed (anything else escapes to libFuzzer)
  }
  if (std::getenv("HERTZMORPH_FUZZ_RESUME_SETUP") != nullptr) std::fprintf(stderr, "ACCEPTED\n");
  check_written_checkpoint(io::read_checkpoint(checkpoint));
  // What was accepted, written back, is accepted again.
  try {
    (void)experiments::resume_triaxial(*setup.prototype, setup.dir, &stop, 0, false, 1);
  } catch (const InputError& error) {
    hertzmorph::fuzz::fail("an accepted checkpoint, written back, resumes", error.what());
  }
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)shipped_shapes();  // once, outside the timed runs
  (void)resume_setup();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int loader = (data[0] + 7) % 8;  // the seeds: 'A' ... 'H' are loaders 0 ... 7
  ++data;
  --size;
  if (loader == 5) {
    hertzmorph::fuzz::Input in(data, size);
    fuzz_reader(in, data + std::min<std::size_t>(size, 3), size - std::min<std::size_t>(size, 3));
    return 0;
  }
  if (loader == 7) {
    hertzmorph::fuzz::Input in(data, size);
    fuzz_resume(in);
    return 0;
  }
  if (loader == 6) {
    // Anything but a PluginCallError or an InputError escaping the boundary aborts the fuzzer.
    fuzz_boundary(std::make_shared<hertzmorph::fuzz::Input>(data, size));
    return 0;
  }
  try {
    if (loader == 3) {
      nlohmann::json j;
      try {
        j = nlohmann::json::parse(data, data + size);
      } catch (const nlohmann::json::exception&) {  // a parse error, or a number out of double's range
        return 0;
      }
      const experiments::TriaxialConfig config = experiments::triaxial_config_from_json(j);
      (void)experiments::triaxial_config_json(config);  // what is accepted can be written back
      return 0;
    }
    write_file(scratch_path(), data, size);
    struct Remove {
      ~Remove() { std::remove(scratch_path().c_str()); }
    } remove_after_loading;
    switch (loader) {
      case 0: {
        const Material m = io::load_material(scratch_path());
        HERTZMORPH_FUZZ_CHECK(m.young_modulus > 0.0 && std::isfinite(m.young_modulus) && m.density > 0.0 &&
                                  std::isfinite(m.density) && m.poisson_ratio >= 0.0 && m.poisson_ratio < 0.5 &&
                                  m.friction >= 0.0 && std::isfinite(m.friction),
                              "");
        break;
      }
      case 1: check_shapes(io::load_shapes(scratch_path())); break;
      case 2: {
        std::string name;
        const auto kinds = experiments::load_mix(scratch_path(), shipped_shapes(), name);
        HERTZMORPH_FUZZ_CHECK(!kinds.empty(), "");
        for (const auto& kind : kinds) check_shape(kind.name, kind.shape);
        break;
      }
      default: (void)io::read_checkpoint(scratch_path()); break;
    }
  } catch (const std::exception& error) {
    if (!hertzmorph::fuzz::is_refusal(error)) throw;  // uncaught: the fuzzer reports it
  }
  return 0;
}
