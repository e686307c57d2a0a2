// What the commands of `harness` share: the input paths and how they load, the convention option,
// and numeric options whose range is the one their experiment enforces (experiments/config_fields.h).
//
// Each command maps its experiment's configuration fields to its option names in one FlagTable.
// From that table an option's --help shows the field's range, the option is checked against it
// when the command line is parsed, and an error the experiment raises about a field is reworded
// with the option's name (with_flag_names). So the range in --help is the range enforced, and a
// message names the option the user gave, never the internal field.
#pragma once

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "experiments/config_fields.h"
#include "host/plugin_library.h"
#include "io/inputs.h"

namespace hertzmorph::cli {

// Exit codes of every command (main.cpp): 0 done, 1 a validation failed or a run broke,
// 2 bad input, 130 interrupted (the checkpoint written).
constexpr int kExitFailed = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitInterrupted = 130;

struct Paths {
  std::string model, shapes, material;  // empty: the defaults
};

io::ShapeLibrary load_library(const Paths& paths);       // default: data/shapes.json
Material load_material(const Paths& paths);          // default: Table 1
std::unique_ptr<host::PluginLibrary> load_plugin(const Paths& paths);  // default: ../lib next to harness

void add_input_options(CLI::App* command, Paths& paths);  // --shapes, --material
// --convention, one of kConventionChoices (include/hertzmorph/force_law.h).
CLI::Option* add_convention_option(CLI::App* command, std::string& convention);
// --kernel batch|pfc (engine/contact_kernel.h): the path of the contact law.
CLI::Option* add_kernel_option(CLI::App* command, std::string& kernel);

// Repeatable AXIS:DEG turns about global x, y or z, applied in the order given (--rotate-*).
Eigen::Quaterniond parse_rotations(const std::string& option, const std::vector<std::string>& specs);

// A name safe in a file name: letters, digits, '-', '_' and '.'; others become '_'.
std::string file_safe(std::string name);

struct FlagOfField {
  const char* field;  // experiments' configuration field
  const char* flag;   // the command's option
};
using FlagTable = std::vector<FlagOfField>;

const char* flag_of(const FlagTable& flags, std::string_view field);  // nullptr: no option sets it

// Checks a command-line value against the field's range at parse time (CLI11 names the option).
CLI::Validator range_validator(const Range& range);

// A numeric option whose help shows the range it is checked against when parsed.
template <typename T>
CLI::Option* add_ranged_option(CLI::App* command, const std::string& flag, T& value, const Range& range,
                               const std::string& help) {
  return command->add_option(flag, value, help + "; valid range " + range.to_string())->check(range_validator(range));
}

// The option that sets `field`: its name from the table, its help with the field's range.
template <typename T>
CLI::Option* add_field_option(CLI::App* command, const FlagTable& flags, const experiments::ConfigFields& fields,
                              const char* field, T& value, const std::string& help) {
  const char* flag = flag_of(flags, field);
  if (flag == nullptr) throw std::logic_error(std::string("no option for the field ") + field);
  return add_ranged_option(command, flag, value, experiments::find_field(fields, field).range, help);
}

// Runs `body`; a FieldMessageError (a ConfigFieldError among them) is thrown again as an InputError
// naming the options the table maps ("--dt = 1e-16: ..."; a field without an option by its name).
template <typename Body>
auto with_flag_names(const FlagTable& flags, Body&& body) -> decltype(body()) {
  try {
    return body();
  } catch (const experiments::FieldMessageError& error) {
    throw InputError(error.rendered([&](std::string_view field) {
      const char* flag = flag_of(flags, field);
      return std::string(flag == nullptr ? "" : flag);
    }));
  }
}

}  // namespace hertzmorph::cli
