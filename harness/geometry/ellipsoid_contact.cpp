#include "geometry/ellipsoid_contact.h"

#include <algorithm>
#include <cmath>

namespace hertzmorph::geometry {
namespace {

constexpr int kMaxIterations = 60;
// The bracket is narrow enough to stop bisecting (relative to lambda's distance from 0 or 1).
constexpr double kBracketTolerance = 1e-13;

Eigen::Matrix3d shape_matrix_inverse(const EllipsoidPose& pose) {  // M = R diag(a^2, b^2, c^2) R^T
  const Eigen::Vector3d squares(pose.axes.a * pose.axes.a, pose.axes.b * pose.axes.b, pose.axes.c * pose.axes.c);
  return pose.rotation * squares.asDiagonal() * pose.rotation.transpose();
}

// Distance t along unit direction d from point p (relative to the centre, global axes) to the
// ellipsoid surface (ray_to_surface in the body frame). Returns false if the line misses.
bool distance_to_surface(const EllipsoidPose& pose, const Eigen::Vector3d& p, const Eigen::Vector3d& d, double& t,
                         Eigen::Vector3d& body_point) {
  const Eigen::Vector3d pb = pose.rotation.transpose() * p;
  const Eigen::Vector3d db = pose.rotation.transpose() * d;
  if (!ray_to_surface(pose.axes, pb, db, t)) return false;
  body_point = pb + t * db;
  return true;
}

// The inverse of a symmetric positive-definite 3 x 3 matrix from its adjugate (closed form; a
// third of the cost of a Cholesky factorisation and its solves at this size). G is a convex
// combination of two shape matrices, so det G > 0.
Eigen::Matrix3d symmetric_inverse(const Eigen::Matrix3d& g) {
  const double c00 = g(1, 1) * g(2, 2) - g(1, 2) * g(1, 2);
  const double c01 = g(0, 2) * g(1, 2) - g(0, 1) * g(2, 2);
  const double c02 = g(0, 1) * g(1, 2) - g(0, 2) * g(1, 1);
  const double c11 = g(0, 0) * g(2, 2) - g(0, 2) * g(0, 2);
  const double c12 = g(0, 1) * g(0, 2) - g(0, 0) * g(1, 2);
  const double c22 = g(0, 0) * g(1, 1) - g(0, 1) * g(0, 1);
  const double inverse_det = 1.0 / (g(0, 0) * c00 + g(0, 1) * c01 + g(0, 2) * c02);
  Eigen::Matrix3d inverse;
  inverse << c00, c01, c02, c01, c11, c12, c02, c12, c22;
  return inverse * inverse_det;
}

}  // namespace

EllipsoidContact ellipsoid_contact(const EllipsoidPose& a, const EllipsoidPose& b, double lambda_guess,
                                   double lambda_tolerance) {
  EllipsoidContact out;
  const Eigen::Matrix3d ma = shape_matrix_inverse(a);
  const Eigen::Matrix3d mb = shape_matrix_inverse(b);
  const Eigen::Matrix3d difference = mb - ma;
  const Eigen::Vector3d r = b.position - a.position;

  // Safeguarded Newton on S'(lambda) = 0, keeping a bracket [low, high] with S'(low) > 0 > S'(high).
  double low = 0.0, high = 1.0;
  double lambda = (lambda_guess > 0.0 && lambda_guess < 1.0) ? lambda_guess : 0.5;
  Eigen::Vector3d z = Eigen::Vector3d::Zero();
  bool converged = false;
  for (int iteration = 1; iteration <= kMaxIterations; ++iteration) {
    out.iterations = iteration;
    const Eigen::Matrix3d g = (1.0 - lambda) * ma + lambda * mb;
    const Eigen::Matrix3d inverse = symmetric_inverse(g);
    z = inverse * r;
    const Eigen::Vector3d dz = difference * z;
    const double rz = r.dot(z), zdz = z.dot(dz);
    const double first = (1.0 - 2.0 * lambda) * rz - lambda * (1.0 - lambda) * zdz;
    const double second =
        -2.0 * rz - 2.0 * (1.0 - 2.0 * lambda) * zdz + 2.0 * lambda * (1.0 - lambda) * dz.dot(inverse * dz);
    const double newton = second < 0.0 ? -first / second : 0.0;
    // Converged: the Newton step is below the tolerance relative to the distance to the nearer end
    // of (0, 1) (or S' is zero to round-off). Relative, because for extreme size ratios lambda* is
    // itself ~1e-12: an absolute 1e-7 stopped there one step early, with the surface point off the
    // small body (tests/fuzz/corpus/fuzz_narrow_phase/tiny_sphere_on_plate_lambda_5e-13).
    const double scale = std::min(lambda, 1.0 - lambda);
    if ((second < 0.0 && std::abs(newton) < lambda_tolerance * scale) || std::abs(first) <= 1e-15 * rz) {
      lambda = std::clamp(lambda + newton, low, high);
      converged = true;
      break;
    }
    if (first > 0.0) low = lambda; else high = lambda;
    double next = second < 0.0 ? lambda + newton : 0.5 * (low + high);
    if (!(next > low && next < high)) next = 0.5 * (low + high);  // Newton left the bracket: bisect
    lambda = next;
    if (high - low < kBracketTolerance * std::min(lambda, 1.0 - lambda)) {
      converged = true;
      break;
    }
  }
  out.lambda = lambda;
  if (!converged || !z.allFinite() || z.squaredNorm() == 0.0) {
    out.status = ContactStatus::not_converged;
    return out;
  }
  {
    const Eigen::Matrix3d g = (1.0 - lambda) * ma + lambda * mb;
    z = symmetric_inverse(g) * r;
  }
  out.contact_function = lambda * (1.0 - lambda) * r.dot(z);
  const Eigen::Vector3d x0 = a.position + (1.0 - lambda) * (ma * z);
  const Eigen::Vector3d normal = z.normalized();
  double ta = 0.0, tb = 0.0;
  Eigen::Vector3d pa, pb;
  if (!distance_to_surface(a, x0 - a.position, normal, ta, pa) ||
      !distance_to_surface(b, x0 - b.position, -normal, tb, pb)) {
    out.status = ContactStatus::no_solution;
    return out;
  }
  out.status = ContactStatus::ok;
  out.normal = normal;
  out.gap = -(ta + tb);
  out.surface_point_a_body = pa;
  out.surface_point_b_body = pb;
  out.contact_point = x0 + 0.5 * (ta - tb) * normal;
  return out;
}

}  // namespace hertzmorph::geometry
