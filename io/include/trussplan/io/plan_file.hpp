// Plan files (docs/plan-format.md): a self-contained record of an assembly plan, with the truss
// and the facility it was planned for, every task's pose, struts and arm motions, and every cost
// term per task and in total, whatever was optimised. `trussplan check` replays them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "trussplan/core/structure.hpp"
#include "trussplan/costs/cost_model.hpp"
#include "trussplan/search/planner.hpp"

namespace trussplan::io {

inline constexpr std::string_view kPlanFormatName = "trussplan-plan";
inline constexpr int kPlanFormatVersion = 1;

/// The word a plan file uses for a piece's kind ("tetrahedron-up", "half octahedron", ...).
std::string_view plan_kind_word(PieceKind kind);

/// A task's role in a table's narrow column: as to_string(role), but "pentahedron" for a
/// peripheral pentahedron.
std::string_view table_role_word(TaskRole role);

/// A strut as a task records it: its id, the cells of its two nodes and its arm motion.
struct RecordedStrut {
  StrutId id = kNone;
  Cell from;
  Cell to;
  std::string motion;

  friend bool operator==(const RecordedStrut&, const RecordedStrut&) = default;
};

/// What a task records besides its piece, role, direction and costs: values derived from the plan
/// that the file may leave out and that the checker recomputes when they are there.
struct RecordedTaskDetails {
  std::optional<std::int64_t> step;  // the task's number as recorded (the checker wants k + 1)
  std::optional<double> turntable_deg;
  std::optional<double> carriage_m;
  std::optional<double> base_m;
  std::optional<std::vector<RecordedStrut>> struts;
};

/// What a plan file holds, as read back. A null cost or objective (a mechanism's stability) reads
/// as +infinity.
struct PlanDocument {
  std::shared_ptr<const Structure> structure;
  Facility facility;
  CostWeights weights;
  std::string method;
  std::string status;
  std::vector<PlannedTask> tasks;
  std::vector<CostVector> task_costs;             // as recorded
  std::vector<RecordedTaskDetails> task_details;  // as recorded, one per task
  /// What the plan is for, where it starts, its fixture and replaced strut (an assembly's when
  /// the file says nothing).
  PlanScenario scenario;
  /// A repair's strut replacement as recorded: after which step, and its costs.
  std::optional<int> replacement_after_step;
  CostVector replacement_costs{};
  CostVector totals{};     // as recorded
  double objective = 0.0;  // as recorded
};

/// The struts `task` installs, in the order of the piece's motion library, with each strut's
/// arm-motion identifier ("P8a/3": configuration P8 first half, motion 3). The motion of a strut
/// depends only on the piece's configuration and the strut's place in it, never on the cell
/// (docs/model.md section 6), so the identifier is the same wherever the piece is installed. A
/// removal takes the struts off in the reverse order, each by its motion played backwards
/// ("P8a/3r").
struct StrutMotion {
  StrutId strut;
  std::string motion;
};
std::vector<StrutMotion> strut_motions(const Structure& structure, const PlannedTask& task,
                                       const std::vector<StrutId>& added);

/// A finite number as itself, anything else as null: JSON has no infinity (no plan's upper
/// bound, a mechanism's stability).
nlohmann::ordered_json number_or_null(double x);

/// What a plan's file and table show of each task beyond the plan itself: the struts it adds
/// (before it is installed) and its cost under every term, one stability analysis a step.
/// replay_plan computes it; a caller that writes both hands it to each rather than have each
/// replay the plan (a second on the 10-ring).
struct PlanReplay {
  std::vector<std::vector<StrutId>> added;
  std::vector<CostVector> costs;
  CostVector replacement{};
  CostVector totals{};
  /// A repair's strut replacement comes before this task (the first installation); -1 for none.
  int replaced_before = -1;
};
PlanReplay replay_plan(const Structure& structure, const CostEvaluator& costs,
                       const PlanResult& result);

/// Everything a plan file says: the truss, the facility, the objective, the engine's result,
/// each task in full and the totals of every term. `greedy` (optional) is summarised beside an
/// optimal plan with the saving against it.
nlohmann::ordered_json plan_json(const Structure& structure, const CostEvaluator& costs,
                                 const CostWeights& weights, const PlanResult& result,
                                 const PlanResult* greedy = nullptr);
nlohmann::ordered_json plan_json(const Structure& structure, const CostEvaluator& costs,
                                 const CostWeights& weights, const PlanResult& result,
                                 const PlanResult* greedy, const PlanReplay& replay);

/// A readable table of the same plan.
std::string plan_table(const Structure& structure, const CostEvaluator& costs,
                       const CostWeights& weights, const PlanResult& result,
                       const PlanResult* greedy = nullptr);
std::string plan_table(const Structure& structure, const CostEvaluator& costs,
                       const CostWeights& weights, const PlanResult& result,
                       const PlanResult* greedy, const PlanReplay& replay);

/// Reads a plan file; throws InputError naming the file, the item ("tasks[3].direction",
/// "truss.nodes[2].layer") and the problem. It does not judge the plan (that is the checker's
/// job), only that the file is well formed and agrees with itself: every task names a piece of the
/// embedded truss, and the cell, kind and apex it records are that piece's.
PlanDocument read_plan_file(const std::filesystem::path& file);
PlanDocument read_plan_string(std::string_view text, const std::string& source);

}  // namespace trussplan::io
