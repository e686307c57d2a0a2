#include "fix_hertzmorph_nve.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/integrator.h"
#include "hertzmorph/ellipsoid.h"
#include "hertzmorph/input_error.h"

namespace hertzmorph::lmp {
namespace {

// A sphere's principal moments (the harness's free_rotation tells a sphere the same way).
bool is_isotropic(const Eigen::Vector3d& inertia) { return inertia.x() == inertia.y() && inertia.y() == inertia.z(); }

// Angular velocity in world axes from the world angular momentum (harness Bodies::angular_velocity).
Eigen::Vector3d angular_velocity(const Eigen::Quaterniond& q, const Eigen::Vector3d& l, const Eigen::Vector3d& inertia) {
  if (is_isotropic(inertia)) return l / inertia.x();
  const Eigen::Vector3d body = q.conjugate() * l;
  return q * body.cwiseQuotient(inertia);
}

}  // namespace

FixHertzmorphNVE::FixHertzmorphNVE(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) : Fix(lmp, narg, arg) {
  if (narg != 3) error->all(FLERR, std::string("fix hertzmorph/nve takes no arguments: fix ID group hertzmorph/nve"));
  time_integrate = 1;
}

void FixHertzmorphNVE::post_constructor() { ensure_body_arrays(lmp); }

int FixHertzmorphNVE::setmask() { return LAMMPS_NS::FixConst::INITIAL_INTEGRATE | LAMMPS_NS::FixConst::FINAL_INTEGRATE; }

void FixHertzmorphNVE::init() {
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, std::string("fix hertzmorph/nve needs atom_style sphere (diameter = D_e, mass, omega, torque)"));
  arrays_ = body_arrays(lmp, "fix hertzmorph/nve");
}

const Eigen::Vector3d& FixHertzmorphNVE::inertia_of(int i) {
  if (static_cast<int>(inertia_.size()) < atom->nmax) inertia_.resize(atom->nmax);
  InertiaMemo& m = inertia_[i];
  const double omega = arrays_.shape[i][0], sphericity = arrays_.shape[i][1], diameter = 2.0 * atom->radius[i];
  const double mass = atom->rmass[i];
  if (m.aspect_ratio == omega && m.sphericity_index == sphericity && m.equivalent_diameter == diameter && m.mass == mass)
    return m.inertia;
  try {
    m.inertia = principal_inertia(semi_axes_eq5({omega, sphericity, diameter}), mass);
  } catch (const InputError& e) {
    error->one(FLERR, "fix hertzmorph/nve: atom " + std::to_string(atom->tag[i]) + ": " + e.what());
  }
  m.aspect_ratio = omega;
  m.sphericity_index = sphericity;
  m.equivalent_diameter = diameter;
  m.mass = mass;
  return m.inertia;
}

void FixHertzmorphNVE::update_omega(int i) {
  const Eigen::Vector3d& inertia = inertia_of(i);
  const double* l = arrays_.angmom[i];
  // A sphere's omega needs no orientation (isotropic inertia: omega = L / I).
  const Eigen::Vector3d w = is_isotropic(inertia) ? Eigen::Vector3d(Eigen::Vector3d(l[0], l[1], l[2]) / inertia.x())
                                                  : angular_velocity(quaternion(arrays_.quat[i]),
                                                                     Eigen::Vector3d(l[0], l[1], l[2]), inertia);
  for (int d = 0; d < 3; ++d) atom->omega[i][d] = w[d];
}

void FixHertzmorphNVE::setup(int) {
  arrays_ = body_arrays(lmp, "fix hertzmorph/nve");
  // Checked here too: under another pair style nothing else looks at the orientations, and a zero
  // quaternion (never set) would turn no body and give omega = 0 whatever its angular momentum.
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(atom->mask[i] & groupbit)) continue;
    normalise_orientation(lmp, arrays_.quat[i], i, "fix hertzmorph/nve");
    const double* l = arrays_.angmom[i];
    const std::string tag = std::to_string(atom->tag[i]);
    auto text = [](const double* v) {
      return "(" + format_number(v[0]) + ", " + format_number(v[1]) + ", " + format_number(v[2]) + ")";
    };
    if (!(std::isfinite(l[0]) && std::isfinite(l[1]) && std::isfinite(l[2])))
      error->one(FLERR, "fix hertzmorph/nve: atom " + tag + ": d2_hm_angmom = " + text(l) +
                            " kg m^2/s is not finite; valid is any finite angular momentum (world axes)");
    // omega is what this fix derives from the angular momentum (omega = I^-1 L, world axes), the
    // state it integrates. An omega that is not that one was set outside it (`set ... omega`) and
    // would be overwritten here: refused, with the angular momentum that gives it.
    const double before[3] = {atom->omega[i][0], atom->omega[i][1], atom->omega[i][2]};
    update_omega(i);
    const Eigen::Vector3d set(before[0], before[1], before[2]), derived(atom->omega[i][0], atom->omega[i][1], atom->omega[i][2]);
    if (set.squaredNorm() > 0.0 && (set - derived).norm() > 1e-9 * std::max(set.norm(), derived.norm())) {
      const Eigen::Quaterniond q = quaternion(arrays_.quat[i]);
      const Eigen::Matrix3d r = q.toRotationMatrix();
      const Eigen::Vector3d wanted = r * inertia_of(i).cwiseProduct(r.transpose() * set);
      const double l_wanted[3] = {wanted.x(), wanted.y(), wanted.z()};
      error->one(FLERR, "fix hertzmorph/nve: atom " + tag + ": omega = " + text(before) +
                            " rad/s was set outside the integrator (`set ... omega`?), but fix hertzmorph/nve integrates "
                            "the angular momentum d2_hm_angmom and derives omega from it (it would be " + text(atom->omega[i]) +
                            "); set d2_hm_angmom[1..3] to " + text(l_wanted) + " kg m^2/s for this omega instead");
    }
  }
}

namespace {
// One half kick of body i: v += F/m dt/2, L += T dt/2 (world axes).
void half_kick(LAMMPS_NS::Atom* atom, double* angular_momentum, int i, double half) {
  const double inverse_mass = 1.0 / atom->rmass[i];
  for (int d = 0; d < 3; ++d) {
    atom->v[i][d] = atom->v[i][d] + atom->f[i][d] * (inverse_mass * half);
    angular_momentum[d] += atom->torque[i][d] * half;
  }
}
}  // namespace

// kick(dt/2) and drift(dt), as harness/engine/integrator.cpp.
void FixHertzmorphNVE::initial_integrate(int) {
  arrays_ = body_arrays(lmp, "fix hertzmorph/nve");  // they move when LAMMPS grows its arrays
  const double half = 0.5 * update->dt, step = update->dt;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(atom->mask[i] & groupbit)) continue;
    double* l = arrays_.angmom[i];
    half_kick(atom, l, i, half);
    for (int d = 0; d < 3; ++d) atom->x[i][d] += atom->v[i][d] * step;
    const Eigen::Vector3d& inertia = inertia_of(i);
    if (is_isotropic(inertia)) {
      // A sphere: its orientation is not turned (nothing reads it: its law, its contact points and
      // its walls need none, as in stock LAMMPS's atom_style sphere), so d2_hm_quat keeps its value
      // while the angular momentum and omega = L / I are integrated.
      for (int d = 0; d < 3; ++d) atom->omega[i][d] = l[d] / inertia.x();
      continue;
    }
    const Eigen::Quaterniond q = engine::free_rotation(quaternion(arrays_.quat[i]), Eigen::Vector3d(l[0], l[1], l[2]),
                                                       inertia, step);
    store(arrays_.quat[i], q);
    const Eigen::Vector3d w = angular_velocity(q, Eigen::Vector3d(l[0], l[1], l[2]), inertia);
    for (int d = 0; d < 3; ++d) atom->omega[i][d] = w[d];
  }
}

// kick(dt/2).
void FixHertzmorphNVE::final_integrate() {
  arrays_ = body_arrays(lmp, "fix hertzmorph/nve");
  const double half = 0.5 * update->dt;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(atom->mask[i] & groupbit)) continue;
    half_kick(atom, arrays_.angmom[i], i, half);
    update_omega(i);
  }
}

}  // namespace hertzmorph::lmp
