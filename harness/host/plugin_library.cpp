#include "host/plugin_library.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>

#include "hertzmorph/input_error.h"
#include "io/checkpoint.h"
#include "io/input_file.h"

#if defined(_WIN32)
#include <windows.h>
#else
#include <dlfcn.h>
#if defined(__linux__)
#include <elf.h>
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
template <typename Ehdr, typename Phdr, typename Shdr>
void check_elf_tables(const std::string& path, const std::string& bytes) {
  const std::uint64_t size = bytes.size();
  if (size < sizeof(Ehdr)) throw PluginError("contact-model plugin " + path + " is truncated: shorter than an ELF header");
  Ehdr header;
  std::memcpy(&header, bytes.data(), sizeof header);
  if (header.e_type != ET_DYN)
    throw PluginError("contact-model plugin " + path + " is an ELF file but not a shared object");
  auto within = [&](std::uint64_t offset, std::uint64_t count, std::uint64_t entry, const char* what) {
    if (count == 0) return;
    if (entry == 0 || offset > size || count > (size - offset) / entry)
      throw PluginError(fmt::format("contact-model plugin {} is truncated or damaged: its {} ends past the end of the "
                                    "file ({} bytes)", path, what, size));
  };
  within(header.e_phoff, header.e_phnum, header.e_phentsize, "program header table");
  within(header.e_shoff, header.e_shnum, header.e_shentsize, "section header table");
  if (header.e_phnum == 0) throw PluginError("contact-model plugin " + path + " has no program headers: not loadable");
  if (header.e_phentsize < sizeof(Phdr))
    throw PluginError("contact-model plugin " + path + " has a malformed program header table");
  for (unsigned k = 0; k < header.e_phnum; ++k) {
    Phdr segment;
    std::memcpy(&segment, bytes.data() + header.e_phoff + std::uint64_t{k} * header.e_phentsize, sizeof segment);
    if (segment.p_type != PT_LOAD && segment.p_type != PT_DYNAMIC) continue;
    if (segment.p_offset > size || segment.p_filesz > size - segment.p_offset)
      throw PluginError(fmt::format("contact-model plugin {} is truncated: segment {} needs bytes up to {}, the file "
                                    "has {}", path, k, static_cast<std::uint64_t>(segment.p_offset + segment.p_filesz),
                                    size));
  }
  (void)sizeof(Shdr);
}
#endif

// The whole library file, checked: a regular file, and (on Linux) a complete ELF shared object.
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
  if (bytes[EI_CLASS] == ELFCLASS64)
    check_elf_tables<Elf64_Ehdr, Elf64_Phdr, Elf64_Shdr>(path, bytes);
  else if (bytes[EI_CLASS] == ELFCLASS32)
    check_elf_tables<Elf32_Ehdr, Elf32_Phdr, Elf32_Shdr>(path, bytes);
  else
    throw PluginError("contact-model plugin " + path + " has an unknown ELF class");
#endif
  return bytes;
}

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
  const std::string bytes = read_library_file(path);
  identity_.path = path;
  identity_.hash = fmt::format("{:016x}", io::fnv1a64(bytes));
  std::string error;
  handle_ = open_library(path, error);
  if (handle_ == nullptr) throw PluginError("cannot load contact-model plugin " + path + ": " + error);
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
        if (law != nullptr && law->version() == plugin::kBatchLawVersion) batch_law_ = law;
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

// ---- the checked boundary (host/checked_model.h) ----

namespace hertzmorph::host {

nlohmann::json PluginIdentity::to_json() const {
  return {{"path", path}, {"name", name}, {"version", fmt::format("{}.{}", major_version, minor_version)}, {"hash", hash}};
}

std::string PluginIdentity::label() const { return "contact-model plugin " + name + " (" + path + ")"; }

namespace {

// Runs one plugin call: InputError passes, anything else becomes a PluginCallError naming the
// plugin and the call.
template <typename Call>
auto guarded(const std::string& label, const char* call, Call&& body) -> decltype(body()) {
  try {
    return body();
  } catch (const InputError&) {
    throw;
  } catch (const PluginCallError&) {
    throw;  // from a nested checked model (propagateStateInformation, copy)
  } catch (const std::exception& e) {
    throw PluginCallError(label + ": " + call + " threw " + e.what());
  } catch (...) {
    throw PluginCallError(label + ": " + call + " threw an exception that is not a std::exception");
  }
}

[[noreturn]] void refuse_value(const std::string& label, const char* call, const std::string& what, double value,
                               const std::string& limit) {
  throw PluginCallError(label + ": " + call + " returned " + what + " = " + format_number(value) + " (" + limit +
                        "); the plugin is broken or was given a state it cannot handle");
}

void check_bounded(const std::string& label, const char* call, const char* what, double value, double max,
                   const char* unit) {
  if (!std::isfinite(value)) refuse_value(label, call, what, value, "not a finite number");
  if (std::abs(value) > max) refuse_value(label, call, what, value, fmt::format("|value| above {:g} {}", max, unit));
}

void check_vector(const std::string& label, const char* call, const Eigen::Vector3d& v, double max, const char* unit) {
  static const char* component[] = {"x (normal)", "y (shear s)", "z (shear t)"};
  for (int k = 0; k < 3; ++k) check_bounded(label, call, component[k], v[k], max, unit);
}

void check_stiffness(const std::string& label, const char* call, const plugin::EffectiveStiffness& k) {
  for (const auto& [what, value] : {std::pair{"normal", k.normal}, std::pair{"shear", k.shear}}) {
    check_bounded(label, call, what, value, kMaxPluginStiffness, "");
    if (value < 0.0) refuse_value(label, call, what, value, "negative stiffness");
  }
}

}  // namespace

CheckedModel::CheckedModel(plugin::ContactModelMechanical* inner, std::shared_ptr<const std::string> label,
                           const plugin::BatchLaw* batch_law)
    : inner_(inner), label_(std::move(label)), batch_law_(batch_law) {}

const plugin::BatchLaw* batch_law_of(const plugin::ContactModelMechanical& model) {
  const auto* checked = dynamic_cast<const CheckedModel*>(&model);
  return checked != nullptr ? checked->batch_law() : nullptr;
}
const plugin::ContactModelMechanical& unchecked(const plugin::ContactModelMechanical& model) {
  const auto* checked = dynamic_cast<const CheckedModel*>(&model);
  return checked != nullptr ? checked->inner() : model;
}
std::string label_of(const plugin::ContactModelMechanical& model) {
  const auto* checked = dynamic_cast<const CheckedModel*>(&model);
  return checked != nullptr ? checked->label() : "contact model '" + model.getName() + "'";
}
plugin::ContactModelMechanical& unchecked(plugin::ContactModelMechanical& model) {
  auto* checked = dynamic_cast<CheckedModel*>(&model);
  return checked != nullptr ? checked->inner() : model;
}

CheckedModel::~CheckedModel() {
  try {
    inner_->destroy();
  } catch (...) {  // a destructor must not throw; the model is lost either way
  }
}

const plugin::ContactModelMechanical& CheckedModel::unwrap(const plugin::ContactModelMechanical& other) {
  const auto* checked = dynamic_cast<const CheckedModel*>(&other);
  return checked != nullptr ? *checked->inner_ : other;
}
plugin::ContactModelMechanical& CheckedModel::unwrap(plugin::ContactModelMechanical& other) {
  auto* checked = dynamic_cast<CheckedModel*>(&other);
  return checked != nullptr ? *checked->inner_ : other;
}

std::string CheckedModel::getName() const {
  return guarded(*label_, "getName()", [&] { return inner_->getName(); });
}
int CheckedModel::getMinorVersion() const {
  return guarded(*label_, "getMinorVersion()", [&] { return inner_->getMinorVersion(); });
}
plugin::ContactModelMechanical* CheckedModel::clone() const {
  plugin::ContactModelMechanical* made = guarded(*label_, "clone()", [&] { return inner_->clone(); });
  if (made == nullptr) throw PluginCallError(*label_ + ": clone() returned null");
  return new CheckedModel(made, label_, batch_law_);
}
void CheckedModel::copy(const plugin::ContactModelMechanical& from) {
  guarded(*label_, "copy()", [&] { inner_->copy(unwrap(from)); });
}
void CheckedModel::destroy() { delete this; }
std::string CheckedModel::getProperties() const {
  return guarded(*label_, "getProperties()", [&] { return inner_->getProperties(); });
}
plugin::PropertyValue CheckedModel::getProperty(unsigned index) const {
  plugin::PropertyValue value = guarded(*label_, "getProperty()", [&] { return inner_->getProperty(index); });
  // A number the host reads as a result (normal_force, effective_radius, ...) must be finite.
  if (const double* number = std::get_if<double>(&value); number != nullptr && !std::isfinite(*number))
    refuse_value(*label_, "getProperty()", fmt::format("property {}", index), *number, "not a finite number");
  if (const Eigen::Vector3d* vector = std::get_if<Eigen::Vector3d>(&value); vector != nullptr && !vector->allFinite())
    refuse_value(*label_, "getProperty()", fmt::format("property {}", index), vector->squaredNorm(), "not finite");
  return value;
}
bool CheckedModel::setProperty(unsigned index, const plugin::PropertyValue& value) {
  return guarded(*label_, "setProperty()", [&] { return inner_->setProperty(index, value); });
}
bool CheckedModel::getPropertyReadOnly(unsigned index) const {
  return guarded(*label_, "getPropertyReadOnly()", [&] { return inner_->getPropertyReadOnly(index); });
}
unsigned CheckedModel::getPropertyIndex(std::string_view name) const {
  return guarded(*label_, "getPropertyIndex()", [&] { return inner_->getPropertyIndex(name); });
}
bool CheckedModel::validate(plugin::ContactState& state, double timestep) {
  return guarded(*label_, "validate()", [&] { return inner_->validate(state, timestep); });
}
bool CheckedModel::checkActivity(double gap) const {
  return guarded(*label_, "checkActivity()", [&] { return inner_->checkActivity(gap); });
}
double CheckedModel::getActivityDistance() const {
  const double d = guarded(*label_, "getActivityDistance()", [&] { return inner_->getActivityDistance(); });
  check_bounded(*label_, "getActivityDistance()", "the activity distance", d, kMaxPluginActivityDistance, "m");
  if (d < 0.0) refuse_value(*label_, "getActivityDistance()", "the activity distance", d, "negative");
  return d;
}
bool CheckedModel::isSliding() const {
  return guarded(*label_, "isSliding()", [&] { return inner_->isSliding(); });
}
bool CheckedModel::forceDisplacementLaw(plugin::ContactState& state, double timestep) {
  return guarded(*label_, "forceDisplacementLaw()", [&] { return inner_->forceDisplacementLaw(state, timestep); });
}
void CheckedModel::propagateStateInformation(plugin::ContactModelMechanical& old_model, const plugin::LocalAxes& old_axes,
                                             const plugin::LocalAxes& new_axes) {
  guarded(*label_, "propagateStateInformation()",
          [&] { inner_->propagateStateInformation(unwrap(old_model), old_axes, new_axes); });
}
void CheckedModel::setForce(const Eigen::Vector3d& local_force, double gap) {
  guarded(*label_, "setForce()", [&] { inner_->setForce(local_force, gap); });
}
void CheckedModel::resetForcesAndMoments() {
  guarded(*label_, "resetForcesAndMoments()", [&] { inner_->resetForcesAndMoments(); });
}
bool CheckedModel::isOKToDelete() const {
  return guarded(*label_, "isOKToDelete()", [&] { return inner_->isOKToDelete(); });
}
Eigen::Vector3d CheckedModel::getForce() const {
  const Eigen::Vector3d f = guarded(*label_, "getForce()", [&] { return inner_->getForce(); });
  check_vector(*label_, "getForce()", f, kMaxPluginForce, "N");
  return f;
}
Eigen::Vector3d CheckedModel::getMomentOn1() const {
  const Eigen::Vector3d m = guarded(*label_, "getMomentOn1()", [&] { return inner_->getMomentOn1(); });
  check_vector(*label_, "getMomentOn1()", m, kMaxPluginMoment, "N m");
  return m;
}
Eigen::Vector3d CheckedModel::getMomentOn2() const {
  const Eigen::Vector3d m = guarded(*label_, "getMomentOn2()", [&] { return inner_->getMomentOn2(); });
  check_vector(*label_, "getMomentOn2()", m, kMaxPluginMoment, "N m");
  return m;
}
plugin::EffectiveStiffness CheckedModel::getEffectiveTranslationalStiffness() const {
  const auto k = guarded(*label_, "getEffectiveTranslationalStiffness()",
                         [&] { return inner_->getEffectiveTranslationalStiffness(); });
  check_stiffness(*label_, "getEffectiveTranslationalStiffness()", k);
  return k;
}
plugin::EffectiveStiffness CheckedModel::getEffectiveRotationalStiffness() const {
  const auto k =
      guarded(*label_, "getEffectiveRotationalStiffness()", [&] { return inner_->getEffectiveRotationalStiffness(); });
  check_stiffness(*label_, "getEffectiveRotationalStiffness()", k);
  return k;
}
std::string CheckedModel::getEnergies() const {
  return guarded(*label_, "getEnergies()", [&] { return inner_->getEnergies(); });
}
double CheckedModel::getEnergy(unsigned index) const {
  const double e = guarded(*label_, "getEnergy()", [&] { return inner_->getEnergy(index); });
  check_bounded(*label_, "getEnergy()", fmt::format("energy {}", index).c_str(), e, kMaxPluginEnergy, "J");
  return e;
}
bool CheckedModel::getEnergyAccumulate(unsigned index) const {
  return guarded(*label_, "getEnergyAccumulate()", [&] { return inner_->getEnergyAccumulate(index); });
}
void CheckedModel::setEnergy(unsigned index, double value) {
  guarded(*label_, "setEnergy()", [&] { inner_->setEnergy(index, value); });
}
std::string CheckedModel::archive() const {
  return guarded(*label_, "archive()", [&] { return inner_->archive(); });
}
void CheckedModel::restore(const std::string& archived) {
  guarded(*label_, "restore()", [&] { inner_->restore(archived); });
}

}  // namespace hertzmorph::host
