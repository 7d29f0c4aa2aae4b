#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "test_files.hpp"
#include "trussplan/io/atomic_write.hpp"
#include "trussplan/io/errors.hpp"
#include "trussplan/io/grid_drawing.hpp"
#include "trussplan/io/summary.hpp"
#include "trussplan/io/truss_file.hpp"

namespace trussplan::io {
namespace {

namespace fs = std::filesystem;
using test::kBadInputDir;
using test::kDataDir;
using test::read_text;

/// The InputError that reading `file` throws; fails the test when it reads fine.
InputError input_error_of(const fs::path& file) {
  try {
    read_truss_file(file);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << file << " was read without error";
  return InputError(file.string(), "", "");
}

// --- Bad input: each fixture under tests/data/bad breaks one thing ------------------------------

struct BadInput {
  std::string fixture;  // file name without ".json"
  std::string item;     // exactly the item the message names ("" for the whole file)
  std::string problem;  // a phrase the problem must contain
};

std::ostream& operator<<(std::ostream& os, const BadInput& c) {
  return os << c.fixture;
}

class BadInputTest : public testing::TestWithParam<BadInput> {};

TEST_P(BadInputTest, IsOneLineNamingFileItemAndProblem) {
  const BadInput& expected = GetParam();
  const fs::path file = kBadInputDir / (expected.fixture + ".json");
  const InputError e = input_error_of(file);
  const std::string message = e.what();
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_EQ(e.source(), file.string());
  EXPECT_EQ(e.item(), expected.item) << message;
  EXPECT_NE(e.problem().find(expected.problem), std::string::npos) << message;
  const std::string prefix = expected.item.empty() ? "" : expected.item + ": ";
  EXPECT_EQ(message, file.string() + ": " + prefix + e.problem());
}

const BadInput kBadInputs[] = {
    {"malformed-json", "line 4, column 9",
     "malformed JSON: syntax error while parsing object - unexpected string literal"},
    {"truncated", "line 6, column 1",
     "malformed JSON: syntax error while parsing value - unexpected end of input"},
    {"number-overflow", "", "malformed JSON: number overflow parsing '1e400'"},
    {"repeated-key", "field \"nodes\"", "appears more than once in the same object"},
    {"not-an-object", "",
     "expected a truss object {\"format\": \"trussplan-truss\", ...}, got array"},
    {"missing-format", "format", "required field is missing"},
    {"wrong-format", "format", "expected \"trussplan-truss\", got string \"trussplan-plan\""},
    {"wrong-version", "version", "unsupported version 2 (this program reads version 1)"},
    {"version-not-integer", "version", "expected an integer, got string \"1\""},
    {"unknown-field", "strut_lenght", "unknown field (expected one of: format, version,"},
    {"missing-nodes", "nodes", "required field is missing"},
    {"nodes-not-array", "nodes", "expected an array of nodes"},
    {"no-nodes", "nodes", "the structure has no nodes"},
    {"node-missing-layer", "nodes[1].layer", "required field is missing"},
    {"node-unknown-field", "nodes[2].z", "unknown field (expected one of: cell, layer)"},
    {"bad-layer", "nodes[3].layer", "expected \"top\" or \"bottom\", got \"middle\""},
    {"non-integer-cell", "nodes[1].cell[0]", "expected an integer, got number 2.5"},
    {"cell-wrong-shape", "nodes[0].cell",
     "expected a cell [i, j] (two integers), got array [0,0,0]"},
    {"strut-length-mistyped", "strut_length", "expected a number, got string \"2.0\""},
    {"strut-length-negative", "strut_length", "must be a positive length"},
    {"depth-zero", "depth", "must be a positive length"},
    {"node-off-lattice", "node (1,1)", "off the lattice"},
    {"node-wrong-layer", "node (3,1)", "off the lattice: given as a bottom node"},
    {"node-not-grid-cell", "node (0,1)", "not a grid cell"},
    {"duplicate-node", "node (2,0)", "listed more than once"},
    {"strut-wrong-length", "strut (3,1)-(-1,1)", "wrong length"},
    {"strut-absent-node", "strut (-1,1)-(-1,3)", "end (-1,3) is not a node of the structure"},
    {"strut-malformed", "struts[5]", "expected a strut [[i1, j1], [i2, j2]]"},
    {"strut-listed-twice", "strut (-1,-1)-(-1,1)", "listed more than once"},
    {"node-in-no-unit", "node (0,2)", "belongs to no unit"},
    {"strut-in-no-unit", "strut (-1,1)-(-1,3)", "belongs to no unit"},
    {"disconnected", "node (-1,11)", "disconnected"},
    {"origin-cell-and-xy", "turntable_origin", "give either \"cell\" or \"xy\", not both"},
    {"origin-not-grid-cell", "turntable_origin.cell", "(0,1) is not a grid cell"},
};

INSTANTIATE_TEST_SUITE_P(Fixtures, BadInputTest, testing::ValuesIn(kBadInputs),
                         [](const testing::TestParamInfo<BadInput>& info) {
                           std::string name = info.param.fixture;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

TEST(BadInput, EveryFixtureHasACase) {
  std::vector<std::string> covered;
  for (const BadInput& c : kBadInputs) {
    covered.push_back(c.fixture + ".json");
  }
  for (const auto& entry : fs::directory_iterator(kBadInputDir)) {
    const std::string name = entry.path().filename().string();
    EXPECT_NE(std::find(covered.begin(), covered.end(), name), covered.end()) << name;
  }
}

TEST(BadInput, MissingFileNamesTheFile) {
  const fs::path file = kBadInputDir / "no-such-file.json";
  const InputError e = input_error_of(file);
  EXPECT_EQ(std::string(e.what()), file.string() + ": cannot open: No such file or directory");
}

TEST(BadInput, DirectoryIsNotAFile) {
  const InputError e = input_error_of(kBadInputDir);
  EXPECT_EQ(std::string(e.what()), kBadInputDir.string() + ": is a directory, not a file");
}

TEST(BadInput, SourceNameOfTextIsUsedAsTheFile) {
  try {
    read_truss_string("{\"format\": \"trussplan-truss\", \"version\": 1}", "inline text");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "inline text: nodes: required field is missing");
  }
}

TEST(BadInput, LineBreaksInItemsNeverSplitTheMessage) {
  const InputError e("a\nfile", "an\r\nitem", "a\nproblem");
  EXPECT_EQ(std::string(e.what()), "a file: an  item: a problem");
}

// --- Round trip
// -----------------------------------------------------------------------------------

void expect_same_structure(const Structure& a, const Structure& b) {
  EXPECT_EQ(a.name(), b.name());
  EXPECT_EQ(a.notes(), b.notes());
  EXPECT_EQ(a.geometry().strut_length, b.geometry().strut_length);
  EXPECT_EQ(a.geometry().depth, b.geometry().depth);
  ASSERT_TRUE(std::equal(a.nodes().begin(), a.nodes().end(), b.nodes().begin(), b.nodes().end()));
  EXPECT_TRUE(
      std::equal(a.struts().begin(), a.struts().end(), b.struts().begin(), b.struts().end()));
  EXPECT_EQ(a.has_all_lattice_struts(), b.has_all_lattice_struts());
  ASSERT_EQ(a.units().size(), b.units().size());
  for (std::size_t k = 0; k < a.units().size(); ++k) {
    EXPECT_EQ(unit_label(a.units()[k]), unit_label(b.units()[k]));
    EXPECT_EQ(a.units()[k].nodes, b.units()[k].nodes);
    EXPECT_EQ(a.units()[k].struts, b.units()[k].struts);
  }
  EXPECT_EQ(a.task_count(), b.task_count());
  EXPECT_EQ(a.turntable_origin(), b.turntable_origin());
  EXPECT_EQ(a.turntable_origin_cell(), b.turntable_origin_cell());
  EXPECT_EQ(a.turntable_origin_given(), b.turntable_origin_given());
}

void expect_lossless_round_trip(const Structure& s) {
  const std::string text = write_truss_json(s);
  const Structure again = read_truss_string(text, "round trip of " + s.name());
  expect_same_structure(s, again);
  EXPECT_EQ(write_truss_json(again), text);
}

TEST(RoundTrip, EveryGeneratedShapeIsLossless) {
  for (LargeFace large : {LargeFace::Top, LargeFace::Bottom}) {
    for (int rings = 1; rings <= 4; ++rings) {
      SCOPED_TRACE("hexagon " + std::to_string(rings));
      expect_lossless_round_trip(generate::hexagon(rings, large));
    }
    for (const auto& [width, length] : {std::pair{2, 2}, {3, 3}, {2, 8}, {5, 4}}) {
      SCOPED_TRACE("parallelogram " + std::to_string(width) + "x" + std::to_string(length));
      expect_lossless_round_trip(generate::parallelogram(width, length, large));
    }
    for (int side = 2; side <= 6; ++side) {
      SCOPED_TRACE("triangle " + std::to_string(side));
      expect_lossless_round_trip(generate::triangle(side, large));
    }
  }
}

TEST(RoundTrip, EveryDataFileIsLossless) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(kDataDir)) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    expect_lossless_round_trip(read_truss_file(entry.path()));
    ++files;
  }
  EXPECT_GE(files, 4);
}

/// The 3-ring hexagon without top node (6,0) leaves the lattice strut (9,-1)-(9,1) in no unit;
/// without that strut it is a valid structure whose struts are a strict subset of the lattice's.
Structure hexagon_with_a_notch() {
  const Structure hexagon = generate::hexagon(3);
  const Cell removed{6, 0};
  const std::pair<Cell, Cell> loose{Cell{9, -1}, Cell{9, 1}};
  std::vector<Node> nodes;
  for (const Node& n : hexagon.nodes()) {
    if (n.cell != removed) nodes.push_back(n);
  }
  StructureOptions options;
  options.name = "notched \"hexagon\" \xce\xa9";
  options.notes = "two lines\nof notes";
  options.geometry = {.strut_length = 3.0, .depth = 2.5};
  options.turntable_origin = std::array<double, 2>{0.1, 1.0 / 3.0};
  options.struts.emplace();
  for (const Strut& st : hexagon.struts()) {
    const std::pair<Cell, Cell> ends{hexagon.node(st.a).cell, hexagon.node(st.b).cell};
    if (ends.first != removed && ends.second != removed && ends != loose) {
      options.struts->push_back(ends);
    }
  }
  return Structure::build(std::move(nodes), std::move(options));
}

TEST(RoundTrip, ExplicitStrutsGeometryTextAndOriginXyAreLossless) {
  const Structure s = hexagon_with_a_notch();
  ASSERT_FALSE(s.has_all_lattice_struts());
  ASSERT_TRUE(s.turntable_origin_given());
  ASSERT_FALSE(s.turntable_origin_cell().has_value());
  expect_lossless_round_trip(s);
}

TEST(RoundTrip, StrutsAndOriginAreWrittenOnlyWhenGiven) {
  const std::string rhombus = write_truss_json(generate::parallelogram(3, 3));
  EXPECT_EQ(rhombus.find("\"struts\""), std::string::npos);
  EXPECT_EQ(rhombus.find("\"turntable_origin\""), std::string::npos);
  const std::string hexagon = write_truss_json(generate::hexagon(1));
  EXPECT_NE(hexagon.find("\"turntable_origin\": {\"cell\": [0, 0]}"), std::string::npos);
  EXPECT_NE(write_truss_json(hexagon_with_a_notch()).find("\"struts\": ["), std::string::npos);
}

// --- Data files
// -----------------------------------------------------------------------------------

TEST(DataFiles, NasaTrussIsTheTwoRingHexagon) {
  const Structure s = read_truss_file(kDataDir / "nasa-102.json");
  EXPECT_EQ(s.name(), "NASA Langley 102-strut truss");
  EXPECT_EQ(s.nodes().size(), 31u);
  EXPECT_EQ(s.struts().size(), 102u);
  EXPECT_EQ(s.task_count(), 37);
  EXPECT_EQ(s.turntable_origin_cell(), (Cell{0, 0}));
  const Structure generated = generate::hexagon(2);
  EXPECT_TRUE(std::equal(s.nodes().begin(), s.nodes().end(), generated.nodes().begin(),
                         generated.nodes().end()));
}

TEST(DataFiles, OneRingHexagon) {
  const Structure s = read_truss_file(kDataDir / "hexagon-1.json");
  EXPECT_EQ(s.nodes().size(), 10u);
  EXPECT_EQ(s.struts().size(), 24u);
  EXPECT_EQ(s.task_count(), 7);
  EXPECT_EQ(s.turntable_origin_cell(), (Cell{0, 0}));
}

// The rhombus of docs/model.md section 9.
TEST(DataFiles, RhombusIsTheWorkedExample) {
  const Structure s = read_truss_file(kDataDir / "rhombus-3x3.json");
  const std::vector<Node> expected = {
      {{0, 2}, Layer::Top},    {{0, 4}, Layer::Top},    {{2, 2}, Layer::Bottom},
      {{2, 4}, Layer::Bottom}, {{3, 1}, Layer::Top},    {{3, 3}, Layer::Top},
      {{3, 5}, Layer::Top},    {{5, 3}, Layer::Bottom}, {{5, 5}, Layer::Bottom},
      {{6, 2}, Layer::Top},    {{6, 4}, Layer::Top},    {{6, 6}, Layer::Top}};
  EXPECT_TRUE(std::equal(s.nodes().begin(), s.nodes().end(), expected.begin(), expected.end()));
  EXPECT_EQ(s.struts().size(), 31u);
  EXPECT_EQ(s.task_count(), 9);
  EXPECT_FALSE(s.turntable_origin_given());
}

TEST(DataFiles, StripBuildsAndKeepsItsInvariants) {
  const Structure s = read_truss_file(kDataDir / "strip-2x8.json");
  EXPECT_EQ(s.nodes().size(), 22u);
  s.check_invariants();
}

// --- Atomic writes
// --------------------------------------------------------------------------------

class AtomicWriteTest : public test::ScratchDirectoryTest {
 protected:
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(scratch_)) {
      names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }
};

TEST_F(AtomicWriteTest, WritesTheContentsAndLeavesNoTemporaryFile) {
  const fs::path file = scratch_ / "out.json";
  write_file_atomically(file, "first\n");
  EXPECT_EQ(read_text(file), "first\n");
  write_file_atomically(file, "second, longer\n");
  EXPECT_EQ(read_text(file), "second, longer\n");
  EXPECT_EQ(entries(), std::vector<std::string>{"out.json"});
}

TEST_F(AtomicWriteTest, MissingDirectoryIsAOneLineErrorNamingTheFile) {
  const fs::path file = scratch_ / "missing" / "out.json";
  try {
    write_file_atomically(file, "x");
    FAIL() << "no error";
  } catch (const OutputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(file.string() + ": cannot write: No such file or directory", 0), 0u)
        << message;
    EXPECT_EQ(message.find('\n'), std::string::npos);
  }
  EXPECT_TRUE(entries().empty());
}

TEST_F(AtomicWriteTest, FailedRenameRemovesTheTemporaryFile) {
  const fs::path target = scratch_ / "taken";
  fs::create_directories(target / "child");  // a non-empty directory cannot be replaced by a file
  EXPECT_THROW(write_file_atomically(target, "x"), OutputError);
  EXPECT_EQ(entries(), std::vector<std::string>{"taken"});
}

// --- Drawing and summary
// --------------------------------------------------------------------------

TEST(GridDrawing, OneRingHexagonShowsEachUnitAtItsCell) {
  EXPECT_EQ(draw_grid(generate::hexagon(1)),
            "i\\j  -1   0   1\n"
            " -2     P12\n"
            " -1   v       v\n"
            "  0       ^\n"
            "  1  P4      P8\n"
            "  2       v\n");
}

TEST(GridDrawing, UnitTextOverridesWidenTheColumns) {
  GridDrawingOptions options;
  options.unit_text = [](UnitId id, const Unit& u) {
    return u.kind == UnitKind::TetrahedronUp ? "[" + unit_symbol(u) + "]" + std::to_string(id)
                                             : unit_symbol(u);
  };
  const Structure s = generate::hexagon(1);
  ASSERT_EQ(s.unit_at({0, 0}), 3);  // the only tetrahedron-up, drawn as "[^]3"
  EXPECT_EQ(draw_grid(s, options),
            "i\\j   -1    0    1\n"
            " -2       P12\n"
            " -1    v         v\n"
            "  0      [^]3\n"
            "  1   P4        P8\n"
            "  2         v\n");
}

TEST(Summary, JsonCountsTheNasaTruss) {
  const nlohmann::ordered_json summary = summary_json(read_truss_file(kDataDir / "nasa-102.json"));
  EXPECT_EQ(summary["nodes"]["total"], 31);
  EXPECT_EQ(summary["nodes"]["top"], 19);
  EXPECT_EQ(summary["nodes"]["bottom"], 12);
  EXPECT_EQ(summary["struts"]["total"], 102);
  EXPECT_EQ(summary["units"]["tetrahedron-down"], 12);
  EXPECT_EQ(summary["units"]["tetrahedron-up"], 7);
  EXPECT_EQ(summary["units"]["octahedron"], 6);
  EXPECT_EQ(summary["units"]["pentahedron"], 6);
  EXPECT_EQ(summary["tasks"], 37);
  EXPECT_EQ(summary["turntable_origin"]["cell"], nlohmann::ordered_json::array({0, 0}));
  EXPECT_FALSE(summary["grid"].empty());
}

TEST(Summary, TextNamesTheCountsAndDrawsTheGrid) {
  const Structure s = generate::hexagon(1);
  const std::string text = summary_text(s);
  EXPECT_NE(text.find("nodes:      10 (7 top, 3 bottom)\n"), std::string::npos) << text;
  EXPECT_NE(text.find("tasks:      7\n"), std::string::npos) << text;
  EXPECT_NE(text.find(draw_grid(s)), std::string::npos) << text;
}

}  // namespace
}  // namespace trussplan::io
