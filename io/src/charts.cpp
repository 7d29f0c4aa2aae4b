#include "trussplan/io/charts.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>

#include "cairo_output.hpp"
#include "trussplan/io/label_placement.hpp"

namespace trussplan::io {
namespace {

constexpr double kWidth = 800.0;
constexpr double kHeight = 560.0;
constexpr double kLeft = 90.0;
constexpr double kRight = 30.0;
constexpr double kTop = 80.0;
constexpr double kBottom = 70.0;

struct Rgb {
  double r, g, b;
};
constexpr Rgb rgb(int r, int g, int b) {
  return {r / 255.0, g / 255.0, b / 255.0};
}
constexpr Rgb kMarker = rgb(kParetoMarkerRgb[0], kParetoMarkerRgb[1], kParetoMarkerRgb[2]);
constexpr Rgb kText = rgb(30, 30, 30);
constexpr Rgb kGrid = rgb(225, 225, 225);
constexpr Rgb kAxis = rgb(60, 60, 60);
constexpr Rgb kStaircase = rgb(120, 120, 200);
// Bar colours (the Tableau 10 palette without its red, which the Pareto markers use).
constexpr Rgb kSeries[] = {rgb(31, 119, 180),  rgb(255, 127, 14), rgb(44, 160, 44),
                           rgb(148, 103, 189), rgb(140, 86, 75),  rgb(227, 119, 194),
                           rgb(127, 127, 127), rgb(188, 189, 34), rgb(23, 190, 207)};

/// A cairo surface of the chart's size for `format`, its context, and the bytes once finished.
class Canvas {
 public:
  explicit Canvas(ChartFormat format) : format_(format) {
    surface_ =
        format == ChartFormat::Svg
            ? cairo_svg_surface_create_for_stream(detail::append_bytes, &bytes_, kWidth, kHeight)
            : cairo_image_surface_create(CAIRO_FORMAT_ARGB32, static_cast<int>(kWidth),
                                         static_cast<int>(kHeight));
    cr_ = cairo_create(surface_);
    cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    set(rgb(255, 255, 255));
    cairo_paint(cr_);
  }
  ~Canvas() {
    if (cr_ != nullptr) cairo_destroy(cr_);
    if (surface_ != nullptr) cairo_surface_destroy(surface_);
  }
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  cairo_t* cr() const { return cr_; }
  void set(Rgb c) const { cairo_set_source_rgb(cr_, c.r, c.g, c.b); }

  /// Text with its anchor: `ax` 0 left, 0.5 centre, 1 right; `ay` likewise from the baseline up.
  void text(const std::string& s, double x, double y, double size, double ax = 0.0, double ay = 0.0,
            double angle = 0.0, bool bold = false) const {
    cairo_save(cr_);
    cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr_, size);
    cairo_text_extents_t e;
    cairo_text_extents(cr_, s.c_str(), &e);
    cairo_translate(cr_, x, y);
    cairo_rotate(cr_, angle);
    cairo_move_to(cr_, -ax * e.x_advance, ay * size * 0.7);
    set(kText);
    cairo_show_text(cr_, s.c_str());
    cairo_restore(cr_);
  }
  double text_width(const std::string& s, double size) const {
    cairo_save(cr_);
    cairo_set_font_size(cr_, size);
    cairo_text_extents_t e;
    cairo_text_extents(cr_, s.c_str(), &e);
    cairo_restore(cr_);
    return e.x_advance;
  }

  std::string finish() {
    cairo_t* cr = cr_;
    cairo_surface_t* surface = surface_;
    cr_ = nullptr;
    surface_ = nullptr;
    detail::finish_surface(cr, surface, format_ == ChartFormat::Png, bytes_);
    return std::move(bytes_);
  }

 private:
  ChartFormat format_;
  std::string bytes_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

/// Tick positions at 1, 2 or 5 times a power of ten covering [lo, hi] with about `target` ticks.
std::vector<double> nice_ticks(double lo, double hi, int target) {
  const double span = hi - lo;
  const double raw = span / target;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = power;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * power;
    if (span / step <= target) break;
  }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + step * 1e-9; t += step)
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  return ticks;
}

std::string tick_label(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

/// An axis range around [lo, hi] with a margin, never empty.
std::pair<double, double> padded(double lo, double hi, bool from_zero) {
  if (from_zero) lo = std::min(lo, 0.0);
  if (!(hi > lo)) {
    const double half = std::max(1.0, std::abs(lo) * 0.1);
    return {lo - half, hi + half};
  }
  const double margin = (hi - lo) * 0.08;
  return {from_zero && lo >= 0.0 ? lo : lo - margin, hi + margin};
}

/// The plot area, its data ranges and the mapping between them.
struct Frame {
  double x0 = kLeft, y0 = kTop, x1 = kWidth - kRight, y1 = kHeight - kBottom;
  double xmin = 0, xmax = 1, ymin = 0, ymax = 1;
  double px(double x) const { return x0 + (x - xmin) / (xmax - xmin) * (x1 - x0); }
  double py(double y) const { return y1 - (y - ymin) / (ymax - ymin) * (y1 - y0); }
};

/// The font size at most `size` at which `s` fits in `width` (long truss names shrink).
double fitting_size(const Canvas& c, const std::string& s, double size, double width) {
  const double w = c.text_width(s, size) * 1.1;  // bold is wider than the regular measure
  return w > width ? size * width / w : size;
}

void draw_titles(const Canvas& c, const std::string& title, const std::string& subtitle) {
  c.text(title, kWidth / 2, 30, fitting_size(c, title, 18, kWidth - 30), 0.5, 0.0, 0.0, true);
  if (!subtitle.empty()) {
    c.text(subtitle, kWidth / 2, 52, fitting_size(c, subtitle, 12, kWidth - 30), 0.5);
  }
}

/// Grid, axes, ticks and labels; `x_ticks` false leaves the x axis to the caller (bar groups).
void draw_axes(const Canvas& c, const Frame& f, const std::string& x_label,
               const std::string& y_label, bool x_ticks) {
  cairo_t* cr = c.cr();
  cairo_set_line_width(cr, 1.0);
  for (double t : nice_ticks(f.ymin, f.ymax, 8)) {
    c.set(kGrid);
    cairo_move_to(cr, f.x0, f.py(t));
    cairo_line_to(cr, f.x1, f.py(t));
    cairo_stroke(cr);
    c.set(kAxis);
    cairo_move_to(cr, f.x0 - 5, f.py(t));
    cairo_line_to(cr, f.x0, f.py(t));
    cairo_stroke(cr);
    c.text(tick_label(t), f.x0 - 8, f.py(t), 11, 1.0, 0.5);
  }
  if (x_ticks) {
    for (double t : nice_ticks(f.xmin, f.xmax, 8)) {
      c.set(kGrid);
      cairo_move_to(cr, f.px(t), f.y0);
      cairo_line_to(cr, f.px(t), f.y1);
      cairo_stroke(cr);
      c.set(kAxis);
      cairo_move_to(cr, f.px(t), f.y1);
      cairo_line_to(cr, f.px(t), f.y1 + 5);
      cairo_stroke(cr);
      c.text(tick_label(t), f.px(t), f.y1 + 18, 11, 0.5);
    }
  }
  c.set(kAxis);
  cairo_set_line_width(cr, 1.5);
  cairo_move_to(cr, f.x0, f.y0);
  cairo_line_to(cr, f.x0, f.y1);
  cairo_line_to(cr, f.x1, f.y1);
  cairo_stroke(cr);
  c.text(x_label, (f.x0 + f.x1) / 2, kHeight - 22, 13, 0.5);
  c.text(y_label, 24, (f.y0 + f.y1) / 2, 13, 0.5, 0.0, -M_PI / 2);
}

void marker(const Canvas& c, double x, double y) {
  c.set(kMarker);
  cairo_new_path(c.cr());
  cairo_arc(c.cr(), x, y, 5.0, 0.0, 2 * M_PI);
  cairo_fill(c.cr());
}

}  // namespace

std::string render_pareto_chart(const ParetoChart& chart, ChartFormat format) {
  Canvas c(format);
  draw_titles(c, chart.title, chart.subtitle);
  Frame f;
  if (chart.points.empty()) {
    f.xmin = f.ymin = 0.0;
    f.xmax = f.ymax = 1.0;
  } else {
    double xlo = chart.points.front().first, xhi = xlo;
    double ylo = chart.points.front().second, yhi = ylo;
    for (const auto& [x, y] : chart.points) {
      xlo = std::min(xlo, x);
      xhi = std::max(xhi, x);
      ylo = std::min(ylo, y);
      yhi = std::max(yhi, y);
    }
    std::tie(f.xmin, f.xmax) = padded(xlo, xhi, false);
    std::tie(f.ymin, f.ymax) = padded(ylo, yhi, false);
  }
  draw_axes(c, f, chart.x_label, chart.y_label, true);
  cairo_t* cr = c.cr();
  if (chart.points.empty()) {
    c.text("no complete assembly: the front is empty", (f.x0 + f.x1) / 2, (f.y0 + f.y1) / 2, 14,
           0.5);
    return c.finish();
  }
  // The staircase: from each point across to the next one's first term, then down to it; the
  // region above and to the right of it is what the front dominates.
  c.set(kStaircase);
  cairo_set_line_width(cr, 2.0);
  cairo_move_to(cr, f.px(chart.points.front().first), f.y0);
  cairo_line_to(cr, f.px(chart.points.front().first), f.py(chart.points.front().second));
  for (std::size_t k = 1; k < chart.points.size(); ++k) {
    cairo_line_to(cr, f.px(chart.points[k].first), f.py(chart.points[k - 1].second));
    cairo_line_to(cr, f.px(chart.points[k].first), f.py(chart.points[k].second));
  }
  cairo_line_to(cr, f.x1, f.py(chart.points.back().second));
  cairo_stroke(cr);
  for (const auto& [x, y] : chart.points)
    marker(c, f.px(x), f.py(y));
  // Legend, top right inside the plot.
  const double lx = f.x1 - 285;
  const double ly = f.y0 + 16;
  c.set(rgb(255, 255, 255));
  cairo_rectangle(cr, lx - 10, ly - 14, 290, 46);
  cairo_fill_preserve(cr);
  c.set(kGrid);
  cairo_stroke(cr);
  marker(c, lx + 10, ly);
  c.text("Pareto-optimal plan (" + std::to_string(chart.points.size()) + ")", lx + 26, ly, 12, 0.0,
         0.5);
  c.set(kStaircase);
  cairo_set_line_width(cr, 2.0);
  cairo_move_to(cr, lx, ly + 20);
  cairo_line_to(cr, lx + 20, ly + 20);
  cairo_stroke(cr);
  c.text("staircase: boundary of what it dominates", lx + 26, ly + 20, 12, 0.0, 0.5);
  return c.finish();
}

namespace {

/// Where render_bar_chart puts things: the plot, each bar's rectangle and colour, each value
/// label (placed by label_placement.hpp's rule above its bar, stepping up a line at a time
/// until it clears the bars and the labels placed before it) and the legend's entries.
struct BarLayout {
  Frame frame;
  struct Bar {
    LabelBox box;
    std::size_t series = 0;
  };
  std::vector<Bar> bars;
  std::vector<PlacedLabel> values;
  /// One swatch per series, then the reference line's dashed one; `legend[k].box` is the text.
  std::vector<PlacedLabel> legend;
};

constexpr double kValueSize = 9.0;
constexpr double kLegendSize = 12.0;
constexpr double kLegendY = kHeight - 29;  // the legend texts' middle

BarLayout bar_layout(const BarChart& chart) {
  BarLayout out;
  Frame& f = out.frame;
  f.y1 = kHeight - kBottom - 20;  // room for the group labels and the legend
  double top = std::max(chart.reference, 0.0);
  for (const auto& row : chart.values) {
    for (double v : row) {
      if (std::isfinite(v)) top = std::max(top, v);
    }
  }
  if (!(top > 0.0)) top = 1.0;
  f.xmin = 0.0;
  f.xmax = static_cast<double>(std::max<std::size_t>(1, chart.groups.size()));
  f.ymin = 0.0;
  f.ymax = top * 1.1;
  const std::size_t series = std::max<std::size_t>(1, chart.series.size());
  const double group_width = (f.x1 - f.x0) / f.xmax;
  const double bar = group_width * 0.8 / static_cast<double>(series);
  std::vector<std::string> texts;
  for (std::size_t g = 0; g < chart.groups.size(); ++g) {
    const double gx = f.x0 + group_width * static_cast<double>(g) + group_width * 0.1;
    for (std::size_t s = 0; s < chart.series.size() && s < chart.values[g].size(); ++s) {
      const double v = chart.values[g][s];
      if (std::isnan(v)) continue;
      const double height = std::isfinite(v) ? v : f.ymax;
      const double x = gx + bar * static_cast<double>(s);
      out.bars.push_back({{x + 1, f.py(height), x + bar - 1, f.py(0.0)}, s});
      texts.push_back(std::isfinite(v) ? tick_label(std::round(v * 100.0) / 100.0) : "inf");
    }
  }
  std::vector<LabelBox> taken;
  for (const BarLayout::Bar& b : out.bars)
    taken.push_back(b.box);
  // Below the subtitle, above the group labels.
  const LabelBox area{0.0, 60.0, kWidth, f.y1};
  for (std::size_t k = 0; k < out.bars.size(); ++k) {
    const LabelBox& b = out.bars[k].box;
    const double x = (b.x0 + b.x1) / 2;
    const LabelBox extent = text_box(texts[k], kValueSize, false, 0, 0);
    std::vector<LabelBox> candidates;
    for (int up = 0; up < 4; ++up) {
      const double y = b.y0 - 3 - extent.height() * (0.5 + up);
      candidates.push_back(text_box(texts[k], kValueSize, false, x, y));
    }
    const LabelBox& placed = candidates[choose_place(candidates, taken, area)];
    taken.push_back(placed);
    out.values.push_back({"value", texts[k], placed});
  }
  // The legend in a row under the group labels: a swatch and its text per series, then the
  // reference line's dashed swatch (kept off the plot, where bars reach the line).
  double lx = f.x0;
  const auto entry = [&out, &lx](const std::string& cls, const std::string& text) {
    const LabelBox extent = text_box(text, kLegendSize, false, 0, 0);
    out.legend.push_back(
        {cls, text, text_box(text, kLegendSize, false, lx + 20 + extent.width() / 2, kLegendY)});
    lx += 20 + extent.width() + 24;
  };
  for (const std::string& name : chart.series)
    entry("series", name);
  if (chart.reference > 0.0) entry("reference", chart.reference_label);
  return out;
}

}  // namespace

std::vector<PlacedLabel> bar_chart_labels(const BarChart& chart) {
  BarLayout layout = bar_layout(chart);
  std::vector<PlacedLabel> out = std::move(layout.values);
  out.insert(out.end(), layout.legend.begin(), layout.legend.end());
  return out;
}

std::string render_bar_chart(const BarChart& chart, ChartFormat format) {
  Canvas c(format);
  draw_titles(c, chart.title, chart.subtitle);
  const BarLayout layout = bar_layout(chart);
  const Frame& f = layout.frame;
  draw_axes(c, f, "", chart.y_label, false);
  cairo_t* cr = c.cr();
  for (const BarLayout::Bar& b : layout.bars) {
    c.set(kSeries[b.series % std::size(kSeries)]);
    cairo_rectangle(cr, b.box.x0, b.box.y0, b.box.width(), b.box.height());
    cairo_fill(cr);
  }
  for (const PlacedLabel& v : layout.values)
    c.text(v.text, (v.box.x0 + v.box.x1) / 2, (v.box.y0 + v.box.y1) / 2, kValueSize, 0.5, 0.5);
  const double group_width = (f.x1 - f.x0) / f.xmax;
  for (std::size_t g = 0; g < chart.groups.size(); ++g) {
    c.text(chart.groups[g], f.x0 + group_width * (static_cast<double>(g) + 0.5), f.y1 + 18, 12,
           0.5);
  }
  const double dash[] = {6.0, 4.0};
  const auto dashed_line = [&](double x0, double x1, double y) {
    c.set(kAxis);
    cairo_set_dash(cr, dash, 2, 0.0);
    cairo_set_line_width(cr, 1.2);
    cairo_move_to(cr, x0, y);
    cairo_line_to(cr, x1, y);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0.0);
  };
  if (chart.reference > 0.0) dashed_line(f.x0, f.x1, f.py(chart.reference));
  // The legend's series entries come first, in series order.
  for (std::size_t k = 0; k < layout.legend.size(); ++k) {
    const PlacedLabel& entry = layout.legend[k];
    const double x = entry.box.x0 - 20;
    if (entry.cls == "series") {
      c.set(kSeries[k % std::size(kSeries)]);
      cairo_rectangle(cr, x, kLegendY - 7, 14, 14);
      cairo_fill(cr);
    } else {
      dashed_line(x, x + 16, kLegendY);
    }
    c.text(entry.text, entry.box.x0, kLegendY, kLegendSize, 0.0, 0.5);
  }
  return c.finish();
}

}  // namespace trussplan::io
