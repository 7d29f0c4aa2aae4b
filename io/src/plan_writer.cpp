// Writing plan files and plan tables (reading them back is plan_reader.cpp).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "trussplan/io/facility_file.hpp"
#include "trussplan/io/plan_file.hpp"
#include "trussplan/io/text_format.hpp"
#include "trussplan/io/truss_file.hpp"
#include "trussplan/search/budget.hpp"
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
    j[to_string(t)] = number_or_null(x);
  }
  return j;
}

/// A lab coordinate without the rounding noise of the rotation (3.8e-17 for 0) or a "-0".
double clean(double x) {
  return std::abs(x) < 1e-12 ? 0.0 : x;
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

std::string_view table_role_word(TaskRole role) {
  return role == TaskRole::PeripheralPentahedron ? "pentahedron" : to_string(role);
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

PlanReplay replay_plan(const Structure& s, const CostEvaluator& costs, const PlanResult& r) {
  PlanReplay out;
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
  if (r.scenario.kind == PlanKind::Repair && r.scenario.replaced_strut != kNone)
    out.replaced_before = PlanScenario::removals_before_install(r.tasks);
  out.totals = out.replacement;
  for (const CostVector& v : out.costs) {
    for (std::size_t k = 0; k < v.size(); ++k)
      out.totals[k] += v[k];
  }
  return out;
}

ordered_json plan_json(const Structure& s, const CostEvaluator& costs, const CostWeights& weights,
                       const PlanResult& r, const PlanResult* greedy) {
  return plan_json(s, costs, weights, r, greedy, replay_plan(s, costs, r));
}

ordered_json plan_json(const Structure& s, const CostEvaluator& costs, const CostWeights& weights,
                       const PlanResult& r, const PlanResult* greedy, const PlanReplay& rep) {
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
  if (rep.replaced_before >= 0) {
    const Strut& st = s.strut(scenario.replaced_strut);
    j["replacement"] = {{"strut", scenario.replaced_strut},
                        {"from", {s.node(st.a).cell.i, s.node(st.a).cell.j}},
                        {"to", {s.node(st.b).cell.i, s.node(st.b).cell.j}},
                        {"after_step", rep.replaced_before},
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
    if (greedy->status == PlanStatus::Feasible && std::isfinite(greedy->objective) &&
        std::isfinite(r.objective)) {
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
  // Every kernel gives the same plan; the name is there for bug reports.
  stats["kernel"] = to_string(active_rule_kernel());
  j["statistics"] = stats;
  return j;
}

namespace {

/// A task's strut motions in one short field: "P12a/1-8", "TU/1,4,5", "TD/6,4,2r" (a removal
/// plays the motions backwards); the plan file lists them one by one.
std::string motion_summary(const std::vector<StrutMotion>& motions) {
  if (motions.empty()) return "-";
  const std::string& first = motions.front().motion;
  const std::size_t slash = first.find('/');
  const bool removal = first.back() == 'r';
  std::vector<int> numbers;
  for (const StrutMotion& m : motions)
    numbers.push_back(std::stoi(m.motion.substr(slash + 1)));
  std::string out = first.substr(0, slash + 1);
  for (std::size_t k = 0; k < numbers.size();) {
    const int step = removal ? -1 : 1;
    std::size_t run = k;
    while (run + 1 < numbers.size() && numbers[run + 1] == numbers[run] + step)
      ++run;
    if (k > 0) out += ",";
    out += std::to_string(numbers[k]);
    if (run >= k + 2) {
      out += "-" + std::to_string(numbers[run]);
      k = run + 1;
    } else {
      ++k;
    }
  }
  return removal ? out + "r" : out;
}

/// Why no plan exists, in the words of what was asked.
std::string infeasible_reason(const Structure& s, const PlanResult& r) {
  if (r.scenario.kind != PlanKind::Assembly) return "no plan exists";
  if (r.scenario.first_piece != kNone) {
    return "no complete assembly starts with " + piece_label(s.piece(r.scenario.first_piece)) +
           " (other first pieces may have one)";
  }
  return "no complete assembly exists, from any first piece";
}

std::string stability_cell(double deflection) {
  if (!std::isfinite(deflection)) return "mechanism";
  if (std::abs(deflection) < kPrintedNoise) return "0 m";
  return fmt::format("{:.3e} m", deflection);
}

/// One row of the cost table: the five terms of a task (or of the strut replacement).
std::string cost_row(std::string_view label, const CostVector& c) {
  return fmt::format("{:>7}  {:>7.1f}° {:>10.3f} m {:>9.1f} s {:>9.2f} J {:>12}\n", label,
                     c[index_of(CostTerm::Rotation)], c[index_of(CostTerm::Translation)],
                     c[index_of(CostTerm::Time)], c[index_of(CostTerm::Energy)],
                     stability_cell(c[index_of(CostTerm::Stability)]));
}

std::string replacement_line(const Structure& s, const PlanScenario& scenario,
                             const CostVector& replacement) {
  const Strut& st = s.strut(scenario.replaced_strut);
  return fmt::format("      replace strut {} ({} - {}): {:.1f} s\n", scenario.replaced_strut,
                     to_string(s.node(st.a).cell), to_string(s.node(st.b).cell),
                     replacement[index_of(CostTerm::Time)]);
}

/// What to do, step by step: the piece, the approach hour, the pose and the strut motions.
std::string task_table(const Structure& s, const CostEvaluator& costs, const PlanResult& r,
                       const PlanReplay& rep) {
  std::string out =
      fmt::format("{:>4}  {:<7} {:<10} {:<11} {:>3} {:>7} {:>9} {:>8}  {}\n", "step", "action",
                  "piece", "role", "dir", "table", "carriage", "base", "struts");
  for (std::size_t k = 0; k < r.tasks.size(); ++k) {
    const PlannedTask& t = r.tasks[k];
    if (static_cast<int>(k) == rep.replaced_before)
      out += replacement_line(s, r.scenario, rep.replacement);
    const Piece& p = s.piece(t.piece);
    const LabPose lab = costs.lab_pose({p.cell, t.direction});
    out += fmt::format("{:>4}  {:<7} {:<10} {:<11} {:>3} {:>6.1f}° {:>8.3f}m {:>7.3f}m  {}\n",
                       k + 1, to_string(t.action), piece_label(p), table_role_word(t.role),
                       t.direction.clock(), clean(lab.theta_degrees), clean(lab.x), clean(lab.y),
                       motion_summary(strut_motions(s, t, rep.added[k])));
  }
  return out;
}

/// What each step costs, every term whatever was optimised, and what the numbers mean where a
/// reader could misread them.
std::string cost_table(const PlanResult& r, const PlanReplay& rep) {
  std::string out = fmt::format("{:>7}  {:>8} {:>12} {:>11} {:>11} {:>12}\n", "step", "rotation",
                                "translation", "time", "energy", "stability");
  std::vector<std::size_t> mechanisms;
  for (std::size_t k = 0; k < r.tasks.size(); ++k) {
    if (static_cast<int>(k) == rep.replaced_before) out += cost_row("replace", rep.replacement);
    out += cost_row(std::to_string(k + 1), rep.costs[k]);
    if (!std::isfinite(rep.costs[k][index_of(CostTerm::Stability)])) mechanisms.push_back(k + 1);
  }
  if (!r.tasks.empty() && !r.scenario.previous) {
    out += r.tasks.front().action == TaskAction::Remove
               ? "step 1 pays nothing, though it is a removal: the robot starts at its pose\n"
               : "step 1 pays nothing: the robot starts at its pose\n";
  }
  for (std::size_t step : mechanisms)
    out += mechanism_note(step);
  return out;
}

}  // namespace

std::string plan_table(const Structure& s, const CostEvaluator& costs, const CostWeights& weights,
                       const PlanResult& r, const PlanResult* greedy) {
  return plan_table(s, costs, weights, r, greedy, replay_plan(s, costs, r));
}

std::string plan_table(const Structure& s, const CostEvaluator& costs, const CostWeights& weights,
                       const PlanResult& r, const PlanResult* greedy, const PlanReplay& rep) {
  const PlanScenario& scenario = r.scenario;
  std::string status = to_string(r.status);
  if (r.status == PlanStatus::Incomplete) status += fmt::format(": {}", to_string(r.run_status));
  if (r.status == PlanStatus::DeadEnd && r.dead_end_after >= 0)
    status += fmt::format(" after step {}", r.dead_end_after);
  std::string out = fmt::format("{}: {} {} plan, cost {}, {} ({})\n",
                                s.name().empty() ? "(unnamed structure)" : s.name(), r.method,
                                to_string(scenario.kind), weights.expression, status,
                                counted(r.tasks.size(), "task"));
  if (scenario.kind != PlanKind::Assembly && scenario.fixture != kNone)
    out += fmt::format("fixture: {}\n", piece_label(s.piece(scenario.fixture)));
  if (!r.tasks.empty()) {
    out += task_table(s, costs, r, rep) + "\n" + cost_table(r, rep);
    out += "totals:";
    for (CostTerm t : kAllCostTerms) {
      const double total = rep.totals[index_of(t)];
      out += std::isfinite(total)
                 ? fmt::format(" {} {} {};", to_string(t), format_quantity(total), unit_of(t))
                 : fmt::format(" {} +infinity (a mechanism);", to_string(t));
    }
    out.back() = '\n';
  }
  if (std::isfinite(r.objective) && r.status != PlanStatus::Infeasible) {
    out += fmt::format("objective ({}): {}", weights.expression, format_quantity(r.objective));
  } else if (!r.tasks.empty() && r.status != PlanStatus::DeadEnd) {
    // A complete plan through a mechanism: every plan passes through one (the engines prefer any
    // finite plan), and the lines above name its steps.
    out +=
        fmt::format("objective ({}): +infinity: the plan leaves a mechanism", weights.expression);
  } else {
    out += fmt::format("objective ({}): none: {}", weights.expression,
                       r.status != PlanStatus::Infeasible ? "no plan" : infeasible_reason(s, r));
  }
  if (r.status == PlanStatus::Incomplete) {
    out +=
        fmt::format("\nincomplete, {}: the optimum is between {} and {}", to_string(r.run_status),
                    format_quantity(r.lower_bound), format_quantity(r.upper_bound));
  }
  out += "\n";
  if (greedy != nullptr) {
    if (greedy->status == PlanStatus::Feasible &&
        !(std::isfinite(greedy->objective) && std::isfinite(r.objective))) {
      out += fmt::format("greedy (cheapest next task): {}\n", format_quantity(greedy->objective));
    } else if (greedy->status == PlanStatus::Feasible) {
      const double saving = greedy->objective - r.objective;
      out += fmt::format("greedy (cheapest next task): {}; the optimum saves {} ({:.1f} %)\n",
                         format_quantity(greedy->objective), format_quantity(saving),
                         greedy->objective > 0 ? 100.0 * saving / greedy->objective : 0.0);
    } else {
      out += fmt::format(
          "greedy (cheapest next task) walks into a dead end after step {} from every first "
          "piece: the truss can no longer be completed\n",
          greedy->dead_end_after);
    }
  }
  // DP's states_expanded counts the (state, pose) values it computed, and it generates no nodes;
  // the plan file keeps the counters' common names.
  out += r.method == to_string(PlanMethod::DynamicProgramming)
             ? fmt::format("search: DP: {} (state, pose) values", r.stats.states_expanded)
             : fmt::format("search: {} states expanded, {} generated", r.stats.states_expanded,
                           r.stats.states_generated);
  // A* works on the completable states directly and builds no alive graph.
  if (r.stats.alive_states > 0) out += fmt::format(", {} alive states", r.stats.alive_states);
  // The engine's count, and what the process really took (what --max-memory caps).
  constexpr double kMiB = 1024.0 * 1024.0;
  out +=
      fmt::format(", {}\nrun: {:.3f} s, {:.1f} MiB of engine data, {:.1f} MiB resident at peak\n",
                  counted(r.stats.stability_analyses, "stability analysis", "stability analyses"),
                  r.stats.seconds, static_cast<double>(r.stats.memory_bytes) / kMiB,
                  static_cast<double>(peak_resident_bytes()) / kMiB);
  return wrap_long_lines(out);
}

ordered_json number_or_null(double x) {
  return std::isfinite(x) ? ordered_json(x) : ordered_json(nullptr);
}

}  // namespace trussplan::io
