// The harness's input files: the shape library (data/shapes.json) and material files
// (data/material_table1.json). Every error is a hertzmorph::InputError naming the file, the key,
// the value and what is valid.
#pragma once

#include <initializer_list>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hertzmorph/ellipsoid.h"
#include "material/material_json.h"

namespace hertzmorph::io {


// Table 1 values; a material file may override any of them (missing keys keep Table 1).
Material load_material(const std::string& path);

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

// A JSON input's text parsed, refusing a key given twice in one object (a parser keeps one of the
// two silently); `what_path` names the file in messages ("shape file data/shapes.json").
nlohmann::json parse_input_json(const std::string& text, const std::string& what_path);

// Every key of `object` is one of `known` (which the message lists), else an InputError naming it.
void require_known_keys(const nlohmann::json& object, std::initializer_list<const char*> known, const std::string& where);

// A name that becomes part of a file or directory name (a sample, a particle, a mix): 1 to 64 of
// the letters, digits, '_', '-' and '.', not starting with '.', else an InputError (a sample named
// "/../../x" wrote its default output above the working directory).
const std::string& require_safe_name(const std::string& name, const std::string& where);

// Where the shipped data/ folder is: $HERTZMORPH_DATA, else the source tree's data/.
std::string default_data_directory();

}  // namespace hertzmorph::io
