// The harness's input files: the shape library (data/shapes.json) and material files
// (data/material_table1.json). Every error is a hertzmorph::InputError naming the file, the key,
// the value and what is valid.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hertzmorph/ellipsoid.h"

namespace hertzmorph::io {

struct Material {
  double young_modulus = 1.0e10;  // Pa (Table 1)
  double poisson_ratio = 0.3;
  double density = 2500.0;  // kg/m^3
  double friction = 0.3;
  double normal_damping_ratio = 0.02;
  double shear_damping_ratio = 0.02;
};

// Table 1 values; a material file may override any of them (missing keys keep Table 1).
Material load_material(const std::string& path);
// The same from a JSON object already read (a mix file's per-particle material); `where` names it
// in error messages.
Material material_from_object(const nlohmann::json& object, const std::string& where);
// The six fields as a JSON object (for outputs, checkpoints and cache keys), and back: every key is
// required and must be a number (throws nlohmann::json's exceptions otherwise).
nlohmann::json material_json(const Material& material);
Material material_from_json(const nlohmann::json& j);

// A sample of Section 4: one particle of the library in a cubic box at a target porosity.
struct SampleDefinition {
  std::string particle;
  double box = 0.070;            // m
  double porosity_target = 0.25;
};

struct ShapeLibrary {
  std::map<std::string, SampleDefinition> samples;  // Shape1-5, Size1-5 in data/shapes.json
  std::vector<std::string> sample_names;            // in the file's order
  std::map<std::string, ShapeParameters> particles;  // by name, in file order is not kept
  std::vector<std::string> names;                    // in the file's order
  const ShapeParameters& find(const std::string& name) const;  // throws InputError listing the names
  const SampleDefinition* find_sample(const std::string& name) const;  // nullptr if there is no such sample
};

ShapeLibrary load_shapes(const std::string& path);

// Where the shipped data/ folder is: $HERTZMORPH_DATA, else the source tree's data/.
std::string default_data_directory();

}  // namespace hertzmorph::io
