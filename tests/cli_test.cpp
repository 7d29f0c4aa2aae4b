// End-to-end runs of the built `trussplan` binary: exit codes, one-line errors, JSON output.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "test_files.hpp"

namespace {

namespace fs = std::filesystem;

using trussplan::test::kBadInputDir;
using trussplan::test::kDataDir;
using trussplan::test::read_text;

using trussplan::test::quoted;
using trussplan::test::run_command;

class CliTest : public trussplan::test::CommandLineTest {
 protected:
  /// The run failed with `exit_code` and said so in exactly one line "trussplan: error: ...".
  static void expect_one_line_error(const Result& r, int exit_code, const std::string& args) {
    EXPECT_EQ(r.exit_code, exit_code) << args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("trussplan: error: ", 0), 0u) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << args << "\n" << r.out;
  }
};

TEST_F(CliTest, InfoSucceedsOnEveryDataFile) {
  for (const auto& entry : fs::directory_iterator(kDataDir)) {
    if (entry.path().extension() != ".json") continue;
    const Result r = run("info " + quoted(entry.path().string()));
    EXPECT_EQ(r.exit_code, 0) << entry.path() << "\n" << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    EXPECT_NE(r.out.find("tasks:"), std::string::npos) << r.out;
  }
}

TEST_F(CliTest, InfoJsonCountsTheNasaTruss) {
  const Result r = run("info --json " + quoted((kDataDir / "nasa-102.json").string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary["name"], "NASA Langley 102-strut truss");
  EXPECT_EQ(summary["nodes"]["total"], 31);
  EXPECT_EQ(summary["struts"]["total"], 102);
  EXPECT_EQ(summary["units"]["total"], 31);
  EXPECT_EQ(summary["tasks"], 37);
}

// The worked numbers of docs/model.md section 9 (the table names this test).
TEST_F(CliTest, EnumerateJsonGivesTheReferenceCounts) {
  const Result r = run("enumerate --json " + quoted((kDataDir / "rhombus-3x3.json").string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "complete");
  EXPECT_EQ(j["reachable_states"], 112);
  EXPECT_EQ(j["alive_states"], 105);
  EXPECT_EQ(j["dead_ends"], 7);
  EXPECT_EQ(j["complete_sequences"], "4040");
  EXPECT_EQ(j["layers"].size(), 10u);
}

// The worked numbers of docs/model.md section 9 (the table names this test).
TEST_F(CliTest, EnumerateWithAFirstPieceCountsItsSequencesOnly) {
  // The 1-ring's three pentahedra are symmetric; together they start all 120 sequences (a lone
  // tetrahedron first is always a dead end).
  const Result r =
      run("enumerate --json --first 1,1:P8 " + quoted((kDataDir / "hexagon-1.json").string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["complete_sequences"], "40");
}

// Its sequence count is a worked number of docs/model.md section 9.
TEST_F(CliTest, EnumerateStopsCleanlyAtTheMemoryBudget) {
  const Result r =
      // The cap is on the whole process (about 14 MiB before any engine runs): 130M holds the
      // backward pass and the alive graph (some 85 MiB resident) with room to spare, not the
      // forward pass's 22 M states (it stops in layer 20).
      run("enumerate --threads 1 --max-memory 130M " +
          quoted((kDataDir / "nasa-102.json").string()));
  EXPECT_EQ(r.exit_code, 20) << r.err;
  EXPECT_NE(r.out.find("stopped: out of memory budget in forward layer"), std::string::npos)
      << r.out;
  // What is exact regardless is still reported.
  EXPECT_NE(r.out.find("complete sequences: 381465599990283852926870400"), std::string::npos);
}

TEST_F(CliTest, EnumerateStopsCleanlyAtTheTimeLimit) {
  const Result r =
      run("enumerate --time-limit 0.05 " + quoted((kDataDir / "nasa-102.json").string()));
  EXPECT_EQ(r.exit_code, 21) << r.err;
  EXPECT_NE(r.out.find("stopped: out of time"), std::string::npos) << r.out;
}

TEST_F(CliTest, EnumerateStoppedInTheBackwardPassClaimsNoCountItDidNotMake) {
  const Result r = run("enumerate --hexagon 3 --time-limit 1 --json -q");
  EXPECT_EQ(r.exit_code, 21) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["stopped_in"], "the backward pass");
  for (const char* key : {"reachable_states", "edges", "alive_states", "alive_edges", "dead_ends",
                          "dead_end_fraction", "complete_sequences"})
    EXPECT_TRUE(j[key].is_null()) << key << ": " << j[key];
  // The layers the pass finished, from the complete truss down: the complete state, then the 18
  // states one removal below it.
  const nlohmann::json& layers = j["completable_by_layer"];
  ASSERT_EQ(layers.size(), 92u);
  EXPECT_EQ(layers[91], 1);
  EXPECT_EQ(layers[90], 18);
  EXPECT_TRUE(layers[0].is_null());
  EXPECT_GT(j["engine_peak_bytes"].get<std::uint64_t>(), 0u);
  const Result text = run("enumerate --hexagon 3 --time-limit 1 -q");
  EXPECT_NE(text.out.find("no forward layer, alive state, sequence or dead end was counted"),
            std::string::npos)
      << text.out;
  EXPECT_EQ(text.out.find("are exact"), std::string::npos) << text.out;
}

TEST_F(CliTest, EnumerateReachableStoppedBeforeItsPassClaimsNoReachableCount) {
  // Past two words the flag adds the reachable pass (tested in canonical_enumerate_test); a run
  // stopped before it reports no reachable layer or total.
  const Result r = run("enumerate --hexagon 3 --reachable --time-limit 1 --json -q");
  EXPECT_EQ(r.exit_code, 21) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["stopped_in"], "the backward pass");
  EXPECT_TRUE(j["layers"].empty());
  EXPECT_TRUE(j["reachable_states"].is_null());
}

TEST_F(CliTest, EnumerateStopsCleanlyOnSigint) {
  // timeout sends SIGINT after 0.4 s and, with --preserve-status, exits as the program does.
  const std::string command = "timeout --preserve-status -s INT 0.4 " + quoted(TRUSSPLAN_EXE) +
                              " enumerate --threads 1 " +
                              quoted((kDataDir / "nasa-102.json").string()) + " 2>/dev/null";
  FILE* pipe = ::popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;)
    out.append(buffer, n);
  const int status = ::pclose(pipe);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 22) << out;
  EXPECT_NE(out.find("stopped: interrupted"), std::string::npos) << out;
}

TEST_F(CliTest, InfoOnGeneratorsMatchesTheirShapes) {
  const Result hexagon = run("info --json --hexagon 2");
  ASSERT_EQ(hexagon.exit_code, 0) << hexagon.err;
  EXPECT_EQ(nlohmann::json::parse(hexagon.out)["struts"]["total"], 102);
  const Result rhombus = run("info --json --parallelogram 3x3");
  ASSERT_EQ(rhombus.exit_code, 0) << rhombus.err;
  EXPECT_EQ(nlohmann::json::parse(rhombus.out)["tasks"], 9);
  const Result triangle = run("info --triangle 3 --large-face bottom");
  EXPECT_EQ(triangle.exit_code, 0) << triangle.err;
}

TEST_F(CliTest, EveryBadFileIsAnInputErrorNamingTheFile) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(kBadInputDir)) {
    const std::string file = entry.path().string();
    const Result r = run("info " + quoted(file));
    expect_one_line_error(r, 3, file);
    EXPECT_EQ(r.err.rfind("trussplan: error: " + file + ": ", 0), 0u) << r.err;
    ++files;
  }
  EXPECT_GT(files, 20);
}

TEST_F(CliTest, MissingFileIsAnInputError) {
  expect_one_line_error(run("info " + quoted((scratch_ / "absent.json").string())), 3, "absent");
}

TEST_F(CliTest, UsageErrorsExitWithTwo) {
  const std::string nasa = quoted((kDataDir / "nasa-102.json").string());
  for (const std::string& args :
       {std::string(""), std::string("frobnicate"), std::string("--frobnicate"),
        std::string("info"), std::string("info --hexagon 0"), std::string("info --hexagon x"),
        std::string("info --parallelogram 3y3"), std::string("info --hexagon 2 --triangle 3"),
        std::string("info --large-face middle --hexagon 2"), "info --large-face top " + nasa,
        "info --json --colour " + nasa, std::string("generate --hexagon 2")}) {
    expect_one_line_error(run(args), 2, args);
  }
}

TEST_F(CliTest, HelpAndVersionSucceed) {
  const Result help = run("--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("Exit codes:"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("generate"), std::string::npos) << help.out;
  const Result info_help = run("info --help");
  EXPECT_EQ(info_help.exit_code, 0);
  EXPECT_NE(info_help.out.find("--hexagon"), std::string::npos) << info_help.out;
  const Result version = run("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out.rfind("trussplan ", 0), 0u) << version.out;
}

TEST_F(CliTest, GenerateWritesATrussFileThatInfoReads) {
  const std::string file = quoted((scratch_ / "hexagon.json").string());
  const Result generated = run("generate --hexagon 2 --name 'two rings' -o " + file);
  ASSERT_EQ(generated.exit_code, 0) << generated.err;
  EXPECT_TRUE(generated.out.empty());
  const Result info = run("info --json " + file);
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const nlohmann::json summary = nlohmann::json::parse(info.out);
  EXPECT_EQ(summary["name"], "two rings");
  EXPECT_EQ(summary["nodes"]["total"], 31);
  EXPECT_EQ(summary["turntable_origin"]["cell"], nlohmann::json::array({0, 0}));
}

TEST_F(CliTest, UnwritableOutputExitsWithFour) {
  const std::string file = quoted((scratch_ / "missing" / "out.json").string());
  expect_one_line_error(run("generate --hexagon 1 -o " + file), 4, file);
}

// --- plan and check ------------------------------------------------------------------------------

struct PlanCase {
  std::string file;  // under data/
  std::string cost;
  std::string method;
};

std::ostream& operator<<(std::ostream& os, const PlanCase& c) {
  return os << c.file << " --cost " << c.cost << " --method " << c.method;
}

class PlanCheckTest : public CliTest, public testing::WithParamInterface<PlanCase> {};

TEST_P(PlanCheckTest, CheckAcceptsThePlan) {
  const PlanCase& c = GetParam();
  const std::string plan_file = quoted((scratch_ / "plan.json").string());
  const Result planned = run("plan " + quoted((kDataDir / c.file).string()) + " --cost " +
                             quoted(c.cost) + " --method " + c.method + " -o " + plan_file);
  ASSERT_EQ(planned.exit_code, 0) << planned.err;
  const nlohmann::json plan = nlohmann::json::parse(read_text(scratch_ / "plan.json"));
  ASSERT_EQ(plan["status"], "optimal");

  const Result checked = run("check " + plan_file);
  EXPECT_EQ(checked.exit_code, 0) << checked.err;
  EXPECT_TRUE(checked.err.empty()) << checked.err;
  EXPECT_EQ(checked.out.rfind("plan OK: an assembly of " + std::to_string(plan["tasks"].size()) +
                                  " tasks, all preconditions hold",
                              0),
            0u)
      << checked.out;

  const Result verdict = run("check --json " + plan_file);
  ASSERT_EQ(verdict.exit_code, 0) << verdict.err;
  const nlohmann::json j = nlohmann::json::parse(verdict.out);
  EXPECT_EQ(j["valid"], true);
  EXPECT_TRUE(j["violation"].is_null());
  EXPECT_EQ(j["cost"], c.cost);
  for (const auto& [term, value] : plan["totals"].items()) {
    if (value.is_null()) {
      EXPECT_TRUE(j["totals"][term].is_null()) << term;
    } else {
      EXPECT_NEAR(j["totals"][term].get<double>(), value.get<double>(),
                  1e-9 * (1 + std::abs(value.get<double>())))
          << term;
    }
  }
}

std::vector<PlanCase> plan_cases() {
  std::vector<PlanCase> cases;
  const std::vector<std::string> costs = {"rotation", "translation", "time", "1*rotation+0.5*time"};
  for (const std::string file : {"hexagon-1.json", "rhombus-3x3.json"}) {
    for (const std::string& cost : costs) {
      for (const std::string method : {"dp", "astar"}) {
        cases.push_back({file, cost, method});
      }
    }
  }
  // The 102-strut truss: a handful, each term once and both engines, to keep the suite fast (DP
  // takes 0.8 s there whatever the cost, A* on time 0.15 s).
  cases.push_back({"nasa-102.json", "rotation", "astar"});
  cases.push_back({"nasa-102.json", "translation", "astar"});
  cases.push_back({"nasa-102.json", "time", "dp"});
  cases.push_back({"nasa-102.json", "time", "astar"});
  cases.push_back({"nasa-102.json", "1*rotation+0.5*time", "dp"});
  return cases;
}

INSTANTIATE_TEST_SUITE_P(DataFiles, PlanCheckTest, testing::ValuesIn(plan_cases()),
                         [](const testing::TestParamInfo<PlanCase>& info) {
                           std::string name = info.param.file.substr(0, info.param.file.find('.')) +
                                              "_" + info.param.cost + "_" + info.param.method;
                           for (char& ch : name) {
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           }
                           return name;
                         });

/// Corrupted copies of the optimal rotation plan of the 102-strut truss.
class CorruptedPlanTest : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    const std::string file = quoted((scratch_ / "plan.json").string());
    const Result planned = run("plan " + quoted((kDataDir / "nasa-102.json").string()) +
                               " --cost rotation -o " + file);
    ASSERT_EQ(planned.exit_code, 0) << planned.err;
    plan_ = nlohmann::ordered_json::parse(read_text(scratch_ / "plan.json"));
    ASSERT_EQ(plan_["tasks"].size(), 37u);
  }

  /// Numbers the tasks 1, 2, ... again, so that an edit of the order is judged by the rules and
  /// costs rather than by the step numbers.
  void renumber() {
    for (std::size_t k = 0; k < plan_["tasks"].size(); ++k) {
      plan_["tasks"][k]["step"] = k + 1;
    }
  }

  std::string piece(std::size_t index) const { return plan_["tasks"][index]["piece"]; }

  /// Checks the edited plan, expecting exit 12 and one line on stderr that starts with `where`.
  std::string expect_invalid(const std::string& where) const {
    const fs::path file = scratch_ / "corrupted.json";
    {
      std::ofstream out(file);
      out << plan_.dump(2) << '\n';
    }
    const Result r = run("check " + quoted(file.string()));
    expect_one_line_error(r, 12, where);
    const std::string prefix = "trussplan: error: " + file.string() + ": " + where;
    EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << "expected " << prefix << "\n got " << r.err;
    return r.err;
  }

  nlohmann::ordered_json plan_;
};

TEST_F(CorruptedPlanTest, TwoTasksSwapped) {
  auto& tasks = plan_["tasks"];
  std::swap(tasks[1], tasks[36]);
  renumber();
  expect_invalid("step 2 (" + piece(1) + "): ");
}

TEST_F(CorruptedPlanTest, TwoTasksSwappedWithTheirStepNumbers) {
  std::swap(plan_["tasks"][1], plan_["tasks"][36]);
  expect_invalid("step 2 (" + piece(1) + "): ");
}

TEST_F(CorruptedPlanTest, ATaskRemoved) {
  plan_["tasks"].erase(9);
  renumber();
  expect_invalid("step 10 (" + piece(9) + "): ");
}

TEST_F(CorruptedPlanTest, TheLastTaskRemoved) {
  plan_["tasks"].erase(36);
  const std::string err = expect_invalid("after the last task (step 36): ");
  EXPECT_NE(err.find("the plan ends with the truss incomplete (1 unit unfinished"),
            std::string::npos)
      << err;
}

TEST_F(CorruptedPlanTest, ATetrahedronApproachedThroughAnInstalledUnit) {
  // The last tetrahedron of the plan: by then most units are installed, so some hours are blocked.
  std::size_t last = 0;
  for (std::size_t k = 0; k < plan_["tasks"].size(); ++k) {
    if (plan_["tasks"][k]["role"] == "tetrahedron") last = k;
  }
  const std::string where = "step " + std::to_string(last + 1) + " (" + piece(last) + "): ";
  const int recorded = plan_["tasks"][last]["direction"];
  int blocked = 0;
  for (int hour = 2; hour <= 12; hour += 2) {
    if (hour == recorded) continue;
    plan_["tasks"][last]["direction"] = hour;
    // An hour the rules allow still contradicts the recorded pose and costs: invalid all the same.
    if (expect_invalid(where).find(where + "clearance: ") != std::string::npos) ++blocked;
  }
  EXPECT_GT(blocked, 0);
}

TEST_F(CorruptedPlanTest, ARecordedCostEdited) {
  plan_["tasks"][5]["costs"]["time"] = plan_["tasks"][5]["costs"]["time"].get<double>() + 1.0;
  expect_invalid("step 6 (" + piece(5) + "): recorded time ");
}

TEST_F(CorruptedPlanTest, ARecordedCostOffByATenthOfAMicrometre) {
  // Far below anything a person would notice, far above the checker's 1e-9 tolerance.
  auto& translation = plan_["tasks"][20]["costs"]["translation"];
  translation = translation.get<double>() + 1e-7;
  expect_invalid("step 21 (" + piece(20) + "): recorded translation ");
}

TEST_F(CorruptedPlanTest, TheTotalsEdited) {
  plan_["totals"]["energy"] = plan_["totals"]["energy"].get<double>() * 1.001;
  expect_invalid("totals.energy: recorded ");
}

TEST_F(CorruptedPlanTest, TheObjectiveEdited) {
  plan_["objective"] = plan_["objective"].get<double>() + 0.5;
  expect_invalid("objective: recorded ");
}

TEST_F(CorruptedPlanTest, JsonVerdictNamesTheStep) {
  plan_["tasks"][5]["costs"]["rotation"] = 1000;
  const fs::path file = scratch_ / "corrupted.json";
  {
    std::ofstream out(file);
    out << plan_.dump(2) << '\n';
  }
  const Result r = run("check --json " + quoted(file.string()));
  EXPECT_EQ(r.exit_code, 12) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const nlohmann::json verdict = nlohmann::json::parse(r.out);
  EXPECT_EQ(verdict["valid"], false);
  EXPECT_EQ(verdict["violation"]["step"], 6);
  EXPECT_EQ(verdict["violation"]["piece"], piece(5));
  EXPECT_EQ(verdict["violation"]["item"], "tasks[5].costs.rotation");
  EXPECT_NE(verdict["violation"]["problem"].get<std::string>().find("recorded rotation 1000 deg"),
            std::string::npos)
      << r.out;
}

TEST_F(CliTest, PlanOfATrussWithNoCompleteSequenceExitsWithTen) {
  const std::string truss = quoted((scratch_ / "strip.json").string());
  ASSERT_EQ(run("generate --parallelogram 2x4 -o " + truss).exit_code, 0);
  const std::string plan = quoted((scratch_ / "plan.json").string());
  const Result r = run("plan " + truss + " -o " + plan);
  EXPECT_EQ(r.exit_code, 10) << r.err;
  EXPECT_NE(r.out.find("infeasible"), std::string::npos) << r.out;
  // Its plan file has no task: the checker says so rather than calling it valid.
  const Result checked = run("check " + plan);
  expect_one_line_error(checked, 12, "check infeasible");
  EXPECT_NE(checked.err.find("the plan has no task: the plan ends with the truss incomplete"),
            std::string::npos)
      << checked.err;
}

TEST_F(CliTest, ATrussPastTheStateWidthIsAnInputErrorNamingTheLimit) {
  // (The largest shapes the options accept, --hexagon 60 and --parallelogram 200x200, take
  // seconds to generate and end the same way.)
  for (const std::string args :
       {"plan --hexagon 26", "enumerate --parallelogram 60x60", "disassemble --hexagon 26"}) {
    const Result r = run(args);
    expect_one_line_error(r, 3, args);
    EXPECT_NE(r.err.find("the truss is too large: its assembly state needs"), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("more than the supported 16384"), std::string::npos) << r.err;
  }
}

TEST_F(CliTest, PlansTheThreeAndFourRingHexagonsUnderRotationToProvenOptima) {
  // Past the NASA truss no set of completable states is enumerated (3-ring: about 6 x 10^8).
  for (const std::string shape : {"--hexagon 3", "--hexagon 4"}) {
    const fs::path file = scratch_ / "plan.json";
    const Result r = run("plan " + shape + " --cost rotation -q --json");
    ASSERT_EQ(r.exit_code, 0) << shape << "\n" << r.err;
    const nlohmann::json plan = nlohmann::json::parse(r.out);
    EXPECT_EQ(plan["status"], "optimal") << shape;
    EXPECT_EQ(plan["lower_bound"], plan["upper_bound"]) << shape;
    {
      std::ofstream out(file);
      out << r.out;
    }
    const Result checked = run("check " + quoted(file.string()));
    // The checker recomputes every cost and the objective from the tasks alone.
    EXPECT_EQ(checked.exit_code, 0) << shape << "\n" << checked.err;
  }
}

TEST_F(CliTest, TheTenRingPastTwoThousandBitsGetsAnAnytimePlanThatPassesCheck) {
  // 2,670 struts, a 2,368-bit state: held in the 64-word width.
  const fs::path file = scratch_ / "plan.json";
  const Result r =
      run("plan --hexagon 10 --cost rotation --time-limit 3 -q -o " + quoted(file.string()));
  ASSERT_EQ(r.exit_code, 21) << r.err;
  const nlohmann::json plan = nlohmann::json::parse(read_text(file));
  EXPECT_EQ(plan["status"], "incomplete");
  EXPECT_EQ(plan["tasks"].size(), 1141u);
  EXPECT_GT(plan["lower_bound"].get<double>(), 0.0);
  EXPECT_LE(plan["lower_bound"].get<double>(), plan["upper_bound"].get<double>());
  const Result checked = run("check " + quoted(file.string()));
  EXPECT_EQ(checked.exit_code, 0) << checked.err;
}

TEST_F(CliTest, AnytimePlanOnTheFourRingReturnsWithinItsTimeLimitWithAPlanAndABound) {
  const fs::path file = scratch_ / "plan.json";
  const auto start = std::chrono::steady_clock::now();
  const Result r =
      run("plan --hexagon 4 --cost translation --time-limit 2 -q -o " + quoted(file.string()));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.exit_code, 21) << r.err;
  // The limit, the last dives (0.25 s, but the first always runs) and the process's start and
  // end; generous for the sanitizer build, which runs about three times slower.
  EXPECT_LT(seconds, 2.0 + 3.0);
  const nlohmann::json plan = nlohmann::json::parse(read_text(file));
  EXPECT_EQ(plan["status"], "incomplete");
  EXPECT_EQ(plan["tasks"].size(), 169u);
  EXPECT_GT(plan["lower_bound"].get<double>(), 0.0);
  EXPECT_LE(plan["lower_bound"].get<double>(), plan["upper_bound"].get<double>());
  const Result checked = run("check " + quoted(file.string()));
  EXPECT_EQ(checked.exit_code, 0) << checked.err;
}

// Past one state word compare plans each term on the lazy oracle, and the Pareto front's
// supported points by A* on weighted sums (it used to stop enumerating the 3-ring's 5.8 x 10^8
// completable states, with nothing to show).
TEST_F(CliTest, CompareOnTheThreeRingGivesEachTermsPlanAndTheFrontsSupportedPointsFound) {
  const fs::path json = scratch_ / "compare.json";
  const fs::path plans = scratch_ / "plans";
  const Result r = run("compare --hexagon 3 --terms rotation,translation --time-limit 6 -q -o " +
                       quoted(json.string()) + " --plans " + quoted(plans.string()));
  // Translation is not proven in its 2 s: the run stops as out of time, with both plans.
  EXPECT_EQ(r.exit_code, 21) << r.err;
  const nlohmann::json j = nlohmann::json::parse(read_text(json));
  ASSERT_EQ(j["plans"].size(), 2u) << j.dump(2);
  EXPECT_EQ(j["plans"][0]["optimised"], "rotation");
  EXPECT_EQ(j["plans"][0]["status"], "optimal");
  EXPECT_DOUBLE_EQ(j["plans"][0]["totals"]["rotation"].get<double>(), 240.0);
  EXPECT_EQ(j["plans"][1]["status"], "incomplete");
  EXPECT_GT(j["plans"][1]["lower_bound"].get<double>(), 0.0);
  EXPECT_LE(j["plans"][1]["lower_bound"].get<double>(),
            j["plans"][1]["totals"]["translation"].get<double>());
  for (const char* name : {"min-rotation.json", "min-translation.json"}) {
    const Result checked = run("check " + quoted((plans / name).string()));
    EXPECT_EQ(checked.exit_code, 0) << name << ": " << checked.err;
  }
  // The front: the two rows' plans are its ends. Their refinements and the segments between
  // them are searched in the front's share of about 2 s, and not all finish.
  const nlohmann::json& front = j["pareto"];
  EXPECT_EQ(front["method"], "supported points (A* on weighted sums)");
  EXPECT_EQ(front["status"], "out of time");
  EXPECT_GE(front["solves"].get<int>(), 3);
  ASSERT_GE(front["points"].size(), 2u);
  EXPECT_DOUBLE_EQ(front["points"][0]["rotation"].get<double>(), 240.0);
  for (std::size_t k = 0; k < front["points"].size(); ++k) {
    std::string name = std::to_string(k + 1);
    name = "pareto-" + std::string(3 - std::min<std::size_t>(3, name.size()), '0') + name + ".json";
    const Result checked = run("check " + quoted((plans / name).string()));
    EXPECT_EQ(checked.exit_code, 0) << name << ": " << checked.err;
  }
  // The cuts: one per solve, rotation's tight; no point lies below any.
  ASSERT_EQ(front["cuts"].size(), front["solves"].get<std::size_t>());
  EXPECT_TRUE(front["cuts"][0]["tight"].get<bool>());
  EXPECT_DOUBLE_EQ(front["cuts"][0]["bound"].get<double>(), 240.0);
  for (const nlohmann::json& cut : front["cuts"]) {
    for (const nlohmann::json& p : front["points"]) {
      EXPECT_GE(cut["weights"]["rotation"].get<double>() * p["rotation"].get<double>() +
                    cut["weights"]["translation"].get<double>() * p["translation"].get<double>(),
                cut["bound"].get<double>() - 1e-9);
    }
  }
}

// Past one state word score gives the first pieces that can be completed from the lazy oracle,
// and the optima from A* on it; the counts on canonical states take minutes on the 3-ring, so in
// their share of 20 s they stop (null, and the status says so) and the optimum still comes.
TEST_F(CliTest, ScoreOnTheThreeRingGivesTheFirstPiecesAndOptimaPastItsCountsShare) {
  const fs::path truss = scratch_ / "h3.json";
  ASSERT_EQ(run("generate --hexagon 3 -o " + quoted(truss.string())).exit_code, 0);
  const Result r =
      run("score " + quoted(truss.string()) + " --terms rotation --time-limit 20 --json -");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json c = nlohmann::json::parse(r.out)["candidates"][0];
  EXPECT_EQ(c["status"], "over-time-budget") << c.dump(2);
  EXPECT_EQ(c["stopped_in"], "counts (the backward pass)");
  EXPECT_EQ(c["assemblable"], true);
  EXPECT_GT(c["assemblable_first_pieces"].get<int>(), 0);
  EXPECT_LE(c["assemblable_first_pieces"].get<int>(), c["first_pieces"].get<int>());
  EXPECT_DOUBLE_EQ(c["optimum"]["rotation_deg"].get<double>(), 240.0);
  EXPECT_TRUE(c["score"].is_null());
  EXPECT_TRUE(c["complete_sequences"].is_null());
  EXPECT_TRUE(c["dead_ends"].is_null());
}

TEST_F(CliTest, GreedyDeadEndExitsWithElevenAndItsPlanIsIncomplete) {
  const std::string plan = quoted((scratch_ / "plan.json").string());
  const Result r = run("plan " + quoted((kDataDir / "nasa-102.json").string()) +
                       " --cost rotation --method greedy -o " + plan);
  EXPECT_EQ(r.exit_code, 11) << r.err;
  const Result checked = run("check " + plan);
  expect_one_line_error(checked, 12, "check dead end");
  EXPECT_NE(checked.err.find(": after the last task (step "), std::string::npos) << checked.err;
  // The step after which the truss can no longer be completed, said as the plan file says it;
  // greedy went on a few tasks past it (issue 18: the table gave only the task count).
  const auto file = nlohmann::json::parse(read_text(scratch_ / "plan.json"));
  const int step = file["dead_end_after"].get<int>();
  ASSERT_LT(step, static_cast<int>(file["tasks"].size()));
  // The heading is wrapped at 80 columns; the words are what counts.
  std::string heading = r.out.substr(0, r.out.find("\nstep "));
  for (std::size_t at; (at = heading.find("\n  ")) != std::string::npos;)
    heading.replace(at, 3, " ");
  EXPECT_NE(heading.find("dead end after step " + std::to_string(step) + " (" +
                         std::to_string(file["tasks"].size()) + " tasks)"),
            std::string::npos)
      << heading;
  // The optimal plan's comparison names the same step.
  const Result optimal =
      run("plan " + quoted((kDataDir / "nasa-102.json").string()) + " --cost rotation --json");
  ASSERT_EQ(optimal.exit_code, 0) << optimal.err;
  EXPECT_EQ(nlohmann::json::parse(optimal.out)["greedy"]["dead_end_after"], step);
  const Result table =
      run("plan " + quoted((kDataDir / "nasa-102.json").string()) + " --cost rotation");
  EXPECT_NE(table.out.find("walks into a dead end after step " + std::to_string(step) + " "),
            std::string::npos)
      << table.out;
}

TEST_F(CliTest, DynamicProgrammingCountsItsStatePoseValues) {
  // DP values (state, pose) pairs and generates no nodes: the table says what it counted, the
  // plan file keeps the common keys.
  const std::string hexagon = quoted((kDataDir / "hexagon-1.json").string());
  const Result table = run("plan " + hexagon + " --method dp");
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("search: DP: "), std::string::npos) << table.out;
  EXPECT_NE(table.out.find(" (state, pose) values"), std::string::npos) << table.out;
  EXPECT_EQ(table.out.find("states expanded"), std::string::npos) << table.out;
  const Result json = run("plan " + hexagon + " --method dp --json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const auto stats = nlohmann::json::parse(json.out)["statistics"];
  EXPECT_GT(stats["states_expanded"].get<int>(), 0);
  EXPECT_EQ(stats["states_generated"], 0);
  const Result astar = run("plan " + hexagon + " --method astar");
  EXPECT_NE(astar.out.find("states expanded"), std::string::npos) << astar.out;
}

TEST_F(CliTest, PlanAndCheckRefuseBadArguments) {
  const std::string hexagon = quoted((kDataDir / "hexagon-1.json").string());
  const Result bad_cost = run("plan " + hexagon + " --cost '1*rotaton'");
  expect_one_line_error(bad_cost, 2, "bad cost");
  EXPECT_NE(bad_cost.err.find("unknown term \"rotaton\""), std::string::npos) << bad_cost.err;
  expect_one_line_error(run("plan " + quoted((scratch_ / "absent.json").string())), 3, "absent");
  expect_one_line_error(run("check"), 2, "check without a plan");
  expect_one_line_error(run("check " + quoted((scratch_ / "absent.json").string())), 3, "absent");
  const Result truss = run("check " + hexagon);
  expect_one_line_error(truss, 3, "check of a truss file");
  EXPECT_NE(truss.err.find(": format: expected \"trussplan-plan\", got string \"trussplan-truss\""),
            std::string::npos)
      << truss.err;
  EXPECT_NE(truss.err.find("(a truss file: give it as the FILE argument of plan"),
            std::string::npos)
      << truss.err;
  // A plan file where a truss is read (the likely slip: `draw plan.json`) says what reads it.
  ASSERT_EQ(run("plan " + hexagon + " -q -o " + quoted((scratch_ / "p.json").string())).exit_code,
            0);
  const Result plan_as_truss = run("draw " + quoted((scratch_ / "p.json").string()) + " -o " +
                                   quoted((scratch_ / "p.svg").string()));
  expect_one_line_error(plan_as_truss, 3, "draw of a plan file");
  EXPECT_NE(plan_as_truss.err.find("(a plan file: `trussplan check PLAN` replays it, and draw, "
                                   "resume and serve read it with --plan PLAN)"),
            std::string::npos)
      << plan_as_truss.err;
}

TEST_F(CliTest, ExitCodeTwelveIsDocumented) {
  const Result help = run("--help");
  EXPECT_NE(help.out.find("12  the plan is invalid"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("check"), std::string::npos) << help.out;
}

// --- budgets, interruption, determinism ----------------------------------------------------------

/// A plan run that a budget stopped: what it printed, and its plan file, which `check` accepts.
class StoppedPlanTest : public CliTest {
 protected:
  /// Plans the NASA truss with `args` (-o added), expecting `exit_code` and a partial result with
  /// a plan whose bounds enclose its objective.
  nlohmann::json expect_partial_plan(const std::string& args, int exit_code,
                                     const std::string& why) {
    const std::string file = quoted((scratch_ / "plan.json").string());
    const Result r = run("plan " + quoted((kDataDir / "nasa-102.json").string()) + " " + args +
                         " --quiet -o " + file);
    EXPECT_EQ(r.exit_code, exit_code) << args << "\n" << r.out << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    EXPECT_NE(r.out.find("\nincomplete, " + why + ": the optimum is between "), std::string::npos)
        << r.out;
    const nlohmann::json plan = nlohmann::json::parse(read_text(scratch_ / "plan.json"));
    EXPECT_EQ(plan["status"], "incomplete");
    EXPECT_EQ(plan["tasks"].size(), 37u);
    EXPECT_EQ(plan["upper_bound"], plan["objective"]);
    EXPECT_GE(plan["lower_bound"].get<double>(), 0.0);
    EXPECT_LE(plan["lower_bound"].get<double>(), plan["objective"].get<double>());
    const Result checked = run("check " + file);
    EXPECT_EQ(checked.exit_code, 0) << checked.err;
    EXPECT_EQ(checked.out.rfind("plan OK: an assembly of 37 tasks", 0), 0u) << checked.out;
    return plan;
  }
};

TEST_F(StoppedPlanTest, AStarAtTheTimeLimitReportsItsBestPlanAndLowerBound) {
  // A* on energy alone needs about 0.6 s here (its bound is the weakest of the motion terms),
  // most of it after the first 0.3 s.
  const nlohmann::json plan =
      expect_partial_plan("--cost energy --method astar --time-limit 0.3", 21, "out of time");
  EXPECT_EQ(plan["method"], "astar");
  EXPECT_GT(plan["lower_bound"].get<double>(), 0.0);  // the least f of the open list
}

TEST_F(StoppedPlanTest, AStarPastTheNasaSizeReturnsWithinItsTimeLimit) {
  // On the 5-ring a dive's beam of partial plans takes seconds: one begun near the deadline ran
  // on past it, and this run took 11.9 s. Now a beam stops at the deadline, and the run returns
  // with its best plan. The engine's own time ("run: S s") is checked, not the process's: under
  // the sanitizers, start-up and the exit's leak check add more than a second.
  const std::string file = quoted((scratch_ / "plan.json").string());
  const Result r = run("plan --hexagon 5 --cost translation --time-limit 10 --quiet -o " + file);
  EXPECT_EQ(r.exit_code, 21) << r.out << r.err;
  const std::size_t at = r.out.find("\nrun: ");
  ASSERT_NE(at, std::string::npos) << r.out;
  EXPECT_LT(std::stod(r.out.substr(at + 6)), 10.5) << r.out.substr(at);
  const Result checked = run("check " + file);
  EXPECT_EQ(checked.exit_code, 0) << checked.out << checked.err;
}

TEST_F(StoppedPlanTest, AStarAtTheMemoryBudget) {
  // Its tables start at 3.5 MiB and grow past 4 MiB before the optimum is proven.
  const nlohmann::json plan = expect_partial_plan(
      "--cost translation --method astar --threads 1 --max-memory 3M", 20, "out of memory budget");
  EXPECT_EQ(plan["method"], "astar");
  EXPECT_GT(plan["lower_bound"].get<double>(), 0.0);
}

TEST_F(StoppedPlanTest, DynamicProgrammingAtTheMemoryBudget) {
  // The alive graph fits 50M, the value tables do not: DP stops part way.
  const nlohmann::json plan =
      expect_partial_plan("--cost energy --threads 1 --max-memory 50M", 20, "out of memory budget");
  EXPECT_EQ(plan["method"], "dp");
  EXPECT_GT(plan["statistics"]["states_expanded"].get<std::uint64_t>(), 0u);
}

TEST_F(StoppedPlanTest, DynamicProgrammingAtTheTimeLimit) {
  // Stability: one DP per first piece, minutes in all.
  expect_partial_plan("--cost stability --time-limit 1.5", 21, "out of time");
}

/// Starts `trussplan ARGS` in `directory` (stdout and stderr to files there), sends `signal` after
/// `delay`, and returns the exit status and the seconds from the signal to the exit.
struct Signalled {
  int status = -1;
  double seconds_after_signal = 0.0;
};
Signalled run_and_signal(const fs::path& directory, const std::string& args, int signal,
                         std::chrono::milliseconds delay) {
  const std::string command = "exec " + quoted(TRUSSPLAN_EXE) + " " + args + " >" +
                              quoted((directory / "stdout").string()) + " 2>" +
                              quoted((directory / "stderr").string());
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(directory.c_str()) != 0) ::_exit(127);
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  Signalled out;
  if (pid < 0) return out;
  std::this_thread::sleep_for(delay);
  const auto sent = std::chrono::steady_clock::now();
  ::kill(pid, signal);
  int status = 0;
  ::waitpid(pid, &status, 0);
  out.seconds_after_signal =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  out.status = status;
  return out;
}

class InterruptTest : public CliTest, public testing::WithParamInterface<int> {};

TEST_P(InterruptTest, ALongPlanStopsWithinASecondAndLeavesNoPartialFile) {
  // The stability optimum of the NASA truss takes minutes (one DP per first piece).
  const Signalled r = run_and_signal(
      scratch_,
      "plan " + quoted((kDataDir / "nasa-102.json").string()) + " --cost stability -o out.json",
      GetParam(), std::chrono::milliseconds(1000));
  const std::string out = read_text(scratch_ / "stdout");
  ASSERT_TRUE(WIFEXITED(r.status)) << "killed by signal " << WTERMSIG(r.status);
  EXPECT_EQ(WEXITSTATUS(r.status), 22) << out << read_text(scratch_ / "stderr");
  EXPECT_LT(r.seconds_after_signal, 1.0);
  EXPECT_NE(out.find("interrupted"), std::string::npos) << out;
  // Nothing but the finished plan file (if the run got as far as a plan) and the two logs.
  for (const auto& entry : fs::directory_iterator(scratch_)) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name == "out.json" || name == "stdout" || name == "stderr") << name;
  }
  if (fs::exists(scratch_ / "out.json")) {
    EXPECT_NE(out.find("\nincomplete, interrupted: the optimum is between "), std::string::npos)
        << out;
    const nlohmann::json plan = nlohmann::json::parse(read_text(scratch_ / "out.json"));
    EXPECT_EQ(plan["status"], "incomplete");
    const Result checked = run("check " + quoted((scratch_ / "out.json").string()));
    EXPECT_EQ(checked.exit_code, 0) << checked.err;
  }
}

INSTANTIATE_TEST_SUITE_P(Signals, InterruptTest, testing::Values(SIGINT, SIGTERM),
                         [](const testing::TestParamInfo<int>& info) {
                           return std::string(info.param == SIGINT ? "SIGINT" : "SIGTERM");
                         });

TEST_F(CliTest, PlanFilesAreByteIdenticalAcrossRunsAndThreadCounts) {
  struct Case {
    std::string file;
    std::string args;
  };
  const std::vector<Case> cases = {
      {"nasa-102.json", "--cost rotation"},                    // A*, with the greedy comparison
      {"nasa-102.json", "--cost '1*rotation+0.5*time'"},       // DP on a weighted sum
      {"nasa-102.json", "--cost energy --method greedy"},      // greedy
      {"hexagon-1.json", "--cost stability"},                  // one DP per first piece
      {"rhombus-3x3.json", "--cost translation --method dp"},  // DP, the reference rhombus
  };
  for (const Case& c : cases) {
    const std::string base = "plan " + quoted((kDataDir / c.file).string()) + " " + c.args + " -q";
    std::vector<std::string> texts;
    for (const std::string threads : {"1", "1", "2", "0"}) {
      const fs::path file = scratch_ / ("plan-" + std::to_string(texts.size()) + ".json");
      const Result r = run(base + " --threads " + threads + " -o " + quoted(file.string()));
      ASSERT_EQ(r.exit_code, 0) << base << "\n" << r.err;
      texts.push_back(read_text(file));
      ASSERT_FALSE(texts.back().empty());
    }
    for (std::size_t k = 1; k < texts.size(); ++k) {
      EXPECT_EQ(texts[k], texts[0]) << base << ": run " << k << " differs";
    }
    // --json prints the same document.
    const Result printed = run(base + " --json");
    EXPECT_EQ(printed.out, texts[0]) << base;
  }
}

TEST_F(CliTest, EnumerateJsonCountsAreIdenticalAcrossThreadCounts) {
  // The counts are determined by the input; "seconds" and the memory fields are measurements of
  // the run (docs/reliability.md) and are left out of the comparison.
  std::vector<nlohmann::json> reports;
  for (const std::string threads : {"1", "2"}) {
    // 60545 reachable states: enough for the layers to be split among threads.
    const Result r = run("enumerate --json --quiet --parallelogram 4x4 --threads " + threads);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    nlohmann::json j = nlohmann::json::parse(r.out);
    for (const char* measured : {"seconds", "peak_resident_bytes", "engine_peak_bytes"}) {
      EXPECT_TRUE(j.contains(measured)) << measured;
      j.erase(measured);
    }
    reports.push_back(j);
  }
  EXPECT_EQ(reports[0].dump(2), reports[1].dump(2));
}

}  // namespace

namespace trussplan {
namespace {

/// Disassembly, repair and resumption through the command, each plan replayed by `check`.
class RestructureCliTest : public CliTest {
 protected:
  std::string data(const std::string& name) const { return quoted((kDataDir / name).string()); }
  std::string scratch(const std::string& name) const { return quoted((scratch_ / name).string()); }
  void expect_checked(const std::string& file, const std::string& kind) const {
    const Result checked = run("check " + scratch(file));
    EXPECT_EQ(checked.exit_code, 0) << checked.err;
    EXPECT_EQ(checked.out.rfind("plan OK: a " + kind + " of ", 0), 0u) << checked.out;
  }
};

TEST_F(RestructureCliTest, AResumptionThroughAMechanismIsAPlanAtInfiniteCost) {
  // Held by its tetrahedron-up, the 1-ring hexagon is a mechanism once complete, so every
  // completion passes through one: a feasible plan (exit 0) whose stability objective is
  // +infinity, not "infeasible" (exit 10, before issue 18). Check accepts it and names the step.
  const Result r =
      run("resume " + data("hexagon-1.json") +
          " --installed -2,0:P12 0,0:T --fixture 0,0:T --cost stability -o " + scratch("m.json"));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("objective (stability): +infinity: the plan leaves a mechanism"),
            std::string::npos)
      << r.out;
  const auto plan = nlohmann::ordered_json::parse(read_text(scratch_ / "m.json"));
  EXPECT_EQ(plan["status"], "optimal");
  EXPECT_TRUE(plan["objective"].is_null());
  const std::string last = std::to_string(plan["tasks"].size());
  EXPECT_NE(r.out.find("step " + last + " leaves a mechanism"), std::string::npos) << r.out;
  expect_checked("m.json", "resume plan");
  const Result checked = run("check " + scratch("m.json"));
  EXPECT_NE(checked.out.find("step " + last + " leaves a mechanism"), std::string::npos)
      << checked.out;
  const Result json = run("check " + scratch("m.json") + " --json");
  EXPECT_EQ(nlohmann::ordered_json::parse(json.out)["mechanism_steps"].back(),
            plan["tasks"].size());
}

TEST_F(RestructureCliTest, DisassemblyRemovesEveryPieceTheFixtureLast) {
  const Result r = run("disassemble " + data("rhombus-3x3.json") +
                       " --fixture 4,4:P2 --cost translation -o " + scratch("d.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto plan = nlohmann::ordered_json::parse(read_text(scratch_ / "d.json"));
  EXPECT_EQ(plan["kind"], "disassembly");
  EXPECT_EQ(plan["fixture"], "P2(4,4)");
  ASSERT_EQ(plan["tasks"].size(), 9u);
  EXPECT_EQ(plan["tasks"][8]["piece"], "P2(4,4)");
  for (const auto& task : plan["tasks"])
    EXPECT_EQ(task["action"], "remove");
  expect_checked("d.json", "disassembly");
  // A tetrahedron cannot hold the truss.
  expect_one_line_error(run("disassemble " + data("rhombus-3x3.json") + " --fixture 3,3:T"), 2,
                        "tetrahedron fixture");
}

TEST_F(RestructureCliTest, AStoppedRepairStillWritesItsPlanFile) {
  // A repair stopped by its time limit printed its plan but ignored -o.
  const Result r = run("repair --hexagon 4 --strut 100 --cost translation --time-limit 1 -q -o " +
                       scratch("r.json"));
  ASSERT_EQ(r.exit_code, 21) << r.err;
  const auto plan = nlohmann::json::parse(read_text(scratch_ / "r.json"));
  EXPECT_EQ(plan["status"], "incomplete");
  EXPECT_LE(plan["lower_bound"].get<double>(), plan["upper_bound"].get<double>());
  expect_checked("r.json", "repair");
}

TEST_F(RestructureCliTest, ARepairWhoseTeardownStopsStillReportsItsBounds) {
  const std::string repair = "repair " + data("nasa-102.json") + " --strut 17 --cost rotation -q";
  const Result whole = run(repair + " --json");
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const double teardown = nlohmann::json::parse(whole.out)["teardown"]["objective"];
  // The repair fits 20M, the teardown and rebuild it is compared with does not (where it stops
  // depends on the resident memory, larger under a sanitizer).
  const Result r = run(repair + " --max-memory 20M -o " + scratch("r.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto plan = nlohmann::ordered_json::parse(read_text(scratch_ / "r.json"));
  EXPECT_EQ(plan["status"], "optimal");
  EXPECT_EQ(plan["objective"], 0.0);  // so the saving's range is the teardown's
  const nlohmann::ordered_json& stopped = plan["teardown"];
  EXPECT_EQ(stopped["stopped"], "out of memory budget");
  const double lower = stopped["lower_bound"];
  const double upper = stopped["upper_bound"];
  EXPECT_LE(lower, teardown);
  EXPECT_GE(upper, teardown);
  std::ostringstream line;
  line << "the teardown and rebuild to compare with was stopped (out of memory budget): it\n"
       << "  costs between " << lower << " and " << upper << ", so the repair saves between "
       << lower << " and " << upper << "\n";
  EXPECT_NE(r.out.find(line.str()), std::string::npos) << r.out;
  expect_checked("r.json", "repair");
}

TEST_F(RestructureCliTest, RepairNamesTheStrutByIdOrNodesAndReportsItsPhases) {
  const Result by_nodes =
      run("repair " + data("rhombus-3x3.json") + " --strut 3,3-5,3 --json -o " + scratch("r.json"));
  ASSERT_EQ(by_nodes.exit_code, 0) << by_nodes.err;
  const auto plan = nlohmann::ordered_json::parse(by_nodes.out);
  EXPECT_EQ(plan["kind"], "repair");
  const int strut = plan["replacement"]["strut"];
  const int removed = plan["phases"]["pieces_removed"];
  EXPECT_GE(removed, 1);
  EXPECT_EQ(plan["replacement"]["after_step"], removed);
  EXPECT_GE(plan["teardown"]["saving"].get<double>(), 0.0);
  expect_checked("r.json", "repair");
  const Result by_id =
      run("repair " + data("rhombus-3x3.json") + " --strut " + std::to_string(strut) + " --json");
  ASSERT_EQ(by_id.exit_code, 0) << by_id.err;
  EXPECT_EQ(nlohmann::ordered_json::parse(by_id.out)["objective"], plan["objective"]);

  expect_one_line_error(run("repair " + data("hexagon-1.json") + " --strut 24"), 2, "id");
  expect_one_line_error(run("repair " + data("hexagon-1.json") + " --strut 0,0-6,6"), 2, "nodes");
  expect_one_line_error(run("repair " + data("hexagon-1.json")), 2, "no strut");
}

TEST_F(RestructureCliTest, SurveyListsEveryStrutWorstFirst) {
  const Result r = run("repair " + data("rhombus-3x3.json") +
                       " --all-struts --cost translation -o " + scratch("survey.csv") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto survey = nlohmann::ordered_json::parse(r.out);
  ASSERT_EQ(survey["repairs"].size(), 31u);
  for (std::size_t k = 1; k < survey["repairs"].size(); ++k) {
    EXPECT_GE(survey["repairs"][k - 1]["cost"].get<double>(),
              survey["repairs"][k]["cost"].get<double>());
  }
  const std::string csv = read_text(scratch_ / "survey.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 32);
  // The worst repair, planned alone, costs what the survey says.
  const int worst = survey["repairs"][0]["strut"];
  const Result alone = run("repair " + data("rhombus-3x3.json") + " --cost translation --strut " +
                           std::to_string(worst) + " --json");
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  EXPECT_NEAR(nlohmann::ordered_json::parse(alone.out)["objective"].get<double>(),
              survey["repairs"][0]["cost"].get<double>(), 1e-9);
}

// The first 8 tasks of the NASA truss's translation optimum can be completed (the plan does), but
// under rotation taking two pieces off first is cheaper: the report says so, not "a dead end".
TEST_F(RestructureCliTest, AResumptionThatTakesPiecesOffACompletableStateSaysWhy) {
  ASSERT_EQ(run("plan " + data("nasa-102.json") + " --cost translation -q -o " + scratch("t.json"))
                .exit_code,
            0);
  const Result r = run("resume --plan " + scratch("t.json") + " --steps 8 --cost rotation -q -o " +
                       scratch("r.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("(8 pieces installed) can be completed, but taking 2 off first is cheaper"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("dead end"), std::string::npos) << r.out;
  expect_checked("r.json", "resume plan");
}

TEST_F(RestructureCliTest, ResumptionRecognisesADeadEndAndEscapesIt) {
  // Both pentahedra beside the lone tetrahedron-up leave no way to attach the rest.
  {
    std::ofstream out(scratch_ / "state.json");
    out << "{\"format\": \"trussplan-state\", \"version\": 1, \"installed\": [\"P12(-2,0)\", "
           "\"Tv(-1,-1)\", \"Tv(-1,1)\", \"T^(0,0)\", \"P4(1,-1)\"]}";
  }
  const Result completable = run("resume " + data("hexagon-1.json") + " --state " +
                                 scratch("state.json") + " -o " + scratch("c.json"));
  ASSERT_EQ(completable.exit_code, 0) << completable.err;
  expect_checked("c.json", "resume plan");

  // A dead end of the rhombus: the half octahedron P6 leaves Tv(5,5)'s only face-holder unable
  // to take it; the cheapest escape takes one piece off.
  const Result dead =
      run("resume " + data("rhombus-3x3.json") +
          " --installed 1,3:P12 2,2:T 2,4:T 3,3:T 4,2:P4 4,4:P6 5,3:T -o " + scratch("e.json"));
  ASSERT_EQ(dead.exit_code, 0) << dead.err;
  EXPECT_NE(dead.out.find("is a dead end: the cheapest escape takes 1 off first"),
            std::string::npos)
      << dead.out;
  expect_checked("e.json", "resume plan");
  const auto plan = nlohmann::ordered_json::parse(read_text(scratch_ / "e.json"));
  EXPECT_EQ(plan["tasks"][0]["action"], "remove");
  EXPECT_EQ(plan["fixture"], "P12(1,3)");

  // A plan resumed part-way: the rest of the optimal plan costs what it did.
  ASSERT_EQ(run("plan " + data("hexagon-1.json") + " -o " + scratch("p.json")).exit_code, 0);
  const Result rest = run("resume --plan " + scratch("p.json") + " --steps 3 --json");
  ASSERT_EQ(rest.exit_code, 0) << rest.err;
  const auto full = nlohmann::ordered_json::parse(read_text(scratch_ / "p.json"));
  double tail = 0.0;
  for (std::size_t k = 3; k < full["tasks"].size(); ++k)
    tail += full["tasks"][k]["costs"]["rotation"].get<double>();
  EXPECT_NEAR(nlohmann::ordered_json::parse(rest.out)["objective"].get<double>(), tail, 1e-9);

  // Bad states are input errors naming the file and the item.
  {
    std::ofstream out(scratch_ / "bad.json");
    out << "{\"format\": \"trussplan-state\", \"version\": 1, \"installed\": [\"T^(0,0)\", "
           "\"X(9,9)\"]}";
  }
  const Result bad = run("resume " + data("hexagon-1.json") + " --state " + scratch("bad.json"));
  expect_one_line_error(bad, 3, "bad state");
  EXPECT_NE(bad.err.find("installed[1]"), std::string::npos) << bad.err;
  expect_one_line_error(run("resume " + data("hexagon-1.json")), 2, "no state");
}

}  // namespace
}  // namespace trussplan

namespace trussplan {
namespace {

TEST_F(CliTest, RepairSurveyStopsAtTheTimeLimitWithWhatItHas) {
  const Result r = run("repair " + quoted((kDataDir / "nasa-102.json").string()) +
                       " --all-struts --cost translation --time-limit 1 --threads 1");
  EXPECT_EQ(r.exit_code, 21) << r.err;
  EXPECT_NE(r.out.find("stopped after"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("out of time"), std::string::npos) << r.out;
}

// ---------------------------------------------------------------------------------------------
// The rule kernels of every instruction set give the same answers.

TEST_F(CliTest, EveryRuleKernelGivesTheSamePlanFileAndCounts) {
  // It runs every kernel itself: once is enough.
  if (std::getenv("TRUSSPLAN_KERNEL") != nullptr) GTEST_SKIP() << "compares every kernel itself";
  std::vector<std::string> runnable;
  for (const char* kernel : {"baseline", "avx2", "avx512"}) {
    const Result version = run_command(
        std::string("TRUSSPLAN_KERNEL=") + kernel + " " + quoted(TRUSSPLAN_EXE) + " --version",
        scratch_ / "stderr");
    if (version.exit_code != 0) {
      EXPECT_NE(version.err.find("cannot run that kernel"), std::string::npos) << version.err;
      continue;
    }
    EXPECT_NE(version.out.find(std::string("rule kernel ") + kernel + " (forced"),
              std::string::npos)
        << version.out;
    runnable.push_back(kernel);
  }
  ASSERT_FALSE(runnable.empty());
  EXPECT_EQ(runnable.front(), "baseline");
  const auto under = [&](const std::string& kernel, const std::string& args) {
    return run_command("TRUSSPLAN_KERNEL=" + kernel + " " + quoted(TRUSSPLAN_EXE) + " " + args,
                       scratch_ / "stderr");
  };
  const std::string nasa = quoted((kDataDir / "nasa-102.json").string());
  for (const char* args :
       {"plan --cost rotation --json", "plan --cost translation --json",
        "plan --cost time --method dp --json", "plan --hexagon 3 --cost rotation --json"}) {
    std::string first;
    for (const std::string& kernel : runnable) {
      const std::string command =
          std::string(args) +
          (std::string(args).find("--hexagon") == std::string::npos ? " " + nasa : std::string());
      const Result r = under(kernel, command + " -q");
      ASSERT_EQ(r.exit_code, 0) << kernel << ": " << args << "\n" << r.err;
      // The file names the kernel that wrote it; everything else is the same bytes.
      const std::string named = "\"kernel\": \"" + kernel + "\"";
      std::string text = r.out;
      const std::size_t at = text.find(named);
      ASSERT_NE(at, std::string::npos) << text;
      text.erase(at, named.size());
      if (first.empty()) {
        first = text;
      } else {
        EXPECT_EQ(text, first) << kernel << ": " << args;
      }
    }
  }
  std::string counts;
  for (const std::string& kernel : runnable) {
    nlohmann::json j = nlohmann::json::parse(under(kernel, "enumerate --json -q " + nasa).out);
    EXPECT_EQ(j["kernel"], kernel);
    for (const char* varying : {"kernel", "seconds", "peak_resident_bytes", "engine_peak_bytes"})
      j.erase(varying);
    if (counts.empty()) {
      counts = j.dump();
    } else {
      EXPECT_EQ(j.dump(), counts) << kernel;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// trussplan interactive, driven through a pipe as a person would type.

class InteractiveCliTest : public CliTest {
 protected:
  Result session(const std::string& input, const std::string& args = "--hexagon 1") const {
    return trussplan::test::run_command(
        "printf '%s' " + quoted(input) + " | " + quoted(TRUSSPLAN_EXE) + " interactive " + args,
        scratch_ / "stderr");
  }
  std::string path(const std::string& name) const { return (scratch_ / name).string(); }
};

// Past one state word the first menu under translation is a search per orbit of first tasks;
// out of time, the session says so and what else to run.
// Past one state word each answer's searches get --time-limit anew (a session used to end when
// its one deadline passed), and options they could not prove show the best completion found and
// the proven least cost to go. Following the best completion gives a whole plan that `check`
// accepts, saved as feasible: its optimum is not proven.
TEST_F(InteractiveCliTest, OnTheThreeRingEachAnswerGetsTheTimeLimitAndShowsProvenBounds) {
  const Result r = session("1\no\ns " + path("plan.json") + "\nq\n",
                           "--hexagon 3 --cost translation --menu 3 --time-limit 2");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("the best plan found costs"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("at least"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("   #  next task                             now   at least      to go"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("after 1 of 91 tasks"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("after 91 of 91 tasks"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("saved 91 tasks (feasible)"), std::string::npos) << r.out;
  const Result check = run("check " + quoted(path("plan.json")));
  EXPECT_EQ(check.exit_code, 0) << check.err << check.out;
}

TEST_F(InteractiveCliTest, FollowingTheOptimumGivesTheReferencePlanAndACheckedFile) {
  const Result r = session("1\nd " + path("state.svg") + "\no\ns " + path("plan.json") + "\nq\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("drew the state after 1 task to"), std::string::npos) << r.out;
  const std::string svg = read_text(path("state.svg"));
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("clearance"), std::string::npos);
  EXPECT_NE(r.out.find("the optimum is 240 deg"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("complete: 240 deg in all"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("saved 7 tasks (optimal)"), std::string::npos) << r.out;
  const Result check = run("check " + quoted(path("plan.json")));
  EXPECT_EQ(check.exit_code, 0) << check.err;
  EXPECT_NE(check.out.find("rotation 240 deg"), std::string::npos) << check.out;
}

// Past one state word each cost-to-go is a search (the 3-ring's completable states do not fit;
// before, the session stopped while enumerating them): the first menu and the next, under
// rotation, with the proven optimum.
TEST_F(InteractiveCliTest, TheThreeRingsMenusComeFromSearches) {
  const Result r = session("1\n1\ns " + path("partial.json") + "\nq\n",
                           "--hexagon 3 --cost rotation --menu 3 --time-limit 60");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("after 0 of 91 tasks: spent 0 deg, optimal cost to go 240 deg"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("after 2 of 91 tasks: spent 0 deg, optimal cost to go 240 deg"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("saved 2 tasks (partial)"), std::string::npos) << r.out;
  EXPECT_EQ(run("resume --plan " + quoted(path("partial.json")) + " --cost rotation -q").exit_code,
            0);
}

TEST_F(InteractiveCliTest, EnterTakesTheSystemsChoiceAndTheMenuShowsTheCostToGo) {
  // Seven Enters: the system's choice each time, which follows the optimum.
  const Result r = session("\n\n\n\n\n\n\ns " + path("plan.json") + "\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("after 0 of 7 tasks: spent 0 deg, optimal cost to go 240 deg"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("complete: 240 deg in all; the optimum is 240 deg (+0.0%)"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(run("check " + quoted(path("plan.json"))).exit_code, 0);
}

TEST_F(InteractiveCliTest, ADeadEndIsMarkedAndUndone) {
  // The empty state's menu: the three pentahedra, then the lone tetrahedra, all dead ends.
  const Result r =
      session("4\ns " + path("dead.json") + "\nu\n1\ns " + path("partial.json") + "\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("   4  Tv(-1,-1) tetrahedron from 12"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("dead end"), std::string::npos);
  EXPECT_NE(r.out.find("step 1: Tv(-1,-1) tetrahedron from 12 (a dead end"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("optimal cost to go - (a dead end)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("undid 1 task"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("saved 1 task (partial)"), std::string::npos) << r.out;
  // Both partial plans replay; the one that can still be completed resumes to the optimum.
  for (const char* name : {"dead.json", "partial.json"}) {
    const Result check = run("check " + quoted(path(name)));
    EXPECT_EQ(check.exit_code, 0) << name << ": " << check.err;
  }
  const Result resumed = run("resume --plan " + quoted(path("partial.json")));
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("objective (rotation): 240"), std::string::npos) << resumed.out;
  const Result stuck = run("resume --plan " + quoted(path("dead.json")));
  EXPECT_EQ(stuck.exit_code, 10) << stuck.out;
  // The model lets the fixture come off as the last piece (docs/plan-format.md, `fixture`), and
  // the planner tries that too: the lone tetrahedron is no fixture a rebuild can start from.
  EXPECT_NE(stuck.out.find("comes off only as the last piece, and a rebuild starts with it"),
            std::string::npos)
      << stuck.out;
}

TEST_F(InteractiveCliTest, APartialPlanIsStillCheckedTaskByTask) {
  const Result r = session("1\n1\ns " + path("partial.json") + "\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::ordered_json plan = nlohmann::ordered_json::parse(read_text(path("partial.json")));
  ASSERT_EQ(plan["status"], "partial");
  ASSERT_EQ(plan["tasks"].size(), 2u);
  nlohmann::ordered_json again = plan["tasks"][1];
  again["step"] = 3;
  plan["tasks"].push_back(again);
  std::ofstream(path("twice.json")) << plan.dump(2);
  const Result check = run("check " + quoted(path("twice.json")));
  EXPECT_EQ(check.exit_code, 12) << check.out << check.err;
  EXPECT_NE(check.err.find("step 3"), std::string::npos) << check.err;
}

TEST_F(InteractiveCliTest, BadCommandsAreAnsweredAndTheSessionGoesOn) {
  const Result r = session("xyz\n99\nu\nu lots\ns\ns /nonexistent/dir/plan.json\no\n");
  // The session goes on, but the save that failed shows in the exit code.
  ASSERT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.out.find("unknown command \"xyz\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no option 99: choose 1 to 27"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("nothing to undo"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("u: \"lots\" is not a number of tasks"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("s: name the file"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("error: /nonexistent/dir/plan.json: cannot write"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("complete: 240 deg in all"), std::string::npos) << r.out;
}

// A step between two poses at one lab point moves by rounding alone; the menu and the header say
// 0 m, not 2.22045e-16 m.
TEST_F(InteractiveCliTest, AMoveByRoundingAloneShowsAsZero) {
  const Result r = session("\n\n\nq\n", "--hexagon 1 --cost translation");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("after 2 of 7 tasks: spent 0 m"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("e-16"), std::string::npos) << r.out;
}

TEST_F(InteractiveCliTest, AWeightedCostRanksByItsOwnOptimum) {
  const Result plan = run("plan --hexagon 1 --cost \"rotation+10*translation\" --json");
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  const double optimum = nlohmann::json::parse(plan.out)["objective"].get<double>();
  const Result r = session("o\n", "--hexagon 1 --cost \"rotation+10*translation\"");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  char expected[64];
  std::snprintf(expected, sizeof expected, "the optimum is %.6g\n", optimum);
  EXPECT_NE(r.out.find(expected), std::string::npos) << expected << r.out;
  std::snprintf(expected, sizeof expected, "complete: %.6g in all", optimum);
  EXPECT_NE(r.out.find(expected), std::string::npos) << expected << r.out;
}

}  // namespace
}  // namespace trussplan
