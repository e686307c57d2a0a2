// Reading an input file whole, bounded: the one reader behind every file the harness reads
// (material, shape library, mix, checkpoint, summary, plugin header check). It opens without
// blocking (a FIFO does not hang the open), refuses anything that is not a regular file (a
// directory, a FIFO, a device such as /dev/zero, a socket) and any file above its size limit,
// and reads at most that many bytes even if the file grows meanwhile. Every refusal is a
// hertzmorph::InputError naming what the file is for and its path.
#pragma once

#include <cstdint>
#include <string>

namespace hertzmorph::io {

// Limits: a JSON input (material, shapes, mix, summary) and a checkpoint (a paper-scale run's
// whole state is a few hundred MB).
inline constexpr std::uint64_t kMaxJsonInputBytes = std::uint64_t{64} << 20;   // 64 MiB
inline constexpr std::uint64_t kMaxCheckpointBytes = std::uint64_t{4} << 30;   // 4 GiB

// The whole file. `what` names it in messages ("material file", "checkpoint").
// Throws InputError: missing or unreadable, not a regular file (says which kind), larger than
// max_bytes (says its size and the limit).
std::string read_input_file(const std::string& path, const std::string& what, std::uint64_t max_bytes);

// Checks only that `path` is an existing regular file of at most max_bytes (the same messages).
// Returns its size.
std::uint64_t check_input_file(const std::string& path, const std::string& what, std::uint64_t max_bytes);

}  // namespace hertzmorph::io
