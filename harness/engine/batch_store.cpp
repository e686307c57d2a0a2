#include "engine/batch_store.h"

#include <cstring>

namespace hertzmorph::engine {
namespace {

template <typename T>
void move_slot(std::vector<T>& v, std::size_t width, std::size_t from, std::size_t to) {
  for (std::size_t k = 0; k < width; ++k) v[width * to + k] = v[width * from + k];
}

// A coefficient set's value as bytes, field by field (no padding), for equality.
void append(std::string& key, double value) {
  char bytes[sizeof(double)];
  std::memcpy(bytes, &value, sizeof(double));
  key.append(bytes, sizeof(double));
}
std::string key_of(const plugin::LawCoefficients& k) {
  std::string key;
  key.reserve(24 * sizeof(double));
  append(key, static_cast<double>(k.convention));
  for (double v : {k.effective_modulus, k.shear_modulus, k.shear_poisson_ratio, k.shear_stiffness_prefactor,
                   k.shear_stiffness_overlap_prefactor,
                   k.normal_timestep_factor, k.shear_timestep_factor, k.friction, k.normal_damping_ratio,
                   k.shear_damping_ratio, k.reference_gap, static_cast<double>(k.dashpot_mode)})
    append(key, v);
  for (const plugin::LawCoefficients::End& e : k.end)
    for (double v : {e.has_shape ? 1.0 : 0.0, e.is_sphere ? 1.0 : 0.0, e.sphere_curvature_sum, e.axes.a, e.axes.b,
                     e.axes.c})
      append(key, v);
  return key;
}

}  // namespace

void BatchStore::resize(std::size_t n) {
  coefficient_set_.resize(n, 0);
  gap_.resize(n);
  increment_.resize(3 * n);
  effective_mass_.resize(n);
  for (int end = 0; end < 2; ++end) {
    surface_point_[end].resize(3 * n);
    has_surface_point_[end].resize(n);
    host_curvature_[end].resize(2 * n);
  }
  active_.resize(n);
  slipping_.resize(n);
  has_energies_.resize(n);
  overlap_.resize(n);
  effective_radius_.resize(n);
  hertz_force_.resize(n);
  normal_dashpot_force_.resize(n);
  normal_stiffness_.resize(n);
  shear_stiffness_.resize(n);
  shear_force_.resize(2 * n);
  shear_dashpot_force_.resize(2 * n);
  timestep_stiffness_.resize(2 * n);
  strain_energy_.resize(n);
  slip_energy_.resize(n);
  dashpot_energy_.resize(n);
  refresh();
}

void BatchStore::move(std::size_t from, std::size_t to) {
  if (from == to) return;
  move_slot(coefficient_set_, 1, from, to);
  move_slot(gap_, 1, from, to);
  move_slot(increment_, 3, from, to);
  move_slot(effective_mass_, 1, from, to);
  for (int end = 0; end < 2; ++end) {
    move_slot(surface_point_[end], 3, from, to);
    move_slot(has_surface_point_[end], 1, from, to);
    move_slot(host_curvature_[end], 2, from, to);
  }
  move_slot(active_, 1, from, to);
  move_slot(slipping_, 1, from, to);
  move_slot(has_energies_, 1, from, to);
  move_slot(overlap_, 1, from, to);
  move_slot(effective_radius_, 1, from, to);
  move_slot(hertz_force_, 1, from, to);
  move_slot(normal_dashpot_force_, 1, from, to);
  move_slot(normal_stiffness_, 1, from, to);
  move_slot(shear_stiffness_, 1, from, to);
  move_slot(shear_force_, 2, from, to);
  move_slot(shear_dashpot_force_, 2, from, to);
  move_slot(timestep_stiffness_, 2, from, to);
  move_slot(strain_energy_, 1, from, to);
  move_slot(slip_energy_, 1, from, to);
  move_slot(dashpot_energy_, 1, from, to);
}

std::uint32_t BatchStore::intern(const plugin::LawCoefficients& coefficients) {
  const auto [found, added] = set_index_.emplace(key_of(coefficients), static_cast<std::uint32_t>(sets_.size()));
  if (added) sets_.push_back(coefficients);
  return found->second;
}

void BatchStore::refresh() {
  plugin::BatchArrays& a = arrays_;
  a.coefficient_set = coefficient_set_.data();
  a.gap = gap_.data();
  a.increment = increment_.data();
  a.effective_mass = effective_mass_.data();
  for (int end = 0; end < 2; ++end) {
    a.surface_point[end] = surface_point_[end].data();
    a.has_surface_point[end] = has_surface_point_[end].data();
    a.host_curvature[end] = host_curvature_[end].data();
  }
  a.active = active_.data();
  a.overlap = overlap_.data();
  a.effective_radius = effective_radius_.data();
  a.hertz_force = hertz_force_.data();
  a.normal_dashpot_force = normal_dashpot_force_.data();
  a.normal_stiffness = normal_stiffness_.data();
  a.shear_stiffness = shear_stiffness_.data();
  a.shear_force = shear_force_.data();
  a.shear_dashpot_force = shear_dashpot_force_.data();
  a.slipping = slipping_.data();
  a.timestep_stiffness = timestep_stiffness_.data();
  a.has_energies = has_energies_.data();
  a.strain_energy = strain_energy_.data();
  a.slip_energy = slip_energy_.data();
  a.dashpot_energy = dashpot_energy_.data();
}

}  // namespace hertzmorph::engine
