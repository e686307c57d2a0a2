// harness: the reference host. Builds the command line from the commands of cli/, runs the one
// given, and maps what it throws to an exit code. No physics here.
// Exit codes: 0 success, 1 a validation failed or a run broke, 2 bad input, 130 interrupted.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "cli/bench_command.h"
#include "cli/collide_command.h"
#include "cli/common.h"
#include "cli/number.h"
#include "cli/plugin_info_command.h"
#include "cli/triaxial_command.h"
#include "cli/twoparticle_command.h"
#include "hertzmorph/input_error.h"
#include "hertzmorph/run_error.h"
#include "host/plugin_library.h"
#include "io/atomic_file.h"
#include "io/stop.h"
#include "version.h"

namespace hm = hertzmorph;

namespace {

// Every option at once, by its CLI11 type. A number is read by the one parser (cli/number.h):
// decimal only, the whole string, no whitespace, no overflow; its checked text is replaced by a
// canonical one that CLI11's conversion reads as exactly that value (a transform: it runs before
// the option's range check, which so reads the canonical text too) (CLI11 alone read "0100" as
// octal 64, "0x40" as 64, "\n-1" as 2^64 - 1 for an unsigned option, and saturated past 2^64).
// A text option refuses an empty string (`--material ''` ran with Table 1). CLI11 names the option
// in the error (exit 2).
void guard_options(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    const std::string type = option->get_type_name();
    if (type == "INT" || type == "UINT") {
      const bool is_signed = type == "INT";
      option->transform(CLI::Validator(
          [is_signed](std::string& value) {
            std::int64_t signed_value = 0;
            std::uint64_t unsigned_value = 0;
            if (auto why = hm::cli::parse_integer(value, is_signed, signed_value, unsigned_value))
              return hm::cli::quote_text(value) + " " + *why;
            value = hm::cli::canonical_integer(value);
            return std::string();
          },
          "", "decimal integer"));
    } else if (type == "FLOAT") {
      option->transform(CLI::Validator(
          [](std::string& value) {
            double parsed = 0.0;
            if (auto why = hm::cli::parse_real(value, parsed)) return hm::cli::quote_text(value) + " " + *why;
            value = hm::cli::canonical_real(value, parsed);
            return std::string();
          },
          "", "decimal number"));
    } else if (type == "TEXT") {
      option->check(CLI::Validator(
          [](std::string& value) { return value.empty() ? std::string("an empty string is not a valid value") : std::string(); },
          "", "non-empty"));
    }
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) guard_options(*sub);
}

// What a command throws, as an exit code and one line on stderr.
template <typename Command>
int run_guarded(Command&& command) {
  try {
    return command();
  } catch (const hm::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return hm::cli::kExitBadInput;
  } catch (const hm::host::PluginError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return hm::cli::kExitBadInput;
  } catch (const hm::RunError& e) {  // the engine's or a plugin call's
    std::cerr << "error: the run stopped: " << e.what() << "\n";
    return hm::cli::kExitFailed;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return hm::cli::kExitFailed;
  } catch (...) {
    std::cerr << "error: the run stopped on an exception that is not a std::exception\n";
    return hm::cli::kExitFailed;
  }
}

int run_main(int argc, char** argv) {
  CLI::App app{"hertzmorph reference host: loads a PFC-style contact-model plugin and runs the article's tests"};
  app.set_version_flag("--version", std::string("hertzmorph ") + hm::kVersion);
  app.require_subcommand(1);
  app.fallthrough();  // --model may also follow the subcommand
  hm::cli::Paths paths;
  app.add_option("--model", paths.model, "contact-model plugin to load (default: ../lib next to harness)");

  hm::cli::PluginInfoOptions info_options;
  hm::cli::TwoParticleOptions two_options;
  hm::cli::ValidateOptions validate_options;
  hm::cli::CollideOptions collide_options;
  hm::cli::TriaxialOptions triaxial_options;
  hm::cli::CampaignOptions campaign_options;
  hm::cli::BenchOptions bench_options;
  auto* info = hm::cli::add_plugin_info_command(app, info_options);
  auto* two = hm::cli::add_twoparticle_command(app, two_options, paths);
  auto* validate = hm::cli::add_validate_command(app, validate_options, paths);
  auto* collide = hm::cli::add_collide_command(app, collide_options, paths);
  auto* triaxial = hm::cli::add_triaxial_command(app, triaxial_options, paths);
  auto* campaign = hm::cli::add_campaign_command(app, campaign_options, paths);
  auto* bench = hm::cli::add_bench_command(app, bench_options, paths);
  guard_options(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "error: " << e.what() << "\n" << "run 'harness --help' for usage\n";
    return hm::cli::kExitBadInput;
  }

  return run_guarded([&] {
    if (*info) return hm::cli::run_plugin_info_command(paths, info_options);
    if (*two) return hm::cli::run_twoparticle_command(paths, two_options);
    if (*validate) return hm::cli::run_validate_command(paths, validate_options);
    if (*collide) return hm::cli::run_collide_command(paths, collide_options);
    if (*triaxial) return hm::cli::run_triaxial_command(paths, triaxial_options);
    if (*bench) return hm::cli::run_bench_command(paths, bench_options);
    if (*campaign) {
      std::error_code ec;
      const std::string self = std::filesystem::read_symlink("/proc/self/exe", ec).string();
      return hm::cli::run_campaign_command(paths, campaign_options, ec ? argv[0] : self.c_str());
    }
    return hm::cli::kExitBadInput;
  });
}

}  // namespace

// Every command ends here: a write to standard output that failed (a full disk, a closed pipe)
// turns a success into exit 1 with the message, so that lost output is never silent.
int main(int argc, char** argv) {
  hm::io::install_stop_handlers();
  const int code = run_main(argc, argv);
  const std::string output_error = hm::io::standard_output_error();
  if (!output_error.empty()) {
    std::cerr << "error: " << output_error << "\n";
    return code == 0 ? hm::cli::kExitFailed : code;
  }
  return code;
}
