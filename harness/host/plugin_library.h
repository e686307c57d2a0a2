// Loading a contact-model plugin at run time, as PFC loads a contact-model DLL: open the
// library, resolve the four C entry points, check the name prefix and the major version,
// create the prototype. The library stays loaded as long as this object lives; every model
// it made must be destroyed first.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "hertzmorph/contact_model_mechanical.h"
#include "host/checked_model.h"

namespace hertzmorph::host {

class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Frees a model through the plugin's own destroy().
struct ModelDeleter {
  void operator()(plugin::ContactModelMechanical* model) const {
    if (model != nullptr) model->destroy();
  }
};
using ModelPtr = std::unique_ptr<plugin::ContactModelMechanical, ModelDeleter>;

class PluginLibrary {
 public:
  // Throws PluginError with the path and the reason when the library cannot be used. A relative
  // path is taken relative to the current directory (never searched on the system's library
  // path). The file is read once (a regular file, at most 1 GiB) and checked before dlopen: for
  // ELF, a complete shared object of this machine whose header, program headers and dynamic section
  // are well-formed (check_shared_object). Those bytes are hashed (identity().hash) and written to a
  // private temporary file ($TMPDIR, else /tmp) that is dlopen'ed and removed at once: the library
  // runs from what was checked and hashed, and a plugin file rewritten or truncated on disk while it
  // is in use (`cp new.so` during a campaign) cannot fault the run.
  explicit PluginLibrary(const std::string& path);
  ~PluginLibrary();
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;

  const std::string& path() const { return path_; }
  const std::string& name() const { return name_; }  // e.g. contactmodelmechanical3dhertzmorph
  int major_version() const { return major_; }
  int minor_version() const { return minor_; }

  // Path (absolute), name, version and the file's hash, for summaries and the resume check.
  const PluginIdentity& identity() const { return identity_; }

  // An exported symbol of the loaded library (its private copy), nullptr when it has none.
  void* symbol(const char* name) const;

  // A new model from createInstance() (the prototype of a contact type), as the plugin made it.
  ModelPtr create_instance() const;
  // The same behind the checked boundary (host/checked_model.h): what the harness runs with.
  ModelPtr create_checked_instance() const;
  // The plugin's batch law (include/hertzmorph/batch_law.h), nullptr when it exports none or one of
  // another version.
  const plugin::BatchLaw* batch_law() const { return batch_law_; }

 private:
  std::string path_;
  void* handle_ = nullptr;
  std::string name_;
  int major_ = 0;
  int minor_ = 0;
  plugin::CreateInstanceFunction create_ = nullptr;
  const plugin::BatchLaw* batch_law_ = nullptr;
  PluginIdentity identity_;
  std::shared_ptr<const std::string> label_;
};

// Refuses (PluginError naming the path and what is wrong) a file that cannot be a complete shared
// object: missing, not a regular file, too small, not ELF (on Linux), another machine's, truncated,
// or damaged where the dynamic loader would read it (program headers, PT_DYNAMIC and its entries,
// the tables they name, relocation targets).
void check_shared_object(const std::string& path);

// Where the harness looks for the plugin when no --model is given: $HERTZMORPH_MODEL, then
// ../lib/contactmodelmechanical3dhertzmorph.so next to the running executable.
std::string default_plugin_path();

// A contact's own model: clone of the prototype, then copy of its properties (PFC's way).
ModelPtr make_contact_model(const plugin::ContactModelMechanical& prototype);

}  // namespace hertzmorph::host
