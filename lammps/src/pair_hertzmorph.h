// pair_style hertzmorph: exact ellipsoid-ellipsoid contact (the harness's Perram-Wertheim narrow
// phase) with the hertzmorph contact law (the model the harness loads), each contact's history in
// fix hertzmorph/history. docs/lammps.md.
//
//   pair_style hertzmorph [convention paper|hertz|elliptic] [dashpot_mode 0-3]
//                         [shear_combination mean|pfc] [margin M] [overlap_limit L]
//   pair_coeff T T young_modulus E poisson_ratio NU [friction MU] [normal_damping B] [shear_damping B]
//              [shape OMEGA S D_E [orientation random SEED | orientation W X Y Z] [density RHO]]
//
// `shape` is the type's default body: an atom of the type whose d2_hm_shape was never set (made by
// fix pour, fix deposit, create_atoms or read_data without the shape columns) gets it when the pair
// first sees it: Omega and S, the diameter D_E, the mass of that ellipsoid at RHO (or at the atom's
// own density), and an orientation, uniformly random from SEED and the atom's tag (the same on any
// number of ranks) unless given. An atom inserted during a run must come with a diameter at which
// the inserting fix's overlap test holds for the ellipsoids (insertion_diameter: 4c - D_e for one
// shape), refused otherwise with that diameter (insertion.cpp).
//
// Needs atom_style sphere (diameter = D_e, rmass, omega, torque), `newton off` and an orthogonal box.
#pragma once

#include <cstdint>
#include <map>
#include <utility>
#include <memory>
#include <vector>

#include "body_data.h"
#include "contact_kernel.h"
#include "lammps_headers.h"

namespace hertzmorph::lmp {

class FixHertzmorphHistory;

// One active contact of the last force computation, for compute hertzmorph/contacts.
// One active contact of the last force computation, for compute hertzmorph/contacts and single().
struct ContactReport {
  double tag1, tag2;  // tag1 < tag2
  Eigen::Vector3d point, normal, force, shear_elastic, shear_dashpot;
  double hertz_force, normal_dashpot_force, overlap, effective_radius;
  double strain_energy;  // J
  bool owned;            // end 1 (tag1) is owned here: the rank that reports the contact
  // The six scalars both reports list (compute hertzmorph/contacts' columns 12-17, single()'s p4-p9):
  // F_H, the normal dashpot force, |elastic shear|, |shear dashpot| (N), the overlap, R_m (m).
  void write_forces(double* out) const {
    out[0] = hertz_force;
    out[1] = normal_dashpot_force;
    out[2] = shear_elastic.norm();
    out[3] = shear_dashpot.norm();
    out[4] = overlap;
    out[5] = effective_radius;
  }
};

class PairHertzmorph : public LAMMPS_NS::Pair {
 public:
  // Per atom (owned and ghost), refreshed each force computation. Laid out for the pair loop: its
  // first cache line is all the bounding-sphere test of a neighbour pair reads; the next two, what
  // a sphere's contact reads; the orientation and the rest, an ellipsoid's.
  struct alignas(64) Body {
    Eigen::Vector3d x;      // unshifted: the owner's own values
    double bounding = 0.0;  // m, the longest semi-axis
    Eigen::Vector3d shift;  // periodic image (integers) of this copy
    double shortest = 0.0;  // m, the shortest semi-axis
    SemiAxes axes{0.0, 0.0, 0.0};
    double mass = 0.0;
    Eigen::Vector3d v, omega;
    ShapeParameters shape{1.0, 1.0, 0.0};
    ShapeParameters axes_shape{0.0, 0.0, 0.0};  // the shape `axes` was computed for (recomputed on change)
    // body -> world; the identity for a sphere, whose law needs no orientation (its curvature is 1/a
    // everywhere, its contact points are taken in world axes)
    Eigen::Matrix3d rotation;
    Eigen::Quaterniond q;
  };

  explicit PairHertzmorph(LAMMPS_NS::LAMMPS* lmp);
  ~PairHertzmorph() override;
  static LAMMPS_NS::Pair* creator(LAMMPS_NS::LAMMPS* lmp) { return new PairHertzmorph(lmp); }

  void compute(int eflag, int vflag) override;
  // compute pair/local's view of one pair of the neighbour list: the contact of the last force
  // computation, its strain energy returned, fforce the force on i along x_i - x_j over r, and
  // svector (p1 .. p9 of compute pair/local): the force on i (x, y, z, N), the Hertz force, the normal
  // dashpot force, |elastic shear force|, |shear dashpot force| (N), the overlap and R_m (m); all 0
  // for a pair not in contact.
  double single(int i, int j, int itype, int jtype, double rsq, double factor_coul, double factor_lj,
                double& fforce) override;
  void settings(int narg, char** arg) override;
  void coeff(int narg, char** arg) override;
  void init_style() override;
  double init_one(int i, int j) override;
  int pack_forward_comm(int n, int* list, double* buf, int pbc_flag, int* pbc) override;
  void unpack_forward_comm(int n, int first, double* buf) override;
  double memory_usage() override;

  // Used by fix hertzmorph/wall and the computes.
  const Material& material(int type) const { return materials_[type]; }
  ModelCache& models() { return *models_; }
  FixHertzmorphHistory* history() { return history_; }
  // The active particle-particle contacts of the last force computation with end 1 owned here: their
  // count, and their reports (kept only when a compute hertzmorph/contacts exists at the run's set-up).
  long long active_contacts() const { return active_contacts_; }
  // Energy tallies (J, this rank's contacts: a pair where its lower-tag end is owned here), kept only
  // when a compute hertzmorph/energy exists at the run's set-up: the strain energy stored in the
  // particle-particle contacts at the last force computation, and the work dissipated by slip and
  // by the dashpots since tallying began.
  bool tracks_energy() const { return track_energy_; }
  double strain_energy_now() const { return strain_now_; }
  double slip_dissipated() const { return slip_dissipated_; }
  double dashpot_dissipated() const { return dashpot_dissipated_; }
  const std::vector<ContactReport>& reports() const { return reports_; }
  double detection_margin() const { return margin_; }
  // Owned atom i as this step's force computation saw it, or nullptr when it has not run on this
  // step's atoms (the wall fixes run after it and read the bodies' axes and rotations here).
  const Body* body(int i) const {
    return refreshed_step_ == update->ntimestep && refreshed_nlocal_ == atom->nlocal && i < atom->nlocal ? &bodies_[i]
                                                                                                      : nullptr;
  }
  double overlap_limit() const { return overlap_limit_; }
  // The body's semi-axes from its shape (error naming the atom for a bad shape).
  SemiAxes semi_axes(int i, ShapeParameters& shape);
  SemiAxes checked_axes(int i, const ShapeParameters& shape);

 private:
  void allocate();
  void refresh_bodies();
  // At set-up: stock styles that treat every atom as a sphere of its radius stop the run with an
  // ERROR naming the hertzmorph command to use when any atom is an ellipsoid, and a WARNING where
  // they are right for spheres but do not use this model (stock_styles.cpp).
  void check_stock_styles(bool ellipsoids);
  // Atom i (owned) gets its type's default shape if its own was never set (insertion.cpp); true
  // when it did. `inserted`: during a run (by fix pour or deposit), held to the bounding diameter.
  bool give_default_shape(int i, bool inserted);
  // The diameter an inserting fix must give an atom of this type (with a default body) so that its
  // overlap test holds for the ellipsoids: 2 c of the type plus the largest 2 c - D_e of the types.
  double insertion_diameter(int type) const;
  // The type's default body, from pair_coeff's `shape` keyword.
  struct TypeShape {
    bool set = false;
    ShapeParameters shape{1.0, 1.0, 0.0};
    bool random_orientation = true;
    std::uint64_t seed = 0;
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
    double density = 0.0;  // kg/m^3; 0: the atom's own (its mass over its volume)
  };
  std::vector<TypeShape> type_shapes_;  // per type, 1-based
  // The largest tag of the atoms the pair has seen (note_atoms_seen at set-up, then each force
  // computation): an atom with a larger tag is new.
  LAMMPS_NS::tagint max_tag_seen_ = 0;
  void note_atoms_seen();
  // Reads `shape ...` at arg[k] (k at the keyword) into shape; returns the index of its last word.
  int parse_shape(int narg, char** arg, int k, TypeShape& shape);

  std::unique_ptr<ModelCache> models_;
  // The configured model of a body-body contact: per pair of types, the last pair of shapes it was
  // asked for (a bed of one shape per type asks the cache's map once).
  const ModelCache::Configured& configured(int type_1, int type_2, const ShapeParameters& shape_1,
                                           const ShapeParameters& shape_2);
  struct TypePair {
    ShapeParameters shape_1{0.0, 0.0, 0.0}, shape_2{0.0, 0.0, 0.0};
    const ModelCache::Configured* configured = nullptr;
  };
  std::vector<TypePair> type_pairs_;  // [type 1 * (ntypes + 1) + type 2]
  Convention convention_ = Convention::paper;
  long long dashpot_mode_ = 2;
  bool pfc_combination_ = false;
  double margin_ = 0.05;
  double overlap_limit_ = 0.1;
  double cutoff_ = 0.0;
  std::vector<Material> materials_;  // per type, 1-based
  std::vector<bool> material_set_;
  FixHertzmorphHistory* history_ = nullptr;
  BodyArrays arrays_;
  std::uint64_t pass_ = 0;
  // The box lengths at the last force pass (m), for the cell's affine rate (compute()).
  Eigen::Vector3d last_box_lengths_ = Eigen::Vector3d::Zero();
  std::vector<ContactReport> reports_;
  std::map<std::pair<LAMMPS_NS::tagint, LAMMPS_NS::tagint>, std::size_t> report_index_;  // for single()
  std::uint64_t report_index_pass_ = 0;
  long long active_contacts_ = 0;
  bool record_reports_ = false;
  bool track_energy_ = false;
  double strain_now_ = 0.0, slip_dissipated_ = 0.0, dashpot_dissipated_ = 0.0;

  std::vector<Body> bodies_;
  LAMMPS_NS::bigint refreshed_step_ = -1;  // the step and atom count bodies_ were refreshed for
  int refreshed_nlocal_ = -1;
};

}  // namespace hertzmorph::lmp
