// Writing plan files and plan tables (reading them back is plan_reader.cpp).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "trussplan/io/facility_file.hpp"
#include "trussplan/io/plan_file.hpp"
#include "trussplan/io/truss_file.hpp"
#include "trussplan/search/reference_rules.hpp"

namespace trussplan::io {
namespace {

using nlohmann::ordered_json;

/// The configuration whose precompiled motions install a piece: one per geometric kind of task.
std::string configuration(const Piece& p, TaskRole role) {
  switch (role) {
    case TaskRole::Tetrahedron:
      return p.kind == PieceKind::TetrahedronUp ? "TU" : "TD";
    case TaskRole::PeripheralPentahedron:
      return "P" + to_string(p.apex) + "p";
    case TaskRole::FirstHalf:
      return "P" + to_string(p.apex) + "a";
    case TaskRole::SecondHalf:
      return "P" + to_string(p.apex) + "b";
  }
  return "?";
}

/// A strut's ends relative to its piece's cell, in a fixed order: the strut's place in the
/// configuration, the same at every cell.
std::pair<Cell, Cell> local_ends(const Structure& s, const Piece& p, StrutId id) {
  Cell a = s.node(s.strut(id).a).cell - p.cell;
  Cell b = s.node(s.strut(id).b).cell - p.cell;
  if (b < a) std::swap(a, b);
  return {a, b};
}

ordered_json costs_json(const CostVector& v) {
  ordered_json j = ordered_json::object();
  for (CostTerm t : kAllCostTerms) {
    const double x = v[index_of(t)];
    j[to_string(t)] = std::isfinite(x) ? ordered_json(x) : ordered_json(nullptr);
  }
  return j;
}

ordered_json number_or_null(double x) {
  return std::isfinite(x) ? ordered_json(x) : ordered_json(nullptr);
}

/// A lab coordinate without the rounding noise of the rotation (3.8e-17 for 0) or a "-0".
double clean(double x) {
  return std::abs(x) < 1e-12 ? 0.0 : x;
}

/// Per task: struts added (before installing it) and the cost breakdown.
struct Replayed {
  std::vector<std::vector<StrutId>> added;
  std::vector<CostVector> costs;
  CostVector replacement{};
  CostVector totals{};
};

Replayed replay(const Structure& s, const CostEvaluator& costs, const PlanResult& r) {
  Replayed out;
  AssemblyReplay replay(s);
  for (PieceId p : r.scenario.start)
    replay.install(p);
  // Engines only emit feasible tasks; a plan from elsewhere is replayed up to its first
  // infeasible task, and what follows gets no struts and no costs.
  std::vector<PlannedTask> feasible;
  for (const PlannedTask& t : r.tasks) {
    if (feasible.size() != out.added.size()) continue;
    if (t.action == TaskAction::Install) {
      if (!replay.check(t.piece).feasible()) continue;
      out.added.push_back(replay.struts_added_by(t.piece));
      replay.install(t.piece);
    } else {
      if (!replay.installed(t.piece)) continue;
      replay.remove(t.piece);
      if (!replay.check(t.piece).feasible()) {
        replay.install(t.piece);
        continue;
      }
      out.added.push_back(replay.struts_added_by(t.piece));
    }
    feasible.push_back(t);
  }
  out.added.resize(r.tasks.size());
  out.costs = task_cost_breakdown(s, costs, feasible, r.scenario);
  out.costs.resize(r.tasks.size(), CostVector{});
  out.replacement = replacement_costs(costs, r.scenario);
  out.totals = out.replacement;
  for (const CostVector& v : out.costs) {
    for (std::size_t k = 0; k < v.size(); ++k)
      out.totals[k] += v[k];
  }
  return out;
}

}  // namespace

std::string_view plan_kind_word(PieceKind kind) {
  switch (kind) {
    case PieceKind::TetrahedronUp:
      return "tetrahedron-up";
    case PieceKind::TetrahedronDown:
      return "tetrahedron-down";
    case PieceKind::PeripheralPentahedron:
      return "peripheral pentahedron";
    case PieceKind::HalfOctahedron:
      return "half octahedron";
  }
  return "?";
}

std::vector<StrutMotion> strut_motions(const Structure& s, const PlannedTask& task,
                                       const std::vector<StrutId>& added) {
  const Piece& p = s.piece(task.piece);
  std::vector<StrutId> order = p.struts;
  std::sort(order.begin(), order.end(),
            [&](StrutId x, StrutId y) { return local_ends(s, p, x) < local_ends(s, p, y); });
  std::vector<StrutMotion> out;
  const std::string config = configuration(p, task.role);
  const bool removal = task.action == TaskAction::Remove;
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (std::find(added.begin(), added.end(), order[k]) == added.end()) continue;
    out.push_back({order[k], config + "/" + std::to_string(k + 1) + (removal ? "r" : "")});
  }
  if (removal) std::reverse(out.begin(), out.end());
  return out;
}

ordered_json plan_json(const Structure& s, const CostEvaluator& costs, const CostWeights& weights,
                       const PlanResult& r, const PlanResult* greedy) {
  const Replayed rep = replay(s, costs, r);
  ordered_json j;
  j["format"] = kPlanFormatName;
  j["version"] = kPlanFormatVersion;
  j["truss"] = ordered_json::parse(write_truss_json(s));
  j["facility"] = ordered_json::parse(facility_file_text(costs.facility()));
  j["cost"] = weights.expression;
  j["method"] = r.method;
  j["status"] = to_string(r.status);
  j["objective"] = number_or_null(r.objective);
  j["lower_bound"] = number_or_null(r.lower_bound);
  j["upper_bound"] = number_or_null(r.upper_bound);
  if (r.dead_end_after >= 0) j["dead_end_after"] = r.dead_end_after;
  const PlanScenario& scenario = r.scenario;
  j["kind"] = to_string(scenario.kind);
  if (scenario.kind != PlanKind::Assembly && scenario.fixture != kNone)
    j["fixture"] = piece_label(s.piece(scenario.fixture));
  if (scenario.kind == PlanKind::Resume) {
    auto& start = j["start"] = ordered_json::array();
    for (PieceId p : scenario.start)
      start.push_back(piece_label(s.piece(p)));
  }
  if (scenario.previous) {
    j["previous"] = {{"piece", piece_label(s.piece(scenario.previous->piece))},
                     {"direction", scenario.previous->direction.clock()}};
  }
  if (scenario.kind == PlanKind::Repair && scenario.replaced_strut != kNone) {
    const Strut& st = s.strut(scenario.replaced_strut);
    j["replacement"] = {{"strut", scenario.replaced_strut},
                        {"from", {s.node(st.a).cell.i, s.node(st.a).cell.j}},
                        {"to", {s.node(st.b).cell.i, s.node(st.b).cell.j}},
                        {"after_step", PlanScenario::removals_before_install(r.tasks)},
                        {"costs", costs_json(rep.replacement)}};
  }
  auto& tasks = j["tasks"] = ordered_json::array();
  for (std::size_t k = 0; k < r.tasks.size(); ++k) {
    const PlannedTask& t = r.tasks[k];
    const Piece& p = s.piece(t.piece);
    const LabPose lab = costs.lab_pose({p.cell, t.direction});
    ordered_json task;
    task["step"] = k + 1;
    task["action"] = to_string(t.action);
    task["piece"] = piece_label(p);
    task["kind"] = plan_kind_word(p.kind);
    task["role"] = to_string(t.role);
    task["cell"] = {p.cell.i, p.cell.j};
    if (p.is_pentahedral()) task["apex"] = p.apex.clock();
    task["direction"] = t.direction.clock();
    task["turntable_deg"] = clean(lab.theta_degrees);
    task["carriage_m"] = clean(lab.x);
    task["base_m"] = clean(lab.y);
    auto& struts = task["struts"] = ordered_json::array();
    for (const StrutMotion& m : strut_motions(s, t, rep.added[k])) {
      const Strut& st = s.strut(m.strut);
      struts.push_back({{"id", m.strut},
                        {"from", {s.node(st.a).cell.i, s.node(st.a).cell.j}},
                        {"to", {s.node(st.b).cell.i, s.node(st.b).cell.j}},
                        {"motion", m.motion}});
    }
    task["costs"] = costs_json(rep.costs[k]);
    tasks.push_back(std::move(task));
  }
  j["totals"] = costs_json(rep.totals);
  if (greedy != nullptr) {
    ordered_json g;
    g["status"] = to_string(greedy->status);
    g["objective"] = number_or_null(greedy->objective);
    if (greedy->dead_end_after >= 0) g["dead_end_after"] = greedy->dead_end_after;
    if (greedy->status == PlanStatus::Feasible && std::isfinite(r.objective)) {
      g["saving"] = greedy->objective - r.objective;
    }
    j["greedy"] = g;
  }
  // Only the counts, which the input and options determine: the same run gives the same bytes
  // whatever the machine, its load or the thread count. Wall time and memory go to the table.
  ordered_json stats;
  stats["states_expanded"] = r.stats.states_expanded;
  stats["states_generated"] = r.stats.states_generated;
  stats["alive_states"] = r.stats.alive_states;
  stats["stability_analyses"] = r.stats.stability_analyses;
  j["statistics"] = stats;
  return j;
}

std::string plan_table(const Structure& s, const CostEvaluator& costs, const CostWeights& weights,
                       const PlanResult& r, const PlanResult* greedy) {
  const Replayed rep = replay(s, costs, r);
  const PlanScenario& scenario = r.scenario;
  std::string status = to_string(r.status);
  if (r.status == PlanStatus::Incomplete) status += fmt::format(": {}", to_string(r.run_status));
  std::string out =
      fmt::format("{}: {} {} plan, cost {}, {} ({} tasks)\n",
                  s.name().empty() ? "(unnamed structure)" : s.name(), r.method,
                  to_string(scenario.kind), weights.expression, status, r.tasks.size());
  if (scenario.kind != PlanKind::Assembly && scenario.fixture != kNone)
    out += fmt::format("fixture: {}\n", piece_label(s.piece(scenario.fixture)));
  const int removals = PlanScenario::removals_before_install(r.tasks);
  out +=
      fmt::format("{:>4}  {:<7} {:<10} {:<22} {:>4} {:>8} {:>9} {:>8}  {:<28} {:>9} {:>8} {:>8}\n",
                  "step", "action", "piece", "role", "dir", "table", "carriage", "base",
                  "struts (motion)", "rotation", "transl.", "time");
  for (std::size_t k = 0; k < r.tasks.size(); ++k) {
    const PlannedTask& t = r.tasks[k];
    if (scenario.kind == PlanKind::Repair && static_cast<int>(k) == removals &&
        scenario.replaced_strut != kNone) {
      const Strut& st = s.strut(scenario.replaced_strut);
      out += fmt::format("      replace strut {} ({} - {}): {:.1f} s\n", scenario.replaced_strut,
                         to_string(s.node(st.a).cell), to_string(s.node(st.b).cell),
                         rep.replacement[index_of(CostTerm::Time)]);
    }
    const Piece& p = s.piece(t.piece);
    const LabPose lab = costs.lab_pose({p.cell, t.direction});
    std::string motions;
    for (const StrutMotion& m : strut_motions(s, t, rep.added[k])) {
      motions += (motions.empty() ? "" : " ") + m.motion;
    }
    const CostVector& c = rep.costs[k];
    out += fmt::format(
        "{:>4}  {:<7} {:<10} {:<22} {:>4} {:>7.1f}° {:>8.3f}m {:>7.3f}m  {:<28} {:>8.1f}° "
        "{:>7.3f}m {:>7.1f}s\n",
        k + 1, to_string(t.action), piece_label(p), to_string(t.role), t.direction.clock(),
        clean(lab.theta_degrees), clean(lab.x), clean(lab.y), motions,
        c[index_of(CostTerm::Rotation)], c[index_of(CostTerm::Translation)],
        c[index_of(CostTerm::Time)]);
  }
  out += "totals:";
  for (CostTerm t : kAllCostTerms) {
    out += fmt::format(" {} {:.6g} {};", to_string(t), rep.totals[index_of(t)], unit_of(t));
  }
  out.back() = '\n';
  if (std::isfinite(r.objective)) {
    out += fmt::format("objective ({}): {:.6f}", weights.expression, r.objective);
  } else {
    out += fmt::format("objective ({}): none: {}", weights.expression,
                       r.status != PlanStatus::Infeasible      ? "no plan"
                       : r.scenario.kind == PlanKind::Assembly ? "no complete assembly exists"
                                                               : "no plan exists");
  }
  if (r.status == PlanStatus::Incomplete) {
    out += fmt::format(" (incomplete, {}: the optimum is between {:.6f} and {})",
                       to_string(r.run_status), r.lower_bound,
                       std::isfinite(r.upper_bound) ? fmt::format("{:.6f}", r.upper_bound)
                                                    : std::string("+infinity"));
  }
  out += "\n";
  if (greedy != nullptr) {
    if (greedy->status == PlanStatus::Feasible) {
      const double saving = greedy->objective - r.objective;
      out +=
          fmt::format("greedy (cheapest next task): {:.6f}; the optimum saves {:.6f} ({:.1f} %)\n",
                      greedy->objective, saving,
                      greedy->objective > 0 ? 100.0 * saving / greedy->objective : 0.0);
    } else {
      out += fmt::format(
          "greedy (cheapest next task) walks into a dead end after {} tasks from every "
          "first piece: the truss can no longer be completed\n",
          greedy->dead_end_after);
    }
  }
  out += fmt::format("search: {} states expanded, {} generated", r.stats.states_expanded,
                     r.stats.states_generated);
  // A* works on the completable states directly and builds no alive graph.
  if (r.stats.alive_states > 0) out += fmt::format(", {} alive states", r.stats.alive_states);
  out +=
      fmt::format(", {} stability analyses, {:.3f} s, {:.1f} MiB\n", r.stats.stability_analyses,
                  r.stats.seconds, static_cast<double>(r.stats.memory_bytes) / (1024.0 * 1024.0));
  return out;
}

}  // namespace trussplan::io
