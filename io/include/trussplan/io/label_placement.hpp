// One rule for where the labels of the drawings and charts go, so that they do not cover each
// other: a label comes with candidate places in the caller's order of preference and takes the
// first whose box lies inside the area given and overlaps no box already taken (cell indices,
// titles, other labels, the clock rose); when every candidate overlaps something, the one that
// overlaps least. Boxes come from the text's extents in the drawings' font, as cairo measures it.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace trussplan::io {

/// An axis-aligned box in pixels, y down.
struct LabelBox {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;

  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
  double area() const { return width() * height(); }
  /// The area this box shares with `other` (0 when they touch or lie apart).
  double overlap(const LabelBox& other) const;
};

/// The box of `text` in a `font_size` pixel DejaVu Sans, bold or not, centred at (x, y): its
/// advance across, the font's ascent plus descent down.
LabelBox text_box(const std::string& text, double font_size, bool bold, double x, double y);

/// The index in `candidates` (not empty) of the place to use: the first that lies inside `area`
/// and overlaps none of `taken`, else the one with the least overlap (area outside `area`
/// counting as overlap), the earlier on ties.
std::size_t choose_place(const std::vector<LabelBox>& candidates,
                         const std::vector<LabelBox>& taken, const LabelBox& area);

/// A label as a drawing or chart placed it: its class (as in the SVG), its text and its box.
struct PlacedLabel {
  std::string cls;
  std::string text;
  LabelBox box;
};

}  // namespace trussplan::io
