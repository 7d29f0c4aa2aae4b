// Drawings of the hexagonal grid (docs/model.md section 1), of an assembly state (installed
// pieces, the feasible next tasks, the clearance line of a chosen task, docs/model.md section 5)
// and of a whole plan (step numbers and approach arrows), as SVG or PNG; and the neighbourhood of
// a state in the state graph as DOT. docs/drawings.md says what each mark means.
//
// The grid is the graph of face contacts: each unit a shape at its
// cell, the shapes facing their face-neighbours across the gaps between them. An octahedron is a
// hexagon whose six edges face the tetrahedra across its six lateral faces; a tetrahedron is a
// triangle whose edges face the octahedral cells across its three lateral faces (with line i
// running down the drawing, a tetrahedron-up points down and a tetrahedron-down up); a peripheral
// pentahedron or half octahedron P_m is the half of the hexagon that holds the faces at hours
// m-2, m and m+2, its round side toward hour m. Every cell is labelled "i,j".
//
// The renderers are pure: the same input gives the same bytes (SVG and DOT are written as text,
// PNG is drawn by cairo). Callers write the bytes with write_file_atomically. Every SVG element
// a reader may want to count carries a class: "unit tetra-up|tetra-down|octahedron|pentahedron"
// with "installed" (whole unit) or "half" (one half of an octahedron, drawn on top as a
// "half-installed" shape), "option" for a highlighted feasible task, "clearance-line",
// "robot-side", "arrow" (approach arrows, "arrow approach" for a chosen task's, "arrow task"
// for a plan's, with "removal" for removals), "step" for a plan's step numbers, "cell-index",
// "replaced-strut" for a repair's strut, "clock-rose" for the clock in the legend band.
//
// Clock hours lie on the page as the model defines them (core/cell.hpp: CLOCK[12] = (2, 0), line
// i growing): 12 points down, 3 right, 6 up and 9 left, so the hours run counter-clockwise; every
// picture shows this on a small clock rose. A task "from hour h" has the robot on hour h's side
// of its cell: its approach arrow comes in from there.
//
// Labels that could land on others (a chosen task's, option numbers, step numbers, the replaced
// strut's) are placed by label_placement.hpp's rule, clear of the cell indices, the titles and
// each other, inside the plotting box.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "trussplan/core/structure.hpp"
#include "trussplan/io/charts.hpp"
#include "trussplan/io/label_placement.hpp"
#include "trussplan/search/budget.hpp"
#include "trussplan/search/planner.hpp"

namespace trussplan::io {

/// Where cell (i, j) lies in a drawing of a structure, in pixels: x = left + j * column_px,
/// y = top + i * line_px (line i runs down the drawing, column j right, docs/model.md section 1).
/// Every drawing of one structure uses the same frame.
struct DrawingFrame {
  double width = 0.0;
  double height = 0.0;
  double left = 0.0;
  double top = 0.0;
  double column_px = 0.0;
  double line_px = 0.0;
  /// The plotting box (the clearance line is drawn across it).
  double box_x0 = 0.0, box_y0 = 0.0, box_x1 = 0.0, box_y1 = 0.0;

  double x(double j) const { return left + j * column_px; }
  double y(double i) const { return top + i * line_px; }
  /// The (fractional) cell coordinates of a pixel.
  double i_of(double y_px) const { return (y_px - top) / line_px; }
  double j_of(double x_px) const { return (x_px - left) / column_px; }
};
DrawingFrame drawing_frame(const Structure& structure);

/// A feasible task as a drawing shows it: the piece, its role and the approach directions the
/// rules allow now; `label` (e.g. its number in a printed list) is written beside it.
struct DrawnTask {
  PieceId piece = kNone;
  TaskRole role = TaskRole::Tetrahedron;
  std::vector<Hour> directions;
  std::string label;
};

/// Whether `installed` (in any order) is a state: no piece twice, at most the two opposite
/// halves of an octahedron, no octahedron half beside a whole-unit piece. "" when it is, else
/// what is wrong, naming the piece ("P4(1,1) cannot join P8(1,1) in one octahedron").
std::string state_problem(const Structure& structure, const std::vector<PieceId>& installed);

/// The tasks the production rules allow after `installed` (a state), in the rule tables' order
/// (by unit, then apex hour), each with its feasible directions; the empty state allows every
/// first piece.
std::vector<DrawnTask> feasible_tasks(const Structure& structure,
                                      const std::vector<PieceId>& installed);

/// The structure alone: every unit in its shape and kind colour, with its cell index.
std::string render_grid(const Structure& structure, ChartFormat format);

struct StateDrawing {
  std::string title;  // empty: the structure's name and the number of pieces installed
  std::vector<PieceId> installed;
  /// Highlighted feasible tasks (one outline each, with its label).
  std::vector<DrawnTask> options;
  /// A task to show with its clearance test (docs/model.md section 5): its piece outlined, the line
  /// through its cell beyond which nothing may lie, the robot's side shaded, and the approach
  /// arrow.
  std::optional<PlannedTask> chosen;
};
std::string render_state(const Structure& structure, const StateDrawing& drawing,
                         ChartFormat format);
/// Every text of render_state's drawing as it is placed (tests check that none overlap).
std::vector<PlacedLabel> state_labels(const Structure& structure, const StateDrawing& drawing);

/// A whole plan: the scenario's starting pieces filled, every task's step number (1-based) on
/// its piece (an octahedron's two halves carry one number each) and its approach arrow; removals
/// in red. A repair's replaced strut is a purple bar between its nodes' cells, labelled with the
/// step after which it is replaced.
std::string render_plan(const Structure& structure, const std::vector<PlannedTask>& tasks,
                        const PlanScenario& scenario, ChartFormat format,
                        const std::string& title = "");
/// Every text of render_plan's drawing as it is placed.
std::vector<PlacedLabel> plan_labels(const Structure& structure,
                                     const std::vector<PlannedTask>& tasks,
                                     const PlanScenario& scenario, const std::string& title = "");

/// DOT text of the state graph around `installed`: the state itself ("current"), its successors
/// to `depth` tasks ahead and its predecessors to `depth` tasks back. Each vertex is labelled by
/// the text grid drawing of its partial structure (monospace), each edge by the task's piece and
/// its approach hours. States from which the complete truss cannot be reached are marked dead ends
/// (class "dead-end", red); working that out takes the backward enumeration, within `budget` (when
/// it stops, nothing is marked and the text says so in a comment).
std::string state_graph_dot(const Structure& structure, const std::vector<PieceId>& installed,
                            int depth, const Budget& budget = {});

}  // namespace trussplan::io
