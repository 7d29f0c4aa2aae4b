// The reference analysis of a partly built truss under self-weight, with CHOLMOD's sparse LDL'.
//
// This was the stability solver until issue 15; TrussSolver (truss_solver.hpp) now answers every
// call of the search and this one stays as its independent check
// (CostEvaluator::stability_reference): the same model and the same mechanism rule, computed by a
// different factorisation in a different (DOF-level) order, by a library the fast path shares no
// code with.
//
// How one call stays cheap: a search asks for hundreds of thousands of states of one structure,
// each a different subset of its struts and possibly a different set of fixed nodes. Every such
// stiffness matrix is a principal submatrix (the free nodes' DOFs) of the matrix of the whole truss
// with its uninstalled struts' entries zero. So the whole truss's pattern is built and ordered
// (AMD) once; a call keeps the rows and columns of its free DOFs, in that order, and hands CHOLMOD
// a matrix that is already in fill-reducing order. CHOLMOD's per-call symbolic work is then only
// the elimination tree and column counts in natural order (no ordering, no permuted copy), and the
// numeric LDL' works on the free DOFs alone. Measured on the 102-strut truss, this costs the same
// as refactorising in the whole pattern with a reused analysis when nearly every node is free,
// and a third of it when half are.
//
// Thread safety: CHOLMOD's cholmod_common is mutable scratch. Each concurrent caller takes a
// Workspace (its own common and buffers) from a pool guarded by a mutex and returns it afterwards,
// so callers never share one and the buffers are reused; the only per-call allocation is the
// factor CHOLMOD builds for the state.
#pragma once

#include <cholmod.h>

#include <array>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "trussplan/core/structure.hpp"
#include "trussplan/costs/facility.hpp"
#include "trussplan/costs/stability.hpp"
#include "workspace_pool.hpp"

namespace trussplan::detail {

class CholmodTrussSolver {
 public:
  CholmodTrussSolver(const Structure& structure, const Facility& facility);
  ~CholmodTrussSolver();
  CholmodTrussSolver(const CholmodTrussSolver&) = delete;
  CholmodTrussSolver& operator=(const CholmodTrussSolver&) = delete;

  StabilityResult solve(std::span<const StrutId> installed,
                        std::span<const NodeId> fixed_nodes) const;

 private:
  struct Workspace;
  /// Where one strut's stiffness goes among the entries of the whole truss's pattern.
  struct StrutEntries {
    std::array<int, 6> block_a;            // upper triangle of the 3x3 block (a, a)
    std::array<int, 6> block_b;            // upper triangle of the 3x3 block (b, b)
    std::array<int, 9> coupling;           // the whole 3x3 block (a, b), a < b, row-major
    std::array<double, 6> block_value;     // k e_r e_s for (r, s) = 00 01 02 11 12 22
    std::array<double, 9> coupling_value;  // k e_r e_s, row-major (subtracted)
  };

  StabilityResult solve_in(Workspace& w, std::span<const StrutId> installed,
                           std::span<const NodeId> fixed_nodes) const;
  /// Sets the compressed-column pattern from (row, column) DOF pairs, through dof_position_.
  void build_pattern(const std::vector<std::array<int, 2>>& dof_entries);

  std::vector<Strut> struts_;
  int node_count_ = 0;
  int dof_count_ = 0;  // 3 per node: x, y, z of node n are DOFs 3n, 3n+1, 3n+2
  // Upper-triangular compressed-column pattern of the whole truss's stiffness matrix, its rows and
  // columns in fill-reducing order: DOF d is row and column dof_position_[d].
  std::vector<int> dof_position_;
  std::vector<int> dof_at_position_;
  std::vector<int> column_starts_;
  std::vector<int> row_indices_;
  std::vector<StrutEntries> strut_entries_;
  std::vector<std::array<int, 6>> node_block_entries_;  // upper triangle of each node's own block
  double strut_weight_ = 0.0;                           // N
  double node_weight_ = 0.0;                            // N

  mutable WorkspacePool<Workspace> pool_;
};

}  // namespace trussplan::detail
