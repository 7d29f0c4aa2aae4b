// `trussplan draw` end to end: the grid, a state with its options and a chosen task, a plan and
// the state graph written where -o says, in the format its extension says; bad input is one line
// on stderr and a documented exit code (2 usage, 3 input, 4 output).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "test_files.hpp"

namespace {

namespace fs = std::filesystem;
using trussplan::test::kDataDir;
using trussplan::test::read_text;

using trussplan::test::quoted;

class DrawCliTest : public trussplan::test::CommandLineTest {
 protected:
  std::string file(const char* name) const { return read_text(scratch_ / name); }
  /// The command fails with `code` and one line on stderr.
  void expect_failure(const std::string& args, int code) const {
    const Result r = run(args);
    EXPECT_EQ(r.exit_code, code) << args << "\n" << r.err;
    ASSERT_FALSE(r.err.empty()) << args;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
    EXPECT_EQ(r.err.rfind("trussplan: error: ", 0), 0u) << r.err;
  }
};

std::size_t count(const std::string& text, const std::string& word) {
  std::size_t n = 0;
  for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1))
    ++n;
  return n;
}

TEST_F(DrawCliTest, DrawsTheGridAsSvgAndPng) {
  const Result svg = run("draw " + data("nasa-102.json") + " -o " + path("grid.svg"));
  ASSERT_EQ(svg.exit_code, 0) << svg.err;
  const std::string text = file("grid.svg");
  EXPECT_EQ(text.rfind("<?xml", 0), 0u);
  EXPECT_EQ(count(text, "class=\"unit "), 31u);
  const Result png = run("draw --hexagon 2 -o " + path("grid.png"));
  ASSERT_EQ(png.exit_code, 0) << png.err;
  EXPECT_EQ(file("grid.png").substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  // --format wins over the extension.
  ASSERT_EQ(run("draw --hexagon 1 --format svg -o " + path("grid.out")).exit_code, 0);
  EXPECT_EQ(file("grid.out").rfind("<?xml", 0), 0u);
}

TEST_F(DrawCliTest, DrawsAStateWithOptionsAndAChosenTask) {
  const Result r = run("draw " + data("hexagon-1.json") + " --options -o " + path("empty.svg"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The empty state: every piece may come first; one listed line and one outline each.
  const std::size_t listed = count(r.out, " from ");
  EXPECT_EQ(listed, 7u);
  EXPECT_EQ(count(file("empty.svg"), "class=\"option\""), listed);
  const Result chosen = run("draw " + data("hexagon-1.json") +
                            " --installed 1,1:P8 --choose 2,0:Tv@12 -o " + path("chosen.svg"));
  ASSERT_EQ(chosen.exit_code, 0) << chosen.err;
  EXPECT_EQ(count(file("chosen.svg"), "class=\"clearance-line\""), 1u);
  EXPECT_EQ(count(file("chosen.svg"), "class=\"arrow approach\""), 1u);
  // A plan's state after some steps, its options, and its first option chosen.
  ASSERT_EQ(run("plan " + data("rhombus-3x3.json") + " -q -o " + path("plan.json")).exit_code, 0);
  const Result state =
      run("draw --plan " + path("plan.json") + " --steps 3 --options -o " + path("state.svg"));
  ASSERT_EQ(state.exit_code, 0) << state.err;
  // Its first listed option, "  1  P12(-2,0) ...", chosen as "-2,0:P12".
  const std::size_t at = state.out.find_first_not_of(" 1");
  const std::string label = state.out.substr(at, state.out.find(' ', at) - at);
  const std::size_t open = label.find('(');
  const std::string spec =
      label.substr(open + 1, label.size() - open - 2) + ":" + label.substr(0, open);
  const Result pick = run("draw --plan " + path("plan.json") +
                          " --steps 3 --choose=" + quoted(spec) + " -o " + path("pick.png"));
  EXPECT_EQ(pick.exit_code, 0) << pick.err << " for " << spec;
}

TEST_F(DrawCliTest, DrawsAPlanAndTheStateGraph) {
  ASSERT_EQ(run("plan " + data("hexagon-1.json") + " -q -o " + path("plan.json")).exit_code, 0);
  const Result plan = run("draw --plan " + path("plan.json") + " -o " + path("plan.svg"));
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  EXPECT_EQ(count(file("plan.svg"), "class=\"step\""), 7u);
  const Result dot =
      run("draw " + data("hexagon-1.json") + " --installed 0,0:T --graph 1 -o " + path("g.dot"));
  ASSERT_EQ(dot.exit_code, 0) << dot.err;
  const std::string text = file("g.dot");
  EXPECT_NE(text.find("digraph state_graph {"), std::string::npos);
  EXPECT_NE(text.find("class=\"current dead-end\""), std::string::npos);
  EXPECT_EQ(run("draw --plan " + path("plan.json") + " --steps 2 -o " + path("s.gv")).exit_code, 0);
}

TEST_F(DrawCliTest, ShowsTheClockRoseAndARepairsReplacedStrut) {
  // The picture: P12(-2,0) comes from hour 6, which the rose puts up the page.
  const Result chosen =
      run("draw " + data("hexagon-1.json") + " --choose=-2,0:P12 -o " + path("c.svg"));
  ASSERT_EQ(chosen.exit_code, 0) << chosen.err;
  const std::string picture = file("c.svg");
  EXPECT_NE(picture.find(">P12(-2,0) from 6 o'clock</text>"), std::string::npos);
  for (const char* hour : {"hour-12", "hour-3", "hour-6", "hour-9"})
    EXPECT_EQ(count(picture, std::string("class=\"clock-rose ") + hour + "\""), 1u) << hour;
  // A repair plan file carries its strut; the drawing marks it and says so.
  const Result repair =
      run("repair " + data("hexagon-1.json") + " --strut 10 -q -o " + path("r.json"));
  ASSERT_EQ(repair.exit_code, 0) << repair.err;
  ASSERT_EQ(run("draw --plan " + path("r.json") + " -o " + path("r.svg")).exit_code, 0);
  const std::string plan = file("r.svg");
  EXPECT_EQ(count(plan, "class=\"replaced-strut\""), 1u);
  EXPECT_NE(plan.find(">strut 10 replaced after step "), std::string::npos);
  EXPECT_NE(plan.find("purple bar: the replaced strut"), std::string::npos);
}

TEST_F(DrawCliTest, BadInputIsOneLineAndADocumentedCode) {
  const std::string hex = "draw " + data("hexagon-1.json");
  expect_failure(hex + " --installed 9,9:T -o " + path("x.svg"), 2);   // unknown piece
  expect_failure(hex + " --installed 0,0:P8 -o " + path("x.svg"), 2);  // wrong kind
  expect_failure(hex + " -o " + path("x.jpg"), 2);                     // unknown extension
  expect_failure(hex + " --format gif -o " + path("x.svg"), 2);        // unknown format
  expect_failure(hex + " --graph 1 -o " + path("x.svg"), 2);           // DOT only
  expect_failure(hex + " --choose 0,0:T@3 -o " + path("x.svg"), 2);    // not an hour
  expect_failure(hex + " --installed 0,0:T --choose 2,0:Tv -o " + path("x.svg"), 2);  // infeasible
  expect_failure(hex, 2);                                                             // no -o
  expect_failure("draw " + path("missing.json") + " -o " + path("x.svg"), 3);
  expect_failure(hex + " -o " + quoted((scratch_ / "no-such-dir" / "x.svg").string()), 4);
  EXPECT_FALSE(fs::exists(scratch_ / "x.svg"));
}

}  // namespace
