#include "fix_hertzmorph_history.h"

#include <algorithm>
#include <string>

namespace hertzmorph::lmp {

FixHertzmorphHistory::FixHertzmorphHistory(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) : Fix(lmp, narg, arg) {
  if (narg != 3) error->all(FLERR, std::string("fix hertzmorph/history takes no arguments (it is created by pair_style hertzmorph)"));
  restart_peratom = 1;
  maxexchange = 1 + kMaxContactsPerAtom * ContactEntry::kPacked;
  grow_arrays(atom->nmax);
  atom->add_callback(LAMMPS_NS::Atom::GROW);
  atom->add_callback(LAMMPS_NS::Atom::RESTART);
}

FixHertzmorphHistory::~FixHertzmorphHistory() {
  atom->delete_callback(id, LAMMPS_NS::Atom::GROW);
  atom->delete_callback(id, LAMMPS_NS::Atom::RESTART);
}

void FixHertzmorphHistory::grow_arrays(int nmax) {
  if (static_cast<int>(contacts_.size()) < nmax) contacts_.resize(nmax);
}

void FixHertzmorphHistory::copy_arrays(int i, int j, int /*delflag*/) { contacts_[j] = contacts_[i]; }

void FixHertzmorphHistory::set_arrays(int i) { contacts_[i].clear(); }

ContactEntry* FixHertzmorphHistory::find(int i, double key) {
  for (ContactEntry& e : contacts_[i])
    if (e.key == key) return &e;
  return nullptr;
}

ContactEntry& FixHertzmorphHistory::add(int i, double key) {
  std::vector<ContactEntry>& list = contacts_[i];
  if (static_cast<int>(list.size()) >= kMaxContactsPerAtom)
    error->one(FLERR, "hertzmorph: atom " + std::to_string(atom->tag[i]) + " would have more than " +
                          std::to_string(kMaxContactsPerAtom) +
                          " contacts; valid range is [0, " + std::to_string(kMaxContactsPerAtom) +
                          "] (overlaps this deep mean the timestep is too large)");
  list.emplace_back();
  list.back().key = key;
  return list.back();
}

void FixHertzmorphHistory::prune_partners(int nlocal, std::uint64_t pass) {
  for (int i = 0; i < nlocal; ++i) {
    std::vector<ContactEntry>& list = contacts_[i];
    list.erase(std::remove_if(list.begin(), list.end(),
                              [pass](const ContactEntry& e) { return e.key > 0.0 && e.seen != pass; }),
               list.end());
  }
}

void FixHertzmorphHistory::prune_wall(int nlocal, double key, std::uint64_t pass) {
  for (int i = 0; i < nlocal; ++i) {
    std::vector<ContactEntry>& list = contacts_[i];
    list.erase(std::remove_if(list.begin(), list.end(),
                              [key, pass](const ContactEntry& e) { return e.key == key && e.seen != pass; }),
               list.end());
  }
}

void FixHertzmorphHistory::prune_wall(const std::vector<int>& atoms, double key, std::uint64_t pass) {
  for (const int i : atoms) {
    std::vector<ContactEntry>& list = contacts_[i];
    list.erase(std::remove_if(list.begin(), list.end(),
                              [key, pass](const ContactEntry& e) { return e.key == key && e.seen != pass; }),
               list.end());
  }
}

int FixHertzmorphHistory::pack_exchange(int i, double* buf) {
  const std::vector<ContactEntry>& list = contacts_[i];
  buf[0] = static_cast<double>(list.size());
  int m = 1;
  for (const ContactEntry& e : list) {
    e.pack(buf + m);
    m += ContactEntry::kPacked;
  }
  return m;
}

int FixHertzmorphHistory::unpack_exchange(int nlocal, double* buf) {
  grow_arrays(nlocal + 1);
  const int n = static_cast<int>(buf[0]);
  std::vector<ContactEntry>& list = contacts_[nlocal];
  list.assign(n, ContactEntry{});
  for (int k = 0; k < n; ++k) list[k].unpack(buf + 1 + k * ContactEntry::kPacked);
  return 1 + n * ContactEntry::kPacked;
}

// Restart: buf[0] is the count of values including itself (LAMMPS's convention), then -kRestartFormat
// (a negative number, where a file written before the fast kernel has its entry count) and the
// entries as exchange packs them. A file of that older format (buf[1] >= 0: its count, then 11 doubles
// an entry with the local axes) is read and its shear forces turned into global axes.
namespace {
constexpr int kRestartFormat = 2;  // 1: entries with local axes (ContactEntry::kPackedLocalAxes)
}

int FixHertzmorphHistory::pack_restart(int i, double* buf) {
  buf[1] = -static_cast<double>(kRestartFormat);
  const int m = pack_exchange(i, buf + 2);
  buf[0] = m + 2;
  return m + 2;
}

void FixHertzmorphHistory::unpack_restart(int nlocal, int nth) {
  double** extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; ++k) m += static_cast<int>(extra[nlocal][m]);
  const double* buf = &extra[nlocal][m + 1];
  grow_arrays(nlocal + 1);
  std::vector<ContactEntry>& list = contacts_[nlocal];
  if (buf[0] >= 0.0) {  // format 1
    const int n = static_cast<int>(buf[0]);
    list.assign(n, ContactEntry{});
    for (int k = 0; k < n; ++k) list[k].unpack_local_axes(buf + 1 + k * ContactEntry::kPackedLocalAxes);
    return;
  }
  if (buf[0] != -static_cast<double>(kRestartFormat))
    error->one(FLERR, "fix hertzmorph/history: atom " + std::to_string(atom->tag[nlocal]) +
                          ": the restart file's contact history is of format " + std::to_string(-buf[0]) +
                          "; valid formats are 1 and " + std::to_string(kRestartFormat) +
                          " (a restart file written by a newer hertzmorph-lmp)");
  unpack_exchange(nlocal, const_cast<double*>(buf + 1));
}

int FixHertzmorphHistory::size_restart(int i) {
  return 3 + static_cast<int>(contacts_[i].size()) * ContactEntry::kPacked;
}

int FixHertzmorphHistory::maxsize_restart() {
  int most = 0;
  for (int i = 0; i < atom->nlocal; ++i) most = std::max(most, size_restart(i));
  return most;
}

double FixHertzmorphHistory::memory_usage() {
  double bytes = static_cast<double>(contacts_.capacity() * sizeof(std::vector<ContactEntry>));
  for (const auto& list : contacts_) bytes += static_cast<double>(list.capacity() * sizeof(ContactEntry));
  return bytes;
}

}  // namespace hertzmorph::lmp
