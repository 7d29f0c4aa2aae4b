// What disassemble, repair and resume share: the truss, costs and fixture options, and a
// RestructurePlanner over the truss's completable states, built once per run.
#pragma once

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "piece_spec.hpp"
#include "plan_common.hpp"
#include "run_control.hpp"
#include "structure_source.hpp"
#include "subcommands.hpp"
#include "trussplan/search/enumerate.hpp"
#include "trussplan/search/reference_rules.hpp"
#include "trussplan/search/repair.hpp"

namespace trussplan::apps {

struct RestructureOptions {
  StructureSource source;
  RunControl control;
  CostOptions cost;
  std::string fixture;
  std::string output;
  bool json = false;

  /// `with_source`: the truss comes from FILE or a generator (resume --plan brings its own).
  void add_options(CLI::App& command, bool with_source = true) {
    if (with_source) source.add_options(command);
    control.add_options(command);
    cost.add_options(command);
    command.add_option("--fixture", fixture,
                       "The piece clamped to the fixture, CELL:PIECE (default: the piece nearest "
                       "the turntable axis that an assembly can start with)");
  }
};

/// The pieces installed in `replay`'s state, in an order that installs them.
inline std::vector<PieceId> installed_pieces(const Structure& s, const AssemblyReplay& replay) {
  std::vector<PieceId> out;
  std::vector<PieceId> second_halves;
  for (std::size_t u = 0; u < s.units().size(); ++u) {
    const Unit& unit = s.units()[u];
    if (unit.kind != UnitKind::Octahedron) {
      const PieceId p = s.piece_of(static_cast<UnitId>(u), unit.apex);
      if (replay.installed(p)) out.push_back(p);
      continue;
    }
    const PieceId a = s.piece_of(static_cast<UnitId>(u), Hour::from_index(0));
    const PieceId b = s.piece_of(static_cast<UnitId>(u), Hour::from_index(3));
    if (replay.installed(a) && replay.installed(b)) {
      out.push_back(a);
      second_halves.push_back(b);
      continue;
    }
    for (int k = 0; k < 6; ++k) {
      const PieceId p = s.piece_of(static_cast<UnitId>(u), Hour::from_index(k));
      if (replay.installed(p)) out.push_back(p);
    }
  }
  out.insert(out.end(), second_halves.begin(), second_halves.end());
  return out;
}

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

/// Builds the rules, the backward enumeration and the planner for `s`, resolves the fixture
/// (`fixture_default` when --fixture is not given; kNone means the planner's default) and calls
/// `body(session)`, returning its exit code. A budget stop while enumerating ends the run.
template <typename Body>
ExitCode with_restructure_session(const RestructureOptions& options, const Structure& s,
                                  const CostEvaluator& costs, const CostWeights& weights,
                                  PieceId fixture_default, Body&& body) {
  const Budget budget = options.control.budget();
  const std::unique_ptr<ProgressObserver> progress = options.control.progress();
  PieceId named = kNone;
  if (!options.fixture.empty()) named = parse_piece_spec(s, "--fixture", options.fixture);
  return dispatch_word_count(StateLayout(s).word_count(), [&](auto words) -> ExitCode {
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

}  // namespace trussplan::apps
