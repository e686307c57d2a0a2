#include "host/plugin_library.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <cerrno>
#include <filesystem>
#include <fmt/format.h>
#include <map>
#include <optional>
#include <tuple>
#include <vector>

#include "hertzmorph/input_error.h"
#include "io/checkpoint.h"
#include "io/input_file.h"

#if defined(_WIN32)
#include <windows.h>
#else
#include <dlfcn.h>
#include <fcntl.h>
#include <unistd.h>
#if defined(__linux__)
#include <elf.h>
#include <link.h>
#endif
#endif

namespace hertzmorph::host {
namespace {

#if defined(_WIN32)
void* open_library(const std::string& path, std::string& error) {
  HMODULE module = LoadLibraryA(path.c_str());
  if (module == nullptr) error = "LoadLibrary failed with error " + std::to_string(GetLastError());
  return reinterpret_cast<void*>(module);
}
void* find_symbol(void* handle, const char* symbol) {
  return reinterpret_cast<void*>(GetProcAddress(reinterpret_cast<HMODULE>(handle), symbol));
}
void close_library(void* handle) { FreeLibrary(reinterpret_cast<HMODULE>(handle)); }
constexpr const char* kLibrarySuffix = ".dll";
#else
void* open_library(const std::string& path, std::string& error) {
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* message = dlerror();
    error = message != nullptr ? message : "dlopen failed";
  }
  return handle;
}
void* find_symbol(void* handle, const char* symbol) { return dlsym(handle, symbol); }
void close_library(void* handle) { dlclose(handle); }
constexpr const char* kLibrarySuffix = ".so";
#endif


constexpr std::uint64_t kMaxPluginBytes = std::uint64_t{1} << 30;  // 1 GiB

#if defined(__linux__)
// The ELF checks before dlopen. The dynamic loader trusts the file: a program header table, a
// PT_DYNAMIC or a dynamic entry that points anywhere makes it read or write there (a SIGSEGV inside
// dlopen), and a segment past the end of the file faults (SIGBUS) when touched. So every structure
// the loader reads before the library's own code runs is checked here against the bytes that will
// be loaded: the ELF header (this machine's class, byte order and architecture), the program headers
// (in bounds, loadable segments consistent and in order), the dynamic section (one PT_DYNAMIC,
// inside a loaded segment, its entries DT_NULL-terminated within it, the tables it names inside the
// loaded image with their entry sizes, string offsets inside the string table, relocations writing
// inside the image).
using Ehdr = ElfW(Ehdr);
using Phdr = ElfW(Phdr);
using Dyn = ElfW(Dyn);
using Rela = ElfW(Rela);
using Rel = ElfW(Rel);
using Sym = ElfW(Sym);
using Addr = ElfW(Addr);

#if defined(__x86_64__)
constexpr int kNativeMachine = EM_X86_64;
#elif defined(__aarch64__)
constexpr int kNativeMachine = EM_AARCH64;
#elif defined(__i386__)
constexpr int kNativeMachine = EM_386;
#elif defined(__arm__)
constexpr int kNativeMachine = EM_ARM;
#elif defined(__riscv)
constexpr int kNativeMachine = EM_RISCV;
#elif defined(__powerpc64__)
constexpr int kNativeMachine = EM_PPC64;
#elif defined(__s390x__)
constexpr int kNativeMachine = EM_S390;
#else
constexpr int kNativeMachine = -1;  // not checked here; dlopen refuses another architecture itself
#endif

class ElfCheck {
 public:
  ElfCheck(const std::string& path, const std::string& bytes) : path_(path), bytes_(bytes), size_(bytes.size()) {}

  void run() {
    header();
    program_headers();
    dynamic_section();
  }

 private:
  [[noreturn]] void damaged(const std::string& what) const {
    throw PluginError("contact-model plugin " + path_ + " is damaged: " + what + "; it is not loaded");
  }
  [[noreturn]] void truncated(const std::string& what) const {
    throw PluginError(fmt::format("contact-model plugin {} is truncated or damaged: {} ends past the end of the file "
                                  "({} bytes); it is not loaded", path_, what, size_));
  }
  bool in_file(std::uint64_t offset, std::uint64_t length) const { return offset <= size_ && length <= size_ - offset; }
  template <typename T>
  T at(std::uint64_t offset) const {
    T value;
    std::memcpy(&value, bytes_.data() + offset, sizeof value);
    return value;
  }

  void header() {
    if (size_ < sizeof(Ehdr)) throw PluginError("contact-model plugin " + path_ + " is truncated: shorter than an ELF header");
    const int native_class = sizeof(void*) == 8 ? ELFCLASS64 : ELFCLASS32;
    if (bytes_[EI_CLASS] != native_class)
      throw PluginError(fmt::format("contact-model plugin {} is a {}-bit library; this host is {}-bit", path_,
                                    bytes_[EI_CLASS] == ELFCLASS64 ? 64 : bytes_[EI_CLASS] == ELFCLASS32 ? 32 : 0,
                                    8 * sizeof(void*)));
    const int native_data = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__ ? ELFDATA2LSB : ELFDATA2MSB;
    if (bytes_[EI_DATA] != native_data)
      throw PluginError("contact-model plugin " + path_ + " has the byte order of another machine (EI_DATA)");
    e_ = at<Ehdr>(0);
    if (e_.e_ident[EI_VERSION] != EV_CURRENT || e_.e_version != EV_CURRENT) damaged("its ELF version is not 1 (EV_CURRENT)");
    if (e_.e_type != ET_DYN) throw PluginError("contact-model plugin " + path_ + " is an ELF file but not a shared object");
    if (kNativeMachine >= 0 && e_.e_machine != kNativeMachine)
      throw PluginError(fmt::format("contact-model plugin {} is built for another architecture (e_machine {}, this host "
                                    "{})", path_, e_.e_machine, kNativeMachine));
    if (e_.e_ehsize < sizeof(Ehdr)) damaged(fmt::format("its ELF header size e_ehsize = {} is below {}", e_.e_ehsize, sizeof(Ehdr)));
    if (e_.e_phnum == 0) throw PluginError("contact-model plugin " + path_ + " has no program headers: not loadable");
    if (e_.e_phentsize != sizeof(Phdr))
      damaged(fmt::format("its program header entry size e_phentsize = {}, not {}", e_.e_phentsize, sizeof(Phdr)));
    if (!in_file(e_.e_phoff, std::uint64_t{e_.e_phnum} * sizeof(Phdr))) truncated("its program header table");
    if (e_.e_shnum > 0 && (e_.e_shentsize == 0 || e_.e_shoff > size_ || e_.e_shnum > (size_ - e_.e_shoff) / e_.e_shentsize))
      truncated("its section header table");
  }

  void program_headers() {
    int dynamic_count = 0;
    for (unsigned k = 0; k < e_.e_phnum; ++k) {
      const Phdr p = at<Phdr>(e_.e_phoff + std::uint64_t{k} * sizeof(Phdr));
      if (p.p_type == PT_NULL) continue;
      if (!in_file(p.p_offset, p.p_filesz))
        throw PluginError(fmt::format("contact-model plugin {} is truncated: segment {} needs bytes up to {}, the file "
                                      "has {}", path_, k, static_cast<std::uint64_t>(p.p_offset) + p.p_filesz, size_));
      if (p.p_type == PT_LOAD) {
        if (p.p_filesz > p.p_memsz) damaged(fmt::format("loadable segment {} has p_filesz {} above p_memsz {}", k, p.p_filesz, p.p_memsz));
        if (p.p_vaddr + p.p_memsz < p.p_vaddr) damaged(fmt::format("loadable segment {} wraps the address space", k));
        if (p.p_align > 1 && ((p.p_align & (p.p_align - 1)) != 0 || (p.p_vaddr - p.p_offset) % p.p_align != 0))
          damaged(fmt::format("loadable segment {} has an alignment {} that its offset and address do not share", k, p.p_align));
        if (!loads_.empty() && p.p_vaddr < loads_.back().p_vaddr + loads_.back().p_memsz)
          damaged(fmt::format("loadable segment {} overlaps or precedes the one before it", k));
        loads_.push_back(p);
      } else if (p.p_type == PT_DYNAMIC) {
        ++dynamic_count;
        dynamic_ = p;
      }
    }
    if (loads_.empty()) damaged("it has no loadable segment (PT_LOAD)");
    if (dynamic_count == 0)
      damaged("it has no dynamic section (no PT_DYNAMIC program header), which a shared library needs");
    if (dynamic_count > 1) damaged(fmt::format("it has {} dynamic sections (PT_DYNAMIC program headers); a library has one", dynamic_count));
  }

  // The loaded segment holding [address, address + length) in memory (file_backed: within its file
  // bytes), or nullptr.
  const Phdr* segment_of(std::uint64_t address, std::uint64_t length, bool file_backed) const {
    for (const Phdr& p : loads_) {
      const std::uint64_t extent = file_backed ? p.p_filesz : p.p_memsz;
      if (address >= p.p_vaddr && address - p.p_vaddr <= extent && length <= extent - (address - p.p_vaddr)) return &p;
    }
    return nullptr;
  }
  // The file offset of a table the dynamic section names, checked inside the loaded image's file bytes.
  std::uint64_t table(const char* name, std::uint64_t address, std::uint64_t length) const {
    const Phdr* p = segment_of(address, length, true);
    if (p == nullptr)
      damaged(fmt::format("its dynamic section's {} (address {:#x}, {} bytes) is not inside a loaded segment", name,
                          address, length));
    return address - p->p_vaddr + p->p_offset;
  }

  void dynamic_section() {
    const Phdr& d = dynamic_;
    const std::string where = fmt::format("its dynamic section (PT_DYNAMIC at file offset {:#x}, {} bytes)",
                                          static_cast<std::uint64_t>(d.p_offset), static_cast<std::uint64_t>(d.p_filesz));
    if (d.p_filesz < sizeof(Dyn) || d.p_filesz % sizeof(Dyn) != 0)
      damaged(fmt::format("{} is not a whole number of entries of {} bytes", where, sizeof(Dyn)));
    const Phdr* holder = segment_of(d.p_vaddr, d.p_filesz, true);
    if (holder == nullptr || d.p_vaddr - holder->p_vaddr != d.p_offset - holder->p_offset)
      damaged(where + " is not inside a loaded segment at its own address");
    const std::uint64_t count = d.p_filesz / sizeof(Dyn);
    std::map<std::int64_t, std::uint64_t> single;  // the tags that may appear once, by value
    std::vector<std::uint64_t> strings;            // DT_NEEDED, DT_SONAME, DT_RPATH, DT_RUNPATH offsets
    bool terminated = false;
    for (std::uint64_t k = 0; k < count; ++k) {
      const Dyn entry = at<Dyn>(d.p_offset + k * sizeof(Dyn));
      const auto tag = static_cast<std::int64_t>(entry.d_tag);
      if (tag == DT_NULL) {
        terminated = true;
        break;
      }
      if (tag < 0) damaged(fmt::format("{}: entry {} has the tag {}, which is not a dynamic tag", where, k, tag));
      if (tag == DT_NEEDED || tag == DT_SONAME || tag == DT_RPATH || tag == DT_RUNPATH) {
        strings.push_back(entry.d_un.d_val);
        continue;
      }
      switch (tag) {
        case DT_PLTGOT: case DT_HASH: case DT_GNU_HASH: case DT_STRTAB: case DT_SYMTAB: case DT_RELA: case DT_RELASZ:
        case DT_RELAENT: case DT_STRSZ: case DT_SYMENT: case DT_INIT: case DT_FINI: case DT_REL: case DT_RELSZ:
        case DT_RELENT: case DT_PLTREL: case DT_JMPREL: case DT_PLTRELSZ: case DT_INIT_ARRAY: case DT_FINI_ARRAY:
        case DT_INIT_ARRAYSZ: case DT_FINI_ARRAYSZ: case DT_VERSYM: case DT_VERDEF: case DT_VERNEED:
          if (!single.emplace(tag, entry.d_un.d_val).second)
            damaged(fmt::format("{}: the tag {} appears twice (entry {})", where, tag, k));
          break;
        default:
          break;  // other tags (flags, counts, DT_DEBUG) name no table
      }
    }
    if (!terminated)
      damaged(fmt::format("{}: none of its {} entries is DT_NULL: the section does not end within itself", where, count));
    auto value = [&](std::int64_t tag) -> std::optional<std::uint64_t> {
      const auto it = single.find(tag);
      return it == single.end() ? std::nullopt : std::optional<std::uint64_t>(it->second);
    };
    auto required = [&](std::int64_t tag, const char* name) {
      const auto v = value(tag);
      if (!v) damaged(fmt::format("{} has no {}, which a shared library needs", where, name));
      return *v;
    };
    // The string table, and every name in it the loader reads.
    const std::uint64_t strsz = required(DT_STRSZ, "DT_STRSZ (the string table's size)");
    const std::uint64_t strtab = table("DT_STRTAB", required(DT_STRTAB, "DT_STRTAB (the string table)"), strsz);
    for (const std::uint64_t offset : strings)
      if (offset >= strsz || std::memchr(bytes_.data() + strtab + offset, '\0', strsz - offset) == nullptr)
        damaged(fmt::format("{}: a library name (DT_NEEDED, DT_SONAME, DT_RPATH or DT_RUNPATH) at string offset {} "
                            "is not a terminated string inside the string table ({} bytes)", where, offset, strsz));
    // The symbol table and a hash table (the loader looks symbols up through it).
    (void)table("DT_SYMTAB", required(DT_SYMTAB, "DT_SYMTAB (the symbol table)"), sizeof(Sym));
    if (const auto ent = value(DT_SYMENT); ent && *ent != sizeof(Sym))
      damaged(fmt::format("{}: DT_SYMENT = {}, not {}", where, *ent, sizeof(Sym)));
    if (!value(DT_HASH) && !value(DT_GNU_HASH)) damaged(where + " has neither DT_HASH nor DT_GNU_HASH (a symbol hash table)");
    if (const auto h = value(DT_HASH)) (void)table("DT_HASH", *h, 8);
    if (const auto h = value(DT_GNU_HASH)) (void)table("DT_GNU_HASH", *h, 16);
    // The relocations, each writing inside the loaded image.
    relocations<Rela>(where, "DT_RELA", value(DT_RELA), value(DT_RELASZ), value(DT_RELAENT), "DT_RELASZ", "DT_RELAENT");
    relocations<Rel>(where, "DT_REL", value(DT_REL), value(DT_RELSZ), value(DT_RELENT), "DT_RELSZ", "DT_RELENT");
    if (const auto jmprel = value(DT_JMPREL)) {
      const auto kind = value(DT_PLTREL);
      if (!kind || (*kind != DT_RELA && *kind != DT_REL))
        damaged(where + ": DT_JMPREL without a DT_PLTREL of DT_RELA or DT_REL");
      const auto size = value(DT_PLTRELSZ);
      if (*kind == DT_RELA)
        relocations<Rela>(where, "DT_JMPREL", jmprel, size, sizeof(Rela), "DT_PLTRELSZ", "");
      else
        relocations<Rel>(where, "DT_JMPREL", jmprel, size, sizeof(Rel), "DT_PLTRELSZ", "");
    }
    // The constructors and destructors the loader calls, and the other tables it reads.
    for (const auto& [array, size, name] : {std::tuple{DT_INIT_ARRAY, DT_INIT_ARRAYSZ, "DT_INIT_ARRAY"},
                                            std::tuple{DT_FINI_ARRAY, DT_FINI_ARRAYSZ, "DT_FINI_ARRAY"}}) {
      const auto a = value(array);
      const auto n = value(size);
      if (a.has_value() != n.has_value()) damaged(fmt::format("{}: {} without its size, or a size without it", where, name));
      if (a && (*n % sizeof(Addr) != 0 || segment_of(*a, *n, false) == nullptr))
        damaged(fmt::format("{}: {} ({:#x}, {} bytes) is not an array of addresses inside a loaded segment", where, name, *a, *n));
    }
    for (const auto& [tag, name] : {std::pair{DT_INIT, "DT_INIT"}, std::pair{DT_FINI, "DT_FINI"},
                                    std::pair{DT_PLTGOT, "DT_PLTGOT"}, std::pair{DT_VERSYM, "DT_VERSYM"},
                                    std::pair{DT_VERDEF, "DT_VERDEF"}, std::pair{DT_VERNEED, "DT_VERNEED"}})
      if (const auto a = value(tag); a && segment_of(*a, 1, false) == nullptr)
        damaged(fmt::format("{}: {} ({:#x}) is not inside a loaded segment", where, name, *a));
  }

  template <typename Entry>
  void relocations(const std::string& where, const char* name, std::optional<std::uint64_t> address,
                   std::optional<std::uint64_t> size, std::optional<std::uint64_t> entry, const char* size_name,
                   const char* entry_name) const {
    if (!address) return;
    if (!size) damaged(fmt::format("{}: {} without {}", where, name, size_name));
    if (entry && *entry != sizeof(Entry))
      damaged(fmt::format("{}: {} = {}, not {}", where, *entry_name != '\0' ? entry_name : "its entry size", *entry, sizeof(Entry)));
    if (*size % sizeof(Entry) != 0)
      damaged(fmt::format("{}: {} = {} is not a whole number of relocations of {} bytes", where, size_name, *size, sizeof(Entry)));
    const std::uint64_t offset = table(name, *address, *size);
    for (std::uint64_t k = 0; k < *size / sizeof(Entry); ++k) {
      const Entry r = at<Entry>(offset + k * sizeof(Entry));
      if (segment_of(r.r_offset, sizeof(Addr), false) == nullptr)
        damaged(fmt::format("{}: relocation {} of {} writes at {:#x}, outside every loaded segment", where, k, name,
                            static_cast<std::uint64_t>(r.r_offset)));
    }
  }

  const std::string& path_;
  const std::string& bytes_;
  std::uint64_t size_;
  Ehdr e_{};
  std::vector<Phdr> loads_;
  Phdr dynamic_{};
};
#endif

// The whole library file, checked: a regular file, and (on Linux) a complete ELF shared object whose
// structures the dynamic loader reads are well-formed (ElfCheck).
std::string read_library_file(const std::string& path) {
  std::string bytes;
  try {
    bytes = io::read_input_file(path, "contact-model plugin", kMaxPluginBytes);
  } catch (const InputError& e) {
    throw PluginError(e.what());
  }
#if defined(__linux__)
  if (bytes.size() < EI_NIDENT || std::memcmp(bytes.data(), ELFMAG, SELFMAG) != 0)
    throw PluginError("contact-model plugin " + path + " is not a shared library (no ELF header)");
  if (bytes[EI_CLASS] != ELFCLASS64 && bytes[EI_CLASS] != ELFCLASS32)
    throw PluginError("contact-model plugin " + path + " has an unknown ELF class");
  ElfCheck(path, bytes).run();
#endif
  return bytes;
}

#if !defined(_WIN32)
// The private copy the library is loaded from: `bytes` (the file as read and checked once) written to
// a new file of this process's own in $TMPDIR (else /tmp). The caller removes it right after dlopen:
// the mapping keeps the copy alive, and nothing another process does to the plugin's file (a `cp`
// over it, a truncation) reaches the running library.
std::string write_private_copy(const std::string& path, const std::string& bytes) {
  const char* env = std::getenv("TMPDIR");
  const std::string directory = env != nullptr && env[0] != '\0' ? env : "/tmp";
  std::string name = directory + "/hertzmorph-plugin-XXXXXX.so";
  const int fd = ::mkostemps(name.data(), 3, O_CLOEXEC);
  if (fd < 0)
    throw PluginError(fmt::format("contact-model plugin {}: cannot create its private copy in {} ($TMPDIR): {}", path,
                                  directory, std::strerror(errno)));
  const char* data = bytes.data();
  std::size_t left = bytes.size();
  int error = 0;
  while (left > 0) {
    const ssize_t wrote = ::write(fd, data, left);
    if (wrote < 0 && errno == EINTR) continue;
    if (wrote <= 0) {
      error = wrote < 0 ? errno : ENOSPC;
      break;
    }
    data += wrote;
    left -= static_cast<std::size_t>(wrote);
  }
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    ::unlink(name.c_str());
    throw PluginError(fmt::format("contact-model plugin {}: cannot write its private copy {}: {}", path, name,
                                  std::strerror(error)));
  }
  return name;
}
#endif

// A relative path is relative to the current directory; dlopen would search the library path for
// a name without '/'.
std::string absolute_path(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(path, ec);
  return ec ? path : absolute.lexically_normal().string();
}

template <typename Function>
Function resolve(void* handle, const char* symbol, const std::string& path) {
  void* address = find_symbol(handle, symbol);
  if (address == nullptr)
    throw PluginError("contact-model plugin " + path + " does not export the entry point '" + symbol + "'");
  return reinterpret_cast<Function>(address);
}

}  // namespace

void check_shared_object(const std::string& path) { (void)read_library_file(path); }

PluginLibrary::PluginLibrary(const std::string& given) : path_(absolute_path(given)) {
  const std::string& path = path_;
  if (given.empty()) throw PluginError("--model: the plugin path is empty; give a shared library");
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw PluginError("contact-model plugin not found: " + path + " (build it, or give --model PATH)");
  // Read once and checked; the hash is of these bytes, and these bytes are what is loaded.
  const std::string bytes = read_library_file(path);
  identity_.path = path;
  identity_.hash = fmt::format("{:016x}", io::fnv1a64(bytes));
  std::string error;
#if defined(_WIN32)
  handle_ = open_library(path, error);
  if (handle_ == nullptr) throw PluginError("cannot load contact-model plugin " + path + ": " + error);
#else
  const std::string copy = write_private_copy(path, bytes);
  handle_ = open_library(copy, error);
  ::unlink(copy.c_str());  // the mapping keeps it; the name goes now, whatever dlopen did
  if (handle_ == nullptr)
    throw PluginError("cannot load contact-model plugin " + path + " (from its private copy " + copy + "): " + error +
                      (error.find("ermission") != std::string::npos || error.find("map segment") != std::string::npos
                           ? "; if that directory is on a file system mounted noexec, set TMPDIR to one that is not"
                           : ""));
#endif
  try {
    const auto get_name = resolve<plugin::GetNameFunction>(handle_, plugin::kGetNameSymbol, path);
    const auto get_major = resolve<plugin::GetVersionFunction>(handle_, plugin::kGetMajorVersionSymbol, path);
    const auto get_minor = resolve<plugin::GetVersionFunction>(handle_, plugin::kGetMinorVersionSymbol, path);
    create_ = resolve<plugin::CreateInstanceFunction>(handle_, plugin::kCreateInstanceSymbol, path);
    try {
      const char* name = get_name();
      name_ = name != nullptr ? name : "";
      major_ = get_major();
      minor_ = get_minor();
    } catch (...) {
      throw PluginError("contact-model plugin " + path + ": an entry point (getName, getMajorVersion, getMinorVersion) threw");
    }
    if (name_.compare(0, plugin::kMechanicalPluginPrefix.size(), plugin::kMechanicalPluginPrefix) != 0 ||
        name_.size() == plugin::kMechanicalPluginPrefix.size())
      throw PluginError("contact-model plugin " + path + " is named '" + name_ + "'; a mechanical contact model's name must start with '" +
                        std::string(plugin::kMechanicalPluginPrefix) + "'");
    if (major_ != plugin::kInterfaceMajorVersion)
      throw PluginError("contact-model plugin " + path + " has major version " + std::to_string(major_) +
                        "; this host needs major version " + std::to_string(plugin::kInterfaceMajorVersion));
    // The optional batch law: used when present and of this host's version, else the per-contact path.
    if (const auto get_batch = reinterpret_cast<plugin::GetBatchLawFunction>(
            find_symbol(handle_, plugin::kGetBatchLawSymbol))) {
      try {
        const plugin::BatchLaw* law = get_batch();
        if (law != nullptr && law->version() >= plugin::kBatchLawOldestVersion && law->version() <= plugin::kBatchLawVersion)
          batch_law_ = law;
      } catch (...) {
        throw PluginError("contact-model plugin " + path + ": getBatchLaw() threw");
      }
    }
  } catch (...) {
    close_library(handle_);
    handle_ = nullptr;
    throw;
  }
  identity_.name = name_;
  identity_.major_version = major_;
  identity_.minor_version = minor_;
  label_ = std::make_shared<const std::string>(identity_.label());
}

void* PluginLibrary::symbol(const char* name) const { return find_symbol(handle_, name); }

PluginLibrary::~PluginLibrary() {
  if (handle_ != nullptr) close_library(handle_);
}

ModelPtr PluginLibrary::create_instance() const {
  void* made = nullptr;
  try {
    made = create_();
  } catch (const std::exception& e) {
    throw PluginError("contact-model plugin " + path_ + ": createInstance() threw: " + e.what());
  } catch (...) {
    throw PluginError("contact-model plugin " + path_ + ": createInstance() threw an exception that is not a std::exception");
  }
  auto* model = static_cast<plugin::ContactModelMechanical*>(made);
  if (model == nullptr) throw PluginError("contact-model plugin " + path_ + ": createInstance() returned null");
  return ModelPtr(model);
}

ModelPtr PluginLibrary::create_checked_instance() const {
  ModelPtr raw = create_instance();
  ModelPtr checked(new CheckedModel(raw.get(), label_, batch_law_));
  (void)raw.release();  // owned by the wrapper now
  return checked;
}

ModelPtr make_contact_model(const plugin::ContactModelMechanical& prototype) {
  ModelPtr model(prototype.clone());
  if (!model) throw PluginCallError("contact model '" + prototype.getName() + "': clone() returned null");
  model->copy(prototype);
  return model;
}

std::string default_plugin_path() {
  if (const char* env = std::getenv("HERTZMORPH_MODEL"); env != nullptr && env[0] != '\0') return env;
  std::filesystem::path exe;
#if defined(_WIN32)
  char buffer[MAX_PATH];
  GetModuleFileNameA(nullptr, buffer, MAX_PATH);
  exe = buffer;
#else
  std::error_code ec;
  exe = std::filesystem::read_symlink("/proc/self/exe", ec);
#endif
  const std::filesystem::path library =
      exe.parent_path().parent_path() / "lib" / (std::string("contactmodelmechanical3dhertzmorph") + kLibrarySuffix);
  return library.string();
}

}  // namespace hertzmorph::host
