// Private to trussplan_io: getting the bytes of a cairo drawing into a std::string, shared by the
// charts and the grid drawings.
#pragma once

#include <cairo.h>

#include <stdexcept>
#include <string>

namespace trussplan::io::detail {

/// cairo's write callback: appends to the std::string behind `closure`.
inline cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

/// Destroys `cr`, appends the PNG encoding of `surface` to `bytes` when `png` (an image surface;
/// a stream surface has written its bytes already), finishes and destroys `surface`. Throws
/// std::runtime_error when cairo reports a problem; both are destroyed either way.
inline void finish_surface(cairo_t* cr, cairo_surface_t* surface, bool png, std::string& bytes) {
  cairo_destroy(cr);
  bool encoded = true;
  if (png) {
    cairo_surface_flush(surface);
    encoded =
        cairo_surface_write_to_png_stream(surface, append_bytes, &bytes) == CAIRO_STATUS_SUCCESS;
  }
  cairo_surface_finish(surface);
  const cairo_status_t status = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  if (!encoded) throw std::runtime_error("cairo could not encode the PNG");
  if (status != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(std::string("cairo: ") + cairo_status_to_string(status));
  }
}

}  // namespace trussplan::io::detail
