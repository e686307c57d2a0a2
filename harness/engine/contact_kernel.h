// Which path runs the contact law (engine/contact_table.h):
//  - pfc: PFC's per-contact calls on each contact's model, its shear history in local axes carried
//    with the contact plane (the reference: what the PFC adapter and any third-party plugin run);
//  - batch: the plugin's batch law over arrays of contacts, bit-identical to pfc (the reference too);
//  - fast: the plugin's fast law (batch law version 3), the history in global axes turned with the
//    contact plane, one pass per contact: the same physics as the reference to rounding, not its bits.
// A kernel the loaded plugin cannot run falls back: fast -> batch -> pfc (ContactTable::kernel_for).
#pragma once

#include <optional>
#include <string_view>

namespace hertzmorph::engine {

enum class ContactKernel { pfc, batch, fast };

// The version of each kernel's arithmetic: a change that moves any result's bits gets a new one, so
// that an output names the trajectory it is on. pfc and batch share one (they agree bit for bit).
inline constexpr int kReferenceKernelVersion = 1;
inline constexpr int kFastKernelVersion = 1;

inline const char* kernel_name(ContactKernel kernel) {
  return kernel == ContactKernel::pfc ? "pfc" : kernel == ContactKernel::batch ? "batch" : "fast";
}
inline int kernel_version(ContactKernel kernel) {
  return kernel == ContactKernel::fast ? kFastKernelVersion : kReferenceKernelVersion;
}
// The pfc and batch kernels give the same bits, so a state of one continues under the other.
inline bool same_trajectories(ContactKernel a, ContactKernel b) {
  return (a == ContactKernel::fast) == (b == ContactKernel::fast);
}
inline std::optional<ContactKernel> parse_kernel(std::string_view name) {
  if (name == "pfc") return ContactKernel::pfc;
  if (name == "batch") return ContactKernel::batch;
  if (name == "fast") return ContactKernel::fast;
  return std::nullopt;
}
inline constexpr const char* kKernelChoices = "batch, fast, pfc";
// What every command and scene runs unless told: the fast kernel. The tests that pin the reference's
// bits name pfc or batch.
inline constexpr ContactKernel kDefaultKernel = ContactKernel::fast;

}  // namespace hertzmorph::engine
