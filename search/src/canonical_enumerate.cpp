#include "trussplan/search/canonical_enumerate.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <limits>

#include "layered_closure.hpp"
#include "trussplan/search/canonical_form.hpp"

namespace trussplan {

using boost::multiprecision::cpp_int;
using detail::seconds_since;

boost::multiprecision::cpp_int CanonicalEnumeration::sequences() const {
  return alive_counted() && !alive_paths.empty() ? alive_paths.back().value_or(0) : cpp_int(0);
}

std::uint64_t CanonicalEnumeration::alive_states() const {
  std::uint64_t n = 0;
  for (const auto& a : alive)
    n += a.value_or(0);
  return n;
}

std::uint64_t CanonicalEnumeration::completable_states() const {
  std::uint64_t n = 0;
  for (const auto& c : completable)
    n += c.value_or(0);
  return n;
}

bool CanonicalEnumeration::reachable_counted() const {
  return forward && forward->status == RunStatus::Complete;
}

template <int W>
std::vector<Symmetry> enumeration_symmetries(const RuleTables<W>& rules,
                                             std::optional<PieceId> first_piece) {
  std::vector<Symmetry> group;
  for (Symmetry& g : vertical_symmetries(rules.structure())) {
    if (!first_piece || g.piece_image[static_cast<std::size_t>(*first_piece)] == *first_piece)
      group.push_back(std::move(g));
  }
  return group;
}

namespace {

template <int W>
using Expander = detail::LayerExpander<W>;

template <int W>
detail::SegmentedLayer<W> one_state_layer(const Bits<W>& s) {
  detail::SegmentedLayer<W> layer;
  layer.segments.resize(Expander<W>::kBuckets);
  layer.segments[Expander<W>::bucket_of(s)].push_back(s);
  return layer;
}

/// Runs body(index) for every index below `n`, shared out among `threads` threads.
void for_each_index(int threads, std::size_t n, const std::function<void(std::size_t)>& body) {
  std::atomic<std::size_t> next{0};
  detail::run_on_threads(threads, [&](int) {
    for (std::size_t at = next++; at < n; at = next++)
      body(at);
  });
}

/// The actual states a layer of canonical states stands for: the sum of their orbits' sizes.
template <int W>
std::uint64_t orbit_total(const CanonicalForm<W>& form, const detail::SegmentedLayer<W>& layer,
                          int threads) {
  std::atomic<std::uint64_t> total{0};
  for_each_index(threads, layer.segments.size(), [&](std::size_t b) {
    std::uint64_t mine = 0;
    for (const Bits<W>& s : layer.segments[b])
      mine += static_cast<std::uint64_t>(form(s).orbit);
    total += mine;
  });
  return total;
}

/// Every canonical state that can still be completed, by layers from the complete truss down,
/// into `layers` (each sorted within its buckets); records the counts of each finished layer.
template <int W>
RunStatus backward_pass(const RuleTables<W>& rules, const CanonicalForm<W>& form,
                        const EnumerationOptions& options,
                        std::vector<detail::SegmentedLayer<W>>& layers, CanonicalEnumeration& out) {
  const int tasks = rules.task_count();
  const int threads = std::max(1, options.threads);
  layers[static_cast<std::size_t>(tasks)] = one_state_layer(rules.complete_state());
  out.completable[static_cast<std::size_t>(tasks)] = 1;
  out.canonical_completable[static_cast<std::size_t>(tasks)] = 1;
  const auto expand = [&](const Bits<W>& s, auto& emit) {
    typename CanonicalForm<W>::Images images;
    form.images(s, images);
    rules.for_each_predecessor(s, [&](int rule, const Bits<W>&, unsigned) {
      emit(form.neighbour(images, rule).state, 1);
    });
  };
  Expander<W> expander(threads, options.budget, options.progress, true);
  std::size_t held = layers[static_cast<std::size_t>(tasks)].memory_bytes();
  RunStatus status = RunStatus::Complete;
  for (int k = tasks; k > 0 && status == RunStatus::Complete; --k) {
    detail::SegmentedLayer<W>& below = layers[static_cast<std::size_t>(k) - 1];
    LayerCounts ignored;
    status =
        expander.expand_layer("back " + std::to_string(k) + "/" + std::to_string(tasks),
                              layers[static_cast<std::size_t>(k)], below, ignored, held, expand);
    if (status != RunStatus::Complete) break;
    // Kept to the end of the alive pass: the doubling's slack would be a third of the memory.
    for (auto& segment : below.segments)
      segment.shrink_to_fit();
    held += below.memory_bytes();
    out.canonical_completable[static_cast<std::size_t>(k) - 1] = below.size();
    out.completable[static_cast<std::size_t>(k) - 1] = orbit_total(form, below, threads);
  }
  out.peak_bytes = std::max(out.peak_bytes, expander.peak_bytes());
  return status;
}

/// The random-walk completion probability (score.hpp) of the empty state, down the backward
/// layers: P(complete) = 1, and a canonical completable state's P is the sum of its completable
/// successors' P over the number of pieces feasible there. A symmetry maps the walks from a
/// state onto those from its image, so P is the same on a whole orbit and the canonical states
/// carry it; a successor whose canonical form the layer above lacks is a dead end (0). Holds the
/// values of two layers at a time, by bucket and index as the layers hold their states.
template <int W>
RunStatus probability_pass(const RuleTables<W>& rules, const CanonicalForm<W>& form,
                           const EnumerationOptions& options,
                           const std::vector<detail::SegmentedLayer<W>>& layers,
                           std::size_t held_bytes, CanonicalEnumeration& out) {
  using Values = std::vector<std::vector<double>>;
  constexpr std::size_t kPollEvery = 2048;
  const int tasks = rules.task_count();
  const int threads = std::max(1, options.threads);
  std::optional<Bits<W>> first;
  if (options.first_piece) first = first_piece_state(rules, *options.first_piece);
  Values above(Expander<W>::kBuckets);
  above[Expander<W>::bucket_of(rules.complete_state())] = {1.0};
  std::atomic<int> stop{static_cast<int>(RunStatus::Complete)};
  for (int k = tasks - 1; k >= 0; --k) {
    const detail::SegmentedLayer<W>& layer = layers[static_cast<std::size_t>(k)];
    const detail::SegmentedLayer<W>& upper = layers[static_cast<std::size_t>(k) + 1];
    const std::size_t values_bytes = (layer.size() + upper.size()) * sizeof(double);
    const auto probability_of = [&](const Bits<W>& s, typename CanonicalForm<W>::Images& images) {
      form.images(s, images);
      unsigned feasible = 0;
      double sum = 0.0;
      rules.for_each_successor(s, [&](int rule, const Bits<W>& next, unsigned) {
        if (first && k == 0 && next != *first) return;  // the walk starts with that piece
        ++feasible;
        const Bits<W> t = form.neighbour(images, rule).state;
        const std::size_t b = Expander<W>::bucket_of(t);
        const auto& known = upper.segments[b];
        const auto at = std::lower_bound(known.begin(), known.end(), t);
        if (at != known.end() && *at == t)
          sum += above[b][static_cast<std::size_t>(at - known.begin())];
      });
      return feasible == 0 ? 0.0 : sum / static_cast<double>(feasible);
    };
    if (options.progress != nullptr)
      options.progress->begin("score " + std::to_string(k) + "/" + std::to_string(tasks),
                              layer.size());
    std::atomic<std::size_t> next_bucket{0};
    std::atomic<std::size_t> done{0};
    Values here(Expander<W>::kBuckets);
    detail::run_on_threads(threads, [&](int t) {
      typename CanonicalForm<W>::Images images;
      for (std::size_t b = next_bucket++; b < layer.segments.size(); b = next_bucket++) {
        const auto& states = layer.segments[b];
        here[b].resize(states.size());
        for (std::size_t i = 0; i < states.size(); ++i) {
          if (i % kPollEvery == 0) {
            if (stop.load(std::memory_order_relaxed) != static_cast<int>(RunStatus::Complete))
              return;
            const RunStatus status =
                detail::budget_status(options.budget, held_bytes + values_bytes);
            if (status != RunStatus::Complete) stop.store(static_cast<int>(status));
          }
          here[b][i] = probability_of(states[i], images);
        }
        done += states.size();
        if (t == 0 && options.progress != nullptr) options.progress->advance(done.load());
      }
    });

    if (options.progress != nullptr) options.progress->end();
    const auto status = static_cast<RunStatus>(stop.load());
    if (status != RunStatus::Complete) return status;
    out.peak_bytes = std::max(out.peak_bytes, held_bytes + values_bytes);
    above = std::move(here);
  }
  // Layer 0 holds the empty state exactly when it can be completed.
  out.completion_probability =
      layers[0].size() == 1 ? above[Expander<W>::bucket_of(Bits<W>{})][0] : 0.0;
  return RunStatus::Complete;
}

/// A layer of the alive pass: per bucket (Expander::bucket_of), its canonical states in order,
/// with their orbits' sizes; and by index over the buckets in turn, the paths into each orbit.
template <int W>
struct AliveLayer {
  struct Entry {
    Bits<W> state;
    std::uint32_t orbit;
  };
  std::vector<std::vector<Entry>> buckets;
  std::vector<cpp_int> paths;

  std::size_t size() const { return paths.size(); }
  /// An estimate (the paths' limbs bounded by their largest value's).
  std::size_t memory_bytes(std::size_t limb_bytes) const {
    std::size_t n = 0;
    for (const auto& b : buckets)
      n += b.capacity() * sizeof(Entry);
    return n + paths.capacity() * (sizeof(cpp_int) + limb_bytes);
  }
};

/// A successor found from an alive state, before it is known to be alive.
template <int W>
struct Emission {
  Bits<W> state;         // canonical
  std::uint32_t source;  // index of the alive state it leaves, in its layer
  std::uint8_t orbit;    // the successor's orbit size
  std::uint8_t edges;    // task-direction edges into it, times the source's orbit size
};

/// One step of the alive pass: the successors of `current` (layer k) whose canonical forms
/// `completable` (backward layer k + 1) holds, into `next`. Adds the edges between the two
/// layers to `edges`. Phase 1 (parallel over chunks) emits every canonical successor into its
/// bucket; phase 2 (parallel over buckets) sorts each bucket, merges it with the completable
/// bucket and sums the paths of equal successors' sources.
template <int W>
class AliveStep {
 public:
  AliveStep(const RuleTables<W>& rules, const CanonicalForm<W>& form,
            const EnumerationOptions& options)
      : rules_(rules),
        form_(form),
        options_(options),
        threads_(std::max(1, options.threads)),
        emitted_(static_cast<std::size_t>(threads_),
                 std::vector<std::vector<Emission<W>>>(Expander<W>::kBuckets)) {
    if (options.first_piece) first_ = first_piece_state(rules, *options.first_piece);
  }

  RunStatus run(int k, const AliveLayer<W>& current, const detail::SegmentedLayer<W>& completable,
                AliveLayer<W>& next, std::uint64_t& edges, std::size_t held_bytes) {
    if (current.size() > std::numeric_limits<std::uint32_t>::max())
      return RunStatus::OutOfMemory;  // the sources' indices would wrap
    const std::string label =
        "alive " + std::to_string(k) + "/" + std::to_string(rules_.task_count());
    RunStatus status = emit_successors(k, current, held_bytes, label);
    if (status == RunStatus::Complete)
      status = merge(current, completable, next, edges, held_bytes);
    return status;
  }

  std::size_t peak_bytes() const { return peak_bytes_; }

 private:
  static constexpr std::size_t kChunk = 2048;

  std::size_t emitted_bytes() const {
    std::size_t n = 0;
    for (const auto& per_thread : emitted_)
      for (const auto& bucket : per_thread)
        n += bucket.capacity() * sizeof(Emission<W>);
    return n;
  }

  RunStatus emit_successors(int k, const AliveLayer<W>& current, std::size_t held_bytes,
                            const std::string& label) {
    struct Chunk {
      std::size_t bucket, begin, end, first_index;
    };
    std::vector<Chunk> chunks;
    std::size_t index = 0;
    for (std::size_t b = 0; b < current.buckets.size(); ++b) {
      for (std::size_t at = 0; at < current.buckets[b].size(); at += kChunk) {
        const std::size_t end = std::min(current.buckets[b].size(), at + kChunk);
        chunks.push_back({b, at, end, index});
        index += end - at;
      }
    }
    if (options_.progress != nullptr) options_.progress->begin(label, index);
    std::atomic<std::size_t> next_chunk{0};
    std::atomic<std::size_t> done{0};
    std::atomic<int> stop{static_cast<int>(RunStatus::Complete)};
    std::vector<std::atomic<std::size_t>> thread_bytes(static_cast<std::size_t>(threads_));
    detail::run_on_threads(threads_, [&](int t) {
      auto& mine = emitted_[static_cast<std::size_t>(t)];
      for (auto& bucket : mine)
        bucket.clear();
      typename CanonicalForm<W>::Images images;
      while (stop.load(std::memory_order_relaxed) == static_cast<int>(RunStatus::Complete)) {
        const std::size_t c = next_chunk++;
        if (c >= chunks.size()) break;
        const Chunk& chunk = chunks[c];
        for (std::size_t at = chunk.begin; at < chunk.end; ++at) {
          const auto& from = current.buckets[chunk.bucket][at];
          const auto source = static_cast<std::uint32_t>(chunk.first_index + at - chunk.begin);
          form_.images(from.state, images);
          rules_.for_each_successor(from.state, [&](int rule, const Bits<W>& s, unsigned dirs) {
            if (first_ && k == 0 && s != *first_) return;
            const auto to = form_.neighbour(images, rule);
            mine[Expander<W>::bucket_of(to.state)].push_back(
                {to.state, source, static_cast<std::uint8_t>(to.orbit),
                 static_cast<std::uint8_t>(detail::direction_count(dirs) * from.orbit)});
          });
        }
        std::size_t bytes = 0;
        for (const auto& bucket : mine)
          bytes += bucket.capacity() * sizeof(Emission<W>);
        thread_bytes[static_cast<std::size_t>(t)].store(bytes, std::memory_order_relaxed);
        std::size_t total = held_bytes;
        for (const auto& b : thread_bytes)
          total += b.load(std::memory_order_relaxed);
        peak_.store(std::max(peak_.load(std::memory_order_relaxed), total),
                    std::memory_order_relaxed);
        const RunStatus status = detail::budget_status(options_.budget, total);
        if (status != RunStatus::Complete) stop.store(static_cast<int>(status));
        done += chunk.end - chunk.begin;
        if (t == 0 && options_.progress != nullptr) options_.progress->advance(done.load());
      }
    });
    if (options_.progress != nullptr) options_.progress->end();
    peak_bytes_ = std::max(peak_bytes_, peak_.load());
    return static_cast<RunStatus>(stop.load());
  }

  RunStatus merge(const AliveLayer<W>& current, const detail::SegmentedLayer<W>& completable,
                  AliveLayer<W>& next, std::uint64_t& edges, std::size_t held_bytes) {
    const std::size_t buckets = Expander<W>::kBuckets;
    next.buckets.assign(buckets, {});
    std::vector<std::vector<cpp_int>> paths(buckets);
    std::vector<std::uint64_t> bucket_edges(buckets, 0);
    const std::size_t counted = held_bytes + emitted_bytes();
    std::atomic<std::size_t> grown{0};
    std::atomic<int> stop{static_cast<int>(RunStatus::Complete)};
    for_each_index(threads_, buckets, [&](std::size_t b) {
      if (stop.load(std::memory_order_relaxed) != static_cast<int>(RunStatus::Complete)) return;
      std::size_t total = 0;
      for (const auto& per_thread : emitted_)
        total += per_thread[b].size();
      const RunStatus status = detail::budget_status(options_.budget, counted + grown.load(),
                                                     total * sizeof(Emission<W>));
      if (status != RunStatus::Complete) {
        stop.store(static_cast<int>(status));
        return;
      }
      std::vector<Emission<W>> all;
      all.reserve(total);
      for (const auto& per_thread : emitted_)
        all.insert(all.end(), per_thread[b].begin(), per_thread[b].end());
      std::sort(all.begin(), all.end(),
                [](const Emission<W>& x, const Emission<W>& y) { return x.state < y.state; });
      const auto& known = completable.segments[b];
      std::size_t j = 0;
      for (std::size_t at = 0; at < all.size();) {
        std::size_t end = at + 1;
        while (end < all.size() && all[end].state == all[at].state)
          ++end;
        while (j < known.size() && known[j] < all[at].state)
          ++j;
        if (j < known.size() && known[j] == all[at].state) {
          cpp_int sum = 0;
          for (std::size_t e = at; e < end; ++e) {
            sum += current.paths[all[e].source];
            bucket_edges[b] += all[e].edges;
          }
          next.buckets[b].push_back({all[at].state, all[at].orbit});
          paths[b].push_back(std::move(sum));
        }
        at = end;
      }
      grown += next.buckets[b].capacity() * sizeof(typename AliveLayer<W>::Entry) +
               paths[b].capacity() * sizeof(cpp_int);
    });
    peak_bytes_ = std::max(peak_bytes_, counted + grown.load() + emitted_bytes());
    const auto status = static_cast<RunStatus>(stop.load());
    if (status != RunStatus::Complete) return status;
    next.paths.clear();
    for (std::size_t b = 0; b < buckets; ++b) {
      edges += bucket_edges[b];
      for (cpp_int& p : paths[b])
        next.paths.push_back(std::move(p));
    }
    return RunStatus::Complete;
  }

  const RuleTables<W>& rules_;
  const CanonicalForm<W>& form_;
  const EnumerationOptions& options_;
  int threads_;
  std::optional<Bits<W>> first_;
  std::vector<std::vector<std::vector<Emission<W>>>> emitted_;  // [thread][bucket]
  std::atomic<std::size_t> peak_{0};
  std::size_t peak_bytes_ = 0;
};

/// The bytes a cpp_int holding `value` may take beyond its own object, at most.
std::size_t limb_bytes(const cpp_int& value) {
  return value == 0 ? 0 : (boost::multiprecision::msb(value) / 64 + 1) * sizeof(std::uint64_t);
}

/// The alive states and the paths into them, by layers from the empty state up, each step
/// entering only the canonical states of `layers` (freed as the pass leaves them).
template <int W>
RunStatus alive_pass(const RuleTables<W>& rules, const CanonicalForm<W>& form,
                     const EnumerationOptions& options,
                     std::vector<detail::SegmentedLayer<W>>& layers, CanonicalEnumeration& out) {
  const int tasks = rules.task_count();
  AliveLayer<W> current;
  current.buckets.resize(Expander<W>::kBuckets);
  if (layers[0].size() == 1) {  // the empty state can be completed
    current.buckets[Expander<W>::bucket_of(Bits<W>{})].push_back({Bits<W>{}, 1});
    current.paths.push_back(1);
  }
  out.alive[0] = current.size();
  out.alive_paths[0] = cpp_int(current.size());
  AliveStep<W> step(rules, form, options);
  std::size_t held = 0;
  for (const auto& layer : layers)
    held += layer.memory_bytes();
  std::uint64_t edges = 0;
  RunStatus status = RunStatus::Complete;
  for (int k = 0; k < tasks; ++k) {
    const auto& completable = layers[static_cast<std::size_t>(k) + 1];
    AliveLayer<W> next;
    const std::size_t limbs = limb_bytes(*out.alive_paths[static_cast<std::size_t>(k)]);
    status = step.run(k, current, completable, next, edges, held + current.memory_bytes(limbs));
    if (status != RunStatus::Complete) break;
    std::uint64_t states = 0;
    cpp_int paths = 0;
    for (const auto& bucket : next.buckets)
      for (const auto& entry : bucket)
        states += entry.orbit;
    for (const cpp_int& p : next.paths)
      paths += p;
    out.alive[static_cast<std::size_t>(k) + 1] = states;
    out.alive_paths[static_cast<std::size_t>(k) + 1] = std::move(paths);
    // The backward layer below is no longer needed.
    held -= layers[static_cast<std::size_t>(k)].memory_bytes();
    layers[static_cast<std::size_t>(k)] = {};
    current = std::move(next);
  }
  out.peak_bytes = std::max(out.peak_bytes, step.peak_bytes());
  if (status != RunStatus::Complete) return status;
  out.alive_edges = edges;
  // A first piece that leads nowhere leaves no state on a complete sequence, not even the empty
  // one (as AliveGraph has it).
  if (*out.alive.back() == 0) {
    for (auto& a : out.alive)
      a = 0;
    for (auto& p : out.alive_paths)
      p = cpp_int(0);
  }
  return RunStatus::Complete;
}

/// Every canonical state reachable from the empty state, by layers up (two at a time), as the
/// forward pass of the direct enumeration counts them: each layer's orbit sizes summed, and the
/// task-direction edges leaving it (an orbit's states have the same, so each canonical state's
/// count its orbit's size times).
template <int W>
EnumerationSummary reachable_pass(const RuleTables<W>& rules, const CanonicalForm<W>& form,
                                  const EnumerationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const int threads = std::max(1, options.threads);
  std::optional<Bits<W>> first;
  if (options.first_piece) first = first_piece_state(rules, *options.first_piece);
  const auto expand = [&](const Bits<W>& s, auto& emit) {
    typename CanonicalForm<W>::Images images;
    form.images(s, images);
    const auto orbit = static_cast<unsigned>(form.canonical(images).orbit);
    const bool empty = s == Bits<W>{};
    rules.for_each_successor(s, [&](int rule, const Bits<W>& next, unsigned dirs) {
      if (first && empty && next != *first) return;  // the assembly starts with that piece
      emit(form.neighbour(images, rule).state, detail::direction_count(dirs) * orbit);
    });
  };
  EnumerationSummary summary;
  Expander<W> expander(threads, options.budget, options.progress, false);
  detail::SegmentedLayer<W> current = one_state_layer(Bits<W>{});
  for (int k = 0;; ++k) {
    LayerCounts counts;
    counts.states = orbit_total(form, current, threads);
    if (counts.states == 0) break;
    detail::SegmentedLayer<W> next;
    summary.status = expander.expand_layer(
        "reachable " + std::to_string(k) + "/" + std::to_string(rules.task_count()), current, next,
        counts, current.memory_bytes(), expand);
    if (summary.status != RunStatus::Complete) break;
    counts.transitions = 0;  // between canonical states: not the direct pass's count
    summary.layers.push_back(counts);
    current = std::move(next);
  }
  summary.peak_bytes = expander.peak_bytes();
  summary.seconds = seconds_since(start);
  summary.phase_seconds = expander.phase_seconds();
  return summary;
}

}  // namespace

template <int W>
CanonicalEnumeration enumerate_canonical(const RuleTables<W>& rules,
                                         const std::vector<Symmetry>& group,
                                         const EnumerationOptions& options,
                                         CanonicalPasses passes) {
  const CanonicalForm<W> form(rules, group);
  CanonicalEnumeration out;
  out.symmetries = form.group_order();
  const auto layer_count = static_cast<std::size_t>(rules.task_count()) + 1;
  out.completable.assign(layer_count, std::nullopt);
  out.canonical_completable.assign(layer_count, std::nullopt);
  out.alive.assign(layer_count, std::nullopt);
  out.alive_paths.assign(layer_count, std::nullopt);
  std::vector<detail::SegmentedLayer<W>> layers(layer_count);

  auto start = std::chrono::steady_clock::now();
  out.status = backward_pass(rules, form, options, layers, out);
  out.backward_seconds = seconds_since(start);
  if (out.status != RunStatus::Complete) {
    out.stopped_in = "the backward pass";
    return out;
  }
  if (passes.completion_probability) {
    start = std::chrono::steady_clock::now();
    std::size_t held = 0;
    for (const auto& layer : layers)
      held += layer.memory_bytes();
    out.status = probability_pass(rules, form, options, layers, held, out);
    out.probability_seconds = seconds_since(start);
    if (out.status != RunStatus::Complete) {
      out.stopped_in = "the score pass";
      return out;
    }
  }
  start = std::chrono::steady_clock::now();
  out.status = alive_pass(rules, form, options, layers, out);
  out.alive_seconds = seconds_since(start);
  if (out.status != RunStatus::Complete) {
    out.stopped_in = "the alive pass";
    return out;
  }
  if (passes.reachable) {
    layers.clear();
    out.forward = reachable_pass(rules, form, options);
    out.peak_bytes = std::max(out.peak_bytes, out.forward->peak_bytes);
    out.status = out.forward->status;
    if (out.status != RunStatus::Complete) out.stopped_in = "the reachable pass";
  }
  return out;
}

#define TRUSSPLAN_INSTANTIATE(W)                                                     \
  template std::vector<Symmetry> enumeration_symmetries<W>(const RuleTables<W>&,     \
                                                           std::optional<PieceId>);  \
  template CanonicalEnumeration enumerate_canonical<W>(                              \
      const RuleTables<W>&, const std::vector<Symmetry>&, const EnumerationOptions&, \
      CanonicalPasses);
TRUSSPLAN_FOR_EACH_WORD_COUNT(TRUSSPLAN_INSTANTIATE)
#undef TRUSSPLAN_INSTANTIATE

}  // namespace trussplan
