#include "trussplan/core/cell.hpp"

#include <cmath>
#include <ostream>

namespace trussplan {

std::string to_string(Cell c) {
  return "(" + std::to_string(c.i) + "," + std::to_string(c.j) + ")";
}

std::ostream& operator<<(std::ostream& os, Cell c) {
  return os << to_string(c);
}

const char* to_string(Layer layer) {
  return layer == Layer::Top ? "top" : "bottom";
}

std::string to_string(Hour h) {
  return std::to_string(h.clock());
}

double LatticeGeometry::effective_depth() const {
  return depth > 0.0 ? depth : strut_length * std::sqrt(2.0 / 3.0);
}

double LatticeGeometry::x_of(Cell c) const {
  return c.i * strut_length / (2.0 * std::sqrt(3.0));
}

double LatticeGeometry::y_of(Cell c) const {
  return c.j * strut_length / 2.0;
}

}  // namespace trussplan
