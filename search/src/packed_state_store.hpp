// The states of a search's nodes, packed (state_codec.hpp) and stored by node id.
//
// A node of the 3-ring held its state in the engines' four words; packed, it takes two. Like
// the node table's nodes, the packed states live in fixed chunks, so that growing never moves
// them.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <utility>
#include <vector>

#include "trussplan/search/huge_page_allocator.hpp"
#include "trussplan/search/state_codec.hpp"

namespace trussplan::detail {

template <int W>
class PackedStateStore {
 public:
  explicit PackedStateStore(StateCodec<W> codec)
      : codec_(std::move(codec)), chunk_bits_(chunk_bits(codec_.words())) {}

  /// Packs `s` where holds_staged and push_back_staged look for it: call before either.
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
    if ((size_ & chunk_mask()) == 0) {
      chunks_.emplace_back();
      chunks_.back().reserve(chunk_words());  // reserved, not filled: pages are touched as used
    }
    chunks_.back().insert(chunks_.back().end(), staged_.begin(), staged_.begin() + codec_.words());
    ++size_;
  }

  Bits<W> operator[](std::size_t id) const { return codec_.unpack(address(id)); }
  std::size_t size() const { return size_; }
  int words() const { return codec_.words(); }
  /// The states one chunk holds.
  std::size_t chunk_states() const { return std::size_t{1} << chunk_bits_; }

  std::size_t memory_bytes() const { return resident_bytes(size_); }
  /// What storing `more` states may allocate beyond memory_bytes().
  std::size_t bytes_to_add(std::size_t more) const {
    return resident_bytes(size_ + more) - resident_bytes(size_);
  }

 private:
  using Chunk = std::vector<std::uint64_t, HugePageAllocator<std::uint64_t>>;

  /// 2^18 states a chunk up to 8 words a state, so that a chunk is whole 2 MiB huge pages
  /// (huge_page_allocator.hpp), whose last, partly used page is resident whole; fewer past
  /// that, so that a chunk of wide states stays within 16 MiB (an 18-ring state is 74 words).
  static int chunk_bits(int words) {
    return 18 - std::max(0, static_cast<int>(std::bit_width(static_cast<unsigned>(words - 1))) - 3);
  }
  std::size_t chunk_mask() const { return chunk_states() - 1; }
  std::size_t resident_bytes(std::size_t states) const {
    return chunked_resident_bytes(states, static_cast<std::size_t>(codec_.words()) * 8,
                                  chunk_states());
  }
  std::size_t chunk_words() const {
    return chunk_states() * static_cast<std::size_t>(codec_.words());
  }
  const std::uint64_t* address(std::size_t id) const {
    return chunks_[id >> chunk_bits_].data() +
           (id & chunk_mask()) * static_cast<std::size_t>(codec_.words());
  }

  StateCodec<W> codec_;
  int chunk_bits_;
  std::array<std::uint64_t, W> staged_{};
  std::vector<Chunk> chunks_;
  std::size_t size_ = 0;
};

}  // namespace trussplan::detail
