#include "material/material_json.h"

namespace hertzmorph {

double json_number(const nlohmann::json& object, const std::string& key, const std::string& where, const Range& range) {
  const nlohmann::json& value = object.at(key);
  if (!value.is_number()) {
    // An array or object is named by its type: dump() recurses, and a deeply nested value would
    // overflow the stack.
    const std::string got = value.is_structured() ? std::string("a JSON ") + value.type_name() : value.dump();
    throw InputError(where + ": " + key + " must be a number in " + range.to_string() + ", got " + got);
  }
  return require(where + ": " + key, value.get<double>(), range);
}

Material material_from_object(const nlohmann::json& in, const std::string& where) {
  if (!in.is_object()) throw InputError(where + " must hold a JSON object");
  static const char* known[] = {"young_modulus", "poisson_ratio", "density", "friction", "normal_damping_ratio",
                                "shear_damping_ratio", "description"};
  for (auto it = in.begin(); it != in.end(); ++it) {
    bool ok = false;
    for (const char* k : known) ok = ok || it.key() == k;
    // The article's Section 4.1 conditions are a test's, not the material's: they are options of
    // the command that uses them (a material file that carried them had them checked and ignored).
    if (it.key() == "confining_pressure" || it.key() == "generation_friction")
      throw InputError(where + ": '" + it.key() + "' is a condition of the triaxial test, not a property of the material; " +
                       "give it to `harness triaxial` as " +
                       (it.key() == "confining_pressure" ? "--confining-pressure PA" : "--prep-friction MU") +
                       " (default: the article's Section 4.1 value) and remove it from the material file");
    if (!ok)
      throw InputError(where + ": unknown key '" + it.key() +
                       "'; valid keys are young_modulus, poisson_ratio, density, friction, normal_damping_ratio, "
                       "shear_damping_ratio, description");
  }
  Material m;
  if (in.contains("young_modulus")) m.young_modulus = json_number(in, "young_modulus", where, young_modulus_range());
  if (in.contains("poisson_ratio")) m.poisson_ratio = json_number(in, "poisson_ratio", where, poisson_ratio_range());
  if (in.contains("density")) m.density = json_number(in, "density", where, density_range());
  if (in.contains("friction")) m.friction = json_number(in, "friction", where, friction_range());
  if (in.contains("normal_damping_ratio"))
    m.normal_damping_ratio = json_number(in, "normal_damping_ratio", where, damping_ratio_range());
  if (in.contains("shear_damping_ratio"))
    m.shear_damping_ratio = json_number(in, "shear_damping_ratio", where, damping_ratio_range());
  if (in.contains("description") && !in.at("description").is_string())
    throw InputError(where + ": description must be a string");
  return m;
}

nlohmann::json material_json(const Material& m) {
  return {{"young_modulus", m.young_modulus}, {"poisson_ratio", m.poisson_ratio},
          {"density", m.density},             {"friction", m.friction},
          {"normal_damping_ratio", m.normal_damping_ratio}, {"shear_damping_ratio", m.shear_damping_ratio}};
}

Material material_from_json(const nlohmann::json& j) {
  // As strictly as a material file: each field a number in its range (a checkpoint's run
  // configuration could otherwise carry friction -1 into a resumed run).
  const std::string where = "material";
  Material m;
  m.young_modulus = json_number(j, "young_modulus", where, young_modulus_range());
  m.poisson_ratio = json_number(j, "poisson_ratio", where, poisson_ratio_range());
  m.density = json_number(j, "density", where, density_range());
  m.friction = json_number(j, "friction", where, friction_range());
  m.normal_damping_ratio = json_number(j, "normal_damping_ratio", where, damping_ratio_range());
  m.shear_damping_ratio = json_number(j, "shear_damping_ratio", where, damping_ratio_range());
  return m;
}

}  // namespace hertzmorph
