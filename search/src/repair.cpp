#include "trussplan/search/repair.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "best_first_search.hpp"
#include "task_cost_model.hpp"
#include "trussplan/search/heuristics.hpp"
#include "trussplan/search/state_graph.hpp"

namespace trussplan {

using detail::kInfinity;

template <int W>
struct RestructurePlanner<W>::Impl {
  using State = Bits<W>;

  /// When the removing phase may hand over to the installing one.
  enum class Switch : std::uint8_t {
    Never,        // disassembly: the removals are the whole plan
    StrutFree,    // repair: no installed piece holds the strut
    Empty,        // teardown and rebuild: nothing is left
    Completable,  // resumption: the state can be completed
  };

  struct Job {
    PlanKind kind = PlanKind::Assembly;
    State start;
    std::optional<PlannedTask> previous;
    PieceId fixture = kNone;
    Switch when = Switch::Never;
    StrutId strut = kNone;
    /// The removals must stay in states from which the fixture alone can be reached by
    /// removals (the alive states of assemblies that start with it): disassembly and teardown.
    bool stay_alive = false;
    std::vector<PieceId> start_pieces;
  };

  using Search = detail::BestFirstSearch<W>;
  using Node = typename Search::Node;
  using Id = typename Search::Id;
  // A node's tag is its phase: 0 removing, 1 installing.
  static constexpr std::int32_t kRemoving = 0;
  static constexpr std::int32_t kInstalling = 1;

  Impl(const RuleTables<W>& r, const LayeredStates<W>* backward, const CostEvaluator& c,
       const CostWeights& w)
      : rules(r),
        costs(c),
        weights(w),
        model(r, c, w),
        heuristic(r, c, weights),
        oracle(backward != nullptr ? CompletionOracle<W>(r, *backward) : CompletionOracle<W>(r)) {}

  const RuleTables<W>& rules;
  const CostEvaluator& costs;
  CostWeights weights;
  detail::TaskCostModel<W> model;
  RemainingCostBound<W> heuristic;
  CompletionOracle<W> oracle;
  int total_struts = static_cast<int>(rules.structure().struts().size());
  /// For each strut, the units whose struts include it.
  std::vector<std::vector<UnitId>> units_with_strut = [this] {
    std::vector<std::vector<UnitId>> out(rules.structure().struts().size());
    for (std::size_t u = 0; u < rules.structure().units().size(); ++u) {
      for (StrutId id : rules.structure().units()[u].struts)
        out[static_cast<std::size_t>(id)].push_back(static_cast<UnitId>(u));
    }
    return out;
  }();
  std::unordered_map<PieceId, std::optional<PlanResult>> teardowns;
  /// Alive states of the assemblies that start with a given piece, built when first needed.
  std::unordered_map<PieceId, FlatStateSet<W>> alive_from;

  const Structure& structure() const { return rules.structure(); }

  /// A job that starts from the complete truss.
  Job from_complete(PlanKind kind, PieceId fixture, Switch when) const {
    Job job;
    job.kind = kind;
    job.start_pieces = structure().complete_piece_list();
    job.start = rules.complete_state();
    job.fixture = fixture;
    job.when = when;
    return job;
  }

  /// The rule that installs `piece` into a state where its unit holds `code` (0: empty).
  int install_rule(PieceId piece, bool unit_empty) const {
    for (int k = 0; k < static_cast<int>(rules.rules().size()); ++k) {
      const TaskRule<W>& r = rules.rule(k);
      if (r.piece == piece && (r.role == TaskRole::SecondHalf) != unit_empty) return k;
    }
    return -1;
  }

  State state_of(const std::vector<PieceId>& pieces) const {
    State s{};
    for (PieceId p : pieces) {
      const TaskRule<W>* first = nullptr;
      for (const TaskRule<W>& r : rules.rules()) {
        if (r.piece == p && r.role != TaskRole::SecondHalf) first = &r;
      }
      const bool unit_empty = (s & first->unit_mask).none();
      s |= rules.rule(install_rule(p, unit_empty)).adds;
    }
    return s;
  }

  /// The bits that say the fixture is installed (its first-piece rule's).
  State fixture_bits(PieceId fixture) const {
    if (fixture == kNone) return State{};
    return rules.rule(install_rule(fixture, true)).adds;
  }

  /// The alive states with `fixture` first; null when the budget stopped their graph (they only
  /// prune, and the search then stops at its own poll).
  const FlatStateSet<W>* alive_set(PieceId fixture, const Budget& budget) {
    auto it = alive_from.find(fixture);
    if (it != alive_from.end()) return &it->second;
    const AliveGraph<W> g = AliveGraph<W>::build(rules, oracle, fixture, budget);
    if (g.status() != RunStatus::Complete) return nullptr;
    FlatStateSet<W> set;
    set.reset(g.size());
    for (typename AliveGraph<W>::Id id = 0; id < g.size(); ++id)
      set.insert(g.state(id));
    return &alive_from.emplace(fixture, std::move(set)).first->second;
  }

  bool holds_strut(const State& s, StrutId strut) const {
    const std::vector<std::uint64_t> present = model.present(s);
    return (present[static_cast<std::size_t>(strut) / 64] >> (strut % 64)) & 1u;
  }

  bool may_switch(const Job& job, const State& s) {
    switch (job.when) {
      case Switch::Never:
        return false;
      case Switch::StrutFree:
        return !holds_strut(s, job.strut);
      case Switch::Empty:
        return s.none();
      case Switch::Completable:
        return oracle.can_complete(s);
    }
    return false;
  }

  double switch_cost(const Job& job) const {
    if (job.when != Switch::StrutFree && job.when != Switch::Empty) return 0.0;
    PlanScenario repair;
    repair.kind = PlanKind::Repair;
    return weights.combine(replacement_costs(costs, repair));
  }

  int struts_present(const State& s) const {
    int n = 0;
    for (std::uint64_t word : model.present(s))
      n += std::popcount(word);
    return n;
  }

  /// A lower bound on the rest of a plan in the removing phase (heuristics.hpp explains it).
  double removal_bound(const Job& job, const State& s, int pose) const {
    using Visits = typename RemainingCostBound<W>::Visits;
    const int present = struts_present(s);
    switch (job.when) {
      case Switch::Never:
        return heuristic.lower_bound(s, pose, 0.0, present, Visits::Installed);
      case Switch::Empty:
        return heuristic.lower_bound(s, pose, 0.0, present + total_struts, Visits::Both);
      case Switch::StrutFree: {
        // The pieces that still hold the strut must come off.
        std::array<UnitId, 8> holders{};
        std::size_t count = 0;
        for (UnitId u : units_with_strut[static_cast<std::size_t>(job.strut)]) {
          const PieceId p = model.installed_piece(s, u);
          if (p == kNone || count == holders.size()) continue;
          const Unit& unit = structure().unit(u);
          const bool full =
              unit.kind == UnitKind::Octahedron && s.field6(rules.layout().offset(u)) == 63u;
          const auto& struts = full ? unit.struts : structure().piece(p).struts;
          if (std::find(struts.begin(), struts.end(), job.strut) != struts.end())
            holders[count++] = u;
        }
        return heuristic.lower_bound(s, pose, 0.0, total_struts - present, Visits::Incomplete,
                                     std::span<const UnitId>(holders.data(), count));
      }
      case Switch::Completable:
        return heuristic.lower_bound(s, pose, 0.0, total_struts - present, Visits::Incomplete);
    }
    return 0.0;
  }

  double stability_of(const State& s, PieceId fixture) {
    return s.none() ? 0.0 : model.stability(s, fixture);
  }

  /// The restructuring side of the search (best_first_search.hpp): removals until the job may
  /// switch to installing, then installations into states that may still be completed.
  struct Planner {
    Impl& impl;
    const Job& job;
    Search& search;
    const FlatStateSet<W>* alive;  // the removals stay in these states, when set
    State fixture_mask;

    bool is_goal(const Node& n) const {
      return n.tag == kInstalling ? n.state == impl.rules.complete_state()
                                  : job.when == Switch::Never && n.state.none();
    }
    detail::Completion dive(Id) const { return {}; }
    std::size_t memory_bytes() const {
      return impl.model.memo_bytes() + impl.oracle.memory_bytes();
    }
    RunStatus status() const { return impl.oracle.status(); }

    void expand(Id id, const Node& node) {
      const State s = node.state;
      const bool has_before = node.pose >= 0;
      const double inertia = has_before ? impl.model.inertia(s) : 0.0;
      const std::int32_t depth = node.progress + 1;  // ties on f go to the deeper node
      if (node.tag == kInstalling) {
        install_from(id, node, inertia, depth);
        return;
      }
      if (impl.may_switch(job, s)) {
        const int missing = impl.total_struts - impl.struts_present(s);
        search.offer(s, node.pose, kInstalling, node.g + impl.switch_cost(job), id, -1, -1, depth,
                     [&] { return impl.heuristic.lower_bound(s, node.pose, inertia, missing); });
      }
      impl.rules.for_each_predecessor(s, [&](int rule_index, const State& before, unsigned dirs) {
        const bool emptied = before.none();
        // The fixture stays, unless it is the last piece: the truss is all off the fixture.
        if (!emptied && (before & fixture_mask) != fixture_mask) return;
        if (alive != nullptr && !emptied && !alive->contains(before)) return;
        const TaskRule<W>& r = impl.rules.rule(rule_index);
        const double paid = has_before ? impl.model.install(impl.model.struts_added(
                                             impl.model.present(before), rule_index)) +
                                             impl.stability_of(before, job.fixture)
                                       : 0.0;
        detail::offer_task(search, impl.model, r, rule_index, id, node, before, dirs, paid, inertia,
                           kRemoving, depth,
                           [&](int q) { return impl.removal_bound(job, before, q); });
      });
    }

    void install_from(Id id, const Node& node, double inertia, std::int32_t depth) {
      const State s = node.state;
      const bool has_before = node.pose >= 0;
      const std::vector<std::uint64_t> present = impl.model.present(s);
      impl.rules.for_each_successor(s, [&](int rule_index, const State& next, unsigned dirs) {
        const TaskRule<W>& r = impl.rules.rule(rule_index);
        if (s.none() && job.fixture != kNone && r.piece != job.fixture) return;
        if (!impl.oracle.may_complete(next)) return;
        const double paid = has_before
                                ? impl.model.install(impl.model.struts_added(present, rule_index)) +
                                      impl.stability_of(next, job.fixture)
                                : 0.0;
        const int missing = impl.model.missing_after(present, rule_index);
        const double next_inertia = impl.model.inertia(next);
        detail::offer_task(search, impl.model, r, rule_index, id, node, next, dirs, paid, inertia,
                           kInstalling, depth, [&](int q) {
                             return impl.heuristic.lower_bound(next, q, next_inertia, missing);
                           });
      });
    }
  };

  PlanResult run(const Job& job, const Budget& budget) {
    if (job.fixture == kNone && weights.uses(CostTerm::Stability))
      throw std::invalid_argument("the stability term needs a fixture piece");
    const auto started = std::chrono::steady_clock::now();
    PlanResult result;
    result.method = "astar";
    result.scenario.kind = job.kind;
    result.scenario.start = job.start_pieces;
    result.scenario.previous = job.previous;
    result.scenario.fixture = job.fixture;
    result.scenario.replaced_strut = job.strut;
    oracle.set_budget(budget);
    // The alive states only prune; the lazy oracle's engines do without them on trusses past one
    // state word, whose alive graphs do not fit (about 10^8 states on the 3-ring), and so does
    // a run whose budget stopped their build (the search then stops on its own polls).
    const bool filter = job.stay_alive && (!oracle.lazy() || rules.layout().word_count() == 1);
    const FlatStateSet<W>* alive = filter ? alive_set(job.fixture, budget) : nullptr;
    const std::uint64_t analyses_before = model.analyses();

    Search search(1 << 16, detail::successor_bound(rules), budget);
    Planner planner{*this, job, search, alive, fixture_bits(job.fixture)};
    const int start_pose = job.previous
                               ? static_cast<int>(structure().piece(job.previous->piece).unit) * 6 +
                                     job.previous->direction.index()
                               : -1;
    search.offer(job.start, start_pose, kRemoving, 0.0, -1, -1, -1, 0, [] { return 0.0; });
    const auto outcome = search.run(planner, budget);
    result.run_status = outcome.run_status;
    result.stats.states_expanded = search.expansions();
    result.stats.states_generated = search.generated();
    result.stats.stability_analyses = model.analyses() - analyses_before;
    result.stats.memory_bytes = search.memory_bytes() + planner.memory_bytes();
    result.stats.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (outcome.goal < 0) {
      result.objective = result.upper_bound = kInfinity;
      if (result.run_status == RunStatus::Complete) {
        result.status = PlanStatus::Infeasible;
        result.lower_bound = kInfinity;
      } else {
        result.status = PlanStatus::Incomplete;
        result.lower_bound = detail::reported_cost(outcome.lower_bound);
      }
      return result;
    }
    // A phase switch has no rule and is no task.
    for (Id at : search.path_to(outcome.goal)) {
      const Node& n = search.node(at);
      if (n.rule < 0) continue;
      PlannedTask t = detail::planned_task(rules.rule(n.rule), n.slot);
      t.action = n.tag == kInstalling ? TaskAction::Install : TaskAction::Remove;
      result.tasks.push_back(t);
    }
    result.status = PlanStatus::Optimal;
    result.objective = result.lower_bound = result.upper_bound =
        detail::reported_cost(search.node(outcome.goal).g);
    return result;
  }
};

template <int W>
RestructurePlanner<W>::RestructurePlanner(const RuleTables<W>& rules,
                                          const LayeredStates<W>& backward,
                                          const CostEvaluator& costs, const CostWeights& weights)
    : impl_(std::make_unique<Impl>(rules, &backward, costs, weights)) {}

template <int W>
RestructurePlanner<W>::RestructurePlanner(const RuleTables<W>& rules, const CostEvaluator& costs,
                                          const CostWeights& weights)
    : impl_(std::make_unique<Impl>(rules, nullptr, costs, weights)) {}

template <int W>
RestructurePlanner<W>::~RestructurePlanner() = default;

template <int W>
bool RestructurePlanner<W>::can_start_assembly(PieceId piece) const {
  for (const TaskRule<W>& r : impl_->rules.rules()) {
    if (r.piece == piece && r.role != TaskRole::SecondHalf)
      return impl_->oracle.can_complete(r.adds);
  }
  return false;
}

template <int W>
PieceId RestructurePlanner<W>::default_fixture() const {
  const Structure& s = impl_->structure();
  const auto [ox, oy] = s.turntable_origin();
  PieceId best = kNone;
  double best_distance = kInfinity;
  for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p) {
    if (!can_start_assembly(p)) continue;
    const Cell c = s.piece(p).cell;
    const double d = std::hypot(s.geometry().x_of(c) - ox, s.geometry().y_of(c) - oy);
    if (d < best_distance - 1e-9) {
      best_distance = d;
      best = p;
    }
  }
  return best;
}

template <int W>
bool RestructurePlanner<W>::completable(const std::vector<PieceId>& installed) const {
  return impl_->oracle.can_complete(impl_->state_of(installed));
}

template <int W>
double RestructurePlanner<W>::removal_bound(Job job, const std::vector<PieceId>& installed,
                                            const PlannedTask& last, StrutId strut) const {
  typename Impl::Job bounded;
  switch (job) {
    case Job::Disassemble:
      bounded.when = Impl::Switch::Never;
      break;
    case Job::Repair:
      bounded.when = Impl::Switch::StrutFree;
      break;
    case Job::TeardownAndRebuild:
      bounded.when = Impl::Switch::Empty;
      break;
    case Job::Resume:
      bounded.when = Impl::Switch::Completable;
      break;
  }
  bounded.strut = strut;
  const int pose =
      static_cast<int>(impl_->structure().piece(last.piece).unit) * 6 + last.direction.index();
  return impl_->removal_bound(bounded, impl_->state_of(installed), pose);
}

template <int W>
PlanResult RestructurePlanner<W>::disassemble(PieceId fixture, const Budget& budget) {
  auto job = impl_->from_complete(PlanKind::Disassembly, fixture, Impl::Switch::Never);
  job.stay_alive = true;
  return impl_->run(job, budget);
}

template <int W>
PlanResult RestructurePlanner<W>::repair(StrutId strut, PieceId fixture, const Budget& budget) {
  // When the fixture holds the strut everything comes off, and the only place to replace it is
  // the empty state: the teardown's plan, found faster with its removals kept in alive states.
  const auto& held = impl_->structure().piece(fixture).struts;
  if (std::find(held.begin(), held.end(), strut) != held.end())
    return teardown_and_rebuild(strut, fixture, budget);
  auto job = impl_->from_complete(PlanKind::Repair, fixture, Impl::Switch::StrutFree);
  job.strut = strut;
  return impl_->run(job, budget);
}

template <int W>
PlanResult RestructurePlanner<W>::teardown_and_rebuild(StrutId strut, PieceId fixture,
                                                       const Budget& budget) {
  // The plan is the same for every strut (at the empty state none is held): found once.
  auto& cached = impl_->teardowns[fixture];
  if (!cached || cached->status == PlanStatus::Incomplete) {
    auto job = impl_->from_complete(PlanKind::Repair, fixture, Impl::Switch::Empty);
    job.strut = strut;
    job.stay_alive = true;
    cached = impl_->run(job, budget);
  }
  PlanResult result = *cached;
  result.scenario.replaced_strut = strut;
  return result;
}

template <int W>
PlanResult RestructurePlanner<W>::resume(const std::vector<PieceId>& installed,
                                         std::optional<PlannedTask> previous, PieceId fixture,
                                         const Budget& budget) {
  typename Impl::Job job;
  job.kind = PlanKind::Resume;
  job.start_pieces = installed;
  job.start = impl_->state_of(installed);
  job.previous = previous;
  job.fixture = fixture;
  job.when = Impl::Switch::Completable;
  return impl_->run(job, budget);
}

#define TRUSSPLAN_INSTANTIATE(W) template class RestructurePlanner<W>;
TRUSSPLAN_FOR_EACH_WORD_COUNT(TRUSSPLAN_INSTANTIATE)
#undef TRUSSPLAN_INSTANTIATE

}  // namespace trussplan
