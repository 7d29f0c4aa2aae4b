// A cholmod_sparse header over arrays the caller owns: the upper triangle of a symmetric matrix
// in compressed columns, sorted and packed (the one shape both stability solvers hand CHOLMOD).
#pragma once

#include <cholmod.h>

#include <cstddef>

namespace trussplan::detail {

/// `values` null: the pattern alone.
inline cholmod_sparse upper_triangle_view(std::size_t size, std::size_t nonzeros,
                                          int* column_starts, int* rows, double* values) {
  cholmod_sparse view{};
  view.nrow = view.ncol = size;
  view.nzmax = nonzeros;
  view.p = column_starts;
  view.i = rows;
  view.x = values;
  view.stype = 1;
  view.itype = CHOLMOD_INT;
  view.xtype = values != nullptr ? CHOLMOD_REAL : CHOLMOD_PATTERN;
  view.dtype = CHOLMOD_DOUBLE;
  view.sorted = true;
  view.packed = true;
  return view;
}

}  // namespace trussplan::detail
