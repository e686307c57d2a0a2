// fix hertzmorph/history: each owned atom's contacts (partner tag or wall, last normal, shear force in
// global axes, warm start), carried with the atom when it migrates to another rank (exchange hooks) and written
// to and read from restart files. Created by pair_style hertzmorph (ID HERTZMORPH_HISTORY); not meant
// to be given in an input script.
//
// With newton_pair off a pair whose atoms live on two ranks is computed on both, each rank from
// bit-identical inputs (pair_hertzmorph.cpp), so the two copies of its history stay identical and
// either may move with its atom.
#pragma once

#include <vector>

#include "contact_kernel.h"
#include "lammps_headers.h"

namespace hertzmorph::lmp {

inline constexpr int kMaxContactsPerAtom = 64;

class FixHertzmorphHistory : public LAMMPS_NS::Fix {
 public:
  FixHertzmorphHistory(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);
  ~FixHertzmorphHistory() override;
  int setmask() override { return 0; }

  void grow_arrays(int nmax) override;
  void copy_arrays(int i, int j, int delflag) override;
  void set_arrays(int i) override;
  int pack_exchange(int i, double* buf) override;
  int unpack_exchange(int nlocal, double* buf) override;
  int pack_restart(int i, double* buf) override;
  void unpack_restart(int nlocal, int nth) override;
  int size_restart(int i) override;
  int maxsize_restart() override;
  double memory_usage() override;

  std::vector<ContactEntry>& contacts(int i) { return contacts_[i]; }
  // The entry of atom i for `key`, or nullptr.
  ContactEntry* find(int i, double key);
  // A new entry of atom i (error if the atom has kMaxContactsPerAtom already).
  ContactEntry& add(int i, double key);
  // Removes atom i's entries of one kind (partners > 0, or walls with this key) not seen in `pass`.
  void prune_partners(int nlocal, std::uint64_t pass);
  void prune_wall(int nlocal, double key, std::uint64_t pass);
  void prune_wall(const std::vector<int>& atoms, double key, std::uint64_t pass);  // of these atoms only

 private:
  std::vector<std::vector<ContactEntry>> contacts_;
};

}  // namespace hertzmorph::lmp
