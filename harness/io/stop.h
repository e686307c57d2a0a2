// One stop mechanism for every command: SIGINT, SIGTERM and SIGHUP, at any stage.
//
// install_stop_handlers() (main, first thing) handles the three signals and ignores SIGPIPE and
// SIGXFSZ, so that a closed pipe or a file-size limit makes a write fail (EPIPE, EFBIG: reported
// as errors, exit 1) instead of killing the process. What a stop signal does depends on the command:
//   - a command with a checkpoint (triaxial, campaign) calls enable_cooperative_stop() before it
//     does any work: the signal only sets stop_requested(); the run checks it before generation,
//     at every step, and writes its checkpoint, then exits 130. A second signal while the first is
//     being honoured is remembered, not fatal.
//   - any other command (twoparticle, validate, collide, bench, plugin-info) has nothing to save:
//     the handler writes "interrupted by SIGxxx" to stderr and exits 128 + the signal's number
//     at once (outputs are written atomically, so no half-written file is left; a temporary
//     `.tmp` may be).
// Blocking reads cannot hold a stop: input files are opened without blocking and FIFOs refused
// (io/input_file.h).
#pragma once

#include <atomic>
#include <csignal>
#include <string>

#if !defined(_WIN32)
#include <unistd.h>
#endif

namespace hertzmorph::io {

namespace detail {
inline std::atomic<bool> g_stop_requested{false};
inline std::atomic<bool> g_cooperative{false};
inline volatile std::sig_atomic_t g_stop_signal = 0;

inline const char* signal_name(int signal) {
  switch (signal) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
#if !defined(_WIN32)
    case SIGHUP: return "SIGHUP";
#endif
    default: return "a signal";
  }
}

inline void on_stop_signal(int signal) {
  g_stop_signal = signal;
  g_stop_requested.store(true);
  if (g_cooperative.load()) return;
#if !defined(_WIN32)
  // Async-signal-safe: write(2) and _exit(2) only.
  const char* name = signal_name(signal);
  const char prefix[] = "\ninterrupted by ";
  const char suffix[] = "; nothing to save, stopping\n";
  std::size_t length = 0;
  while (name[length] != '\0') ++length;
  (void)!::write(STDERR_FILENO, prefix, sizeof prefix - 1);
  (void)!::write(STDERR_FILENO, name, length);
  (void)!::write(STDERR_FILENO, suffix, sizeof suffix - 1);
  ::_exit(128 + signal);
#else
  std::_Exit(128 + signal);
#endif
}
}  // namespace detail

inline void install_stop_handlers() {
#if !defined(_WIN32)
  struct sigaction action {};
  action.sa_handler = detail::on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a blocking wait (a campaign's waitpid) returns EINTR
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(signal, &action, nullptr);
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  ::sigaction(SIGPIPE, &ignore, nullptr);
  // A file-size limit (ulimit -f): the write fails with EFBIG and takes the ordinary error path
  // (a message naming the file, exit 1) instead of the process dying by SIGXFSZ (exit 153).
  ::sigaction(SIGXFSZ, &ignore, nullptr);
#else
  std::signal(SIGINT, detail::on_stop_signal);
  std::signal(SIGTERM, detail::on_stop_signal);
#endif
}

// From here on a stop signal only sets the flag; the caller must check it.
inline void enable_cooperative_stop() { detail::g_cooperative.store(true); }

inline bool stop_requested() { return detail::g_stop_requested.load(); }
inline const std::atomic<bool>* stop_flag() { return &detail::g_stop_requested; }
inline int stop_signal() { return detail::g_stop_signal; }
inline std::string stop_signal_name() { return detail::signal_name(detail::g_stop_signal); }

// For tests: forget a stop request.
inline void clear_stop_request() {
  detail::g_stop_requested.store(false);
  detail::g_stop_signal = 0;
}

}  // namespace hertzmorph::io
