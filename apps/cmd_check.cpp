// `trussplan check`: replays a plan file against the truss it embeds and tells whether the plan is
// valid (the checker itself is io::check_plan, io/src/plan_check.cpp, which the plan fuzz target
// drives too). A violation is reported as one line naming the step and the piece; exit code 12.
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "plan_verdict.hpp"
#include "subcommands.hpp"
#include "trussplan/io/plan_check.hpp"
#include "trussplan/io/plan_file.hpp"
#include "trussplan/io/text_format.hpp"

namespace trussplan::apps {
namespace {

struct CheckOptions {
  std::string plan_file;
  bool json = false;
};

std::string summary_text(const io::PlanDocument& plan, const io::PlanVerdict& verdict,
                         PlanEnd end) {
  std::string what = to_string(plan.scenario.kind);
  if (plan.scenario.kind == PlanKind::Resume) what += " plan";
  if (end != PlanEnd::Complete) what = "partial " + what;
  const bool vowel = what.front() == 'a';
  std::string out = fmt::format("plan OK: {} {} of {}, all preconditions hold", vowel ? "an" : "a",
                                what, io::counted(plan.tasks.size(), "task"));
  if (verdict.details_checked) out += ", recorded poses and struts match";
  if (end == PlanEnd::Partial) out += "\nit stops before the end: the truss can still be completed";
  if (end == PlanEnd::DeadEnd) {
    out += "\nit stops in a dead end: by the rules the truss can no longer be completed from there";
  }
  out += "\ncosts recomputed:";
  const char* separator = " ";
  for (CostTerm t : kAllCostTerms) {
    out += fmt::format("{}{} {} {}", separator, to_string(t),
                       io::format_quantity(verdict.totals[index_of(t)]), unit_of(t));
    separator = ", ";
  }
  out += fmt::format("; objective ({}) {}\n", plan.weights.expression,
                     io::format_quantity(verdict.objective));
  for (int step : verdict.mechanism_steps)
    out += io::mechanism_note(static_cast<std::uint64_t>(step));
  return out;
}

ExitCode run_check(const CheckOptions& options) {
  const io::PlanDocument plan = io::read_plan_file(options.plan_file);
  const io::PlanVerdict verdict = io::check_plan(plan);
  std::optional<PlanEnd> end;
  if (!verdict.violation) end = plan_end(plan);
  if (options.json) {
    std::cout << verdict_json(options.plan_file, plan, verdict, end).dump(2) << '\n';
    return verdict.violation ? ExitCode::kInvalidPlan : ExitCode::kSuccess;
  }
  if (const auto& v = verdict.violation) {
    throw CommandFailure(ExitCode::kInvalidPlan, options.plan_file + ": " +
                                                     v->where(static_cast<int>(plan.tasks.size())) +
                                                     ": " + v->problem);
  }
  std::cout << summary_text(plan, verdict, *end);
  return ExitCode::kSuccess;
}

}  // namespace

Subcommand add_check_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "check",
      "Replay a plan file: check every precondition and recompute every cost (exit 12 if invalid)");
  auto options = std::make_shared<CheckOptions>();
  command->add_option("PLAN", options->plan_file, "The plan file (written by trussplan plan -o)")
      ->required();
  command->add_flag("--json", options->json, "Print the verdict as JSON");
  return {command, [options] { return run_check(*options); }};
}

}  // namespace trussplan::apps
