// `trussplan score` and `trussplan compare` end to end: CSV and JSON that agree field by field,
// per-candidate budgets, charts that parse as SVG with one marker per Pareto point, plan files
// the checker accepts, exit codes.
#include <expat.h>
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <sstream>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "test_files.hpp"

namespace {

namespace fs = std::filesystem;
using trussplan::test::kDataDir;
using trussplan::test::read_text;

using trussplan::test::quoted;

class ScoreCliTest : public trussplan::test::CommandLineTest {
 protected:
};

/// RFC 4180 CSV: fields separated by commas, quoted fields may hold commas, quotes (doubled)
/// and newlines.
std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted_field = false;
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (quoted_field) {
      if (c == '"' && k + 1 < text.size() && text[k + 1] == '"') {
        field += '"';
        ++k;
      } else if (c == '"') {
        quoted_field = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted_field = true;
    } else if (c == ',') {
      row.push_back(field);
      field.clear();
    } else if (c == '\n') {
      row.push_back(field);
      field.clear();
      rows.push_back(row);
      row.clear();
    } else {
      field += c;
    }
  }
  return rows;
}

/// The JSON value a CSV column stands for (the optimum columns live under "optimum").
nlohmann::json json_field(const nlohmann::json& candidate, const std::string& column) {
  if (column.rfind("optimum_", 0) == 0) {
    return candidate["optimum"][column.substr(8)];
  }
  return candidate[column];
}

/// True when the CSV text and the JSON value say the same thing.
bool same(const std::string& csv, const nlohmann::json& j) {
  if (j.is_null()) return csv.empty();
  if (j.is_boolean()) return csv == (j.get<bool>() ? "true" : "false");
  if (j.is_string()) return csv == j.get<std::string>();
  if (j.is_number_integer() || j.is_number_unsigned()) return csv == j.dump();
  if (j.is_number_float()) return !csv.empty() && std::stod(csv) == j.get<double>();
  return false;
}

TEST_F(ScoreCliTest, CsvAndJsonAgreeFieldByField) {
  // The random subsets' names hold commas, so the CSV must quote them.
  const Result r = run("score -q --threads 2 " + data("hexagon-1.json") +
                       " strip:2x3-4 random:2:6:1-2 trimmed:2:3 --csv " + path("s.csv") +
                       " --json " + path("s.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto rows = parse_csv(read_text(scratch_ / "s.csv"));
  const nlohmann::json j = nlohmann::json::parse(read_text(scratch_ / "s.json"));
  ASSERT_EQ(rows.size(), 7u);  // the header and six candidates
  ASSERT_EQ(j["candidates"].size(), 6u);
  const std::vector<std::string>& header = rows[0];
  EXPECT_EQ(header.size(), 22u);  // 4 motion terms by default
  bool quoted_name = false;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const nlohmann::json& c = j["candidates"][k - 1];
    ASSERT_EQ(rows[k].size(), header.size());
    for (std::size_t f = 0; f < header.size(); ++f) {
      EXPECT_TRUE(same(rows[k][f], json_field(c, header[f])))
          << header[f] << ": CSV " << rows[k][f] << ", JSON " << json_field(c, header[f]);
    }
    quoted_name = quoted_name || rows[k][1].find(',') != std::string::npos;
    EXPECT_EQ(c["status"], "ok");
  }
  EXPECT_TRUE(quoted_name);
  // Known values: the 1-ring hexagon (120 sequences, 3 of 7 first pieces) and strip 2x4 (none).
  EXPECT_EQ(j["candidates"][0]["complete_sequences"], "120");
  EXPECT_EQ(j["candidates"][0]["assemblable_first_pieces"], 3);
  EXPECT_EQ(j["candidates"][0]["first_pieces"], 7);
  EXPECT_EQ(j["candidates"][0]["optimum"]["rotation_deg"], 240.0);
  EXPECT_EQ(j["candidates"][2]["candidate"], "strip:2x4");
  EXPECT_EQ(j["candidates"][2]["assemblable"], false);
  EXPECT_EQ(j["candidates"][2]["score"], 0.0);
  EXPECT_TRUE(j["candidates"][2]["optimum"]["rotation_deg"].is_null());
}

TEST_F(ScoreCliTest, ADashPrintsCsvOrJsonToStdout) {
  const Result j = run("score -q hexagon:1 --json -");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  EXPECT_EQ(nlohmann::json::parse(j.out)["candidates"][0]["complete_sequences"], "120");
  const Result c = run("score -q hexagon:1 strip:2x3 --csv -");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto rows = parse_csv(c.out);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0][0], "candidate");
  EXPECT_EQ(rows[2][0], "strip:2x3");
}

TEST_F(ScoreCliTest, ACandidateOverItsTimeBudgetIsReportedWhileTheOthersFinish) {
  // 0.5 s: far below what the NASA truss needs (its forward enumeration alone takes seconds),
  // and well above what the small ones need, also under the sanitizers (several times slower).
  const Result r = run("score -q --threads 2 --candidate-time-limit 0.5 " + data("nasa-102.json") +
                       " hexagon:1 strip:2x3 --json " + path("s.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(read_text(scratch_ / "s.json"));
  ASSERT_EQ(j["candidates"].size(), 3u);
  EXPECT_EQ(j["candidates"][0]["status"], "over-time-budget");
  EXPECT_FALSE(j["candidates"][0]["stopped_in"].get<std::string>().empty());
  EXPECT_LT(j["candidates"][0]["seconds"].get<double>(), 2.0);
  EXPECT_EQ(j["candidates"][1]["status"], "ok");
  EXPECT_EQ(j["candidates"][2]["status"], "ok");
  EXPECT_NE(r.out.find("over-time-budget"), std::string::npos);
}

TEST_F(ScoreCliTest, BadCandidatesAreUsageOrInputErrors) {
  EXPECT_EQ(run("score strip:2").exit_code, 2);
  EXPECT_EQ(run("score trimmed:2:9").exit_code, 2);
  EXPECT_EQ(run("score random:2:6").exit_code, 2);
  EXPECT_EQ(run("score hexagon:3-1").exit_code, 2);
  EXPECT_EQ(run("score hexagon:1 --terms rotation,speed").exit_code, 2);
  EXPECT_EQ(run("score " + path("missing.json")).exit_code, 3);
}

/// Every element's name and style attribute of an SVG file, by a real XML parser (expat).
struct SvgElements {
  bool well_formed = false;
  std::string root;
  std::vector<std::pair<std::string, std::string>> elements;  // name, style
};

SvgElements parse_svg(const std::string& text) {
  SvgElements out;
  XML_Parser parser = XML_ParserCreate(nullptr);
  XML_SetUserData(parser, &out);
  XML_SetStartElementHandler(parser, [](void* user, const XML_Char* name, const XML_Char** atts) {
    auto* svg = static_cast<SvgElements*>(user);
    if (svg->root.empty()) svg->root = name;
    std::string style;
    for (int k = 0; atts[k] != nullptr; k += 2) {
      if (std::string(atts[k]) == "style") style = atts[k + 1];
    }
    svg->elements.emplace_back(name, style);
  });
  out.well_formed = XML_Parse(parser, text.data(), static_cast<int>(text.size()), 1) != 0;
  XML_ParserFree(parser);
  return out;
}

/// Paths filled with the colour (0-255 RGB); cairo writes fills as "fill:rgb(R%,G%,B%)".
int filled_paths(const SvgElements& svg, std::array<int, 3> rgb) {
  const std::regex fill(R"(fill:rgb\(([0-9.]+)%,([0-9.]+)%,([0-9.]+)%\))");
  int count = 0;
  for (const auto& [name, style] : svg.elements) {
    std::smatch m;
    if (name != "path" || !std::regex_search(style, m, fill)) continue;
    bool match = true;
    for (int k = 0; k < 3; ++k)
      match = match && std::abs(std::stod(m[k + 1]) - rgb[k] * 100.0 / 255.0) < 0.01;
    count += match ? 1 : 0;
  }
  return count;
}

TEST_F(ScoreCliTest, CompareWritesChartsJsonAndPlansThatCheck) {
  const Result r = run("compare -q " + data("rhombus-3x3.json") + " --charts " + path("charts") +
                       " --plans " + path("plans") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["plans"].size(), 4u);
  const nlohmann::json& front = j["pareto"]["points"];
  ASSERT_EQ(front.size(), 12u);  // the rhombus's front, as brute force finds it (pareto_test)
  // The front's ends are the two single-term optima.
  EXPECT_DOUBLE_EQ(front.front()["rotation"].get<double>(),
                   j["plans"][0]["totals"]["rotation"].get<double>());
  EXPECT_NEAR(front.back()["translation"].get<double>(),
              j["plans"][1]["totals"]["translation"].get<double>(), 1e-9);
  // Each plan's cost under its own term is the optimum (relative 1).
  for (const auto& p : j["plans"]) {
    EXPECT_DOUBLE_EQ(p["relative_to_optimum"][p["optimised"].get<std::string>()].get<double>(),
                     1.0);
  }

  const SvgElements pareto =
      parse_svg(read_text(scratch_ / "charts" / "pareto-rotation-translation.svg"));
  ASSERT_TRUE(pareto.well_formed);
  EXPECT_EQ(pareto.root, "svg");
  // One marker per point, and one in the legend.
  EXPECT_EQ(filled_paths(pareto, {214, 39, 40}), 13);
  const SvgElements matrix = parse_svg(read_text(scratch_ / "charts" / "matrix.svg"));
  ASSERT_TRUE(matrix.well_formed);
  EXPECT_EQ(matrix.root, "svg");
  // The rotation bars (first series colour): one per plan, and the legend swatch.
  EXPECT_EQ(filled_paths(matrix, {31, 119, 180}), 5);

  // Every Pareto point's plan file and every optimal plan replays in the checker.
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(scratch_ / "plans")) {
    const Result c = run("check " + quoted(entry.path().string()));
    EXPECT_EQ(c.exit_code, 0) << entry.path() << "\n" << c.err;
    ++checked;
  }
  EXPECT_EQ(checked, 12 + 4);
}

// A front point's row shows the first 8 tasks of its plan, not all of them (37 on the NASA truss
// made rows of some 450 characters); the JSON has every task. The rhombus's plans have 9.
TEST_F(ScoreCliTest, CompareFrontRowsShowThePlansFirstTasks) {
  const Result r = run("compare -q " + data("rhombus-3x3.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::size_t front = r.out.find("Pareto front of rotation (deg) and translation (m)");
  ASSERT_NE(front, std::string::npos) << r.out;
  std::istringstream lines(r.out.substr(front));
  std::string line;
  int rows = 0;
  while (std::getline(lines, line)) {
    if (line.find('@') == std::string::npos || line.find("piece@approach") != std::string::npos)
      continue;
    ++rows;
    EXPECT_NE(line.find(" ... (+1 more)"), std::string::npos) << line;
    EXPECT_EQ(std::count(line.begin(), line.end(), '@'), 8) << line;
  }
  EXPECT_EQ(rows, 12);
}

TEST_F(ScoreCliTest, CompareRowsAreTheBestOfTheirTermsOptimalPlans) {
  // With two terms, each row is the lexicographic optimum: least in its term, then least in the
  // other; so exactly the Pareto front's two ends (rotation's optimal plans differ by several
  // metres of translation on the NASA truss, 50.5 to 71.5).
  for (const char* file : {"hexagon-1.json", "rhombus-3x3.json"}) {
    const Result r = run("compare -q " + data(file) + " --terms rotation,translation --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    const nlohmann::json& front = j["pareto"]["points"];
    ASSERT_FALSE(front.empty());
    EXPECT_NEAR(j["plans"][0]["totals"]["translation"].get<double>(),
                front.front()["translation"].get<double>(), 1e-9)
        << file;
    EXPECT_NEAR(j["plans"][1]["totals"]["rotation"].get<double>(),
                front.back()["rotation"].get<double>(), 1e-9)
        << file;
  }
}

TEST_F(ScoreCliTest, ComparePngChartsArePng) {
  const Result r = run("compare -q " + data("hexagon-1.json") + " --terms rotation,time --pareto " +
                       "time,energy --charts " + path("c") + " --chart-format png");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"matrix.png", "pareto-time-energy.png"}) {
    const std::string bytes = read_text(scratch_ / "c" / name);
    ASSERT_GT(bytes.size(), 8u) << name;
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << name;
  }
  EXPECT_FALSE(fs::exists(scratch_ / "c" / "matrix.svg"));
}

TEST_F(ScoreCliTest, CompareExitCodes) {
  EXPECT_EQ(run("compare -q " + data("hexagon-1.json") + " --pareto rotation").exit_code, 2);
  EXPECT_EQ(run("compare -q " + data("hexagon-1.json") + " --pareto time,time").exit_code, 2);
  EXPECT_EQ(run("compare -q --parallelogram 2x4").exit_code, 10);  // no complete assembly
  // A budget stops it cleanly with the documented code and says so.
  const Result r = run("compare -q " + data("nasa-102.json") +
                       " --terms rotation --pareto time,energy --time-limit 0.6");
  EXPECT_EQ(r.exit_code, 21) << r.err;
  EXPECT_TRUE(r.out.find("incomplete") != std::string::npos ||
              r.out.find("stopped") != std::string::npos)
      << r.out;
}

}  // namespace
