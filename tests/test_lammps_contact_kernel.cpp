// The LAMMPS front end's contact step (lammps/src/contact_kernel.h) against hand calculations: a
// restart entry of the format before the fast kernel (local axes) read into global axes, an entry's
// exchange round trip, a head-on sphere pair's Hertz force (Eq 15, `hertz`: the classical one), and
// a pair that comes apart and touches again.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>

#include "contact_kernel.h"

using namespace hertzmorph;
using namespace hertzmorph::lmp;

namespace {

// Two spheres of 3 mm radius (E = 70 GPa, nu = 0.25, friction 0.5, `hertz`), 1 g each, and the
// overlap of the checks below; place() puts their contact along the unit normal n at a gap.
struct SpherePair {
  static constexpr double radius = 0.003, E = 7e10, nu = 0.25, overlap = 4e-6;
  ModelCache models{Convention::hertz, 2, false};
  const ShapeParameters shape{1.0, 1.0, 2.0 * radius};
  const SemiAxes axes{radius, radius, radius};
  const Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  const ModelCache::Configured* configured = nullptr;
  EndState a, b;
  SpherePair() {
    lmp::Material m;
    m.young_modulus = E;
    m.poisson_ratio = nu;
    m.friction = 0.5;
    configured = &models.configured(m, m, &shape, &shape, false);
    a.axes = b.axes = &axes;
    a.shape = b.shape = &shape;
    a.rotation = b.rotation = &rotation;
    a.mass = b.mass = 1e-3;
  }
  void place(const Eigen::Vector3d& n, double gap) {
    a.point_body = radius * n;
    b.point_body = -radius * n;
    a.arm = (radius + 0.5 * gap) * n;
    b.arm = -(radius + 0.5 * gap) * n;
  }
  ContactOutput step(ContactEntry& entry, bool fresh, double gap, const Eigen::Vector3d& n) {
    return update_contact(entry, fresh, gap, n, a, b, models, *configured, 1e-7, false);
  }
  // F = (4/3) E* sqrt(R*) delta^(3/2), E* = E / (2 (1 - nu^2)), R* = R / 2.
  static double hertz() { return 4.0 / 3.0 * (E / (2.0 * (1.0 - nu * nu))) * std::sqrt(0.5 * radius) * std::pow(overlap, 1.5); }
};

}  // namespace

TEST_CASE("an entry of a restart file with local axes is read into global axes", "[lammps]") {
  // normal y, shear_s z, so shear_t = y x z = x; the force (s, t) = (2, -3) N is 2 z - 3 x.
  const double format1[ContactEntry::kPackedLocalAxes] = {42.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 2.0, -3.0, 0.25, 1.0};
  ContactEntry e;
  e.unpack_local_axes(format1);
  CHECK(e.key == 42.0);
  CHECK(e.normal == Eigen::Vector3d(0.0, 1.0, 0.0));
  CHECK(e.shear_force == Eigen::Vector3d(-3.0, 0.0, 2.0));
  CHECK(e.lambda == 0.25);
  CHECK(e.active);

  double packed[ContactEntry::kPacked];
  e.pack(packed);
  ContactEntry back;
  back.unpack(packed);
  CHECK(back.key == 42.0);
  CHECK(back.normal == e.normal);
  CHECK(back.shear_force == e.shear_force);
  CHECK(back.lambda == 0.25);
  CHECK(back.active);
}

TEST_CASE("two spheres head-on: the classical Hertz force, then a slide opposed in global axes", "[lammps]") {
  SpherePair pair;
  REQUIRE(pair.models.fast_law() != nullptr);
  const double overlap = SpherePair::overlap, expected = SpherePair::hertz();
  const Eigen::Vector3d normal(0.0, 0.0, 1.0);
  pair.place(normal, -overlap);
  ContactEntry entry;
  const ContactOutput out = pair.step(entry, true, -overlap, normal);
  REQUIRE(out.active);
  CHECK(out.hertz_force == Approx(expected).epsilon(1e-12));
  CHECK((out.force - expected * normal).norm() < 1e-12 * expected);
  CHECK(out.strain_energy == Approx(0.4 * expected * overlap).epsilon(1e-12));

  // End 2 slides along +x at 1 mm/s for one step of 1e-7 s: the elastic shear force on it points
  // along -x, of k_s * 1e-10 m, and stays in the entry in global axes.
  pair.b.velocity = Eigen::Vector3d(1e-3, 0.0, 0.0);
  const ContactOutput slid = pair.step(entry, false, -overlap, normal);
  REQUIRE(slid.active);
  CHECK(slid.shear_elastic.x() < 0.0);
  CHECK(std::abs(slid.shear_elastic.y()) < 1e-18);
  CHECK(std::abs(slid.shear_elastic.z()) < 1e-18);
  CHECK(entry.shear_force == slid.shear_elastic);
  CHECK(entry.normal == normal);
}

TEST_CASE("a pair apart stays inactive, its normal followed; touching again, its history starts afresh", "[lammps]") {
  SpherePair pair;
  REQUIRE(pair.models.fast_law() != nullptr);
  const double overlap = SpherePair::overlap, hertz = SpherePair::hertz();
  const Eigen::Vector3d n1(0.0, 0.0, 1.0), n2 = Eigen::Vector3d(0.0, 0.6, 0.8);
  ContactEntry entry;
  pair.place(n1, 1e-6);  // apart, 1 um: no force, not active
  ContactOutput out = pair.step(entry, true, 1e-6, n1);
  CHECK_FALSE(out.active);
  CHECK_FALSE(entry.active);
  CHECK(out.force == Eigen::Vector3d::Zero());
  pair.place(n1, -overlap);  // touching, sliding along +x: Hertz along n1 and a shear history
  pair.b.velocity = Eigen::Vector3d(1e-3, 0.0, 0.0);
  out = pair.step(entry, false, -overlap, n1);
  REQUIRE(out.active);
  CHECK(out.hertz_force == Approx(hertz).epsilon(1e-12));
  CHECK(entry.shear_force.x() < 0.0);
  // Apart along another normal: inactive, the history gone, the normal followed.
  pair.place(n2, 1e-6);
  out = pair.step(entry, false, 1e-6, n2);
  CHECK_FALSE(out.active);
  CHECK_FALSE(entry.active);
  CHECK(entry.shear_force == Eigen::Vector3d::Zero());
  CHECK(entry.normal == n2);
  pair.place(n2, 2e-6);  // still apart: the same
  out = pair.step(entry, false, 2e-6, n2);
  CHECK_FALSE(out.active);
  CHECK(entry.normal == n2);
  // Touching again, at rest: Hertz along n2 alone (no shear left over from the slide).
  pair.place(n2, -overlap);
  pair.b.velocity.setZero();
  out = pair.step(entry, false, -overlap, n2);
  REQUIRE(out.active);
  CHECK((out.force - hertz * n2).norm() < 1e-12 * hertz);
}
