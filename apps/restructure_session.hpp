// What disassemble, repair and resume share: the truss, costs and fixture options, and a
// RestructurePlanner over the truss, built once per run (restructuring.hpp).
#pragma once

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "piece_spec.hpp"
#include "plan_common.hpp"
#include "plan_run.hpp"
#include "restructuring.hpp"
#include "run_control.hpp"
#include "structure_source.hpp"
#include "subcommands.hpp"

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

/// The restructuring session of `options` (restructuring.hpp's with_restructure_planner): the
/// budget of the run options less what the plan's report will take (reserve_for_report), the
/// fixture of --fixture, else `fixture_default`.
template <typename Body>
ExitCode with_restructure_session(const RestructureOptions& options, const Structure& s,
                                  const CostEvaluator& costs, const CostWeights& weights,
                                  PieceId fixture_default, Body&& body) {
  const Budget budget = reserve_for_report(s, costs, options.control.budget());
  PieceId named = kNone;
  if (!options.fixture.empty()) named = parse_piece_spec(s, "--fixture", options.fixture);
  return with_restructure_planner(s, costs, weights, budget, named, fixture_default,
                                  std::forward<Body>(body));
}

}  // namespace trussplan::apps
