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
         counts_.capacity() * sizeof(std::uint32_t);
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
  bool stale = !valid_ || n != built_positions_.size();
  // Drift of body i: |x_i - x_i(build)| + max(0, r_i - r_i(build)); stale once one exceeds skin/2.
  const double half = 0.5 * skin_;
  for (std::size_t i = 0; i < n && !stale; ++i) {
    const double d2 = (positions[i] - built_positions_[i]).squaredNorm();
    const double growth = radii[i] - built_radii_[i];
    stale = growth > 0.0 ? std::sqrt(d2) + growth > half : d2 > half * half;
  }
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
