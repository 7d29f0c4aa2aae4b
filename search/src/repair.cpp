#include "trussplan/search/repair.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <queue>
#include <stdexcept>
#include <unordered_map>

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

  struct Node {
    State state;
    std::int32_t pose;  // -1: no task before
    std::uint8_t installing;
    bool closed;
    std::int32_t rule;
    std::int8_t slot;
    std::int32_t parent;
    double g;
  };

  struct Key {
    State state;
    std::int32_t pose;
    std::uint8_t installing;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h =
          k.state.hash() ^ (static_cast<std::uint64_t>(k.pose + 3) * 0x9e3779b97f4a7c15ULL);
      h ^= static_cast<std::uint64_t>(k.installing) * 0xc2b2ae3d27d4eb4fULL;
      return static_cast<std::size_t>(h ^ (h >> 31));
    }
  };

  Impl(const RuleTables<W>& r, const LayeredStates<W>& backward, const CostEvaluator& c,
       const CostWeights& w)
      : rules(r),
        backward_states(backward),
        costs(c),
        weights(w),
        model(r, c, w),
        heuristic(r, c, weights),
        can_finish(detail::completable_states(backward)) {}

  const RuleTables<W>& rules;
  const LayeredStates<W>& backward_states;
  const CostEvaluator& costs;
  CostWeights weights;
  detail::TaskCostModel<W> model;
  RemainingCostBound<W> heuristic;
  FlatStateSet<W> can_finish;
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

  const FlatStateSet<W>& alive_set(PieceId fixture) {
    auto it = alive_from.find(fixture);
    if (it != alive_from.end()) return it->second;
    const AliveGraph<W> g = AliveGraph<W>::build(rules, backward_states, fixture);
    FlatStateSet<W> set;
    set.reset(g.size());
    for (typename AliveGraph<W>::Id id = 0; id < g.size(); ++id)
      set.insert(g.state(id));
    return alive_from.emplace(fixture, std::move(set)).first->second;
  }

  bool holds_strut(const State& s, StrutId strut) const {
    const std::vector<std::uint64_t> present = model.present(s);
    return (present[static_cast<std::size_t>(strut) / 64] >> (strut % 64)) & 1u;
  }

  bool may_switch(const Job& job, const State& s) const {
    switch (job.when) {
      case Switch::Never:
        return false;
      case Switch::StrutFree:
        return !holds_strut(s, job.strut);
      case Switch::Empty:
        return s.none();
      case Switch::Completable:
        return can_finish.contains(s);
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
    const State fixture_mask = fixture_bits(job.fixture);
    const FlatStateSet<W>* alive = job.stay_alive ? &alive_set(job.fixture) : nullptr;
    const std::uint64_t analyses_before = model.analyses();

    std::vector<Node> nodes;
    std::unordered_map<Key, std::int32_t, KeyHash> index;
    using Entry = std::pair<double, std::int32_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    auto offer = [&](const State& state, std::int32_t pose, bool installing, double g,
                     std::int32_t parent, std::int32_t rule, int slot, double h) {
      const Key key{state, pose, static_cast<std::uint8_t>(installing)};
      const auto [it, inserted] = index.try_emplace(key, static_cast<std::int32_t>(nodes.size()));
      if (inserted) {
        nodes.push_back(Node{state, pose, key.installing, false, rule,
                             static_cast<std::int8_t>(slot), parent, g});
        ++result.stats.states_generated;
      } else {
        Node& old = nodes[static_cast<std::size_t>(it->second)];
        if (g >= old.g - 1e-12) return;
        old.g = g;
        old.parent = parent;
        old.rule = rule;
        old.slot = static_cast<std::int8_t>(slot);
        old.closed = false;  // the bounds are admissible, not necessarily consistent
      }
      open.push({g + h, it->second});
    };
    const int start_pose = job.previous
                               ? static_cast<int>(structure().piece(job.previous->piece).unit) * 6 +
                                     job.previous->direction.index()
                               : -1;
    offer(job.start, start_pose, false, 0.0, -1, -1, -1, 0.0);

    const State complete = rules.complete_state();
    std::int32_t found = -1;
    std::uint64_t expansions = 0;
    auto memory = [&] {
      return nodes.capacity() * sizeof(Node) +
             index.size() * (sizeof(Key) + sizeof(std::int32_t) + 2 * sizeof(void*)) +
             open.size() * sizeof(Entry) + model.memo_bytes();
    };
    while (!open.empty()) {
      // Not a structured binding: the lambdas below capture `id` (clang 14 cannot).
      const double f = open.top().first;
      const std::int32_t id = open.top().second;
      open.pop();
      if (nodes[static_cast<std::size_t>(id)].closed) continue;
      nodes[static_cast<std::size_t>(id)].closed = true;
      const Node node = nodes[static_cast<std::size_t>(id)];
      const bool done =
          node.installing ? node.state == complete : job.when == Switch::Never && node.state.none();
      if (done) {
        found = id;
        break;
      }
      if ((++expansions & 255) == 0) {
        const RunStatus status = budget.check_time();
        if (status != RunStatus::Complete || budget.memory_exceeded(memory())) {
          result.run_status = status != RunStatus::Complete ? status : RunStatus::OutOfMemory;
          result.lower_bound = f;
          break;
        }
      }
      const State s = node.state;
      const bool has_before = node.pose >= 0;
      const double inertia = has_before ? model.inertia(s) : 0.0;
      if (!node.installing) {
        if (may_switch(job, s)) {
          const int missing = total_struts - struts_present(s);
          offer(s, node.pose, true, node.g + switch_cost(job), id, -1, -1,
                heuristic.lower_bound(s, node.pose, inertia, missing));
        }
        rules.for_each_predecessor(s, [&](int rule_index, const State& before, unsigned dirs) {
          const bool emptied = before.none();
          // The fixture stays, unless it is the last piece: the truss is all off the fixture.
          if (!emptied && (before & fixture_mask) != fixture_mask) return;
          if (alive != nullptr && !emptied && !alive->contains(before)) return;
          const TaskRule<W>& r = rules.rule(rule_index);
          const double paid =
              has_before ? model.install(model.struts_added(model.present(before), rule_index)) +
                               stability_of(before, job.fixture)
                         : 0.0;
          for (int d = 0; d < r.direction_count; ++d) {
            if (!(dirs & (1u << d))) continue;
            const int q = model.pose_of(rule_index, d);
            if (!model.reachable(q)) continue;
            const double g =
                node.g + paid + (has_before ? model.motion(node.pose, q, inertia) : 0.0);
            offer(before, q, false, g, id, rule_index, d, removal_bound(job, before, q));
          }
        });
        continue;
      }
      const std::vector<std::uint64_t> present = model.present(s);
      rules.for_each_successor(s, [&](int rule_index, const State& next, unsigned dirs) {
        if (!can_finish.contains(next)) return;
        const TaskRule<W>& r = rules.rule(rule_index);
        if (s.none() && job.fixture != kNone && r.piece != job.fixture) return;
        const double paid = has_before ? model.install(model.struts_added(present, rule_index)) +
                                             stability_of(next, job.fixture)
                                       : 0.0;
        const int missing = model.missing_after(present, rule_index);
        const double next_inertia = model.inertia(next);
        for (int d = 0; d < r.direction_count; ++d) {
          if (!(dirs & (1u << d))) continue;
          const int q = model.pose_of(rule_index, d);
          if (!model.reachable(q)) continue;
          const double g = node.g + paid + (has_before ? model.motion(node.pose, q, inertia) : 0.0);
          offer(next, q, true, g, id, rule_index, d,
                heuristic.lower_bound(next, q, next_inertia, missing));
        }
      });
    }
    result.stats.states_expanded = expansions;
    result.stats.stability_analyses = model.analyses() - analyses_before;
    result.stats.memory_bytes = memory();
    result.stats.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (found < 0) {
      result.objective = result.upper_bound = kInfinity;
      if (result.run_status == RunStatus::Complete) {
        result.status = PlanStatus::Infeasible;
        result.lower_bound = kInfinity;
      } else {
        result.status = PlanStatus::Incomplete;
      }
      return result;
    }
    // Walk back; a phase switch has no rule and is no task.
    for (std::int32_t at = found; nodes[static_cast<std::size_t>(at)].parent >= 0;
         at = nodes[static_cast<std::size_t>(at)].parent) {
      const Node& n = nodes[static_cast<std::size_t>(at)];
      if (n.rule < 0) continue;
      PlannedTask t = detail::planned_task(rules.rule(n.rule), n.slot);
      t.action = n.installing ? TaskAction::Install : TaskAction::Remove;
      result.tasks.push_back(t);
    }
    std::reverse(result.tasks.begin(), result.tasks.end());
    result.status = PlanStatus::Optimal;
    result.objective = result.lower_bound = result.upper_bound =
        nodes[static_cast<std::size_t>(found)].g;
    return result;
  }
};

template <int W>
RestructurePlanner<W>::RestructurePlanner(const RuleTables<W>& rules,
                                          const LayeredStates<W>& backward,
                                          const CostEvaluator& costs, const CostWeights& weights)
    : impl_(std::make_unique<Impl>(rules, backward, costs, weights)) {}

template <int W>
RestructurePlanner<W>::~RestructurePlanner() = default;

template <int W>
bool RestructurePlanner<W>::can_start_assembly(PieceId piece) const {
  for (const TaskRule<W>& r : impl_->rules.rules()) {
    if (r.piece == piece && r.role != TaskRole::SecondHalf)
      return impl_->can_finish.contains(r.adds);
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
  return impl_->can_finish.contains(impl_->state_of(installed));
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
