#include "trussplan/search/repair.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "best_first_search.hpp"
#include "budget_poll.hpp"
#include "node_symmetry.hpp"
#include "task_cost_model.hpp"
#include "trussplan/search/heuristics.hpp"
#include "trussplan/search/removal_oracle.hpp"
#include "trussplan/search/state_graph.hpp"

namespace trussplan {

using detail::kInfinity;
using detail::seconds_since;

namespace {

// The assembly planned to seed a disassembly or teardown (reversed) spends at most this long and
// this share of the time left.
constexpr double kSeedSeconds = 5.0;
constexpr double kSeedShare = 0.25;

}  // namespace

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
    /// The search starts in the installing phase: a completion by installations alone.
    bool installs_only = false;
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
  /// Where those do not fit: the lazy answer to "can this state be taken down to the fixture?"
  /// (removal_oracle.hpp), by fixture.
  std::unordered_map<PieceId, std::unique_ptr<RemovalOracle<W>>> removal_oracles;
  /// What a job's nodes are folded by: the symmetries that keep the cost, the fixture and the
  /// faulty strut (they keep the job's rules, what must stay and what the removals must reach,
  /// as well as its costs), built once per (fixture, strut): the advisor runs a job per option.
  std::map<std::pair<PieceId, StrutId>, std::unique_ptr<detail::NodeSymmetry<W>>> folds;
  std::optional<std::vector<Symmetry>> cost_symmetries;

  const detail::NodeSymmetry<W>& fold_for(const Job& job) {
    std::unique_ptr<detail::NodeSymmetry<W>>& fold = folds[{job.fixture, job.strut}];
    if (!fold) {
      if (!cost_symmetries) cost_symmetries = detail::cost_keeping_symmetries(rules, {&model});
      fold = std::make_unique<detail::NodeSymmetry<W>>(
          rules, detail::fixing(*cost_symmetries, job.fixture, job.strut));
    }
    return *fold;
  }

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

  RemovalOracle<W>& removal_oracle(PieceId fixture) {
    auto& slot = removal_oracles[fixture];
    if (!slot) slot = std::make_unique<RemovalOracle<W>>(rules, fixture_bits(fixture));
    return *slot;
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

  /// What the search charges for `tasks` from (job.start, `pose`): +infinity when one of them
  /// does not apply or they do not reach the job's goal.
  double replay_cost(const Job& job, const std::vector<PlannedTask>& tasks, int pose) {
    Impl& m = *this;
    State s = job.start;
    std::int32_t phase = kRemoving;
    double total = 0.0;
    for (const PlannedTask& t : tasks) {
      if (t.action == TaskAction::Install && phase == kRemoving) {
        if (!m.may_switch(job, s)) return kInfinity;
        phase = kInstalling;
        total += m.switch_cost(job);
      }
      if ((t.action == TaskAction::Install) != (phase == kInstalling)) return kInfinity;
      const bool has_before = pose >= 0;
      const double inertia = has_before ? m.model.inertia(s) : 0.0;
      int rule = -1;
      int slot = -1;
      State next{};
      auto match = [&](int rule_index, const State& to, unsigned dirs) {
        const TaskRule<W>& r = m.rules.rule(rule_index);
        if (rule >= 0 || r.piece != t.piece) return;
        for (int d = 0; d < r.direction_count; ++d) {
          if ((dirs & (1u << d)) && r.directions[static_cast<std::size_t>(d)] == t.direction) {
            rule = rule_index;
            slot = d;
            next = to;
          }
        }
      };
      if (phase == kInstalling) {
        m.rules.for_each_successor(s, match);
      } else {
        m.rules.for_each_predecessor(s, match);
      }
      if (rule < 0) return kInfinity;
      const int q = m.model.pose_of(rule, slot);
      if (!m.model.reachable(q)) return kInfinity;
      if (has_before) {
        const State& after = next;
        const std::vector<std::uint64_t> present =
            m.model.present(phase == kInstalling ? s : after);
        total += m.model.install(m.model.struts_added(present, rule)) +
                 m.stability_of(after, job.fixture) + m.model.motion(pose, q, inertia);
      }
      pose = q;
      s = next;
    }
    const bool done = phase == kInstalling ? s == m.rules.complete_state()
                                           : job.when == Switch::Never && s.none();
    return done ? total : kInfinity;
  }

  /// The restructuring side of the search (best_first_search.hpp): removals until the job may
  /// switch to installing, then installations into states that may still be completed.
  struct Planner {
    Impl& impl;
    const Job& job;
    Search& search;
    const FlatStateSet<W>* alive;  // the removals stay in these states, when set
    RemovalOracle<W>* down;        // or in those this passes (may_take_down), when set
    State fixture_mask;
    const detail::NodeSymmetry<W>& symmetry;              // what the nodes are folded by
    typename CompletionOracle<W>::Context successors_of;  // the state install_from expands
    typename detail::NodeSymmetry<W>::Images images;      // the expanded state's

    bool is_goal(const Node& n, const State& s) const {
      return n.tag == kInstalling ? s == impl.rules.complete_state()
                                  : job.when == Switch::Never && s.none();
    }
    std::size_t memory_bytes() const {
      return impl.model.memo_bytes() + impl.oracle.memory_bytes() +
             (down != nullptr ? down->memory_bytes() : 0);
    }
    RunStatus status() const {
      if (impl.oracle.status() != RunStatus::Complete || down == nullptr)
        return impl.oracle.status();
      return down->status();
    }

    /// Whether a removal may leave `before` (not empty): the fixture stays, and a job that
    /// takes everything off stays where the fixture can still be reached.
    bool removal_kept(const State& before) const {
      if ((before & fixture_mask) != fixture_mask) return false;
      if (alive != nullptr) return alive->contains(before);
      return down == nullptr || down->may_take_down(before);
    }

    /// The real tasks from the start to node `id` (a phase switch is none).
    detail::RealPath real_path(Id id) const {
      return detail::real_path(search, symmetry, id, [this](const Node& n) {
        std::optional<PlannedTask> t;
        if (n.rule < 0) return t;
        t = detail::planned_task(impl.rules.rule(n.rule), n.slot);
        t->action = n.tag == kInstalling ? TaskAction::Install : TaskAction::Remove;
        return t;
      });
    }
    std::vector<PlannedTask> tasks_to(Id id) const { return real_path(id).tasks; }

    /// Files a neighbour of the expanded state (through `rule`) as its least image.
    auto filed_through(int rule) const {
      const auto least = symmetry.successor(images, rule);
      return [this, least](const State&, int q) {
        const auto [pose, frame] = symmetry.pose(least.symmetries, q);
        return detail::Filed<W>{least.state, pose, frame};
      };
    }

    /// One greedy step of a dive: the task, its cost and the state and pose it leaves.
    struct Step {
      double cost = kInfinity;
      double rank = kInfinity;
      int rule = -1;
      int slot = -1;
      State next{};
    };

    /// The cheapest next task from (s, pose) in `phase` into a state `accept` takes, ranked by
    /// its cost plus, with `ahead`, the search's bound on the rest after it: the costs of
    /// expand(), one direction per task (its best).
    template <typename Accept>
    Step cheapest_step(const State& s, int pose, std::int32_t phase, bool ahead,
                       const Accept& accept) {
      Impl& m = impl;
      const bool has_before = pose >= 0;
      const double inertia = has_before ? m.model.inertia(s) : 0.0;
      const std::vector<std::uint64_t> present = m.model.present(s);
      std::vector<Step> candidates;
      auto consider = [&](int rule_index, const State& next, unsigned dirs, double paid,
                          const auto& bound) {
        const TaskRule<W>& r = m.rules.rule(rule_index);
        Step best;
        for (int d = 0; d < r.direction_count; ++d) {
          if (!(dirs & (1u << d))) continue;
          const int q = m.model.pose_of(rule_index, d);
          if (!m.model.reachable(q)) continue;
          const double c = paid + (has_before ? m.model.motion(pose, q, inertia) : 0.0);
          const double rank = c + (ahead ? bound(q) : 0.0);
          if (rank < best.rank) best = {c, rank, rule_index, d, next};
        }
        if (best.rule >= 0) candidates.push_back(best);
      };
      if (phase == kInstalling) {
        m.rules.for_each_successor(s, [&](int rule_index, const State& next, unsigned dirs) {
          const TaskRule<W>& r = m.rules.rule(rule_index);
          if (s.none() && job.fixture != kNone && r.piece != job.fixture) return;
          const double paid = has_before
                                  ? m.model.install(m.model.struts_added(present, rule_index)) +
                                        m.stability_of(next, job.fixture)
                                  : 0.0;
          const int missing = m.model.missing_after(present, rule_index);
          consider(rule_index, next, dirs, paid, [&](int q) {
            return m.heuristic.lower_bound(next, q, m.model.inertia(next), missing);
          });
        });
      } else {
        m.rules.for_each_predecessor(s, [&](int rule_index, const State& before, unsigned dirs) {
          if (!before.none() && (before & fixture_mask) != fixture_mask) return;
          const double paid =
              has_before
                  ? m.model.install(m.model.struts_added(m.model.present(before), rule_index)) +
                        m.stability_of(before, job.fixture)
                  : 0.0;
          consider(rule_index, before, dirs, paid,
                   [&](int q) { return m.removal_bound(job, before, q); });
        });
      }
      std::stable_sort(candidates.begin(), candidates.end(),
                       [](const Step& a, const Step& b) { return a.rank < b.rank; });
      for (const Step& c : candidates) {
        if (accept(c.next)) return c;
      }
      return {};
    }

    /// Appends to `tasks` a greedy completion of the job from (s, pose) in `phase`: removals
    /// that keep the job possible until it may switch (it switches at once), then installs into
    /// states that can be completed (`tested`: as far as the dead-end tests tell,
    /// test_then_prove). Its cost; +infinity when it found no way on or was still short of the
    /// goal at `give_up`.
    double complete_greedily(State s, int pose, std::int32_t phase, bool ahead, bool tested,
                             std::vector<PlannedTask>& tasks,
                             std::chrono::steady_clock::time_point give_up) {
      double total = 0.0;
      const auto completable = [this, tested](const State& next) {
        return tested ? impl.oracle.may_complete(next) : impl.oracle.can_complete(next);
      };
      const auto removable = [this, tested](const State& before) {
        if (before.none()) return true;
        if (alive != nullptr) return alive->contains(before);
        if (down == nullptr) return true;
        return tested ? down->may_take_down(before) : down->can_take_down(before);
      };
      while (true) {
        if (std::chrono::steady_clock::now() > give_up) return kInfinity;
        if (phase == kInstalling) {
          if (s == impl.rules.complete_state()) return total;
        } else {
          if (job.when == Switch::Never && s.none()) return total;
          if (impl.may_switch(job, s)) {
            phase = kInstalling;
            total += impl.switch_cost(job);
            continue;
          }
        }
        const Step pick = phase == kInstalling ? cheapest_step(s, pose, phase, ahead, completable)
                                               : cheapest_step(s, pose, phase, ahead, removable);
        if (pick.rule < 0) return kInfinity;
        PlannedTask t = detail::planned_task(impl.rules.rule(pick.rule), pick.slot);
        t.action = phase == kInstalling ? TaskAction::Install : TaskAction::Remove;
        tasks.push_back(t);
        total += pick.cost;
        pose = impl.model.pose_of(pick.rule, pick.slot);
        s = pick.next;
      }
    }

    double replay_cost(const std::vector<PlannedTask>& tasks, int pose) {
      return impl.replay_cost(job, tasks, pose);
    }

    /// A disassembly or teardown seeded with an assembly from the fixture, reversed (each of
    /// its steps undoes one installation in the state it leaves), the teardown's rebuild that
    /// assembly itself: the assembly planner's A* and dives find such plans fast, and under
    /// rotation and translation (motions the same either way) a disassembly costs what its
    /// reversed assembly does. Costed as the search charges it; none when the assembly found
    /// no plan in its share of the budget.
    detail::Completion reversed_assembly(const Budget& searching, int start_pose) {
      PlanOptions options;
      options.method = PlanMethod::AStar;
      options.weights = impl.weights;
      options.first_piece = job.fixture;
      options.budget = searching;
      const auto now = std::chrono::steady_clock::now();
      auto until = now + detail::seconds(kSeedSeconds);
      if (searching.deadline) {
        until =
            std::min(until, now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                      (*searching.deadline - now) * kSeedShare));
      }
      options.budget.deadline = until;
      const PlanResult a = plan_assembly(impl.rules, impl.oracle, impl.costs, options);
      impl.oracle.set_budget(searching);
      detail::Completion c;
      if (a.tasks.empty() || !(a.objective < kInfinity)) return c;
      for (auto it = a.tasks.rbegin(); it != a.tasks.rend(); ++it) {
        c.tasks.push_back(*it);
        c.tasks.back().action = TaskAction::Remove;
      }
      if (job.when == Switch::Empty) {
        for (PlannedTask task : a.tasks) {
          task.action = TaskAction::Install;
          c.tasks.push_back(task);
        }
      }
      c.cost = replay_cost(c.tasks, start_pose);
      if (!(c.cost < kInfinity)) c.tasks.clear();
      return c;
    }

    /// The node's path completed greedily twice, the better kept (planner.cpp's dives): each
    /// step the least cost plus the bound on the rest, and the plain cheapest next task. With a
    /// plan in hand neither runs past `until` or the search's deadline, whichever is later.
    detail::Completion dive(Id id, std::chrono::steady_clock::time_point until = {}) {
      const Node& node = search.node(id);
      const State s = search.state(id);
      const int pose = node.pose;
      const std::int32_t phase = node.tag;
      const double g = node.g;
      const auto give_up = search.dive_gives_up(until);
      // Found in the node's frame, then mapped to the real one.
      std::vector<PlannedTask> ahead_rest;
      std::vector<PlannedTask> plain_rest;
      const auto from_node = [&](bool ahead, std::vector<PlannedTask>& rest) {
        return detail::test_then_prove(
            [&](bool tested) {
              rest.clear();
              return complete_greedily(s, pose, phase, ahead, tested, rest, give_up);
            },
            give_up);
      };
      const double ahead = from_node(true, ahead_rest);
      const double plain = from_node(false, plain_rest);
      return detail::completed(symmetry, real_path(id), g + std::min(ahead, plain),
                               plain < ahead ? plain_rest : ahead_rest);
    }

    void expand(Id id, const Node& node, const State& s) {
      symmetry.images(s, images);
      const bool has_before = node.pose >= 0;
      const double inertia = has_before ? impl.model.inertia(s) : 0.0;
      const std::int32_t depth = node.progress + 1;  // ties on f go to the deeper node
      if (node.tag == kInstalling) {
        install_from(id, node, s, inertia, depth);
        return;
      }
      if (impl.may_switch(job, s)) {
        const int missing = impl.total_struts - impl.struts_present(s);
        search.offer(s, node.pose, kInstalling, node.g + impl.switch_cost(job), {id}, depth,
                     [&] { return impl.heuristic.lower_bound(s, node.pose, inertia, missing); });
      }
      impl.rules.for_each_predecessor(s, [&](int rule_index, const State& before, unsigned dirs) {
        // The fixture stays, unless it is the last piece: the truss is all off the fixture.
        if (!before.none() && !removal_kept(before)) return;
        const TaskRule<W>& r = impl.rules.rule(rule_index);
        const double paid = has_before ? impl.model.install(impl.model.struts_added(
                                             impl.model.present(before), rule_index)) +
                                             impl.stability_of(before, job.fixture)
                                       : 0.0;
        detail::offer_task(
            search, impl.model, r, rule_index, id, node, before, dirs, paid, inertia, kRemoving,
            depth, [&](int q) { return impl.removal_bound(job, before, q); },
            filed_through(rule_index));
      });
    }

    void install_from(Id id, const Node& node, const State& s, double inertia, std::int32_t depth) {
      const bool has_before = node.pose >= 0;
      const std::vector<std::uint64_t> present = impl.model.present(s);
      impl.oracle.prepare(s, successors_of);
      impl.rules.for_each_successor(s, [&](int rule_index, const State& next, unsigned dirs) {
        const TaskRule<W>& r = impl.rules.rule(rule_index);
        if (s.none() && job.fixture != kNone && r.piece != job.fixture) return;
        if (!impl.oracle.may_complete_after(successors_of, next, rule_index)) return;
        const double paid = has_before
                                ? impl.model.install(impl.model.struts_added(present, rule_index)) +
                                      impl.stability_of(next, job.fixture)
                                : 0.0;
        const int missing = impl.model.missing_after(present, rule_index);
        const double next_inertia = impl.model.inertia(next);
        detail::offer_task(
            search, impl.model, r, rule_index, id, node, next, dirs, paid, inertia, kInstalling,
            depth,
            [&](int q) { return impl.heuristic.lower_bound(next, q, next_inertia, missing); },
            filed_through(rule_index));
      });
    }
  };

  /// A share of what is left of `budget`'s time (all of it without a deadline).
  static Budget share(const Budget& budget, double fraction) {
    Budget part = budget;
    if (budget.deadline) {
      const auto now = std::chrono::steady_clock::now();
      part.deadline = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                (*budget.deadline - now) * fraction);
    }
    return part;
  }

  /// Whether the removals of a job that takes everything off are held to the exact alive set
  /// (one state word, or the backward enumeration at hand) rather than the removal oracle.
  bool alive_set_fits() const { return !oracle.lazy() || rules.layout().word_count() == 1; }

  /// A teardown and rebuild past one word, from its parts: the removal phase is a disassembly
  /// and the rebuild an assembly from the fixture whose first task also pays (its struts, the
  /// fixture's stability, the motion from the last removal), so the optimum is at least the
  /// disassembly's plus the replacement plus the assembly's plus what the fixture's
  /// installation pays besides the motion; the two plans joined reach it when that motion is
  /// none (under rotation the reversed assembly and the assembly meet at one pose). Otherwise
  /// the teardown's own search, with the joined plan as its incumbent.
  PlanResult teardown_by_parts(const Job& job, const Budget& budget) {
    const auto started = std::chrono::steady_clock::now();
    Job takedown = job;
    takedown.kind = PlanKind::Disassembly;
    takedown.when = Switch::Never;
    const PlanResult down = run(takedown, share(budget, 1.0 / 3));
    PlanOptions options;
    options.method = PlanMethod::AStar;
    options.weights = weights;
    options.first_piece = job.fixture;
    options.budget = share(budget, 0.5);
    const PlanResult up = plan_assembly(rules, oracle, costs, options);
    const State fixture = fixture_bits(job.fixture);
    const int first = install_rule(job.fixture, true);
    const double fixture_charge = model.install(model.struts_added(model.present(State{}), first)) +
                                  stability_of(fixture, job.fixture);
    const double bound = down.lower_bound + switch_cost(job) + up.lower_bound + fixture_charge;
    detail::Completion joined;
    if (!down.tasks.empty() && !up.tasks.empty() && down.objective < kInfinity &&
        up.objective < kInfinity) {
      joined.tasks = down.tasks;
      for (PlannedTask t : up.tasks) {
        t.action = TaskAction::Install;
        joined.tasks.push_back(t);
      }
      joined.cost = replay_cost(job, joined.tasks, -1);
      if (!(joined.cost < kInfinity)) joined.tasks.clear();
    }
    const bool proven = down.status == PlanStatus::Optimal && up.status == PlanStatus::Optimal &&
                        joined.cost <= bound + 1e-9 * (1 + std::abs(bound));
    PlanResult result;
    if (proven) {
      result = down;
      result.stats = {};  // the parts' are added below
      result.scenario.kind = job.kind;
      result.scenario.replaced_strut = job.strut;
      result.tasks = std::move(joined.tasks);
      result.status = PlanStatus::Optimal;
      result.run_status = RunStatus::Complete;
      result.objective = result.lower_bound = result.upper_bound =
          detail::reported_cost(joined.cost);
    } else {
      result = run(job, budget, std::move(joined));
      if (result.status == PlanStatus::Incomplete)
        result.lower_bound = std::min(std::max(result.lower_bound, bound), result.upper_bound);
    }
    result.stats.states_expanded += down.stats.states_expanded + up.stats.states_expanded;
    result.stats.states_generated += down.stats.states_generated + up.stats.states_generated;
    result.stats.stability_analyses += up.stats.stability_analyses;
    result.stats.memory_bytes =
        std::max({result.stats.memory_bytes, down.stats.memory_bytes, up.stats.memory_bytes});
    result.stats.seconds = seconds_since(started);
    return result;
  }

  /// `seed`: a plan of the job known before the search, its first incumbent.
  /// A resumption of `installed` after `previous`; `installs_only`: no removals first.
  Job resume_job(const std::vector<PieceId>& installed, std::optional<PlannedTask> previous,
                 PieceId fixture, bool installs_only) const {
    Job job;
    job.kind = PlanKind::Resume;
    job.start_pieces = installed;
    job.start = state_of(installed);
    job.previous = previous;
    job.fixture = fixture;
    job.when = Switch::Completable;
    job.installs_only = installs_only;
    return job;
  }

  PlanResult run(const Job& job, const Budget& budget, detail::Completion seed = {}) {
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
    // The search stops kCompletionSeconds before the deadline, so that the plans completed
    // after a stop end by it.
    const Budget searching = detail::searching_budget(budget, started);
    oracle.set_budget(searching);
    // The alive states only prune; the lazy oracle's engines do without them on trusses past one
    // state word, whose alive graphs do not fit (about 10^8 states on the 3-ring), and so does
    // a run whose budget stopped their build. There the removal oracle keeps the removals in
    // states the fixture can still be reached from.
    const bool filter = job.stay_alive && alive_set_fits();
    const FlatStateSet<W>* alive = filter ? alive_set(job.fixture, searching) : nullptr;
    RemovalOracle<W>* down =
        job.stay_alive && alive == nullptr ? &removal_oracle(job.fixture) : nullptr;
    if (down != nullptr) down->set_budget(searching);
    const std::uint64_t analyses_before = model.analyses();

    Search search(StateCodec<W>(rules), 1 << 16, detail::successor_bound(rules), searching);
    const detail::NodeSymmetry<W>& fold = fold_for(job);
    Planner planner{*this, job, search, alive, down, fixture_bits(job.fixture), fold, {}, {}};
    const int start_pose = job.previous
                               ? static_cast<int>(structure().piece(job.previous->piece).unit) * 6 +
                                     job.previous->direction.index()
                               : -1;
    search.offer(job.start, start_pose, job.installs_only ? kInstalling : kRemoving, 0.0, {}, 0,
                 [] { return 0.0; });
    // Past one word, where the removals are no longer held to the exact alive set, an incumbent
    // from the start: the reversed assembly.
    if (down != nullptr && (job.when == Switch::Never || job.when == Switch::Empty))
      search.offer_plan(planner.reversed_assembly(searching, start_pose));
    search.offer_plan(std::move(seed));
    const auto outcome = search.run(planner, searching);
    result.run_status = outcome.run_status;
    if (outcome.run_status != RunStatus::Complete) {
      // The best plan so far: the incumbent, or a dive from one of the best open nodes, with the
      // oracles answering exactly again until kCompletionSeconds from now.
      const Budget completing = detail::completion_budget(budget);
      oracle.set_budget(completing);
      if (down != nullptr) down->set_budget(completing);
      const auto until = *completing.deadline;
      search.complete_best_open(until, [&](Id id) { return planner.dive(id, until); });
    }
    result.stats.states_expanded = search.expansions();
    result.stats.states_generated = search.generated();
    result.stats.stability_analyses = model.analyses() - analyses_before;
    result.stats.memory_bytes = search.memory_bytes() + planner.memory_bytes();
    result.stats.seconds = seconds_since(started);
    detail::Completion& incumbent = search.incumbent();
    if (result.run_status != RunStatus::Complete) {
      result.status = PlanStatus::Incomplete;
      result.objective = result.upper_bound = detail::reported_cost(incumbent.cost);
      if (result.objective < kInfinity) result.tasks = std::move(incumbent.tasks);
      result.lower_bound = std::min(detail::reported_cost(outcome.lower_bound), result.upper_bound);
      return result;
    }
    double optimum = outcome.lower_bound;
    if (outcome.goal >= 0) {
      result.tasks = planner.tasks_to(outcome.goal);
      optimum = search.node(outcome.goal).g;
    } else if (incumbent.cost < kInfinity) {
      // Every node that could beat the incumbent was expanded: it is optimal.
      result.tasks = std::move(incumbent.tasks);
      optimum = incumbent.cost;
    } else {
      result.status = PlanStatus::Infeasible;
      result.objective = result.upper_bound = result.lower_bound = kInfinity;
      return result;
    }
    result.status = PlanStatus::Optimal;
    result.objective = result.lower_bound = result.upper_bound = detail::reported_cost(optimum);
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
  // Nearest first, so that only the nearest pieces are asked whether an assembly can start with
  // them: without the backward set each answer is a search through a whole assembly, and asking
  // every piece of the 10-ring took two minutes.
  std::vector<std::pair<double, PieceId>> by_distance;
  for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p) {
    const Cell c = s.piece(p).cell;
    by_distance.emplace_back(std::hypot(s.geometry().x_of(c) - ox, s.geometry().y_of(c) - oy), p);
  }
  std::sort(by_distance.begin(), by_distance.end());
  for (std::size_t k = 0; k < by_distance.size(); ++k) {
    if (!can_start_assembly(by_distance[k].second)) continue;
    // Of the pieces as near (to rounding), the first by id.
    PieceId best = by_distance[k].second;
    for (std::size_t j = k + 1;
         j < by_distance.size() && by_distance[j].first <= by_distance[k].first + 1e-9; ++j) {
      if (by_distance[j].second < best && can_start_assembly(by_distance[j].second))
        best = by_distance[j].second;
    }
    return best;
  }
  return kNone;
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
    cached =
        impl_->alive_set_fits() ? impl_->run(job, budget) : impl_->teardown_by_parts(job, budget);
  }
  PlanResult result = *cached;
  result.scenario.replaced_strut = strut;
  return result;
}

template <int W>
PlanResult RestructurePlanner<W>::resume(const std::vector<PieceId>& installed,
                                         std::optional<PlannedTask> previous, PieceId fixture,
                                         const Budget& budget) {
  return impl_->run(impl_->resume_job(installed, previous, fixture, false), budget);
}

template <int W>
PlanResult RestructurePlanner<W>::complete(const std::vector<PieceId>& installed,
                                           const PlannedTask& previous, PieceId fixture,
                                           const Budget& budget) {
  return impl_->run(impl_->resume_job(installed, previous, fixture, true), budget);
}

#define TRUSSPLAN_INSTANTIATE(W) template class RestructurePlanner<W>;
TRUSSPLAN_FOR_EACH_WORD_COUNT(TRUSSPLAN_INSTANTIATE)
#undef TRUSSPLAN_INSTANTIATE

}  // namespace trussplan
