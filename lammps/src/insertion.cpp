// A type's default body (pair_coeff T T ... shape OMEGA S D_E ...), for atoms made without their
// shape: by fix pour and fix deposit during a run, by create_atoms or read_data before it (issue 31,
// finding 2: inserted atoms had no shape, "atom 2: aspect_ratio = 0").
#include <algorithm>
#include <cmath>
#include <string>

#include "hertzmorph/ellipsoid.h"
#include "hertzmorph/input_error.h"
#include "pair_hertzmorph.h"

namespace hertzmorph::lmp {
namespace {

// SplitMix64: a well-mixed 64-bit hash of (seed, tag), so each atom's orientation depends on the
// seed and its tag only, never on which rank inserts it or in what order.
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// A uniform random rotation (Shoemake 1992) from three uniforms in [0, 1).
Eigen::Quaterniond uniform_rotation(std::uint64_t seed, std::uint64_t tag) {
  double u[3];
  std::uint64_t state = splitmix64(seed ^ splitmix64(tag));
  for (double& x : u) {
    state = splitmix64(state);
    x = static_cast<double>(state >> 11) * 0x1.0p-53;  // 53 random bits
  }
  const double two_pi = 2.0 * M_PI, a = std::sqrt(1.0 - u[0]), b = std::sqrt(u[0]);
  return Eigen::Quaterniond(b * std::cos(two_pi * u[2]), a * std::sin(two_pi * u[1]), a * std::cos(two_pi * u[1]),
                            b * std::sin(two_pi * u[2]));
}

}  // namespace

int PairHertzmorph::parse_shape(int narg, char** arg, int k, TypeShape& shape) {
  const std::string usage = "pair_coeff hertzmorph: shape OMEGA S D_E [orientation random SEED | orientation W X Y Z] "
                            "[density RHO]";
  auto number = [&](int at) {
    if (at >= narg) error->all(FLERR, usage + ": a value is missing");
    return LAMMPS_NS::utils::numeric(FLERR, arg[at], false, lmp);
  };
  shape.set = true;
  shape.shape = {number(k + 1), number(k + 2), number(k + 3)};
  try {
    (void)semi_axes_eq5(shape.shape);  // Omega, S and D_E in their ranges, named
  } catch (const InputError& e) {
    error->all(FLERR, std::string("pair_coeff hertzmorph: shape: ") + e.what());
  }
  k += 3;
  while (k + 1 < narg) {
    const std::string key = arg[k + 1];
    if (key == "orientation") {
      if (k + 2 < narg && std::string(arg[k + 2]) == "random") {
        const double seed = number(k + 3);
        if (!(seed >= 0.0 && seed < 1.8e19 && seed == std::floor(seed)))
          error->all(FLERR, "pair_coeff hertzmorph: orientation random " + std::string(arg[k + 3]) +
                                ": the seed must be an integer in [0, 1.8e19)");
        shape.random_orientation = true;
        shape.seed = static_cast<std::uint64_t>(seed);
        k += 3;
      } else {
        Eigen::Quaterniond q(number(k + 2), number(k + 3), number(k + 4), number(k + 5));
        const double norm = q.norm();
        if (!(std::isfinite(norm) && norm >= 1e-3 && norm <= 1e3))
          error->all(FLERR, "pair_coeff hertzmorph: orientation " + std::string(arg[k + 2]) + " " + arg[k + 3] + " " +
                                arg[k + 4] + " " + arg[k + 5] + " has norm " + format_number(norm) +
                                "; valid is a unit quaternion (w, x, y, z), norms in [0.001, 1000] normalised");
        shape.random_orientation = false;
        shape.orientation = q.normalized();
        k += 5;
      }
    } else if (key == "density") {
      shape.density = number(k + 2);
      if (!(shape.density > 0.0 && std::isfinite(shape.density)))
        error->all(FLERR, "pair_coeff hertzmorph: shape density = " + std::string(arg[k + 2]) +
                              " is out of range; valid range is (0, inf) kg/m^3");
      k += 2;
    } else {
      break;  // the next keyword of pair_coeff
    }
  }
  return k;
}

// An inserted body of type t (longest semi-axis c_t) meets a body in place of type u, which the
// inserting fix sees as a sphere of D_e,u / 2: the fix keeps their centres d_t / 2 + D_e,u / 2
// apart, and no contact is possible when that is at least c_t + c_u, for every u:
// d_t >= 2 c_t + max_u (2 c_u - D_e,u). Two inserted bodies (both at their d) are then apart too.
// For spheres (2 c = D_e) it is D_e.
double PairHertzmorph::insertion_diameter(int type) const {
  double excess = 0.0;
  for (std::size_t u = 1; u < type_shapes_.size(); ++u)
    if (type_shapes_[u].set)
      excess = std::max(excess, 2.0 * semi_axes_eq5(type_shapes_[u].shape).longest() -
                                    type_shapes_[u].shape.equivalent_diameter);
  return 2.0 * semi_axes_eq5(type_shapes_[type].shape).longest() + excess;
}

bool PairHertzmorph::give_default_shape(int i, bool inserted) {
  double* own = arrays_.shape[i];
  // Made before the run: its shape was set unless it is 0 (create_atoms and read_data zero the
  // custom arrays; a valid Omega or S is never 0). Inserted during the run: its custom arrays hold
  // whatever the grown storage held (fix pour does not clear them), so it always takes the default.
  if (!inserted && (own[0] != 0.0 || own[1] != 0.0)) return false;
  const int type = atom->type[i];
  const bool has_default = type < static_cast<int>(type_shapes_.size()) && type_shapes_[type].set;
  if (!has_default && inserted)
    error->one(FLERR, "hertzmorph: atom " + std::to_string(atom->tag[i]) + " of type " + std::to_string(type) +
                          " was inserted during the run (fix pour or deposit), and its type has no default body; give "
                          "it one: pair_coeff " + std::to_string(type) + " " + std::to_string(type) +
                          " ... shape OMEGA S D_E");
  if (!has_default) return false;  // named by semi_axes
  const TypeShape& d = type_shapes_[type];
  const double given = 2.0 * atom->radius[i], needed = insertion_diameter(type);
  const std::string tag = std::to_string(atom->tag[i]);
  // The inserting fix tested this atom's place with its diameter, against the bodies already there
  // with theirs (D_e): the test holds for the ellipsoids when the two radii together reach the two
  // longest semi-axes, c_new + c_old, for every pair of types (insertion_diameter).
  if (inserted && !(given >= needed * (1.0 - 1e-12)))
    error->one(FLERR, "hertzmorph: atom " + tag + " of type " + std::to_string(type) + " was inserted with diameter " +
                          format_number(given) + " m, less than the " + format_number(needed) +
                          " m at which the inserting fix's overlap test holds for its body (2 c of its shape plus the "
                          "largest 2 c - D_e of the types' shapes): bodies could be born inside each other; give the "
                          "fix that diameter (fix pour ... diam one " + format_number(needed) +
                          "; fix deposit: the atoms' diameter and near), which becomes D_e = " +
                          format_number(d.shape.equivalent_diameter) + " m here");
  if (!(given > 0.0 && atom->rmass[i] > 0.0))
    error->one(FLERR, "hertzmorph: atom " + tag + ": diameter " + format_number(given) + " m and mass " +
                          format_number(atom->rmass[i]) + " kg; valid are positive values (its density is kept)");
  const double volume_ratio = std::pow(d.shape.equivalent_diameter / given, 3);
  atom->rmass[i] = d.density > 0.0 ? M_PI / 6.0 * std::pow(d.shape.equivalent_diameter, 3) * d.density
                                   : atom->rmass[i] * volume_ratio;  // the atom's own density
  atom->radius[i] = 0.5 * d.shape.equivalent_diameter;
  own[0] = d.shape.aspect_ratio;
  own[1] = d.shape.sphericity_index;
  for (int k = 0; k < 3; ++k) arrays_.angmom[i][k] = 0.0;  // the inserting fix gives no spin
  for (int k = 0; k < 3; ++k) atom->omega[i][k] = 0.0;
  store(arrays_.quat[i], d.random_orientation ? uniform_rotation(d.seed, static_cast<std::uint64_t>(atom->tag[i]))
                                              : d.orientation);
  return true;
}

}  // namespace hertzmorph::lmp
