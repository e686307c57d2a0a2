// Fuzzes the harness's input files: the first byte picks the loader, the rest is the file.
//   0 io::load_material (harness/io/inputs.cpp)          material files (data/material_table1.json)
//   1 io::load_shapes (harness/io/inputs.cpp)            particle and sample definitions (data/shapes.json)
//   2 experiments::load_mix (harness/experiments/triaxial.cpp)  mix files, against data/shapes.json
//   3 experiments::triaxial_config_from_json (triaxial.cpp)     a run's configuration (checkpoints, summaries)
//   4 io::read_checkpoint (harness/io/checkpoint.cpp)     checksummed checkpoint files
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
#include "io/checkpoint.h"
#include "io/inputs.h"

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

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)shipped_shapes();  // once, outside the timed runs
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int loader = data[0] % 5;
  ++data;
  --size;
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
