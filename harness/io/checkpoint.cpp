#include "io/checkpoint.h"

#include <fmt/format.h>
#include <filesystem>
#include <system_error>

#include "hertzmorph/input_error.h"
#include "io/atomic_file.h"
#include "io/input_file.h"
#include "version.h"

namespace hertzmorph::io {

std::uint64_t fnv1a64(const std::string& bytes) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const unsigned char c : bytes) {
    hash ^= c;
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

void write_checkpoint(const std::string& path, const nlohmann::json& payload) {
  const std::string body = payload.dump();
  const std::string header = fmt::format("HERTZMORPH-CHECKPOINT format={} version={} bytes={} fnv1a64={:016x}\n",
                                         kCheckpointFormat, kVersion, body.size(), fnv1a64(body));
  write_file_atomically(path, header + body);
}

nlohmann::json read_checkpoint(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(std::filesystem::symlink_status(path, ec)))
    throw InputError(fmt::format("checkpoint {}: cannot open it (is --resume the run's output directory?)", path));
  const std::string text = read_input_file(path, "checkpoint", kMaxCheckpointBytes);
  const std::size_t newline = text.find('\n');
  if (newline == std::string::npos || newline > 512)
    throw InputError(fmt::format("checkpoint {}: not a hertzmorph checkpoint (bad header)", path));
  const std::string header = text.substr(0, newline);
  const std::string body = text.substr(newline + 1);
  int format = 0;
  char version[64] = {0};
  unsigned long long bytes = 0, checksum = 0;
  if (std::sscanf(header.c_str(), "HERTZMORPH-CHECKPOINT format=%d version=%63s bytes=%llu fnv1a64=%llx", &format,
                  version, &bytes, &checksum) != 4)
    throw InputError(fmt::format("checkpoint {}: not a hertzmorph checkpoint (bad header)", path));
  if (format != kCheckpointFormat)
    throw InputError(fmt::format("checkpoint {}: format {} is not the supported format {}", path, format, kCheckpointFormat));
  if (std::string(version) != kVersion)
    throw InputError(fmt::format("checkpoint {}: written by hertzmorph {}, this is {}; a run resumes only with the "
                                 "version that began it", path, version, kVersion));
  if (body.size() != bytes)
    throw InputError(fmt::format("checkpoint {}: truncated or padded: {} payload bytes, the header says {}", path,
                                 body.size(), bytes));
  if (fnv1a64(body) != checksum)
    throw InputError(fmt::format("checkpoint {}: checksum mismatch (fnv1a64 {:016x}, the header says {:016x}); the "
                                 "file was altered or damaged", path, fnv1a64(body), checksum));
  try {
    return nlohmann::json::parse(body);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("checkpoint {}: payload is not valid JSON ({})", path, e.what()));
  }
}

}  // namespace hertzmorph::io
