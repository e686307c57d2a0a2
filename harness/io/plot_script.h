// Runs one of the project's figure scripts (scripts/*.py) with matplotlib's Python:
// $HERTZMORPH_PYTHON, else Debian's /usr/bin/python3 (which python3-matplotlib serves), else
// python3 on PATH. Returns false (and the caller warns) when the script is missing or fails.
#pragma once

#include <string>
#include <vector>

namespace hertzmorph::io {

bool run_plot_script(const std::string& script, const std::vector<std::string>& arguments, bool quiet);

}  // namespace hertzmorph::io
