// Output files are written whole or not at all: to a temporary file beside the target, flushed
// and closed, then renamed over it. An interrupted run leaves the previous file or none.
#pragma once

#include <string>

namespace hertzmorph::io {

// Throws std::runtime_error naming the path on any failure (and removes the temporary file).
void write_file_atomically(const std::string& path, const std::string& contents);

// Creates a directory (and parents); throws std::runtime_error naming it on failure.
void ensure_directory(const std::string& path);

}  // namespace hertzmorph::io
