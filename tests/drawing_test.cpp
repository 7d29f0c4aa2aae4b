// The drawings of io/drawings.hpp: SVG that parses (expat) with one shape per unit, installed
// units filled, as many highlighted options as the independent replay finds feasible tasks, a
// clearance line on the chosen task's line, every plan step numbered; PNG of the frame's size;
// DOT with the successors the rule tables give and the dead ends marked.
#include "trussplan/io/drawings.hpp"

#include <expat.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "trussplan/io/truss_file.hpp"
#include "trussplan/search/reference_rules.hpp"
#include "trussplan/search/rules.hpp"

namespace {

using namespace trussplan;

const std::filesystem::path kDataDir = TRUSSPLAN_DATA_DIR;

struct SvgElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;
  bool has_class(const std::string& word) const {
    const auto it = attributes.find("class");
    if (it == attributes.end()) return false;
    std::istringstream in(it->second);
    for (std::string w; in >> w;) {
      if (w == word) return true;
    }
    return false;
  }
};

struct Svg {
  bool well_formed = false;
  std::vector<SvgElement> elements;
  std::vector<int> open;  // indices of the elements being read
  std::vector<const SvgElement*> with_class(const std::string& word) const {
    std::vector<const SvgElement*> out;
    for (const SvgElement& e : elements) {
      if (e.has_class(word)) out.push_back(&e);
    }
    return out;
  }
};

Svg parse_svg(const std::string& text) {
  Svg out;
  XML_Parser parser = XML_ParserCreate(nullptr);
  XML_SetUserData(parser, &out);
  XML_SetElementHandler(
      parser,
      [](void* user, const XML_Char* name, const XML_Char** atts) {
        auto* svg = static_cast<Svg*>(user);
        SvgElement e;
        e.name = name;
        for (int k = 0; atts[k] != nullptr; k += 2)
          e.attributes[atts[k]] = atts[k + 1];
        svg->open.push_back(static_cast<int>(svg->elements.size()));
        svg->elements.push_back(std::move(e));
      },
      [](void* user, const XML_Char*) { static_cast<Svg*>(user)->open.pop_back(); });
  XML_SetCharacterDataHandler(parser, [](void* user, const XML_Char* s, int length) {
    auto* svg = static_cast<Svg*>(user);
    if (!svg->open.empty())
      svg->elements[static_cast<std::size_t>(svg->open.back())].text.append(s, length);
  });
  out.well_formed = XML_Parse(parser, text.data(), static_cast<int>(text.size()), 1) != 0;
  XML_ParserFree(parser);
  return out;
}

std::vector<std::pair<double, double>> points_of(const SvgElement& e) {
  std::vector<std::pair<double, double>> out;
  std::istringstream in(e.attributes.at("points"));
  for (std::string p; in >> p;) {
    const auto comma = p.find(',');
    out.emplace_back(std::stod(p.substr(0, comma)), std::stod(p.substr(comma + 1)));
  }
  return out;
}

/// A complete sequence by depth-first search over the independent replay (the tests' own path).
bool complete_sequence(AssemblyReplay& replay, const Structure& s, std::vector<PlannedTask>& out) {
  if (replay.complete()) return true;
  for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p) {
    const AssemblyReplay::Verdict v = replay.check(p);
    if (!v.feasible()) continue;
    replay.install(p);
    out.push_back({p, v.role, v.directions.front(), TaskAction::Install});
    if (complete_sequence(replay, s, out)) return true;
    out.pop_back();
    replay.remove(p);
  }
  return false;
}

/// The first `n` pieces of a complete sequence.
std::vector<PieceId> partial_state(const Structure& s, int n) {
  AssemblyReplay replay(s);
  std::vector<PlannedTask> tasks;
  EXPECT_TRUE(complete_sequence(replay, s, tasks));
  std::vector<PieceId> out;
  for (int k = 0; k < n; ++k)
    out.push_back(tasks[static_cast<std::size_t>(k)].piece);
  return out;
}

TEST(DrawingTest, GridHasOneShapePerUnitInItsKind) {
  const Structure s = io::read_truss_file(kDataDir / "nasa-102.json");
  const std::string svg_text = io::render_grid(s, io::ChartFormat::Svg);
  const Svg svg = parse_svg(svg_text);
  ASSERT_TRUE(svg.well_formed);
  EXPECT_EQ(svg.elements.front().name, "svg");
  EXPECT_EQ(svg.with_class("unit").size(), s.units().size());
  EXPECT_EQ(svg.with_class("tetra-up").size(),
            static_cast<std::size_t>(s.count_units(UnitKind::TetrahedronUp)));
  EXPECT_EQ(svg.with_class("tetra-down").size(),
            static_cast<std::size_t>(s.count_units(UnitKind::TetrahedronDown)));
  EXPECT_EQ(svg.with_class("octahedron").size(),
            static_cast<std::size_t>(s.count_units(UnitKind::Octahedron)));
  EXPECT_EQ(svg.with_class("pentahedron").size(),
            static_cast<std::size_t>(s.count_units(UnitKind::Pentahedron)));
  // Hexagons have 6 corners, triangles 3, half-hexagons 4; each cell is labelled "i,j".
  for (const SvgElement* e : svg.with_class("unit")) {
    const std::size_t corners = points_of(*e).size();
    EXPECT_EQ(corners, e->has_class("octahedron") ? 6u : e->has_class("pentahedron") ? 4u : 3u);
  }
  std::set<std::string> indices;
  for (const SvgElement* e : svg.with_class("cell-index"))
    indices.insert(e->text);
  for (const Unit& u : s.units())
    EXPECT_TRUE(indices.count(std::to_string(u.cell.i) + "," + std::to_string(u.cell.j)));
  // Deterministic.
  EXPECT_EQ(io::render_grid(s, io::ChartFormat::Svg), svg_text);
}

TEST(DrawingTest, ShapesPointAtTheirFaceNeighbours) {
  // A tetrahedron-up's triangle has its corner toward +X (down the drawing): the octahedral
  // cells across its faces are at (1,1), (1,-1) and (-2,0), which its edges face.
  const Structure s = generate::hexagon(1);
  const io::DrawingFrame f = io::drawing_frame(s);
  const Svg svg = parse_svg(io::render_grid(s, io::ChartFormat::Svg));
  for (const SvgElement* e : svg.with_class("tetra-up")) {
    double cx = 0, cy = 0, max_y = -1e9, min_y = 1e9;
    for (const auto& p : points_of(*e)) {
      cx += p.first / 3;
      cy += p.second / 3;
      max_y = std::max(max_y, p.second);
      min_y = std::min(min_y, p.second);
    }
    EXPECT_GT(max_y - cy, cy - min_y);  // the corner is below the centre
    const Cell c{static_cast<int>(std::lround(f.i_of(cy))),
                 static_cast<int>(std::lround(f.j_of(cx)))};
    EXPECT_EQ(s.unit(s.unit_at(c)).kind, UnitKind::TetrahedronUp);
  }
}

TEST(DrawingTest, StateFillsInstalledUnitsAndHighlightsTheFeasibleTasks) {
  const Structure s = io::read_truss_file(kDataDir / "rhombus-3x3.json");
  for (int n = 0; n <= 6; ++n) {
    const std::vector<PieceId> installed = partial_state(s, n);
    AssemblyReplay replay(s);
    for (PieceId p : installed)
      replay.install(p);
    int feasible = 0;
    for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p) {
      const AssemblyReplay::Verdict v = replay.check(p);
      if (!v.feasible()) continue;
      ++feasible;
    }
    const std::vector<io::DrawnTask> options = io::feasible_tasks(s, installed);
    ASSERT_EQ(static_cast<int>(options.size()), feasible) << n << " pieces";
    for (const io::DrawnTask& o : options)
      EXPECT_EQ(o.directions, replay.check(o.piece).directions) << piece_label(s.piece(o.piece));

    io::StateDrawing drawing;
    drawing.installed = installed;
    drawing.options = options;
    const Svg svg = parse_svg(io::render_state(s, drawing, io::ChartFormat::Svg));
    ASSERT_TRUE(svg.well_formed);
    EXPECT_EQ(svg.with_class("unit").size(), s.units().size());
    EXPECT_EQ(static_cast<int>(svg.with_class("option").size()), feasible);
    // Whole units installed: every installed piece but a lone octahedron half.
    std::map<UnitId, int> pieces_of_unit;
    for (PieceId p : installed)
      ++pieces_of_unit[s.piece(p).unit];
    std::size_t whole = 0, halves = 0;
    for (const auto& unit_and_count : pieces_of_unit) {
      const bool octahedron = s.unit(unit_and_count.first).kind == UnitKind::Octahedron;
      if (octahedron && unit_and_count.second == 1) {
        ++halves;
      } else {
        ++whole;
      }
    }
    EXPECT_EQ(svg.with_class("installed").size(), whole);
    EXPECT_EQ(svg.with_class("half-installed").size(), halves);
    for (const SvgElement* e : svg.with_class("installed"))
      EXPECT_NE(e->attributes.at("fill"), "none");
  }
}

TEST(DrawingTest, ClearanceLineLiesOnTheChosenTasksLine) {
  const Structure s = io::read_truss_file(kDataDir / "nasa-102.json");
  const io::DrawingFrame f = io::drawing_frame(s);
  const std::vector<PieceId> installed = partial_state(s, 8);
  int checked = 0;
  for (const io::DrawnTask& o : io::feasible_tasks(s, installed)) {
    for (Hour d : o.directions) {
      io::StateDrawing drawing;
      drawing.installed = installed;
      drawing.chosen = PlannedTask{o.piece, o.role, d, TaskAction::Install};
      const Svg svg = parse_svg(io::render_state(s, drawing, io::ChartFormat::Svg));
      ASSERT_TRUE(svg.well_formed);
      const auto lines = svg.with_class("clearance-line");
      ASSERT_EQ(lines.size(), 1u);
      const auto ends = points_of(*lines.front());
      ASSERT_EQ(ends.size(), 2u);
      const Cell c = s.piece(o.piece).cell;
      const Cell k = clock_offset(d);
      for (const auto& p : ends) {
        const double x = f.i_of(p.second);
        const double y = f.j_of(p.first);
        EXPECT_NEAR((x - c.i) * k.i + 3.0 * (y - c.j) * k.j, 0.0, 1e-3);
      }
      EXPECT_GT(std::hypot(ends[0].first - ends[1].first, ends[0].second - ends[1].second), 100.0);
      EXPECT_EQ(svg.with_class("robot-side").size(), 1u);
      EXPECT_EQ(svg.with_class("approach").size(), 1u);
      // The shaded side holds the approach arrow's tail: the robot's side.
      const auto tail = points_of(*svg.with_class("approach").front()).front();
      EXPECT_GT((f.i_of(tail.second) - c.i) * k.i + 3.0 * (f.j_of(tail.first) - c.j) * k.j, 0.0);
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
}

TEST(DrawingTest, PlanNumbersEveryStepAndDrawsItsArrows) {
  for (const char* name : {"hexagon-1.json", "rhombus-3x3.json", "nasa-102.json"}) {
    const Structure s = io::read_truss_file(kDataDir / name);
    AssemblyReplay replay(s);
    std::vector<PlannedTask> tasks;
    ASSERT_TRUE(complete_sequence(replay, s, tasks)) << name;
    PlanScenario scenario;
    const std::string text = io::render_plan(s, tasks, scenario, io::ChartFormat::Svg);
    const Svg svg = parse_svg(text);
    ASSERT_TRUE(svg.well_formed) << name;
    std::multiset<std::string> steps;
    for (const SvgElement* e : svg.with_class("step"))
      steps.insert(e->text);
    ASSERT_EQ(steps.size(), tasks.size()) << name;
    for (std::size_t k = 1; k <= tasks.size(); ++k)
      EXPECT_EQ(steps.count(std::to_string(k)), 1u) << name << " step " << k;
    EXPECT_EQ(svg.with_class("arrow").size(), tasks.size());
    EXPECT_TRUE(svg.with_class("removal").empty());
    EXPECT_EQ(io::render_plan(s, tasks, scenario, io::ChartFormat::Svg), text);
  }
}

TEST(DrawingTest, PlanMarksRemovals) {
  const Structure s = generate::hexagon(1);
  AssemblyReplay replay(s);
  std::vector<PlannedTask> tasks;
  ASSERT_TRUE(complete_sequence(replay, s, tasks));
  // The disassembly: the assembly backwards, each a removal.
  PlanScenario scenario;
  scenario.kind = PlanKind::Disassembly;
  std::vector<PlannedTask> removals(tasks.rbegin(), tasks.rend());
  for (PlannedTask& t : removals) {
    scenario.start.insert(scenario.start.begin(), t.piece);
    t.action = TaskAction::Remove;
  }
  const Svg svg = parse_svg(io::render_plan(s, removals, scenario, io::ChartFormat::Svg));
  ASSERT_TRUE(svg.well_formed);
  EXPECT_EQ(svg.with_class("removal").size(), 2 * removals.size());  // number and arrow
  EXPECT_EQ(svg.with_class("installed").size(), s.units().size());
}

/// The pixel direction, in `f`, of the cell offset (di, dj), unit length.
std::pair<double, double> pixel_direction(const io::DrawingFrame& f, double di, double dj) {
  const double x = f.x(dj) - f.x(0);
  const double y = f.y(di) - f.y(0);
  const double length = std::hypot(x, y);
  return {x / length, y / length};
}

/// The centre of the clock rose's ring and the unit direction from it to its label of `clock`.
struct Rose {
  std::pair<double, double> centre;
  std::map<int, std::pair<double, double>> toward;
};
Rose clock_rose(const Svg& svg) {
  Rose rose;
  for (const SvgElement* e : svg.with_class("ring")) {
    const auto ring = points_of(*e);
    for (const auto& p : ring) {
      rose.centre.first += p.first / static_cast<double>(ring.size());
      rose.centre.second += p.second / static_cast<double>(ring.size());
    }
  }
  for (int clock : {12, 3, 6, 9}) {
    const auto labels = svg.with_class("hour-" + std::to_string(clock));
    EXPECT_EQ(labels.size(), 1u) << clock;
    if (labels.size() != 1u) continue;
    EXPECT_EQ(labels.front()->text, std::to_string(clock));
    const double x = std::stod(labels.front()->attributes.at("x")) - rose.centre.first;
    const double y = std::stod(labels.front()->attributes.at("y")) - rose.centre.second;
    rose.toward[clock] = {x / std::hypot(x, y), y / std::hypot(x, y)};
  }
  return rose;
}

double dot(std::pair<double, double> a, std::pair<double, double> b) {
  return a.first * b.first + a.second * b.second;
}

TEST(DrawingTest, EveryDrawingHasAClockRoseThatLaysTheHoursAsTheModelDoes) {
  const Structure s = io::read_truss_file(kDataDir / "hexagon-1.json");
  const io::DrawingFrame f = io::drawing_frame(s);
  AssemblyReplay replay(s);
  std::vector<PlannedTask> tasks;
  ASSERT_TRUE(complete_sequence(replay, s, tasks));
  io::StateDrawing state;
  state.chosen = tasks.front();
  for (const std::string& text :
       {io::render_grid(s, io::ChartFormat::Svg), io::render_state(s, state, io::ChartFormat::Svg),
        io::render_plan(s, tasks, PlanScenario{}, io::ChartFormat::Svg)}) {
    const Svg svg = parse_svg(text);
    ASSERT_TRUE(svg.well_formed);
    const Rose rose = clock_rose(svg);
    ASSERT_EQ(rose.toward.size(), 4u);
    // Hours 12 and 6 lie where CLOCK[12] and CLOCK[6] point on the page (down and up); 3 and 9
    // halfway between CLOCK[2] and CLOCK[4] (right), CLOCK[8] and CLOCK[10] (left).
    const auto along = [&f](Hour a, Hour b) {
      const Cell sum = clock_offset(a) + clock_offset(b);
      return pixel_direction(f, sum.i, sum.j);
    };
    const auto hour = [](int clock) { return Hour::from_clock(clock); };
    EXPECT_GT(dot(rose.toward.at(12), along(hour(12), hour(12))), 0.999);
    EXPECT_GT(dot(rose.toward.at(6), along(hour(6), hour(6))), 0.999);
    EXPECT_GT(dot(rose.toward.at(3), along(hour(2), hour(4))), 0.999);
    EXPECT_GT(dot(rose.toward.at(9), along(hour(8), hour(10))), 0.999);
    EXPECT_GT(rose.toward.at(12).second, 0.999);  // 12 down the page
    EXPECT_GT(rose.toward.at(3).first, 0.999);    // 3 right
    // The running arrow starts near 12 and ends near 3: counter-clockwise on the page.
    const auto running = svg.with_class("running");
    ASSERT_FALSE(running.empty());
    const auto arc = points_of(*running.front());
    const auto from_centre = [&rose](std::pair<double, double> p) {
      const double x = p.first - rose.centre.first;
      const double y = p.second - rose.centre.second;
      return std::pair{x / std::hypot(x, y), y / std::hypot(x, y)};
    };
    EXPECT_GT(dot(from_centre(arc.front()), rose.toward.at(12)),
              dot(from_centre(arc.front()), rose.toward.at(3)));
    EXPECT_GT(dot(from_centre(arc.back()), rose.toward.at(3)),
              dot(from_centre(arc.back()), rose.toward.at(12)));
  }
}

TEST(DrawingTest, ApproachArrowComesFromItsHourOnTheRose) {
  // The case: P12(-2,0) is approached from hour 6 (P_m from m+6), which lies up the
  // page, so its arrow comes down from above, and the label names hour 6.
  const Structure s = io::read_truss_file(kDataDir / "hexagon-1.json");
  const io::DrawingFrame f = io::drawing_frame(s);
  for (const io::DrawnTask& o : io::feasible_tasks(s, {})) {
    for (Hour d : o.directions) {
      io::StateDrawing drawing;
      drawing.chosen = PlannedTask{o.piece, o.role, d, TaskAction::Install};
      const Svg svg = parse_svg(io::render_state(s, drawing, io::ChartFormat::Svg));
      ASSERT_TRUE(svg.well_formed);
      const auto shaft = points_of(*svg.with_class("approach").front());
      const double x = shaft.front().first - shaft.back().first;
      const double y = shaft.front().second - shaft.back().second;
      const std::pair<double, double> from{x / std::hypot(x, y), y / std::hypot(x, y)};
      const Cell k = clock_offset(d);
      EXPECT_GT(dot(from, pixel_direction(f, k.i, k.j)), 0.999);
      const std::string label = piece_label(s.piece(o.piece));
      EXPECT_EQ(svg.with_class("chosen-label").front()->text,
                label + " from " + to_string(d) + " o'clock");
      if (label == "P12(-2,0)") {
        EXPECT_EQ(d, Hour::from_clock(6));
        const Rose rose = clock_rose(svg);
        EXPECT_GT(dot(from, rose.toward.at(6)), 0.999);
        EXPECT_LT(from.second, -0.999);  // from above
      }
    }
  }
}

/// The pairs of labels that overlap, as "a / b" lines.
std::string overlapping(const std::vector<io::PlacedLabel>& labels) {
  std::string out;
  for (std::size_t a = 0; a < labels.size(); ++a) {
    for (std::size_t b = a + 1; b < labels.size(); ++b) {
      if (labels[a].box.overlap(labels[b].box) > 0.0)
        out += labels[a].cls + " \"" + labels[a].text + "\" / " + labels[b].cls + " \"" +
               labels[b].text + "\"\n";
    }
  }
  return out;
}

bool inside(const io::LabelBox& box, const io::DrawingFrame& f) {
  return box.x0 >= f.box_x0 && box.x1 <= f.box_x1 && box.y0 >= f.box_y0 && box.y1 <= f.box_y1;
}

TEST(DrawingTest, AChosenTasksLabelClearsTheCellIndicesTheTitleAndTheOptions) {
  // Every task each truss allows, from every hour: among them the T^(-1,-1) from 10 on
  // the NASA truss (it lay on "1,-3"), P8(-2,0) from 8 (on "-4,-2") and hexagon-1's P12(-2,0)
  // from 6 (on the title).
  for (const char* name : {"hexagon-1.json", "rhombus-3x3.json", "nasa-102.json"}) {
    const Structure s = io::read_truss_file(kDataDir / name);
    const io::DrawingFrame f = io::drawing_frame(s);
    for (std::size_t p = 0; p < s.pieces().size(); ++p) {
      const Piece& piece = s.pieces()[p];
      // A tetrahedron from any hour; a P_m piece from m + 6 (a first half, a pentahedron) or m
      // (a second half).
      std::vector<Hour> hours = {piece.apex.opposite(), piece.apex};
      if (piece.is_tetrahedron()) hours.assign(kAllHours.begin(), kAllHours.end());
      for (Hour d : hours) {
        io::StateDrawing drawing;
        drawing.chosen =
            PlannedTask{static_cast<PieceId>(p), TaskRole::Tetrahedron, d, TaskAction::Install};
        const std::vector<io::PlacedLabel> labels = io::state_labels(s, drawing);
        const auto chosen = std::find_if(labels.begin(), labels.end(),
                                         [](const auto& l) { return l.cls == "chosen-label"; });
        ASSERT_NE(chosen, labels.end());
        const std::string what = std::string(name) + ": " + chosen->text;
        EXPECT_TRUE(inside(chosen->box, f)) << what;
        EXPECT_EQ(overlapping(labels), "") << what;
      }
    }
  }
  // The interactive planner's drawing: every option numbered, one of them chosen.
  const Structure s = io::read_truss_file(kDataDir / "nasa-102.json");
  for (int done : {0, 8, 20}) {
    io::StateDrawing drawing;
    drawing.installed = partial_state(s, done);
    drawing.options = io::feasible_tasks(s, drawing.installed);
    for (std::size_t k = 0; k < drawing.options.size(); ++k)
      drawing.options[k].label = std::to_string(k + 1);
    for (const io::DrawnTask& o : drawing.options) {
      for (Hour d : o.directions) {
        drawing.chosen = PlannedTask{o.piece, o.role, d, TaskAction::Install};
        EXPECT_EQ(overlapping(io::state_labels(s, drawing)), "")
            << done << " tasks done, " << piece_label(s.piece(o.piece)) << " from " << to_string(d);
      }
    }
  }
}

TEST(DrawingTest, RepairPlanMarksItsReplacedStrut) {
  const Structure s = io::read_truss_file(kDataDir / "hexagon-1.json");
  const io::DrawingFrame f = io::drawing_frame(s);
  AssemblyReplay replay(s);
  std::vector<PlannedTask> assembly;
  ASSERT_TRUE(complete_sequence(replay, s, assembly));
  // A repair: the last piece off, a strut of it replaced, the piece back on.
  PlanScenario scenario;
  scenario.kind = PlanKind::Repair;
  for (const PlannedTask& t : assembly)
    scenario.start.push_back(t.piece);
  const PlannedTask last = assembly.back();
  scenario.replaced_strut = s.piece(last.piece).struts.front();
  std::vector<PlannedTask> tasks = {last, last};
  tasks.front().action = TaskAction::Remove;
  const Svg svg = parse_svg(io::render_plan(s, tasks, scenario, io::ChartFormat::Svg));
  ASSERT_TRUE(svg.well_formed);
  const auto bars = svg.with_class("replaced-strut");
  ASSERT_EQ(bars.size(), 1u);
  const Strut& strut = s.strut(scenario.replaced_strut);
  const auto ends = points_of(*bars.front());
  ASSERT_EQ(ends.size(), 2u);
  for (const auto& [end, node] : {std::pair{ends[0], strut.a}, std::pair{ends[1], strut.b}}) {
    EXPECT_NEAR(end.first, f.x(s.node(node).cell.j), 1e-2);
    EXPECT_NEAR(end.second, f.y(s.node(node).cell.i), 1e-2);
  }
  const auto label = svg.with_class("replaced-strut-label");
  ASSERT_EQ(label.size(), 1u);
  EXPECT_EQ(label.front()->text,
            "strut " + std::to_string(scenario.replaced_strut) + " replaced after step 1");
  bool in_legend = false;
  for (const SvgElement* e : svg.with_class("legend"))
    in_legend = in_legend || e->text.find("replaced strut") != std::string::npos;
  EXPECT_TRUE(in_legend);
  const std::vector<io::PlacedLabel> labels = io::plan_labels(s, tasks, scenario);
  EXPECT_EQ(overlapping(labels), "");
  for (const io::PlacedLabel& l : labels) {
    if (l.cls == "replaced-strut-label" || l.cls.rfind("step", 0) == 0) {
      EXPECT_TRUE(inside(l.box, f)) << l.text;
    }
  }
  // An assembly has no strut to mark.
  EXPECT_TRUE(parse_svg(io::render_plan(s, assembly, PlanScenario{}, io::ChartFormat::Svg))
                  .with_class("replaced-strut")
                  .empty());
}

TEST(DrawingTest, BarChartValuesAndTheOptimumLabelDoNotOverlap) {
  // compare's matrix: each plan optimal in its own term, so a bar in every group ends on the
  // optimum's line (the last one's value lay under the word "optimum"); the others are as tall as
  // their neighbours, with values wider than a bar (they lay on each other).
  io::BarChart chart;
  chart.series = {"rotation", "translation", "time", "energy", "stability"};
  for (std::size_t g = 0; g < chart.series.size(); ++g) {
    chart.groups.push_back("min " + chart.series[g] + " plan");
    std::vector<double> row;
    for (std::size_t k = 0; k < chart.series.size(); ++k)
      row.push_back(k == g ? 1.0 : 12.0 + 0.11 * static_cast<double>(k + g));
    chart.values.push_back(row);
  }
  chart.values[1][2] = INFINITY;
  chart.reference = 1.0;
  chart.reference_label = "optimum";
  const std::vector<io::PlacedLabel> labels = io::bar_chart_labels(chart);
  EXPECT_EQ(labels.size(), chart.series.size() * chart.groups.size() + chart.series.size() + 1);
  EXPECT_EQ(overlapping(labels), "");
  EXPECT_EQ(
      std::count_if(labels.begin(), labels.end(),
                    [](const auto& l) { return l.cls == "reference" && l.text == "optimum"; }),
      1);
}

TEST(DrawingTest, PngHasTheSignatureAndTheFramesSize) {
  const Structure s = io::read_truss_file(kDataDir / "nasa-102.json");
  const io::DrawingFrame f = io::drawing_frame(s);
  io::StateDrawing drawing;
  drawing.installed = partial_state(s, 5);
  drawing.options = io::feasible_tasks(s, drawing.installed);
  for (const std::string& png : {io::render_grid(s, io::ChartFormat::Png),
                                 io::render_state(s, drawing, io::ChartFormat::Png)}) {
    ASSERT_GT(png.size(), 24u);
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    const auto be32 = [&png](std::size_t at) {
      return (static_cast<unsigned>(static_cast<unsigned char>(png[at])) << 24) |
             (static_cast<unsigned>(static_cast<unsigned char>(png[at + 1])) << 16) |
             (static_cast<unsigned>(static_cast<unsigned char>(png[at + 2])) << 8) |
             static_cast<unsigned>(static_cast<unsigned char>(png[at + 3]));
    };
    EXPECT_EQ(png.substr(12, 4), "IHDR");
    EXPECT_EQ(be32(16), static_cast<unsigned>(std::ceil(f.width)));
    EXPECT_EQ(be32(20), static_cast<unsigned>(std::ceil(f.height)));
  }
}

/// The DOT vertices with `word` in their class.
int dot_vertices(const std::string& dot, const std::string& word) {
  int n = 0;
  std::istringstream in(dot);
  for (std::string line; std::getline(in, line);) {
    const auto at = line.find("[class=\"");
    if (at == std::string::npos) continue;
    const auto end = line.find('"', at + 8);
    std::istringstream words(line.substr(at + 8, end - at - 8));
    for (std::string w; words >> w;)
      n += w == word ? 1 : 0;
  }
  return n;
}

TEST(DrawingTest, StateGraphHasTheSuccessorsOfTheRuleTablesAndMarksDeadEnds) {
  const Structure s = generate::hexagon(1);
  const RuleTables<1> rules(s);
  // The empty state: every first piece is a successor; the lone tetrahedra are dead ends.
  std::set<Bits<1>, bool (*)(const Bits<1>&, const Bits<1>&)> successors(
      [](const Bits<1>& a, const Bits<1>& b) { return a < b; });
  rules.for_each_successor(
      Bits<1>{}, [&successors](int, const Bits<1>& next, unsigned) { successors.insert(next); });
  const std::string dot = io::state_graph_dot(s, {}, 1);
  EXPECT_EQ(dot.rfind("// ", 0), 0u);
  EXPECT_NE(dot.find("digraph state_graph {"), std::string::npos);
  EXPECT_EQ(dot_vertices(dot, "current"), 1);
  EXPECT_EQ(dot_vertices(dot, "successor"), static_cast<int>(successors.size()));
  EXPECT_EQ(dot_vertices(dot, "predecessor"), 0);
  int tetrahedra = 0;
  for (const Piece& p : s.pieces())
    tetrahedra += p.is_tetrahedron() ? 1 : 0;
  EXPECT_EQ(dot_vertices(dot, "dead-end"), tetrahedra);
  EXPECT_EQ(io::state_graph_dot(s, {}, 1), dot);

  // A lone tetrahedron: the current state is a dead end, its one predecessor is the empty state,
  // and its successors are what the rule tables give.
  for (const Piece& p : s.pieces()) {
    if (!p.is_tetrahedron()) continue;
    const PieceId id = static_cast<PieceId>(&p - s.pieces().data());
    const std::string lone = io::state_graph_dot(s, {id}, 1);
    EXPECT_EQ(dot_vertices(lone, "current"), 1);
    EXPECT_NE(lone.find("class=\"current dead-end\""), std::string::npos) << piece_label(p);
    EXPECT_EQ(dot_vertices(lone, "predecessor"), 1);
  }
}

TEST(DrawingTest, StateGraphCountsMatchAtDepthTwo) {
  const Structure s = io::read_truss_file(kDataDir / "rhombus-3x3.json");
  const RuleTables<1> rules(s);
  const std::vector<PieceId> installed = partial_state(s, 4);
  // The state's bits, by installing through the rules.
  Bits<1> state{};
  for (PieceId p : installed) {
    bool done = false;
    rules.for_each_successor(state, [&](int r, const Bits<1>& next, unsigned) {
      if (!done && rules.rule(r).piece == p) {
        state = next;
        done = true;
      }
    });
    ASSERT_TRUE(done);
  }
  std::vector<Bits<1>> level1, all;
  const auto add = [](std::vector<Bits<1>>& v, const Bits<1>& b) {
    for (const Bits<1>& x : v) {
      if (x == b) return false;
    }
    v.push_back(b);
    return true;
  };
  rules.for_each_successor(state, [&](int, const Bits<1>& next, unsigned) {
    add(level1, next);
    add(all, next);
  });
  for (const Bits<1>& b : level1) {
    rules.for_each_successor(b, [&](int, const Bits<1>& next, unsigned) { add(all, next); });
  }
  std::vector<Bits<1>> back;
  rules.for_each_predecessor(state, [&](int, const Bits<1>& prev, unsigned) { add(back, prev); });
  const std::string dot = io::state_graph_dot(s, installed, 2);
  EXPECT_EQ(dot_vertices(dot, "successor"), static_cast<int>(all.size()));
  EXPECT_EQ(dot_vertices(dot, "depth1"),
            static_cast<int>(level1.size()) + static_cast<int>(back.size()));
}

TEST(DrawingTest, StateProblemNamesThePiece) {
  const Structure s = io::read_truss_file(kDataDir / "rhombus-3x3.json");
  PieceId p2 = kNone, p4 = kNone, p8 = kNone;
  for (const Piece& p : s.pieces()) {
    if (p.kind != PieceKind::HalfOctahedron) continue;
    const PieceId id = static_cast<PieceId>(&p - s.pieces().data());
    if (p.apex.clock() == 2) p2 = id;
    if (p.apex.clock() == 4) p4 = id;
    if (p.apex.clock() == 8) p8 = id;
  }
  EXPECT_EQ(io::state_problem(s, {p2, p8}), "");
  EXPECT_NE(io::state_problem(s, {p2, p4}).find(piece_label(s.piece(p4))), std::string::npos);
  EXPECT_NE(io::state_problem(s, {p2, p2}).find("twice"), std::string::npos);
  EXPECT_THROW(
      io::render_state(s, io::StateDrawing{"", {p2, p4}, {}, std::nullopt}, io::ChartFormat::Svg),
      std::invalid_argument);
}

}  // namespace
