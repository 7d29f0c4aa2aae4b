// Plan files (docs/plan-format.md): a self-contained record of an assembly plan, with the truss
// and the facility it was planned for, every task's pose, struts and arm motions, and every cost
// term per task and in total, whatever was optimised. `trussplan check` replays them.
#pragma once

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "trussplan/core/structure.hpp"
#include "trussplan/costs/cost_model.hpp"
#include "trussplan/search/planner.hpp"

namespace trussplan::io {

/// What a plan file holds, as read back.
struct PlanDocument {
  std::shared_ptr<const Structure> structure;
  Facility facility;
  CostWeights weights;
  std::string method;
  std::string status;
  std::vector<PlannedTask> tasks;
  std::vector<CostVector> task_costs;  // as recorded
  CostVector totals{};                 // as recorded
  double objective = 0.0;              // as recorded
};

/// The struts `task` installs, in the order of the piece's motion library, with each strut's
/// arm-motion identifier ("P8a/3": configuration P8 first half, motion 3). The motion of a strut
/// depends only on the piece's configuration and the strut's place in it, never on the cell
/// (the paper's section 4.4), so the identifier is the same wherever the piece is installed.
struct StrutMotion {
  StrutId strut;
  std::string motion;
};
std::vector<StrutMotion> strut_motions(const Structure& structure, const PlannedTask& task,
                                       const std::vector<StrutId>& added);

/// Everything a plan file says: the truss, the facility, the objective, the engine's result,
/// each task in full and the totals of every term. `greedy` (optional) is summarised beside an
/// optimal plan with the saving against it.
nlohmann::ordered_json plan_json(const Structure& structure, const CostEvaluator& costs,
                                 const CostWeights& weights, const PlanResult& result,
                                 const PlanResult* greedy = nullptr);

/// A readable table of the same plan.
std::string plan_table(const Structure& structure, const CostEvaluator& costs,
                       const CostWeights& weights, const PlanResult& result,
                       const PlanResult* greedy = nullptr);

/// Reads a plan file; throws InputError naming the file, the item and the problem. It does not
/// judge the plan (that is the checker's job), only that the file is well formed.
PlanDocument read_plan_file(const std::filesystem::path& file);
PlanDocument read_plan_string(std::string_view text, const std::string& source);

}  // namespace trussplan::io
