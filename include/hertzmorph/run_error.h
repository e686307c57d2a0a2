// The one error type of a run that broke after its inputs were accepted: the engine stopping on an
// unstable state (engine::EngineError: which contact, which step, what exceeded what) and a plugin
// call that failed or returned what the host refuses (host::PluginCallError). Bad input is
// hertzmorph::InputError (input_error.h); the harness exits 2 for that and 1 for this.
#pragma once

#include <stdexcept>

namespace hertzmorph {

class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace hertzmorph
