// Loops over independent items on the scene's threads (OpenMP when the build has it, else serial).
//
// Invariant for every use: iteration i writes only to data that belongs to item i (its own contact,
// its own body, its own slot), so no two threads write the same memory; anything shared is summed
// afterwards on one thread in a fixed order, which keeps results independent of the thread count.
// Each thread takes one contiguous block of the items (parallel_for); per-thread lists are sorted
// by item after joining, so nothing depends on which thread ran what.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <limits>
#include <utility>
#include <vector>

#include "engine/clock.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace hertzmorph::engine {

inline int thread_index() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

// Bodies per thread below which an automatic thread count stops adding threads: the loops of a
// small scene cost less than waking a thread (and waiting threads spin: two processes of two
// threads on two cores slowed a 30-body run by 5-20x).
inline constexpr std::size_t kBodiesPerThread = 256;

// The threads for a scene of `bodies` bodies: `requested`, or with 0 (automatic) every core the
// machine reports, at most one per kBodiesPerThread bodies, at least 1.
inline int threads_for(int requested, std::size_t bodies) {
  if (requested > 0) return requested;
#ifdef _OPENMP
  const std::size_t by_size = std::max<std::size_t>(1, bodies / kBodiesPerThread);
  return static_cast<int>(std::min<std::size_t>(by_size, static_cast<std::size_t>(std::max(1, omp_get_num_procs()))));
#else
  (void)bodies;
  return 1;
#endif
}

// A requested thread count as a scene setting: the count, or 0 (automatic: threads_for decides
// from the scene's size at each step).
inline int resolve_threads(int requested) { return requested > 0 ? requested : 0; }

inline bool parallel_available() {
#ifdef _OPENMP
  return true;
#else
  return false;
#endif
}

// Where parallel_for adds each thread's busy seconds (the time it spent on its share of a loop's
// items, not the wait for the others at the loop's end): slot t for thread t, sized by whoever sets
// it; nullptr (the default): nothing is measured. The calling thread's own (thread_local): a loop
// reads it before it starts its team, so scenes stepped on different threads keep theirs apart.
inline std::vector<double>*& thread_busy_sink() {
  thread_local std::vector<double>* sink = nullptr;
  return sink;
}

// Sets the calling thread's sink for a scope (a stage of a step) and restores the previous one.
class ThreadBusyScope {
 public:
  // busy == nullptr: measure nothing in this scope. Else it is resized to at least `threads` slots.
  ThreadBusyScope(std::vector<double>* busy, int threads) : previous_(thread_busy_sink()) {
    if (busy != nullptr && busy->size() < static_cast<std::size_t>(std::max(1, threads)))
      busy->resize(static_cast<std::size_t>(std::max(1, threads)), 0.0);
    thread_busy_sink() = busy;
  }
  ~ThreadBusyScope() { thread_busy_sink() = previous_; }
  ThreadBusyScope(const ThreadBusyScope&) = delete;
  ThreadBusyScope& operator=(const ThreadBusyScope&) = delete;

 private:
  std::vector<double>* previous_;
};

// The blocks parallel_for hands out: thread t of `threads` takes items [block_begin(t),
// block_begin(t + 1)) of `count`; with q = count / threads and r = count % threads, the first r
// threads take q + 1 items, the others q. block_owner is the inverse: the thread whose block holds
// `item`. A loop whose items follow another loop's (a contact found by the pair loop, updated by
// the contact loop) runs each on that thread through parallel_for_owned.
inline std::size_t block_begin(std::size_t count, int threads, int t) {
  const std::size_t n = static_cast<std::size_t>(std::max(1, threads)), k = static_cast<std::size_t>(t);
  const std::size_t q = count / n, r = count % n;
  return k * q + std::min(k, r);
}
inline int block_owner(std::size_t item, std::size_t count, int threads) {
  const std::size_t n = static_cast<std::size_t>(std::max(1, threads));
  const std::size_t q = count / n, r = count % n;
  const std::size_t long_blocks = r * (q + 1);
  return static_cast<int>(item < long_blocks ? item / (q + 1) : r + (item - long_blocks) / q);
}

// The first exception (lowest item index) thrown inside a parallel loop, rethrown after it: the same
// item's error whatever the thread count.
class FirstError {
 public:
  void record(std::size_t item, std::exception_ptr error) {
#ifdef _OPENMP
#pragma omp critical(hertzmorph_first_error)
#endif
    {
      if (item < item_) {
        item_ = item;
        error_ = error;
      }
    }
  }
  void rethrow() {
    if (error_) {
      std::exception_ptr e = error_;
      error_ = nullptr;
      item_ = std::numeric_limits<std::size_t>::max();
      std::rethrow_exception(e);
    }
  }

 private:
  std::size_t item_ = std::numeric_limits<std::size_t>::max();
  std::exception_ptr error_;
};

#ifdef _OPENMP
// The team of the parallel loops below: `threads` threads (fewer when nested in another parallel
// region), thread t handing its items to run(i) through each_item(team, t, run); run catches an
// item's exception, and the lowest item's is rethrown after the team's closing barrier. Each
// thread's busy seconds go to the calling thread's sink (thread_busy_sink), slot t.
template <class EachItem, class Body>
void team_for(int threads, EachItem&& each_item, Body&& body) {
  FirstError first;
  std::vector<double>* const busy = thread_busy_sink();  // the calling thread's: read before the team starts
#pragma omp parallel num_threads(threads)
  {
    const auto start = busy != nullptr ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
    const int team = omp_get_num_threads(), t = omp_get_thread_num();
    each_item(team, t, [&](std::size_t i) {
      try {
        body(i);
      } catch (...) {
        first.record(i, std::current_exception());
      }
    });
    // Each thread its own slot (the sink has one per thread), then the region's closing barrier.
    if (busy != nullptr) (*busy)[static_cast<std::size_t>(t)] += seconds_since(start);
  }
  first.rethrow();
}
#endif

// for (i = 0; i < count; ++i) body(i), on `threads` threads (serial when 1 or without OpenMP);
// exceptions are caught per item and the lowest item's rethrown after the loop (every item runs
// either way, as on many threads).
//
// Each thread takes one contiguous block of the items (block_begin), the same block while the count
// stays. So a body, a pair or a contact is handled by the same thread step
// after step, and its cache lines stay in that core's cache; and as the step's loops run over
// orders that go together (contacts created in pair order, pairs in body order), the blocks of
// one loop mostly meet those of the next. The dynamic schedule (chunks of 64 to whichever thread
// asked first) balanced the load better but moved every line between the cores from one step to
// the next: on the 2-vCPU VM, P1 bed, two threads ran at 0.62 x one thread with it, 0.78 x with
// this (docs/performance.md). Which thread runs an item never changes a result (each item writes
// only its own slots).
template <class Body>
void parallel_for(std::size_t count, int threads, Body&& body) {
  FirstError first;
  std::vector<double>* const busy = thread_busy_sink();  // the calling thread's: read before the team starts
#ifdef _OPENMP
  // One thread: the plain loop, without entering OpenMP at all. An `if (false)` parallel region
  // still starts a team of one and hands out the dynamic schedule's chunks through libgomp: with
  // the step's several loops that was most of a small scene's step (a two-body step took 12-20 us,
  // 30 % of it in futex system calls, on a loaded 2-core machine). Same items, same order.
  if (threads <= 1) {
    const auto start = busy != nullptr ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
    for (std::size_t i = 0; i < count; ++i) {
      try {
        body(i);
      } catch (...) {
        first.record(i, std::current_exception());
      }
    }
    if (busy != nullptr) (*busy)[0] += seconds_since(start);
    first.rethrow();
    return;
  }
  // The team may be smaller than asked (nested in another parallel region): its blocks then.
  team_for(
      threads,
      [&](int team, int t, const auto& run) {
        const std::size_t end = block_begin(count, team, t + 1);
        for (std::size_t i = block_begin(count, team, t); i < end; ++i) run(i);
      },
      body);
  return;
#else
  const auto start = busy != nullptr ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
  (void)threads;
  for (std::size_t i = 0; i < count; ++i) {
    try {
      body(i);
    } catch (...) {
      first.record(i, std::current_exception());
      break;
    }
  }
  if (busy != nullptr) (*busy)[0] += seconds_since(start);
#endif
  first.rethrow();
}

// for (i = 0; i < count; ++i) body(i) as parallel_for does it, but item i on thread owner[i] (a value
// in [0, threads); in a smaller team, owner[i] modulo its size), each thread its items in increasing
// order: a contact on the thread that found it, so that its cache lines stay in that core's cache
// from one stage to the next. Results as parallel_for's: each item writes only its own slots.
template <class Body>
void parallel_for_owned(std::size_t count, int threads, const std::uint16_t* owner, Body&& body) {
#ifdef _OPENMP
  if (threads > 1) {
    team_for(
        threads,
        [&](int team, int t, const auto& run) {
          for (std::size_t i = 0; i < count; ++i)
            if (owner[i] % team == t) run(i);
        },
        body);
    return;
  }
#endif
  (void)owner;
  parallel_for(count, threads, std::forward<Body>(body));
}

// Thread t's part [first, second) of the items [begin.front(), begin.back()) in a team of `team`:
// begin's own bounds in the team of `threads` they were set for, parallel_for's blocks of the
// range in a smaller one.
inline std::pair<std::size_t, std::size_t> weighted_block(const std::vector<std::size_t>& begin, int threads, int team,
                                                          int t) {
  if (team == threads) return {begin[static_cast<std::size_t>(t)], begin[static_cast<std::size_t>(t) + 1]};
  const std::size_t count = begin.back() - begin.front();
  return {begin.front() + block_begin(count, team, t), begin.front() + block_begin(count, team, t + 1)};
}

// for (i = begin[0]; i < begin.back(); ++i) body(i), thread t taking [begin[t], begin[t + 1])
// (begin: threads + 1 increasing bounds, set by the caller to balance its items' work; a smaller
// team takes parallel_for's blocks of the whole range). Results as parallel_for's.
template <class Body>
void parallel_for_blocks(const std::vector<std::size_t>& begin, int threads, Body&& body) {
  const std::size_t count = begin.back() - begin.front();
#ifdef _OPENMP
  if (threads > 1 && begin.size() == static_cast<std::size_t>(threads) + 1) {
    team_for(
        threads,
        [&](int team, int t, const auto& run) {
          const auto [from, to] = weighted_block(begin, threads, team, t);
          for (std::size_t i = from; i < to; ++i) run(i);
        },
        body);
    return;
  }
#endif
  const std::size_t offset = begin.front();
  parallel_for(count, threads, [&](std::size_t i) { body(offset + i); });
}

// Two loops in one team, with no barrier between them: thread t takes items [begin[t], begin[t +
// 1]) of the first (as parallel_for_blocks) and then its block of the second's `count_2` items (as
// parallel_for), so the two loops' waits are one. For loops whose items write nothing the other's
// read. Errors: the first loop's lowest item's, else the second's (on one thread the second loop
// does not run after an error in the first).
template <class First, class Second>
void parallel_for_blocks_then(const std::vector<std::size_t>& begin, std::size_t count_2, int threads, First&& first,
                              Second&& second) {
#ifdef _OPENMP
  if (threads > 1 && begin.size() == static_cast<std::size_t>(threads) + 1) {
    const std::size_t second_base = begin.back();
    team_for(
        threads,
        [&](int team, int t, const auto& run) {
          const auto [from, to] = weighted_block(begin, threads, team, t);
          for (std::size_t i = from; i < to; ++i) run(i);
          const std::size_t end = block_begin(count_2, team, t + 1);
          for (std::size_t j = block_begin(count_2, team, t); j < end; ++j) run(second_base + j);
        },
        [&](std::size_t i) {
          if (i < second_base)
            first(i);
          else
            second(i - second_base);
        });
    return;
  }
#endif
  parallel_for_blocks(begin, threads, first);
  parallel_for(count_2, threads, second);
}

}  // namespace hertzmorph::engine
