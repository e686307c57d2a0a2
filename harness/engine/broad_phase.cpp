#include "engine/broad_phase.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "hertzmorph/input_error.h"

namespace hertzmorph::engine {
namespace {

// The pair predicate, the only place it is written: |x_b - x_a|^2 < (r_a + r_b + skin)^2 with
// a < b, so that a brute-force check computing the same expression gets the same set.
inline bool within_reach(const Eigen::Vector3d& xa, const Eigen::Vector3d& xb, double ra, double rb, double skin) {
  const double reach = ra + rb + skin;
  return (xb - xa).squaredNorm() < reach * reach;
}

int bit_width(std::uint64_t v) {
  int bits = 0;
  while (v != 0) {
    ++bits;
    v >>= 1;
  }
  return bits;
}

}  // namespace

BroadPhase::BroadPhase(double skin, double minimum_cell_size)
    : requested_skin_(require("broad-phase skin", skin, any_finite("m"))),
      minimum_cell_size_(require("broad-phase minimum cell size", minimum_cell_size, non_negative("m"))) {}

std::size_t BroadPhase::memory_bytes() const {
  return built_positions_.capacity() * sizeof(Eigen::Vector3d) + built_radii_.capacity() * sizeof(double) +
         (sorted_.capacity() + scratch_.capacity()) * sizeof(Keyed) + cells_.capacity() * sizeof(Cell) +
         (pairs_.capacity() + pair_scratch_.capacity()) * sizeof(BodyPair) +
         (counts_.capacity() + cell_start_.capacity() + cell_bodies_.capacity() + body_cell_.capacity()) *
             sizeof(std::uint32_t);
}

void BroadPhase::check(const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& radii) const {
  if (positions.size() != radii.size())
    throw InputError(fmt::format("broad phase: {} positions but {} radii", positions.size(), radii.size()));
  if (positions.size() > std::numeric_limits<std::uint32_t>::max())
    throw InputError(fmt::format("broad phase: {} bodies; at most 2^32 - 1", positions.size()));
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const Eigen::Vector3d& x = positions[i];
    if (!x.allFinite())
      throw InputError(fmt::format("broad phase: body {} has a non-finite position ({}, {}, {})", i, x.x(), x.y(), x.z()));
    if (!(radii[i] >= 0.0 && std::isfinite(radii[i])))
      throw InputError(fmt::format("broad phase: body {} has bounding radius {}; valid range is [0, inf) m", i, radii[i]));
  }
}

bool BroadPhase::update(const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& radii) {
  check(positions, radii);
  const std::size_t n = positions.size();
  bool stale = !valid_ || n != built_positions_.size() || periodic_;
  // Drift of body i: |x_i - x_i(build)| + max(0, r_i - r_i(build)); stale once one exceeds skin/2
  // (moved(), which the checks above leave with the drift alone to test).
  const DriftLimit limit{true, 0.5 * skin_};
  for (std::size_t i = 0; i < n && !stale; ++i) stale = moved(limit, i, positions[i], radii[i], nullptr);
  if (stale) rebuild(positions, radii);
  return stale;
}

void BroadPhase::force_rebuild(const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& radii) {
  check(positions, radii);
  rebuild(positions, radii);
}

void BroadPhase::rebuild(const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& radii) {
  const std::size_t n = positions.size();
  built_positions_.assign(positions.begin(), positions.end());
  built_radii_.assign(radii.begin(), radii.end());
  pairs_.clear();
  cells_.clear();
  sorted_.clear();
  valid_ = true;
  periodic_ = false;
  ++rebuilds_;

  double max_radius = 0.0, sum_radius = 0.0;
  Eigen::Vector3d low = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d high = -low;
  for (std::size_t i = 0; i < n; ++i) {
    max_radius = std::max(max_radius, radii[i]);
    sum_radius += radii[i];
    low = low.cwiseMin(positions[i]);
    high = high.cwiseMax(positions[i]);
  }
  skin_ = requested_skin_ > 0.0 ? requested_skin_ : n > 0 ? 0.1 * sum_radius / double(n) : 0.0;
  // h >= the longest reach, with a relative margin so that rounding in the cell coordinates
  // cannot put two bodies closer than the reach two cells apart.
  double h = std::max((2.0 * max_radius + skin_) * (1.0 + 1e-9), minimum_cell_size_);
  if (n > 0) {
    const double extent = (high - low).maxCoeff();
    h = std::max(h, extent / double(kMaxCellsPerAxis - 1));
  }
  if (!(h > 0.0) || !std::isfinite(h)) h = 1.0;  // all radii and the skin zero: no pair can be within reach
  cell_size_ = h;
  max_radius_ = max_radius;
  if (n < 2) return;

  // Cell coordinates c_k = floor((x_k - low_k) / h) in [0, n_k), stored shifted by one in a
  // mixed radix of stride n_k + 2, so the neighbours of every occupied cell have valid keys
  // without wrapping into another row. The coordinate is monotone in x, so the body at high
  // has the largest one and n_k is exact.
  std::array<std::uint64_t, 3> stride{};
  for (int k = 0; k < 3; ++k) stride[k] = std::uint64_t(std::floor((high[k] - low[k]) / h)) + 3;
  const std::uint64_t sx = stride[0], sxy = stride[0] * stride[1];
  for (std::size_t i = 0; i < n; ++i) {
    std::array<std::uint64_t, 3> c{};
    for (int k = 0; k < 3; ++k) c[k] = std::uint64_t(std::floor((positions[i][k] - low[k]) / h)) + 1;
    sorted_.push_back({c[0] + sx * c[1] + sxy * c[2], std::uint32_t(i)});
  }
  sort_bodies(bit_width(sxy * stride[2] - 1));

  for (std::uint32_t s = 0; s < n;) {
    std::uint32_t e = s + 1;
    while (e < n && sorted_[e].key == sorted_[s].key) ++e;
    cells_.push_back({sorted_[s].key, s, e});
    s = e;
  }

  // The 13 upper neighbours of a cell as 5 key ranges [key + lowest, key + highest]: (dx, dy, dz)
  // = (1, 0, 0), and dx = -1..1 in the rows (dy, dz) = (1, 0), (-1, 1), (0, 1), (1, 1) (strides
  // >= 3, so every offset is positive). Cells are visited in increasing key order, so each
  // range's first cell only moves forward: one pointer per range.
  const std::array<std::uint64_t, 5> lowest{1, sx - 1, sxy - sx - 1, sxy - 1, sxy + sx - 1};
  const std::array<std::uint64_t, 5> highest{1, sx + 1, sxy - sx + 1, sxy + 1, sxy + sx + 1};
  std::array<std::size_t, 5> next{};
  const double skin = skin_;
  auto test = [&](std::uint32_t p, std::uint32_t q) {
    const std::uint32_t a = std::min(p, q), b = std::max(p, q);
    if (within_reach(positions[a], positions[b], radii[a], radii[b], skin)) pairs_.push_back({a, b});
  };
  const std::size_t cell_count = cells_.size();
  for (std::size_t c = 0; c < cell_count; ++c) {
    const Cell& cell = cells_[c];
    for (std::uint32_t s = cell.begin; s < cell.end; ++s)
      for (std::uint32_t t = s + 1; t < cell.end; ++t) test(sorted_[s].body, sorted_[t].body);
    for (int r = 0; r < 5; ++r) {
      const std::uint64_t first = cell.key + lowest[r], last = cell.key + highest[r];
      std::size_t& q = next[r];
      while (q < cell_count && cells_[q].key < first) ++q;
      for (std::size_t o = q; o < cell_count && cells_[o].key <= last; ++o) {
        const Cell& other = cells_[o];
        for (std::uint32_t s = cell.begin; s < cell.end; ++s)
          for (std::uint32_t t = other.begin; t < other.end; ++t) test(sorted_[s].body, sorted_[t].body);
      }
    }
  }
  sort_pairs(n);
}

// ---- Periodic cell (see the header): minimum-image distances on a dense wrapping grid. ----

void BroadPhase::check_cell(const std::vector<Eigen::Vector3d>& positions, const PeriodicCell& cell) const {
  check_periodic_cell(cell);
  for (std::size_t i = 0; i < positions.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (!(positions[i][k] >= 0.0 && positions[i][k] < cell.lengths[k]))
        throw InputError(fmt::format("broad phase: body {} is outside the periodic cell: component {} = {} m; valid "
                                     "range is [0, {}) m", i, k, positions[i][k], cell.lengths[k]));
}

// Every length at least twice the longest reach, 2 (2 max r + skin): a pair within reach then has
// a single nearest image, and the grid at least two cells per axis.
void BroadPhase::check_cell_length(const PeriodicCell& cell, double max_radius, double skin) const {
  static constexpr const char* kAxis[3] = {"x", "y", "z"};
  const double shortest = 2.0 * (2.0 * max_radius + skin);
  for (int k = 0; k < 3; ++k)
    if (!(cell.lengths[k] >= shortest))
      throw InputError(fmt::format("periodic cell length L_{} = {} m is shorter than 2 x (2 x the largest radius {} m "
                                   "(bounding radius + its share of the detection margin) + skin {} m); valid range "
                                   "is [{}, inf) m", kAxis[k],
                                   format_number(cell.lengths[k]), format_number(max_radius), format_number(skin),
                                   format_number(shortest)));
}

BroadPhase::DriftLimit BroadPhase::drift_limit(std::size_t bodies, const PeriodicCell* cell) const {
  DriftLimit limit;
  if (!valid_ || bodies != built_positions_.size() || periodic_ != (cell != nullptr)) return limit;
  if (cell == nullptr) {
    limit.allowed = 0.5 * skin_;  // update(): skin / 2
  } else {
    // update()'s checks of the cell itself: one it refuses goes to update(), which names it.
    try {
      check_periodic_cell(*cell);
      check_cell_length(*cell, max_radius_, skin_);
    } catch (const InputError&) {
      return limit;
    }
    limit.allowed = 0.5 * (skin_ - (cell->lengths - built_cell_.lengths).norm());
    if (!(limit.allowed > 0.0)) return limit;
  }
  limit.usable = true;
  return limit;
}

bool BroadPhase::update(const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& radii,
                        const PeriodicCell& cell) {
  check(positions, radii);
  check_cell(positions, cell);
  const std::size_t n = positions.size();
  bool stale = !valid_ || n != built_positions_.size() || !periodic_;
  if (!stale) check_cell_length(cell, max_radius_, skin_);  // the cell may have shrunk since the build
  // Drift of body i: |min_image(x_i - x_i(build))| + max(0, r_i - r_i(build)); stale once one
  // exceeds (skin - |L - L(build)|) / 2.
  // (moved(), as above.)
  const DriftLimit limit{true, stale ? 0.0 : 0.5 * (skin_ - (cell.lengths - built_cell_.lengths).norm())};
  stale = stale || !(limit.allowed > 0.0);
  for (std::size_t i = 0; i < n && !stale; ++i) stale = moved(limit, i, positions[i], radii[i], &cell);
  if (stale) rebuild_periodic(positions, radii, cell);
  return stale;
}

void BroadPhase::force_rebuild(const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& radii,
                               const PeriodicCell& cell) {
  check(positions, radii);
  check_cell(positions, cell);
  rebuild_periodic(positions, radii, cell);
}

void BroadPhase::rebuild_periodic(const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& radii,
                                  const PeriodicCell& cell) {
  const std::size_t n = positions.size();
  double max_radius = 0.0, sum_radius = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    max_radius = std::max(max_radius, radii[i]);
    sum_radius += radii[i];
  }
  const double skin = requested_skin_ > 0.0 ? requested_skin_ : n > 0 ? 0.1 * sum_radius / double(n) : 0.0;
  check_cell_length(cell, max_radius, skin);  // before anything changes: a refused cell leaves the list as it was
  built_positions_.assign(positions.begin(), positions.end());
  built_radii_.assign(radii.begin(), radii.end());
  built_cell_ = cell;
  pairs_.clear();
  cells_.clear();
  sorted_.clear();
  valid_ = true;
  periodic_ = true;
  ++rebuilds_;
  skin_ = skin;
  max_radius_ = max_radius;

  // Cells of side h_k = L_k / n_k >= the longest reach (with the open grid's rounding margin): two
  // bodies within reach by minimum image lie in the same or cyclically adjacent cells.
  const double reach = std::max((2.0 * max_radius + skin) * (1.0 + 1e-9), minimum_cell_size_);
  std::array<double, 3> count{};
  for (int k = 0; k < 3; ++k)
    count[k] = std::clamp(std::floor(cell.lengths[k] / reach), 1.0, double(kMaxCellsPerAxis));
  const double limit = 4.0 * double(n) + 64.0;  // at most this many cells: memory and time O(N)
  const double total = count[0] * count[1] * count[2];
  if (total > limit)
    for (double& c : count) c = std::max(1.0, std::floor(c * std::cbrt(limit / total)));
  std::array<std::uint32_t, 3> cells{};
  for (int k = 0; k < 3; ++k) cells[k] = static_cast<std::uint32_t>(count[k]);
  cell_size_ = std::min({cell.lengths[0] / count[0], cell.lengths[1] / count[1], cell.lengths[2] / count[2]});
  if (n < 2) return;

  // Bodies by cell (counting sort: bodies of a cell in index order).
  const std::size_t cell_count = std::size_t(cells[0]) * cells[1] * cells[2];
  body_cell_.resize(n);
  cell_start_.assign(cell_count + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    std::array<std::uint32_t, 3> c{};
    for (int k = 0; k < 3; ++k) {
      const double index = std::floor(positions[i][k] / (cell.lengths[k] / count[k]));
      c[k] = static_cast<std::uint32_t>(std::clamp(index, 0.0, count[k] - 1.0));  // x < L, but x / h rounds
    }
    body_cell_[i] = c[0] + cells[0] * (c[1] + cells[1] * c[2]);
    ++cell_start_[body_cell_[i] + 1];
  }
  for (std::size_t c = 0; c < cell_count; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_bodies_.resize(n);
  counts_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::uint32_t i = 0; i < n; ++i) cell_bodies_[counts_[body_cell_[i]]++] = i;

  // Distinct neighbour offsets per axis: -1, 0, 1 with three cells or more; 0, 1 with two (both
  // neighbours are the other cell); 0 with one.
  std::array<std::array<std::uint32_t, 3>, 3> offsets{};
  std::array<int, 3> offset_count{};
  for (int k = 0; k < 3; ++k) {
    const std::uint32_t m = cells[k];
    offset_count[k] = m >= 3 ? 3 : static_cast<int>(m);
    offsets[k] = m >= 3 ? std::array<std::uint32_t, 3>{m - 1, 0, 1} : std::array<std::uint32_t, 3>{0, 1, 0};
  }
  auto test = [&](std::uint32_t a, std::uint32_t b) {  // a < b
    const double r = radii[a] + radii[b] + skin;
    if (minimum_image(cell, positions[b] - positions[a]).squaredNorm() < r * r) pairs_.push_back({a, b});
  };
  for (std::uint32_t cz = 0; cz < cells[2]; ++cz)
    for (std::uint32_t cy = 0; cy < cells[1]; ++cy)
      for (std::uint32_t cx = 0; cx < cells[0]; ++cx) {
        const std::uint32_t here = cx + cells[0] * (cy + cells[1] * cz);
        if (cell_start_[here] == cell_start_[here + 1]) continue;
        for (int oz = 0; oz < offset_count[2]; ++oz)
          for (int oy = 0; oy < offset_count[1]; ++oy)
            for (int ox = 0; ox < offset_count[0]; ++ox) {
              const std::uint32_t there = (cx + offsets[0][ox]) % cells[0] +
                                          cells[0] * ((cy + offsets[1][oy]) % cells[1] +
                                                      cells[1] * ((cz + offsets[2][oz]) % cells[2]));
              for (std::uint32_t s = cell_start_[here]; s < cell_start_[here + 1]; ++s)
                for (std::uint32_t t = cell_start_[there]; t < cell_start_[there + 1]; ++t)
                  if (cell_bodies_[s] < cell_bodies_[t]) test(cell_bodies_[s], cell_bodies_[t]);
            }
      }
  sort_pairs(n);
}

// Stable LSD radix sort of sorted_ by key, 8 bits a pass over the bits that can be set; passes
// where every key has the same digit are skipped. Stable, so bodies in a cell stay in index order.
void BroadPhase::sort_bodies(int key_bits) {
  const std::size_t n = sorted_.size();
  scratch_.resize(n);
  for (int shift = 0; shift < key_bits; shift += 8) {
    std::array<std::uint32_t, 257> count{};
    for (const Keyed& k : sorted_) ++count[((k.key >> shift) & 0xFFu) + 1];
    if (*std::max_element(count.begin(), count.end()) == n) continue;
    for (int d = 0; d < 256; ++d) count[d + 1] += count[d];
    for (const Keyed& k : sorted_) scratch_[count[(k.key >> shift) & 0xFFu]++] = k;
    sorted_.swap(scratch_);
  }
}

// Two stable counting sorts, by b then by a: pairs_ ends sorted by (a, b). Linear in N + pairs.
void BroadPhase::sort_pairs(std::size_t bodies) {
  pair_scratch_.resize(pairs_.size());
  counts_.assign(bodies + 1, 0);
  for (const BodyPair& p : pairs_) ++counts_[p.b + 1];
  for (std::size_t i = 0; i < bodies; ++i) counts_[i + 1] += counts_[i];
  for (const BodyPair& p : pairs_) pair_scratch_[counts_[p.b]++] = p;
  std::fill(counts_.begin(), counts_.end(), 0);
  for (const BodyPair& p : pair_scratch_) ++counts_[p.a + 1];
  for (std::size_t i = 0; i < bodies; ++i) counts_[i + 1] += counts_[i];
  for (const BodyPair& p : pair_scratch_) pairs_[counts_[p.a]++] = p;
}

}  // namespace hertzmorph::engine
