// The checked numbers of an experiment's configuration, by field name (the name the run's JSON
// uses), each with the one range the experiment enforces. The command line shows these ranges in
// --help, checks them when it parses, and maps each field to its option in one table per command
// (cli/common.h), so a message names what the user typed: `--confining-pressure = -1 ...` from
// the command line, `confining_pressure = -1 ...` from a configuration file.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hertzmorph/input_error.h"

namespace hertzmorph::experiments {

struct ConfigField {
  const char* name;  // the configuration's field
  Range range;       // what the experiment accepts
};
using ConfigFields = std::vector<ConfigField>;

// One field of a configuration refused. `detail` follows the value in the message (empty: out of
// the field's range), so that the command line can say the same thing with the option's name.
class ConfigFieldError : public InputError {
 public:
  ConfigFieldError(std::string field, double value, std::string detail)
      : InputError(field + " = " + format_number(value) + detail),
        field_(std::move(field)),
        value_(value),
        detail_(std::move(detail)) {}
  const std::string& field() const { return field_; }
  double value() const { return value_; }
  const std::string& detail() const { return detail_; }

 private:
  std::string field_;
  double value_;
  std::string detail_;
};

// "; valid range is [a, b]" or " is not a finite number; ...", as hertzmorph::require writes it.
inline std::string out_of_range_detail(double value, const Range& range) {
  return std::string(std::isfinite(value) ? " is out of range" : " is not a finite number") + "; valid range is " +
         range.to_string();
}

// The field of that name; a name missing from the table is a programming error (std::logic_error).
inline const ConfigField& find_field(const ConfigFields& fields, std::string_view name) {
  for (const ConfigField& field : fields)
    if (name == field.name) return field;
  throw std::logic_error("no configuration field '" + std::string(name) + "'");
}

// Returns value if the field's range holds it, else throws ConfigFieldError.
inline double require_field(const ConfigFields& fields, std::string_view name, double value) {
  const ConfigField& field = find_field(fields, name);
  if (!field.range.contains(value)) throw ConfigFieldError(field.name, value, out_of_range_detail(value, field.range));
  return value;
}

}  // namespace hertzmorph::experiments
