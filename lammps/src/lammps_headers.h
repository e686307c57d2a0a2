// The LAMMPS headers of Debian 12's liblammps-dev (20220106), included as SYSTEM headers (they do
// not build warning-free), with the one declaration they need against the system fmt.
//
// The shipped error.h and utils.h call fmt::make_args_checked (fmt 7, bundled inside liblammps),
// but the fmt/format.h they pick up is the system's fmt 9, where it no longer exists. Declaring it
// is enough as long as only the std::string overloads of error->all/one/warning and
// utils::logmesg are called (every message here is built with std::string first).
#pragma once

namespace fmt {
template <typename... Args, typename S>
int make_args_checked(const S&, const Args&...);
}  // namespace fmt

#include "atom.h"
#include "comm.h"
#include "compute.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"
#include "utils.h"
