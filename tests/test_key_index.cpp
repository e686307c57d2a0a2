// The contact table's flat key index against std::map, under the insert/erase churn of pebble
// contacts (keys from pair_key, so clustered in their low bits like the real ones).
#include <catch2/catch.hpp>
#include <map>
#include <random>

#include "engine/contact_table.h"
#include "engine/key_index.h"

using hertzmorph::engine::KeyIndex;
using hertzmorph::engine::pair_key;

TEST_CASE("key index: finds, overwrites and erases like std::map under random churn", "[key_index]") {
  std::mt19937_64 rng(20261217);
  // 40 bodies x 30 x 30 pebble pairs: a universe of 36,000 keys, so erases and re-inserts of the
  // same keys are frequent and probe runs collide and wrap.
  std::uniform_int_distribution<int> body(0, 39), pebble(0, 29), op(0, 9);
  KeyIndex index;
  std::map<std::uint64_t, std::size_t> reference;
  for (int step = 0; step < 300000; ++step) {
    const std::uint64_t key = pair_key(static_cast<std::uint32_t>(body(rng)), static_cast<std::uint32_t>(body(rng)),
                                       pebble(rng), pebble(rng));
    const int what = op(rng);
    if (what < 5) {
      const std::size_t value = static_cast<std::size_t>(step);
      index.assign(key, value);
      reference[key] = value;
    } else if (what < 8) {
      index.erase(key);
      reference.erase(key);
    } else {
      const auto found = reference.find(key);
      REQUIRE(index.find(key) == (found == reference.end() ? -1 : static_cast<std::int64_t>(found->second)));
    }
    if (index.size() != reference.size()) FAIL("size " << index.size() << " against " << reference.size() << " at step " << step);
  }
  // Every key of the universe agrees at the end, present or not.
  std::size_t disagreements = 0;
  for (std::uint32_t a = 0; a < 40; ++a)
    for (std::uint32_t b = 0; b < 40; ++b)
      for (int i = 0; i < 30; ++i)
        for (int j = 0; j < 30; ++j) {
          const std::uint64_t key = pair_key(a, b, i, j);
          const auto found = reference.find(key);
          if (index.find(key) != (found == reference.end() ? -1 : static_cast<std::int64_t>(found->second)))
            ++disagreements;
        }
  CHECK(disagreements == 0);
  index.clear();
  CHECK(index.size() == 0);
  CHECK(index.find(pair_key(1, 2)) == -1);
}

TEST_CASE("key index: refuses the reserved key, and an empty index finds nothing", "[key_index]") {
  KeyIndex index;
  CHECK(index.find(0) == -1);
  index.erase(5);  // nothing to erase: no effect
  CHECK(index.size() == 0);
  CHECK_THROWS_AS(index.assign(KeyIndex::kEmpty, 1), std::invalid_argument);
  index.assign(0, 7);
  CHECK(index.find(0) == 7);
}
