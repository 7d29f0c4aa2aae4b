#include "trussplan/io/drawings.hpp"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <utility>

#include "cairo_output.hpp"
#include "trussplan/io/grid_drawing.hpp"
#include "trussplan/io/label_placement.hpp"
#include "trussplan/search/enumerate.hpp"
#include "trussplan/search/rules.hpp"
#include "trussplan/search/state_set.hpp"

namespace trussplan::io {
namespace {

// ---------------------------------------------------------------------------------------------
// Geometry of the drawing.

/// Side of a hexagon (and of a triangle) in pixels: one column of the grid.
constexpr double kSide = 70.0;
/// Shapes are drawn this much smaller than the tiling they come from, leaving gaps between them.
constexpr double kShrink = 0.88;
constexpr double kMargin = 1.2 * kSide;
constexpr double kTitleHeight = 44.0;
/// Two lines of legend beside the clock rose.
constexpr double kLegendHeight = 76.0;
/// The clock rose: its ring's radius, and the width its hour labels and caption take at the
/// right end of the legend band.
constexpr double kRoseRadius = 18.0;
constexpr double kRoseBandWidth = 150.0;
constexpr double kMinWidth = 760.0;
const double kSqrt3 = std::sqrt(3.0);
constexpr double kPi = 3.14159265358979323846;

struct Point {
  double x = 0.0;
  double y = 0.0;
};
Point operator+(Point a, Point b) {
  return {a.x + b.x, a.y + b.y};
}
Point operator*(double k, Point a) {
  return {k * a.x, k * a.y};
}

/// The unit vector of an angle in degrees, in drawing coordinates (y down).
Point unit_vector(double degrees) {
  const double r = degrees * kPi / 180.0;
  return {std::cos(r), std::sin(r)};
}
/// The drawing angle of a clock hour (any, for the rose): 12 points down the drawing (+X, line i
/// growing), 3 o'clock right (+Y), 6 up; heading 30h from +X toward +Y, so that with y down the
/// hours run counter-clockwise on the page.
double clock_angle(double clock) {
  return 90.0 - 30.0 * clock;
}
double hour_angle(Hour h) {
  return clock_angle(h.clock());
}
Point toward(Hour h) {
  return unit_vector(hour_angle(h));
}

std::vector<Point> regular(Point centre, double radius, std::initializer_list<double> angles) {
  std::vector<Point> out;
  for (double a : angles)
    out.push_back(centre + radius * unit_vector(a));
  return out;
}

std::vector<Point> hexagon_shape(Point c, double scale = kShrink) {
  return regular(c, kSide * scale, {0, 60, 120, 180, 240, 300});
}
std::vector<Point> triangle_shape(Point c, bool up_tetrahedron, double scale = kShrink) {
  const double r = kSide / kSqrt3 * scale;
  return up_tetrahedron ? regular(c, r, {90, 210, 330}) : regular(c, r, {270, 30, 150});
}
/// The half of the hexagon holding the faces at hours m-2, m, m+2.
std::vector<Point> half_shape(Point c, Hour apex, double scale = kShrink) {
  const double t = hour_angle(apex);
  return regular(c, kSide * scale, {t - 90, t - 30, t + 30, t + 90});
}

// ---------------------------------------------------------------------------------------------
// A scene: what both the SVG writer and cairo draw.

struct Rgb {
  int r = 0, g = 0, b = 0;
};
constexpr Rgb kBlack{30, 30, 30};
constexpr Rgb kGrey{110, 110, 110};
constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kOption{200, 30, 160};
constexpr Rgb kChosen{150, 20, 20};
constexpr Rgb kRobotSide{214, 39, 40};
constexpr Rgb kInstall{20, 20, 20};
constexpr Rgb kRemoval{214, 39, 40};
constexpr Rgb kReplaced{120, 40, 200};

/// Kind colours: the full colour marks an installed unit (and every unit of the plain grid), the
/// pale one a unit not yet installed.
Rgb kind_colour(UnitKind kind) {
  switch (kind) {
    case UnitKind::TetrahedronUp:
      return {120, 166, 216};
    case UnitKind::TetrahedronDown:
      return {140, 200, 120};
    case UnitKind::Octahedron:
      return {244, 170, 90};
    case UnitKind::Pentahedron:
      return {236, 206, 90};
  }
  return kGrey;
}
Rgb pale(Rgb c) {
  return {255 - (255 - c.r) / 5, 255 - (255 - c.g) / 5, 255 - (255 - c.b) / 5};
}

const char* kind_class(UnitKind kind) {
  switch (kind) {
    case UnitKind::TetrahedronUp:
      return "tetra-up";
    case UnitKind::TetrahedronDown:
      return "tetra-down";
    case UnitKind::Octahedron:
      return "octahedron";
    case UnitKind::Pentahedron:
      return "pentahedron";
  }
  return "unit";
}

struct Paint {
  std::optional<Rgb> fill;
  double fill_opacity = 1.0;
  std::optional<Rgb> stroke;
  double width = 1.0;
  bool dashed = false;
};

struct Element {
  enum class Kind { Polygon, Polyline, Text };
  Kind kind = Kind::Polygon;
  std::string cls;
  std::vector<Point> points;  // a text's anchor (its centre) is points[0]
  Paint paint;
  std::string text;
  double size = 10.0;
  bool bold = false;
  Rgb colour = kBlack;
  std::string title;  // an SVG tooltip
  LabelBox box;       // a text's extent
};

/// Where a label of `extent`'s size goes to lie beside the point p in the unit direction v:
/// wholly on v's side of the line through p square to v, `gap` clear of it.
Point beside(Point p, Point v, const LabelBox& extent, double gap) {
  const double reach = std::abs(v.x) * extent.width() / 2 + std::abs(v.y) * extent.height() / 2;
  return p + (reach + gap) * v;
}

/// `preferred`, then the places of a grid around `centre` (steps of half the label's width
/// across, its height down), nearest first: where a crowded drawing leaves no preferred place
/// free, the label still finds the nearest free one.
std::vector<Point> then_nearby(std::vector<Point> preferred, Point centre, const LabelBox& extent) {
  std::vector<Point> nearby;
  for (int row = -6; row <= 6; ++row) {
    for (int column = -4; column <= 4; ++column)
      nearby.push_back(centre + Point{column * extent.width() / 2, row * extent.height()});
  }
  const auto distance = [centre](Point p) { return std::hypot(p.x - centre.x, p.y - centre.y); };
  std::stable_sort(nearby.begin(), nearby.end(),
                   [&distance](Point a, Point b) { return distance(a) < distance(b); });
  preferred.insert(preferred.end(), nearby.begin(), nearby.end());
  return preferred;
}

/// Candidate places of a piece's own label (a step number, an option's number) around its
/// anchor p: below it, then further down (a second label on the piece stacks under the first),
/// right, left and above, then nearby.
std::vector<Point> around(Point p, const LabelBox& extent) {
  constexpr double kGap = 5.0;
  const Point down{0, 1};
  const double line = extent.height();
  return then_nearby({beside(p, down, extent, kGap), beside(p, down, extent, kGap + line),
                      beside(p, down, extent, kGap + 2 * line), beside(p, {1, 0}, extent, kGap),
                      beside(p, {-1, 0}, extent, kGap), beside(p, {0, -1}, extent, kGap)},
                     p, extent);
}

/// How far from p along the unit direction u the plotting box reaches.
double room_along(const DrawingFrame& f, Point p, Point u) {
  double room = std::numeric_limits<double>::infinity();
  if (u.x > 1e-9) room = std::min(room, (f.box_x1 - p.x) / u.x);
  if (u.x < -1e-9) room = std::min(room, (f.box_x0 - p.x) / u.x);
  if (u.y > 1e-9) room = std::min(room, (f.box_y1 - p.y) / u.y);
  if (u.y < -1e-9) room = std::min(room, (f.box_y0 - p.y) / u.y);
  return room;
}

class Scene {
 public:
  explicit Scene(const DrawingFrame& f) : frame_(f) {}
  const DrawingFrame& frame() const { return frame_; }
  const std::vector<Element>& elements() const { return elements_; }

  void polygon(std::string cls, std::vector<Point> points, Paint paint, std::string title = "") {
    Element e;
    e.kind = Element::Kind::Polygon;
    e.cls = std::move(cls);
    e.points = std::move(points);
    e.paint = paint;
    e.title = std::move(title);
    elements_.push_back(std::move(e));
  }
  void polyline(std::string cls, std::vector<Point> points, Paint paint) {
    Element e;
    e.kind = Element::Kind::Polyline;
    e.cls = std::move(cls);
    e.points = std::move(points);
    e.paint = paint;
    elements_.push_back(std::move(e));
  }
  void text(std::string cls, std::string s, Point at, double size, Rgb colour = kBlack,
            bool bold = false) {
    Element e;
    e.kind = Element::Kind::Text;
    e.cls = std::move(cls);
    e.points = {at};
    e.box = text_box(s, size, bold, at.x, at.y);
    e.text = std::move(s);
    e.size = size;
    e.colour = colour;
    e.bold = bold;
    elements_.push_back(std::move(e));
  }
  /// Text at the first of `centres` where it stays inside the plotting box clear of every text
  /// written so far (label_placement.hpp's rule), or where it overlaps least; `backed` lays it
  /// on a pale box, so that a long label stays readable across outlines and arrows.
  void place_text(std::string cls, std::string s, const std::vector<Point>& centres, double size,
                  Rgb colour, bool bold, bool backed = false) {
    const LabelBox extent = text_box(s, size, bold, 0, 0);
    std::vector<LabelBox> candidates;
    for (const Point& c : centres)
      candidates.push_back({c.x + extent.x0, c.y + extent.y0, c.x + extent.x1, c.y + extent.y1});
    std::vector<LabelBox> taken;
    for (const Element& e : elements_) {
      if (e.kind == Element::Kind::Text) taken.push_back(e.box);
    }
    const LabelBox plot{frame_.box_x0, frame_.box_y0, frame_.box_x1, frame_.box_y1};
    const std::size_t k = choose_place(candidates, taken, plot);
    if (backed) {
      const LabelBox& b = candidates[k];
      Paint pale;
      pale.fill = kWhite;
      pale.fill_opacity = 0.8;
      polygon("label-backing",
              {{b.x0 - 2, b.y0}, {b.x1 + 2, b.y0}, {b.x1 + 2, b.y1}, {b.x0 - 2, b.y1}}, pale);
    }
    text(std::move(cls), std::move(s), centres[k], size, colour, bold);
  }
  /// Every text written, with its box.
  std::vector<PlacedLabel> labels() const {
    std::vector<PlacedLabel> out;
    for (const Element& e : elements_) {
      if (e.kind == Element::Kind::Text) out.push_back({e.cls, e.text, e.box});
    }
    return out;
  }
  /// A shaft from `from` to `to` with a head at `to`.
  void arrow(const std::string& cls, Point from, Point to, Rgb colour, double width,
             bool dashed = false) {
    Paint shaft;
    shaft.stroke = colour;
    shaft.width = width;
    shaft.dashed = dashed;
    const double dx = to.x - from.x;
    const double dy = to.y - from.y;
    const double length = std::hypot(dx, dy);
    const Point u{dx / length, dy / length};
    const Point n{-u.y, u.x};
    const double head = 4.0 + 2.5 * width;
    const Point base = to + (-head) * u;
    polyline(cls, {from, base}, shaft);
    Paint tip;
    tip.fill = colour;
    polygon("arrow-head", {to, base + (head * 0.45) * n, base + (-head * 0.45) * n}, tip);
  }

 private:
  DrawingFrame frame_;
  std::vector<Element> elements_;
};

std::string hex(Rgb c) {
  return fmt::format("#{:02x}{:02x}{:02x}", c.r, c.g, c.b);
}
std::string num(double v) {
  std::string s = fmt::format("{:.2f}", v);
  if (s == "-0.00") s = "0.00";
  return s;
}
std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

constexpr const char* kFontFamily = "DejaVu Sans";

std::string paint_attributes(const Paint& p) {
  std::string out = " fill=\"" + (p.fill ? hex(*p.fill) : std::string("none")) + "\"";
  if (p.fill && p.fill_opacity < 1.0) out += " fill-opacity=\"" + num(p.fill_opacity) + "\"";
  if (p.stroke) {
    out += " stroke=\"" + hex(*p.stroke) + "\" stroke-width=\"" + num(p.width) + "\"";
    if (p.dashed) out += " stroke-dasharray=\"6,4\"";
    out += " stroke-linejoin=\"round\"";
  }
  return out;
}

std::string points_attribute(const std::vector<Point>& points) {
  std::string out;
  for (const Point& p : points) {
    if (!out.empty()) out += ' ';
    out += num(p.x) + "," + num(p.y);
  }
  return out;
}

std::string to_svg(const Scene& scene) {
  const DrawingFrame& f = scene.frame();
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" "
      "viewBox=\"0 0 {0} {1}\">\n",
      num(f.width), num(f.height));
  out += fmt::format(
      "<rect class=\"background\" x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" "
      "fill=\"#ffffff\"/>\n",
      num(f.width), num(f.height));
  for (const Element& e : scene.elements()) {
    const std::string cls = e.cls.empty() ? "" : " class=\"" + e.cls + "\"";
    switch (e.kind) {
      case Element::Kind::Polygon:
        out += "<polygon" + cls + " points=\"" + points_attribute(e.points) + "\"" +
               paint_attributes(e.paint);
        out += e.title.empty() ? "/>\n" : "><title>" + xml_escape(e.title) + "</title></polygon>\n";
        break;
      case Element::Kind::Polyline:
        out += "<polyline" + cls + " points=\"" + points_attribute(e.points) + "\"" +
               paint_attributes(e.paint) + "/>\n";
        break;
      case Element::Kind::Text:
        out += fmt::format(
            "<text{} x=\"{}\" y=\"{}\" font-family=\"{}, sans-serif\" font-size=\"{}\"{} "
            "fill=\"{}\" text-anchor=\"middle\" dominant-baseline=\"central\">{}</text>\n",
            cls, num(e.points[0].x), num(e.points[0].y), kFontFamily, num(e.size),
            e.bold ? " font-weight=\"bold\"" : "", hex(e.colour), xml_escape(e.text));
        break;
    }
  }
  out += "</svg>\n";
  return out;
}

void set_colour(cairo_t* cr, Rgb c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, alpha);
}

std::string to_png(const Scene& scene) {
  const DrawingFrame& f = scene.frame();
  cairo_surface_t* surface =
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, static_cast<int>(std::ceil(f.width)),
                                 static_cast<int>(std::ceil(f.height)));
  cairo_t* cr = cairo_create(surface);
  set_colour(cr, kWhite);
  cairo_paint(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (const Element& e : scene.elements()) {
    if (e.kind == Element::Kind::Text) {
      cairo_select_font_face(cr, kFontFamily, CAIRO_FONT_SLANT_NORMAL,
                             e.bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
      cairo_set_font_size(cr, e.size);
      cairo_text_extents_t x;
      cairo_text_extents(cr, e.text.c_str(), &x);
      cairo_font_extents_t fe;
      cairo_font_extents(cr, &fe);
      set_colour(cr, e.colour);
      // Centred like the SVG's text-anchor="middle" dominant-baseline="central".
      cairo_move_to(cr, e.points[0].x - x.x_advance / 2,
                    e.points[0].y + (fe.ascent - fe.descent) / 2);
      cairo_show_text(cr, e.text.c_str());
      continue;
    }
    cairo_new_path(cr);
    for (std::size_t k = 0; k < e.points.size(); ++k) {
      if (k == 0) {
        cairo_move_to(cr, e.points[k].x, e.points[k].y);
      } else {
        cairo_line_to(cr, e.points[k].x, e.points[k].y);
      }
    }
    if (e.kind == Element::Kind::Polygon) cairo_close_path(cr);
    if (e.paint.fill) {
      set_colour(cr, *e.paint.fill, e.paint.fill_opacity);
      cairo_fill_preserve(cr);
    }
    if (e.paint.stroke) {
      set_colour(cr, *e.paint.stroke);
      cairo_set_line_width(cr, e.paint.width);
      const double dash[] = {6.0, 4.0};
      cairo_set_dash(cr, dash, e.paint.dashed ? 2 : 0, 0.0);
      cairo_stroke(cr);
    }
    cairo_new_path(cr);
  }
  std::string bytes;
  detail::finish_surface(cr, surface, true, bytes);
  return bytes;
}

std::string render(const Scene& scene, ChartFormat format) {
  return format == ChartFormat::Svg ? to_svg(scene) : to_png(scene);
}

// ---------------------------------------------------------------------------------------------
// What a state holds, unit by unit.

/// Per unit: 0 empty; 1 whole (a tetrahedron, a pentahedron, a full octahedron); for an
/// octahedron holding one half P_m, 2 + m's hour index.
using UnitStates = std::vector<int>;
constexpr int kEmpty = 0;
constexpr int kWhole = 1;
bool is_half(int state) {
  return state >= 2;
}
Hour half_apex(int state) {
  return Hour::from_index(state - 2);
}

/// The unit states of `installed`; "" in `problem` when they are a state.
UnitStates unit_states(const Structure& s, const std::vector<PieceId>& installed,
                       std::string* problem) {
  UnitStates states(s.units().size(), kEmpty);
  std::vector<PieceId> first_half(s.units().size(), kNone);
  for (PieceId p : installed) {
    const Piece& piece = s.piece(p);
    const auto u = static_cast<std::size_t>(piece.unit);
    int& state = states[u];
    if (piece.kind != PieceKind::HalfOctahedron) {
      if (state != kEmpty) {
        if (problem) *problem = piece_label(piece) + " is listed twice";
        return {};
      }
      state = kWhole;
      continue;
    }
    if (state == kEmpty) {
      state = 2 + piece.apex.index();
      first_half[u] = p;
    } else if (is_half(state) && half_apex(state) == piece.apex.opposite()) {
      state = kWhole;
    } else {
      if (problem) {
        *problem = piece_label(piece) + (first_half[u] == p
                                             ? " is listed twice"
                                             : " cannot join the octahedron's other pieces");
      }
      return {};
    }
  }
  if (problem) problem->clear();
  return states;
}

template <int W>
Bits<W> packed(const RuleTables<W>& rules, const UnitStates& states) {
  Bits<W> bits;
  const Structure& s = rules.structure();
  for (std::size_t u = 0; u < states.size(); ++u) {
    const int offset = rules.layout().offset(static_cast<UnitId>(u));
    if (states[u] == kEmpty) continue;
    if (s.units()[u].kind != UnitKind::Octahedron) {
      bits.set(offset);
      continue;
    }
    const unsigned code = is_half(states[u]) ? half_face_code(half_apex(states[u])) : 63u;
    for (int k = 0; k < 6; ++k) {
      if ((code >> k) & 1u) bits.set(offset + k);
    }
  }
  return bits;
}

template <int W>
UnitStates unpacked(const RuleTables<W>& rules, const Bits<W>& bits) {
  const Structure& s = rules.structure();
  UnitStates states(s.units().size(), kEmpty);
  for (std::size_t u = 0; u < states.size(); ++u) {
    const int offset = rules.layout().offset(static_cast<UnitId>(u));
    if (s.units()[u].kind != UnitKind::Octahedron) {
      states[u] = bits.test(offset) ? kWhole : kEmpty;
      continue;
    }
    const unsigned code = bits.field6(offset);
    if (code == 63u) {
      states[u] = kWhole;
    } else if (code != 0u) {
      states[u] = 2 + kApexSlotOfHalfCode[code];
    }
  }
  return states;
}

UnitStates checked_states(const Structure& s, const std::vector<PieceId>& installed) {
  std::string problem;
  UnitStates states = unit_states(s, installed, &problem);
  if (!problem.empty()) throw std::invalid_argument(problem);
  return states;
}

std::vector<Hour> hours_of(unsigned mask, const std::array<Hour, 6>& directions, int count) {
  std::vector<Hour> out;
  for (int d = 0; d < count; ++d) {
    if ((mask >> d) & 1u) out.push_back(directions[static_cast<std::size_t>(d)]);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Drawing units and pieces.

Point cell_point(const DrawingFrame& f, Cell c) {
  return {f.x(c.j), f.y(c.i)};
}

std::vector<Point> unit_shape(const DrawingFrame& f, const Unit& u, double scale = kShrink) {
  const Point c = cell_point(f, u.cell);
  switch (u.kind) {
    case UnitKind::TetrahedronUp:
      return triangle_shape(c, true, scale);
    case UnitKind::TetrahedronDown:
      return triangle_shape(c, false, scale);
    case UnitKind::Octahedron:
      return hexagon_shape(c, scale);
    case UnitKind::Pentahedron:
      return half_shape(c, u.apex, scale);
  }
  return {};
}

std::vector<Point> piece_shape(const DrawingFrame& f, const Piece& p, double scale = kShrink) {
  const Point c = cell_point(f, p.cell);
  if (p.is_tetrahedron()) return triangle_shape(c, p.kind == PieceKind::TetrahedronUp, scale);
  return half_shape(c, p.apex, scale);
}

/// Where a piece's own marks (step numbers, labels) go: a tetrahedron's centre, a half's middle.
Point piece_anchor(const DrawingFrame& f, const Piece& p) {
  const Point c = cell_point(f, p.cell);
  if (p.is_tetrahedron()) return c;
  return c + (0.42 * kSide) * toward(p.apex);
}

/// Where a unit's cell index is written: the centre, or the middle of a lone half-hexagon.
Point index_anchor(const DrawingFrame& f, const Unit& u) {
  const Point c = cell_point(f, u.cell);
  if (u.kind == UnitKind::Pentahedron) return c + (0.30 * kSide) * toward(u.apex);
  return c;
}

std::string cell_text(Cell c) {
  return std::to_string(c.i) + "," + std::to_string(c.j);
}

enum class Fill { Kind, Pale };

/// Every unit: its shape filled by `states` (installed: kind colour; empty: pale; half an
/// octahedron: pale with the installed half on top).
void draw_units(Scene& scene, const Structure& s, const UnitStates* states) {
  const DrawingFrame& f = scene.frame();
  for (std::size_t k = 0; k < s.units().size(); ++k) {
    const Unit& u = s.units()[k];
    const int state = states ? (*states)[k] : kWhole;
    const Rgb colour = kind_colour(u.kind);
    Paint paint;
    paint.stroke = kGrey;
    paint.width = 1.2;
    paint.fill = state == kWhole ? colour : pale(colour);
    std::string cls = std::string("unit ") + kind_class(u.kind);
    if (u.kind == UnitKind::Pentahedron) cls += " p" + to_string(u.apex);
    if (states && state == kWhole) cls += " installed";
    if (is_half(state)) cls += " half";
    scene.polygon(cls, unit_shape(f, u), paint, unit_label(u));
    if (is_half(state)) {
      Paint half;
      half.fill = colour;
      half.stroke = kGrey;
      half.width = 1.2;
      scene.polygon("half-installed p" + to_string(half_apex(state)),
                    half_shape(cell_point(f, u.cell), half_apex(state)), half,
                    "P" + to_string(half_apex(state)) + to_string(u.cell));
    }
  }
}

/// Every unit's cell index (after anything drawn across the units, so that it stays readable).
void draw_cell_indices(Scene& scene, const Structure& s) {
  for (const Unit& u : s.units())
    scene.text("cell-index", cell_text(u.cell), index_anchor(scene.frame(), u), 9.0, kBlack);
}

void draw_title(Scene& scene, const std::string& title, const std::string& subtitle) {
  const DrawingFrame& f = scene.frame();
  scene.text("title", title, {f.width / 2, 16}, 15.0, kBlack, true);
  if (!subtitle.empty()) scene.text("subtitle", subtitle, {f.width / 2, 34}, 11.0, kGrey);
}

/// A small clock at the right end of the legend band: where hours 12, 3, 6 and 9 lie on the
/// page (12 down), ticks at the six approach hours, and an arrow from 12 toward 3 for the way the
/// hours run (counter-clockwise).
void draw_clock_rose(Scene& scene) {
  const DrawingFrame& f = scene.frame();
  const Point centre{f.width - kRoseRadius - 22.0, f.height - kLegendHeight / 2};
  const auto at = [centre](double clock, double radius) {
    return centre + radius * unit_vector(clock_angle(clock));
  };
  Paint ring;
  ring.stroke = kGrey;
  ring.width = 1.2;
  std::vector<Point> circle;
  for (int k = 0; k < 48; ++k)
    circle.push_back(at(k / 4.0, kRoseRadius));
  scene.polygon("clock-rose ring", circle, ring,
                "clock hours on the page: 12 down, counter-clockwise");
  for (Hour h : kAllHours)
    scene.polyline("clock-rose tick", {at(h.clock(), kRoseRadius - 4), at(h.clock(), kRoseRadius)},
                   ring);
  for (int clock : {12, 3, 6, 9}) {
    scene.text("clock-rose hour-" + std::to_string(clock), std::to_string(clock),
               at(clock, kRoseRadius + 10), 10.0, kBlack, true);
  }
  // The running arrow: an arc inside the ring from near 12 to near 3, its head at 3.
  const double r = kRoseRadius - 7;
  Paint way;
  way.stroke = kChosen;
  way.width = 1.6;
  std::vector<Point> arc;
  for (double clock = 0.5; clock <= 2.01; clock += 0.25)
    arc.push_back(at(clock, r));
  scene.polyline("clock-rose running", arc, way);
  const Point tip = at(3.0, r);
  const Point base = at(2.1, r);
  const Point half_width = 0.4 * Point{base.y - tip.y, tip.x - base.x};
  Paint head;
  head.fill = kChosen;
  scene.polygon("clock-rose running-head", {tip, base + half_width, base + -1.0 * half_width},
                head);
  const LabelBox caption = text_box("clock hours", 10.0, false, 0, 0);
  scene.text("clock-rose", "clock hours",
             {centre.x - kRoseRadius - 22 - caption.width() / 2, centre.y}, 10.0, kGrey);
}

/// The kinds' colours and `line` (what the marks mean), left of the clock rose.
void draw_legend(Scene& scene, const std::string& line) {
  const DrawingFrame& f = scene.frame();
  const double y = f.height - kLegendHeight + 30;
  double x = 16.0;
  const std::array<UnitKind, 4> kinds = {UnitKind::TetrahedronUp, UnitKind::TetrahedronDown,
                                         UnitKind::Octahedron, UnitKind::Pentahedron};
  const std::array<const char*, 4> names = {"tetrahedron-up", "tetrahedron-down", "octahedron",
                                            "pentahedron / half P_m"};
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    Paint p;
    p.fill = kind_colour(kinds[k]);
    p.stroke = kGrey;
    scene.polygon("legend", {{x, y - 12}, {x + 12, y - 12}, {x + 12, y}, {x, y}}, p);
    const double w = 6.0 * static_cast<double>(std::char_traits<char>::length(names[k]));
    scene.text("legend", names[k], {x + 18 + w / 2, y - 6}, 10.0, kBlack);
    x += 34 + w;
  }
  // The line in the room left of the rose; one wider than that breaks after its last "; " that
  // leaves a first part that fits.
  const double room = f.width - kRoseBandWidth - 32.0;
  const double centre = (f.width - kRoseBandWidth) / 2;
  const auto fits = [room](const std::string& text) {
    return text_box(text, 10.0, false, 0, 0).width() <= room;
  };
  std::size_t cut = std::string::npos;
  if (!fits(line)) {
    for (std::size_t at = line.find("; "); at != std::string::npos; at = line.find("; ", at + 1)) {
      if (fits(line.substr(0, at + 1))) cut = at;
    }
  }
  if (cut == std::string::npos) {
    if (!line.empty()) scene.text("legend", line, {centre, y + 18}, 10.0, kGrey);
  } else {
    scene.text("legend", line.substr(0, cut + 1), {centre, y + 14}, 10.0, kGrey);
    scene.text("legend", line.substr(cut + 2), {centre, y + 28}, 10.0, kGrey);
  }
  draw_clock_rose(scene);
}

/// Clips the plotting box to the half-plane where `side` is positive.
std::vector<Point> clip_box(const DrawingFrame& f, const std::function<double(Point)>& side) {
  const std::vector<Point> box = {
      {f.box_x0, f.box_y0}, {f.box_x1, f.box_y0}, {f.box_x1, f.box_y1}, {f.box_x0, f.box_y1}};
  std::vector<Point> out;
  for (std::size_t k = 0; k < box.size(); ++k) {
    const Point a = box[k];
    const Point b = box[(k + 1) % box.size()];
    const double sa = side(a);
    const double sb = side(b);
    if (sa > 0) out.push_back(a);
    if ((sa > 0) != (sb > 0) && sa != sb) {
      const double t = sa / (sa - sb);
      out.push_back(a + t * Point{b.x - a.x, b.y - a.y});
    }
  }
  return out;
}

/// (x - i) * di + 3 * (y - j) * dj for the pixel p, x and y its fractional cell: positive on the
/// robot's side of the line through the task's cell.
std::function<double(Point)> clearance_side(const DrawingFrame& f, Cell c, Cell d) {
  return [f, c, d](Point p) { return (f.i_of(p.y) - c.i) * d.i + 3.0 * (f.j_of(p.x) - c.j) * d.j; };
}

/// The robot's side of the clearance line of `task`, shaded (drawn under the units).
void draw_robot_side(Scene& scene, const Structure& s, const PlannedTask& task) {
  const DrawingFrame& f = scene.frame();
  const auto side = clearance_side(f, s.piece(task.piece).cell, clock_offset(task.direction));
  Paint shade;
  shade.fill = kRobotSide;
  shade.fill_opacity = 0.10;
  scene.polygon("robot-side", clip_box(f, side), shade, "the robot's side: nothing may lie here");
}

/// The clearance test of `task` (docs/model.md section 5): the line through its cell, the piece
/// outlined and the approach arrow (drawn over the units).
void draw_clearance(Scene& scene, const Structure& s, const PlannedTask& task) {
  const DrawingFrame& f = scene.frame();
  const Piece& piece = s.piece(task.piece);
  const auto side = clearance_side(f, piece.cell, clock_offset(task.direction));
  // The line's ends: where it leaves the box (the side function changes sign there).
  std::vector<Point> ends;
  const std::vector<Point> box = {
      {f.box_x0, f.box_y0}, {f.box_x1, f.box_y0}, {f.box_x1, f.box_y1}, {f.box_x0, f.box_y1}};
  for (std::size_t k = 0; k < box.size() && ends.size() < 2; ++k) {
    const Point a = box[k];
    const Point b = box[(k + 1) % box.size()];
    const double sa = side(a);
    const double sb = side(b);
    if (sa == 0.0) {
      ends.push_back(a);
    } else if ((sa > 0) != (sb > 0) && sb != 0.0) {
      const double t = sa / (sa - sb);
      ends.push_back(a + t * Point{b.x - a.x, b.y - a.y});
    }
  }
  if (ends.size() == 2) {
    Paint line;
    line.stroke = kChosen;
    line.width = 2.0;
    line.dashed = true;
    scene.polyline("clearance-line", ends, line);
  }
  Paint outline;
  outline.stroke = kChosen;
  outline.width = 3.0;
  scene.polygon("chosen", piece_shape(f, piece, 0.80), outline, piece_label(piece));
  const Point at = piece_anchor(f, piece);
  const Point u = toward(task.direction);
  // The tail stays inside the plotting box, off the title, for a piece near the box's edge.
  const double length = std::min(1.7 * kSide, room_along(f, at, u) - 8.0);
  const Point tail = at + length * u;
  scene.arrow("arrow approach", tail, at + (0.3 * kSide) * u, kChosen, 3.0);
  // The label goes beyond the arrow's tail, else beside the shaft on either side, nearer the
  // piece step by step, then farther from the shaft (clear of a cell index that it crosses),
  // then nearby.
  const std::string label = piece_label(piece) + " from " + to_string(task.direction) + " o'clock";
  const LabelBox extent = text_box(label, 11.0, true, 0, 0);
  const Point n{-u.y, u.x};
  std::vector<Point> places = {beside(tail, u, extent, 6.0)};
  for (double gap : {6.0, 18.0}) {
    for (double along : {1.0, 0.75, 0.5}) {
      for (Point side : {n, -1.0 * n})
        places.push_back(beside(at + (along * length) * u, side, extent, gap));
    }
  }
  scene.place_text("chosen-label", label, then_nearby(places, tail, extent), 11.0, kChosen, true,
                   true);
}

}  // namespace

// ---------------------------------------------------------------------------------------------

DrawingFrame drawing_frame(const Structure& s) {
  DrawingFrame f;
  f.column_px = kSide;
  f.line_px = kSide / kSqrt3;
  int min_i = 0, max_i = 0, min_j = 0, max_j = 0;
  bool first = true;
  for (const Unit& u : s.units()) {
    if (first) {
      min_i = max_i = u.cell.i;
      min_j = max_j = u.cell.j;
      first = false;
    }
    min_i = std::min(min_i, u.cell.i);
    max_i = std::max(max_i, u.cell.i);
    min_j = std::min(min_j, u.cell.j);
    max_j = std::max(max_j, u.cell.j);
  }
  const double plot_width = (max_j - min_j) * f.column_px + 2 * kMargin;
  const double plot_height = (max_i - min_i) * f.line_px + 2 * kMargin;
  f.width = std::max(plot_width, kMinWidth);
  f.height = kTitleHeight + plot_height + kLegendHeight;
  f.left = (f.width - plot_width) / 2 + kMargin - min_j * f.column_px;
  f.top = kTitleHeight + kMargin - min_i * f.line_px;
  f.box_x0 = 6.0;
  f.box_x1 = f.width - 6.0;
  f.box_y0 = kTitleHeight;
  f.box_y1 = f.height - kLegendHeight;
  return f;
}

std::string state_problem(const Structure& s, const std::vector<PieceId>& installed) {
  std::string problem;
  unit_states(s, installed, &problem);
  return problem;
}

std::vector<DrawnTask> feasible_tasks(const Structure& s, const std::vector<PieceId>& installed) {
  const UnitStates states = checked_states(s, installed);
  return dispatch_word_count(StateLayout(s).word_count(), [&](auto words) {
    constexpr int W = decltype(words)::value;
    const RuleTables<W> rules(s);
    std::vector<std::pair<int, unsigned>> found;
    rules.for_each_successor(packed(rules, states), [&found](int r, const Bits<W>&, unsigned m) {
      found.emplace_back(r, m);
    });
    std::sort(found.begin(), found.end());
    std::vector<DrawnTask> out;
    for (const auto& rule_and_mask : found) {
      const TaskRule<W>& r = rules.rule(rule_and_mask.first);
      DrawnTask o;
      o.piece = r.piece;
      o.role = r.role;
      o.directions = hours_of(rule_and_mask.second, r.directions, r.direction_count);
      out.push_back(std::move(o));
    }
    return out;
  });
}

namespace {

Scene grid_scene(const Structure& s) {
  Scene scene(drawing_frame(s));
  draw_title(scene, s.name().empty() ? "truss" : s.name(),
             fmt::format("{} units, {} tasks; line i down, column j right", s.units().size(),
                         s.task_count()));
  draw_units(scene, s, nullptr);
  draw_cell_indices(scene, s);
  draw_legend(scene, "each cell labelled i,j");
  return scene;
}

Scene state_scene(const Structure& s, const StateDrawing& drawing) {
  const UnitStates states = checked_states(s, drawing.installed);
  Scene scene(drawing_frame(s));
  const std::string title =
      !drawing.title.empty()
          ? drawing.title
          : fmt::format("{}: {} of {} tasks done", s.name().empty() ? "truss" : s.name(),
                        drawing.installed.size(), s.task_count());
  std::string subtitle;
  if (!drawing.options.empty())
    subtitle = fmt::format("{} feasible next tasks outlined", drawing.options.size());
  if (drawing.chosen) {
    if (!subtitle.empty()) subtitle += "; ";
    subtitle += "clearance of " + piece_label(s.piece(drawing.chosen->piece)) + " from " +
                to_string(drawing.chosen->direction) + " o'clock";
  }
  draw_title(scene, title, subtitle);
  if (drawing.chosen) draw_robot_side(scene, s, *drawing.chosen);
  draw_units(scene, s, &states);
  draw_cell_indices(scene, s);
  for (const DrawnTask& o : drawing.options) {
    const Piece& p = s.piece(o.piece);
    Paint outline;
    outline.stroke = kOption;
    outline.width = 2.5;
    std::string hours;
    for (Hour h : o.directions)
      hours += (hours.empty() ? "" : ",") + to_string(h);
    scene.polygon("option", piece_shape(scene.frame(), p, 0.74), outline,
                  piece_label(p) + " " + to_string(o.role) + " from " + hours);
    if (!o.label.empty()) {
      scene.place_text("option-label", o.label,
                       around(piece_anchor(scene.frame(), p), text_box(o.label, 10.0, true, 0, 0)),
                       10.0, kOption, true);
    }
  }
  if (drawing.chosen) draw_clearance(scene, s, *drawing.chosen);
  draw_legend(scene, drawing.chosen ? "dashed line: clearance (nothing may lie on the shaded "
                                      "robot's side); arrow: approach direction"
                                    : "full colour: installed; pale: not yet; outlined: "
                                      "feasible next tasks");
  return scene;
}

/// A repair's replaced strut: a bar between its nodes' cells (drawn under the cell indices).
void draw_replaced_strut(Scene& scene, const Structure& s, StrutId id) {
  const Strut& strut = s.strut(id);
  const Point a = cell_point(scene.frame(), s.node(strut.a).cell);
  const Point b = cell_point(scene.frame(), s.node(strut.b).cell);
  Paint halo;
  halo.stroke = kWhite;
  halo.width = 9.0;
  scene.polyline("replaced-strut-halo", {a, b}, halo);
  Paint bar;
  bar.stroke = kReplaced;
  bar.width = 5.0;
  scene.polyline("replaced-strut", {a, b}, bar);
}

/// Its label, beside the bar's middle on either side, else beyond either end, else nearby.
void label_replaced_strut(Scene& scene, const Structure& s, StrutId id, int after_step) {
  const Strut& strut = s.strut(id);
  const Point a = cell_point(scene.frame(), s.node(strut.a).cell);
  const Point b = cell_point(scene.frame(), s.node(strut.b).cell);
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  const Point u{(b.x - a.x) / length, (b.y - a.y) / length};
  const Point n{-u.y, u.x};
  const Point middle = 0.5 * (a + b);
  const std::string label = fmt::format("strut {} replaced after step {}", id, after_step);
  const LabelBox extent = text_box(label, 11.0, true, 0, 0);
  constexpr double kGap = 7.0;
  scene.place_text(
      "replaced-strut-label", label,
      then_nearby({beside(middle, n, extent, kGap), beside(middle, -1.0 * n, extent, kGap),
                   beside(b, u, extent, kGap), beside(a, -1.0 * u, extent, kGap)},
                  middle, extent),
      11.0, kReplaced, true, true);
}

Scene plan_scene(const Structure& s, const std::vector<PlannedTask>& tasks,
                 const PlanScenario& scenario, const std::string& title) {
  const UnitStates states = checked_states(s, scenario.start);
  Scene scene(drawing_frame(s));
  int removals = 0;
  for (const PlannedTask& t : tasks)
    removals += t.action == TaskAction::Remove ? 1 : 0;
  const bool replaces = scenario.kind == PlanKind::Repair && scenario.replaced_strut != kNone;
  std::string subtitle =
      fmt::format("{} tasks ({} installs, {} removals); numbers: step, arrows: approach",
                  tasks.size(), tasks.size() - static_cast<std::size_t>(removals), removals);
  if (replaces) subtitle += fmt::format("; strut {} replaced", scenario.replaced_strut);
  draw_title(scene,
             title.empty() ? fmt::format("{}: {} plan", s.name().empty() ? "truss" : s.name(),
                                         to_string(scenario.kind))
                           : title,
             subtitle);
  // Units filled as the plan leaves them would hide nothing; fill what it starts from.
  UnitStates shown = states;
  if (scenario.start.empty()) std::fill(shown.begin(), shown.end(), kWhole);
  draw_units(scene, s, &shown);
  if (replaces) draw_replaced_strut(scene, s, scenario.replaced_strut);
  draw_cell_indices(scene, s);
  std::map<std::pair<UnitId, int>, int> on_side;
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    const PlannedTask& t = tasks[k];
    const Piece& p = s.piece(t.piece);
    const bool removal = t.action == TaskAction::Remove;
    const Rgb colour = removal ? kRemoval : kInstall;
    // The arrow ends at the unit's edge on the approach side (a lone half-hexagon's edge there
    // is its diameter, through the cell); two tasks from one side of a cell sit side by side.
    const Point u = toward(t.direction);
    const Unit& unit = s.unit(p.unit);
    const double reach = unit.is_tetrahedron()                ? 0.27 * kSide
                         : unit.kind == UnitKind::Pentahedron ? 0.02 * kSide
                                                              : 0.78 * kSide;
    const int earlier_from_side = on_side[{p.unit, t.direction.index()}]++;
    const Point shift = (9.0 * earlier_from_side) * Point{-u.y, u.x};
    const Point edge = cell_point(scene.frame(), p.cell) + reach * u + shift;
    scene.arrow(removal ? "arrow task removal" : "arrow task", edge + (0.36 * kSide) * u, edge,
                colour, 1.6, removal);
    const std::string step = std::to_string(k + 1);
    scene.place_text(removal ? "step removal" : "step", step,
                     around(piece_anchor(scene.frame(), p), text_box(step, 12.0, true, 0, 0)), 12.0,
                     colour, true);
  }
  if (replaces) {
    label_replaced_strut(scene, s, scenario.replaced_strut,
                         PlanScenario::removals_before_install(tasks));
  }
  draw_legend(scene, std::string("bold number: the task's step (red: a removal); arrow: its "
                                 "approach direction, toward the piece") +
                         (replaces ? "; purple bar: the replaced strut" : ""));
  return scene;
}

}  // namespace

std::string render_grid(const Structure& s, ChartFormat format) {
  return render(grid_scene(s), format);
}

std::string render_state(const Structure& s, const StateDrawing& drawing, ChartFormat format) {
  return render(state_scene(s, drawing), format);
}

std::vector<PlacedLabel> state_labels(const Structure& s, const StateDrawing& drawing) {
  return state_scene(s, drawing).labels();
}

std::string render_plan(const Structure& s, const std::vector<PlannedTask>& tasks,
                        const PlanScenario& scenario, ChartFormat format,
                        const std::string& title) {
  return render(plan_scene(s, tasks, scenario, title), format);
}

std::vector<PlacedLabel> plan_labels(const Structure& s, const std::vector<PlannedTask>& tasks,
                                     const PlanScenario& scenario, const std::string& title) {
  return plan_scene(s, tasks, scenario, title).labels();
}

namespace {

std::string dot_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\\' || c == '"') out += '\\';
    out += c;
  }
  return out;
}

/// The text grid of a partial structure, as a left-justified DOT label.
std::string grid_label(const Structure& s, const UnitStates& states) {
  GridDrawingOptions options;
  options.unit_text = [&states](UnitId id, const Unit& u) -> std::string {
    const int state = states[static_cast<std::size_t>(id)];
    if (state == kEmpty) return ".";
    if (is_half(state)) return "P" + to_string(half_apex(state));
    return unit_symbol(u);
  };
  const std::string text = draw_grid(s, options);
  std::string out;
  for (char c : text) {
    if (c == '\n') {
      out += "\\l";
    } else {
      out += (c == '\\' || c == '"') ? std::string("\\") + c : std::string(1, c);
    }
  }
  return out;
}

template <int W>
std::string graph_dot(const RuleTables<W>& rules, const Bits<W>& centre, int depth,
                      const Budget& budget) {
  using State = Bits<W>;
  const Structure& s = rules.structure();
  EnumerationOptions options;
  options.budget = budget;
  const LayeredStates<W> backward = enumerate_backward(rules, options);
  const bool marked = backward.summary.status == RunStatus::Complete;
  FlatStateSet<W> completable;
  if (marked) {
    std::size_t total = 0;
    for (const auto& layer : backward.layers)
      total += layer.size();
    completable.reset(total);
    for (const auto& layer : backward.layers) {
      for (const State& st : layer)
        completable.insert(st);
    }
  }

  struct Vertex {
    State state;
    int distance;  // negative: predecessors
  };
  std::vector<Vertex> vertices;
  std::map<State, int> index;
  struct Edge {
    int from, to, rule;
    unsigned mask;
  };
  std::vector<Edge> edges;
  std::set<std::pair<int, int>> seen_edges;
  vertices.push_back({centre, 0});
  index[centre] = 0;
  const auto add_edge = [&edges, &seen_edges](int from, int to, int rule, unsigned mask) {
    if (seen_edges.insert({from, to}).second) edges.push_back({from, to, rule, mask});
  };
  for (int direction : {+1, -1}) {
    std::vector<int> frontier = {0};
    for (int level = 1; level <= depth && !frontier.empty(); ++level) {
      std::vector<int> next;
      for (int v : frontier) {
        const State from = vertices[static_cast<std::size_t>(v)].state;
        std::vector<std::pair<int, std::pair<State, unsigned>>> found;
        const auto collect = [&found](int r, const State& st, unsigned m) {
          found.push_back({r, {st, m}});
        };
        if (direction > 0) {
          rules.for_each_successor(from, collect);
        } else {
          rules.for_each_predecessor(from, collect);
        }
        std::sort(found.begin(), found.end(),
                  [](const auto& a, const auto& b) { return a.first < b.first; });
        for (const auto& item : found) {
          const State& st = item.second.first;
          auto it = index.find(st);
          int w = 0;
          if (it == index.end()) {
            w = static_cast<int>(vertices.size());
            vertices.push_back({st, direction * level});
            index.emplace(st, w);
            next.push_back(w);
          } else {
            w = it->second;
          }
          if (direction > 0) {
            add_edge(v, w, item.first, item.second.second);
          } else {
            add_edge(w, v, item.first, item.second.second);
          }
        }
      }
      frontier = std::move(next);
    }
  }

  std::string out =
      "// The state graph around one state (trussplan draw --graph): successors and\n"
      "// predecessors to depth " +
      std::to_string(depth) + ".\n";
  if (!marked) {
    out += "// Dead ends are not marked: the backward enumeration stopped (" +
           std::string(to_string(backward.summary.status)) + ").\n";
  }
  out += "digraph state_graph {\n";
  out += "  graph [rankdir=TB, label=\"" + dot_escape(s.name().empty() ? "truss" : s.name()) +
         ": states around the current one (blue); red: dead end\", labelloc=t];\n";
  out +=
      "  node [shape=box, fontname=\"Courier\", fontsize=10, style=filled, "
      "fillcolor=\"#ffffff\"];\n";
  out += "  edge [fontname=\"Helvetica\", fontsize=9];\n";
  for (std::size_t k = 0; k < vertices.size(); ++k) {
    const Vertex& v = vertices[k];
    const bool dead = marked && !completable.contains(v.state);
    std::string cls = v.distance == 0 ? "current" : v.distance > 0 ? "successor" : "predecessor";
    if (v.distance != 0) cls += " depth" + std::to_string(std::abs(v.distance));
    if (dead) cls += " dead-end";
    const UnitStates states = unpacked(rules, v.state);
    int tasks = 0;
    for (std::size_t u = 0; u < states.size(); ++u) {
      if (states[u] == kEmpty) continue;
      const bool octahedron = s.units()[u].kind == UnitKind::Octahedron;
      tasks += octahedron && states[u] == kWhole ? 2 : 1;
    }
    std::string heading = std::to_string(tasks) + (tasks == 1 ? " task done" : " tasks done");
    if (dead) heading += ", dead end";
    out += "  n" + std::to_string(k) + " [class=\"" + cls + "\", label=\"" + heading + "\\l" +
           grid_label(s, states) + "\"";
    if (dead) {
      out += ", fillcolor=\"#f8d0d0\", color=\"#d62728\"";
    } else if (v.distance == 0) {
      out += ", fillcolor=\"#d8e8ff\"";
    }
    if (v.distance == 0) out += ", penwidth=2";
    out += "];\n";
  }
  for (const Edge& e : edges) {
    const TaskRule<W>& r = rules.rule(e.rule);
    std::string hours;
    for (Hour h : hours_of(e.mask, r.directions, r.direction_count))
      hours += (hours.empty() ? "" : ",") + to_string(h);
    out += "  n" + std::to_string(e.from) + " -> n" + std::to_string(e.to) + " [label=\"" +
           dot_escape(piece_label(s.piece(r.piece))) + " @" + hours + "\"];\n";
  }
  out += "}\n";
  return out;
}

}  // namespace

std::string state_graph_dot(const Structure& s, const std::vector<PieceId>& installed, int depth,
                            const Budget& budget) {
  const UnitStates states = checked_states(s, installed);
  return dispatch_word_count(StateLayout(s).word_count(), [&](auto words) {
    constexpr int W = decltype(words)::value;
    const RuleTables<W> rules(s);
    return graph_dot(rules, packed(rules, states), depth, budget);
  });
}

}  // namespace trussplan::io
