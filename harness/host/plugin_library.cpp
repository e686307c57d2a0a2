#include "host/plugin_library.h"

#include <cstdlib>
#include <filesystem>

#if defined(_WIN32)
#include <windows.h>
#else
#include <dlfcn.h>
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

template <typename Function>
Function resolve(void* handle, const char* symbol, const std::string& path) {
  void* address = find_symbol(handle, symbol);
  if (address == nullptr)
    throw PluginError("contact-model plugin " + path + " does not export the entry point '" + symbol + "'");
  return reinterpret_cast<Function>(address);
}

}  // namespace

PluginLibrary::PluginLibrary(const std::string& path) : path_(path) {
  if (!std::filesystem::exists(path))
    throw PluginError("contact-model plugin not found: " + path + " (build it, or give --model PATH)");
  std::string error;
  handle_ = open_library(path, error);
  if (handle_ == nullptr) throw PluginError("cannot load contact-model plugin " + path + ": " + error);
  try {
    const auto get_name = resolve<plugin::GetNameFunction>(handle_, plugin::kGetNameSymbol, path);
    const auto get_major = resolve<plugin::GetVersionFunction>(handle_, plugin::kGetMajorVersionSymbol, path);
    const auto get_minor = resolve<plugin::GetVersionFunction>(handle_, plugin::kGetMinorVersionSymbol, path);
    create_ = resolve<plugin::CreateInstanceFunction>(handle_, plugin::kCreateInstanceSymbol, path);
    const char* name = get_name();
    name_ = name != nullptr ? name : "";
    major_ = get_major();
    minor_ = get_minor();
    if (name_.compare(0, plugin::kMechanicalPluginPrefix.size(), plugin::kMechanicalPluginPrefix) != 0 ||
        name_.size() == plugin::kMechanicalPluginPrefix.size())
      throw PluginError("contact-model plugin " + path + " is named '" + name_ + "'; a mechanical contact model's name must start with '" +
                        std::string(plugin::kMechanicalPluginPrefix) + "'");
    if (major_ != plugin::kInterfaceMajorVersion)
      throw PluginError("contact-model plugin " + path + " has major version " + std::to_string(major_) +
                        "; this host needs major version " + std::to_string(plugin::kInterfaceMajorVersion));
  } catch (...) {
    close_library(handle_);
    handle_ = nullptr;
    throw;
  }
}

PluginLibrary::~PluginLibrary() {
  if (handle_ != nullptr) close_library(handle_);
}

ModelPtr PluginLibrary::create_instance() const {
  auto* model = static_cast<plugin::ContactModelMechanical*>(create_());
  if (model == nullptr) throw PluginError("contact-model plugin " + path_ + ": createInstance() returned null");
  return ModelPtr(model);
}

ModelPtr make_contact_model(const plugin::ContactModelMechanical& prototype) {
  ModelPtr model(prototype.clone());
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
