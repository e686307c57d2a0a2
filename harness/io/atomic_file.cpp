#include "io/atomic_file.h"

#include "hertzmorph/input_error.h"
#include "io/run_directory.h"

#include <cerrno>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <system_error>

#include <atomic>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace hertzmorph::io {

namespace {

// A temporary name beside `target` that no other process (and no other call of this one) uses:
// <target>.<pid>-<n>.tmp, created exclusively (O_EXCL), so two runs writing the same target never
// write into or rename each other's temporary file.
int create_unique_temporary(const std::filesystem::path& target, std::filesystem::path& temporary) {
  static std::atomic<unsigned long> counter{0};
  for (int attempt = 0; attempt < 1000; ++attempt) {
    temporary = target;
    temporary += "." + std::to_string(static_cast<long>(::getpid())) + "-" + std::to_string(counter.fetch_add(1)) + ".tmp";
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0 || errno != EEXIST) return fd;
  }
  errno = EEXIST;
  return -1;
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& contents) {
  const std::filesystem::path target(path);
  std::filesystem::path temporary;
  const int fd = create_unique_temporary(target, temporary);
  if (fd < 0) throw std::runtime_error("cannot open " + temporary.string() + " for writing: " + std::strerror(errno));
  auto fail = [&](const std::string& what, int error) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw std::runtime_error(what + " " + temporary.string() + (error != 0 ? std::string(": ") + std::strerror(error) : std::string()));
  };
  const char* data = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t wrote = ::write(fd, data, left);
    if (wrote < 0 && errno == EINTR) continue;
    if (wrote <= 0) {
      const int error = wrote < 0 ? errno : ENOSPC;
      ::close(fd);
      fail("cannot write", error);
    }
    data += wrote;
    left -= static_cast<std::size_t>(wrote);
  }
  // A full disk or a quota may be reported only here (delayed allocation): checked, so that a
  // file that did not reach the disk never replaces the previous one.
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) {  // EINVAL: no fsync (e.g. a pipe fs)
    const int error = errno;
    ::close(fd);
    fail("cannot write", error);
  }
  if (::close(fd) != 0) fail("cannot write", errno);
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

RunLock& RunLock::operator=(RunLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

RunLock::~RunLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

namespace {

std::string lock_path(const std::string& dir) { return (std::filesystem::path(dir) / kLockFileName).string(); }

// The holder's process id as it wrote it in the lock file; -1 when it is not there (yet).
long recorded_holder(int fd) {
  char text[32] = {0};
  const ssize_t got = ::pread(fd, text, sizeof text - 1, 0);
  if (got <= 0) return -1;
  char* end = nullptr;
  const long pid = std::strtol(text, &end, 10);
  return pid > 0 ? pid : -1;
}

std::string holder_text(long pid) {
  return pid > 0 ? "process " + std::to_string(pid) : std::string("a process that has not written its id yet");
}

}  // namespace

RunLock lock_run_directory(const std::string& dir, const std::string& option, const std::string& what) {
  const std::string path = lock_path(dir);
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0)
    throw InputError(option + " " + dir + ": cannot open its lock file " + path + ": " + std::strerror(errno));
  while (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    if (errno == EINTR) continue;
    const int error = errno;
    const long holder = error == EWOULDBLOCK ? recorded_holder(fd) : 0;
    ::close(fd);
    if (error != EWOULDBLOCK)
      throw InputError(option + " " + dir + ": cannot lock " + path + ": " + std::strerror(error));
    throw InputError(option + " " + dir + ": " + what + " is running in it (" + holder_text(holder) +
                     "); a directory belongs to one live process: wait for it to end or stop it");
  }
  // The holder's id, for the message of a process refused: informational (the lock is the flock).
  const std::string pid = std::to_string(static_cast<long>(::getpid())) + "\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    // The lock holds without its id; a refused process then says so.
  }
  return RunLock(fd);
}

long running_process(const std::string& dir) {
  const int fd = ::open(lock_path(dir).c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  long holder = 0;
  int result;
  while ((result = ::flock(fd, LOCK_SH | LOCK_NB)) != 0 && errno == EINTR) {
  }
  if (result != 0 && errno == EWOULDBLOCK) holder = recorded_holder(fd);
  ::close(fd);  // releases the shared lock, if it was taken
  return holder;
}

void check_writable_directory(const std::string& dir, const std::string& option) {
  if (dir.empty()) throw InputError(option + ": the directory name is empty; give a directory");
  std::error_code ec;
  const auto status = std::filesystem::status(dir, ec);
  if (std::filesystem::exists(status) && !std::filesystem::is_directory(status))
    throw InputError(option + " " + dir + " exists and is not a directory");
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError(option + " " + dir + ": cannot create the directory" + (ec ? ": " + ec.message() : std::string()));
  // A probe of this process's own name: two processes checking one directory never remove each
  // other's probe.
  const std::filesystem::path probe =
      std::filesystem::path(dir) / (".hertzmorph-write-probe-" + std::to_string(static_cast<long>(::getpid())) + ".tmp");
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  bool ok = fd >= 0;
  int error = ok ? 0 : errno;
  if (ok) {
    ok = ::write(fd, "probe\n", 6) == 6;
    if (!ok) error = errno;
    if (::close(fd) != 0 && ok) {
      ok = false;
      error = errno;
    }
  }
  std::filesystem::remove(probe, ec);
  if (!ok)
    throw InputError(option + " " + dir + " is not writable" + (error != 0 ? std::string(": ") + std::strerror(error) : std::string()));
}

RunLock claim_run_directory(const std::string& dir, const std::string& option, bool overwrite, const RunFiles& run) {
  if (dir.empty()) throw InputError(option + ": the directory name is empty; give a directory");
  check_writable_directory(dir, option);
  RunLock lock = lock_run_directory(dir, option, "a run");
  std::error_code ec;
  const std::filesystem::path base(dir);
  std::string found;
  for (const std::string& marker : run.markers)
    if (std::filesystem::exists(base / marker, ec)) {
      found = marker;
      break;
    }
  if (found.empty()) return lock;
  if (!overwrite) {
    std::string state;
    if (std::filesystem::exists(base / "checkpoint.hmc", ec))
      state = "it was interrupted (checkpoint.hmc): continue it with --resume " + dir;
    else if (std::filesystem::exists(base / "summary.json", ec))
      state = "it finished (summary.json)";
    else
      state = "it stopped before it wrote a checkpoint or a summary (it was killed or failed)";
    throw InputError(option + " " + dir + " already holds a run (" + found + ") and no process is running it; " + state +
                     ". Give another " + option + ", or --overwrite to replace that run");
  }
  std::vector<std::string> names = run.files;
  for (auto it = std::filesystem::directory_iterator(base, ec); !ec && it != std::filesystem::directory_iterator();
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    for (const std::string& file : run.files)
      if (name.size() > file.size() + 4 && name.rfind(file + ".", 0) == 0 && name.compare(name.size() - 4, 4, ".tmp") == 0)
        names.push_back(name);  // a write a killed run left (NAME.PID-N.tmp, or NAME.tmp)
  }
  for (const std::string& name : names) std::filesystem::remove(base / name, ec);
  for (const std::string& name : run.subdirectories) std::filesystem::remove_all(base / name, ec);
  return lock;
}

}  // namespace hertzmorph::io
