// Flat open-addressing containers for packed states: the all-zero state (the empty assembly)
// marks a free slot and is tracked by a separate flag, so no slot needs a tag.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "trussplan/search/huge_page_allocator.hpp"
#include "trussplan/search/packed_state.hpp"

namespace trussplan {

/// A set of states; insert and lookup are one probe sequence over a power-of-two table.
template <int W>
class FlatStateSet {
 public:
  using State = Bits<W>;

  /// Empties the set and sizes it for `expected` states without rehashing.
  void reset(std::size_t expected) {
    const std::size_t want = slots_for(expected);
    if (slots_.size() != want) {
      slots_.assign(want, State{});
    } else {
      std::fill(slots_.begin(), slots_.end(), State{});
    }
    mask_ = want - 1;
    size_ = 0;
    has_zero_ = false;
  }

  /// The bytes that reset(expected) allocates beyond what the table holds already.
  std::size_t reset_growth_bytes(std::size_t expected) const {
    const std::size_t want = slots_for(expected);
    return want > slots_.capacity() ? want * sizeof(State) : 0;
  }

  /// The bytes that inserting one more state allocates at once (the table's doubling), 0 when
  /// it fits: what a budget must allow before it.
  std::size_t next_growth_bytes() const {
    return (size_ + 1) * 2 > slots_.size()
               ? slots_for(std::max<std::size_t>(16, slots_.size())) * sizeof(State)
               : 0;
  }

  /// True when `s` was not yet present.
  bool insert(const State& s) { return insert(s, s.hash()); }

  /// Asks the processor to fetch the slot a state with hash `h` probes first.
  void prefetch(std::uint64_t h) const {
    if (!slots_.empty()) __builtin_prefetch(&slots_[static_cast<std::size_t>(h) & mask_], 1);
  }

  /// insert(s) for a caller that has the hash already (h must be s.hash()).
  bool insert(const State& s, std::uint64_t h) {
    if (s.none()) {
      const bool added = !has_zero_;
      has_zero_ = true;
      size_ += added ? 1 : 0;
      return added;
    }
    if ((size_ + 1) * 2 > slots_.size()) grow();
    std::size_t at = static_cast<std::size_t>(h) & mask_;
    while (true) {
      State& slot = slots_[at];
      if (slot.none()) {
        slot = s;
        ++size_;
        return true;
      }
      if (slot == s) return false;
      at = (at + 1) & mask_;
    }
  }

  /// Inserts every state of `states` (a contiguous range), calling on_new(s) for each one not
  /// yet present. A table that outgrows the caches would wait on every probe: each probe slot
  /// is fetched kAhead inserts early so that the misses overlap.
  template <typename Range, typename OnNew>
  void insert_all(const Range& states, OnNew&& on_new) {
    constexpr std::size_t kAhead = 16;
    const std::size_t m = std::size(states);
    std::uint64_t hashes[kAhead];  // hash of states[k] at k % kAhead, computed once
    for (std::size_t k = 0; k < std::min(m, kAhead); ++k) {
      hashes[k] = states[k].hash();
      prefetch(hashes[k]);
    }
    for (std::size_t k = 0; k < m; ++k) {
      const std::uint64_t h = hashes[k % kAhead];
      if (k + kAhead < m) {
        hashes[k % kAhead] = states[k + kAhead].hash();
        prefetch(hashes[k % kAhead]);
      }
      if (insert(states[k], h)) on_new(states[k]);
    }
  }

  bool contains(const State& s) const {
    if (s.none()) return has_zero_;
    if (slots_.empty()) return false;
    std::size_t at = static_cast<std::size_t>(s.hash()) & mask_;
    while (true) {
      const State& slot = slots_[at];
      if (slot.none()) return false;
      if (slot == s) return true;
      at = (at + 1) & mask_;
    }
  }

  std::size_t size() const { return size_; }
  std::size_t memory_bytes() const { return slots_.capacity() * sizeof(State); }

 private:
  // Big tables are mapped on huge pages: first-touch page faults of 4 KiB pages cost more than
  // filling the table (docs/performance.md).
  using Slots = std::vector<State, detail::HugePageAllocator<State>>;

  /// Half full at most: `expected` states, at least 16 slots, a power of two.
  static std::size_t slots_for(std::size_t expected) {
    return std::bit_ceil(std::max<std::size_t>(16, expected * 2));
  }

  void grow() {
    Slots old;
    old.swap(slots_);
    const bool had_zero = has_zero_;
    reset(std::max<std::size_t>(16, old.size()));
    for (const State& s : old) {
      if (s.any()) insert(s);
    }
    if (had_zero) insert(State{});
  }

  Slots slots_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
  bool has_zero_ = false;
};

/// Interns states: each distinct state gets a dense 32-bit id, in insertion order; the table
/// stores ids only and compares through the state array (Fast Downward's StateRegistry idea).
template <int W>
class StateRegistry {
 public:
  using State = Bits<W>;
  using Id = std::uint32_t;
  static constexpr Id kAbsent = std::numeric_limits<Id>::max();

  /// `id_limit`: the most states it may hold, at most kAbsent (ids 0 to 2^32 - 2); a test of the
  /// guard against running out of ids sets it small.
  explicit StateRegistry(std::size_t id_limit = kAbsent)
      : id_limit_(std::min<std::size_t>(id_limit, kAbsent)) {}

  void reserve(std::size_t n) {
    states_.reserve(n);
    if (table_.size() < n * 2) rehash(std::bit_ceil(std::max<std::size_t>(16, n * 2)));
  }

  /// The id of `s`, adding it when new.
  Id intern(const State& s) {
    if ((states_.size() + 1) * 2 > table_.size())
      rehash(std::max<std::size_t>(16, table_.size() * 2));
    std::size_t at = static_cast<std::size_t>(s.hash()) & (table_.size() - 1);
    while (true) {
      const Id id = table_[at];
      if (id == kAbsent) {
        // Never silently: past 2^32 - 1 states the ids would wrap onto earlier states (and the
        // last would be the absent marker). Callers stop before: this is the last line.
        if (states_.size() >= id_limit_)
          throw std::length_error("StateRegistry: more states than its ids number");
        table_[at] = static_cast<Id>(states_.size());
        states_.push_back(s);
        return table_[at];
      }
      if (states_[id] == s) return id;
      at = (at + 1) & (table_.size() - 1);
    }
  }

  Id find(const State& s) const {
    if (table_.empty()) return kAbsent;
    std::size_t at = static_cast<std::size_t>(s.hash()) & (table_.size() - 1);
    while (true) {
      const Id id = table_[at];
      if (id == kAbsent || states_[id] == s) return id;
      at = (at + 1) & (table_.size() - 1);
    }
  }

  const State& state(Id id) const { return states_[id]; }
  std::size_t size() const { return states_.size(); }
  std::size_t id_limit() const { return id_limit_; }
  const std::vector<State>& states() const { return states_; }
  std::size_t memory_bytes() const {
    return states_.capacity() * sizeof(State) + table_.capacity() * sizeof(Id);
  }
  /// The bytes that interning one more new state allocates at once (a rehash, the state array's
  /// doubling), 0 when it fits: what a budget must allow before it.
  std::size_t next_growth_bytes() const {
    std::size_t bytes = 0;
    if ((states_.size() + 1) * 2 > table_.size())
      bytes += std::max<std::size_t>(16, table_.size() * 2) * sizeof(Id);
    if (states_.size() == states_.capacity()) bytes += states_.capacity() * sizeof(State);
    return bytes;
  }

 private:
  void rehash(std::size_t slots) {
    table_.assign(slots, kAbsent);
    for (std::size_t id = 0; id < states_.size(); ++id) {
      std::size_t at = static_cast<std::size_t>(states_[id].hash()) & (slots - 1);
      while (table_[at] != kAbsent)
        at = (at + 1) & (slots - 1);
      table_[at] = static_cast<Id>(id);
    }
  }

  std::vector<State> states_;
  std::vector<Id> table_;
  std::size_t id_limit_;
};

/// One value per state, memoised flat: a StateRegistry and a value array by id. Freeing
/// millions of entries is a few deallocations, where a node-based map frees each one (a stopped
/// 3-ring energy search spent 0.3-0.5 s past its deadline freeing its inertia memo).
template <int W, typename Value>
class FlatStateMemo {
 public:
  using State = Bits<W>;

  const Value* find(const State& s) const {
    const auto id = registry_.find(s);
    return id == StateRegistry<W>::kAbsent ? nullptr : &values_[id];
  }
  /// Records `value` for `s` (a state already present keeps its value).
  void insert(const State& s, Value value) {
    if (registry_.intern(s) == values_.size()) values_.push_back(value);
  }
  std::size_t size() const { return values_.size(); }
  std::size_t memory_bytes() const {
    return registry_.memory_bytes() + values_.capacity() * sizeof(Value);
  }

 private:
  StateRegistry<W> registry_;
  std::vector<Value> values_;  // by registry id
};

}  // namespace trussplan
