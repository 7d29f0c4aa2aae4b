#include "trussplan/search/pareto.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "cost_to_go.hpp"
#include "first_piece_orbits.hpp"
#include "state_stability.hpp"
#include "task_cost_model.hpp"
#include "trussplan/search/state_graph.hpp"

namespace trussplan {
namespace {

using namespace detail;

double tolerance(double v) {
  return 1e-9 * std::max(1.0, std::abs(v));
}

/// A label of a node: the two costs of the rest of the assembly, and the successor label it
/// extends (at the goal: no successor).
template <int W>
struct Label {
  double first;
  double second;
  typename AliveGraph<W>::Id target;
  std::uint32_t target_label;  // index within the target node's labels
  std::int32_t rule;
  std::uint16_t target_pose;  // index of the pose among the target's entry poses
  std::uint8_t slot;
};

/// Sorts `labels` and keeps the non-dominated ones, in place.
template <typename L>
void keep_non_dominated(std::vector<L>& labels) {
  std::sort(labels.begin(), labels.end(), [](const L& x, const L& y) {
    return x.first != y.first ? x.first < y.first : x.second < y.second;
  });
  std::size_t kept = 0;
  for (std::size_t k = 0; k < labels.size(); ++k) {
    const L& x = labels[k];
    if (!std::isfinite(x.first) || !std::isfinite(x.second)) continue;
    if (kept > 0 && !(x.second < labels[kept - 1].second - tolerance(labels[kept - 1].second))) {
      continue;  // no better in the second term than a point at most as costly in the first
    }
    // x is better in the second term; it also replaces kept points of (nearly) the same first.
    while (kept > 0 && x.first <= labels[kept - 1].first + tolerance(labels[kept - 1].first))
      --kept;
    labels[kept++] = x;
  }
  labels.resize(kept);
}

template <int W>
struct PassOutcome {
  std::vector<ParetoPoint> points;
  bool feasible = false;
};

/// One backward pass over `g` (first piece fixed or free), fronts read off at the source.
template <int W>
PassOutcome<W> pareto_on_graph(const RuleTables<W>& rules, const AliveGraph<W>& g,
                               TaskCostModel<W>& model_a, TaskCostModel<W>& model_b,
                               PieceId fixture, const ParetoOptions& options,
                               ParetoStatistics& stats, RunStatus& run_status) {
  using Id = typename AliveGraph<W>::Id;
  using L = Label<W>;
  PassOutcome<W> out;
  if (!g.feasible()) return out;
  out.feasible = true;
  const std::size_t n = g.size();
  const std::vector<std::vector<int>> entry = entry_poses(rules, g, model_a);
  // labels[id] holds every entry pose's labels one after the other; begin[id][k] is where pose
  // k's start (begin[id].back() is the end).
  std::vector<std::vector<L>> labels(n);
  std::vector<std::vector<std::uint32_t>> begin(n);
  std::size_t label_bytes = 0;
  std::size_t index_bytes = 0;
  for (const auto& poses : entry)
    index_bytes += poses.size() * sizeof(int) + sizeof(poses);

  struct Candidate {
    int pose;
    double paid_a;
    double paid_b;
    std::int32_t rule;
    std::uint8_t slot;
    Id target;
    std::uint16_t target_pose;
  };
  // Each state's stability under either cost, analysed once each on the run's threads.
  std::vector<double> stability_a;
  std::vector<double> stability_b;
  for (auto [model, values] :
       {std::pair{&model_a, &stability_a}, std::pair{&model_b, &stability_b}}) {
    if (!model->weights().uses(CostTerm::Stability)) continue;
    std::vector<double>* known =
        options.deflections != nullptr ? &options.deflections->by_fixture[fixture] : nullptr;
    run_status =
        stability_of_states(g, *model, fixture, options.budget, options.threads, *values, known);
    if (run_status != RunStatus::Complete) return out;
    index_bytes += values->size() * sizeof(double);
  }
  if (options.deflections != nullptr) index_bytes += options.deflections->memory_bytes();
  const auto stability = [](const std::vector<double>& values, Id id) {
    return values.empty() ? 0.0 : values[id];
  };
  std::vector<Candidate> candidates;
  auto gather = [&](Id id, bool first_task) {
    candidates.clear();
    const std::vector<std::uint64_t> present = model_a.present(g.state(id));
    for (const auto& e : g.out_edges(id)) {
      const TaskRule<W>& r = rules.rule(e.rule);
      double paid_a = 0.0;
      double paid_b = 0.0;
      if (!first_task) {
        const int added = model_a.struts_added(present, e.rule);
        paid_a = model_a.install(added) + stability(stability_a, e.target);
        paid_b = model_b.install(added) + stability(stability_b, e.target);
      }
      const auto& target_poses = entry[e.target];
      for (int d = 0; d < r.direction_count; ++d) {
        if (!(e.directions & (1u << d))) continue;
        const int q = model_a.pose_of(e.rule, d);
        if (!model_a.reachable(q)) continue;
        const auto at =
            std::lower_bound(target_poses.begin(), target_poses.end(), q) - target_poses.begin();
        candidates.push_back({q, paid_a, paid_b, e.rule, static_cast<std::uint8_t>(d), e.target,
                              static_cast<std::uint16_t>(at)});
      }
    }
  };
  std::vector<L> merged;
  // The candidates' label lists, each sorted by first term (so its second term decreases), are
  // merged in that order through a heap of their heads and swept as keep_non_dominated does; a
  // list whose cheapest second term can no longer beat the last kept label is dropped whole
  // (every label left in it is dominated). The result is keep_non_dominated's on the union.
  struct Head {
    double first;
    double second;
    std::uint32_t list;
    std::uint32_t at;
  };
  struct List {
    double step_a;
    double step_b;
    std::uint32_t end;
    double min_second;  // the list's last (cheapest) second term, step included
  };
  std::vector<Head> heads;
  std::vector<List> lists;
  const auto later = [](const Head& x, const Head& y) {
    return x.first != y.first ? x.first > y.first : x.second > y.second;
  };
  // Every non-dominated label reached from entry pose `from` (-1: the first task, which pays no
  // motion), into `merged`.
  auto merge = [&](int from, double inertia_a, double inertia_b) {
    merged.clear();
    heads.clear();
    lists.clear();
    for (const Candidate& c : candidates) {
      const double step_a = from < 0 ? 0.0 : model_a.motion(from, c.pose, inertia_a) + c.paid_a;
      const double step_b = from < 0 ? 0.0 : model_b.motion(from, c.pose, inertia_b) + c.paid_b;
      const auto list = static_cast<std::uint32_t>(lists.size());
      lists.push_back({step_a, step_b, 0, 0.0});
      if (!std::isfinite(step_a) || !std::isfinite(step_b)) continue;
      const auto& target_begin = begin[c.target];
      const std::uint32_t lo = target_begin[c.target_pose];
      const std::uint32_t hi = target_begin[static_cast<std::size_t>(c.target_pose) + 1];
      if (lo == hi) continue;
      const std::vector<L>& target_labels = labels[c.target];
      lists.back().end = hi;
      lists.back().min_second = step_b + target_labels[hi - 1].second;
      heads.push_back(
          {step_a + target_labels[lo].first, step_b + target_labels[lo].second, list, lo});
    }
    std::make_heap(heads.begin(), heads.end(), later);
    while (!heads.empty()) {
      std::pop_heap(heads.begin(), heads.end(), later);
      Head& h = heads.back();
      const Candidate& c = candidates[h.list];
      const List& list = lists[h.list];
      if (merged.empty() || h.second < merged.back().second - tolerance(merged.back().second)) {
        while (!merged.empty() && h.first <= merged.back().first + tolerance(merged.back().first))
          merged.pop_back();
        merged.push_back({h.first, h.second, c.target, h.at, c.rule, c.target_pose, c.slot});
      }
      const double bar = merged.back().second - tolerance(merged.back().second);
      if (++h.at < list.end && list.min_second < bar) {
        const L& next = labels[c.target][h.at];
        h.first = list.step_a + next.first;
        h.second = list.step_b + next.second;
        std::push_heap(heads.begin(), heads.end(), later);
      } else {
        heads.pop_back();
      }
    }
  };

  std::vector<L> node_labels;
  if (options.progress != nullptr) options.progress->begin("pareto", n);
  for (Id id = static_cast<Id>(n); id-- > 0;) {
    if ((id & 255) == 0) {
      const RunStatus status = options.budget.check_time();
      const std::size_t bytes =
          label_bytes + index_bytes + model_a.memo_bytes() + model_b.memo_bytes();
      stats.memory_bytes = std::max(stats.memory_bytes, bytes);
      if (status != RunStatus::Complete || options.budget.memory_exceeded(bytes)) {
        run_status = status != RunStatus::Complete ? status : RunStatus::OutOfMemory;
        return out;
      }
      if (options.progress != nullptr) options.progress->advance(n - id);
    }
    if (id == g.source()) break;
    begin[id].push_back(0);
    if (id == g.goal()) {
      for (std::size_t k = 0; k < entry[id].size(); ++k) {
        labels[id].push_back({0.0, 0.0, AliveGraph<W>::kAbsent, 0, -1, 0, 0});
        begin[id].push_back(static_cast<std::uint32_t>(labels[id].size()));
      }
    } else {
      gather(id, false);
      // Each state is merged once: its inertia is computed, not memoised.
      const double inertia_a = model_a.inertia_unmemoised(g.state(id));
      const double inertia_b =
          model_b.weights().uses(CostTerm::Energy) && model_a.weights().uses(CostTerm::Energy)
              ? inertia_a
              : model_b.inertia_unmemoised(g.state(id));
      node_labels.clear();
      begin[id].reserve(entry[id].size() + 1);
      for (std::size_t k = 0; k < entry[id].size(); ++k) {
        merge(entry[id][k], inertia_a, inertia_b);
        if (options.lexicographic && merged.size() > 1) merged.resize(1);
        node_labels.insert(node_labels.end(), merged.begin(), merged.end());
        begin[id].push_back(static_cast<std::uint32_t>(node_labels.size()));
        stats.max_labels = std::max<std::uint64_t>(stats.max_labels, merged.size());
        ++stats.nodes;
      }
      labels[id].assign(node_labels.begin(), node_labels.end());
    }
    stats.labels += labels[id].size();
    label_bytes += labels[id].capacity() * sizeof(L) + begin[id].capacity() * sizeof(std::uint32_t);
  }
  stats.memory_bytes = std::max(
      stats.memory_bytes, label_bytes + index_bytes + model_a.memo_bytes() + model_b.memo_bytes());
  if (options.progress != nullptr) options.progress->end();

  // The source: the first task pays nothing. Each front point's plan, read off forward.
  gather(g.source(), true);
  merge(-1, 0.0, 0.0);
  if (options.lexicographic && merged.size() > 1) merged.resize(1);
  for (const L& front : merged) {
    ParetoPoint point{front.first, front.second, {}};
    L at = front;
    while (true) {
      point.tasks.push_back(planned_task(rules.rule(at.rule), at.slot));
      if (at.target == g.goal()) break;
      at = labels[at.target][at.target_label];
    }
    out.points.push_back(std::move(point));
  }
  return out;
}

}  // namespace

std::vector<std::size_t> non_dominated(const std::vector<std::pair<double, double>>& points) {
  struct Item {
    double first;
    double second;
    std::size_t index;
  };
  std::vector<Item> items;
  items.reserve(points.size());
  for (std::size_t k = 0; k < points.size(); ++k)
    items.push_back({points[k].first, points[k].second, k});
  keep_non_dominated(items);
  std::vector<std::size_t> out;
  for (const Item& item : items)
    out.push_back(item.index);
  return out;
}

std::size_t DeflectionsByFixture::memory_bytes() const {
  std::size_t bytes = 0;
  for (const auto& [fixture, values] : by_fixture)
    bytes += values.capacity() * sizeof(double) + 64;
  return bytes;
}

template <int W>
ParetoResult pareto_front(const RuleTables<W>& rules, const LayeredStates<W>& backward,
                          const CostEvaluator& costs, const ParetoOptions& options) {
  const bool weighted = options.first_weights && options.second_weights;
  if (!weighted && options.first_term == options.second_term) {
    throw std::invalid_argument("pareto_front: the two terms must differ");
  }
  const auto start = std::chrono::steady_clock::now();
  ParetoResult result;
  const CostWeights weights_a =
      weighted ? *options.first_weights : single_term_weights(options.first_term);
  const CostWeights weights_b =
      weighted ? *options.second_weights : single_term_weights(options.second_term);
  TaskCostModel<W> model_a(rules, costs, weights_a);
  TaskCostModel<W> model_b(rules, costs, weights_b);
  const bool fixture_matters =
      weights_a.uses(CostTerm::Stability) || weights_b.uses(CostTerm::Stability);
  std::vector<std::optional<PieceId>> runs;
  if (fixture_matters && !options.first_piece) {
    // One first piece per orbit of the symmetries that keep both costs: the images of a front's
    // plans are plans of the same two costs (first_piece_orbits.hpp).
    const FirstPieceOrbits<W> orbits(rules, {&model_a, &model_b}, first_pieces(rules, {}));
    for (PieceId p : orbits.representatives())
      runs.push_back(p);
  } else {
    runs.push_back(options.first_piece);
  }
  std::vector<ParetoPoint> all;
  CompletionOracle<W> oracle(rules, backward);  // one completable set for every first piece
  for (const auto& first : runs) {
    const AliveGraph<W> g = AliveGraph<W>::build(rules, oracle, first, options.budget);
    result.stats.alive_states = std::max<std::uint64_t>(result.stats.alive_states, g.size());
    ParetoStatistics pass_stats;
    // Complete unless the budget stopped the graph, or it had more states than its ids number.
    RunStatus status = g.status();
    PassOutcome<W> pass;
    if (status == RunStatus::Complete)
      pass = pareto_on_graph(rules, g, model_a, model_b, first.value_or(0), options, pass_stats,
                             status);
    result.stats.nodes += pass_stats.nodes;
    result.stats.labels += pass_stats.labels;
    result.stats.max_labels = std::max(result.stats.max_labels, pass_stats.max_labels);
    result.stats.memory_bytes =
        std::max(result.stats.memory_bytes, pass_stats.memory_bytes + g.memory_bytes());
    if (status != RunStatus::Complete) {
      result.run_status = status;
      all.clear();
      break;
    }
    result.feasible = result.feasible || pass.feasible;
    for (ParetoPoint& p : pass.points)
      all.push_back(std::move(p));
  }
  if (result.run_status == RunStatus::Complete) {
    std::vector<std::pair<double, double>> pairs;
    for (const ParetoPoint& p : all)
      pairs.emplace_back(p.first, p.second);
    std::vector<std::size_t> kept = non_dominated(pairs);
    if (options.lexicographic && kept.size() > 1) kept.resize(1);
    for (std::size_t k : kept) {
      all[k].first = reported_cost(all[k].first);
      all[k].second = reported_cost(all[k].second);
      result.points.push_back(std::move(all[k]));
    }
  }
  result.stats.stability_analyses = model_a.analyses() + model_b.analyses();
  result.stats.seconds = seconds_since(start);
  return result;
}

#define TRUSSPLAN_INSTANTIATE(W)                                                       \
  template ParetoResult pareto_front<W>(const RuleTables<W>&, const LayeredStates<W>&, \
                                        const CostEvaluator&, const ParetoOptions&);
TRUSSPLAN_FOR_EACH_WORD_COUNT(TRUSSPLAN_INSTANTIATE)
#undef TRUSSPLAN_INSTANTIATE

}  // namespace trussplan
