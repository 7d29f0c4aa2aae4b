#include "viewer_json.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "trussplan/io/plan_file.hpp"
#include "trussplan/search/reference_rules.hpp"

namespace trussplan::apps {

using nlohmann::ordered_json;

namespace {

ordered_json cell_json(Cell c) {
  return ordered_json::array({c.i, c.j});
}

double rounded(double v) {
  return std::round(v * 1e6) / 1e6;
}

/// Task `t`, step `step` (1-based), which installs or takes off the struts `moved`.
ordered_json task_json(const Structure& s, const PlannedTask& t, std::size_t step,
                       const std::vector<StrutId>& moved) {
  const Piece& p = s.piece(t.piece);
  ordered_json j = {{"step", step},
                    {"action", to_string(t.action)},
                    {"piece", t.piece},
                    {"label", piece_label(p)},
                    {"kind", io::plan_kind_word(p.kind)},
                    {"role", to_string(t.role)},
                    {"cell", cell_json(p.cell)},
                    {"direction", t.direction.clock()}};
  auto& struts = j["struts"] = ordered_json::array();
  for (const io::StrutMotion& m : io::strut_motions(s, t, moved)) {
    const Strut& st = s.strut(m.strut);
    struts.push_back({{"id", m.strut}, {"a", st.a}, {"b", st.b}, {"motion", m.motion}});
  }
  return j;
}

}  // namespace

ordered_json structure_json(const Structure& s) {
  ordered_json out;
  out["name"] = s.name();
  auto& nodes = out["nodes"] = ordered_json::array();
  for (std::size_t n = 0; n < s.nodes().size(); ++n) {
    const Node& node = s.nodes()[n];
    const std::array<double, 3> xyz = s.position(static_cast<NodeId>(n));
    nodes.push_back({{"id", n},
                     {"cell", cell_json(node.cell)},
                     {"layer", to_string(node.layer)},
                     {"xyz", {rounded(xyz[0]), rounded(xyz[1]), rounded(xyz[2])}}});
  }
  auto& struts = out["struts"] = ordered_json::array();
  for (std::size_t k = 0; k < s.struts().size(); ++k)
    struts.push_back({{"id", k}, {"a", s.struts()[k].a}, {"b", s.struts()[k].b}});
  auto& units = out["units"] = ordered_json::array();
  for (std::size_t u = 0; u < s.units().size(); ++u) {
    const Unit& unit = s.units()[u];
    ordered_json j = {{"id", u},
                      {"label", unit_label(unit)},
                      {"kind", to_string(unit.kind)},
                      {"cell", cell_json(unit.cell)},
                      {"nodes", unit.nodes},
                      {"struts", unit.struts}};
    if (unit.kind == UnitKind::Pentahedron) j["apex"] = unit.apex.clock();
    units.push_back(std::move(j));
  }
  auto& pieces = out["pieces"] = ordered_json::array();
  for (std::size_t p = 0; p < s.pieces().size(); ++p) {
    const Piece& piece = s.pieces()[p];
    ordered_json j = {{"id", p},
                      {"label", piece_label(piece)},
                      {"kind", io::plan_kind_word(piece.kind)},
                      {"unit", piece.unit},
                      {"cell", cell_json(piece.cell)}};
    if (piece.is_pentahedral()) j["apex"] = piece.apex.clock();
    j["nodes"] = piece.nodes;
    j["struts"] = piece.struts;
    pieces.push_back(std::move(j));
  }
  out["task_count"] = s.task_count();
  return out;
}

std::vector<ordered_json> tasks_json(const Structure& s, const std::vector<PlannedTask>& tasks) {
  std::vector<ordered_json> out;
  AssemblyReplay replay(s);
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    const PlannedTask& t = tasks[k];
    const Piece& p = s.piece(t.piece);
    std::vector<StrutId> added;
    if (t.action == TaskAction::Install) {
      const std::string problem = replay.problem_with(t.piece, t.direction);
      if (!problem.empty())
        throw ApiError(422, fmt::format("tasks[{}]: {}: {}", k, piece_label(p), problem));
      added = replay.struts_added_by(t.piece);
      replay.install(t.piece);
    } else {
      if (!replay.installed(t.piece))
        throw ApiError(422, fmt::format("tasks[{}]: {} is not installed", k, piece_label(p)));
      replay.remove(t.piece);
      added = replay.struts_added_by(t.piece);  // what it took off
    }
    out.push_back(task_json(s, t, k + 1, added));
  }
  return out;
}

ordered_json next_task_json(const Structure& s, const AssemblyReplay& replay, const PlannedTask& t,
                            std::size_t step) {
  return task_json(s, t, step, replay.struts_added_by(t.piece));
}

double add_task_costs(const Structure& s, const CostEvaluator& costs, const CostWeights& weights,
                      const std::vector<PlannedTask>& tasks, std::vector<ordered_json>& tasks_out) {
  const std::vector<CostVector> breakdown = task_cost_breakdown(s, costs, tasks);
  double total = 0.0;
  for (std::size_t k = 0; k < tasks_out.size() && k < breakdown.size(); ++k) {
    const double cost = weights.combine(breakdown[k]);
    total += cost;
    tasks_out[k]["cost"] = io::number_or_null(cost);
    ordered_json terms;
    for (CostTerm term : kAllCostTerms)
      terms[to_string(term)] = io::number_or_null(breakdown[k][index_of(term)]);
    tasks_out[k]["costs"] = std::move(terms);
  }
  return total;
}

std::vector<PlannedTask> parse_task_sequence(const Structure& s, const std::string& body) {
  nlohmann::json request;
  try {
    request = nlohmann::json::parse(body);
  } catch (const nlohmann::json::parse_error& e) {
    throw ApiError(400, std::string("malformed JSON: ") + e.what());
  }
  if (!request.is_object() || !request.contains("tasks") || !request["tasks"].is_array())
    throw ApiError(400, "the body must be a JSON object {\"tasks\": [...]}");
  std::vector<PlannedTask> tasks;
  AssemblyReplay replay(s);
  const nlohmann::json& list = request["tasks"];
  for (std::size_t k = 0; k < list.size(); ++k) {
    const nlohmann::json& item = list[k];
    if (!item.is_object() || !item.contains("piece") || !item["piece"].is_number_integer() ||
        !item.contains("direction") || !item["direction"].is_number_integer()) {
      throw ApiError(400,
                     fmt::format("tasks[{}]: must be {{\"piece\": ID, \"direction\": HOUR}}", k));
    }
    const long long piece = item["piece"].get<long long>();
    const long long clock = item["direction"].get<long long>();
    if (piece < 0 || piece >= static_cast<long long>(s.pieces().size()))
      throw ApiError(422, fmt::format("tasks[{}]: unknown state: no piece {}", k, piece));
    if (!Hour::is_clock_value(static_cast<int>(std::clamp(clock, -1LL, 13LL))))
      throw ApiError(422, fmt::format("tasks[{}]: direction {} is no clock hour 2..12", k, clock));
    PlannedTask t;
    t.piece = static_cast<PieceId>(piece);
    t.direction = Hour::from_clock(static_cast<int>(clock));
    const AssemblyReplay::Verdict verdict = replay.check(t.piece, true);
    const std::string problem = replay.problem_with(t.piece, t.direction);
    if (!problem.empty()) {
      throw ApiError(422, fmt::format("tasks[{}]: unknown state: {} cannot be installed there: {}",
                                      k, piece_label(s.piece(t.piece)), problem));
    }
    t.role = verdict.role;
    replay.install(t.piece);
    tasks.push_back(t);
  }
  return tasks;
}

}  // namespace trussplan::apps
