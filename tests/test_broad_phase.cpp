// The broad phase (cell grid + Verlet skin) against brute force and hand-made configurations.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "engine/broad_phase.h"
#include "hertzmorph/input_error.h"

using hertzmorph::InputError;
using hertzmorph::engine::BodyPair;
using hertzmorph::engine::BroadPhase;

namespace {

struct Cloud {
  std::vector<Eigen::Vector3d> x;
  std::vector<double> r;
};

// n bodies uniform in a cube of side `box` starting at `corner`, radii uniform in [r_lo, r_hi].
Cloud random_cloud(std::mt19937& rng, std::size_t n, double box, double r_lo = 1e-3, double r_hi = 3e-3,
                   const Eigen::Vector3d& corner = Eigen::Vector3d::Zero()) {
  std::uniform_real_distribution<double> u(0.0, 1.0), radius(r_lo, r_hi);
  Cloud c;
  for (std::size_t i = 0; i < n; ++i) {
    c.x.push_back(corner + box * Eigen::Vector3d(u(rng), u(rng), u(rng)));
    c.r.push_back(radius(rng));
  }
  return c;
}

// O(N^2), the definition: |x_j - x_i|^2 < (r_i + r_j + skin)^2 (squared, as documented).
std::vector<BodyPair> brute_force(const Cloud& c, double skin) {
  std::vector<BodyPair> out;
  for (std::uint32_t i = 0; i < c.x.size(); ++i)
    for (std::uint32_t j = i + 1; j < c.x.size(); ++j) {
      const double reach = c.r[i] + c.r[j] + skin;
      if ((c.x[j] - c.x[i]).squaredNorm() < reach * reach) out.push_back({i, j});
    }
  return out;
}

// "" when equal, otherwise the sizes and the first difference (keeps failure messages short).
std::string difference(const std::vector<BodyPair>& got, const std::vector<BodyPair>& expected) {
  if (got == expected) return "";
  std::ostringstream out;
  out << got.size() << " pairs, expected " << expected.size();
  for (std::size_t k = 0; k < std::min(got.size(), expected.size()); ++k)
    if (got[k] != expected[k]) {
      out << "; first difference at " << k << ": (" << got[k].a << ", " << got[k].b << ") instead of ("
          << expected[k].a << ", " << expected[k].b << ")";
      break;
    }
  return out.str();
}

bool listed(const std::vector<BodyPair>& pairs, BodyPair p) {
  return std::binary_search(pairs.begin(), pairs.end(), p);
}

bool strictly_sorted(const std::vector<BodyPair>& pairs) {
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (pairs[k].a >= pairs[k].b) return false;
    if (k > 0 && !(pairs[k - 1] < pairs[k])) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("broad phase: three bodies on a line give exactly the expected pairs", "[broad_phase]") {
  // Radii 0.5 m, centres at x = 0, 2.5, 6 (and body 3 at 2 on the y axis); all values exact in binary.
  Cloud c;
  c.x = {{0, 0, 0}, {2.5, 0, 0}, {6, 0, 0}};
  c.r = {0.5, 0.5, 0.5};
  {
    BroadPhase bp(1.0);  // reach 2: no pair (2.5, 3.5, 6 apart)
    REQUIRE(bp.update(c.x, c.r));
    CHECK(bp.pairs().empty());
  }
  {
    BroadPhase bp(2.0);  // reach 3: only (0, 1)
    bp.update(c.x, c.r);
    CHECK(difference(bp.pairs(), std::vector<BodyPair>{{0, 1}}) == "");
  }
  {
    BroadPhase bp(2.75);  // reach 3.75: (0, 1) and (1, 2)
    bp.update(c.x, c.r);
    CHECK(difference(bp.pairs(), std::vector<BodyPair>{{0, 1}, {1, 2}}) == "");
  }
  {
    // Body 2 much larger: r = 4, reach to body 0 = 0.5 + 4 + 1 = 5.5 < 6; to body 1 = 5.5 > 3.5.
    Cloud big = c;
    big.r[2] = 4.0;
    BroadPhase bp(1.0);
    bp.update(big.x, big.r);
    CHECK(difference(bp.pairs(), std::vector<BodyPair>{{1, 2}}) == "");
    big.r[2] = 4.5;  // grew by 0.5 = skin/2 with no motion: still within the invariant, no rebuild
    CHECK_FALSE(bp.update(big.x, big.r));
    big.r[2] = 4.75;  // grew by 0.75 > skin/2: rebuild; now reach to body 0 is 6.25 > 6
    CHECK(bp.update(big.x, big.r));
    CHECK(difference(bp.pairs(), std::vector<BodyPair>{{0, 2}, {1, 2}}) == "");
  }
  {
    // Exactly at the reach is out (strict <): centres 2 apart, radii 0.5, skin 1.
    Cloud touch;
    touch.x = {{0, 0, 0}, {0, 0, 2}, {0, 0, 1.875}};
    touch.r = {0.5, 0.5, 0.0};
    BroadPhase bp(1.0);
    bp.update(touch.x, touch.r);
    // (0,1): 2 vs 2, out; (0,2): 1.875 vs 1.5, out; (1,2): 0.125 vs 1.5, in.
    CHECK(difference(bp.pairs(), std::vector<BodyPair>{{1, 2}}) == "");
  }
}

TEST_CASE("broad phase: the pair list equals brute force for random mixed radii", "[broad_phase]") {
  for (unsigned seed : {1u, 2u, 3u}) {
    std::mt19937 rng(seed);
    // 1500 bodies, radii 1-3 mm, in a 6 cm box: about 7 neighbours each within the skin.
    const Cloud c = random_cloud(rng, 1500, 0.06);
    for (double skin : {2e-4, 1e-3, 5e-3}) {
      BroadPhase bp(skin);
      REQUIRE(bp.update(c.x, c.r));
      const std::vector<BodyPair> expected = brute_force(c, skin);
      REQUIRE(expected.size() > 1000);
      CHECK(difference(bp.pairs(), expected) == "");
      CHECK(bp.rebuilds() == 1);
      CHECK(bp.cell_size() >= 2.0 * 3e-3 * 0.99 + skin);
    }
  }
  SECTION("the default skin is 0.1 x the mean radius") {
    std::mt19937 rng(7);
    const Cloud c = random_cloud(rng, 800, 0.05);
    BroadPhase bp(0.0);
    bp.update(c.x, c.r);
    double mean = 0.0;
    for (double r : c.r) mean += r / double(c.r.size());
    CHECK(bp.skin() == Approx(0.1 * mean).epsilon(1e-12));
    CHECK(difference(bp.pairs(), brute_force(c, bp.skin())) == "");
  }
  SECTION("dense packing: many bodies per cell") {
    std::mt19937 rng(11);
    const Cloud c = random_cloud(rng, 1500, 0.015, 1e-4, 3e-3);  // mostly tiny radii, one cell ~ 6 mm
    BroadPhase bp(5e-4);
    bp.update(c.x, c.r);
    CHECK(difference(bp.pairs(), brute_force(c, 5e-4)) == "");
  }
}

TEST_CASE("broad phase: no rebuild while drift < skin/2, the old list covers every overlap", "[broad_phase]") {
  std::mt19937 rng(42);
  Cloud c = random_cloud(rng, 2000, 0.07);
  const double skin = 1e-3;
  BroadPhase bp(skin);
  REQUIRE(bp.update(c.x, c.r));
  const std::vector<BodyPair> built = bp.pairs();
  const Cloud at_build = c;
  const std::vector<BodyPair> overlapping_at_build = brute_force(c, 0.0);

  // Random directions, lengths up to 0.998 x skin/2.
  std::normal_distribution<double> g(0.0, 1.0);
  const double largest = 0.499 * skin;  // just under skin/2
  std::uniform_real_distribution<double> u(0.0, largest);
  for (Eigen::Vector3d& x : c.x) {
    const Eigen::Vector3d d(g(rng), g(rng), g(rng));
    x += d.normalized() * u(rng);
  }
  CHECK_FALSE(bp.update(c.x, c.r));
  CHECK(bp.rebuilds() == 1);
  CHECK(difference(bp.pairs(), built) == "");
  std::size_t new_overlaps = 0;
  for (const BodyPair& p : brute_force(c, 0.0)) {
    CHECK(listed(bp.pairs(), p));
    if (!listed(overlapping_at_build, p)) ++new_overlaps;
  }
  CHECK(new_overlaps > 0);  // the skin did some work: pairs that came into overlap since the build
  // More generally every pair within r_i + r_j + skin - 2 x (largest drift) is listed.
  for (const BodyPair& p : brute_force(c, skin - 2.0 * largest)) CHECK(listed(bp.pairs(), p));

  SECTION("one body moving more than skin/2 rebuilds") {
    c.x[1234] = at_build.x[1234] + Eigen::Vector3d(0.0, 0.501 * skin, 0.0);
    CHECK(bp.update(c.x, c.r));
    CHECK(bp.rebuilds() == 2);
    CHECK(difference(bp.pairs(), brute_force(c, skin)) == "");
    CHECK_FALSE(bp.update(c.x, c.r));  // nothing moved since
    CHECK(bp.rebuilds() == 2);
  }
  SECTION("many small steps accumulate: rebuilds exactly when the drift passes skin/2") {
    // Body 0 walks in +x in steps of skin/10: no rebuild for 4 steps (0.4 skin), one after the
    // 6th (0.6 skin > skin/2; the 5th, at skin/2 up to rounding, is not checked).
    c.x[0] = at_build.x[0];
    for (int step = 1; step <= 4; ++step) {
      c.x[0].x() += 0.1 * skin;
      CHECK_FALSE(bp.update(c.x, c.r));
    }
    c.x[0].x() += 0.2 * skin;
    CHECK(bp.update(c.x, c.r));
    CHECK(bp.rebuilds() == 2);
    CHECK(difference(bp.pairs(), brute_force(c, skin)) == "");
  }
  SECTION("force_rebuild, invalidate and a changed body count rebuild") {
    bp.force_rebuild(c.x, c.r);
    CHECK(bp.rebuilds() == 2);
    CHECK(difference(bp.pairs(), brute_force(c, skin)) == "");
    bp.invalidate();
    CHECK(bp.update(c.x, c.r));
    CHECK(bp.rebuilds() == 3);
    c.x.pop_back();
    c.r.pop_back();
    CHECK(bp.update(c.x, c.r));
    CHECK(difference(bp.pairs(), brute_force(c, skin)) == "");
  }
}

TEST_CASE("broad phase: two clusters 1e3 m apart need no large grid", "[broad_phase]") {
  std::mt19937 rng(5);
  Cloud c = random_cloud(rng, 600, 0.03);
  const Cloud far = random_cloud(rng, 600, 0.03, 1e-3, 3e-3, Eigen::Vector3d(1e3, -1e3, 1e3));
  c.x.insert(c.x.end(), far.x.begin(), far.x.end());
  c.r.insert(c.r.end(), far.r.begin(), far.r.end());
  const double skin = 1e-3;
  BroadPhase bp(skin);
  bp.update(c.x, c.r);
  CHECK(difference(bp.pairs(), brute_force(c, skin)) == "");
  CHECK(bp.occupied_cells() <= c.x.size());
  CHECK(bp.memory_bytes() < 1000000);  // a dense grid would have ~ (1e3 / 7e-3)^3 = 3e15 cells
  for (const BodyPair& p : bp.pairs()) CHECK((p.a < 600) == (p.b < 600));

  SECTION("an extent beyond 2^20 cells per axis coarsens the grid but keeps the pairs") {
    Cloud huge = c;
    huge.x.push_back(Eigen::Vector3d(1e7, 1e7, -1e7));
    huge.r.push_back(1e-3);
    huge.x.push_back(Eigen::Vector3d(1e7 + 1e-3, 1e7, -1e7));
    huge.r.push_back(2e-3);
    BroadPhase wide(skin);
    wide.update(huge.x, huge.r);
    CHECK(wide.cell_size() > 1.0);
    CHECK(difference(wide.pairs(), brute_force(huge, skin)) == "");
    CHECK(listed(wide.pairs(), {1200, 1201}));
    CHECK(wide.memory_bytes() < 1000000);
  }
}

TEST_CASE("broad phase: the order is sorted by (a, b) and independent of the grid", "[broad_phase]") {
  std::mt19937 rng(99);
  const Cloud c = random_cloud(rng, 1200, 0.05);
  const double skin = 1e-3;
  BroadPhase fine(skin);
  fine.update(c.x, c.r);
  REQUIRE(fine.pairs().size() > 500);
  CHECK(strictly_sorted(fine.pairs()));
  // Coarser grids bin the bodies differently (down to a single cell): the same list, same order.
  for (double h : {0.0123, 0.031, 1.0}) {
    BroadPhase coarse(skin, h);
    coarse.update(c.x, c.r);
    CHECK(coarse.cell_size() == Approx(h));
    CHECK(difference(coarse.pairs(), fine.pairs()) == "");
  }
  // Rebuilding the same input gives the same list.
  std::vector<BodyPair> first = fine.pairs();
  fine.force_rebuild(c.x, c.r);
  CHECK(difference(fine.pairs(), first) == "");
}

TEST_CASE("broad phase: few bodies and degenerate inputs", "[broad_phase]") {
  BroadPhase bp(1e-3);
  std::vector<Eigen::Vector3d> x;
  std::vector<double> r;
  CHECK(bp.update(x, r));
  CHECK(bp.pairs().empty());
  x.push_back(Eigen::Vector3d::Zero());
  r.push_back(1e-3);
  CHECK(bp.update(x, r));
  CHECK(bp.pairs().empty());
  x.push_back(Eigen::Vector3d::Zero());  // two coincident bodies
  r.push_back(1e-3);
  CHECK(bp.update(x, r));
  CHECK(difference(bp.pairs(), std::vector<BodyPair>{{0, 1}}) == "");
  // Zero radii and the default skin: skin 0, nothing within reach, even coincident bodies.
  BroadPhase zero(0.0);
  zero.update(x, std::vector<double>{0.0, 0.0});
  CHECK(zero.skin() == 0.0);
  CHECK(zero.pairs().empty());
}

TEST_CASE("broad phase: bad input is refused, naming the body", "[broad_phase]") {
  std::vector<Eigen::Vector3d> x{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  std::vector<double> r{0.5, 0.5, 0.5};
  BroadPhase bp(0.1);
  x[2].y() = std::nan("");
  CHECK_THROWS_WITH(bp.update(x, r), Catch::Contains("body 2") && Catch::Contains("non-finite position"));
  CHECK_THROWS_AS(bp.update(x, r), InputError);
  bp.update({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, r);
  // A NaN must be caught between rebuilds too (a NaN drift compares false).
  x[2] = {2, 0, 0};
  x[1].z() = INFINITY;
  CHECK_THROWS_WITH(bp.update(x, r), Catch::Contains("body 1"));
  x[1] = {1, 0, 0};
  r[0] = -1.0;
  CHECK_THROWS_WITH(bp.update(x, r), Catch::Contains("body 0") && Catch::Contains("bounding radius"));
  r[0] = 0.5;
  r.pop_back();
  CHECK_THROWS_AS(bp.update(x, r), InputError);
  CHECK_THROWS_AS(BroadPhase(std::nan("")), InputError);
  CHECK_THROWS_AS(BroadPhase(0.1, -1.0), InputError);
}

// The drift tests body by body (what the scene's kick-drift loop runs instead of a serial pass):
// each body against the hand-worked limit, skin / 2 in the open form, (skin - |L - L(build)|) / 2
// in a periodic cell; a body failing them is exactly one that makes update() rebuild or refuse.
TEST_CASE("broad phase: the body-by-body drift tests agree with update()", "[broad_phase]") {
  using hertzmorph::engine::PeriodicCell;
  const double skin = 1e-3, r = 2e-3;
  const std::vector<double> radii(4, r);
  std::vector<Eigen::Vector3d> x = {{0.01, 0.01, 0.01}, {0.02, 0.01, 0.01}, {0.01, 0.02, 0.01}, {0.03, 0.03, 0.03}};
  SECTION("open form") {
    BroadPhase bp(skin);
    CHECK_FALSE(bp.drift_limit(4, nullptr).usable);  // never built: update() must run
    REQUIRE(bp.update(x, radii));
    const BroadPhase::DriftLimit limit = bp.drift_limit(4, nullptr);
    REQUIRE(limit.usable);
    CHECK(limit.allowed == 0.5e-3);
    CHECK_FALSE(bp.drift_limit(3, nullptr).usable);  // another body count
    PeriodicCell cell;
    cell.lengths = Eigen::Vector3d::Constant(0.05);
    CHECK_FALSE(bp.drift_limit(4, &cell).usable);  // another form
    CHECK_FALSE(bp.moved(limit, 1, x[1] + Eigen::Vector3d(0.49e-3, 0.0, 0.0), r, nullptr));
    CHECK(bp.moved(limit, 1, x[1] + Eigen::Vector3d(0.0, -0.51e-3, 0.0), r, nullptr));
    // A radius grown by 0.2 mm uses that much of the half skin: 0.29 mm of travel passes, 0.31 not.
    CHECK_FALSE(bp.moved(limit, 2, x[2] + Eigen::Vector3d(0.29e-3, 0.0, 0.0), r + 0.2e-3, nullptr));
    CHECK(bp.moved(limit, 2, x[2] + Eigen::Vector3d(0.31e-3, 0.0, 0.0), r + 0.2e-3, nullptr));
    CHECK(bp.moved(limit, 0, Eigen::Vector3d(std::nan(""), 0.01, 0.01), r, nullptr));
    CHECK(bp.moved(limit, 0, x[0], -1.0, nullptr));
    // update() on the same moves: no rebuild for the first, a rebuild for the second.
    x[1].x() += 0.49e-3;
    CHECK_FALSE(bp.update(x, radii));
    x[1].y() -= 0.51e-3;  // 0.71 mm from where it was built
    CHECK(bp.moved(bp.drift_limit(4, nullptr), 1, x[1], r, nullptr));
    CHECK(bp.update(x, radii));
    CHECK_FALSE(bp.moved(bp.drift_limit(4, nullptr), 1, x[1], r, nullptr));  // built from here now
    bp.invalidate();
    CHECK_FALSE(bp.valid());
    CHECK_FALSE(bp.drift_limit(4, nullptr).usable);
  }
  SECTION("periodic cell") {
    PeriodicCell cell;
    cell.lengths = Eigen::Vector3d::Constant(0.05);
    BroadPhase bp(skin);
    x[3] = Eigen::Vector3d(0.0499, 0.03, 0.03);  // by the +x face
    REQUIRE(bp.update(x, radii, cell));
    CHECK_FALSE(bp.drift_limit(4, nullptr).usable);
    BroadPhase::DriftLimit limit = bp.drift_limit(4, &cell);
    REQUIRE(limit.usable);
    CHECK(limit.allowed == 0.5e-3);
    // Across the face: 0.2 mm in +x re-enters at x = 0.0001, a drift of 0.2 mm by minimum image.
    CHECK_FALSE(bp.moved(limit, 3, Eigen::Vector3d(0.0001, 0.03, 0.03), r, &cell));
    CHECK(bp.moved(limit, 3, Eigen::Vector3d(0.0499, 0.03, 0.03 + 0.6e-3), r, &cell));
    CHECK(bp.moved(limit, 3, Eigen::Vector3d(0.05, 0.03, 0.03), r, &cell));  // outside [0, L): refused by update()
    // The cell shortened by 0.4 mm along x: (1 mm - 0.4 mm) / 2 = 0.3 mm allowed.
    PeriodicCell shorter = cell;
    shorter.lengths.x() -= 0.4e-3;
    limit = bp.drift_limit(4, &shorter);
    REQUIRE(limit.usable);
    CHECK(limit.allowed == Approx(0.3e-3).epsilon(1e-12));
    CHECK_FALSE(bp.moved(limit, 0, x[0] + Eigen::Vector3d(0.0, 0.29e-3, 0.0), r, &shorter));
    CHECK(bp.moved(limit, 0, x[0] + Eigen::Vector3d(0.0, 0.31e-3, 0.0), r, &shorter));
    // Shortened by more than the skin: nothing left, update() must run (and rebuild).
    shorter.lengths.x() = cell.lengths.x() - 1.2e-3;
    CHECK_FALSE(bp.drift_limit(4, &shorter).usable);
    // A cell update() refuses (shorter than 2 (2 max r + skin) = 10 mm): update() must run, and names it.
    PeriodicCell tiny = cell;
    tiny.lengths.y() = 0.009;
    CHECK_FALSE(bp.drift_limit(4, &tiny).usable);
  }
}
