// Plan files: what plan_json writes reads back as the same plan, and every way a plan file can be
// malformed is one InputError naming the file, the item and the problem.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "test_files.hpp"
#include "trussplan/io/errors.hpp"
#include "trussplan/io/plan_file.hpp"
#include "trussplan/io/truss_file.hpp"
#include "trussplan/search/planner.hpp"
#include "trussplan/search/reference_rules.hpp"

namespace trussplan::io {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;
using test::kDataDir;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

PlanResult plan(const Structure& s, const CostEvaluator& costs, const CostWeights& weights,
                PlanMethod method) {
  return dispatch_word_count(StateLayout(s).word_count(), [&](auto w) {
    constexpr int W = decltype(w)::value;
    const RuleTables<W> rules(s);
    const LayeredStates<W> backward = enumerate_backward(rules, EnumerationOptions{});
    PlanOptions options;
    options.method = method;
    options.weights = weights;
    return plan_assembly(rules, backward, costs, options);
  });
}

// --- Round trip ----------------------------------------------------------------------------------

struct RoundTripCase {
  std::string file;  // under data/
  std::string cost;
  PlanMethod method;
};

std::ostream& operator<<(std::ostream& os, const RoundTripCase& c) {
  return os << c.file << " " << c.cost << " " << to_string(c.method);
}

class RoundTripTest : public testing::TestWithParam<RoundTripCase> {};

TEST_P(RoundTripTest, ReadsBackTheSamePlan) {
  const RoundTripCase& c = GetParam();
  const Structure s = read_truss_file(kDataDir / c.file);
  const CostEvaluator costs(s, default_facility());
  const CostWeights weights = parse_cost_expression(c.cost);
  const PlanResult result = plan(s, costs, weights, c.method);
  ASSERT_EQ(result.status, PlanStatus::Optimal);

  const PlanDocument read =
      read_plan_string(plan_json(s, costs, weights, result).dump(2), "round trip");

  EXPECT_EQ(write_truss_json(*read.structure), write_truss_json(s));
  EXPECT_EQ(read.facility, costs.facility());
  EXPECT_EQ(read.weights.weights, weights.weights);
  EXPECT_EQ(read.weights.expression, weights.expression);
  EXPECT_EQ(read.method, result.method);
  EXPECT_EQ(read.status, "optimal");
  EXPECT_EQ(read.objective, result.objective);
  ASSERT_EQ(read.tasks.size(), result.tasks.size());
  ASSERT_EQ(read.task_costs.size(), result.tasks.size());
  ASSERT_EQ(read.task_details.size(), result.tasks.size());

  // Doubles are written in their shortest exact form, so everything reads back bit for bit.
  const std::vector<CostVector> breakdown = task_cost_breakdown(s, costs, result.tasks);
  CostVector totals{};
  AssemblyReplay replay(s);
  for (std::size_t k = 0; k < result.tasks.size(); ++k) {
    SCOPED_TRACE("task " + std::to_string(k + 1));
    const PlannedTask& written = result.tasks[k];
    EXPECT_EQ(read.tasks[k].piece, written.piece);
    EXPECT_EQ(read.tasks[k].role, written.role);
    EXPECT_EQ(read.tasks[k].direction, written.direction);
    EXPECT_EQ(read.task_costs[k], breakdown[k]);
    for (std::size_t t = 0; t < totals.size(); ++t) {
      totals[t] += breakdown[k][t];
    }

    const RecordedTaskDetails& details = read.task_details[k];
    const LabPose lab = costs.lab_pose({s.piece(written.piece).cell, written.direction});
    EXPECT_EQ(details.step, static_cast<std::int64_t>(k + 1));
    // The file drops rounding noise below 1e-12 (a 0 that the rotation made 3.8e-17).
    ASSERT_TRUE(details.turntable_deg && details.carriage_m && details.base_m);
    EXPECT_NEAR(*details.turntable_deg, lab.theta_degrees, 1e-12);
    EXPECT_NEAR(*details.carriage_m, lab.x, 1e-12);
    EXPECT_NEAR(*details.base_m, lab.y, 1e-12);
    std::vector<RecordedStrut> expected_struts;
    for (const StrutMotion& m : strut_motions(s, written, replay.struts_added_by(written.piece))) {
      const Strut& st = s.strut(m.strut);
      expected_struts.push_back({m.strut, s.node(st.a).cell, s.node(st.b).cell, m.motion});
    }
    EXPECT_EQ(details.struts, expected_struts);
    replay.install(written.piece);
  }
  EXPECT_EQ(read.totals, totals);
}

INSTANTIATE_TEST_SUITE_P(
    DataFiles, RoundTripTest,
    testing::Values(RoundTripCase{"hexagon-1.json", "rotation", PlanMethod::AStar},
                    RoundTripCase{"hexagon-1.json", "stability", PlanMethod::DynamicProgramming},
                    RoundTripCase{"rhombus-3x3.json", "1*rotation+0.5*time",
                                  PlanMethod::DynamicProgramming},
                    RoundTripCase{"rhombus-3x3.json", "translation", PlanMethod::AStar},
                    RoundTripCase{"nasa-102.json", "rotation", PlanMethod::AStar}),
    [](const testing::TestParamInfo<RoundTripCase>& info) {
      std::string name =
          info.param.file.substr(0, info.param.file.find('.')) + "_" + std::to_string(info.index);
      for (char& ch : name) {
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      }
      return name;
    });

// --- Malformed plan files ------------------------------------------------------------------------

/// The optimal rotation plan of the 1-ring hexagon, as plan_json writes it.
const ordered_json& hexagon_plan() {
  static const ordered_json document = [] {
    const Structure s = generate::hexagon(1);
    const CostEvaluator costs(s, default_facility());
    const CostWeights weights = parse_cost_expression("rotation");
    return plan_json(s, costs, weights, plan(s, costs, weights, PlanMethod::AStar));
  }();
  return document;
}

/// The index of the task of `plan` that installs `piece`.
std::size_t task_of(const ordered_json& plan, const std::string& piece) {
  for (std::size_t k = 0; k < plan["tasks"].size(); ++k) {
    if (plan["tasks"][k]["piece"] == piece) return k;
  }
  ADD_FAILURE() << "no task installs " << piece;
  return 0;
}

/// The InputError reading `text` throws; fails the test when it reads fine.
InputError input_error_of(const std::string& text) {
  try {
    read_plan_string(text, "plan.json");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "read without error";
  return InputError("", "", "");
}

struct MalformedPlan {
  std::string name;
  std::function<void(ordered_json&)> edit;
  std::string item;     // exactly the item the message names (within the task of `piece`, if any)
  std::string problem;  // a phrase the problem must contain
  std::string piece = "";  // the piece whose task the item is in: its index is the plan's business
};

std::ostream& operator<<(std::ostream& os, const MalformedPlan& c) {
  return os << c.name;
}

class MalformedPlanTest : public testing::TestWithParam<MalformedPlan> {};

TEST_P(MalformedPlanTest, IsOneLineNamingFileItemAndProblem) {
  const MalformedPlan& c = GetParam();
  ordered_json document = hexagon_plan();
  c.edit(document);
  const InputError e = input_error_of(document.dump(2));
  const std::string message = e.what();
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_EQ(e.source(), "plan.json");
  const std::string item =
      c.piece.empty() ? c.item
                      : "tasks[" + std::to_string(task_of(hexagon_plan(), c.piece)) + "]." + c.item;
  EXPECT_EQ(e.item(), item) << message;
  EXPECT_NE(e.problem().find(c.problem), std::string::npos) << message;
  EXPECT_EQ(message, "plan.json: " + (item.empty() ? "" : item + ": ") + e.problem());
}

// The tetrahedron-up at the centre and the peripheral pentahedron P8 at (1,1).
const std::string kCentre = "T^(0,0)";
const std::string kPentahedron = "P8(1,1)";

ordered_json& task(ordered_json& plan, const std::string& piece) {
  return plan["tasks"][task_of(plan, piece)];
}

const MalformedPlan kMalformedPlans[] = {
    {"not_an_object", [](ordered_json& p) { p = ordered_json::array(); }, "",
     "expected a plan object {\"format\": \"trussplan-plan\", ...}, got array"},
    {"truss_file_instead", [](ordered_json& p) { p = p["truss"]; }, "format",
     "expected \"trussplan-plan\", got string \"trussplan-truss\""},
    {"missing_format", [](ordered_json& p) { p.erase("format"); }, "format",
     "required field is missing (is this a trussplan plan file?)"},
    {"wrong_version", [](ordered_json& p) { p["version"] = 2; }, "version",
     "unsupported version 2 (this program reads version 1)"},
    {"unknown_field", [](ordered_json& p) { p["objectiv"] = 1; }, "objectiv",
     "unknown field (expected one of: format, version, truss,"},
    {"missing_truss", [](ordered_json& p) { p.erase("truss"); }, "truss",
     "required field is missing"},
    {"missing_tasks", [](ordered_json& p) { p.erase("tasks"); }, "tasks",
     "required field is missing"},
    {"missing_totals", [](ordered_json& p) { p.erase("totals"); }, "totals",
     "required field is missing"},
    {"objective_mistyped", [](ordered_json& p) { p["objective"] = "240"; }, "objective",
     "expected a number (or null for +infinity), got string \"240\""},
    {"unknown_method", [](ordered_json& p) { p["method"] = "magic"; }, "method",
     "expected \"dp\", \"astar\", \"greedy\" or \"interactive\", got string \"magic\""},
    {"unknown_status", [](ordered_json& p) { p["status"] = "great"; }, "status",
     "expected \"optimal\", \"infeasible\", \"feasible\", \"dead end\", \"incomplete\" or "
     "\"partial\""},
    {"bad_cost_expression", [](ordered_json& p) { p["cost"] = "1*rotaton"; }, "cost",
     "\"1*rotaton\": at 3: unknown term \"rotaton\""},
    {"cost_mistyped", [](ordered_json& p) { p["cost"] = 1; }, "cost",
     "expected a string, got number 1"},
    {"truss_bad_layer", [](ordered_json& p) { p["truss"]["nodes"][2]["layer"] = "middle"; },
     "truss.nodes[2].layer", "expected \"top\" or \"bottom\", got \"middle\""},
    {"truss_without_nodes", [](ordered_json& p) { p["truss"].erase("nodes"); }, "truss.nodes",
     "required field is missing"},
    {"truss_not_an_object", [](ordered_json& p) { p["truss"] = 3; }, "truss",
     "expected a truss object"},
    {"truss_duplicate_node",
     [](ordered_json& p) { p["truss"]["nodes"].push_back(p["truss"]["nodes"][0]); },
     "truss: node (-3,-1)", "listed more than once"},
    {"facility_negative_speed",
     [](ordered_json& p) { p["facility"]["carriage"]["max_speed"]["value"] = -1; },
     "facility.carriage.max_speed", "must be positive"},
    {"facility_missing_gravity", [](ordered_json& p) { p["facility"].erase("gravity"); },
     "facility.gravity", "required parameter is missing"},
    {"tasks_not_an_array", [](ordered_json& p) { p["tasks"] = ordered_json::object(); }, "tasks",
     "expected an array of tasks"},
    {"task_not_an_object", [](ordered_json& p) { p["tasks"][1] = 7; }, "tasks[1]",
     "expected a task {\"piece\": \"T^(0,0)\", ...}, got number 7"},
    {"task_unknown_field", [](ordered_json& p) { p["tasks"][1]["colour"] = "red"; },
     "tasks[1].colour", "unknown field (expected one of: step, action, piece,"},
    {"task_missing_piece", [](ordered_json& p) { p["tasks"][1].erase("piece"); }, "tasks[1].piece",
     "required field is missing"},
    {"task_missing_role", [](ordered_json& p) { p["tasks"][1].erase("role"); }, "tasks[1].role",
     "required field is missing"},
    {"task_missing_direction", [](ordered_json& p) { p["tasks"][1].erase("direction"); },
     "tasks[1].direction", "required field is missing"},
    {"task_missing_costs", [](ordered_json& p) { p["tasks"][1].erase("costs"); }, "tasks[1].costs",
     "required field is missing"},
    {"step_mistyped", [](ordered_json& p) { p["tasks"][1]["step"] = "2"; }, "tasks[1].step",
     "expected an integer, got string \"2\""},
    {"piece_not_at_its_cell", [](ordered_json& p) { task(p, kPentahedron)["piece"] = "P6(1,1)"; },
     "piece", "\"P6(1,1)\" but cell (1,1) holds P8(1,1)", kPentahedron},
    {"piece_at_an_empty_cell", [](ordered_json& p) { task(p, kCentre)["piece"] = "T^(9,9)"; },
     "piece", "\"T^(9,9)\" but the truss has no unit at cell (9,9)", kCentre},
    {"piece_not_a_label", [](ordered_json& p) { task(p, kCentre)["piece"] = "centre"; }, "piece",
     "expected a piece label such as \"T^(0,0)\", \"Tv(2,0)\" or \"P8(1,1)\", got string", kCentre},
    {"piece_mistyped", [](ordered_json& p) { task(p, kCentre)["piece"] = 3; }, "piece",
     "expected a piece label such as", kCentre},
    {"cell_not_the_pieces",
     [](ordered_json& p) {
       task(p, kCentre)["cell"] = {2, 0};
     },
     "cell", "[2,0] but T^(0,0) is at cell (0,0)", kCentre},
    {"kind_not_the_pieces", [](ordered_json& p) { task(p, kCentre)["kind"] = "tetrahedron-down"; },
     "kind", "\"tetrahedron-down\" but T^(0,0) is a tetrahedron-up", kCentre},
    {"apex_not_the_pieces", [](ordered_json& p) { task(p, kPentahedron)["apex"] = 4; }, "apex",
     "4 but P8(1,1) has apex hour 8", kPentahedron},
    {"apex_of_a_tetrahedron", [](ordered_json& p) { task(p, kCentre)["apex"] = 4; }, "apex",
     "T^(0,0) is a tetrahedron: it has no apex", kCentre},
    {"unknown_role", [](ordered_json& p) { task(p, kCentre)["role"] = "half"; }, "role",
     "expected \"tetrahedron\", \"peripheral pentahedron\", \"first half\" or \"second half\", "
     "got string \"half\"",
     kCentre},
    {"direction_odd_hour", [](ordered_json& p) { task(p, kCentre)["direction"] = 3; }, "direction",
     "expected a clock hour (2, 4, 6, 8, 10 or 12), got number 3", kCentre},
    {"direction_past_twelve", [](ordered_json& p) { task(p, kCentre)["direction"] = 14; },
     "direction", "expected a clock hour (2, 4, 6, 8, 10 or 12), got number 14", kCentre},
    {"direction_zero", [](ordered_json& p) { task(p, kCentre)["direction"] = 0; }, "direction",
     "expected a clock hour", kCentre},
    {"direction_huge",
     [](ordered_json& p) { task(p, kCentre)["direction"] = std::uint64_t{1} << 63; }, "direction",
     "expected a clock hour", kCentre},
    {"direction_as_text", [](ordered_json& p) { task(p, kCentre)["direction"] = "10"; },
     "direction", "got string \"10\"", kCentre},
    {"direction_fractional", [](ordered_json& p) { task(p, kCentre)["direction"] = 10.0; },
     "direction", "got number 10.0", kCentre},
    {"turntable_mistyped", [](ordered_json& p) { task(p, kCentre)["turntable_deg"] = true; },
     "turntable_deg", "expected a number, got boolean true", kCentre},
    {"struts_not_an_array", [](ordered_json& p) { task(p, kCentre)["struts"] = "TU/1"; }, "struts",
     "expected an array of struts", kCentre},
    {"strut_missing_motion", [](ordered_json& p) { task(p, kCentre)["struts"][0].erase("motion"); },
     "struts[0].motion", "required field is missing", kCentre},
    {"strut_id_out_of_range", [](ordered_json& p) { task(p, kCentre)["struts"][0]["id"] = 24; },
     "struts[0].id", "no such strut: the truss has struts 0 to 23", kCentre},
    {"strut_end_not_a_cell", [](ordered_json& p) { task(p, kCentre)["struts"][0]["to"] = {2}; },
     "struts[0].to", "expected a cell [i, j] (two integers), got array [2]", kCentre},
    {"costs_missing_a_term", [](ordered_json& p) { task(p, kCentre)["costs"].erase("energy"); },
     "costs.energy", "required field is missing", kCentre},
    {"costs_unknown_term", [](ordered_json& p) { task(p, kCentre)["costs"]["comfort"] = 1; },
     "costs.comfort",
     "unknown field (expected one of: rotation, translation, time, energy, stability)", kCentre},
    {"costs_mistyped", [](ordered_json& p) { task(p, kCentre)["costs"]["rotation"] = "120"; },
     "costs.rotation", "expected a number (or null for +infinity), got string \"120\"", kCentre},
    {"totals_not_an_object", [](ordered_json& p) { p["totals"] = 240; }, "totals",
     "expected an object of the five cost terms"},
    {"totals_missing_a_term", [](ordered_json& p) { p["totals"].erase("time"); }, "totals.time",
     "required field is missing"},
    {"statistics_mistyped", [](ordered_json& p) { p["statistics"] = 0; }, "statistics",
     "expected an object, got number 0"},
};

INSTANTIATE_TEST_SUITE_P(Edits, MalformedPlanTest, testing::ValuesIn(kMalformedPlans),
                         [](const testing::TestParamInfo<MalformedPlan>& info) {
                           return info.param.name;
                         });

TEST(MalformedPlanText, MalformedJsonNamesLineAndColumn) {
  const InputError e = input_error_of("{\n  \"format\": \"trussplan-plan\",\n  \"version\" 1\n}");
  EXPECT_EQ(e.item(), "line 3, column 13");
  EXPECT_NE(e.problem().find("malformed JSON: syntax error"), std::string::npos) << e.what();
}

TEST(MalformedPlanText, RepeatedKeyIsRefusedEvenInsideTheTruss) {
  std::string text = hexagon_plan().dump(2);
  const std::string name = "\"format\": \"trussplan-truss\"";
  ASSERT_NE(text.find(name), std::string::npos);
  text.replace(text.find(name), name.size(), name + ", " + name);
  const InputError e = input_error_of(text);
  EXPECT_EQ(e.item(), "field \"format\"");
  EXPECT_EQ(e.problem(), "appears more than once in the same object");
}

TEST(MalformedPlanText, MissingFileAndDirectoryNameTheFile) {
  const fs::path missing = fs::temp_directory_path() / "trussplan-no-such-plan.json";
  try {
    read_plan_file(missing);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), missing.string() + ": cannot open: No such file or directory");
  }
  try {
    read_plan_file(kDataDir);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), kDataDir.string() + ": is a directory, not a file");
  }
}

// --- What the reader accepts ---------------------------------------------------------------------

TEST(PlanReading, NullCostsAndObjectiveAreInfinity) {
  ordered_json document = hexagon_plan();
  task(document, kCentre)["costs"]["stability"] = nullptr;
  document["totals"]["stability"] = nullptr;
  document["objective"] = nullptr;
  const PlanDocument plan = read_plan_string(document.dump(), "plan.json");
  EXPECT_EQ(plan.task_costs[task_of(document, kCentre)][index_of(CostTerm::Stability)], kInfinity);
  EXPECT_EQ(plan.totals[index_of(CostTerm::Stability)], kInfinity);
  EXPECT_EQ(plan.objective, kInfinity);
}

TEST(PlanReading, DerivedFieldsMayBeLeftOut) {
  ordered_json document = hexagon_plan();
  for (ordered_json& t : document["tasks"]) {
    for (const char* derived :
         {"step", "kind", "cell", "apex", "turntable_deg", "carriage_m", "base_m", "struts"}) {
      t.erase(derived);
    }
  }
  for (const char* informational :
       {"lower_bound", "upper_bound", "greedy", "statistics", "dead_end_after"}) {
    document.erase(informational);
  }
  const PlanDocument plan = read_plan_string(document.dump(), "plan.json");
  ASSERT_EQ(plan.tasks.size(), 7u);
  for (const RecordedTaskDetails& details : plan.task_details) {
    EXPECT_FALSE(details.step || details.turntable_deg || details.carriage_m || details.base_m ||
                 details.struts);
  }
}

TEST(PlanReading, AStepOutOfPlaceIsLeftToTheChecker) {
  ordered_json document = hexagon_plan();
  document["tasks"][1]["step"] = 7;
  const PlanDocument plan = read_plan_string(document.dump(), "plan.json");
  EXPECT_EQ(plan.task_details[1].step, 7);
}

TEST(PlanReading, AnInfeasibleResultWithNoTasksReads) {
  const Structure s = generate::parallelogram(2, 4);
  const CostEvaluator costs(s, default_facility());
  const CostWeights weights = parse_cost_expression("rotation");
  const PlanResult result = plan(s, costs, weights, PlanMethod::AStar);
  ASSERT_EQ(result.status, PlanStatus::Infeasible);
  const PlanDocument read = read_plan_string(plan_json(s, costs, weights, result).dump(), "x");
  EXPECT_EQ(read.status, "infeasible");
  EXPECT_TRUE(read.tasks.empty());
}

}  // namespace
}  // namespace trussplan::io
