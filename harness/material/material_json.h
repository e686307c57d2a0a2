// A body material in JSON: the material files' objects (data/material_table1.json), and the six
// fields as written into outputs, checkpoints and cache keys. Below engine/ and io/: the scene's
// checkpoint and the input files both read materials through here.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "hertzmorph/input_error.h"
#include "hertzmorph/material.h"

namespace hertzmorph {

// object[key] as a number in range; InputError naming `where`, the key, the value and the range.
double json_number(const nlohmann::json& object, const std::string& key, const std::string& where, const Range& range);

// A material file's object: any of the six fields (missing ones keep Table 1), each checked;
// `where` names it in error messages. Also accepts (and checks) generation_friction,
// confining_pressure and description.
Material material_from_object(const nlohmann::json& object, const std::string& where);
// The six fields as a JSON object, and back: every key is required (nlohmann::json's out_of_range
// otherwise) and must be a number in its range (InputError otherwise).
nlohmann::json material_json(const Material& material);
Material material_from_json(const nlohmann::json& j);

}  // namespace hertzmorph
