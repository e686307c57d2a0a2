#include "io/atomic_file.h"

#include "hertzmorph/input_error.h"
#include "io/run_directory.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <system_error>

#if !defined(_WIN32)
#include <fcntl.h>
#include <unistd.h>
#endif

namespace hertzmorph::io {

void write_file_atomically(const std::string& path, const std::string& contents) {
  const std::filesystem::path target(path);
  std::filesystem::path temporary = target;
  temporary += ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot open " + temporary.string() + " for writing");
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (out) out.close();
    if (!out) {
      out.close();
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw std::runtime_error("cannot write " + temporary.string() + (errno != 0 ? std::string(": ") + std::strerror(errno) : std::string()));
    }
  }
#if !defined(_WIN32)
  // A full disk or a quota may be reported only here (delayed allocation): checked, so that a
  // file that did not reach the disk never replaces the previous one.
  if (int fd = ::open(temporary.c_str(), O_RDONLY | O_CLOEXEC); fd >= 0) {
    const bool synced = ::fsync(fd) == 0 || errno == EINVAL || errno == EROFS;  // EINVAL: no fsync (e.g. a pipe fs)
    const int error = errno;
    ::close(fd);
    if (!synced) {
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw std::runtime_error("cannot write " + temporary.string() + ": " + std::strerror(error));
    }
  }
#endif
  std::error_code ec;
  std::filesystem::rename(temporary, target, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw std::runtime_error("cannot rename " + temporary.string() + " to " + target.string() + ": " + ec.message());
  }
}

void ensure_directory(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec || !std::filesystem::is_directory(path))
    throw std::runtime_error("cannot create output directory " + path + (ec ? ": " + ec.message() : std::string()));
}

std::string standard_output_error() {
  std::cout.flush();
  const bool stream_failed = !std::cout;
  errno = 0;
  const bool flush_failed = std::fflush(stdout) != 0;
  const int error = errno;
  if (!(stream_failed || flush_failed || std::ferror(stdout) != 0)) return {};
  return std::string("writing standard output failed") + (error != 0 ? std::string(": ") + std::strerror(error) : std::string()) +
         "; the output is incomplete";
}

}  // namespace hertzmorph::io

// ---- run directories (io/run_directory.h) ----

namespace hertzmorph::io {

void check_writable_directory(const std::string& dir, const std::string& option) {
  if (dir.empty()) throw InputError(option + ": the directory name is empty; give a directory");
  std::error_code ec;
  const auto status = std::filesystem::status(dir, ec);
  if (std::filesystem::exists(status) && !std::filesystem::is_directory(status))
    throw InputError(option + " " + dir + " exists and is not a directory");
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError(option + " " + dir + ": cannot create the directory" + (ec ? ": " + ec.message() : std::string()));
  const std::filesystem::path probe = std::filesystem::path(dir) / ".hertzmorph-write-probe.tmp";
  {
    std::ofstream out(probe, std::ios::binary | std::ios::trunc);
    out << "probe\n";
    out.flush();
    const bool ok = static_cast<bool>(out);
    out.close();
    if (!ok || !out) {
      std::error_code ignored;
      std::filesystem::remove(probe, ignored);
      throw InputError(option + " " + dir + " is not writable" +
                       (errno != 0 ? std::string(": ") + std::strerror(errno) : std::string()));
    }
  }
  std::filesystem::remove(probe, ec);
}

void claim_run_directory(const std::string& dir, const std::string& option, bool overwrite, const RunFiles& run) {
  if (dir.empty()) throw InputError(option + ": the directory name is empty; give a directory");
  std::error_code ec;
  if (std::filesystem::is_directory(dir, ec)) {
    std::string found;
    for (const std::string& marker : run.markers)
      if (std::filesystem::exists(std::filesystem::path(dir) / marker, ec)) {
        found = marker;
        break;
      }
    if (!found.empty() && !overwrite) {
      const bool interrupted = std::filesystem::exists(std::filesystem::path(dir) / "checkpoint.hmc", ec);
      throw InputError(option + " " + dir + " already holds a run (" + found + ")" +
                       (interrupted ? "; it was interrupted: continue it with --resume " + dir
                                    : std::string("; it finished")) +
                       ". Give another " + option + ", or --overwrite to replace that run");
    }
    if (!found.empty()) {
      for (const std::string& name : run.files) std::filesystem::remove(std::filesystem::path(dir) / name, ec);
      for (const std::string& name : run.subdirectories) std::filesystem::remove_all(std::filesystem::path(dir) / name, ec);
    }
  }
  check_writable_directory(dir, option);
}

}  // namespace hertzmorph::io
