// The contact table's structure-of-arrays state for a plugin's batch law (include/hertzmorph/
// batch_law.h): one slot per contact record, in the records' order, and the distinct coefficient
// sets the contacts refer to.
//
// Invariants: every array holds size() slots (vectors: 3 or 2 consecutive components); arrays()
// points at them and is refreshed by every resize; a contact's coefficient_set indexes sets().
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "hertzmorph/batch_law.h"

namespace hertzmorph::engine {

class BatchStore {
 public:
  std::size_t size() const { return gap_.size(); }
  void resize(std::size_t n);
  // Slot `from` copied over slot `to` (the table's swap-removal).
  void move(std::size_t from, std::size_t to);
  const plugin::BatchArrays& arrays() const { return arrays_; }

  // The index of a coefficient set, added if it is new (equal sets share an index).
  std::uint32_t intern(const plugin::LawCoefficients& coefficients);
  const std::vector<plugin::LawCoefficients>& sets() const { return sets_; }
  std::vector<std::uint32_t>& coefficient_set() { return coefficient_set_; }

  // This step's inputs, written by the host per contact.
  double* gap() { return gap_.data(); }
  double* increment() { return increment_.data(); }
  double* effective_mass() { return effective_mass_.data(); }
  double* surface_point(int end) { return surface_point_[end].data(); }
  std::uint8_t* has_surface_point(int end) { return has_surface_point_[end].data(); }
  double* host_curvature(int end) { return host_curvature_[end].data(); }

 private:
  void refresh();

  std::vector<std::uint32_t> coefficient_set_;
  std::vector<double> gap_, increment_, effective_mass_;
  std::vector<double> surface_point_[2], host_curvature_[2];
  std::vector<std::uint8_t> has_surface_point_[2];
  std::vector<std::uint8_t> active_, slipping_, has_energies_;
  std::vector<double> overlap_, effective_radius_, hertz_force_, normal_dashpot_force_, normal_stiffness_,
      shear_stiffness_, shear_force_, shear_dashpot_force_, timestep_stiffness_, strain_energy_, slip_energy_,
      dashpot_energy_;
  plugin::BatchArrays arrays_;
  std::vector<plugin::LawCoefficients> sets_;
  std::unordered_map<std::string, std::uint32_t> set_index_;  // a set's bytes -> its index
};

}  // namespace hertzmorph::engine
