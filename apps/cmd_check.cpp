// `trussplan check`: replays a plan file against the truss it embeds and tells whether the plan is
// valid (the checker itself is io::check_plan, io/src/plan_check.cpp, which the plan fuzz target
// drives too). A violation is reported as one line naming the step and the piece; exit code 12.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "subcommands.hpp"
#include "trussplan/io/plan_check.hpp"
#include "trussplan/io/plan_file.hpp"

namespace trussplan::apps {
namespace {

struct CheckOptions {
  std::string plan_file;
  bool json = false;
};

/// For summaries: six significant digits.
std::string rounded(double x) {
  return std::isinf(x) ? (x > 0 ? "+infinity" : "-infinity") : fmt::format("{:.6g}", x);
}

nlohmann::ordered_json costs_json(const CostVector& v) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (CostTerm t : kAllCostTerms) {
    const double x = v[index_of(t)];
    j[to_string(t)] = std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json();
  }
  return j;
}

nlohmann::ordered_json null_if_empty(const std::string& text) {
  return text.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(text);
}

nlohmann::ordered_json verdict_json(const std::string& file, const io::PlanDocument& plan,
                                    const io::PlanVerdict& verdict) {
  const int task_count = static_cast<int>(plan.tasks.size());
  nlohmann::ordered_json j;
  j["plan"] = file;
  j["valid"] = !verdict.violation;
  j["tasks"] = task_count;
  j["cost"] = plan.weights.expression;
  if (const auto& v = verdict.violation) {
    nlohmann::ordered_json violation;
    violation["step"] = v->step == 0 ? nlohmann::ordered_json() : nlohmann::ordered_json(v->step);
    violation["piece"] = null_if_empty(v->piece);
    violation["item"] = null_if_empty(v->item);
    violation["problem"] = v->problem;
    violation["message"] = v->where(task_count) + ": " + v->problem;
    j["violation"] = violation;
  } else {
    j["violation"] = nullptr;
    j["totals"] = costs_json(verdict.totals);
    j["objective"] = std::isfinite(verdict.objective) ? nlohmann::ordered_json(verdict.objective)
                                                      : nlohmann::ordered_json();
  }
  return j;
}

std::string summary_text(const io::PlanDocument& plan, const io::PlanVerdict& verdict) {
  std::string out = fmt::format("plan OK: {} tasks, all preconditions hold", plan.tasks.size());
  if (plan.scenario.kind != PlanKind::Assembly)
    out += fmt::format(" for the {}", to_string(plan.scenario.kind));
  if (verdict.details_checked) out += ", recorded poses and struts match";
  out += "\ncosts recomputed:";
  const char* separator = " ";
  for (CostTerm t : kAllCostTerms) {
    out += fmt::format("{}{} {} {}", separator, to_string(t), rounded(verdict.totals[index_of(t)]),
                       unit_of(t));
    separator = ", ";
  }
  out += fmt::format("; objective ({}) {}\n", plan.weights.expression, rounded(verdict.objective));
  return out;
}

ExitCode run_check(const CheckOptions& options) {
  const io::PlanDocument plan = io::read_plan_file(options.plan_file);
  const io::PlanVerdict verdict = io::check_plan(plan);
  if (options.json) {
    std::cout << verdict_json(options.plan_file, plan, verdict).dump(2) << '\n';
    return verdict.violation ? ExitCode::kInvalidPlan : ExitCode::kSuccess;
  }
  if (const auto& v = verdict.violation) {
    throw CommandFailure(ExitCode::kInvalidPlan, options.plan_file + ": " +
                                                     v->where(static_cast<int>(plan.tasks.size())) +
                                                     ": " + v->problem);
  }
  std::cout << summary_text(plan, verdict);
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
