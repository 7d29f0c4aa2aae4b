#include "trussplan/search/supported_front.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <deque>
#include <optional>
#include <set>

namespace trussplan {
namespace {

/// How much more steeply than the segment between the ends a refining solve weighs an end's own
/// objective (start_between).
constexpr double kRefinement = 1000.0;

/// Two objective values closer than this are the same (sums of the same steps in another order
/// differ in the last bits), as in the bi-objective DP.
double tolerance(double v) {
  return 1e-9 * std::max(1.0, std::abs(v));
}

/// A plan found: its objectives, and whether it is proven Pareto-optimal already.
struct Found {
  double first;
  double second;
  bool pareto_optimal;
  std::vector<PlannedTask> tasks;
};

class DichotomicSearch {
 public:
  DichotomicSearch(const WeightedSolver& solve, const FrontObjectives& objectives,
                   const SupportedFrontOptions& options)
      : solve_(solve), objectives_(objectives), options_(options) {}

  SupportedFront run() {
    const auto started = std::chrono::steady_clock::now();
    const std::optional<std::size_t> a = solve_end(1.0, 0.0, 4);
    const std::optional<std::size_t> b =
        out_.infeasible || stopped_at_once() ? std::nullopt : solve_end(0.0, 1.0, 3);
    if (a && b) start_between(*a, *b);
    while (!segments_.empty() && !stopped_at_once() && !out_of_time()) {
      const auto [left, right] = segments_.front();
      segments_.pop_front();
      search_below(left, right);
    }
    finish();
    out_.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return std::move(out_);
  }

 private:
  bool stopped_at_once() const { return out_.run_status == RunStatus::Interrupted; }

  void note_stop(RunStatus status) {
    if (out_.run_status == RunStatus::Complete || status == RunStatus::Interrupted)
      out_.run_status = status;
  }

  /// One weighted solve, sharing the time left with the `waiting - 1` solves queued after it.
  PlanResult solve(double w1, double w2, std::size_t waiting) {
    ++out_.solves;
    const PlanResult r = solve_(weighted_sum(w1, options_.first, w2, options_.second),
                                options_.budget.share_of_time(std::max<std::size_t>(1, waiting)));
    if (r.status == PlanStatus::Infeasible) {
      out_.infeasible = true;
    } else if (r.status != PlanStatus::Optimal) {
      note_stop(r.run_status);
    }
    if (std::isfinite(r.lower_bound) && r.status != PlanStatus::Infeasible)
      out_.cuts.push_back({w1, w2, r.lower_bound, r.status == PlanStatus::Optimal});
    return r;
  }

  std::size_t add(const PlanResult& r, bool pareto_optimal) {
    const auto [first, second] = objectives_(r.tasks);
    found_.push_back({first, second, pareto_optimal, r.tasks});
    return found_.size() - 1;
  }

  /// One objective alone; its plan, if it found one. Proven Pareto-optimal only later, when the
  /// edge beside it is (or when it is also the other objective's optimum).
  std::optional<std::size_t> solve_end(double w1, double w2, std::size_t waiting) {
    const PlanResult r = solve(w1, w2, waiting);
    if (r.tasks.empty() || r.status == PlanStatus::Infeasible) return std::nullopt;
    const std::size_t k = add(r, false);
    if (r.status == PlanStatus::Optimal) proven_ends_.insert(k);
    return k;
  }

  bool end_proven(std::size_t k) const { return proven_ends_.count(k) > 0; }

  /// The two ends: one plan may reach both optima (the front is that one point, proven so when
  /// both solves are). Otherwise an end's objective alone has many optimal plans in general, and
  /// the one its solve kept may cost far more in the other objective than the best of them (the
  /// 3-ring's least rotation, 240 degrees: 193.7 m of translation, where 132.6 m will do). So
  /// each end is refined by a solve that also weighs the other objective, kRefinement times as
  /// steeply as the segment between the ends does: a Pareto-optimal plan (both weights positive),
  /// in general the end's lexicographic optimum. The segments between the ends and the refined
  /// ends are then searched.
  void start_between(std::size_t a, std::size_t b) {
    if (dominates(a, b) || dominates(b, a)) {
      const std::size_t ideal = dominates(b, a) ? b : a;
      found_[ideal].pareto_optimal = end_proven(a) && end_proven(b);
      return;
    }
    const std::size_t left = found_[a].first < found_[b].first ? a : b;
    const std::size_t right = left == a ? b : a;
    // The second objective's fall per unit of the first along the segment: positive.
    const double slope =
        (found_[left].second - found_[right].second) / (found_[right].first - found_[left].first);
    std::vector<std::size_t> chain{left, right};
    // Each refining solve shares the time with the other and with one segment at least.
    std::size_t waiting = 3;
    for (const auto& [w1, w2] :
         {std::pair{1.0, 1.0 / (kRefinement * slope)}, std::pair{slope / kRefinement, 1.0}}) {
      if (out_of_time()) break;
      const double scale = std::max(w1, w2);
      const PlanResult r = solve(w1 / scale, w2 / scale, waiting--);
      if (r.status == PlanStatus::Optimal) {
        chain.push_back(add(r, true));
      } else if (!r.tasks.empty()) {
        add(r, false);
      }
      if (stopped_at_once()) return;
    }
    // The chain's points that no other dominates (of equal ones the latest, a refined end's),
    // by increasing first objective, and a segment between each two neighbours.
    std::vector<std::size_t> kept;
    for (std::size_t x : chain) {
      const bool dropped = std::any_of(chain.begin(), chain.end(), [&](std::size_t y) {
        return y != x && dominates(y, x) && (!dominates(x, y) || y > x);
      });
      if (!dropped) kept.push_back(x);
    }
    std::sort(kept.begin(), kept.end(),
              [&](std::size_t x, std::size_t y) { return found_[x].first < found_[y].first; });
    for (std::size_t k = 1; k < kept.size(); ++k)
      push_segment(kept[k - 1], kept[k]);
  }

  /// True, and noted as the stop, once the front's time is out: no solve starts after it (a
  /// solve started late would still take its quarter second of completions).
  bool out_of_time() {
    const RunStatus status = options_.budget.check_time();
    if (status == RunStatus::Complete) return false;
    note_stop(status);
    return true;
  }

  /// x at most as dear as y in both objectives (within the tolerance).
  bool dominates(std::size_t x, std::size_t y) const {
    const Found& p = found_[x];
    const Found& q = found_[y];
    return p.first <= q.first + tolerance(q.first) && p.second <= q.second + tolerance(q.second);
  }

  /// Queues the segment between x and y when each is cheaper than the other in one objective
  /// (the cheaper in the first on the left); false when one dominates the other.
  bool push_segment(std::size_t x, std::size_t y) {
    if (dominates(x, y) || dominates(y, x)) return false;
    if (found_[x].first < found_[y].first)
      segments_.push_back({x, y});
    else
      segments_.push_back({y, x});
    return true;
  }

  /// The segment from `left` to `right` (left cheaper in the first objective, dearer in the
  /// second): a plan strictly below its line, or the proof that none is.
  void search_below(std::size_t left, std::size_t right) {
    double w1 = found_[left].second - found_[right].second;
    double w2 = found_[right].first - found_[left].first;
    const double scale = std::max(w1, w2);  // the larger weight 1, for the tolerances
    w1 /= scale;
    w2 /= scale;
    const double level = std::max(w1 * found_[left].first + w2 * found_[left].second,
                                  w1 * found_[right].first + w2 * found_[right].second);
    const PlanResult r = solve(w1, w2, segments_.size() + 1);
    if (r.status == PlanStatus::Optimal) {
      if (r.objective >= level - tolerance(level)) {
        proven_edges_.insert({left, right});
        return;
      }
      // Both weights positive: nothing dominates it. It may dominate an end whose own solve
      // kept a plan dearer in the other objective than it had to; that end's segment is dropped.
      const std::size_t k = add(r, true);
      push_segment(left, k);
      push_segment(k, right);
      return;
    }
    if (!r.tasks.empty()) add(r, false);
  }

  /// An end is Pareto-optimal once its own solve is proven and so is the edge beside it; the
  /// points no other found dominates are the front found, by increasing first objective.
  void finish() {
    for (const auto& [left, right] : proven_edges_) {
      if (end_proven(left)) found_[left].pareto_optimal = true;
      if (end_proven(right)) found_[right].pareto_optimal = true;
    }
    std::vector<std::size_t> order(found_.size());
    for (std::size_t k = 0; k < order.size(); ++k)
      order[k] = k;
    // By first objective, then second, proven points before others at the same values.
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
      const Found& p = found_[x];
      const Found& q = found_[y];
      if (std::abs(p.first - q.first) > tolerance(p.first)) return p.first < q.first;
      if (std::abs(p.second - q.second) > tolerance(p.second)) return p.second < q.second;
      return p.pareto_optimal > q.pareto_optimal;
    });
    for (std::size_t k : order) {
      Found& f = found_[k];
      if (!out_.points.empty() &&
          f.second >= out_.points.back().second - tolerance(out_.points.back().second)) {
        continue;  // no cheaper in the second objective than a point at most as dear in the first
      }
      out_.points.push_back({f.first, f.second, f.pareto_optimal, std::move(f.tasks)});
    }
    if (out_.infeasible) out_.run_status = RunStatus::Complete;
  }

  const WeightedSolver& solve_;
  const FrontObjectives& objectives_;
  const SupportedFrontOptions& options_;
  SupportedFront out_;
  std::vector<Found> found_;
  std::set<std::size_t> proven_ends_;  // the ends whose own solve is proven
  std::deque<std::pair<std::size_t, std::size_t>> segments_;
  std::set<std::pair<std::size_t, std::size_t>> proven_edges_;
};

/// The shortest decimal that reads back as `w`, so that a plan file's expression gives the
/// weights the search used.
std::string weight_text(double w) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, w).ptr;
  return std::string(text, end);
}

}  // namespace

CostWeights weighted_sum(double w1, const CostWeights& a, double w2, const CostWeights& b) {
  CostWeights sum;
  for (CostTerm term : kAllCostTerms) {
    const std::size_t t = index_of(term);
    sum.weights[t] = w1 * a.weights[t] + w2 * b.weights[t];
    if (sum.weights[t] <= 0.0) continue;
    if (!sum.expression.empty()) sum.expression += '+';
    sum.expression += weight_text(sum.weights[t]) + '*' + to_string(term);
  }
  return sum;
}

SupportedFront supported_front(const WeightedSolver& solve, const FrontObjectives& objectives,
                               const SupportedFrontOptions& options) {
  return DichotomicSearch(solve, objectives, options).run();
}

}  // namespace trussplan
