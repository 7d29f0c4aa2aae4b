// The one engine behind forward, backward and alive enumeration: expand a layer of states into
// the next, deduplicated, on several threads, with no allocation in the inner loop once the
// buffers have grown.
//
// Phase 1 (parallel over chunks of the layer): each thread expands states and appends every
// successor to one of kBuckets per-thread buffers, chosen by the top bits of the state's hash.
// Few buckets keep every buffer's tail in L1 and the TLB (with 1024 buckets the appends were a
// quarter of the run time).
// Phase 2 (parallel over buckets): each bucket, gathered from all threads, is split again by the
// next hash bits into kSubBuckets, and each of those is deduplicated in a small hash table that
// stays in L1. No locks or atomics touch states.
#pragma once

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstdint>
#include <functional>
#include <string_view>
#include <thread>
#include <vector>

#include "trussplan/search/budget.hpp"
#include "trussplan/search/enumerate.hpp"
#include "trussplan/search/state_set.hpp"

namespace trussplan::detail {

/// Runs body(thread_index) on `threads` threads (the calling thread is thread 0).
inline void run_on_threads(int threads, const std::function<void(int)>& body) {
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t) workers.emplace_back(body, t);
  body(0);
  for (std::thread& w : workers) w.join();
}

template <int W>
class LayerExpander {
 public:
  using State = Bits<W>;
  static constexpr int kBucketBits = 6;
  static constexpr std::size_t kBuckets = std::size_t{1} << kBucketBits;
  static constexpr int kSubBucketBits = 6;
  static constexpr std::size_t kSubBuckets = std::size_t{1} << kSubBucketBits;
  static constexpr std::size_t kChunk = 2048;

  LayerExpander(int threads, const Budget& budget, ProgressObserver* progress, bool sorted_output)
      : threads_(std::max(1, threads)),
        budget_(budget),
        progress_(progress),
        sorted_output_(sorted_output),
        buckets_(static_cast<std::size_t>(threads_), std::vector<std::vector<State>>(kBuckets)),
        dedup_(static_cast<std::size_t>(threads_)),
        split_(static_cast<std::size_t>(threads_), std::vector<std::vector<State>>(kSubBuckets)),
        unique_(kBuckets) {}

  /// Expands `current` into `next`. expand(state, emit) calls emit(successor, edge_count) for
  /// each distinct successor of `state`. `held_bytes` is what the caller keeps besides this
  /// engine's buffers. Returns the status; `counts` gets the layer's edges and transitions.
  template <typename Expand>
  RunStatus expand_layer(std::string_view label, const std::vector<State>& current,
                         std::vector<State>& next, LayerCounts& counts, std::size_t held_bytes,
                         const Expand& expand) {
    const std::size_t n = current.size();
    std::atomic<std::size_t> next_chunk{0};
    std::atomic<int> stop{static_cast<int>(RunStatus::Complete)};
    std::vector<std::uint64_t> edges(static_cast<std::size_t>(threads_), 0);
    std::vector<std::uint64_t> transitions(static_cast<std::size_t>(threads_), 0);
    std::vector<std::atomic<std::size_t>> thread_bytes(static_cast<std::size_t>(threads_));
    for (auto& b : thread_bytes) b = 0;
    std::vector<std::size_t> thread_peak(static_cast<std::size_t>(threads_), 0);
    if (progress_ != nullptr) progress_->begin(label, n);

    run_on_threads(threads_, [&](int t) {
      auto& mine = buckets_[static_cast<std::size_t>(t)];
      for (auto& bucket : mine) bucket.clear();
      std::uint64_t my_edges = 0;
      std::uint64_t my_transitions = 0;
      auto emit = [&](const State& successor, unsigned edge_count) {
        mine[static_cast<std::size_t>(successor.hash() >> (64 - kBucketBits))].push_back(successor);
        my_edges += edge_count;
        ++my_transitions;
      };
      while (stop.load(std::memory_order_relaxed) == static_cast<int>(RunStatus::Complete)) {
        const std::size_t begin = next_chunk.fetch_add(kChunk, std::memory_order_relaxed);
        if (begin >= n) break;
        const std::size_t end = std::min(n, begin + kChunk);
        for (std::size_t k = begin; k < end; ++k) expand(current[k], emit);

        std::size_t bytes = 0;
        for (const auto& bucket : mine) bytes += bucket.capacity() * sizeof(State);
        thread_bytes[static_cast<std::size_t>(t)].store(bytes, std::memory_order_relaxed);
        std::size_t total = held_bytes + resident_bytes();
        for (const auto& b : thread_bytes) total += b.load(std::memory_order_relaxed);
        thread_peak[static_cast<std::size_t>(t)] = std::max(thread_peak[static_cast<std::size_t>(t)], total);
        RunStatus status = budget_.check_time();
        if (status == RunStatus::Complete && budget_.memory_exceeded(total)) {
          status = RunStatus::OutOfMemory;
        }
        if (status != RunStatus::Complete) stop.store(static_cast<int>(status));
        if (t == 0 && progress_ != nullptr) progress_->advance(std::min(n, end));
      }
      edges[static_cast<std::size_t>(t)] = my_edges;
      transitions[static_cast<std::size_t>(t)] = my_transitions;
    });
    if (progress_ != nullptr) progress_->end();
    for (std::size_t peak : thread_peak) peak_bytes_ = std::max(peak_bytes_, peak);
    const auto status = static_cast<RunStatus>(stop.load());
    if (status != RunStatus::Complete) return status;
    for (int t = 0; t < threads_; ++t) {
      counts.edges += edges[static_cast<std::size_t>(t)];
      counts.transitions += transitions[static_cast<std::size_t>(t)];
    }

    std::atomic<std::size_t> next_bucket{0};
    run_on_threads(threads_, [&](int t) {
      FlatStateSet<W>& seen = dedup_[static_cast<std::size_t>(t)];
      auto& split = split_[static_cast<std::size_t>(t)];
      while (true) {
        const std::size_t b = next_bucket.fetch_add(1, std::memory_order_relaxed);
        if (b >= kBuckets) break;
        for (auto& sub : split) sub.clear();
        for (const auto& per_thread : buckets_) {
          for (const State& s : per_thread[b]) {
            split[static_cast<std::size_t>((s.hash() >> (64 - kBucketBits - kSubBucketBits)) &
                                           (kSubBuckets - 1))]
                .push_back(s);
          }
        }
        std::vector<State>& out = unique_[b];
        out.clear();
        for (const auto& sub : split) {
          seen.reset(sub.size());
          for (const State& s : sub) {
            if (seen.insert(s)) out.push_back(s);
          }
        }
        if (sorted_output_) std::sort(out.begin(), out.end());
      }
    });
    std::size_t total = 0;
    for (const auto& out : unique_) total += out.size();
    next.clear();
    next.reserve(total);
    for (const auto& out : unique_) next.insert(next.end(), out.begin(), out.end());
    peak_bytes_ = std::max(peak_bytes_, held_bytes + resident_bytes() + next.capacity() * sizeof(State));
    return RunStatus::Complete;
  }

  std::size_t peak_bytes() const { return peak_bytes_; }

  /// Bytes of the buffers this engine keeps between layers.
  std::size_t resident_bytes() const {
    std::size_t bytes = 0;
    for (const auto& out : unique_) bytes += out.capacity() * sizeof(State);
    for (const auto& d : dedup_) bytes += d.memory_bytes();
    for (const auto& per_thread : split_) {
      for (const auto& sub : per_thread) bytes += sub.capacity() * sizeof(State);
    }
    return bytes;
  }

 private:
  int threads_;
  Budget budget_;
  ProgressObserver* progress_;
  bool sorted_output_;
  std::vector<std::vector<std::vector<State>>> buckets_;  // [thread][bucket]
  std::vector<FlatStateSet<W>> dedup_;                    // [thread]
  std::vector<std::vector<std::vector<State>>> split_;    // [thread][sub-bucket]
  std::vector<std::vector<State>> unique_;                // [bucket]
  std::size_t peak_bytes_ = 0;
};

}  // namespace trussplan::detail
