// The plan checker behind `trussplan check` (docs/plan-format.md, "What trussplan check does"):
// replays a plan document against the truss it embeds and tells whether the plan is valid. Every
// precondition is checked by the independent AssemblyReplay (not by the engines' rule tables),
// and every recorded number is recomputed from the plan alone: each task's pose, struts and arm
// motions and its five cost terms, the totals and the objective. The first violation, in plan
// order, is the verdict.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "trussplan/io/plan_file.hpp"

namespace trussplan::io {

/// Recorded and recomputed numbers agree within this, relatively or absolutely (see
/// plan_check.cpp).
inline constexpr double kPlanCheckRelativeTolerance = 1e-9;
inline constexpr double kPlanCheckAbsoluteTolerance = 1e-9;

/// The first thing wrong with a plan. `step` is 1-based; 0 when the problem is not one task's
/// (the totals, the objective, the status).
struct PlanCheckViolation {
  int step = 0;
  std::string piece;
  std::string item;  // the field of the file it concerns, when there is one ("tasks[3].costs")
  std::string problem;

  /// "step 3 (Tv(-1,1))", "after the last task (step 36)", "totals.energy", ...
  std::string where(int task_count) const;
};

struct PlanVerdict {
  std::optional<PlanCheckViolation> violation;
  bool details_checked = false;  // some task recorded a pose or struts, and they matched
  CostVector totals{};           // recomputed (meaningful when there is no violation)
  double objective = 0.0;        // recomputed
  /// The steps (1-based) whose state is a mechanism: valid, but their stability is +infinity.
  std::vector<int> mechanism_steps;
};

/// Checks `plan` (as read by read_plan_string or read_plan_file). Never throws on a plan the
/// reader accepted: whatever is wrong with it is the verdict.
PlanVerdict check_plan(const PlanDocument& plan);

}  // namespace trussplan::io
