#include "pair_hertzmorph.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

#include "engine/contact_kernel.h"
#include "fix_hertzmorph_history.h"
#include "geometry/ellipsoid_contact.h"
#include "hertzmorph/input_error.h"
#include "hertzmorph/material.h"

namespace hertzmorph::lmp {
namespace {

// x (3), image shift (3), v (3), omega (3), quaternion (4), shape Omega, S, D_e (3), mass: all a ghost
// needs, from its owner (fix property/atom's border exchange of d2_ arrays is not relied on).
constexpr int kForwardSize = 20;

std::string number(double value) { return format_number(value); }

}  // namespace

PairHertzmorph::PairHertzmorph(LAMMPS_NS::LAMMPS* lmp) : Pair(lmp) {
  single_enable = 1;
  single_extra = 9;
  svector = new double[single_extra];
  restartinfo = 0;
  no_virial_fdotr_compute = 1;
  comm_forward = kForwardSize;
  models_ = std::make_unique<ModelCache>(convention_, dashpot_mode_, pfc_combination_);
  ensure_body_arrays(lmp);
}

PairHertzmorph::~PairHertzmorph() {
  delete[] svector;
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
  }
}

void PairHertzmorph::allocate() {
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) setflag[i][j] = 0;
  materials_.assign(n + 1, Material{});
  material_set_.assign(n + 1, false);
  type_shapes_.assign(n + 1, TypeShape{});
}

void PairHertzmorph::settings(int narg, char** arg) {
  auto value = [&](int& k, const std::string& name) -> std::string {
    if (k + 1 >= narg) error->all(FLERR, "pair_style hertzmorph: " + name + " needs a value");
    return arg[++k];
  };
  for (int k = 0; k < narg; ++k) {
    const std::string key = arg[k];
    if (key == "convention") {
      const std::string v = value(k, key);
      const auto parsed = parse_convention(v);
      if (!parsed)
        error->all(FLERR, "pair_style hertzmorph: convention = '" + v + "' is unknown; valid values are " +
                              kConventionChoices);
      convention_ = *parsed;
    } else if (key == "dashpot_mode") {
      const std::string v = value(k, key);
      const int mode = LAMMPS_NS::utils::inumeric(FLERR, v.c_str(), false, lmp);
      if (mode < 0 || mode > 3)
        error->all(FLERR, "pair_style hertzmorph: dashpot_mode = " + v + " is out of range; valid range is [0, 3]");
      dashpot_mode_ = mode;
    } else if (key == "shear_combination") {
      const std::string v = value(k, key);
      if (v != "mean" && v != "pfc")
        error->all(FLERR, "pair_style hertzmorph: shear_combination = '" + v + "' is unknown; valid values are mean, pfc");
      pfc_combination_ = v == "pfc";
    } else if (key == "margin") {
      const std::string v = value(k, key);
      margin_ = LAMMPS_NS::utils::numeric(FLERR, v.c_str(), false, lmp);
      if (!(margin_ > 0.0 && margin_ <= 0.5))
        error->all(FLERR, "pair_style hertzmorph: margin = " + v + " is out of range; valid range is (0, 0.5] "
                              "(times the smaller shortest semi-axis)");
    } else if (key == "overlap_limit") {
      const std::string v = value(k, key);
      overlap_limit_ = LAMMPS_NS::utils::numeric(FLERR, v.c_str(), false, lmp);
      if (!(overlap_limit_ > 0.0 && overlap_limit_ <= 1.0))
        error->all(FLERR, "pair_style hertzmorph: overlap_limit = " + v + " is out of range; valid range is (0, 1] "
                              "(times the smaller shortest semi-axis)");
    } else {
      error->all(FLERR, "pair_style hertzmorph: unknown keyword '" + key +
                            "'; valid keywords are convention, dashpot_mode, shear_combination, margin, overlap_limit");
    }
  }
  models_ = std::make_unique<ModelCache>(convention_, dashpot_mode_, pfc_combination_);
}

void PairHertzmorph::coeff(int narg, char** arg) {
  if (!allocated) allocate();
  if (narg < 2) error->all(FLERR, std::string("pair_coeff for hertzmorph: pair_coeff T T young_modulus E poisson_ratio NU ..."));
  int ilo = 0, ihi = 0, jlo = 0, jhi = 0;
  LAMMPS_NS::utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  LAMMPS_NS::utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  Material m;
  TypeShape shape;
  bool young = false, poisson = false;
  auto check = [&](const char* name, double v, const Range& range) {
    try {
      require(name, v, range);
    } catch (const InputError& e) {
      error->all(FLERR, std::string("pair_coeff hertzmorph: ") + e.what());
    }
    return v;
  };
  for (int k = 2; k < narg; ++k) {
    const std::string key = arg[k];
    if (key == "shape") {
      k = parse_shape(narg, arg, k, shape);
      continue;
    }
    if (k + 1 >= narg) error->all(FLERR, "pair_coeff hertzmorph: " + key + " needs a value");
    const double v = LAMMPS_NS::utils::numeric(FLERR, arg[++k], false, lmp);
    if (key == "young_modulus") {
      m.young_modulus = check("young_modulus", v, young_modulus_range());
      young = true;
    } else if (key == "poisson_ratio") {
      m.poisson_ratio = check("poisson_ratio", v, poisson_ratio_range());
      poisson = true;
    } else if (key == "friction") {
      m.friction = check("friction", v, friction_range());
    } else if (key == "normal_damping") {
      m.normal_damping_ratio = check("normal_damping", v, damping_ratio_range());
    } else if (key == "shear_damping") {
      m.shear_damping_ratio = check("shear_damping", v, damping_ratio_range());
    } else {
      error->all(FLERR, "pair_coeff hertzmorph: unknown keyword '" + key +
                            "'; valid keywords are young_modulus, poisson_ratio, friction, normal_damping, shear_damping, shape");
    }
  }
  if (!young || !poisson)
    error->all(FLERR, std::string("pair_coeff hertzmorph: young_modulus and poisson_ratio must be given"));
  int count = 0;
  for (int t = std::max(ilo, jlo); t <= std::min(ihi, jhi); ++t) {
    materials_[t] = m;
    material_set_[t] = true;
    type_shapes_[t] = shape;
    ++count;
  }
  if (count == 0)
    error->all(FLERR, "pair_coeff hertzmorph: the material belongs to a type (pair_coeff T T ...); '" +
                          std::string(arg[0]) + " " + arg[1] +
                          "' names no type twice; pairs of two types mix as the harness does (E, nu of each end, the "
                          "smaller friction, the mean damping)");
  for (int i = 1; i <= atom->ntypes; ++i)
    for (int j = i; j <= atom->ntypes; ++j) setflag[i][j] = material_set_[i] && material_set_[j] ? 1 : 0;
}

SemiAxes PairHertzmorph::semi_axes(int i, ShapeParameters& shape) {
  shape = {arrays_.shape[i][0], arrays_.shape[i][1], 2.0 * atom->radius[i]};
  return checked_axes(i, shape);
}

SemiAxes PairHertzmorph::checked_axes(int i, const ShapeParameters& shape) {
  try {
    return semi_axes_eq5(shape);
  } catch (const InputError& e) {
    error->one(FLERR, "hertzmorph: atom " + std::to_string(atom->tag[i]) + ": " + e.what() +
                          " (aspect_ratio is d2_hm_shape[1], sphericity d2_hm_shape[2], equivalent_diameter the "
                          "atom's diameter; an atom made without them, by fix pour, fix deposit, create_atoms or "
                          "read_data, gets its type's default body: pair_coeff T T ... shape OMEGA S D_E)");
  }
}

void PairHertzmorph::init_style() {
  const std::string who = "pair_style hertzmorph";
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, who + " needs atom_style sphere (diameter = D_e, mass, omega, torque)");
  if (force->newton_pair != 0)
    error->all(FLERR, who + " needs `newton off` (newton_pair is on); valid setting is off: then each rank "
                            "computes a pair that straddles two ranks from identical inputs");
  if (domain->triclinic) error->all(FLERR, who + " needs an orthogonal box (the box is triclinic)");
  arrays_ = body_arrays(lmp, who);
  models_->clear();
  type_pairs_.assign(static_cast<std::size_t>(atom->ntypes + 1) * static_cast<std::size_t>(atom->ntypes + 1), TypePair{});
  const int existing = modify->find_fix("HERTZMORPH_HISTORY");
  if (existing >= 0) {
    history_ = dynamic_cast<FixHertzmorphHistory*>(modify->fix[existing]);
    if (history_ == nullptr) error->all(FLERR, who + ": fix ID HERTZMORPH_HISTORY is taken by another fix style");
  } else {
    history_ = dynamic_cast<FixHertzmorphHistory*>(modify->add_fix("HERTZMORPH_HISTORY all hertzmorph/history"));
  }
  neighbor->request(this, instance_me);
  // The kernel in the log, as every output of the harness names it.
  if (comm->me == 0)
    LAMMPS_NS::utils::logmesg(
        lmp, models_->fast_law() != nullptr
                 ? "pair_style hertzmorph: kernel fast, version " + std::to_string(engine::kFastKernelVersion) +
                       " (the harness's; convention " + convention_name(convention_) + ")\n"
                 : std::string("pair_style hertzmorph: convention elliptic: the model's own law per contact, in a frame "
                               "of the contact plane (the fast law does not run it)\n"));
  // Each contact's report costs a store per contact and step: kept only for a compute that reads them.
  // The law's energy tracking, the same way, only for a compute hertzmorph/energy.
  record_reports_ = false;
  track_energy_ = false;
  for (int c = 0; c < modify->ncompute; ++c) {
    const std::string style = modify->compute[c]->style;
    if (style == "hertzmorph/contacts" || style == "pair/local") record_reports_ = true;
    if (style == "hertzmorph/energy") track_energy_ = true;
  }

  // Normalise the orientations; the cut-off from the longest semi-axis of all bodies.
  double longest = 0.0;
  int ellipsoid = 0;
  for (int i = 0; i < atom->nlocal; ++i) {
    give_default_shape(i, false);  // an atom made without its shape (create_atoms, read_data)
    ShapeParameters shape;
    const SemiAxes axes = semi_axes(i, shape);
    longest = std::max(longest, axes.longest());
    if (!axes.is_sphere()) ellipsoid = 1;
    normalise_orientation(lmp, arrays_.quat[i], i, "pair_style hertzmorph");
    if (!(atom->rmass[i] > 0.0))
      error->one(FLERR, "hertzmorph: atom " + std::to_string(atom->tag[i]) + ": mass = " + number(atom->rmass[i]) +
                            " kg; valid range is (0, inf) kg (set the diameter, then the density)");
  }
  note_atoms_seen();
  // The types' default bodies too: fix pour and deposit insert them during the run.
  for (std::size_t t = 1; t < type_shapes_.size(); ++t)
    if (type_shapes_[t].set) {
      const SemiAxes axes = semi_axes_eq5(type_shapes_[t].shape);
      longest = std::max(longest, axes.longest());
      if (!axes.is_sphere()) ellipsoid = 1;
    }
  double global = 0.0;
  MPI_Allreduce(&longest, &global, 1, MPI_DOUBLE, MPI_MAX, world);
  if (!(global > 0.0))
    error->all(FLERR, who + ": no atoms with a shape: create the atoms before the run, or give their type a default "
                            "body (pair_coeff T T ... shape OMEGA S D_E) for fix pour or deposit to insert");
  cutoff_ = (2.0 + margin_) * global;
  int ellipsoids = 0;
  MPI_Allreduce(&ellipsoid, &ellipsoids, 1, MPI_INT, MPI_MAX, world);
  check_stock_styles(ellipsoids != 0);
}

void PairHertzmorph::note_atoms_seen() {
  LAMMPS_NS::tagint local = 0;
  for (int i = 0; i < atom->nlocal; ++i) local = std::max(local, atom->tag[i]);
  MPI_Allreduce(&local, &max_tag_seen_, 1, MPI_LMP_TAGINT, MPI_MAX, world);
}

double PairHertzmorph::init_one(int i, int j) {
  if (!material_set_[i] || !material_set_[j])
    error->all(FLERR, "pair_coeff hertzmorph: type " + std::to_string(material_set_[i] ? j : i) +
                          " has no material; give pair_coeff T T young_modulus E poisson_ratio NU ...");
  return cutoff_;
}

void PairHertzmorph::refresh_bodies() {
  // The custom arrays move when LAMMPS grows its per-atom storage: look them up every time.
  arrays_ = body_arrays(lmp, "pair_style hertzmorph");
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  if (static_cast<int>(bodies_.size()) < atom->nmax) bodies_.resize(atom->nmax);
  double** x = atom->x;
  double** v = atom->v;
  double** omega = atom->omega;
  // Atoms inserted since the last look (fix pour, deposit) have tags past the largest seen then
  // (LAMMPS extends tags upward). The largest tag is agreed by all ranks every step (one integer
  // reduction), so an atom is new on whichever rank owns it, and never again after it migrates.
  LAMMPS_NS::tagint local_max = 0, global_max = 0;
  for (int i = 0; i < nlocal; ++i) local_max = std::max(local_max, atom->tag[i]);
  MPI_Allreduce(&local_max, &global_max, 1, MPI_LMP_TAGINT, MPI_MAX, world);
  if (global_max > max_tag_seen_) {
    for (int i = 0; i < nlocal; ++i)
      if (atom->tag[i] > max_tag_seen_) give_default_shape(i, true);
    max_tag_seen_ = global_max;
  }
  for (int i = 0; i < nlocal; ++i) {
    // A state that is not finite is an instability (or an input that set it): named here, before the
    // narrow phase meets it ("did not converge") or LAMMPS's "Non-numeric atom coords".
    const double* q = arrays_.quat[i];
    using Field = std::tuple<const char*, const double*, int>;
    for (const auto& [what, v, n] : {Field{"position x", x[i], 3}, Field{"velocity v", v[i], 3},
                                      Field{"angular velocity omega", omega[i], 3}, Field{"orientation d2_hm_quat", q, 4}})
      if (!(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) && (n < 4 || std::isfinite(v[3]))))
        error->one(FLERR, "hertzmorph: step " + std::to_string(update->ntimestep) + ": atom " +
                              std::to_string(atom->tag[i]) + ": its " + what + " = (" + number(v[0]) + ", " + number(v[1]) +
                              ", " + number(v[2]) + (n == 4 ? ", " + number(v[3]) : std::string()) +
                              ") is not finite: the run went unstable before this step (a timestep above the critical "
                              "one, or a force, velocity or angular momentum set out of range), or the input set it so");
    Body& b = bodies_[i];
    b.x = Eigen::Vector3d(x[i][0], x[i][1], x[i][2]);
    b.v = Eigen::Vector3d(v[i][0], v[i][1], v[i][2]);
    b.omega = Eigen::Vector3d(omega[i][0], omega[i][1], omega[i][2]);
    b.shift.setZero();
    b.q = quaternion(arrays_.quat[i]);
    b.shape = {arrays_.shape[i][0], arrays_.shape[i][1], 2.0 * atom->radius[i]};
    b.mass = atom->rmass[i];
  }
  comm->forward_comm_pair(this);
  const double largest = 0.5 * cutoff_ / (1.0 + 0.5 * margin_);
  for (int i = 0; i < nall; ++i) {
    Body& b = bodies_[i];
    const ShapeParameters& s = b.shape;
    if (s.aspect_ratio != b.axes_shape.aspect_ratio || s.sphericity_index != b.axes_shape.sphericity_index ||
        s.equivalent_diameter != b.axes_shape.equivalent_diameter) {
      b.axes = checked_axes(i, s);
      b.axes_shape = s;
    }
    b.rotation = b.axes.is_sphere() ? Eigen::Matrix3d::Identity() : b.q.toRotationMatrix();
    b.bounding = b.axes.longest();
    b.shortest = b.axes.shortest();
    if (i < nlocal && b.bounding > largest * (1.0 + 1e-12))
      error->one(FLERR, "hertzmorph: atom " + std::to_string(atom->tag[i]) + " has a longest semi-axis of " +
                            number(b.bounding) + " m, beyond the " + number(largest) +
                            " m the neighbour cut-off was made for at the start of the run; valid range is (0, " +
                            number(largest) + "] m (start a new run after changing shapes)");
  }
  refreshed_step_ = update->ntimestep;
  refreshed_nlocal_ = nlocal;
}

int PairHertzmorph::pack_forward_comm(int n, int* list, double* buf, int pbc_flag, int* pbc) {
  int m = 0;
  for (int k = 0; k < n; ++k) {
    const Body& b = bodies_[list[k]];
    for (int d = 0; d < 3; ++d) buf[m++] = b.x[d];
    for (int d = 0; d < 3; ++d) buf[m++] = b.shift[d] + (pbc_flag ? pbc[d] : 0);
    for (int d = 0; d < 3; ++d) buf[m++] = b.v[d];
    for (int d = 0; d < 3; ++d) buf[m++] = b.omega[d];
    buf[m++] = b.q.w();
    buf[m++] = b.q.x();
    buf[m++] = b.q.y();
    buf[m++] = b.q.z();
    buf[m++] = b.shape.aspect_ratio;
    buf[m++] = b.shape.sphericity_index;
    buf[m++] = b.shape.equivalent_diameter;
    buf[m++] = b.mass;
  }
  return m;
}

void PairHertzmorph::unpack_forward_comm(int n, int first, double* buf) {
  if (static_cast<int>(bodies_.size()) < first + n) bodies_.resize(first + n);
  int m = 0;
  for (int i = first; i < first + n; ++i) {
    Body& b = bodies_[i];
    for (int d = 0; d < 3; ++d) b.x[d] = buf[m++];
    for (int d = 0; d < 3; ++d) b.shift[d] = buf[m++];
    for (int d = 0; d < 3; ++d) b.v[d] = buf[m++];
    for (int d = 0; d < 3; ++d) b.omega[d] = buf[m++];
    b.q = Eigen::Quaterniond(buf[m], buf[m + 1], buf[m + 2], buf[m + 3]);
    m += 4;
    b.shape = {buf[m], buf[m + 1], buf[m + 2]};
    b.mass = buf[m + 3];
    m += 4;
  }
}

void PairHertzmorph::compute(int eflag, int vflag) {
  ev_init(eflag, vflag);
  refresh_bodies();
  ++pass_;
  reports_.clear();
  active_contacts_ = 0;
  strain_now_ = 0.0;
  const int nlocal = atom->nlocal;
  const LAMMPS_NS::tagint* tag = atom->tag;
  const int* type = atom->type;
  double** f = atom->f;
  double** torque = atom->torque;
  const double dt = update->dt;
  const bool setup = update->setupflag != 0;
  const Eigen::Vector3d prd(domain->xprd, domain->yprd, domain->zprd);
  const bool vremap = domain->deform_vremap != 0;
  const Eigen::Vector3d h_rate(domain->h_rate[0], domain->h_rate[1], domain->h_rate[2]);
  // The cell's affine motion, as the harness's periodic cell (docs/engine.md): when a fix changes the
  // box and maps the positions with it (fix deform ... remap x, fix press/berendsen or nh with
  // dilate all), the velocities are fluctuations about the field rate o x, so a contact's relative
  // velocity adds rate o (x_b - x_a), rate_k the box's strain rate over the last step along each
  // periodic axis. With fix deform ... remap v the velocities carry the deformation instead (below).
  // A setup pass records the lengths (it advances no history).
  Eigen::Vector3d affine_rate = Eigen::Vector3d::Zero();
  if (!setup && !vremap && domain->box_change_size && dt > 0.0)
    for (int k = 0; k < 3; ++k)
      if (domain->periodicity[k] && last_box_lengths_[k] > 0.0)
        affine_rate[k] = (prd[k] - last_box_lengths_[k]) / (last_box_lengths_[k] * dt);
  last_box_lengths_ = prd;
  const bool affine = affine_rate.squaredNorm() > 0.0;

  const int inum = list->inum;
  const int* ilist = list->ilist;
  for (int ii = 0; ii < inum; ++ii) {
    const int i = ilist[ii];
    const int* jlist = list->firstneigh[i];
    const int jnum = list->numneigh[i];
    for (int jj = 0; jj < jnum; ++jj) {
      const int j = jlist[jj] & NEIGHMASK;
      // Canonical order: end 1 is the lower tag, whichever rank and whichever copy computes the pair.
      const int lo = tag[i] < tag[j] ? i : j, hi = lo == i ? j : i;
      const Body& A = bodies_[lo];
      const Body& B = bodies_[hi];
      const Eigen::Vector3d image = B.shift - A.shift;
      const bool periodic = image.squaredNorm() > 0.0;
      // Positions of the two copies used: the owners' own values, the image shift applied to end 2
      // in one canonical expression (so both ranks of a straddling pair compute the same bits).
      const Eigen::Vector3d xa = A.x;
      const Eigen::Vector3d xb = periodic ? Eigen::Vector3d(A.x + ((B.x - A.x) + image.cwiseProduct(prd))) : B.x;
      const double margin = margin_ * std::min(A.shortest, B.shortest);
      const double reach = A.bounding + B.bounding + margin;
      const Eigen::Vector3d r = xb - xa;
      if (r.squaredNorm() > reach * reach) continue;
      const bool spheres = A.axes.is_sphere() && B.axes.is_sphere();
      if (!spheres) {
        const double distance = r.norm();
        const Eigen::Vector3d d = r / distance;
        if (distance > half_width(A.axes, A.rotation.transpose() * d) + half_width(B.axes, B.rotation.transpose() * d) +
                           margin)
          continue;
      }
      ContactEntry* entry_lo = lo < nlocal ? history_->find(lo, tag[hi]) : nullptr;
      ContactEntry* entry_hi = hi < nlocal ? history_->find(hi, tag[lo]) : nullptr;
      ContactEntry* stored = entry_lo ? entry_lo : entry_hi;
      double gap = 0.0, lambda = 0.5;
      Eigen::Vector3d normal, point, sa, sb;
      if (spheres) {
        const SphereGeometry g = sphere_contact(xa, A.axes.a, xb, B.axes.a);
        if (!g.ok) error->one(FLERR, "hertzmorph: atoms " + std::to_string(tag[lo]) + " and " + std::to_string(tag[hi]) + " have the same centre");
        gap = g.gap;
        normal = g.normal;
        point = g.contact_point;
        sa = A.axes.a * normal;  // a sphere's points in world axes (its rotation is the identity)
        sb = -B.axes.a * normal;
      } else {
        const geometry::EllipsoidContact g = geometry::ellipsoid_contact(
            {xa, A.rotation, A.axes}, {xb, B.rotation, B.axes}, stored ? stored->lambda : 0.5);
        if (g.status == geometry::ContactStatus::not_converged)
          error->one(FLERR, "hertzmorph: step " + std::to_string(update->ntimestep) +
                                ": the narrow phase did not converge for atoms " + std::to_string(tag[lo]) + " and " +
                                std::to_string(tag[hi]));
        if (g.status != geometry::ContactStatus::ok) continue;
        gap = g.gap;
        lambda = g.lambda;
        normal = g.normal;
        point = g.contact_point;
        sa = A.axes.is_sphere() ? Eigen::Vector3d(A.axes.a * normal) : g.surface_point_a_body;
        sb = B.axes.is_sphere() ? Eigen::Vector3d(-B.axes.a * normal) : g.surface_point_b_body;
      }
      if (gap >= margin) continue;
      const bool fresh = stored == nullptr;
      ContactEntry entry = fresh ? ContactEntry{} : *stored;
      entry.lambda = lambda;
      EndState e1, e2;
      e1.axes = &A.axes;
      e1.shape = &A.shape;
      e1.rotation = &A.rotation;
      e1.point_body = sa;
      e1.arm = point - xa;
      e1.velocity = A.v;
      e1.omega = A.omega;
      e1.mass = A.mass;
      e2.axes = &B.axes;
      e2.shape = &B.shape;
      e2.rotation = &B.rotation;
      e2.point_body = sb;
      e2.arm = point - xb;
      e2.velocity = B.v;
      // fix deform remap v: a periodic image moves with the box (LAMMPS's ghost velocities do the same).
      if (vremap && periodic) e2.velocity = B.v + image.cwiseProduct(h_rate);
      if (affine) e2.velocity = B.v + affine_rate.cwiseProduct(r);
      e2.omega = B.omega;
      e2.mass = B.mass;
      ContactOutput out;
      try {
        const ModelCache::Configured& model = configured(type[lo], type[hi], A.shape, B.shape);
        out = update_contact(entry, fresh, gap, normal, e1, e2, *models_, model, dt, setup, track_energy_);
      } catch (const std::exception& e) {
        error->one(FLERR, "hertzmorph: step " + std::to_string(update->ntimestep) + ", atoms " +
                              std::to_string(tag[lo]) + " and " + std::to_string(tag[hi]) + ": " + e.what());
      }
      const double shortest = std::min(A.axes.shortest(), B.axes.shortest());
      if (out.active && -gap > overlap_limit_ * shortest)
        error->one(FLERR, "hertzmorph: step " + std::to_string(update->ntimestep) + ": atoms " +
                              std::to_string(tag[lo]) + " and " + std::to_string(tag[hi]) + ": overlap " +
                              number(-gap) + " m exceeds " + number(overlap_limit_) + " x the shortest semi-axis (" +
                              number(overlap_limit_ * shortest) + " m); " +
                              (setup ? "they overlap at the start of the run, before any step: their initial positions "
                                       "or orientations put them inside each other (the data file, create_atoms, an "
                                       "insertion or a `set`), not the timestep"
                                     : "the timestep is too large or the bodies move too fast"));
      // Store (setup passes keep an existing contact's history as it was: a new `run` is no step).
      if (!(setup && !fresh)) {
        if (lo < nlocal) {
          ContactEntry& dst = entry_lo ? *entry_lo : history_->add(lo, tag[hi]);
          entry.key = tag[hi];
          dst = entry;
          dst.seen = pass_;
        }
        if (hi < nlocal) {
          ContactEntry& dst = entry_hi ? *entry_hi : history_->add(hi, tag[lo]);
          entry.key = tag[lo];
          dst = entry;
          dst.seen = pass_;
        }
      } else {
        if (entry_lo) entry_lo->seen = pass_;
        if (entry_hi) entry_hi->seen = pass_;
      }
      if (!out.active) continue;
      const Eigen::Vector3d& F = out.force;  // on end 2 (hi)
      const Eigen::Vector3d torque_hi = e2.arm.cross(F);
      const Eigen::Vector3d torque_lo = e1.arm.cross(-F);
      if (hi < nlocal)
        for (int d = 0; d < 3; ++d) {
          f[hi][d] += F[d];
          torque[hi][d] += torque_hi[d];
        }
      if (lo < nlocal) {
        for (int d = 0; d < 3; ++d) {
          f[lo][d] -= F[d];
          torque[lo][d] += torque_lo[d];
        }
        ++active_contacts_;
        if (track_energy_) {
          strain_now_ += out.strain_energy;
          slip_dissipated_ += out.slip_energy;
          dashpot_dissipated_ += out.dashpot_energy;
        }
      }
      // Every contact with an end owned here, for single(): compute pair/local assigns a pair across
      // two ranks to either of them.
      if (record_reports_)
        reports_.push_back({static_cast<double>(tag[lo]), static_cast<double>(tag[hi]), point, normal, F,
                            out.shear_elastic, out.shear_dashpot, out.hertz_force, out.normal_dashpot_force,
                            out.overlap, out.effective_radius, out.strain_energy, lo < nlocal});
      if (evflag) {
        const Eigen::Vector3d del = xa - xb;  // x_lo - x_hi, the force on lo is -F
        // The contact's elastic strain energy as the pair's energy (compute pe, thermo pe), half to each
        // local end, as LAMMPS splits a pair's energy with newton off.
        ev_tally_xyz(lo, hi, nlocal, 0, out.strain_energy, 0.0, -F.x(), -F.y(), -F.z(), del.x(), del.y(), del.z());
      }
    }
  }
  history_->prune_partners(nlocal, pass_);
}

const ModelCache::Configured& PairHertzmorph::configured(int type_1, int type_2, const ShapeParameters& shape_1,
                                                        const ShapeParameters& shape_2) {
  TypePair& t = type_pairs_[static_cast<std::size_t>(type_1) * static_cast<std::size_t>(atom->ntypes + 1) +
                            static_cast<std::size_t>(type_2)];
  const auto same = [](const ShapeParameters& x, const ShapeParameters& y) {
    return x.aspect_ratio == y.aspect_ratio && x.sphericity_index == y.sphericity_index &&
           x.equivalent_diameter == y.equivalent_diameter;
  };
  if (t.configured != nullptr && same(t.shape_1, shape_1) && same(t.shape_2, shape_2)) return *t.configured;
  t.configured = &models_->configured(materials_[type_1], materials_[type_2], &shape_1, &shape_2, false);
  t.shape_1 = shape_1;
  t.shape_2 = shape_2;
  return *t.configured;
}

double PairHertzmorph::single(int i, int j, int, int, double rsq, double, double, double& fforce) {
  fforce = 0.0;
  for (int k = 0; k < single_extra; ++k) svector[k] = 0.0;
  if (!record_reports_)
    error->all(FLERR, std::string("pair_style hertzmorph: single() reads the contacts of the last force computation, "
                                  "which are kept only when a compute pair/local or hertzmorph/contacts exists at the "
                                  "run's set-up"));
  if (report_index_pass_ != pass_) {
    report_index_.clear();
    for (std::size_t r = 0; r < reports_.size(); ++r)
      report_index_[{static_cast<LAMMPS_NS::tagint>(reports_[r].tag1), static_cast<LAMMPS_NS::tagint>(reports_[r].tag2)}] = r;
    report_index_pass_ = pass_;
  }
  const LAMMPS_NS::tagint ti = atom->tag[i], tj = atom->tag[j];
  const auto found = report_index_.find({std::min(ti, tj), std::max(ti, tj)});
  if (found == report_index_.end()) return 0.0;
  const ContactReport& c = reports_[found->second];
  const Eigen::Vector3d on_i = static_cast<double>(ti) == c.tag2 ? c.force : Eigen::Vector3d(-c.force);  // force is on 2
  const Eigen::Vector3d del(atom->x[i][0] - atom->x[j][0], atom->x[i][1] - atom->x[j][1], atom->x[i][2] - atom->x[j][2]);
  if (rsq > 0.0) fforce = on_i.dot(del) / rsq;
  for (int d = 0; d < 3; ++d) svector[d] = on_i[d];
  c.write_forces(svector + 3);
  return c.strain_energy;
}

double PairHertzmorph::memory_usage() {
  return static_cast<double>(bodies_.capacity() * sizeof(Body) + reports_.capacity() * sizeof(ContactReport));
}

}  // namespace hertzmorph::lmp
