// Broad phase: a Verlet neighbour list of body pairs built on a uniform cell grid.
//
// The list holds every pair (a < b) whose bounding spheres come within the skin of each other
// at the last build:   |x_a - x_b| < r_a + r_b + skin   (tested as |x_b - x_a|^2 < (r_a + r_b + skin)^2).
// It is rebuilt only when some body has used up half the skin since that build.
//
// Invariant (what the narrow phase may rely on between rebuilds): every pair whose bounding
// spheres overlap now, |x_a - x_b| < r_a + r_b, is in pairs(). Proof: update() rebuilds as soon
// as one body has |x_i - x_i(build)| + max(0, r_i - r_i(build)) > skin / 2, so a pair left out
// at the build (distance >= r_a0 + r_b0 + skin) is now at distance >= r_a0 + r_b0 + skin - |dx_a|
// - |dx_b| >= r_a + r_b. More generally the pairs within r_a + r_b + skin - 2 max_i(drift_i) are
// all listed. To guarantee a detection margin m beyond the bounding spheres, pass radii inflated
// by m / 2 (or a per-body share of m that sums to at least m for every pair).
//
// Grid: cubic cells of side h >= (2 max r + skin) (times 1 + 1e-9 against rounding), so both
// bodies of a listed pair lie in the same or adjacent cells. Cells are not allocated densely:
// each body gets an integer cell key (mixed radix over the bounding box of the bodies, with a
// one-cell empty border), bodies are sorted by key with a stable LSD radix sort, and the
// occupied cells are the runs of equal keys. Each cell is tested against itself and its 13
// "upper" neighbours (half shell), whose keys form 5 contiguous key ranges; since the cells are
// visited in increasing key order, one forward pointer per range finds them: no hashing, no
// search, cost linear in N. Memory is O(N + pairs) whatever the extent of the bodies. If the
// bodies span more than kMaxCellsPerAxis cells along an axis, h grows to cover the extent with
// that many cells (still correct, just more bodies per cell) so keys fit in 64 bits.
//
// Order: pairs() is sorted by (a, b), each pair once, a < b; it depends only on the positions,
// radii and skin, not on the grid (two counting-sort passes, by b then by a, after generation).
//
// Periodic cell (the overloads taking a PeriodicCell; engine/periodic_cell.h): the same list and
// invariant with the minimum-image distance |min_image(x_b - x_a)| for |x_b - x_a|, the positions
// in [0, L). The grid is dense over the cell, n_k = floor(L_k / h) cells per axis (fewer, so that
// there are at most 4 N + 64, when the cell is large against the bodies), neighbours wrapping
// around; each occupied cell is tested against its distinct neighbours (27, fewer where n_k < 3)
// and a pair (p, q) of bodies only once, from p < q. Cost linear in N. The cell must be at least
// 2 (2 max r + skin) long on every axis, so that a pair within reach has one nearest image (refused
// otherwise, at every update: a shrinking cell can fall below it). Drift of a periodic list: the
// bodies' displacements by minimum image (a body that re-entered at the other face has moved by
// its short way round) and the change of the lengths, |L - L(build)|, which moves each image
// x_b + k L by at most that for |k_j| <= 1: a pair left out at the build is still at distance
// >= r_a + r_b while drift_a + drift_b + |L - L(build)| <= skin, so update() rebuilds when some
// drift exceeds (skin - |L - L(build)|) / 2.
//
// Allocation: all work arrays are members and keep their capacity; once the body count and the
// number of pairs have settled, update() and rebuilds allocate nothing.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/periodic_cell.h"

namespace hertzmorph::engine {

struct BodyPair {
  std::uint32_t a = 0;  // a < b
  std::uint32_t b = 0;
  bool operator==(const BodyPair& o) const { return a == o.a && b == o.b; }
  bool operator!=(const BodyPair& o) const { return !(*this == o); }
  bool operator<(const BodyPair& o) const { return a < o.a || (a == o.a && b < o.b); }
};

class BroadPhase {
 public:
  static constexpr std::int64_t kMaxCellsPerAxis = std::int64_t(1) << 20;

  // skin in m, > 0: that skin. skin <= 0: 0.1 x the mean radius of the bodies, resolved at
  // each build. minimum_cell_size in m (0: none): a floor on h, for tests and tuning; the
  // pairs do not depend on it. Throws hertzmorph::InputError for a non-finite argument.
  explicit BroadPhase(double skin = 0.0, double minimum_cell_size = 0.0);

  // Rebuilds the list if it has never been built, after invalidate(), when the number of
  // bodies changed, or when some body drifted more than skin / 2 (see the invariant above).
  // Returns whether it rebuilt. Throws hertzmorph::InputError naming the body for a
  // non-finite position, a negative or non-finite radius, or mismatched sizes.
  bool update(const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& radii);
  // Rebuilds now, whatever the drift.
  void force_rebuild(const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& radii);
  // The same in a periodic cell (see above): positions in [0, L); also throws InputError naming the
  // cell's length that is shorter than 2 (2 max r + skin), or a body outside the cell. Switching
  // between the open and the periodic form rebuilds.
  bool update(const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& radii, const PeriodicCell& cell);
  void force_rebuild(const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& radii,
                     const PeriodicCell& cell);
  // The next update() rebuilds (e.g. after bodies were moved by hand or replaced).
  void invalidate() { valid_ = false; }
  bool valid() const { return valid_; }  // built, and not invalidated since

  // update()'s tests body by body, for a caller that makes them where it moves each body (on that
  // body's thread, with no serial pass over them all): drift_limit() for the bodies' count and cell
  // (nullptr: the open form), then moved() for every body. If no body moved, update() with those
  // positions, radii and cell would neither rebuild nor refuse, and need not be called; otherwise
  // call it (it rebuilds, or names the body it refuses).
  struct DriftLimit {
    bool usable = false;  // false: call update() (never built, the count or the form changed, the
                          // skin used up by the cell's change, or a cell update() refuses)
    double allowed = 0.0;  // m: the drift past which update() rebuilds
  };
  DriftLimit drift_limit(std::size_t bodies, const PeriodicCell* cell) const;
  // Whether body i, at x with radius r, fails update()'s tests: a non-finite position or radius, a
  // negative radius, a position outside the cell, or a drift beyond the limit.
  bool moved(const DriftLimit& limit, std::size_t i, const Eigen::Vector3d& x, double radius,
             const PeriodicCell* cell) const {
    if (!x.allFinite() || !(radius >= 0.0 && std::isfinite(radius))) return true;
    const double growth = radius - built_radii_[i];
    if (cell == nullptr) {
      const double d2 = (x - built_positions_[i]).squaredNorm();
      return growth > 0.0 ? std::sqrt(d2) + growth > limit.allowed : d2 > limit.allowed * limit.allowed;
    }
    for (int k = 0; k < 3; ++k)
      if (!(x[k] >= 0.0 && x[k] < cell->lengths[k])) return true;
    return minimum_image(*cell, x - built_positions_[i]).norm() + std::max(0.0, growth) > limit.allowed;
  }

  const std::vector<BodyPair>& pairs() const { return pairs_; }
  std::uint64_t rebuilds() const { return rebuilds_; }
  double skin() const { return skin_; }             // m, of the last build
  double cell_size() const { return cell_size_; }   // m, of the last build
  std::size_t occupied_cells() const { return cells_.size(); }
  std::size_t memory_bytes() const;                 // capacity of all work arrays

 private:
  struct Keyed {
    std::uint64_t key;
    std::uint32_t body;
  };
  struct Cell {
    std::uint64_t key;
    std::uint32_t begin, end;  // range in sorted_
  };

  void check(const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& radii) const;
  void rebuild(const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& radii);
  void check_cell(const std::vector<Eigen::Vector3d>& positions, const PeriodicCell& cell) const;
  void check_cell_length(const PeriodicCell& cell, double max_radius, double skin) const;
  void rebuild_periodic(const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& radii,
                        const PeriodicCell& cell);
  void sort_bodies(int key_bits);
  void sort_pairs(std::size_t bodies);

  double requested_skin_;
  double minimum_cell_size_;
  double skin_ = 0.0;
  double cell_size_ = 0.0;
  bool valid_ = false;
  std::uint64_t rebuilds_ = 0;
  bool periodic_ = false;      // the last build was in a periodic cell
  PeriodicCell built_cell_;    // that cell, as of the build
  double max_radius_ = 0.0;    // m, of the last build

  std::vector<Eigen::Vector3d> built_positions_;
  std::vector<double> built_radii_;
  std::vector<Keyed> sorted_, scratch_;
  std::vector<Cell> cells_;
  std::vector<BodyPair> pairs_, pair_scratch_;
  std::vector<std::uint32_t> counts_;
  std::vector<std::uint32_t> cell_start_, cell_bodies_, body_cell_;  // periodic grid: bodies by cell
};

}  // namespace hertzmorph::engine
