// Which path runs the contact law: the plugin's batch law over arrays of contacts, or PFC's
// per-contact calls (engine/contact_table.h). Both give bit-identical results (tests); `batch`
// needs a plugin that exports a batch law supporting the convention, else the table runs `pfc`.
#pragma once

#include <optional>
#include <string_view>

namespace hertzmorph::engine {

enum class ContactKernel { pfc, batch };

inline const char* kernel_name(ContactKernel kernel) { return kernel == ContactKernel::pfc ? "pfc" : "batch"; }
inline std::optional<ContactKernel> parse_kernel(std::string_view name) {
  if (name == "pfc") return ContactKernel::pfc;
  if (name == "batch") return ContactKernel::batch;
  return std::nullopt;
}
inline constexpr const char* kKernelChoices = "batch, pfc";

}  // namespace hertzmorph::engine
