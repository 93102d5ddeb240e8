#pragma once
/// An index of the elements of an array the caller owns, by a hash of each element: the slots
/// hold positions into the array (4 bytes a slot), open addressing with linear probing, at most
/// two thirds full (half full, 330,000 evidence atoms took 4 MB of slots, now 2 MB). Used where a
/// hash map holding a copy of every key cost too much memory (the evidence atoms of a database
/// while it is built, and while it is grounded; issue 18).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace ksmc::engine {

class PositionIndex {
 public:
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;

  /// Room for `expected` positions before the slots grow.
  explicit PositionIndex(std::size_t expected = 0) {
    std::size_t n = 16;
    while (2 * n < 3 * expected) n *= 2;
    slots_.assign(n, kNone);
  }

  /// The stored position whose element `matches` (called with a position) among those stored
  /// under `hash`, or kNone.
  template <class Matches>
  [[nodiscard]] std::uint32_t find(std::size_t hash, Matches matches) const {
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t s = hash & mask;; s = (s + 1) & mask) {
      const std::uint32_t i = slots_[s];
      if (i == kNone || matches(i)) return i;
    }
  }

  /// Stores position `i` (not stored yet) under `hash`. When the slots would be over two thirds
  /// full they double, and the stored positions are placed again by `hash_of(position)`.
  template <class HashOf>
  void insert(std::size_t hash, std::uint32_t i, HashOf hash_of) {
    if (3 * (size_ + 1) > 2 * slots_.size()) {
      std::vector<std::uint32_t> old(2 * slots_.size(), kNone);
      old.swap(slots_);
      for (std::uint32_t j : old) {
        if (j != kNone) place(hash_of(j), j);
      }
    }
    place(hash, i);
    ++size_;
  }

  /// Frees the slots (the index is empty and cannot be used again).
  void release() {
    std::vector<std::uint32_t>().swap(slots_);
    size_ = 0;
  }

 private:
  void place(std::size_t hash, std::uint32_t i) {
    const std::size_t mask = slots_.size() - 1;
    std::size_t s = hash & mask;
    while (slots_[s] != kNone) s = (s + 1) & mask;
    slots_[s] = i;
  }

  std::vector<std::uint32_t> slots_;
  std::size_t size_ = 0;
};

}  // namespace ksmc::engine
