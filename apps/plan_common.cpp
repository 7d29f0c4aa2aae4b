#include "plan_common.hpp"

#include <iostream>

#include "output_file.hpp"
#include "plan_run.hpp"
#include "run_control.hpp"
#include "subcommands.hpp"
#include "trussplan/io/atomic_write.hpp"
#include "trussplan/io/facility_file.hpp"
#include "trussplan/io/plan_file.hpp"

namespace trussplan::apps {

void CostOptions::add_options(CLI::App& command) {
  cost_option =
      command
          .add_option("--cost", cost,
                      "Cost term or weighted sum: rotation, translation, time, energy, stability, "
                      "e.g. \"1*rotation+0.5*time\"")
          ->capture_default_str();
  facility_option =
      command.add_option("--facility", facility_file,
                         "Facility file (default: data/facility/nasa-langley.json's values)");
}

CostWeights CostOptions::weights() const {
  try {
    return parse_cost_expression(cost);
  } catch (const CostExpressionError& e) {
    throw UsageError(std::string("--cost: ") + e.what());
  }
}

Facility CostOptions::facility() const {
  if (facility_file.empty()) return default_facility();
  return io::read_facility_file(facility_file);  // FacilityError is an InputError
}

void emit_plan(const Structure& s, const CostEvaluator& costs, const CostWeights& weights,
               const PlanResult& result, const PlanResult* compare, const std::string& output,
               bool json) {
  // A stopped run with no plan yet has nothing to write: an existing file is left as it was.
  const bool has_plan = result.status != PlanStatus::Incomplete || !result.tasks.empty();
  const bool to_file = !output.empty() && !is_stdout(output) && has_plan;
  json = json || is_stdout(output);
  // One replay for the file and the table: it analyses the stability of every step.
  const io::PlanReplay replay = io::replay_plan(s, costs, result);
  if (to_file || json) {
    const std::string text = plan_file_text(s, costs, weights, result, compare, replay);
    // Atomic: an interruption or a full disk never leaves a half-written plan file.
    if (to_file) io::write_file_atomically(output, text);
    if (json) std::cout << text;
  }
  if (!json) {
    std::cout << io::plan_table(s, costs, weights, result, compare, replay);
    if (!has_plan && !output.empty()) std::cout << "no plan yet: " << output << " not written\n";
  }
}

PlanResult interactive_plan(const Structure& structure, const CostEvaluator& costs,
                            const CostWeights& weights, const std::vector<PlannedTask>& done,
                            bool complete, double optimum_bound) {
  PlanResult result;
  result.method = "interactive";
  result.tasks = done;
  for (const CostVector& v : task_cost_breakdown(structure, costs, done))
    result.objective += weights.combine(v);
  const bool optimal =
      complete && result.objective <= optimum_bound + 1e-9 * std::max(1.0, std::abs(optimum_bound));
  result.status = !complete ? PlanStatus::Partial
                  : optimal ? PlanStatus::Optimal
                            : PlanStatus::Feasible;
  result.upper_bound = result.objective;
  result.lower_bound = complete ? std::min(optimum_bound, result.objective) : 0.0;
  return result;
}

ExitCode exit_code_of(const PlanResult& r) {
  switch (r.status) {
    case PlanStatus::Optimal:
    case PlanStatus::Feasible:
    case PlanStatus::Partial:
      return ExitCode::kSuccess;
    case PlanStatus::Infeasible:
      return ExitCode::kInfeasible;
    case PlanStatus::DeadEnd:
      return ExitCode::kDeadEnd;
    case PlanStatus::Incomplete:
      return RunControl::exit_code(r.run_status);
  }
  return ExitCode::kInternal;
}

}  // namespace trussplan::apps
