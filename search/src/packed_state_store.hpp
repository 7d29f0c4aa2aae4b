// The states of a search's nodes, packed (state_codec.hpp) and stored by node id.
//
// A node of the 3-ring held its state in the engines' four words; packed, it takes two. Like
// the node table's nodes, the packed states live in fixed chunks, so that growing never moves
// them.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "trussplan/search/huge_page_allocator.hpp"
#include "trussplan/search/state_codec.hpp"

namespace trussplan::detail {

template <int W>
class PackedStateStore {
 public:
  explicit PackedStateStore(StateCodec<W> codec) : codec_(std::move(codec)) {}

  /// Packs `s` where `same` and `push_back` will look for it: call before either.
  void stage(const Bits<W>& s) { codec_.pack(s, staged_.data()); }
  /// Whether state `id` is the staged one.
  bool holds_staged(std::size_t id) const {
    const std::uint64_t* at = address(id);
    std::uint64_t diff = 0;
    for (int k = 0; k < codec_.words(); ++k)
      diff |= at[k] ^ staged_[k];
    return diff == 0;
  }
  /// Stores the staged state as state size().
  void push_back_staged() {
    if (size_ % kChunk == 0)
      chunks_.emplace_back(kChunk * static_cast<std::size_t>(codec_.words()));
    std::uint64_t* at = address(size_);
    for (int k = 0; k < codec_.words(); ++k)
      at[k] = staged_[k];
    ++size_;
  }

  Bits<W> operator[](std::size_t id) const { return codec_.unpack(address(id)); }
  std::size_t size() const { return size_; }
  int words() const { return codec_.words(); }

  std::size_t memory_bytes() const { return chunks_.size() * chunk_bytes(); }
  /// What storing `more` states may allocate beyond memory_bytes().
  std::size_t bytes_to_add(std::size_t more) const {
    const std::size_t chunks_then = (size_ + more + kChunk - 1) / kChunk;
    return (std::max(chunks_then, chunks_.size()) - chunks_.size()) * chunk_bytes();
  }

 private:
  // 2^18 states: a chunk is `words` times 2 MiB, whole huge pages (huge_page_allocator.hpp).
  static constexpr std::size_t kChunkBits = 18;
  static constexpr std::size_t kChunk = std::size_t{1} << kChunkBits;
  using Chunk = std::vector<std::uint64_t, HugePageAllocator<std::uint64_t>>;

  std::size_t chunk_bytes() const {
    return kChunk * static_cast<std::size_t>(codec_.words()) * sizeof(std::uint64_t);
  }
  const std::uint64_t* address(std::size_t id) const {
    return chunks_[id >> kChunkBits].data() +
           (id & (kChunk - 1)) * static_cast<std::size_t>(codec_.words());
  }
  std::uint64_t* address(std::size_t id) {
    return chunks_[id >> kChunkBits].data() +
           (id & (kChunk - 1)) * static_cast<std::size_t>(codec_.words());
  }

  StateCodec<W> codec_;
  std::array<std::uint64_t, W> staged_{};
  std::vector<Chunk> chunks_;
  std::size_t size_ = 0;
};

}  // namespace trussplan::detail
