// A fresh directory of this test process under the system's temporary directory, removed when the
// process ends (under ctest each test case is a process of its own), so a passing test leaves
// nothing behind and two processes never share one. A test that fails on a crash keeps its files.
#pragma once

#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

namespace hertzmorph::testing {

inline std::string scratch_directory(const std::string& name) {
  struct Created {
    std::vector<std::filesystem::path> paths;
    ~Created() {
      for (const auto& path : paths) {
        std::error_code ignored;
        std::filesystem::remove_all(path, ignored);
      }
    }
  };
  static Created created;
  const auto dir = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  created.paths.push_back(dir);
  return dir.string();
}

}  // namespace hertzmorph::testing
