#include "trussplan/search/score.hpp"

#include <algorithm>
#include <chrono>

#include "budget_poll.hpp"
#include "trussplan/search/canonical_enumerate.hpp"
#include "trussplan/search/completion_oracle.hpp"
#include "trussplan/search/enumerate.hpp"
#include "trussplan/search/planner.hpp"
#include "trussplan/search/state_graph.hpp"

namespace trussplan {
namespace {

using detail::seconds_since;

/// The probability that a walk from the source, choosing each task uniformly among the feasible
/// ones (a task is a piece: its approach direction does not change the state), ends in the
/// complete truss. On the alive graph: P(goal) = 1, P(s) = sum over alive successors t of P(t)
/// divided by the number of feasible tasks at s (those into dead ends contribute 0).
template <int W>
double completion_probability(const RuleTables<W>& rules, const AliveGraph<W>& g,
                              bool first_restricted) {
  using Id = typename AliveGraph<W>::Id;
  if (!g.feasible()) return 0.0;
  std::vector<double> p(g.size(), 0.0);
  for (Id id = static_cast<Id>(g.size()); id-- > 0;) {
    if (id == g.goal()) {
      p[id] = 1.0;
      continue;
    }
    double alive_sum = 0.0;
    for (const auto& e : g.out_edges(id))
      alive_sum += p[e.target];
    std::uint64_t feasible = 0;
    if (id == g.source() && first_restricted) {
      feasible = 1;  // the walk starts with the given piece
    } else {
      rules.for_each_successor(g.state(id), [&](int, const Bits<W>&, unsigned) { ++feasible; });
    }
    p[id] = alive_sum / static_cast<double>(feasible);
  }
  return p[g.source()];
}

/// The reachable states and, from the alive ones already set, the dead ends.
void set_reachable(std::uint64_t reachable, CandidateScore& out) {
  out.reachable_states = reachable;
  out.dead_ends = reachable - *out.alive_states;
  out.dead_end_fraction =
      reachable == 0 ? 0.0 : static_cast<double>(*out.dead_ends) / static_cast<double>(reachable);
}

/// Past one state word the completable states are not held one by one (5.8 x 10^8 on the
/// 3-ring). Whether the truss and each first piece can be completed comes from the lazy
/// completion oracle. The counts, the score and the dead ends come from the enumeration on
/// canonical states (canonical_enumerate.hpp), and each term's optimum from A* on the oracle;
/// the counts and each term have an equal share of the time left, and one stopped in its share
/// is left empty while the next runs.
template <int W>
void score_past_one_word(const RuleTables<W>& rules, const CostEvaluator& costs,
                         const ScoreOptions& options, CandidateScore& out) {
  CompletionOracle<W> oracle(rules);
  oracle.set_budget(options.budget);
  std::uint64_t first = 0;
  std::uint64_t completable = 0;
  rules.for_each_successor(Bits<W>{}, [&](int rule_index, const Bits<W>& next, unsigned) {
    if (options.first_piece && rules.rule(rule_index).piece != *options.first_piece) return;
    ++first;
    if (oracle.can_complete(next)) ++completable;
  });
  if (oracle.status() != RunStatus::Complete) {
    out.status = oracle.status();
    out.stopped_in = "first pieces";
    return;
  }
  out.first_pieces = first;
  out.assemblable_first_pieces = completable;
  out.assemblable = completable > 0;
  {
    EnumerationOptions enumeration;
    enumeration.first_piece = options.first_piece;
    enumeration.threads = options.threads;
    enumeration.budget = options.budget.share_of_time(options.terms.size() + 1);
    CanonicalPasses passes;
    passes.completion_probability = true;
    passes.reachable = options.dead_ends;
    const CanonicalEnumeration counts = enumerate_canonical(
        rules, enumeration_symmetries(rules, options.first_piece), enumeration, passes);
    out.peak_bytes = std::max(out.peak_bytes, counts.peak_bytes);
    if (counts.alive_counted()) {
      out.alive_states = counts.alive_states();
      out.complete_sequences = counts.sequences().str();
      out.score = counts.completion_probability;
    }
    if (counts.reachable_counted()) set_reachable(counts.forward->total_states(), out);
    if (counts.status != RunStatus::Complete) {
      out.status = counts.status;
      out.stopped_in = "counts (" + counts.stopped_in + ")";
      if (counts.status == RunStatus::Interrupted) return;
    }
  }
  for (std::size_t k = 0; k < options.terms.size(); ++k) {
    const CostTerm term = options.terms[k];
    PlanOptions plan;
    plan.weights = single_term_weights(term);
    plan.method = PlanMethod::AStar;  // dynamic programming needs every alive state
    plan.first_piece = options.first_piece;
    plan.budget = options.budget.share_of_time(options.terms.size() - k);
    const PlanResult result = plan_assembly(rules, oracle, costs, plan);
    out.peak_bytes = std::max(out.peak_bytes, result.stats.memory_bytes);
    if (result.status != PlanStatus::Incomplete) {
      out.optimum[index_of(term)] = result.objective;  // +infinity when infeasible
      continue;
    }
    // Its share spent: the next terms have theirs; the candidate reports the first stop.
    if (out.status == RunStatus::Complete) {
      out.status = result.run_status;
      out.stopped_in = std::string("optimum of ") + to_string(term);
    }
    if (result.run_status == RunStatus::Interrupted) return;
  }
}

template <int W>
void score_with(const Structure& s, const CostEvaluator& costs, const ScoreOptions& options,
                CandidateScore& out) {
  const RuleTables<W> rules(s);
  if (rules.layout().word_count() > 1) {
    score_past_one_word(rules, costs, options, out);
    return;
  }
  EnumerationOptions enumeration;
  enumeration.threads = options.threads;
  enumeration.budget = options.budget;
  enumeration.first_piece = options.first_piece;
  const LayeredStates<W> backward = enumerate_backward(rules, enumeration);
  out.peak_bytes = backward.summary.peak_bytes;
  if (backward.summary.status != RunStatus::Complete) {
    out.status = backward.summary.status;
    out.stopped_in = "backward pass";
    return;
  }
  std::size_t held = 0;
  for (const auto& layer : backward.layers)
    held += layer.capacity() * sizeof(Bits<W>);
  // One completable set for the alive graph and every term's plan.
  CompletionOracle<W> oracle(rules, backward);
  {
    const AliveGraph<W> g =
        AliveGraph<W>::build(rules, oracle, options.first_piece, options.budget, held);
    out.peak_bytes = std::max(out.peak_bytes, held + g.memory_bytes());
    // Stopped by the budget, or by more alive states than its ids number.
    if (g.status() != RunStatus::Complete) {
      out.status = g.status();
      out.stopped_in = "alive graph";
      return;
    }
    out.assemblable = g.feasible();
    out.alive_states = g.size();
    out.complete_sequences = g.count_sequences().str();
    std::uint64_t first = 0;
    if (options.first_piece) {
      first = 1;
    } else {
      rules.for_each_successor(Bits<W>{}, [&](int, const Bits<W>&, unsigned) { ++first; });
    }
    out.first_pieces = first;
    out.assemblable_first_pieces =
        g.feasible() && g.layer_count() > 1 ? g.layer_begin(2) - g.layer_begin(1) : 0;
    out.score = completion_probability(rules, g, options.first_piece.has_value());
  }
  if (options.dead_ends) {
    EnumerationOptions forward = enumeration;
    forward.budget.max_memory_bytes = options.budget.max_memory_bytes == 0 ? 0
                                      : options.budget.max_memory_bytes > held
                                          ? options.budget.max_memory_bytes - held
                                          : 1;
    const EnumerationSummary summary = enumerate_forward(rules, forward);
    out.peak_bytes = std::max(out.peak_bytes, held + summary.peak_bytes);
    if (summary.status != RunStatus::Complete) {
      out.status = summary.status;
      out.stopped_in = "forward pass";
      return;
    }
    set_reachable(summary.total_states(), out);
  }
  for (CostTerm term : options.terms) {
    PlanOptions plan;
    plan.weights = single_term_weights(term);
    plan.method = single_term_method(term);
    plan.first_piece = options.first_piece;
    plan.budget = options.budget;
    if (plan.budget.max_memory_bytes != 0) {
      plan.budget.max_memory_bytes =
          plan.budget.max_memory_bytes > held ? plan.budget.max_memory_bytes - held : 1;
    }
    const PlanResult result = plan_assembly(rules, oracle, costs, plan);
    out.peak_bytes = std::max(out.peak_bytes, held + result.stats.memory_bytes);
    if (result.status == PlanStatus::Incomplete) {
      out.status = result.run_status;
      out.stopped_in = std::string("optimum of ") + to_string(term);
      return;
    }
    out.optimum[index_of(term)] = result.objective;  // +infinity when infeasible
  }
}

}  // namespace

CandidateScore score_candidate(const CostEvaluator& costs, const ScoreOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const Structure& s = costs.structure();
  CandidateScore out;
  out.tasks = s.task_count();
  out.units = static_cast<int>(s.units().size());
  out.struts = static_cast<int>(s.struts().size());
  dispatch_word_count(StateLayout(s).word_count(), [&](auto words) {
    score_with<decltype(words)::value>(s, costs, options, out);
  });
  out.seconds = seconds_since(start);
  return out;
}

}  // namespace trussplan
