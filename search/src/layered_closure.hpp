// The one engine behind forward, backward and alive enumeration: expand a layer of states into
// the next, deduplicated, on several threads, with no allocation in the inner loop once the
// buffers have grown.
//
// Phase 1 (parallel over chunks of the layer): each thread expands states and appends every
// successor to one of kBuckets per-thread buffers, chosen by the top bits of the state's hash.
// Few buckets keep every buffer's tail in L1 and the TLB (with 1024 buckets the appends were a
// quarter of the run time).
// Phase 2 (parallel over buckets): each bucket, gathered from all threads, is deduplicated in a
// hash table of its own, with the probe slots prefetched ahead so that cache misses overlap
// (this beat splitting each bucket again into tables that fit L1). No locks or atomics touch
// states.
// A layer stays split into its buckets (a SegmentedLayer): gathering it into one array was a
// serial copy of every state.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string_view>
#include <thread>
#include <vector>

#include "budget_poll.hpp"
#include "trussplan/search/budget.hpp"
#include "trussplan/search/enumerate.hpp"
#include "trussplan/search/huge_page_allocator.hpp"
#include "trussplan/search/state_set.hpp"

namespace trussplan::detail {

/// Runs body(thread_index) on `threads` threads (the calling thread is thread 0).
inline void run_on_threads(int threads, const std::function<void(int)>& body) {
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t)
    workers.emplace_back(body, t);
  body(0);
  for (std::thread& w : workers)
    w.join();
}

/// The number of directions in a task's direction mask (six bits at most). A table, not
/// std::popcount: the portable build has no popcnt instruction, and this is once per edge.
inline unsigned direction_count(unsigned dirs) {
  static constexpr auto kCounts = [] {
    std::array<std::uint8_t, 64> counts{};
    for (unsigned k = 0; k < 64; ++k)
      counts[k] = static_cast<std::uint8_t>(std::popcount(k));
    return counts;
  }();
  return kCounts[dirs & 63u];
}

/// A layer of states kept as the buckets phase 2 produced.
template <int W>
using StateBuffer = std::vector<Bits<W>, HugePageAllocator<Bits<W>>>;

template <int W>
struct SegmentedLayer {
  std::vector<StateBuffer<W>> segments;

  std::size_t size() const {
    std::size_t n = 0;
    for (const auto& s : segments)
      n += s.size();
    return n;
  }
  std::size_t memory_bytes() const {
    std::size_t n = 0;
    for (const auto& s : segments)
      n += s.capacity() * sizeof(Bits<W>);
    return n;
  }
  std::vector<Bits<W>> flatten() const {
    std::vector<Bits<W>> out;
    out.reserve(size());
    for (const auto& s : segments)
      out.insert(out.end(), s.begin(), s.end());
    return out;
  }
};

template <int W>
class LayerExpander {
 public:
  using State = Bits<W>;
  static constexpr int kBucketBits = 6;
  static constexpr std::size_t kBuckets = std::size_t{1} << kBucketBits;
  static constexpr std::size_t kChunk = 2048;

  LayerExpander(int threads, const Budget& budget, ProgressObserver* progress, bool sorted_output)
      : threads_(std::max(1, threads)),
        budget_(budget),
        progress_(progress),
        sorted_output_(sorted_output),
        buckets_(static_cast<std::size_t>(threads_), std::vector<StateBuffer<W>>(kBuckets)),
        dedup_(static_cast<std::size_t>(threads_)),
        unique_(kBuckets) {}

  /// Expands `current` into `next`. expand(state, emit) calls emit(successor, edge_count) for
  /// each distinct successor of `state`. `held_bytes` is what the caller keeps besides this
  /// engine's buffers. Returns the status; `counts` gets the layer's edges and transitions.
  template <typename Expand>
  RunStatus expand_layer(std::string_view label, const SegmentedLayer<W>& current,
                         SegmentedLayer<W>& next, LayerCounts& counts, std::size_t held_bytes,
                         const Expand& expand) {
    struct Chunk {
      const State* begin;
      const State* end;
      std::size_t done_after;  // states of the layer up to this chunk's end, for progress
    };
    std::vector<Chunk> chunks;
    std::size_t n = 0;
    for (const auto& segment : current.segments) {
      for (std::size_t at = 0; at < segment.size(); at += kChunk) {
        const std::size_t end = std::min(segment.size(), at + kChunk);
        n += end - at;
        chunks.push_back({segment.data() + at, segment.data() + end, n});
      }
    }
    std::atomic<std::size_t> next_chunk{0};
    std::atomic<int> stop{static_cast<int>(RunStatus::Complete)};
    std::vector<std::uint64_t> edges(static_cast<std::size_t>(threads_), 0);
    std::vector<std::uint64_t> transitions(static_cast<std::size_t>(threads_), 0);
    std::vector<std::atomic<std::size_t>> thread_bytes(static_cast<std::size_t>(threads_));
    for (auto& b : thread_bytes)
      b = 0;
    std::vector<std::size_t> thread_peak(static_cast<std::size_t>(threads_), 0);
    if (progress_ != nullptr) progress_->begin(label, n);
    const auto phase1_start = std::chrono::steady_clock::now();

    run_on_threads(threads_, [&](int t) {
      auto& mine = buckets_[static_cast<std::size_t>(t)];
      for (auto& bucket : mine)
        bucket.clear();
      std::uint64_t my_edges = 0;
      std::uint64_t my_transitions = 0;
      auto emit = [&](const State& successor, unsigned edge_count) {
        mine[bucket_of(successor)].push_back(successor);
        my_edges += edge_count;
        ++my_transitions;
      };
      while (stop.load(std::memory_order_relaxed) == static_cast<int>(RunStatus::Complete)) {
        const std::size_t c = next_chunk.fetch_add(1, std::memory_order_relaxed);
        if (c >= chunks.size()) break;
        for (const State* state = chunks[c].begin; state != chunks[c].end; ++state)
          expand(*state, emit);

        std::size_t bytes = 0;
        for (const auto& bucket : mine)
          bytes += bucket.capacity() * sizeof(State);
        thread_bytes[static_cast<std::size_t>(t)].store(bytes, std::memory_order_relaxed);
        std::size_t total = held_bytes + resident_bytes();
        for (const auto& b : thread_bytes)
          total += b.load(std::memory_order_relaxed);
        thread_peak[static_cast<std::size_t>(t)] =
            std::max(thread_peak[static_cast<std::size_t>(t)], total);
        const RunStatus status = budget_status(budget_, total);
        if (status != RunStatus::Complete) stop.store(static_cast<int>(status));
        if (t == 0 && progress_ != nullptr) progress_->advance(chunks[c].done_after);
      }
      edges[static_cast<std::size_t>(t)] = my_edges;
      transitions[static_cast<std::size_t>(t)] = my_transitions;
    });
    if (progress_ != nullptr) progress_->end();
    for (std::size_t peak : thread_peak)
      peak_bytes_ = std::max(peak_bytes_, peak);
    const auto status = static_cast<RunStatus>(stop.load());
    if (status != RunStatus::Complete) return status;
    for (int t = 0; t < threads_; ++t) {
      counts.edges += edges[static_cast<std::size_t>(t)];
      counts.transitions += transitions[static_cast<std::size_t>(t)];
    }

    const auto phase2_start = std::chrono::steady_clock::now();
    phase_seconds_[0] += std::chrono::duration<double>(phase2_start - phase1_start).count();
    const RunStatus deduplicated = deduplicate(held_bytes);
    phase_seconds_[1] += seconds_since(phase2_start);
    if (deduplicated != RunStatus::Complete) return deduplicated;
    // The buckets become the next layer; the next layer's old buffers are reused next time.
    next.segments.resize(kBuckets);
    next.segments.swap(unique_);
    peak_bytes_ = std::max(peak_bytes_, held_bytes + resident_bytes() + next.memory_bytes());
    return RunStatus::Complete;
  }

  /// The bucket of a state: one multiplication, and independent of the table hash's low bits
  /// that place it within its bucket's table.
  static std::size_t bucket_of(const State& s) {
    std::uint64_t h = 0;
    for (int k = 0; k < W; ++k)
      h = (h ^ s.w[k]) * 0x9e3779b97f4a7c15ULL;
    return static_cast<std::size_t>(h >> (64 - kBucketBits));
  }

  std::size_t peak_bytes() const { return peak_bytes_; }
  /// Seconds spent expanding and deduplicating, summed over layers.
  const std::array<double, 2>& phase_seconds() const { return phase_seconds_; }

  /// Bytes of the buffers this engine keeps between layers.
  std::size_t resident_bytes() const {
    std::size_t bytes = 0;
    for (const auto& out : unique_)
      bytes += out.capacity() * sizeof(State);
    for (const auto& d : dedup_)
      bytes += d.memory_bytes();
    return bytes;
  }

 private:
  /// Phase 2: each bucket gathered from every thread and deduplicated into unique_. Polls the
  /// budget before each bucket, with the bytes that bucket's table and output may allocate, so
  /// that neither the deadline nor the memory cap is passed by a whole phase.
  RunStatus deduplicate(std::size_t held_bytes) {
    std::size_t counted = held_bytes + resident_bytes();
    for (const auto& per_thread : buckets_)
      for (const auto& bucket : per_thread)
        counted += bucket.capacity() * sizeof(State);
    std::atomic<std::size_t> grown{0};  // bytes the tables and outputs took in this phase
    std::atomic<std::size_t> next_bucket{0};
    std::atomic<int> stop{static_cast<int>(RunStatus::Complete)};
    run_on_threads(threads_, [&](int t) {
      FlatStateSet<W>& seen = dedup_[static_cast<std::size_t>(t)];
      while (stop.load(std::memory_order_relaxed) == static_cast<int>(RunStatus::Complete)) {
        const std::size_t b = next_bucket.fetch_add(1, std::memory_order_relaxed);
        if (b >= kBuckets) break;
        std::size_t total = 0;
        for (const auto& per_thread : buckets_)
          total += per_thread[b].size();
        StateBuffer<W>& out = unique_[b];
        // The output holds at most `total` states; it grows by doubling, so this bounds it.
        const std::size_t planned =
            seen.reset_growth_bytes(total) + (total > out.capacity() ? total * sizeof(State) : 0);
        const RunStatus status =
            budget_status(budget_, counted + grown.load(std::memory_order_relaxed), planned);
        if (status != RunStatus::Complete) {
          stop.store(static_cast<int>(status));
          break;
        }
        const std::size_t before = seen.memory_bytes() + out.capacity() * sizeof(State);
        out.clear();
        seen.reset(total);
        for (const auto& per_thread : buckets_)
          seen.insert_all(per_thread[b], [&out](const State& s) { out.push_back(s); });
        if (sorted_output_) std::sort(out.begin(), out.end());
        grown += seen.memory_bytes() + out.capacity() * sizeof(State) - before;
      }
    });
    peak_bytes_ = std::max(peak_bytes_, counted + grown.load());
    return static_cast<RunStatus>(stop.load());
  }

  int threads_;
  Budget budget_;
  ProgressObserver* progress_;
  bool sorted_output_;
  std::vector<std::vector<StateBuffer<W>>> buckets_;  // [thread][bucket]
  std::vector<FlatStateSet<W>> dedup_;                // [thread]
  std::vector<StateBuffer<W>> unique_;                // [bucket]
  std::size_t peak_bytes_ = 0;
  std::array<double, 2> phase_seconds_{};
};

}  // namespace trussplan::detail
