// A run directory belongs to one run, and to one live process at a time. Before a command writes
// anything it checks that its output directory can be written (check_writable_directory); a run
// with a checkpoint also claims its directory (claim_run_directory): it takes the directory's lock
// (lock_run_directory: an advisory flock on hertzmorph.lock in it, held for the run's life and
// released by the kernel when the process ends, however it ends), so that a second process refuses
// a directory whose run is running; and a directory that already holds a run (its run.json,
// checkpoint.hmc or summary.json) is refused unless the user asks to overwrite it, and then the old
// run's files are removed first, so that two runs' files never mix. `--resume` and `campaign` take
// the same lock. Its identity (run.json) is compared with a checkpoint's on resume
// (experiments/triaxial.cpp).
#pragma once

#include <string>
#include <vector>

namespace hertzmorph::io {

// The lock file of a run (or campaign) directory. It is never removed: removing a lock file while
// another process waits to lock it would let two processes each hold a lock of the "same" file.
inline constexpr const char* kLockFileName = "hertzmorph.lock";

// An advisory lock on a directory (flock(LOCK_EX) on dir/hertzmorph.lock, whose text is the
// holder's process id), released when the object is destroyed or the process ends. The descriptor
// is close-on-exec: programs the run starts (plot scripts, a campaign's runs) do not hold it.
class RunLock {
 public:
  RunLock() = default;
  RunLock(RunLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  RunLock& operator=(RunLock&& other) noexcept;
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;
  ~RunLock();
  bool held() const { return fd_ >= 0; }

 private:
  friend RunLock lock_run_directory(const std::string&, const std::string&, const std::string&);
  explicit RunLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

// Takes `dir`'s lock (the directory must exist). Throws InputError naming `option`, the directory
// and the process holding it when `what` (e.g. "a triaxial run", "a campaign") is running in it:
// "--out D: a run is running in it (process N); two processes must not write one run. ...".
[[nodiscard]] RunLock lock_run_directory(const std::string& dir, const std::string& option, const std::string& what);

// The process id holding `dir`'s lock (-1 when the holder has not written it yet), or 0 when no
// live process holds it (no lock file, or an unlocked one). Takes no lock that outlives the call.
long running_process(const std::string& dir);

// Creates `dir` (and parents) if needed and writes and removes a probe file in it. Throws
// InputError naming `option` and the directory when it is empty, not a directory, or not writable.
void check_writable_directory(const std::string& dir, const std::string& option);

// The files of a run in its directory: `files` are names in it, `subdirectories` are removed whole
// (the run's own, e.g. vtu/). The first of `markers` found means "a run is here".
struct RunFiles {
  std::vector<std::string> markers;  // e.g. run.json, checkpoint.hmc, summary.json
  std::vector<std::string> files;    // each also with the temporary names of its writes (NAME.*.tmp)
  std::vector<std::string> subdirectories;
};

// Claims `dir` for a new run and returns its lock, to be held for the run's life. Throws
// InputError when a process is running a run in `dir` (with or without overwrite), or when `dir`
// holds a run and overwrite is false, naming the option, the directory, what was found and what it
// means: the run is running, was interrupted (a checkpoint: --resume), finished (summary.json), or
// stopped before it wrote either (killed or failed: --overwrite to start it again). With overwrite
// removes the run's files. Checks the directory writable first (check_writable_directory).
[[nodiscard]] RunLock claim_run_directory(const std::string& dir, const std::string& option, bool overwrite,
                                          const RunFiles& run);

}  // namespace hertzmorph::io
