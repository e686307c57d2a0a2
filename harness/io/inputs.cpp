#include "io/inputs.h"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <vector>

#include "hertzmorph/input_error.h"
#include "hertzmorph/material.h"
#include "io/input_file.h"

#if !defined(_WIN32)
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#else
#include <filesystem>
#endif

#ifndef HERTZMORPH_SOURCE_DATA_DIR
#define HERTZMORPH_SOURCE_DATA_DIR "data"
#endif

namespace hertzmorph::io {
namespace {

// A key given twice in one object: JSON parsers keep one of the two silently (nlohmann the last),
// so a shape library defining P3 twice ran with the second. Thrown out of the parser's callback.
struct DuplicateKey {
  std::string key, object;  // object: the key path to the object ("" for the top level)
};

nlohmann::json read_json(const std::string& path, const std::string& what) {
  return parse_input_json(read_input_file(path, what, kMaxJsonInputBytes), what + " " + path);
}

std::string human_bytes(std::uint64_t bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB"};
  double value = static_cast<double>(bytes);
  int unit = 0;
  while (value >= 1024.0 && unit < 4) {
    value /= 1024.0;
    ++unit;
  }
  std::ostringstream out;
  out.precision(unit == 0 ? 20 : 3);
  out << value << " " << units[unit];
  return out.str();
}

[[noreturn]] void refuse_size(const std::string& path, const std::string& what, std::uint64_t size, std::uint64_t max) {
  throw InputError(what + " " + path + " is " + human_bytes(size) + ", above the limit of " + human_bytes(max) +
                   " for a " + what + "; is it the right file?");
}

#if !defined(_WIN32)
const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Opens without blocking (a FIFO with no writer would block a plain open) and checks the type and
// the size. Returns the descriptor; the caller closes it.
int open_checked(const std::string& path, const std::string& what, std::uint64_t max_bytes, std::uint64_t& size) {
  if (path.empty()) throw InputError(what + ": the path is empty; give a file");
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) throw InputError("cannot open input file " + path + " (" + what + "): " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int error = errno;
    ::close(fd);
    throw InputError("cannot read input file " + path + " (" + what + "): " + std::strerror(error));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    throw InputError(what + " " + path + " is " + kind_of(st.st_mode) + ", not a regular file; give a file");
  }
  size = static_cast<std::uint64_t>(st.st_size);
  if (size > max_bytes) {
    ::close(fd);
    refuse_size(path, what, size, max_bytes);
  }
  return fd;
}
#endif

}  // namespace

std::uint64_t check_input_file(const std::string& path, const std::string& what, std::uint64_t max_bytes) {
#if !defined(_WIN32)
  std::uint64_t size = 0;
  ::close(open_checked(path, what, max_bytes, size));
  return size;
#else
  if (path.empty()) throw InputError(what + ": the path is empty; give a file");
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw InputError("cannot open input file " + path + " (" + what + ")");
  if (!std::filesystem::is_regular_file(status))
    throw InputError(what + " " + path + " is not a regular file; give a file");
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError("cannot read input file " + path + " (" + what + "): " + ec.message());
  if (size > max_bytes) refuse_size(path, what, size, max_bytes);
  return size;
#endif
}

std::string read_input_file(const std::string& path, const std::string& what, std::uint64_t max_bytes) {
#if !defined(_WIN32)
  std::uint64_t size = 0;
  const int fd = open_checked(path, what, max_bytes, size);
  std::string contents;
  contents.reserve(static_cast<std::size_t>(size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd);
      throw InputError("cannot read input file " + path + " (" + what + "): " + std::strerror(error));
    }
    if (got == 0) break;
    contents.append(buffer, static_cast<std::size_t>(got));
    if (contents.size() > max_bytes) {  // it grew while being read
      ::close(fd);
      refuse_size(path, what, contents.size(), max_bytes);
    }
  }
  ::close(fd);
  return contents;
#else
  check_input_file(path, what, max_bytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open input file " + path + " (" + what + ")");
  std::string contents;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    contents.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (contents.size() > max_bytes) refuse_size(path, what, contents.size(), max_bytes);
  }
  return contents;
#endif
}

Material load_material(const std::string& path) {
  return material_from_object(read_json(path, "material file"), "material file " + path);
}

const ShapeParameters& ShapeLibrary::find(const std::string& name) const {
  const auto it = particles.find(name);
  if (it == particles.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw InputError("shape '" + name + "' is unknown; valid shapes are " + list);
  }
  return it->second;
}

ShapeLibrary load_shapes(const std::string& path) {
  const nlohmann::json in = read_json(path, "shape file");
  ShapeLibrary library;
  if (!in.is_object() || !in.contains("particles") || !in.at("particles").is_object())
    throw InputError("shape file " + path + " must hold an object with a 'particles' object");
  require_known_keys(in, {"description", "particles", "samples"}, "shape file " + path);
  for (auto it = in.at("particles").begin(); it != in.at("particles").end(); ++it) {
    const std::string where = "shape file " + path + ", particle " + it.key();
    const nlohmann::json& p = it.value();
    if (!p.is_object()) throw InputError(where + " must be an object");
    require_safe_name(it.key(), "shape file " + path + ", particles");
    require_known_keys(p, {"aspect_ratio", "sphericity", "equivalent_diameter", "description"}, where);
    try {
      ShapeParameters shape{json_number(p, "aspect_ratio", where, aspect_ratio_range()),
                            json_number(p, "sphericity", where, sphericity_index_range()),
                            json_number(p, "equivalent_diameter", where, equivalent_diameter_range())};
      library.particles[it.key()] = shape;
      library.names.push_back(it.key());
    } catch (const nlohmann::json::out_of_range& error) {
      throw InputError(where + ": missing key (" + error.what() +
                       "); needs aspect_ratio, sphericity, equivalent_diameter");
    }
  }
  if (in.contains("samples")) {
    if (!in.at("samples").is_object()) throw InputError("shape file " + path + ": 'samples' must be an object");
    for (auto it = in.at("samples").begin(); it != in.at("samples").end(); ++it) {
      const std::string where = "shape file " + path + ", sample " + it.key();
      const nlohmann::json& p = it.value();
      if (!p.is_object() || !p.contains("particle") || !p.at("particle").is_string())
        throw InputError(where + " must be an object with a 'particle' name");
      require_safe_name(it.key(), "shape file " + path + ", samples");
      require_known_keys(p, {"particle", "box", "porosity_target", "description"}, where);
      SampleDefinition sample;
      sample.particle = p.at("particle").get<std::string>();
      if (library.particles.count(sample.particle) == 0)
        throw InputError(where + ": particle '" + sample.particle + "' is not in the file's particles");
      if (p.contains("box")) sample.box = json_number(p, "box", where, open_closed(0.0, 10.0, "m"));
      if (p.contains("porosity_target"))
        sample.porosity_target = json_number(p, "porosity_target", where, open_open(0.0, 1.0));
      library.samples[it.key()] = sample;
      library.sample_names.push_back(it.key());
    }
  }
  return library;
}

const SampleDefinition* ShapeLibrary::find_sample(const std::string& name) const {
  const auto it = samples.find(name);
  return it == samples.end() ? nullptr : &it->second;
}

std::string default_data_directory() {
  if (const char* env = std::getenv("HERTZMORPH_DATA"); env != nullptr && env[0] != '\0') return env;
  return HERTZMORPH_SOURCE_DATA_DIR;
}

nlohmann::json parse_input_json(const std::string& text, const std::string& what_path) {
  // One entry per open object or array: the keys seen in it (objects) and the key that opened it.
  struct Open {
    bool object;
    std::string name;
    std::set<std::string> keys;
  };
  std::vector<Open> open;
  std::string last_key;
  const auto callback = [&](int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    if (event == Event::object_start || event == Event::array_start) {
      open.push_back({event == Event::object_start, open.empty() ? std::string() : last_key, {}});
    } else if (event == Event::object_end || event == Event::array_end) {
      if (!open.empty()) open.pop_back();
    } else if (event == Event::key && !open.empty()) {
      last_key = parsed.get<std::string>();
      if (!open.back().keys.insert(last_key).second) {
        std::string object;
        for (const Open& o : open)
          if (!o.name.empty()) object += (object.empty() ? "" : ".") + o.name;
        throw DuplicateKey{last_key, object};
      }
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text, callback);
  } catch (const nlohmann::json::exception& error) {
    throw InputError(what_path + " is not valid JSON: " + error.what());
  } catch (const DuplicateKey& twice) {
    throw InputError(what_path + ": the key '" + twice.key + "' is given twice" +
                     (twice.object.empty() ? std::string(" at the top level") : " in '" + twice.object + "'") +
                     "; each name may appear once (a JSON reader would keep one of the two silently)");
  }
}

void require_known_keys(const nlohmann::json& object, std::initializer_list<const char*> known, const std::string& where) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    bool ok = false;
    for (const char* k : known) ok = ok || it.key() == k;
    if (ok) continue;
    std::string list;
    for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
    throw InputError(where + ": unknown key '" + it.key() + "'; valid keys are " + list);
  }
}

const std::string& require_safe_name(const std::string& name, const std::string& where) {
  bool safe = !name.empty() && name.size() <= 64 && name[0] != '.';
  for (char c : name)
    safe = safe && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.');
  if (!safe)
    throw InputError(where + ": the name '" + name + "' is not a safe name for files; valid names are 1 to 64 letters, " +
                     "digits, '_', '-' and '.', not starting with '.'");
  return name;
}

}  // namespace hertzmorph::io
