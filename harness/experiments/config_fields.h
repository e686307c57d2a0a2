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

// A refusal whose text names configuration fields as @{field} tokens, so that one message serves
// both callers: what() spells each token as the field ("particles"), the command line as the
// option the user typed ("--particles", cli::with_flag_names). A token whose field has no option
// stays the field's name.
class FieldMessageError : public InputError {
 public:
  explicit FieldMessageError(const std::string& text) : InputError(render([](std::string_view) { return ""; }, text)), text_(text) {}
  // The text with each @{field} replaced by name_of(field), or the field where that is empty.
  template <class NameOf>
  std::string rendered(NameOf&& name_of) const { return render(name_of, text_); }

 private:
  template <class NameOf>
  static std::string render(NameOf&& name_of, const std::string& text) {
    std::string out;
    std::size_t at = 0;
    while (true) {
      const std::size_t open = text.find("@{", at);
      const std::size_t close = open == std::string::npos ? open : text.find('}', open);
      if (close == std::string::npos) return out + text.substr(at);
      const std::string field = text.substr(open + 2, close - open - 2);
      const std::string name = name_of(std::string_view(field));
      out += text.substr(at, open - at) + (name.empty() ? field : name);
      at = close + 1;
    }
  }
  std::string text_;
};

// One field of a configuration refused. `detail` follows the value in the message (empty: out of
// the field's range; it may name other fields as @{field}), so that the command line can say the
// same thing with the options' names.
class ConfigFieldError : public FieldMessageError {
 public:
  ConfigFieldError(std::string field, double value, std::string detail)
      : FieldMessageError("@{" + field + "} = " + format_number(value) + detail),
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
