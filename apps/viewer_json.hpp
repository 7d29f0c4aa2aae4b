// The JSON that `trussplan serve` answers with (docs/viewer.md): the truss for the 3D view and the
// 2D grid, tasks with the struts they install in install order, and the task sequences a browser
// sends back. Independent of the HTTP server, so the tests can call it directly.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "trussplan/core/structure.hpp"
#include "trussplan/costs/cost_expression.hpp"
#include "trussplan/costs/cost_model.hpp"
#include "trussplan/search/planner.hpp"
#include "trussplan/search/reference_rules.hpp"

namespace trussplan::apps {

/// A request the API refuses: its HTTP status (400, 404, 405, 413, 422) and a one-line message.
class ApiError : public std::runtime_error {
 public:
  ApiError(int status, const std::string& message) : std::runtime_error(message), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

/// Nodes (cell, layer, xyz in metres), struts, units and pieces with their nodes and struts.
nlohmann::ordered_json structure_json(const Structure& s);

/// Each task of `tasks` (installations and removals from the empty state) with its piece, label,
/// cell, kind, role, direction, step and the struts it installs, in install order (node ids for
/// the 3D view). Throws ApiError 422 at the first task that is not feasible.
std::vector<nlohmann::ordered_json> tasks_json(const Structure& s,
                                               const std::vector<PlannedTask>& tasks);

/// The installation `t` as tasks_json writes it when it follows the state of `replay` as step
/// `step` (1-based); `replay` is not changed.
nlohmann::ordered_json next_task_json(const Structure& s, const AssemblyReplay& replay,
                                      const PlannedTask& t, std::size_t step);

/// Adds "cost" (weighted) and "costs" (per term) of every task to `tasks_out` (from tasks_json),
/// and returns the weighted total.
double add_task_costs(const Structure& s, const CostEvaluator& costs, const CostWeights& weights,
                      const std::vector<PlannedTask>& tasks,
                      std::vector<nlohmann::ordered_json>& tasks_out);

/// The body {"tasks":[{"piece":ID,"direction":H},...]} as installations from the empty state,
/// each with the role its piece has there. Throws ApiError: 400 when the body is no JSON or has
/// the wrong shape, 422 when a task names no piece or is infeasible after the ones before it.
std::vector<PlannedTask> parse_task_sequence(const Structure& s, const std::string& body);

}  // namespace trussplan::apps
