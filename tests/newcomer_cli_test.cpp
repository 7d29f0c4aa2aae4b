// What a new user met in every command, end to end: counts, messages, option checks, stdout as
// "-", text that fits 80 columns, and the interactive session's stops and saves.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "test_files.hpp"

namespace {

using trussplan::test::quoted;
using trussplan::test::read_text;

class NewcomerTest : public trussplan::test::CommandLineTest {
 protected:
  /// Exit code 2 and one line on stderr that holds `expected`.
  void expect_usage_error(const std::string& args, const std::string& expected) const {
    const Result r = run(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
  }
  Result session(const std::string& input, const std::string& args) const {
    // In the scratch directory, where a relative file name of `s` or `d` lands.
    return trussplan::test::run_command("cd " + quoted(scratch_.string()) + " && printf '%s' " +
                                            quoted(input) + " | " + quoted(TRUSSPLAN_EXE) +
                                            " interactive " + args,
                                        scratch_ / "stderr");
  }
  static std::size_t widest_line(const std::string& text) {
    std::istringstream lines(text);
    std::size_t widest = 0;
    for (std::string line; std::getline(lines, line);) {
      // Columns, not bytes: the degree sign is two bytes of UTF-8.
      std::size_t columns = 0;
      for (unsigned char c : line)
        columns += (c & 0xC0) != 0x80 ? 1 : 0;
      widest = std::max(widest, columns);
    }
    return widest;
  }
};

TEST_F(NewcomerTest, InteractiveCountsTasksNotPieces) {
  // The rhombus has 9 tasks (13 pieces, counting an octahedron's six halves); the NASA truss 37.
  const Result rhombus = session("o\nq\n", data("rhombus-3x3.json"));
  ASSERT_EQ(rhombus.exit_code, 0) << rhombus.err;
  EXPECT_NE(rhombus.out.find("rhombus"), std::string::npos);
  EXPECT_NE(rhombus.out.find(": 9 tasks;"), std::string::npos) << rhombus.out;
  EXPECT_NE(rhombus.out.find("after 9 of 9 tasks"), std::string::npos) << rhombus.out;
  const Result nasa = session("q\n", data("nasa-102.json"));
  EXPECT_NE(nasa.out.find("after 0 of 37 tasks"), std::string::npos) << nasa.out;
}

TEST_F(NewcomerTest, InteractiveStopsAtOnceOnASignalAndSavesWhatItWasAskedTo) {
  for (const int signal : {SIGINT, SIGTERM}) {
    const std::string fifo = (scratch_ / "input").string();
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const std::string saved = (scratch_ / "kept.json").string();
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      const std::string out = (scratch_ / "out").string();
      ::execl("/bin/sh", "sh", "-c",
              ("exec " + quoted(TRUSSPLAN_EXE) + " interactive --hexagon 1 -o " + quoted(saved) +
               " <" + quoted(fifo) + " >" + quoted(out) + " 2>&1")
                  .c_str(),
              static_cast<char*>(nullptr));
      ::_exit(127);
    }
    {
      // A person who typed one choice and waits at the prompt: the input stays open.
      std::ofstream input(fifo);
      input << "1\n" << std::flush;
      std::this_thread::sleep_for(std::chrono::milliseconds(700));
      const auto sent = std::chrono::steady_clock::now();
      ::kill(child, signal);
      int status = 0;
      ::waitpid(child, &status, 0);
      const double waited =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
      EXPECT_LT(waited, 1.0) << "signal " << signal;
      EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 22) << read_text(scratch_ / "out");
    }
    const std::string out = read_text(scratch_ / "out");
    EXPECT_NE(out.find("interrupted after 1 task"), std::string::npos) << out;
    EXPECT_NE(out.find("saved 1 task (partial) to"), std::string::npos) << out;
    const Result check = run("check " + quoted(saved));
    EXPECT_EQ(check.exit_code, 0) << check.err;
    std::filesystem::remove(fifo);
  }
}

TEST_F(NewcomerTest, InteractiveFailedSaveShowsInTheExitCode) {
  const Result r = session("s /nonexistent/dir/plan.json\nq\n", "--hexagon 1");
  EXPECT_EQ(r.exit_code, 4) << r.out;
  EXPECT_NE(r.out.find("error: /nonexistent/dir/plan.json: cannot write"), std::string::npos);
}

TEST_F(NewcomerTest, InteractiveFitsEightyColumnsAndKeepsItsGridColumns) {
  const Result r = session("\n\nd s.svg\nq\n", data("nasa-102.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_LE(widest_line(r.out), 80u) << r.out;
  // Every screen's grid header is the same line, so columns never move between screens.
  std::vector<std::string> headers;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("i\\j", 0) == 0) headers.push_back(line);
  ASSERT_GE(headers.size(), 3u);
  for (const std::string& h : headers)
    EXPECT_EQ(h, headers.front());
  // A unit's symbol stays in its column whatever number its cell shows: the octahedron at
  // (-2,2) on each screen's line -2.
  std::vector<std::size_t> columns;
  std::istringstream again(r.out);
  for (std::string line; std::getline(again, line);)
    if (line.rfind(" -2 ", 0) == 0) columns.push_back(line.rfind('O'));
  ASSERT_GE(columns.size(), 3u);
  for (std::size_t c : columns)
    EXPECT_EQ(c, columns.front()) << r.out;
}

TEST_F(NewcomerTest, PlanTableFitsEightyColumnsAndShowsEveryTermPerStep) {
  const Result r = run("plan -q " + data("nasa-102.json") + " --cost energy");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_LE(widest_line(r.out), 80u) << r.out;
  EXPECT_NE(r.out.find("P12a/1-8"), std::string::npos) << r.out;  // 8 struts in one short field
  for (const char* column : {"rotation", "translation", "time", "energy", "stability"})
    EXPECT_NE(r.out.find(column), std::string::npos) << column;
  EXPECT_NE(r.out.find(" J "), std::string::npos) << r.out;     // energy per step
  EXPECT_NE(r.out.find("e-06 m"), std::string::npos) << r.out;  // stability per step
  EXPECT_NE(r.out.find("step 1 pays nothing: the robot starts at its pose"), std::string::npos);
}

TEST_F(NewcomerTest, RepairTableNamesTheMechanismAndTheFreeFirstRemoval) {
  const Result r = run("repair " + data("hexagon-1.json") + " --strut 10");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("step 4 leaves a mechanism"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mechanism\n"), std::string::npos) << r.out;  // in the step's own row
  EXPECT_NE(r.out.find("stability +infinity (a mechanism)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("step 1 pays nothing, though it is a removal"), std::string::npos);
  EXPECT_NE(r.out.find("removal 0 (the first\n  removal pays nothing)"), std::string::npos)
      << r.out;
  EXPECT_LE(widest_line(r.out.substr(0, r.out.find("repair of strut"))), 80u) << r.out;
}

TEST_F(NewcomerTest, SmallValuesKeepTheirDigitsAndNoiseIsZero) {
  const Result stability = run("plan " + data("hexagon-1.json") + " --cost stability");
  ASSERT_EQ(stability.exit_code, 0) << stability.err;
  EXPECT_NE(stability.out.find("objective (stability): 6.15387e-05"), std::string::npos)
      << stability.out;
  EXPECT_EQ(stability.out.find("0.000000"), std::string::npos) << stability.out;
  // A resumed plan whose translation is a sum with rounding noise prints that zero as 0.
  const std::string plan = path("p.json");
  ASSERT_EQ(run("plan -q " + data("hexagon-1.json") + " -o " + plan).exit_code, 0);
  const Result resumed = run("resume --plan " + plan + " --steps 7");
  EXPECT_EQ(resumed.out.find("e-1"), std::string::npos) << resumed.out;
}

TEST_F(NewcomerTest, BadValuesAreRefusedWithMessagesAPersonCanRead) {
  const std::string plan = path("p.json");
  ASSERT_EQ(run("plan -q " + data("hexagon-1.json") + " -o " + plan).exit_code, 0);
  expect_usage_error("resume --plan " + plan + " --steps -1",
                     "--steps: -1 is not a count: give a whole number, 0 or more");
  expect_usage_error("draw --plan " + plan + " --steps -5 -o " + path("x.png"),
                     "--steps: -5 is not a count");
  expect_usage_error("plan --hexagon 1 --time-limit nan", "--time-limit: nan is not a number");
  expect_usage_error("plan --hexagon 1 --time-limit -1", "-1 is negative: give seconds, 0 or more");
  expect_usage_error("plan --hexagon 1 --max-memory 999999999T",
                     "--max-memory 999999999T: too large: at most");
  expect_usage_error("plan --hexagon 1 --max-memory 9X", "unknown unit \"X\"");
  for (const char* size : {"512M", "512MB", "512MiB", "512mb", "0.5G", "0.5GB", "536870912"}) {
    const Result r = run(std::string("plan -q --hexagon 1 --max-memory ") + size);
    EXPECT_EQ(r.exit_code, 0) << size << ": " << r.err;
  }
  expect_usage_error("plan --hexagon 1 -o ''", "--output: an empty name");
  expect_usage_error("score --hexagon 1 --csv ''", "an empty name");
  // The help pointed to is the subcommand's own.
  expect_usage_error("generate --hexagon 1", "(see trussplan generate --help)");
  expect_usage_error("score hexagn:2", "\"hexagn\" is not a family");
  expect_usage_error("plan --hexagon 2 --first=-2,0:P12@10",
                     "\"@10\" is an approach hour, which --first does not take");
}

TEST_F(NewcomerTest, DashMeansStandardOutputEverywhere) {
  const Result plan = run("plan -q --hexagon 1 -o -");
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  EXPECT_EQ(nlohmann::json::parse(plan.out)["status"], "optimal");
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::current_path() / "-"));
  const Result truss = run("generate --hexagon 1 -o -");
  ASSERT_EQ(truss.exit_code, 0) << truss.err;
  EXPECT_EQ(nlohmann::json::parse(truss.out)["format"], "trussplan-truss");
  const Result repair = run("repair -q --hexagon 1 --strut 10 -o -");
  ASSERT_EQ(repair.exit_code, 0) << repair.err;
  EXPECT_EQ(nlohmann::json::parse(repair.out)["kind"], "repair");
  const Result svg = run("draw --hexagon 1 --format svg -o -");
  ASSERT_EQ(svg.exit_code, 0) << svg.err;
  EXPECT_EQ(svg.out.rfind("<?xml", 0), 0u) << svg.out.substr(0, 80);
}

TEST_F(NewcomerTest, InfeasibleFromAFirstPieceSaysSoAndPrintsNoEmptyTable) {
  const Result r = run("plan " + data("hexagon-1.json") + " --first 0,0:T");
  EXPECT_EQ(r.exit_code, 10) << r.err;
  EXPECT_NE(r.out.find("no complete assembly starts with T^(0,0)"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("totals:"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("step  action"), std::string::npos) << r.out;
  const Result strip = run("plan " + data("strip-2x8.json"));
  EXPECT_EQ(strip.exit_code, 10);
  EXPECT_NE(strip.out.find("no complete assembly exists, from any first piece"), std::string::npos)
      << strip.out;
}

TEST_F(NewcomerTest, TheStripsAreLabelledForWhatTheyAre) {
  const Result infeasible = run("info " + data("strip-2x8.json"));
  EXPECT_NE(infeasible.out.find("cannot be assembled"), std::string::npos) << infeasible.out;
  const Result feasible = run("plan -q " + data("strip-3x8.json"));
  EXPECT_EQ(feasible.exit_code, 0) << feasible.out;
  const std::string readme = read_text(trussplan::test::kDataDir.parent_path() / "README.md");
  EXPECT_NE(readme.find("`data/strip-2x8.json` | The infeasible example"), std::string::npos);
}

TEST_F(NewcomerTest, CheckSaysWhetherThePlanIsCompletePartialOrADeadEnd) {
  ASSERT_EQ(session("4\ns " + (scratch_ / "dead.json").string() + "\nu\n1\ns " +
                        (scratch_ / "partial.json").string() + "\no\ns " +
                        (scratch_ / "whole.json").string() + "\n",
                    "--hexagon 1")
                .exit_code,
            0);
  const Result dead = run("check " + path("dead.json"));
  EXPECT_EQ(dead.exit_code, 0) << dead.err;
  EXPECT_EQ(dead.out.rfind("plan OK: a partial assembly of 1 task,", 0), 0u) << dead.out;
  EXPECT_NE(dead.out.find("a dead end"), std::string::npos) << dead.out;
  const Result partial = run("check " + path("partial.json"));
  EXPECT_NE(partial.out.find("the truss can still be completed"), std::string::npos) << partial.out;
  const Result whole = run("check " + path("whole.json"));
  EXPECT_EQ(whole.out.rfind("plan OK: an assembly of 7 tasks,", 0), 0u) << whole.out;
  const Result json = run("check --json " + path("dead.json"));
  EXPECT_EQ(nlohmann::json::parse(json.out)["ends"], "dead-end");
}

TEST_F(NewcomerTest, HelpAllListsEveryOption) {
  const Result r = run("--help-all");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* option : {"--max-memory", "--candidate-time-limit", "--menu", "--pareto"})
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
}

TEST_F(NewcomerTest, CountsTakeTheirGrammar) {
  const Result score = run("score -q --threads 1 hexagon:1");
  EXPECT_NE(score.out.find("1 candidate in"), std::string::npos) << score.out;
  EXPECT_NE(score.out.find("on 1 thread "), std::string::npos) << score.out;
  const Result one = session("1\ns " + (scratch_ / "one.json").string() + "\n", "--hexagon 1");
  EXPECT_NE(one.out.find("saved 1 task (partial)"), std::string::npos) << one.out;
}

TEST_F(NewcomerTest, ScoreKeepsTheFileNameOfALongCandidatePath) {
  const std::filesystem::path deep = scratch_ / "a-rather-long-folder-name" / "and-another-one";
  std::filesystem::create_directories(deep);
  std::filesystem::copy_file(trussplan::test::kDataDir / "rhombus-3x3.json",
                             deep / "rhombus-3x3.json");
  const Result r = run("score -q --threads 1 " + quoted((deep / "rhombus-3x3.json").string()));
  EXPECT_NE(r.out.find(".../rhombus-3x3.json "), std::string::npos) << r.out;
}

TEST_F(NewcomerTest, EnumerateSaysWhatEachMemoryFigureMeasures) {
  const Result r = run("enumerate -q " + data("rhombus-3x3.json"));
  EXPECT_NE(r.out.find("resident at peak (the whole process"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the engine's tables peaked at"), std::string::npos) << r.out;
}

}  // namespace
