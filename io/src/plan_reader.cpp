// Reading plan files back (docs/plan-format.md). Only the form is judged here: that every field is
// there with its type, that the embedded truss, facility and cost expression read, and that each
// task names a piece of that truss consistently. Whether the plan obeys the production rules and
// whether its costs are right is `trussplan check`'s verdict, not a reading error.
#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <limits>
#include <unordered_map>

#include "json_reading.hpp"
#include "trussplan/io/plan_file.hpp"

namespace trussplan::io {
namespace {

using detail::describe;
using detail::field_path;
using detail::index_path;
using detail::json;
using detail::nested_item;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Not constexpr: a constant initializer_list cannot point at its backing array.
const std::initializer_list<std::string_view> kTopLevelFields = {
    "format",   "version",     "truss",          "facility",    "cost",    "method",
    "status",   "objective",   "lower_bound",    "upper_bound", "tasks",   "totals",
    "greedy",   "statistics",  "dead_end_after", "kind",        "fixture", "start",
    "previous", "replacement", "phases",         "teardown"};
const std::initializer_list<std::string_view> kTaskFields = {
    "step",      "action",        "piece",      "kind",   "role",   "cell", "apex",
    "direction", "turntable_deg", "carriage_m", "base_m", "struts", "costs"};
const std::initializer_list<std::string_view> kStrutFields = {"id", "from", "to", "motion"};

constexpr TaskAction kAllActions[] = {TaskAction::Install, TaskAction::Remove};
constexpr PlanKind kAllKinds[] = {PlanKind::Assembly, PlanKind::Disassembly, PlanKind::Repair,
                                  PlanKind::Resume};
constexpr TaskRole kAllRoles[] = {TaskRole::Tetrahedron, TaskRole::PeripheralPentahedron,
                                  TaskRole::FirstHalf, TaskRole::SecondHalf};
constexpr PlanStatus kAllStatuses[] = {PlanStatus::Optimal,    PlanStatus::Infeasible,
                                       PlanStatus::Feasible,   PlanStatus::DeadEnd,
                                       PlanStatus::Incomplete, PlanStatus::Partial};
// The engines' names, and the interactive planner's (a person chose the tasks).
constexpr std::string_view kAllMethods[] = {"dp", "astar", "greedy", "interactive"};

/// "\"a\", \"b\" or \"c\"": the accepted spellings of a word field.
template <typename Range, typename Name>
std::string alternatives(const Range& values, Name name) {
  std::string out;
  const std::size_t count = std::size(values);
  std::size_t k = 0;
  for (const auto& v : values) {
    out += (k == 0 ? "" : k + 1 == count ? " or " : ", ") + json(std::string(name(v))).dump();
    ++k;
  }
  return out;
}

/// The cell "(i,j)" at the end of a piece label such as "P8(1,1)"; empty when there is none.
std::optional<Cell> cell_of_label(std::string_view label) {
  const std::size_t open = label.rfind('(');
  if (open == std::string_view::npos || !label.ends_with(')')) return std::nullopt;
  const std::string_view inside = label.substr(open + 1, label.size() - open - 2);
  const std::size_t comma = inside.find(',');
  if (comma == std::string_view::npos) return std::nullopt;
  int ij[2] = {0, 0};
  const std::string_view parts[2] = {inside.substr(0, comma), inside.substr(comma + 1)};
  for (int k = 0; k < 2; ++k) {
    const char* end = parts[k].data() + parts[k].size();
    const auto [stop, error] = std::from_chars(parts[k].data(), end, ij[k]);
    if (error != std::errc() || stop != end || parts[k].empty()) return std::nullopt;
  }
  return Cell{ij[0], ij[1]};
}

class PlanReader : public detail::JsonReader {
 public:
  using JsonReader::JsonReader;

  PlanDocument read(const json& document) {
    require_format(document, "plan", kPlanFormatName, kPlanFormatVersion);
    reject_unknown_fields(document, kTopLevelFields, "");

    PlanDocument plan;
    plan.structure = read_truss(require(document, "truss", ""));
    structure_ = plan.structure.get();
    for (std::size_t id = 0; id < structure_->pieces().size(); ++id) {
      piece_by_label_.emplace(piece_label(structure_->pieces()[id]), static_cast<PieceId>(id));
    }
    plan.facility = read_facility(require(document, "facility", ""));
    plan.weights = read_cost(require(document, "cost", ""));
    plan.method = read_word(require(document, "method", ""), "method", kAllMethods,
                            [](std::string_view m) { return std::string(m); });
    plan.status = read_word(require(document, "status", ""), "status", kAllStatuses,
                            [](PlanStatus s) { return to_string(s); });
    plan.objective = read_number_or_infinity(require(document, "objective", ""), "objective");
    // The engine's bounds and dead end are reported, not checked: only their form is read.
    for (const char* bound : {"lower_bound", "upper_bound"}) {
      if (document.contains(bound)) read_number_or_infinity(document[bound], bound);
    }
    if (document.contains("dead_end_after")) {
      read_integer(document["dead_end_after"], "dead_end_after");
    }
    read_scenario(document, plan);
    read_tasks(require(document, "tasks", ""), plan);
    plan.totals = read_costs(require(document, "totals", ""), "totals");
    for (const char* summary : {"greedy", "statistics", "phases", "teardown"}) {
      if (document.contains(summary) && !document[summary].is_object()) {
        fail(summary, "expected an object, got " + describe(document[summary]));
      }
    }
    return plan;
  }

 private:
  std::shared_ptr<const Structure> read_truss(const json& value) const {
    try {
      return std::make_shared<const Structure>(detail::read_truss_document(value, source()));
    } catch (const InputError& e) {
      fail(nested_item("truss", e.item()), e.problem());
    }
  }

  Facility read_facility(const json& value) const {
    try {
      return detail::read_facility_document(value, source());
    } catch (const InputError& e) {
      fail(nested_item("facility", e.item()), e.problem());
    }
  }

  CostWeights read_cost(const json& value) const {
    const std::string text = read_string(value, "cost");
    try {
      return parse_cost_expression(text);
    } catch (const CostExpressionError& e) {
      fail("cost", fmt::format("{}: at {}: {}", json(text).dump(), e.position(), e.problem()));
    }
  }

  template <typename Range, typename Name>
  std::string read_word(const json& value, const std::string& item, const Range& values,
                        Name name) const {
    for (const auto& v : values) {
      if (value == name(v)) return name(v);
    }
    fail(item, "expected " + alternatives(values, name) + ", got " + describe(value));
  }

  /// A number, or null for +infinity (the writer's spelling of a mechanism's stability).
  double read_number_or_infinity(const json& value, const std::string& item) const {
    if (value.is_null()) return kInfinity;
    if (!value.is_number()) {
      fail(item, "expected a number (or null for +infinity), got " + describe(value));
    }
    return value.get<double>();
  }

  CostVector read_costs(const json& value, const std::string& path) const {
    if (!value.is_object()) {
      fail(path, "expected an object of the five cost terms {\"rotation\": ..., ...}, got " +
                     describe(value));
    }
    reject_unknown_fields(value, {"rotation", "translation", "time", "energy", "stability"}, path);
    CostVector costs{};
    for (CostTerm term : kAllCostTerms) {
      const std::string name = to_string(term);
      costs[index_of(term)] =
          read_number_or_infinity(require(value, name, path), field_path(path, name));
    }
    return costs;
  }

  Hour read_hour(const json& value, const std::string& item) const {
    // Range first, so that a huge integer is refused as a non-hour rather than overflowing an int.
    const bool in_range = value.is_number_unsigned() ? value.get<std::uint64_t>() <= 12
                          : value.is_number_integer()
                              ? value.get<std::int64_t>() >= 1 && value.get<std::int64_t>() <= 12
                              : false;
    if (!in_range || !Hour::is_clock_value(value.get<int>())) {
      fail(item, "expected a clock hour (2, 4, 6, 8, 10 or 12), got " + describe(value));
    }
    return Hour::from_clock(value.get<int>());
  }

  void read_tasks(const json& value, PlanDocument& plan) const {
    if (!value.is_array()) {
      fail("tasks",
           "expected an array of tasks {\"piece\": \"T^(0,0)\", ...}, got " + describe(value));
    }
    for (std::size_t k = 0; k < value.size(); ++k) {
      const std::string path = index_path("tasks", k);
      const json& task = value[k];
      if (!task.is_object()) {
        fail(path, "expected a task {\"piece\": \"T^(0,0)\", ...}, got " + describe(task));
      }
      reject_unknown_fields(task, kTaskFields, path);
      PlannedTask planned;
      if (task.contains("action")) {
        const std::string action =
            read_word(task["action"], field_path(path, "action"), kAllActions,
                      [](TaskAction a) { return to_string(a); });
        planned.action =
            action == to_string(TaskAction::Remove) ? TaskAction::Remove : TaskAction::Install;
      }
      planned.piece = read_piece(require(task, "piece", path), field_path(path, "piece"));
      check_piece_description(task, path, structure_->piece(planned.piece));
      const std::string role = read_word(require(task, "role", path), field_path(path, "role"),
                                         kAllRoles, [](TaskRole r) { return to_string(r); });
      for (TaskRole r : kAllRoles) {
        if (role == to_string(r)) planned.role = r;
      }
      planned.direction =
          read_hour(require(task, "direction", path), field_path(path, "direction"));
      plan.tasks.push_back(planned);
      plan.task_details.push_back(read_details(task, path));
      plan.task_costs.push_back(
          read_costs(require(task, "costs", path), field_path(path, "costs")));
    }
  }

  /// What the plan is for: "kind" (default assembly), its fixture, start, previous task and a
  /// repair's replacement. Whether they make sense together is the checker's question.
  void read_scenario(const json& document, PlanDocument& plan) const {
    PlanScenario& scenario = plan.scenario;
    if (document.contains("kind")) {
      const std::string kind =
          read_word(document["kind"], "kind", kAllKinds, [](PlanKind k) { return to_string(k); });
      for (PlanKind k : kAllKinds) {
        if (kind == to_string(k)) scenario.kind = k;
      }
    }
    if (document.contains("fixture")) scenario.fixture = read_piece(document["fixture"], "fixture");
    if (document.contains("start")) {
      const json& start = document["start"];
      if (!start.is_array()) {
        fail("start",
             "expected an array of piece labels [\"T^(0,0)\", ...], got " + describe(start));
      }
      for (std::size_t k = 0; k < start.size(); ++k)
        scenario.start.push_back(read_piece(start[k], index_path("start", k)));
    } else if (scenario.kind == PlanKind::Disassembly || scenario.kind == PlanKind::Repair) {
      scenario.start = structure_->complete_piece_list();
    }
    if (document.contains("previous")) {
      const json& previous = document["previous"];
      if (!previous.is_object()) {
        fail("previous",
             "expected {\"piece\": \"T^(0,0)\", \"direction\": 2}, got " + describe(previous));
      }
      reject_unknown_fields(previous, {"piece", "direction"}, "previous");
      PlannedTask task;
      task.piece = read_piece(require(previous, "piece", "previous"), "previous.piece");
      task.direction = read_hour(require(previous, "direction", "previous"), "previous.direction");
      scenario.previous = task;
    }
    if (document.contains("replacement")) {
      const json& replacement = document["replacement"];
      if (!replacement.is_object()) {
        fail("replacement",
             "expected {\"strut\": N, \"after_step\": K, ...}, got " + describe(replacement));
      }
      reject_unknown_fields(replacement, {"strut", "from", "to", "after_step", "costs"},
                            "replacement");
      const std::int64_t id =
          read_integer(require(replacement, "strut", "replacement"), "replacement.strut");
      if (id < 0 || id >= static_cast<std::int64_t>(structure_->struts().size())) {
        fail("replacement.strut", fmt::format("no such strut: the truss has struts 0 to {}",
                                              structure_->struts().size() - 1));
      }
      scenario.replaced_strut = static_cast<StrutId>(id);
      plan.replacement_after_step = static_cast<int>(read_integer(
          require(replacement, "after_step", "replacement"), "replacement.after_step"));
      plan.replacement_costs =
          read_costs(require(replacement, "costs", "replacement"), "replacement.costs");
      const Strut& st = structure_->strut(scenario.replaced_strut);
      for (const char* end : {"from", "to"}) {
        if (!replacement.contains(end)) continue;
        const std::string item = std::string("replacement.") + end;
        const Cell cell = read_cell(replacement[end], item);
        if (cell != structure_->node(st.a).cell && cell != structure_->node(st.b).cell) {
          fail(item, fmt::format("{} is not an end of strut {}", replacement[end].dump(), id));
        }
      }
    } else if (scenario.kind == PlanKind::Repair) {
      fail("replacement", "a repair plan must say which strut it replaces");
    }
  }

  PieceId read_piece(const json& value, const std::string& item) const {
    constexpr std::string_view kExamples =
        "a piece label such as \"T^(0,0)\", \"Tv(2,0)\" or \"P8(1,1)\"";
    if (!value.is_string()) {
      fail(item, fmt::format("expected {}, got {}", kExamples, describe(value)));
    }
    const std::string label = value.get<std::string>();
    if (const auto it = piece_by_label_.find(label); it != piece_by_label_.end()) return it->second;
    const std::optional<Cell> cell = cell_of_label(label);
    if (!cell) fail(item, fmt::format("expected {}, got {}", kExamples, describe(value)));
    std::string held;
    for (const Piece& p : structure_->pieces()) {
      if (p.cell == *cell) held += (held.empty() ? "" : ", ") + piece_label(p);
    }
    if (held.empty()) {
      fail(item,
           fmt::format("{} but the truss has no unit at cell {}", value.dump(), to_string(*cell)));
    }
    fail(item, fmt::format("{} but cell {} holds {}", value.dump(), to_string(*cell), held));
  }

  /// The cell, kind and apex a task may record repeat what its piece label says; a file that
  /// contradicts itself there is not well formed.
  void check_piece_description(const json& task, const std::string& path, const Piece& p) const {
    const std::string label = piece_label(p);
    if (task.contains("cell")) {
      const std::string item = field_path(path, "cell");
      const Cell cell = read_cell(task["cell"], item);
      if (cell != p.cell) {
        fail(item,
             fmt::format("{} but {} is at cell {}", task["cell"].dump(), label, to_string(p.cell)));
      }
    }
    if (task.contains("kind")) {
      const std::string item = field_path(path, "kind");
      if (read_string(task["kind"], item) != plan_kind_word(p.kind)) {
        fail(item,
             fmt::format("{} but {} is a {}", task["kind"].dump(), label, plan_kind_word(p.kind)));
      }
    }
    if (task.contains("apex")) {
      const std::string item = field_path(path, "apex");
      if (p.is_tetrahedron()) fail(item, label + " is a tetrahedron: it has no apex");
      if (read_hour(task["apex"], item) != p.apex) {
        fail(item, fmt::format("{} but {} has apex hour {}", task["apex"].dump(), label,
                               to_string(p.apex)));
      }
    }
  }

  RecordedTaskDetails read_details(const json& task, const std::string& path) const {
    RecordedTaskDetails details;
    // A step number other than the task's place is the checker's to report (tasks out of order).
    if (task.contains("step")) details.step = read_integer(task["step"], field_path(path, "step"));
    auto optional_number = [&](const char* key, std::optional<double>& into) {
      if (task.contains(key)) into = read_number(task[key], field_path(path, key));
    };
    optional_number("turntable_deg", details.turntable_deg);
    optional_number("carriage_m", details.carriage_m);
    optional_number("base_m", details.base_m);
    if (!task.contains("struts")) return details;
    const std::string struts_path = field_path(path, "struts");
    const json& struts = task["struts"];
    if (!struts.is_array()) {
      fail(struts_path,
           "expected an array of struts {\"id\": N, \"from\": [i, j], \"to\": [i, j], "
           "\"motion\": \"TU/1\"}, got " +
               describe(struts));
    }
    details.struts.emplace();
    for (std::size_t k = 0; k < struts.size(); ++k) {
      const std::string item = index_path(struts_path, k);
      const json& strut = struts[k];
      if (!strut.is_object()) {
        fail(item,
             "expected a strut {\"id\": N, \"from\": [i, j], \"to\": [i, j], \"motion\": "
             "\"TU/1\"}, got " +
                 describe(strut));
      }
      reject_unknown_fields(strut, kStrutFields, item);
      RecordedStrut recorded;
      const std::int64_t id = read_integer(require(strut, "id", item), field_path(item, "id"));
      if (id < 0 || id >= static_cast<std::int64_t>(structure_->struts().size())) {
        fail(field_path(item, "id"), fmt::format("no such strut: the truss has struts 0 to {}",
                                                 structure_->struts().size() - 1));
      }
      recorded.id = static_cast<StrutId>(id);
      recorded.from = read_cell(require(strut, "from", item), field_path(item, "from"));
      recorded.to = read_cell(require(strut, "to", item), field_path(item, "to"));
      recorded.motion = read_string(require(strut, "motion", item), field_path(item, "motion"));
      details.struts->push_back(std::move(recorded));
    }
    return details;
  }

  const Structure* structure_ = nullptr;
  std::unordered_map<std::string, PieceId> piece_by_label_;
};

}  // namespace

PlanDocument read_plan_string(std::string_view text, const std::string& source) {
  PlanReader reader(source);
  return reader.read(reader.parse(text));
}

PlanDocument read_plan_file(const std::filesystem::path& file) {
  return read_plan_string(detail::read_input_file(file), file.string());
}

}  // namespace trussplan::io
