// Fuzzes the Perram-Wertheim narrow phase, geometry::ellipsoid_contact
// (harness/geometry/ellipsoid_contact.cpp), with arbitrary pairs of ellipsoids: semi-axes from
// 1e-6 m to 1 m (each body's axes within 1:100 of its longest, the two bodies up to six decades
// apart), unit quaternions from the bytes (a zero one is skipped), centres anywhere within
// +-10 x the larger longest semi-axis (or within a third, a tenth or a thirtieth of that, so that
// touching pairs are common), and a lambda guess (any double, NaN included).
//
// Invariants (any violation aborts):
//   - 1 <= iterations <= 60 (ellipsoid_contact.cpp's kMaxIterations); no hang (libFuzzer -timeout);
//   - status ok: gap, normal, contact point, both surface points, lambda and contact_function
//     finite; |normal| = 1 to 1e-9; lambda in [0, 1]; each surface point on its ellipsoid; the
//     gap's sign agrees with S(lambda) < 1 (overlap) away from touching; B against A, when it
//     is ok too, gives the same gap and the opposite normal (to 1e-4);
//     for an overlap (gap < 0) the contact point lies in both bounding spheres
//     (|x - centre| <= longest semi-axis (1 + 1e-6) + |gap|);
//   - no_solution and not_converged are allowed answers.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>

#include "fuzz_input.h"
#include "geometry/ellipsoid_contact.h"

using namespace hertzmorph;
using namespace hertzmorph::geometry;
using hertzmorph::fuzz::Input;

namespace {

constexpr int kIterationCap = 60;

// Longest semi-axis 10^(-6 + 6u); the others down to 1/100 of it, never below 1e-6 m.
SemiAxes decode_axes(Input& in) {
  const double longest = std::pow(10.0, -6.0 + 6.0 * in.unit16());
  const auto shorter = [&] { return std::max(1e-6, longest * std::pow(10.0, -2.0 * in.unit16())); };
  double axes[3] = {longest, shorter(), shorter()};
  std::rotate(axes, axes + in.byte() % 3, axes + 3);  // which body axis is the long one
  if (in.byte() % 4 == 0) axes[1] = axes[0];           // spheroids and spheres occur
  return {axes[0], axes[1], axes[2]};
}

bool decode_rotation(Input& in, Eigen::Matrix3d& rotation) {
  const Eigen::Quaterniond q(static_cast<std::int16_t>(in.u16()), static_cast<std::int16_t>(in.u16()),
                             static_cast<std::int16_t>(in.u16()), static_cast<std::int16_t>(in.u16()));
  if (q.norm() == 0.0) return false;
  rotation = q.normalized().toRotationMatrix();
  return true;
}

std::string describe(const EllipsoidPose& a, const EllipsoidPose& b, const EllipsoidContact& c) {
  std::ostringstream out;
  out.precision(17);
  for (const EllipsoidPose* p : {&a, &b})
    out << "axes " << p->axes.a << ' ' << p->axes.b << ' ' << p->axes.c << " at " << p->position.transpose()
        << " rotation " << Eigen::Map<const Eigen::Matrix<double, 1, 9>>(p->rotation.data()) << '\n';
  out << "status " << static_cast<int>(c.status) << " gap " << c.gap << " normal " << c.normal.transpose()
      << " point " << c.contact_point.transpose() << " lambda " << c.lambda << " S " << c.contact_function
      << " iterations " << c.iterations;
  return out.str();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Input in(data, size);
  EllipsoidPose a, b;
  a.axes = decode_axes(in);
  b.axes = decode_axes(in);
  if (!decode_rotation(in, a.rotation) || !decode_rotation(in, b.rotation)) return 0;
  const double longest = std::max(a.axes.longest(), b.axes.longest());
  const double reach = 10.0 * longest * std::pow(10.0, -0.5 * (in.byte() % 4));  // near contact more often
  for (EllipsoidPose* pose : {&a, &b})
    for (int i = 0; i < 3; ++i) pose->position[i] = (2.0 * in.unit32() - 1.0) * reach;
  const double lambda_guess = in.flag() ? in.number() : 0.5;

  const EllipsoidContact c = ellipsoid_contact(a, b, lambda_guess);
  HERTZMORPH_FUZZ_CHECK(c.iterations >= 1 && c.iterations <= kIterationCap, describe(a, b, c));
  if (c.status != ContactStatus::ok) return 0;

  HERTZMORPH_FUZZ_CHECK(std::isfinite(c.gap) && c.normal.allFinite() && c.contact_point.allFinite() &&
                            c.surface_point_a_body.allFinite() && c.surface_point_b_body.allFinite() &&
                            std::isfinite(c.lambda) && std::isfinite(c.contact_function),
                        describe(a, b, c));
  HERTZMORPH_FUZZ_CHECK(std::abs(c.normal.norm() - 1.0) <= 1e-9, describe(a, b, c));
  HERTZMORPH_FUZZ_CHECK(c.lambda >= 0.0 && c.lambda <= 1.0, describe(a, b, c));
  HERTZMORPH_FUZZ_CHECK(std::abs(implicit_surface(a.axes, c.surface_point_a_body)) <= 1e-6, describe(a, b, c));
  HERTZMORPH_FUZZ_CHECK(std::abs(implicit_surface(b.axes, c.surface_point_b_body)) <= 1e-6, describe(a, b, c));
  // The gap's sign agrees with Perram-Wertheim's S (S < 1: overlap), away from touching.
  HERTZMORPH_FUZZ_CHECK(!(c.contact_function < 1.0 - 1e-9 && c.gap > 1e-9 * longest) &&
                            !(c.contact_function > 1.0 + 1e-9 && c.gap < -1e-9 * longest),
                        describe(a, b, c));
  // The pair taken the other way round gives the same gap and the opposite normal. Loosely: with
  // sizes decades apart lambda* is ~1e-6 from 0 or 1, S' is round-off noise there and the two
  // orders agree to ~1e-6 (for a tiny body deep inside a huge one, one order may even end on the
  // iteration cap: not_converged, an allowed answer).
  const EllipsoidContact swapped = ellipsoid_contact(b, a);
  HERTZMORPH_FUZZ_CHECK(swapped.status != ContactStatus::ok ||
                            (std::abs(swapped.gap - c.gap) <= 1e-4 * std::abs(c.gap) + 1e-12 * longest &&
                             (swapped.normal + c.normal).norm() <= 1e-4),
                        describe(a, b, c) + "\nswapped: " + describe(b, a, swapped));
  if (c.gap < 0.0) {
    for (const EllipsoidPose* pose : {&a, &b})
      HERTZMORPH_FUZZ_CHECK((c.contact_point - pose->position).norm() <=
                                pose->axes.longest() * (1.0 + 1e-6) + std::abs(c.gap),
                            describe(a, b, c));
  }
  return 0;
}
