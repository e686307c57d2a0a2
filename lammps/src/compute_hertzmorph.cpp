#include "compute_hertzmorph.h"

#include <algorithm>
#include <string>

#include "hertzmorph/ellipsoid.h"
#include "fix_hertzmorph_wall.h"
#include "hertzmorph/input_error.h"
#include "pair_hertzmorph.h"

namespace hertzmorph::lmp {

ComputeHertzmorphBody::ComputeHertzmorphBody(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) : Compute(lmp, narg, arg) {
  if (narg != 3) error->all(FLERR, std::string("compute hertzmorph/body takes no arguments"));
  peratom_flag = 1;
  size_peratom_cols = 7;
  scalar_flag = 1;
  extscalar = 1;
  ensure_body_arrays(lmp);
}

ComputeHertzmorphBody::~ComputeHertzmorphBody() { memory->destroy(values_); }

void ComputeHertzmorphBody::init() {
  if (!atom->radius_flag) error->all(FLERR, std::string("compute hertzmorph/body needs atom_style sphere"));
  arrays_ = body_arrays(lmp, "compute hertzmorph/body");
}

void ComputeHertzmorphBody::compute_peratom() {
  arrays_ = body_arrays(lmp, "compute hertzmorph/body");  // they move when LAMMPS grows its arrays
  invoked_peratom = update->ntimestep;
  if (atom->nmax > nmax_) {
    memory->destroy(values_);
    nmax_ = atom->nmax;
    memory->create(values_, nmax_, 7, "hertzmorph/body:values");
    array_atom = values_;
  }
  for (int i = 0; i < atom->nlocal; ++i) {
    for (int k = 0; k < 7; ++k) values_[i][k] = 0.0;
    if (!(atom->mask[i] & groupbit)) continue;
    for (int k = 0; k < 4; ++k) values_[i][k] = arrays_.quat[i][k];
    const ShapeParameters shape{arrays_.shape[i][0], arrays_.shape[i][1], 2.0 * atom->radius[i]};
    try {
      const SemiAxes axes = semi_axes_eq5(shape);
      values_[i][4] = axes.a;
      values_[i][5] = axes.b;
      values_[i][6] = axes.c;
    } catch (const InputError& e) {
      error->one(FLERR, "compute hertzmorph/body: atom " + std::to_string(atom->tag[i]) + ": " + e.what());
    }
  }
}

double ComputeHertzmorphBody::compute_scalar() {
  arrays_ = body_arrays(lmp, "compute hertzmorph/body");
  invoked_scalar = update->ntimestep;
  double local = 0.0;
  for (int i = 0; i < atom->nlocal; ++i)
    if (atom->mask[i] & groupbit)
      for (int d = 0; d < 3; ++d) local += 0.5 * atom->omega[i][d] * arrays_.angmom[i][d];
  MPI_Allreduce(&local, &scalar, 1, MPI_DOUBLE, MPI_SUM, world);
  return scalar;
}

double ComputeHertzmorphBody::memory_usage() { return 7.0 * nmax_ * sizeof(double); }

ComputeHertzmorphEnergy::ComputeHertzmorphEnergy(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) : Compute(lmp, narg, arg) {
  if (narg != 3) error->all(FLERR, std::string("compute hertzmorph/energy takes no arguments"));
  if (igroup != 0)
    error->all(FLERR, "compute hertzmorph/energy: group '" + std::string(arg[1]) +
                          "': valid group is all (the energies are of every contact)");
  vector = values_;
  vector_flag = 1;
  size_vector = 3;
  extvector = 1;
}

void ComputeHertzmorphEnergy::init() {
  if (dynamic_cast<PairHertzmorph*>(force->pair_match("hertzmorph", 1)) == nullptr)
    error->all(FLERR, std::string("compute hertzmorph/energy needs pair_style hertzmorph"));
}

void ComputeHertzmorphEnergy::compute_vector() {
  invoked_vector = update->ntimestep;
  const auto* pair = dynamic_cast<PairHertzmorph*>(force->pair_match("hertzmorph", 1));
  double local[3] = {pair->strain_energy_now(), pair->slip_dissipated(), pair->dashpot_dissipated()};
  double walls_strain = 0.0;  // each wall's strain energy is its own total over all ranks
  for (int k = 0; k < modify->nfix; ++k)
    if (const auto* wall = dynamic_cast<const FixHertzmorphWall*>(modify->fix[k])) {
      walls_strain += wall->strain_energy();
      local[1] += wall->slip_dissipated();
      local[2] += wall->dashpot_dissipated();
    }
  MPI_Allreduce(local, values_, 3, MPI_DOUBLE, MPI_SUM, world);
  values_[0] += walls_strain;
}

ComputeHertzmorphContacts::ComputeHertzmorphContacts(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg)
    : Compute(lmp, narg, arg) {
  if (narg != 3) error->all(FLERR, std::string("compute hertzmorph/contacts takes no arguments"));
  local_flag = 1;
  size_local_cols = 17;
  size_local_rows = 0;
  scalar_flag = 1;
  extscalar = 1;
}

ComputeHertzmorphContacts::~ComputeHertzmorphContacts() { memory->destroy(values_); }

void ComputeHertzmorphContacts::init() {
  if (dynamic_cast<PairHertzmorph*>(force->pair_match("hertzmorph", 1)) == nullptr)
    error->all(FLERR, std::string("compute hertzmorph/contacts needs pair_style hertzmorph"));
}

void ComputeHertzmorphContacts::compute_local() {
  invoked_local = update->ntimestep;
  const auto* pair = dynamic_cast<PairHertzmorph*>(force->pair_match("hertzmorph", 1));
  const std::vector<ContactReport>& reports = pair->reports();
  // The contacts this rank reports (end 1 owned here): each contact once over all ranks.
  int n = 0;
  for (const ContactReport& c : reports) n += c.owned ? 1 : 0;
  if (n > rows_ || values_ == nullptr) {
    memory->destroy(values_);
    rows_ = std::max(n, 1);
    memory->create(values_, rows_, 17, "hertzmorph/contacts:values");
  }
  int r = 0;
  for (const ContactReport& c : reports) {
    if (!c.owned) continue;
    double* row = values_[r++];
    row[0] = c.tag1;
    row[1] = c.tag2;
    for (int d = 0; d < 3; ++d) {
      row[2 + d] = c.point[d];
      row[5 + d] = c.normal[d];
      row[8 + d] = c.force[d];
    }
    c.write_forces(row + 11);
  }
  size_local_rows = n;
  array_local = values_;
}

double ComputeHertzmorphContacts::compute_scalar() {
  invoked_scalar = update->ntimestep;
  const auto* pair = dynamic_cast<PairHertzmorph*>(force->pair_match("hertzmorph", 1));
  const double local = static_cast<double>(pair->active_contacts());
  MPI_Allreduce(&local, &scalar, 1, MPI_DOUBLE, MPI_SUM, world);
  return scalar;
}

double ComputeHertzmorphContacts::memory_usage() { return 17.0 * rows_ * sizeof(double); }

}  // namespace hertzmorph::lmp
