// End-to-end runs of the built `trussplan` binary: exit codes, one-line errors, JSON output.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "test_files.hpp"

namespace {

namespace fs = std::filesystem;

using trussplan::test::kBadInputDir;
using trussplan::test::kDataDir;
using trussplan::test::read_text;

std::string quoted(const std::string& word) {
  std::string out = "'";
  for (char c : word) {
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  }
  return out + "'";
}

class CliTest : public trussplan::test::ScratchDirectoryTest {
 protected:
  struct Result {
    int exit_code = -1;
    std::string out;
    std::string err;
  };

  /// Runs trussplan with `args` (already shell-quoted where needed).
  Result run(const std::string& args) const {
    const fs::path err_file = scratch_ / "stderr";
    const std::string command =
        quoted(TRUSSPLAN_EXE) + " " + args + " 2>" + quoted(err_file.string());
    Result result;
    FILE* pipe = ::popen(command.c_str(), "r");
    if (pipe == nullptr) {
      ADD_FAILURE() << "cannot run " << command;
      return result;
    }
    char buffer[4096];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) {
      result.out.append(buffer, n);
    }
    const int status = ::pclose(pipe);
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    result.err = read_text(err_file);
    return result;
  }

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

}  // namespace
