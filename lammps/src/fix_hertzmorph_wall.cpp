#include "fix_hertzmorph_wall.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "fix_hertzmorph_history.h"
#include "hertzmorph/input_error.h"
#include "hertzmorph/material.h"
#include "pair_hertzmorph.h"

namespace hertzmorph::lmp {

FixHertzmorphWall::FixHertzmorphWall(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) : Fix(lmp, narg, arg) {
  const std::string usage =
      "fix ID group hertzmorph/wall px py pz nx ny nz [friction MU] [young_modulus E] [poisson_ratio NU] "
      "[velocity vx vy vz]";
  if (narg < 9) error->all(FLERR, "fix hertzmorph/wall: too few arguments; usage: " + usage);
  auto num = [&](int k) { return LAMMPS_NS::utils::numeric(FLERR, arg[k], false, lmp); };
  point_ = Eigen::Vector3d(num(3), num(4), num(5));
  normal_ = Eigen::Vector3d(num(6), num(7), num(8));
  const double length = normal_.norm();
  if (!(length > 0.0) || !std::isfinite(length))
    error->all(FLERR, "fix hertzmorph/wall: normal = (" + std::string(arg[6]) + ", " + arg[7] + ", " + arg[8] +
                          ") has no direction; valid is any finite non-zero vector");
  normal_ /= length;
  if (!point_.allFinite())
    error->all(FLERR, "fix hertzmorph/wall: point = (" + std::string(arg[3]) + ", " + arg[4] + ", " + arg[5] +
                          ") is not finite; valid is any finite point (m)");
  for (int k = 9; k < narg; ++k) {
    const std::string key = arg[k];
    auto need = [&](int count) {
      if (k + count >= narg) error->all(FLERR, "fix hertzmorph/wall: " + key + " needs " + std::to_string(count) + " value(s)");
    };
    try {
      if (key == "friction") {
        need(1);
        friction_ = require("friction", num(++k), friction_range());
      } else if (key == "young_modulus") {
        need(1);
        young_modulus_ = require("young_modulus", num(++k), young_modulus_range());
      } else if (key == "poisson_ratio") {
        need(1);
        poisson_ratio_ = require("poisson_ratio", num(++k), poisson_ratio_range());
      } else if (key == "velocity") {
        need(3);
        velocity_ = Eigen::Vector3d(num(k + 1), num(k + 2), num(k + 3));
        if (!velocity_.allFinite())
          error->all(FLERR, "fix hertzmorph/wall: velocity = (" + std::string(arg[k + 1]) + ", " + arg[k + 2] + ", " +
                                arg[k + 3] + ") is not finite; valid is any finite velocity (m/s)");
        k += 3;
      } else {
        error->all(FLERR, "fix hertzmorph/wall: unknown keyword '" + key + "'; usage: " + usage);
      }
    } catch (const InputError& e) {
      error->all(FLERR, std::string("fix hertzmorph/wall: ") + e.what());
    }
  }
  // A stable key for this wall's contacts in the history (FNV-1a of the fix ID): the same on every
  // rank and after a restart that defines the wall again with the same ID.
  std::uint64_t hash = 1469598103934665603ull;
  for (const char* c = id; *c; ++c) hash = (hash ^ static_cast<unsigned char>(*c)) * 1099511628211ull;
  key_ = -1.0 - static_cast<double>(hash % (1ull << 50));
  given_point_ = point_;
  restart_global = 1;
  // The scalar: the strain energy of the wall's contacts (J); `fix_modify ID energy yes` adds it to pe.
  scalar_flag = 1;
  extscalar = 1;
  energy_global_flag = 1;
  vector_flag = 1;
  size_vector = 4;
  global_freq = 1;
  extvector = 1;
}

void FixHertzmorphWall::post_constructor() { ensure_body_arrays(lmp); }

int FixHertzmorphWall::setmask() { return LAMMPS_NS::FixConst::POST_INTEGRATE | LAMMPS_NS::FixConst::POST_FORCE; }

void FixHertzmorphWall::init() {
  pair_ = dynamic_cast<PairHertzmorph*>(force->pair_match("hertzmorph", 1));
  if (pair_ == nullptr) error->all(FLERR, std::string("fix hertzmorph/wall needs pair_style hertzmorph"));
  arrays_ = body_arrays(lmp, "fix hertzmorph/wall");
}

void FixHertzmorphWall::setup(int) {
  // Wall contacts in the history that no hertzmorph/wall owns now (removed, or renamed: the key is
  // the ID's hash) would silently restart their shear: named once here, and they start afresh.
  // The first hertzmorph/wall does it for all of them.
  std::vector<double> keys;
  FixHertzmorphWall* first = nullptr;
  for (int k = 0; k < modify->nfix; ++k)
    if (auto* wall = dynamic_cast<FixHertzmorphWall*>(modify->fix[k])) {
      keys.push_back(wall->history_key());
      if (first == nullptr) first = wall;
    }
  if (first == this) {
    long long orphans = 0, total = 0;
    FixHertzmorphHistory* history = pair_->history();
    for (int i = 0; i < atom->nlocal; ++i) {
      std::vector<ContactEntry>& entries = history->contacts(i);
      const auto orphan = [&](const ContactEntry& e) { return e.key < 0.0 && std::find(keys.begin(), keys.end(), e.key) == keys.end(); };
      orphans += std::count_if(entries.begin(), entries.end(), orphan);
      entries.erase(std::remove_if(entries.begin(), entries.end(), orphan), entries.end());
    }
    MPI_Allreduce(&orphans, &total, 1, MPI_LONG_LONG, MPI_SUM, world);
    if (total > 0 && comm->me == 0)
      error->warning(FLERR, "fix hertzmorph/wall: " + std::to_string(total) +
                                " wall contacts in the history belong to no fix hertzmorph/wall now (a wall removed, "
                                "or given again under another ID: a wall's history is kept by its ID); they start "
                                "afresh");
  }
  contacts(true);
}

// The restart: a version, the command's point and where the wall is now.
void FixHertzmorphWall::write_restart(FILE* fp) {
  const double list[7] = {1.0, given_point_.x(), given_point_.y(), given_point_.z(), point_.x(), point_.y(), point_.z()};
  if (comm->me == 0) {
    const int size = static_cast<int>(sizeof(list));
    std::fwrite(&size, sizeof(int), 1, fp);
    std::fwrite(list, sizeof(double), 7, fp);
  }
}

void FixHertzmorphWall::restart(char* buf) {
  const double* list = reinterpret_cast<const double*>(buf);
  if (list[0] != 1.0) error->all(FLERR, "fix hertzmorph/wall " + std::string(id) + ": a restart of another format (" +
                                            format_number(list[0]) + "); valid is 1");
  const Eigen::Vector3d given(list[1], list[2], list[3]), now(list[4], list[5], list[6]);
  if (given == given_point_) {
    point_ = now;  // the same wall: where it had moved to
  } else if (comm->me == 0) {
    error->warning(FLERR, "fix hertzmorph/wall " + std::string(id) + ": the restart's wall was given at (" +
                              format_number(given.x()) + ", " + format_number(given.y()) + ", " + format_number(given.z()) +
                              ") and had moved to (" + format_number(now.x()) + ", " + format_number(now.y()) + ", " +
                              format_number(now.z()) + "); this command gives another point, taken as given");
  }
}

void FixHertzmorphWall::post_integrate() { point_ += velocity_ * update->dt; }

void FixHertzmorphWall::post_force(int) { contacts(false); }

void FixHertzmorphWall::contacts(bool setup) {
  arrays_ = body_arrays(lmp, "fix hertzmorph/wall");  // they move when LAMMPS grows its arrays
  FixHertzmorphHistory* history = pair_->history();
  ++pass_;
  touched_next_.clear();
  const int nlocal = atom->nlocal;
  double** x = atom->x;
  double** v = atom->v;
  double** f = atom->f;
  double** torque = atom->torque;
  double** omega = atom->omega;
  const double dt = update->dt;
  double total[5] = {0.0, 0.0, 0.0, 0.0, 0.0};  // force on the wall, active contacts, strain energy
  for (int i = 0; i < nlocal; ++i) {
    if (!(atom->mask[i] & groupbit)) continue;
    // The body as the pair's force computation of this step saw it (its axes and rotation), or, where
    // that did not run on these atoms, from the arrays.
    const PairHertzmorph::Body* seen = pair_->body(i);
    ShapeParameters shape;
    const SemiAxes axes = seen ? seen->axes : pair_->semi_axes(i, shape);
    if (seen) shape = seen->shape;
    const Eigen::Vector3d position(x[i][0], x[i][1], x[i][2]);
    const double margin = pair_->detection_margin() * axes.shortest();
    if ((position - point_).dot(normal_) > axes.longest() + margin) continue;
    const Eigen::Matrix3d rotation =
        seen ? seen->rotation
             : (axes.is_sphere() ? Eigen::Matrix3d::Identity() : quaternion(arrays_.quat[i]).toRotationMatrix());
    // The harness's ellipsoid_wall_contact: the body's deepest point along -n.
    const Eigen::Vector3d surface = support_point(axes, -(rotation.transpose() * normal_));
    const Eigen::Vector3d deepest = position + rotation * surface;
    const double gap = (deepest - point_).dot(normal_);
    const Eigen::Vector3d point = deepest - 0.5 * gap * normal_;
    if (gap >= margin) continue;
    ContactEntry* stored = history->find(i, key_);
    const bool fresh = stored == nullptr;
    ContactEntry entry = fresh ? ContactEntry{} : *stored;
    EndState wall, body;
    wall.velocity = velocity_;
    wall.mass = std::numeric_limits<double>::infinity();
    body.axes = &axes;
    body.shape = &shape;
    body.rotation = &rotation;
    body.point_body = surface;
    body.arm = point - position;
    body.velocity = Eigen::Vector3d(v[i][0], v[i][1], v[i][2]);
    body.omega = Eigen::Vector3d(omega[i][0], omega[i][1], omega[i][2]);
    body.mass = atom->rmass[i];
    const Material& own = pair_->material(atom->type[i]);
    Material side = own;  // the wall's end: its own elastic constants where given, its own friction
    if (young_modulus_ > 0.0) side.young_modulus = young_modulus_;
    if (poisson_ratio_ >= 0.0) side.poisson_ratio = poisson_ratio_;
    side.friction = friction_;
    ContactOutput out;
    try {
      ModelCache& models = pair_->models();
      out = update_contact(entry, fresh, gap, normal_, wall, body, models,
                           models.configured(side, own, nullptr, &shape, true), dt, setup, pair_->tracks_energy());
      slip_dissipated_ += out.slip_energy;
      dashpot_dissipated_ += out.dashpot_energy;
    } catch (const std::exception& e) {
      error->one(FLERR, "fix hertzmorph/wall " + std::string(id) + ": atom " + std::to_string(atom->tag[i]) + ": " +
                            e.what());
    }
    if (out.active && -gap > pair_->overlap_limit() * axes.shortest())
      error->one(FLERR, "fix hertzmorph/wall " + std::string(id) + ": step " + std::to_string(update->ntimestep) +
                            ": atom " + std::to_string(atom->tag[i]) + ": overlap " + format_number(-gap) +
                            " m exceeds " + format_number(pair_->overlap_limit()) +
                            " x the shortest semi-axis; " +
                            (setup ? "it is inside the wall at the start of the run, before any step: its initial "
                                     "position or orientation puts it there (the data file, create_atoms, an "
                                     "insertion or a `set`), not the timestep"
                                   : "the timestep is too large or the bodies move too fast"));
    ContactEntry* kept = stored;
    if (!(setup && !fresh)) {
      ContactEntry& dst = stored ? *stored : history->add(i, key_);
      entry.key = key_;
      dst = entry;
      kept = &dst;
    }
    kept->seen = pass_;
    touched_next_.push_back(i);
    if (!out.active) continue;
    const Eigen::Vector3d t = body.arm.cross(out.force);
    for (int d = 0; d < 3; ++d) {
      f[i][d] += out.force[d];
      torque[i][d] += t[d];
    }
    for (int d = 0; d < 3; ++d) total[d] -= out.force[d];
    total[3] += 1.0;
    total[4] += out.strain_energy;
  }
  // This wall's entries not seen in this pass go. Where no atom changed its index since the last
  // pass (no neighbour-list build between them: LAMMPS reorders, exchanges, inserts and deletes atoms
  // only then), only the atoms that had one then can have one now; else every atom is looked at.
  if (touched_nlocal_ == nlocal && neighbor->ago != 0)
    history->prune_wall(touched_, key_, pass_);
  else
    history->prune_wall(nlocal, key_, pass_);
  touched_.swap(touched_next_);
  touched_nlocal_ = nlocal;
  double sums[5];
  MPI_Allreduce(total, sums, 5, MPI_DOUBLE, MPI_SUM, world);
  for (int k = 0; k < 4; ++k) wall_force_[k] = sums[k];
  strain_energy_ = sums[4];
}

}  // namespace hertzmorph::lmp
