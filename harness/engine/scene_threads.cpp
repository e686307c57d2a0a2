// Which thread does what in a step (scene.h): the pair loop's blocks, balanced by weight, and each
// contact's owner, the thread that staged it in the detect stage and updates it in the update stage
// (parallel.h, parallel_for_owned), so that its cache lines stay in one core's cache. Neither
// changes a result: each item writes only its own slots.
#include <algorithm>

#include "engine/parallel.h"
#include "engine/scene.h"

namespace hertzmorph::engine {

const std::uint16_t* Scene::assign_record_owners(int threads) {
  if (threads <= 1) return nullptr;
  const OwnerKey key{table_.layout_generation(), broad_phase_.rebuilds(), pair_block_generation_, threads,
                     bodies.size(), broad_phase_.pairs().size()};
  const std::vector<ContactRecord>& records = table_.records();
  if (key == record_owner_key_ && record_owner_.size() == records.size()) return record_owner_.data();
  record_owner_key_ = key;
  record_owner_.resize(records.size());
  parallel_for(records.size(), threads, [&](std::size_t i) {
    const ContactRecord& c = records[i];
    const auto pair_owner = [&](std::size_t slot) {
      return static_cast<int>(std::upper_bound(pair_block_.begin(), pair_block_.end(), slot) - pair_block_.begin()) - 1;
    };
    const int owner = c.pair_slot >= 0 && pair_block_.size() == static_cast<std::size_t>(threads) + 1
                          ? pair_owner(static_cast<std::size_t>(c.pair_slot))
                      : c.wall >= 0 && c.pebble_b < 0 ? block_owner(c.b, key.bodies, threads)
                                                        : block_owner(i, records.size(), threads);
    record_owner_[i] = static_cast<std::uint16_t>(owner);
  });
  return record_owner_.data();
}

void Scene::balance_pair_blocks(int threads) {
  const std::size_t pairs = broad_phase_.pairs().size();
  const OwnerKey key{table_.layout_generation(), broad_phase_.rebuilds(), 0, threads, bodies.size(), pairs};
  if (key == pair_block_key_ && !pair_block_.empty()) return;
  pair_block_key_ = key;
  ++pair_block_generation_;
  if (threads <= 1) {  // one block: nothing to weigh
    pair_block_ = {0, pairs};
    return;
  }
  const auto weight = [&](std::size_t p) { return pair_contact_[p] >= 0 ? kContactPairWeight : std::size_t{1}; };
  std::size_t total = 0;
  for (std::size_t p = 0; p < pairs; ++p) total += weight(p);
  pair_block_.assign(static_cast<std::size_t>(threads) + 1, pairs);
  pair_block_.front() = 0;
  std::size_t sum = 0, t = 1;
  for (std::size_t p = 0; p < pairs && t < static_cast<std::size_t>(threads); ++p) {
    // Pair p starts block t once the pairs before it weigh t / threads of the total.
    while (t < static_cast<std::size_t>(threads) && sum * static_cast<std::size_t>(threads) >= total * t)
      pair_block_[t++] = p;
    sum += weight(p);
  }
}

}  // namespace hertzmorph::engine
