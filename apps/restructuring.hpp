// What disassemble, repair and resume share with the Python module: a RestructurePlanner over the
// truss's rules with its fixture resolved, a faulty strut named by id or by its nodes' cells, a
// repair with its phases and the teardown it saves against, and where a resumption starts (a
// plan's first steps, a state file or pieces named) and with which fixture.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "piece_spec.hpp"
#include "trussplan/io/plan_file.hpp"
#include "trussplan/search/reference_rules.hpp"
#include "trussplan/search/repair.hpp"
#include "usage_error.hpp"

namespace trussplan::apps {

/// The pieces installed in `replay`'s state, in an order that installs them.
std::vector<PieceId> installed_pieces(const Structure& s, const AssemblyReplay& replay);

/// Everything a restructuring run needs, for the truss's packed-state width W.
template <int W>
struct RestructureSession {
  const Structure& structure;
  const CostEvaluator& costs;
  const CostWeights& weights;
  const RuleTables<W>& rules;
  RestructurePlanner<W>& planner;
  PieceId fixture;
  Budget budget;

  /// UsageError unless an assembly can start with the fixture (a disassembly ends with it, a
  /// rebuild starts with it).
  void require_fixture_can_hold_the_truss() const {
    if (planner.can_start_assembly(fixture)) return;
    throw UsageError("--fixture: no complete assembly starts with " +
                     piece_label(structure.piece(fixture)) + ", so it cannot hold the truss");
  }
};

/// Builds the rules and the planner for `s` (dead ends recognised lazily), resolves the fixture
/// (`named`, else `fixture_default`, else the planner's default) and returns `body(session)`.
/// CommandFailure (infeasible) when no complete assembly exists from any first piece.
template <typename Body>
auto with_restructure_planner(const Structure& s, const CostEvaluator& costs,
                              const CostWeights& weights, const Budget& budget, PieceId named,
                              PieceId fixture_default, Body&& body) {
  return dispatch_word_count(StateLayout(s).word_count(), [&](auto words) {
    constexpr int W = decltype(words)::value;
    const RuleTables<W> rules(s);
    RestructurePlanner<W> planner(rules, costs, weights);
    PieceId fixture = named != kNone ? named : fixture_default;
    if (fixture == kNone) fixture = planner.default_fixture();
    if (fixture == kNone) {
      throw CommandFailure(ExitCode::kInfeasible,
                           "no complete assembly of the truss exists, from any first piece");
    }
    RestructureSession<W> session{s, costs, weights, rules, planner, fixture, budget};
    return body(session);
  });
}

/// "(0,0)-(2,0)": the cells of a strut's two nodes.
std::string strut_ends(const Structure& s, StrutId id);

/// "17" (a strut id, as plan files and `info --json` give them) or "I,J-K,L" (the cells of its
/// two nodes, in either order); UsageError naming `option` otherwise.
StrutId parse_strut(const Structure& s, const std::string& option, const std::string& spec);

/// A repair's cost split into its phases.
struct RepairPhases {
  int removed = 0;
  double removal = 0.0;
  double replacement = 0.0;
  double reinstallation = 0.0;
};

/// The phases of repair `r`, from its replay (`replay`, its tasks' costs).
RepairPhases phases_of(const CostWeights& w, const PlanResult& r, const io::PlanReplay& replay);

nlohmann::ordered_json phases_json(const RepairPhases& phases);

struct RepairRun {
  PlanResult result;
  /// Set for an optimal repair: its phases, the teardown and rebuild it saves against (when
  /// that run finished) and the plan file `repair -o` writes (with both).
  std::optional<RepairPhases> phases;
  std::optional<PlanResult> teardown;
  std::string file_text;
  /// The optimal repair's replay, which its phases, its file and its table share.
  io::PlanReplay replay;
};

/// The plan file of an optimal repair: the plan, its phases and the teardown's saving.
std::string repair_file_text(const Structure& s, const CostEvaluator& costs,
                             const CostWeights& weights, const PlanResult& result,
                             const RepairPhases& phases, const PlanResult& teardown,
                             const io::PlanReplay& replay);

/// The cheapest repair of `strut`, and what it is compared with.
template <int W>
RepairRun repair_strut(RestructureSession<W>& session, StrutId strut) {
  RepairRun run;
  run.result = session.planner.repair(strut, session.fixture, session.budget);
  if (run.result.status != PlanStatus::Optimal) return run;
  run.teardown = session.planner.teardown_and_rebuild(strut, session.fixture, session.budget);
  run.replay = io::replay_plan(session.structure, session.costs, run.result);
  run.phases = phases_of(session.weights, run.result, run.replay);
  run.file_text = repair_file_text(session.structure, session.costs, session.weights, run.result,
                                   *run.phases, *run.teardown, run.replay);
  return run;
}

/// Where a resumption starts.
struct StartingPoint {
  std::shared_ptr<const Structure> structure;
  std::optional<Facility> facility;  // a plan's
  std::optional<std::string> cost;   // a plan's
  std::vector<PieceId> installed;
  std::optional<PlannedTask> previous;
  PieceId fixture = kNone;  // a plan's
  std::string described;
};

/// The first `steps` tasks (all when not given) of `plan`, read from `source`: UsageError when
/// it has fewer, InputError when they break a rule.
StartingPoint starting_point_from_plan(const io::PlanDocument& plan, const std::string& source,
                                       std::optional<int> steps);

/// The state of `structure` in `state_file` (when not empty), else the pieces `installed` name
/// (`option` in messages); InputError or UsageError when they do not form a state.
StartingPoint starting_point_from_pieces(std::shared_ptr<const Structure> structure,
                                         const std::string& state_file,
                                         const std::vector<std::string>& installed,
                                         const std::string& option);

/// The fixture of a resumption: the named one (`named_spec` not empty), else the plan's, else the
/// first installed piece an assembly can start with; UsageError (naming `option`) when it is not
/// installed in the state.
template <int W>
PieceId resume_fixture(const RestructureSession<W>& session, const StartingPoint& start,
                       const std::string& option, const std::string& named_spec) {
  const Structure& s = session.structure;
  PieceId fixture = session.fixture;
  if (named_spec.empty() && start.fixture == kNone && !start.installed.empty()) {
    fixture = start.installed.front();
    for (PieceId p : start.installed) {
      if (session.planner.can_start_assembly(p)) {
        fixture = p;
        break;
      }
    }
  }
  if (!start.installed.empty()) {
    // Installed in the state: listed, or (a half octahedron) held by its full octahedron.
    AssemblyReplay replay(s);
    for (PieceId p : start.installed)
      replay.install(p);
    if (!replay.installed(fixture)) {
      throw UsageError(option + " " + named_spec + ": " + piece_label(s.piece(fixture)) +
                       " is not installed in " + start.described);
    }
  }
  return fixture;
}

}  // namespace trussplan::apps
