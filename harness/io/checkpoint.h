// Checkpoint files: a one-line header, then a JSON payload.
//
//   HERTZMORPH-CHECKPOINT format=1 version=<project version> bytes=<payload bytes> fnv1a64=<hex>\n
//   <payload>
//
// Written atomically (temporary file, fsync, rename: io/atomic_file.h), so an interrupted write
// leaves the previous checkpoint. Reading checks the header, the length (a truncated file) and the
// FNV-1a 64-bit checksum (an altered one) and refuses the file with a message naming it.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace hertzmorph::io {

inline constexpr int kCheckpointFormat = 1;

std::uint64_t fnv1a64(const std::string& bytes);

// Throws std::runtime_error naming the path if the file cannot be written.
void write_checkpoint(const std::string& path, const nlohmann::json& payload);

// Throws hertzmorph::InputError naming the path and what is wrong (missing, not a checkpoint, other
// format, truncated, checksum mismatch, malformed JSON). A checkpoint from another project version
// is refused too: its `version` must equal this build's.
nlohmann::json read_checkpoint(const std::string& path);

}  // namespace hertzmorph::io
