#include "trussplan/io/label_placement.hpp"

#include <cairo.h>

#include <algorithm>
#include <stdexcept>

namespace trussplan::io {

double LabelBox::overlap(const LabelBox& other) const {
  const double w = std::min(x1, other.x1) - std::max(x0, other.x0);
  const double h = std::min(y1, other.y1) - std::max(y0, other.y0);
  return w > 0.0 && h > 0.0 ? w * h : 0.0;
}

LabelBox text_box(const std::string& text, double font_size, bool bold, double x, double y) {
  // The toy text API needs a context; a 1x1 image surface is the cheapest that measures as the
  // PNG drawings draw.
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1);
  cairo_t* cr = cairo_create(surface);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, font_size);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  cairo_font_extents_t font;
  cairo_font_extents(cr, &font);
  const cairo_status_t status = cairo_status(cr);
  cairo_destroy(cr);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(std::string("cairo: ") + cairo_status_to_string(status));
  const double half_width = extents.x_advance / 2;
  const double half_height = (font.ascent + font.descent) / 2;
  return {x - half_width, y - half_height, x + half_width, y + half_height};
}

std::size_t choose_place(const std::vector<LabelBox>& candidates,
                         const std::vector<LabelBox>& taken, const LabelBox& area) {
  std::size_t best = 0;
  double least = -1.0;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const LabelBox& c = candidates[k];
    double covered = c.area() - c.overlap(area);
    for (const LabelBox& t : taken)
      covered += c.overlap(t);
    if (covered == 0.0) return k;
    if (least < 0.0 || covered < least) {
      best = k;
      least = covered;
    }
  }
  return best;
}

}  // namespace trussplan::io
