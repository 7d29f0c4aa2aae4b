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

#include "restructure_session.hpp"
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

/// Where a valid plan leaves the truss.
enum class PlanEnd { Complete, Partial, DeadEnd };

const char* to_string(PlanEnd end) {
  switch (end) {
    case PlanEnd::Complete:
      return "complete";
    case PlanEnd::Partial:
      return "partial";
    case PlanEnd::DeadEnd:
      return "dead-end";
  }
  return "?";
}

/// Complete when the plan does what its kind promises (the whole truss built, or a disassembly
/// down to its fixture); else partial, or, for a plan that builds, a dead end when by the rules
/// the truss can no longer be completed from where it stops.
PlanEnd plan_end(const io::PlanDocument& plan) {
  const Structure& s = *plan.structure;
  AssemblyReplay replay(s);
  for (PieceId p : plan.scenario.start)
    replay.install(p);
  for (const PlannedTask& t : plan.tasks) {
    if (t.action == TaskAction::Install) {
      replay.install(t.piece);
    } else {
      replay.remove(t.piece);
    }
  }
  if (plan.scenario.kind == PlanKind::Disassembly) {
    const bool only_fixture = installed_pieces(s, replay).size() <= 1;
    return only_fixture ? PlanEnd::Complete : PlanEnd::Partial;
  }
  if (replay.complete()) return PlanEnd::Complete;
  const std::vector<PieceId> installed = installed_pieces(s, replay);
  const CostEvaluator costs(s, plan.facility);
  return dispatch_word_count(StateLayout(s).word_count(), [&](auto words) {
    constexpr int W = decltype(words)::value;
    const RuleTables<W> rules(s);
    const RestructurePlanner<W> planner(rules, costs, plan.weights);
    return planner.completable(installed) ? PlanEnd::Partial : PlanEnd::DeadEnd;
  });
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
                                    const io::PlanVerdict& verdict, std::optional<PlanEnd> end) {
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
    j["ends"] = to_string(*end);
    j["totals"] = costs_json(verdict.totals);
    j["objective"] = std::isfinite(verdict.objective) ? nlohmann::ordered_json(verdict.objective)
                                                      : nlohmann::ordered_json();
    j["mechanism_steps"] = verdict.mechanism_steps;
  }
  return j;
}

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
