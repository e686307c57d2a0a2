// Output files are written whole or not at all: to a temporary file beside the target, flushed
// and closed, then renamed over it. An interrupted run leaves the previous file or none.
#pragma once

#include <string>

namespace hertzmorph::io {

// Throws std::runtime_error naming the path on any failure (and removes the temporary file).
void write_file_atomically(const std::string& path, const std::string& contents);

// Creates a directory (and parents); throws std::runtime_error naming it on failure.
void ensure_directory(const std::string& path);

// Flushes standard output (std::cout and C's stdout, which the harness's printing shares) and
// returns what went wrong with any write to it since the start ("" when every write succeeded):
// a full disk (`> /dev/full`), a closed pipe (SIGPIPE is ignored, so the write fails with EPIPE
// instead of killing the run), a closed descriptor. The harness calls it before it exits and
// turns a failure into exit 1 with the message.
std::string standard_output_error();

}  // namespace hertzmorph::io
