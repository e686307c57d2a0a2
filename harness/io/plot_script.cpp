#include "io/plot_script.h"

#include <cstdlib>
#include <filesystem>

#ifndef HERTZMORPH_SOURCE_DIR
#define HERTZMORPH_SOURCE_DIR "."
#endif

namespace hertzmorph::io {
namespace {

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

bool run_plot_script(const std::string& script, const std::vector<std::string>& arguments, bool quiet) {
  const std::string path = std::string(HERTZMORPH_SOURCE_DIR) + "/scripts/" + script;
  if (!std::filesystem::exists(path)) return false;
  const char* chosen = std::getenv("HERTZMORPH_PYTHON");
  const std::string python = chosen != nullptr && chosen[0] != '\0'         ? chosen
                             : std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3"
                                                                           : "python3";
  std::string command = quoted(python) + " " + quoted(path);
  for (const std::string& a : arguments) command += " " + quoted(a);
  if (quiet) command += " >/dev/null";
  return std::system(command.c_str()) == 0;
}

}  // namespace hertzmorph::io
