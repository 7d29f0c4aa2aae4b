#include "plan_verdict.hpp"

#include <cmath>

#include "restructuring.hpp"

namespace trussplan::apps {
namespace {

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

}  // namespace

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

}  // namespace trussplan::apps
