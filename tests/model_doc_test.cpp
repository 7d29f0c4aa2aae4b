// The worked numbers and examples of docs/model.md, computed from the shipped data files with the
// library's engines. Each test is named after the section it checks. Numbers that other suites
// already check are not repeated here: docs/model.md section 9 names the test for each, and the
// last test below keeps that table honest.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "brute_force.hpp"
#include "test_files.hpp"
#include "trussplan/core/structure.hpp"
#include "trussplan/costs/cost_model.hpp"
#include "trussplan/io/facility_file.hpp"
#include "trussplan/io/truss_file.hpp"
#include "trussplan/search/completion_oracle.hpp"
#include "trussplan/search/planner.hpp"
#include "trussplan/search/reference_rules.hpp"

namespace trussplan {
namespace {

namespace fs = std::filesystem;
using test::kDataDir;

const double kRoot3 = std::sqrt(3.0);

Structure shipped(const char* name) {
  return io::read_truss_file(kDataDir / name);
}

Facility reference_facility() {
  return io::read_facility_file(kDataDir / "facility" / "nasa-langley.json");
}

PieceId piece_named(const Structure& s, const std::string& label) {
  for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p) {
    if (piece_label(s.piece(p)) == label) return p;
  }
  ADD_FAILURE() << "no piece " << label;
  return kNone;
}

std::vector<int> clocks(const std::vector<Hour>& hours) {
  std::vector<int> out;
  for (Hour h : hours)
    out.push_back(h.clock());
  return out;
}

// docs/model.md section 2: the table of hours, their headings and where they point on the page.
TEST(ModelDoc, Section2_HoursPointAlongTheirHeadingsCounterClockwiseOnThePage) {
  const LatticeGeometry g;
  // Signs of (line i, column j) of CLOCK[h]: line i runs down the page, column j right.
  const int down[] = {1, 1, -1, -1, -1, 1};  // 12, 2, 4, 6, 8, 10
  const int right[] = {0, 1, 1, 0, -1, -1};
  for (Hour h : kAllHours) {
    const Cell c = clock_offset(h);
    const double heading = std::atan2(g.y_of(c), g.x_of(c)) * 180.0 / std::numbers::pi;
    EXPECT_NEAR(std::fmod(heading + 360.0, 360.0), h.heading_degrees(), 1e-9) << to_string(h);
    EXPECT_EQ(h.heading_degrees(), (30 * h.clock()) % 360);
    EXPECT_EQ((c.i > 0) - (c.i < 0), down[h.index()]) << to_string(h);
    EXPECT_EQ((c.j > 0) - (c.j < 0), right[h.index()]) << to_string(h);
    EXPECT_EQ(h.opposite(), Hour::from_clock(h.clock() + 6));
  }
}

// docs/model.md section 3: node layers by hour, a pentahedron's missing node, the two halves.
TEST(ModelDoc, Section3_OctahedronNodesPentahedraAndHalves) {
  const Structure rhombus = shipped("rhombus-3x3.json");
  const UnitId o = rhombus.unit_at({4, 4});
  ASSERT_NE(o, kNone);
  ASSERT_EQ(rhombus.unit(o).kind, UnitKind::Octahedron);
  for (Hour h : kAllHours) {
    const NodeId n = rhombus.node_at(Cell{4, 4} + clock_offset(h));
    ASSERT_NE(n, kNone);
    EXPECT_EQ(rhombus.node(n).layer, h.index() % 2 == 0 ? Layer::Top : Layer::Bottom)
        << to_string(h);
  }
  // Each split shares the four struts of its square; the halves together are the octahedron.
  for (int m : {12, 2, 4}) {
    const Piece& a = rhombus.piece(rhombus.piece_of(o, Hour::from_clock(m)));
    const Piece& b = rhombus.piece(rhombus.piece_of(o, Hour::from_clock(m + 6)));
    std::vector<StrutId> shared;
    std::set_intersection(a.struts.begin(), a.struts.end(), b.struts.begin(), b.struts.end(),
                          std::back_inserter(shared));
    EXPECT_EQ(a.struts.size(), 8u);
    EXPECT_EQ(shared.size(), 4u) << m;
    EXPECT_EQ(a.struts.size() + b.struts.size() - shared.size(), 12u) << m;
  }
  // The 1-ring's peripheral pentahedra lack the node at hour m + 6.
  const Structure hexagon = shipped("hexagon-1.json");
  for (const char* label : {"P12(-2,0)", "P8(1,1)", "P4(1,-1)"}) {
    const Piece& p = hexagon.piece(piece_named(hexagon, label));
    EXPECT_EQ(p.kind, PieceKind::PeripheralPentahedron) << label;
    EXPECT_EQ(p.nodes.size(), 5u) << label;
    EXPECT_EQ(hexagon.node_at(p.cell + clock_offset(p.apex.opposite())), kNone) << label;
  }
}

// docs/model.md section 5, the example: the menu after P12(-2,0) on the 1-ring hexagon.
TEST(ModelDoc, Section5_RuleExampleAfterTheFirstPentahedron) {
  const Structure s = shipped("hexagon-1.json");
  AssemblyReplay replay(s);
  // Any piece may come first; a peripheral pentahedron only from hour m + 6.
  for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p)
    EXPECT_TRUE(replay.check(p).feasible()) << piece_label(s.piece(p));
  const PieceId first = piece_named(s, "P12(-2,0)");
  EXPECT_EQ(clocks(replay.check(first).directions), std::vector<int>{6});
  replay.install(first);

  const std::vector<std::pair<std::string, std::vector<int>>> menu = {
      {"T^(0,0)", {12, 2, 10}}, {"Tv(-1,1)", {12, 2, 4}}, {"Tv(-1,-1)", {12, 8, 10}}};
  int feasible = 0;
  for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p) {
    const AssemblyReplay::Verdict v = replay.check(p, true);
    if (v.feasible()) ++feasible;
    const std::string label = piece_label(s.piece(p));
    for (const auto& [name, hours] : menu) {
      if (name == label) {
        EXPECT_EQ(clocks(v.directions), hours) << label;
      }
    }
    if (label == "Tv(2,0)") {
      EXPECT_NE(v.problem.find("attachment"), std::string::npos) << v.problem;
    }
    if (label == "P8(1,1)" || label == "P4(1,-1)") {
      EXPECT_NE(v.problem.find("needs two of the tetrahedra"), std::string::npos) << v.problem;
    }
  }
  EXPECT_EQ(feasible, 3);
  const PieceId centre = piece_named(s, "T^(0,0)");
  EXPECT_NE(replay.problem_with(centre, Hour::from_clock(4)).find("clearance: P12(-2,0)"),
            std::string::npos);

  // With T^(0,0), P8(1,1) holds one of its tetrahedra; with Tv(-1,1) too it may follow, from 2.
  replay.install(centre);
  const PieceId p8 = piece_named(s, "P8(1,1)");
  EXPECT_FALSE(replay.check(p8).feasible());
  replay.install(piece_named(s, "Tv(-1,1)"));
  EXPECT_EQ(clocks(replay.check(p8).directions), std::vector<int>{2});
}

// docs/model.md sections 5 and 9: the 1-ring's 4 dead ends are the lone tetrahedra, which have no
// successor at all.
TEST(ModelDoc, Section5_DeadEndsOfTheOneRingAreTheLoneTetrahedra) {
  const Structure s = shipped("hexagon-1.json");
  const oracle::Totals totals = oracle::BruteForce(s).run();
  int dead = 0;
  for (const std::string& key : totals.reachable) {
    if (totals.alive.count(key) != 0) continue;
    ++dead;
    std::vector<UnitId> installed;
    for (std::size_t u = 0; u < key.size(); ++u) {
      if (key[u] != 0) installed.push_back(static_cast<UnitId>(u));
    }
    ASSERT_EQ(installed.size(), 1u);
    EXPECT_TRUE(s.unit(installed[0]).is_tetrahedron());
  }
  EXPECT_EQ(dead, 4);
  for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p) {
    if (!s.piece(p).is_tetrahedron()) continue;
    AssemblyReplay replay(s);
    replay.install(p);
    for (PieceId q = 0; q < static_cast<PieceId>(s.pieces().size()); ++q)
      EXPECT_FALSE(replay.check(q).feasible())
          << piece_label(s.piece(p)) << " then " << piece_label(s.piece(q));
  }
}

// docs/model.md section 6, the example: two poses on the 1-ring hexagon.
TEST(ModelDoc, Section6_PoseExample) {
  const Structure s = shipped("hexagon-1.json");
  const CostEvaluator costs(s, reference_facility());
  const LabPose first = costs.lab_pose({Cell{-2, 0}, Hour::from_clock(6)});
  EXPECT_DOUBLE_EQ(first.theta_degrees, -90.0);
  EXPECT_NEAR(first.x, 0.0, 1e-12);
  EXPECT_NEAR(first.y, 2.0 / kRoot3, 1e-12);
  EXPECT_NEAR(first.y, 1.1547, 1e-4);
  const LabPose second = costs.lab_pose({Cell{0, 0}, Hour::from_clock(10)});
  EXPECT_DOUBLE_EQ(second.theta_degrees, 150.0);
  EXPECT_NEAR(second.x, 0.0, 1e-12);
  EXPECT_NEAR(second.y, 0.0, 1e-12);
}

// docs/model.md section 7, the example: T^(0,0) from hour 10 after P12(-2,0) from hour 6.
TEST(ModelDoc, Section7_CostExample) {
  const Structure s = shipped("hexagon-1.json");
  const CostEvaluator costs(s, reference_facility());
  AssemblyReplay replay(s);
  const PieceId first = piece_named(s, "P12(-2,0)");
  const PieceId centre = piece_named(s, "T^(0,0)");
  replay.install(first);
  const double inertia = costs.structure_inertia(replay.present_struts());
  EXPECT_NEAR(inertia, 272.0 / 9.0, 1e-9);
  const int added = static_cast<int>(replay.struts_added_by(centre).size());
  EXPECT_EQ(added, 3);
  replay.install(centre);
  const double deflection = costs.stability(replay.present_struts(), s.piece(first).nodes).cost();

  const CostVector v =
      costs.task_costs({Cell{-2, 0}, Hour::from_clock(6)}, {Cell{0, 0}, Hour::from_clock(10)},
                       added, inertia, deflection);
  EXPECT_DOUBLE_EQ(v[index_of(CostTerm::Rotation)], 120.0);
  EXPECT_NEAR(v[index_of(CostTerm::Translation)], 2.0 / kRoot3, 1e-12);
  // The turntable (12 + 2 s) is slower than the base (11.55 + 2 s); then 3 struts of 60 s.
  EXPECT_NEAR(v[index_of(CostTerm::Time)], 194.0, 1e-9);
  const double omega = std::numbers::pi / 18.0;
  const double turntable =
      (250.0 + 272.0 / 9.0) * omega * omega + 20.0 * 2.0 * std::numbers::pi / 3.0;
  const double base = 800.0 * 0.1 * 0.1 + 100.0 * 2.0 / kRoot3;
  EXPECT_NEAR(turntable, 50.42, 0.005);
  EXPECT_NEAR(base, 123.47, 0.005);
  EXPECT_NEAR(v[index_of(CostTerm::Energy)], turntable + base, 1e-9);
  EXPECT_NEAR(v[index_of(CostTerm::Energy)], 173.89, 0.005);
  EXPECT_NEAR(v[index_of(CostTerm::Stability)], 3.25e-6, 0.005e-6);
}

// docs/model.md section 9: the shipped trusses' nodes, struts, units and tasks.
TEST(ModelDoc, Section9_ShippedTrussesHaveTheirUnits) {
  struct Expected {
    const char* file;
    int top, bottom, struts, tetra_down, tetra_up, octahedra, pentahedra, tasks;
  };
  for (const Expected& e : {Expected{"hexagon-1.json", 7, 3, 24, 3, 1, 0, 3, 7},
                            Expected{"rhombus-3x3.json", 8, 4, 31, 4, 1, 1, 2, 9},
                            Expected{"nasa-102.json", 19, 12, 102, 12, 7, 6, 6, 37}}) {
    SCOPED_TRACE(e.file);
    const Structure s = shipped(e.file);
    int top = 0;
    for (const Node& n : s.nodes())
      top += n.layer == Layer::Top;
    EXPECT_EQ(top, e.top);
    EXPECT_EQ(static_cast<int>(s.nodes().size()) - top, e.bottom);
    EXPECT_EQ(static_cast<int>(s.struts().size()), e.struts);
    EXPECT_EQ(s.count_units(UnitKind::TetrahedronDown), e.tetra_down);
    EXPECT_EQ(s.count_units(UnitKind::TetrahedronUp), e.tetra_up);
    EXPECT_EQ(s.count_units(UnitKind::Octahedron), e.octahedra);
    EXPECT_EQ(s.count_units(UnitKind::Pentahedron), e.pentahedra);
    EXPECT_EQ(s.task_count(), e.tasks);
  }
  const Structure nasa = shipped("nasa-102.json");
  EXPECT_EQ(nasa.units().size(), 31u);
  std::vector<std::string> rhombus_units;
  const Structure rhombus = shipped("rhombus-3x3.json");
  for (const Unit& u : rhombus.units())
    rhombus_units.push_back(unit_label(u));
  std::sort(rhombus_units.begin(), rhombus_units.end());
  EXPECT_EQ(rhombus_units, (std::vector<std::string>{"O(4,4)", "P12(1,3)", "P4(4,2)", "T^(3,3)",
                                                     "Tv(2,2)", "Tv(2,4)", "Tv(5,3)", "Tv(5,5)"}));
}

// docs/model.md section 9: the suites that check the worked numbers on generated trusses check
// the shipped ones, since these are the same nodes with the same turntable axis.
TEST(ModelDoc, Section9_ShippedTrussesAreTheGeneratedOnes) {
  const std::pair<const char*, Structure> pairs[] = {
      {"hexagon-1.json", generate::hexagon(1)},
      {"rhombus-3x3.json", generate::parallelogram(3, 3)},
      {"nasa-102.json", generate::hexagon(2)}};
  for (const auto& [file, generated] : pairs) {
    SCOPED_TRACE(file);
    const Structure s = shipped(file);
    EXPECT_TRUE(std::equal(s.nodes().begin(), s.nodes().end(), generated.nodes().begin(),
                           generated.nodes().end()));
    EXPECT_EQ(s.struts().size(), generated.struts().size());
    EXPECT_NEAR(s.turntable_origin()[0], generated.turntable_origin()[0], 1e-12);
    EXPECT_NEAR(s.turntable_origin()[1], generated.turntable_origin()[1], 1e-12);
    EXPECT_EQ(s.geometry().strut_length, 2.0);
    EXPECT_EQ(s.geometry().effective_depth(), generated.geometry().effective_depth());
  }
}

// docs/model.md section 9: the NASA truss's minimum total rotation (A*, first piece free).
TEST(ModelDoc, Section9_NasaTrussRotationOptimum) {
  const Structure s = shipped("nasa-102.json");
  const CostEvaluator costs(s, reference_facility());
  const PlanResult r = dispatch_word_count(StateLayout(s).word_count(), [&](auto w) {
    constexpr int W = decltype(w)::value;
    const RuleTables<W> rules(s);
    CompletionOracle<W> oracle(rules);
    PlanOptions options;
    options.method = PlanMethod::AStar;
    options.weights = single_term_weights(CostTerm::Rotation);
    return plan_assembly(rules, oracle, costs, options);
  });
  EXPECT_EQ(r.status, PlanStatus::Optimal);
  EXPECT_NEAR(r.objective, 240.0, 1e-9);
  EXPECT_EQ(r.tasks.size(), 37u);
  EXPECT_FALSE(find_violation(s, r.tasks).has_value());
}

/// The text of `suite_test`'s body in `file` (from its TEST line to the next one).
std::string test_body(const std::string& file, const std::string& name) {
  const std::string text = test::read_text(fs::path(TRUSSPLAN_TEST_DIR) / file);
  const std::size_t at = text.find(", " + name + ")");
  if (at == std::string::npos) return "";
  const std::size_t end = text.find("\nTEST", at);
  return text.substr(at, end == std::string::npos ? std::string::npos : end - at);
}

// docs/model.md section 9: every number in a worked-numbers table appears in the body of each
// test the row names ("the same": the tests of the row above).
TEST(ModelDoc, Section9_EveryWorkedNumberIsInTheTestsItNames) {
  const std::string doc =
      test::read_text(fs::path(TRUSSPLAN_TEST_DIR).parent_path() / "docs" / "model.md");
  const std::size_t section = doc.find("## 9. Worked numbers");
  ASSERT_NE(section, std::string::npos);
  std::istringstream lines(doc.substr(section));
  const std::regex row(R"(^\| (.+) \| (.+) \| (.+) \|$)");
  const std::regex reference(R"(`(\w+_test)` `(\w+)`)");
  const std::regex number(R"(\d+(\.\d+)?)");
  std::vector<std::pair<std::string, std::string>> tests;
  int rows = 0;
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (!std::regex_match(line, m, row) || m[3] == "Test" || m[3].str().starts_with("---"))
      continue;
    const std::string value = m[2];
    const std::string refs = m[3];
    if (!refs.starts_with("the same")) tests.clear();
    for (auto it = std::sregex_iterator(refs.begin(), refs.end(), reference);
         it != std::sregex_iterator(); ++it)
      tests.emplace_back((*it)[1].str() + ".cpp", (*it)[2].str());
    ASSERT_FALSE(tests.empty()) << line;
    // The value's numbers, leaving out what only explains it ("(= 4/sqrt(3))").
    const std::string shown = value.substr(0, value.find("(="));
    for (const auto& [file, name] : tests) {
      const std::string body = test_body(file, name);
      ASSERT_FALSE(body.empty()) << file << " has no test " << name;
      for (auto it = std::sregex_iterator(shown.begin(), shown.end(), number);
           it != std::sregex_iterator(); ++it)
        EXPECT_NE(body.find(it->str()), std::string::npos)
            << name << " in " << file << " does not mention " << it->str() << " (" << line << ")";
    }
    ++rows;
  }
  EXPECT_GE(rows, 15);
}

}  // namespace
}  // namespace trussplan
