// Fuzzes the harness's input files: the first byte picks the loader, the rest is the file.
//   0 io::load_material (harness/io/inputs.cpp)          material files (data/material_table1.json)
//   1 io::load_shapes (harness/io/inputs.cpp)            particle and sample definitions (data/shapes.json)
//   2 experiments::load_mix (harness/experiments/triaxial.cpp)  mix files, against data/shapes.json
//   3 experiments::triaxial_config_from_json (triaxial.cpp)     a run's configuration (checkpoints, summaries)
//   4 io::read_checkpoint (harness/io/checkpoint.cpp)     checksummed checkpoint files
//   5 io::read_input_file (harness/io/inputs.cpp), the bounded reader behind every loader: the
//     next byte picks what the path is (a regular file of the rest, a FIFO with no writer, a
//     directory, a link to /dev/zero, a sparse file just above the limit) and the limit
//   6 the plugin boundary (host::CheckedModel, harness/host/plugin_library.cpp) around a hostile
//     in-process model whose every return (forces, moments, stiffnesses, energies, properties,
//     activity distance, clone) and throw (an int, a std::exception, an InputError) the bytes pick
// The file is written to a per-process path under /tmp and removed after loading.
//
// Invariants (any violation aborts): the only exception a loader throws is hertzmorph::InputError
// (for 3, the bytes are parsed with nlohmann::json first, and a parse error there, or a number
// beyond double's range, is fine); no sanitizer report; what a loader accepts is in range (a
// material's numbers are finite and positive where they must be, every shape and mix kind valid
// for Eq 5, every sample's particle in the library).
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <unistd.h>
#include <utility>

#include "experiments/triaxial.h"
#include "fuzz_input.h"
#include "hertzmorph/input_error.h"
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

// The known triaxial_config_from_json defect (fuzz_input.h): a non-integral number in an integer
// field that the conversion to that type cannot represent.
bool integer_field_out_of_range(const nlohmann::json& j) {
  if (!j.is_object()) return false;
  const std::pair<const char*, std::pair<double, double>> fields[] = {  // the open range that converts
      {"particles", {-1.0, 0x1p64}},
      {"seed", {-1.0, 0x1p64}},
      {"max_stage_steps", {-1.0, 0x1p64}},
      {"clump_spheres", {-0x1p31 - 1.0, 0x1p31}}};
  for (const auto& [name, range] : fields) {
    if (!j.contains(name) || !j.at(name).is_number_float()) continue;
    const double value = j.at(name).get<double>();
    if (!(value > range.first && value < range.second)) return true;
  }
  return false;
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
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)shipped_shapes();  // once, outside the timed runs
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int loader = (data[0] + 5) % 7;  // the seeds: 'A' ... 'G' are loaders 0 ... 6
  ++data;
  --size;
  if (loader == 5) {
    hertzmorph::fuzz::Input in(data, size);
    fuzz_reader(in, data + std::min<std::size_t>(size, 3), size - std::min<std::size_t>(size, 3));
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
      if (hertzmorph::fuzz::tolerate_known_defects() && integer_field_out_of_range(j)) return 0;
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
        const io::Material m = io::load_material(scratch_path());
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
  } catch (const nlohmann::json::type_error&) {
    if (!(loader == 2 && hertzmorph::fuzz::tolerate_known_defects())) throw;  // the known load_mix defect
  } catch (const std::exception& error) {
    if (!hertzmorph::fuzz::is_refusal(error)) throw;  // uncaught: the fuzzer reports it
  }
  return 0;
}
