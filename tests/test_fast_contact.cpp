// The fast kernel's contact step (kernel/fast_contact.h), the part both hosts share, against hand
// calculations: the history turned with the plane and twisted about the normal, the hand-over past
// 60 degrees, the force and strain energy read back.
#include <catch2/catch.hpp>
#include <Eigen/Geometry>
#include <cmath>

#include "kernel/fast_contact.h"

using namespace hertzmorph;

namespace {

Eigen::Vector3d history(const plugin::FastContact& f) {
  return {f.shear_force[0], f.shear_force[1], f.shear_force[2]};
}

void set_history(plugin::FastContact& f, const Eigen::Vector3d& v) {
  for (int k = 0; k < 3; ++k) f.shear_force[k] = v[k];
}

}  // namespace

TEST_CASE("the history turns with the contact plane, then twists about the normal", "[fast_contact]") {
  // Last normal z, shear force 2 N along x. The normal tips by 30 degrees about y: the minimal
  // rotation takes x to (cos 30, 0, -sin 30), so the force is 2 N along that.
  const double angle = M_PI / 6.0;
  const Eigen::Vector3d m(0.0, 0.0, 1.0), n(std::sin(angle), 0.0, std::cos(angle));
  plugin::FastContact f;
  set_history(f, Eigen::Vector3d(2.0, 0.0, 0.0));
  kernel::prepare(f, m, false, n, -1e-6, Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d::Zero(), 3e-3, 1e-5);
  const Eigen::Vector3d expected(2.0 * std::cos(angle), 0.0, -2.0 * std::sin(angle));
  CHECK((history(f) - expected).norm() < 1e-15);
  // The step's inputs, as given: the normal, the gap, v dt, the effective mass.
  CHECK(f.normal[0] == n.x());
  CHECK(f.normal[2] == n.z());
  CHECK(f.gap == -1e-6);
  CHECK(f.increment[1] == Approx(0.2 * 1e-5).epsilon(1e-15));
  CHECK(f.effective_mass == 3e-3);

  // Then a spin of 1000 rad/s about the normal for 1e-4 s: a twist of 0.1 rad, v -> cos v + sin n x v.
  const Eigen::Vector3d before = history(f);
  kernel::prepare(f, n, false, n, -1e-6, Eigen::Vector3d::Zero(), 1000.0 * n, 3e-3, 1e-4);
  const Eigen::Vector3d twisted = std::cos(0.1) * before + std::sin(0.1) * n.cross(before);
  CHECK((history(f) - twisted).norm() < 1e-14);
  CHECK(std::abs(history(f).norm() - 2.0) < 1e-14);  // a rotation keeps the magnitude
  CHECK(std::abs(history(f).dot(n)) < 1e-15);          // and the force in the plane
}

TEST_CASE("the hand-over past 60 degrees keeps the turned history and the energies, and nothing else",
          "[fast_contact]") {
  const Eigen::Vector3d m(0.0, 0.0, 1.0), n(1.0, 0.0, 0.0);  // a quarter turn about y
  CHECK(kernel::hands_over(true, m, n));
  CHECK_FALSE(kernel::hands_over(false, m, n));  // an inactive contact has nothing to hand over
  CHECK_FALSE(kernel::hands_over(true, m, Eigen::Vector3d(std::sin(0.9), 0.0, std::cos(0.9))));  // 52 degrees
  plugin::FastContact f;
  f.coefficient_set = 7;
  f.active = 1;
  f.hertz_force = 5.0;
  f.overlap = 1e-6;
  f.has_energies = 1;
  f.strain_energy = 1e-6;
  f.slip_energy = 2e-6;
  f.dashpot_energy = 3e-6;
  set_history(f, Eigen::Vector3d(1.5, 0.5, 0.0));
  kernel::hand_over(f, m, n);
  // The quarter turn about y takes x to -z and leaves y: (1.5, 0.5, 0) -> (0, 0.5, -1.5).
  CHECK((history(f) - Eigen::Vector3d(0.0, 0.5, -1.5)).norm() < 1e-15);
  CHECK(f.coefficient_set == 7);
  CHECK(f.has_energies == 1);
  CHECK(f.strain_energy == 1e-6);
  CHECK(f.slip_energy == 2e-6);
  CHECK(f.dashpot_energy == 3e-6);
  CHECK(f.active == 0);
  CHECK(f.hertz_force == 0.0);
  CHECK(f.overlap == 0.0);
}

TEST_CASE("the force and strain energy read back from the law's results", "[fast_contact]") {
  plugin::FastContact f;
  f.normal[0] = 0.0;
  f.normal[1] = 0.6;
  f.normal[2] = 0.8;
  f.active = 1;
  f.hertz_force = 3.0;
  f.normal_dashpot_force = -0.5;
  f.overlap = 2e-6;
  f.shear_stiffness = 4e5;
  set_history(f, Eigen::Vector3d(0.4, 0.0, 0.0));
  f.shear_dashpot_force[0] = 0.1;
  f.shear_dashpot_force[1] = 0.08;
  f.shear_dashpot_force[2] = -0.06;
  // (3 - 0.5) n + (0.4, 0, 0) + (0.1, 0.08, -0.06) = (0.5, 1.58, 1.94) N
  const Eigen::Vector3d force = kernel::contact_force(f);
  CHECK((force - Eigen::Vector3d(0.5, 1.58, 1.94)).norm() < 1e-15);
  // (2/5) F_H delta + |F_s|^2 / (2 k_s) = 0.4 * 3 * 2e-6 + 0.16 / 8e5 = 2.4e-6 + 2e-7 J
  CHECK(kernel::strain_energy(f) == Approx(2.6e-6).epsilon(1e-14));
  f.active = 0;
  CHECK(kernel::strain_energy(f) == 0.0);
}
