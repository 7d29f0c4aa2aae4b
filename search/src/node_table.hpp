// The nodes of a best-first search, interned by their key (state, pose, ...) with dense ids.
//
// Nodes live in fixed chunks, so growing never moves them: relocating gigabytes of nodes in one
// step stalled a 4-ring search for seconds past its time limit. The hash table stores each
// node's id beside the low 32 bits of its key's hash, so probing and rehashing read the nodes
// only on a hash match: a rehash is one pass over the table, not a random read of every node.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

#include "trussplan/search/huge_page_allocator.hpp"

namespace trussplan::detail {

template <typename Node>
class NodeTable {
 public:
  using Id = std::int32_t;
  /// Ids are non-negative int32 (-1 means "none" in the nodes' parent links).
  static constexpr std::size_t kMaxNodes = std::numeric_limits<Id>::max();

  /// `id_limit`: the most nodes the table may hold (at most kMaxNodes; a test of the guard
  /// against running out of ids sets it small).
  explicit NodeTable(std::size_t expected, std::size_t id_limit = kMaxNodes)
      : id_limit_(std::min(id_limit, kMaxNodes)) {
    slots_.assign(std::bit_ceil(std::max<std::size_t>(1 << 16, 2 * expected)), kEmpty);
  }

  /// The id of the node whose key `same`(id, node) recognises (hash `hash`), adding `fresh` when
  /// there is none; true when it was added. The caller keeps size() below id_limit(): past it the
  /// table throws std::length_error rather than hand out an id that wraps.
  template <typename Same>
  std::pair<Id, bool> find_or_add(std::uint64_t hash, const Node& fresh, Same&& same) {
    if ((size_ + 1) * 2 > slots_.size()) grow();
    const std::uint64_t tag = hash & 0xffffffffULL;
    std::size_t at = hash & (slots_.size() - 1);
    while (slots_[at] != kEmpty) {
      const std::uint64_t slot = slots_[at];
      if ((slot >> 32) == tag) {
        const Id id = static_cast<Id>(slot & 0xffffffffULL);
        if (same(id, (*this)[id])) return {id, false};
      }
      at = (at + 1) & (slots_.size() - 1);
    }
    if (size_ >= id_limit_) throw std::length_error("NodeTable: more nodes than its ids number");
    const Id id = static_cast<Id>(size_);
    slots_[at] = (tag << 32) | static_cast<std::uint64_t>(id);
    if (size_ % kChunk == 0) {
      chunks_.emplace_back();
      chunks_.back().reserve(kChunk);
    }
    chunks_.back().push_back(fresh);
    ++size_;
    return {id, true};
  }

  Node& operator[](Id id) { return chunks_[chunk_of(id)][offset_of(id)]; }
  const Node& operator[](Id id) const { return chunks_[chunk_of(id)][offset_of(id)]; }
  std::size_t size() const { return size_; }
  std::size_t id_limit() const { return id_limit_; }
  std::size_t memory_bytes() const {
    return chunked_resident_bytes(size_, sizeof(Node), kChunk) +
           slots_.size() * sizeof(std::uint64_t);
  }
  /// What adding `more` nodes may allocate beyond memory_bytes() at its peak: a growth
  /// allocates the doubled hash table while the old one is still there (a 3-ring search at 67 M
  /// nodes held 1 GiB of old table beside 2 GiB of new), and the nodes' huge pages.
  std::size_t bytes_to_add(std::size_t more) const {
    const std::size_t growth =
        (size_ + more) * 2 > slots_.size() ? 2 * slots_.size() * sizeof(std::uint64_t) : 0;
    return chunked_resident_bytes(size_ + more, sizeof(Node), kChunk) -
           chunked_resident_bytes(size_, sizeof(Node), kChunk) + growth;
  }

 private:
  // At least 2^16 nodes, and whole 2 MiB huge pages (huge_page_allocator.hpp): a chunk's last,
  // partly used huge page is resident whole.
  static constexpr std::size_t kChunkBits =
      std::max<std::size_t>(16, 21 - std::countr_zero(sizeof(Node)));
  static constexpr std::size_t kChunk = std::size_t{1} << kChunkBits;
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  using Chunk = std::vector<Node, HugePageAllocator<Node>>;

  static std::size_t chunk_of(Id id) { return static_cast<std::size_t>(id) >> kChunkBits; }
  static std::size_t offset_of(Id id) { return static_cast<std::size_t>(id) & (kChunk - 1); }

  /// Doubles the table. The stored 32 hash bits place every entry in tables of up to 2^32 slots,
  /// more than int32 ids can fill at half load.
  void grow() {
    std::vector<std::uint64_t, HugePageAllocator<std::uint64_t>> bigger(slots_.size() * 2, kEmpty);
    for (const std::uint64_t slot : slots_) {
      if (slot == kEmpty) continue;
      std::size_t at = (slot >> 32) & (bigger.size() - 1);
      while (bigger[at] != kEmpty)
        at = (at + 1) & (bigger.size() - 1);
      bigger[at] = slot;
    }
    slots_.swap(bigger);
  }

  std::vector<Chunk> chunks_;
  std::vector<std::uint64_t, HugePageAllocator<std::uint64_t>> slots_;
  std::size_t size_ = 0;
  std::size_t id_limit_;
};

}  // namespace trussplan::detail
