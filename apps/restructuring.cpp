#include "restructuring.hpp"

#include <fmt/format.h>

#include <cctype>

#include "plan_run.hpp"
#include "trussplan/io/errors.hpp"
#include "trussplan/io/state_file.hpp"

namespace trussplan::apps {
std::vector<PieceId> installed_pieces(const Structure& s, const AssemblyReplay& replay) {
  std::vector<PieceId> out;
  std::vector<PieceId> second_halves;
  for (std::size_t u = 0; u < s.units().size(); ++u) {
    const Unit& unit = s.units()[u];
    if (unit.kind != UnitKind::Octahedron) {
      const PieceId p = s.piece_of(static_cast<UnitId>(u), unit.apex);
      if (replay.installed(p)) out.push_back(p);
      continue;
    }
    const PieceId a = s.piece_of(static_cast<UnitId>(u), Hour::from_index(0));
    const PieceId b = s.piece_of(static_cast<UnitId>(u), Hour::from_index(3));
    if (replay.installed(a) && replay.installed(b)) {
      out.push_back(a);
      second_halves.push_back(b);
      continue;
    }
    for (int k = 0; k < 6; ++k) {
      const PieceId p = s.piece_of(static_cast<UnitId>(u), Hour::from_index(k));
      if (replay.installed(p)) out.push_back(p);
    }
  }
  out.insert(out.end(), second_halves.begin(), second_halves.end());
  return out;
}

std::string strut_ends(const Structure& s, StrutId id) {
  const Strut& st = s.strut(id);
  return to_string(s.node(st.a).cell) + "-" + to_string(s.node(st.b).cell);
}

StrutId parse_strut(const Structure& s, const std::string& option, const std::string& spec) {
  const std::string where = option + " " + spec;
  const int count = static_cast<int>(s.struts().size());
  int id = 0;
  if (parse_int(spec, id)) {
    if (id < 0 || id >= count) {
      throw UsageError(
          fmt::format("{}: no such strut: the truss has struts 0 to {}", where, count - 1));
    }
    return static_cast<StrutId>(id);
  }
  std::string text = spec;
  std::erase_if(text, [](char c) { return c == '(' || c == ')' || c == ' '; });
  // The dash between the nodes: the first '-' that follows a digit (a cell may be negative).
  std::size_t dash = std::string::npos;
  for (std::size_t k = 1; k < text.size(); ++k) {
    if (text[k] == '-' && std::isdigit(static_cast<unsigned char>(text[k - 1]))) {
      dash = k;
      break;
    }
  }
  Cell ends[2];
  bool ok = dash != std::string::npos;
  const std::string parts[2] = {ok ? text.substr(0, dash) : "", ok ? text.substr(dash + 1) : ""};
  for (int k = 0; k < 2 && ok; ++k) {
    const std::size_t comma = parts[k].find(',');
    ok = comma != std::string::npos && parse_int(parts[k].substr(0, comma), ends[k].i) &&
         parse_int(parts[k].substr(comma + 1), ends[k].j);
  }
  if (!ok) {
    throw UsageError(where + ": expected a strut id (0 to " + std::to_string(count - 1) +
                     ") or the cells of its two nodes, such as 0,0-2,0");
  }
  for (StrutId k = 0; k < static_cast<StrutId>(count); ++k) {
    const Strut& st = s.strut(k);
    const Cell a = s.node(st.a).cell;
    const Cell b = s.node(st.b).cell;
    if ((a == ends[0] && b == ends[1]) || (a == ends[1] && b == ends[0])) return k;
  }
  throw UsageError(where + ": the truss has no strut between nodes " + to_string(ends[0]) +
                   " and " + to_string(ends[1]));
}

RepairPhases phases_of(const CostWeights& w, const PlanResult& r, const io::PlanReplay& replay) {
  RepairPhases out;
  out.removed = PlanScenario::removals_before_install(r.tasks);
  for (std::size_t k = 0; k < replay.costs.size(); ++k) {
    (static_cast<int>(k) < out.removed ? out.removal : out.reinstallation) +=
        w.combine(replay.costs[k]);
  }
  out.replacement = w.combine(replay.replacement);
  return out;
}

nlohmann::ordered_json phases_json(const RepairPhases& p) {
  return {{"pieces_removed", p.removed},
          {"removal", p.removal},
          {"replacement", p.replacement},
          {"reinstallation", p.reinstallation}};
}

std::string repair_file_text(const Structure& s, const CostEvaluator& costs,
                             const CostWeights& weights, const PlanResult& result,
                             const RepairPhases& phases, const PlanResult& teardown,
                             const io::PlanReplay& replay) {
  nlohmann::ordered_json j = io::plan_json(s, costs, weights, result, nullptr, replay);
  j["phases"] = phases_json(phases);
  if (teardown.status == PlanStatus::Optimal) {
    j["teardown"] = {{"objective", teardown.objective},
                     {"saving", teardown.objective - result.objective}};
  } else {
    // Stopped: its bounds (null for no plan found, an upper bound of +infinity).
    j["teardown"] = {{"stopped", to_string(teardown.run_status)},
                     {"lower_bound", teardown.lower_bound},
                     {"upper_bound", io::number_or_null(teardown.upper_bound)}};
  }
  return j.dump(2) + "\n";
}

StartingPoint starting_point_from_plan(const io::PlanDocument& plan, const std::string& source,
                                       std::optional<int> steps_done) {
  StartingPoint start;
  start.structure = plan.structure;
  start.facility = plan.facility;
  start.cost = plan.weights.expression;
  const int total = static_cast<int>(plan.tasks.size());
  const int steps = steps_done.value_or(total);
  if (steps > total) {
    throw UsageError(fmt::format("--steps {}: {} has {} tasks", steps, source, total));
  }
  const std::vector<PlannedTask> done(plan.tasks.begin(), plan.tasks.begin() + steps);
  if (const auto v = find_violation(*plan.structure, done, plan.scenario); v && v->step <= steps) {
    throw io::InputError(
        source, fmt::format("tasks[{}]", v->step - 1),
        "the plan breaks a rule before step " + std::to_string(steps) + ": " + v->problem);
  }
  AssemblyReplay replay(*plan.structure);
  for (PieceId p : plan.scenario.start)
    replay.install(p);
  for (const PlannedTask& t : done) {
    if (t.action == TaskAction::Install) {
      replay.install(t.piece);
    } else {
      replay.remove(t.piece);
    }
  }
  start.installed = installed_pieces(*plan.structure, replay);
  if (steps > 0) start.previous = done.back();
  start.fixture = plan.scenario.fixture_of(plan.tasks);
  start.described = fmt::format("the first {} of {} tasks of {}", steps, total, source);
  return start;
}

StartingPoint starting_point_from_pieces(std::shared_ptr<const Structure> structure,
                                         const std::string& state_file,
                                         const std::vector<std::string>& installed,
                                         const std::string& option) {
  StartingPoint start;
  start.structure = std::move(structure);
  const Structure& s = *start.structure;
  if (!state_file.empty()) {
    start.installed = io::read_state_file(state_file, s);
    start.described = state_file;
  } else {
    start.installed = parse_piece_specs(s, option, installed);
    start.described = "the pieces given";
  }
  PlanScenario check;
  check.kind = PlanKind::Resume;
  check.start = start.installed;
  if (const auto v = find_violation(s, {}, check); v && v->step == 0) {
    if (!state_file.empty()) throw io::InputError(state_file, "installed", v->problem);
    throw UsageError(option + ": " + v->problem);
  }
  return start;
}

}  // namespace trussplan::apps
