// Charts a person can open: the Pareto front of two cost terms and the cost-comparison matrix as
// grouped bars, drawn with cairo as SVG or PNG. The renderers return the file's bytes; callers
// write them with write_file_atomically.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "trussplan/io/label_placement.hpp"

namespace trussplan::io {

enum class ChartFormat { Svg, Png };

/// The front as points (x: the first term, y: the second), by increasing x. Each point is one
/// filled circle in the plot (and the legend has one more); the staircase joins them along the
/// boundary of the region the front dominates.
struct ParetoChart {
  std::string title;
  std::string subtitle;
  std::string x_label;
  std::string y_label;
  std::vector<std::pair<double, double>> points;
};

/// Grouped bars: one group per entry of `groups`, one bar per entry of `series` in each, of
/// height values[group][series]. A NaN value draws no bar; +infinity draws a bar to the top of
/// the axis marked "inf". `reference` (when positive) draws a dashed line across at that height,
/// e.g. 1 for "the optimum", with its label in the legend (a line's label on the plot would lie
/// on the bars that reach it). Each bar's value is written above it, a line higher where it would
/// cover a bar or another value.
struct BarChart {
  std::string title;
  std::string subtitle;
  std::string y_label;
  std::vector<std::string> groups;
  std::vector<std::string> series;
  std::vector<std::vector<double>> values;
  double reference = 0.0;
  std::string reference_label;
};

/// The RGB colour (0-255) of the Pareto chart's point markers, which nothing else in the chart
/// uses (tests count the markers by it).
inline constexpr int kParetoMarkerRgb[3] = {214, 39, 40};

std::string render_pareto_chart(const ParetoChart& chart, ChartFormat format);
std::string render_bar_chart(const BarChart& chart, ChartFormat format);
/// The bar values' and the legend's texts as render_bar_chart places them (classes "value",
/// "series", "reference").
std::vector<PlacedLabel> bar_chart_labels(const BarChart& chart);

}  // namespace trussplan::io
