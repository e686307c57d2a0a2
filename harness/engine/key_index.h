// The contact table's key -> record index map: open addressing with linear probing in one flat
// array, so that a lookup is one hashed slot and its neighbours in the same cache lines instead of
// a node chase (std::unordered_map). Clumps look up every pebble pair within reach each step.
//
// Invariants: capacity is a power of two (or 0) and at least twice size() (load factor <= 1/2, so
// a probe ends after a few slots); every key sits in the probe run from its home slot, with no
// empty slot between (erase closes gaps by backward shift, no tombstones); kEmpty is never a key.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace hertzmorph::engine {

class KeyIndex {
 public:
  // The one value a key cannot take (the contact keys cannot: contact_table.h, pair_key).
  static constexpr std::uint64_t kEmpty = ~std::uint64_t(0);

  // The value stored for `key`, -1 if none. Safe from many threads at once while nothing is
  // inserted or erased.
  std::int64_t find(std::uint64_t key) const {
    if (size_ == 0) return -1;
    for (std::size_t s = home(key);; s = (s + 1) & mask_) {
      const Slot& slot = slots_[s];
      if (slot.key == key) return static_cast<std::int64_t>(slot.value);
      if (slot.key == kEmpty) return -1;
    }
  }
  // Sets key's value, inserting the key if absent.
  void assign(std::uint64_t key, std::size_t value) {
    if (key == kEmpty) throw std::invalid_argument("KeyIndex: the reserved key");
    if (value > UINT32_MAX) throw std::length_error("KeyIndex: more than 2^32 - 1 records");
    if (2 * (size_ + 1) > slots_.size()) grow();
    std::size_t s = home(key);
    while (slots_[s].key != kEmpty && slots_[s].key != key) s = (s + 1) & mask_;
    if (slots_[s].key == kEmpty) ++size_;
    slots_[s] = {key, static_cast<std::uint32_t>(value)};
  }
  // Removes key if present.
  void erase(std::uint64_t key) {
    if (size_ == 0) return;
    std::size_t s = home(key);
    while (slots_[s].key != key) {
      if (slots_[s].key == kEmpty) return;
      s = (s + 1) & mask_;
    }
    // Backward shift: a later key of the run moves into the hole unless its home lies cyclically
    // in (hole, its slot], where it would then no longer be reachable from its home.
    std::size_t hole = s;
    for (std::size_t next = (hole + 1) & mask_; slots_[next].key != kEmpty; next = (next + 1) & mask_) {
      const std::size_t h = home(slots_[next].key);
      const bool reachable_without = ((next - h) & mask_) < ((next - hole) & mask_);
      if (reachable_without) continue;
      slots_[hole] = slots_[next];
      hole = next;
    }
    slots_[hole].key = kEmpty;
    --size_;
  }
  void clear() {
    slots_.clear();
    mask_ = 0;
    size_ = 0;
  }
  std::size_t size() const { return size_; }

 private:
  struct Slot {
    std::uint64_t key = kEmpty;
    std::uint32_t value = 0;
  };
  // splitmix64's finaliser: the keys' bits are fields (bodies high, pebbles low), so mix all of them.
  std::size_t home(std::uint64_t key) const {
    key ^= key >> 30;
    key *= 0xbf58476d1ce4e5b9ULL;
    key ^= key >> 27;
    key *= 0x94d049bb133111ebULL;
    key ^= key >> 31;
    return static_cast<std::size_t>(key) & mask_;
  }
  void grow() {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(old.empty() ? 64 : 2 * old.size(), Slot{});
    mask_ = slots_.size() - 1;
    size_ = 0;
    for (const Slot& slot : old)
      if (slot.key != kEmpty) assign(slot.key, slot.value);
  }
  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

}  // namespace hertzmorph::engine
