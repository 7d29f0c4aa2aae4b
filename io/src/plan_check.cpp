#include "trussplan/io/plan_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "trussplan/search/planner.hpp"
#include "trussplan/search/reference_rules.hpp"

namespace trussplan::io {
namespace {

/// Recorded numbers come from engines that sum in other orders than the replay, so they agree to
/// rounding (about 1e-15 relative over a few dozen tasks), not bit for bit. 1e-9 relative, and 1e-9
/// absolute for values that are zero up to rounding (a carriage at 4e-17 m), sits far above that
/// and far below any edit a person or a bug makes.
constexpr double kRelativeTolerance = kPlanCheckRelativeTolerance;
constexpr double kAbsoluteTolerance = kPlanCheckAbsoluteTolerance;

bool agrees(double recorded, double recomputed) {
  if (std::isinf(recorded) || std::isinf(recomputed)) return recorded == recomputed;
  const double scale = std::max(std::abs(recorded), std::abs(recomputed));
  return std::abs(recorded - recomputed) <=
         std::max(kAbsoluteTolerance, kRelativeTolerance * scale);
}

/// Exactly as recorded or recomputed (the shortest text that reads back), so that a difference
/// in the tenth digit shows; a null of the file is +infinity.
std::string exact(double x) {
  return std::isinf(x) ? (x > 0 ? "+infinity" : "-infinity") : fmt::format("{}", x);
}

std::string with_unit(double x, CostTerm term) {
  return exact(x) + " " + unit_of(term);
}

std::string strut_text(const RecordedStrut& s) {
  return fmt::format("{} (strut {}, {}-{})", s.motion, s.id, to_string(s.from), to_string(s.to));
}

std::string motions_text(const std::vector<RecordedStrut>& struts) {
  std::string out;
  for (const RecordedStrut& s : struts) {
    out += (out.empty() ? "" : " ") + s.motion;
  }
  return out.empty() ? "none" : out;
}

class PlanChecker {
 public:
  explicit PlanChecker(const PlanDocument& plan)
      : plan_(plan), s_(*plan.structure), costs_(s_, plan.facility) {}

  PlanVerdict check() {
    PlanVerdict verdict;
    const std::vector<PlannedTask>& tasks = plan_.tasks;
    // The rules first, over the whole plan: costs can only be recomputed for the tasks before the
    // first that breaks one (task_cost_breakdown installs every task it is given).
    const PlanScenario& scenario = plan_.scenario;
    std::optional<PlanViolation> rule_broken = find_violation(s_, tasks, scenario);
    // A partial assembly (saved part-way) need not reach the complete truss; every task it has
    // is checked all the same.
    if (rule_broken && plan_.status == "partial" && scenario.kind == PlanKind::Assembly &&
        rule_broken->step == static_cast<int>(tasks.size()) + 1) {
      rule_broken.reset();
    }
    if (rule_broken && rule_broken->step == 0) {
      return with(std::move(verdict), {0, "", "start", rule_broken->problem});
    }
    const std::size_t valid_tasks =
        rule_broken ? static_cast<std::size_t>(rule_broken->step - 1) : tasks.size();
    const std::vector<PlannedTask> valid_prefix(tasks.begin(), tasks.begin() + valid_tasks);
    const std::vector<CostVector> recomputed =
        task_cost_breakdown(s_, costs_, valid_prefix, scenario);

    AssemblyReplay replay(s_);
    for (PieceId p : scenario.start)
      replay.install(p);
    for (std::size_t k = 0; k < valid_tasks; ++k) {
      std::vector<StrutId> added;
      if (tasks[k].action == TaskAction::Install) {
        added = replay.struts_added_by(tasks[k].piece);
        replay.install(tasks[k].piece);
      } else {
        replay.remove(tasks[k].piece);
        added = replay.struts_added_by(tasks[k].piece);
      }
      if (auto v = check_details(k, added, verdict)) return with(std::move(verdict), std::move(*v));
      if (auto v = check_costs(k, recomputed[k])) return with(std::move(verdict), std::move(*v));
      if (std::isinf(recomputed[k][index_of(CostTerm::Stability)])) {
        verdict.mechanism_steps.push_back(static_cast<int>(k) + 1);
      }
      for (std::size_t t = 0; t < recomputed[k].size(); ++t) {
        verdict.totals[t] += recomputed[k][t];
      }
    }
    if (rule_broken) {
      const std::size_t k = valid_tasks;
      PlanCheckViolation v{rule_broken->step, "", "", rule_broken->problem};
      if (k < tasks.size()) {
        v.piece = piece_label(s_.piece(tasks[k].piece));
        v.item = fmt::format("tasks[{}]", k);
      }
      return with(std::move(verdict), std::move(v));
    }
    if (plan_.status == "infeasible" || plan_.status == "dead end") {
      return with(std::move(verdict), {0, "", "status",
                                       fmt::format("\"{}\", but the plan is a complete {}",
                                                   plan_.status, to_string(scenario.kind))});
    }
    if (auto v = check_replacement(verdict)) return with(std::move(verdict), std::move(*v));
    for (CostTerm term : kAllCostTerms) {
      const double recorded = plan_.totals[index_of(term)];
      const double sum = verdict.totals[index_of(term)];
      if (!agrees(recorded, sum)) {
        return with(std::move(verdict),
                    {0, "", std::string("totals.") + to_string(term),
                     fmt::format("recorded {} but the tasks' costs sum to {}",
                                 with_unit(recorded, term), with_unit(sum, term))});
      }
    }
    verdict.objective = plan_.weights.combine(verdict.totals);
    if (!agrees(plan_.objective, verdict.objective)) {
      return with(std::move(verdict),
                  {0, "", "objective",
                   fmt::format("recorded {} but the cost \"{}\" of the totals is {}",
                               exact(plan_.objective), plan_.weights.expression,
                               exact(verdict.objective))});
    }
    return verdict;
  }

 private:
  static PlanVerdict with(PlanVerdict verdict, PlanCheckViolation violation) {
    verdict.violation = std::move(violation);
    return verdict;
  }

  /// A repair's replacement: where the file puts it and what it costs; added to the totals.
  std::optional<PlanCheckViolation> check_replacement(PlanVerdict& verdict) const {
    if (plan_.scenario.kind != PlanKind::Repair) return std::nullopt;
    const int removals = PlanScenario::removals_before_install(plan_.tasks);
    if (plan_.replacement_after_step && *plan_.replacement_after_step != removals) {
      return PlanCheckViolation{
          0, "", "replacement.after_step",
          fmt::format("recorded after step {} but the removals end at step {}",
                      *plan_.replacement_after_step, removals)};
    }
    const CostVector expected = replacement_costs(costs_, plan_.scenario);
    for (CostTerm term : kAllCostTerms) {
      const double recorded = plan_.replacement_costs[index_of(term)];
      if (!agrees(recorded, expected[index_of(term)])) {
        return PlanCheckViolation{
            0, "", std::string("replacement.costs.") + to_string(term),
            fmt::format("recorded {} but replacing a strut costs {}", with_unit(recorded, term),
                        with_unit(expected[index_of(term)], term))};
      }
      verdict.totals[index_of(term)] += expected[index_of(term)];
    }
    return std::nullopt;
  }

  PlanCheckViolation at_task(std::size_t k, std::string item, std::string problem) const {
    return {static_cast<int>(k) + 1, piece_label(s_.piece(plan_.tasks[k].piece)),
            fmt::format("tasks[{}].{}", k, item), std::move(problem)};
  }

  /// The pose and the struts a task records, where it records them.
  std::optional<PlanCheckViolation> check_details(std::size_t k, const std::vector<StrutId>& added,
                                                  PlanVerdict& verdict) const {
    const PlannedTask& task = plan_.tasks[k];
    const RecordedTaskDetails& recorded = plan_.task_details[k];
    const Piece& p = s_.piece(task.piece);
    if (recorded.step && *recorded.step != static_cast<std::int64_t>(k) + 1) {
      return at_task(
          k, "step",
          fmt::format("recorded as step {} but listed as task {}", *recorded.step, k + 1));
    }
    const LabPose lab = costs_.lab_pose({p.cell, task.direction});
    // The first task pays nothing, so its costs cannot show an unreachable pose: test every pose.
    if (!costs_.reachable({p.cell, task.direction})) {
      return at_task(
          k, "direction",
          fmt::format("approaching {} from hour {} needs the turntable at {}°, beyond "
                      "the facility's travel limit of ±{}°",
                      to_string(p.cell), to_string(task.direction), exact(lab.theta_degrees),
                      exact(*plan_.facility.turntable_travel_limit_degrees)));
    }
    const std::pair<const std::optional<double>&, double> axes[] = {
        {recorded.turntable_deg, lab.theta_degrees},
        {recorded.carriage_m, lab.x},
        {recorded.base_m, lab.y}};
    const char* axis_fields[] = {"turntable_deg", "carriage_m", "base_m"};
    for (std::size_t a = 0; a < std::size(axes); ++a) {
      const auto& [value, expected] = axes[a];
      if (!value) continue;
      verdict.details_checked = true;
      if (!agrees(*value, expected)) {
        return at_task(k, axis_fields[a],
                       fmt::format("recorded {} {} but approaching {} from hour {} puts it at {}",
                                   axis_fields[a], exact(*value), to_string(p.cell),
                                   to_string(task.direction), exact(expected + 0.0)));
      }
    }
    if (!recorded.struts) return std::nullopt;
    verdict.details_checked = true;
    std::vector<RecordedStrut> expected;
    for (const StrutMotion& m : strut_motions(s_, task, added)) {
      const Strut& st = s_.strut(m.strut);
      expected.push_back({m.strut, s_.node(st.a).cell, s_.node(st.b).cell, m.motion});
    }
    const std::vector<RecordedStrut>& given = *recorded.struts;
    if (given.size() != expected.size()) {
      return at_task(
          k, "struts",
          fmt::format("records {} struts ({}) but the task installs {} ({})", given.size(),
                      motions_text(given), expected.size(), motions_text(expected)));
    }
    for (std::size_t j = 0; j < given.size(); ++j) {
      if (given[j] != expected[j]) {
        return at_task(k, fmt::format("struts[{}]", j),
                       fmt::format("recorded {} but the task installs {} there",
                                   strut_text(given[j]), strut_text(expected[j])));
      }
    }
    return std::nullopt;
  }

  std::optional<PlanCheckViolation> check_costs(std::size_t k, const CostVector& recomputed) const {
    for (CostTerm term : kAllCostTerms) {
      const double recorded = plan_.task_costs[k][index_of(term)];
      if (!agrees(recorded, recomputed[index_of(term)])) {
        return at_task(
            k, std::string("costs.") + to_string(term),
            fmt::format("recorded {} {} but the replay gives {}", to_string(term),
                        with_unit(recorded, term), with_unit(recomputed[index_of(term)], term)));
      }
    }
    return std::nullopt;
  }

  const PlanDocument& plan_;
  const Structure& s_;
  CostEvaluator costs_;
};

}  // namespace

std::string PlanCheckViolation::where(int task_count) const {
  if (step == 0) return item;
  if (step > task_count) {
    return task_count == 0 ? "the plan has no task"
                           : fmt::format("after the last task (step {})", task_count);
  }
  return fmt::format("step {} ({})", step, piece);
}

PlanVerdict check_plan(const PlanDocument& plan) {
  return PlanChecker(plan).check();
}

}  // namespace trussplan::io
