// What the planning subcommands (plan, disassemble, repair, resume) share: the cost and facility
// options, writing a plan out, and the exit code of a plan's status.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "exit_codes.hpp"
#include "trussplan/costs/cost_expression.hpp"
#include "trussplan/costs/facility.hpp"
#include "trussplan/search/planner.hpp"

namespace trussplan::apps {

/// --cost TERM|EXPR and --facility FILE.
struct CostOptions {
  std::string cost = "rotation";
  std::string facility_file;
  CLI::Option* cost_option = nullptr;
  CLI::Option* facility_option = nullptr;

  void add_options(CLI::App& command);
  bool cost_given() const { return cost_option != nullptr && cost_option->count() > 0; }
  /// The weights of --cost; UsageError on a bad expression.
  CostWeights weights() const;
  /// The facility of --facility (InputError on a bad file), or the default one.
  Facility facility() const;
};

/// The plan file to `output` (atomically) and/or stdout (`json`, or `output` "-"), else the
/// table on stdout.
void emit_plan(const Structure& structure, const CostEvaluator& costs, const CostWeights& weights,
               const PlanResult& result, const PlanResult* compare, const std::string& output,
               bool json);

/// The plan of an interactive session (a person chose the tasks `done`, an assembly from the
/// empty state): method "interactive"; status partial until it installs the whole truss
/// (`complete`), then optimal when its cost is at most `optimum_bound`, a proven lower bound on
/// the optimum (the optimum itself where it is known), else feasible.
PlanResult interactive_plan(const Structure& structure, const CostEvaluator& costs,
                            const CostWeights& weights, const std::vector<PlannedTask>& done,
                            bool complete, double optimum_bound);

/// 0 for a plan, 10 proven infeasible, 11 greedy dead end, 20-22 a budget or signal stop.
ExitCode exit_code_of(const PlanResult& result);

}  // namespace trussplan::apps
