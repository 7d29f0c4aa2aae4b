// Linear static analysis of a partly built pin-jointed truss under self-weight, with CHOLMOD.
//
// Why one fixed sparsity pattern: a search asks for hundreds of thousands of states of one
// structure, each a different subset of its struts and possibly a different set of fixed nodes.
// Every such stiffness matrix fits inside the pattern of the whole truss (3 DOF per node, a 3x3
// block per node and per strut), so the matrix is always assembled into that one pattern: struts
// not installed contribute explicit zeros, and the DOFs of nodes that are fixed or not yet touched
// become decoupled identity rows (scaled like a strut, so pivot sizes stay comparable) with zero
// load and hence zero displacement. One symbolic analysis (fill-reducing ordering, elimination
// tree) then serves every call, and a call is only a numeric LDL' factorisation and a solve.
//
// Thread safety: CHOLMOD's cholmod_common and factor objects are mutable scratch. Each concurrent
// caller takes a Workspace (its own common, matrix, factor and vectors) from a pool guarded by a
// mutex and returns it afterwards, so steady-state calls allocate nothing and never share one.
#pragma once

#include <array>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include <cholmod.h>
#include "trussplan/core/structure.hpp"
#include "trussplan/costs/facility.hpp"
#include "trussplan/costs/stability.hpp"

namespace trussplan::detail {

class TrussSolver {
 public:
  TrussSolver(const Structure& structure, const Facility& facility);
  ~TrussSolver();
  TrussSolver(const TrussSolver&) = delete;
  TrussSolver& operator=(const TrussSolver&) = delete;

  StabilityResult solve(std::span<const StrutId> installed,
                        std::span<const NodeId> fixed_nodes) const;

  /// A pivot of LDL' no larger than this fraction of its row's diagonal entry means the matrix is
  /// singular up to rounding. In the regular lattice a state is either exactly a mechanism or
  /// comfortably stiff: over 9000 random strut sets of the 1- to 3-ring hexagons, checked against
  /// the eigenvalues of the dense matrix, every stiff state's smallest relative pivot was above
  /// 8e-4 and every mechanism's below 1e-14, so a threshold between them separates the two.
  static constexpr double kRelativePivotTolerance = 1e-9;

 private:
  struct Workspace;
  /// Where one strut's stiffness goes in the values array of the upper-triangular matrix.
  struct StrutEntries {
    std::array<int, 6> block_a;            // upper triangle of the 3x3 block (a, a)
    std::array<int, 6> block_b;            // upper triangle of the 3x3 block (b, b)
    std::array<int, 9> coupling;           // the whole 3x3 block (a, b), a < b, row-major
    std::array<double, 6> block_value;     // k e_r e_s for (r, s) = 00 01 02 11 12 22
    std::array<double, 9> coupling_value;  // k e_r e_s, row-major (subtracted)
  };

  std::unique_ptr<Workspace> acquire() const;
  void release(std::unique_ptr<Workspace> workspace) const;
  StabilityResult solve_in(Workspace& w, std::span<const StrutId> installed,
                           std::span<const NodeId> fixed_nodes) const;

  /// Sets the compressed-column pattern from (row, column) DOF pairs, through dof_position_.
  void build_pattern(const std::vector<std::array<int, 2>>& dof_entries);
  /// A CHOLMOD header over the pattern (and `values`, or none for the pattern alone).
  cholmod_sparse pattern_view(double* values) const;

  std::vector<Strut> struts_;
  int node_count_ = 0;
  int dof_count_ = 0;  // 3 per node: x, y, z of node n are DOFs 3n, 3n+1, 3n+2
  // Upper-triangular compressed-column pattern of the whole truss's stiffness matrix, its rows and
  // columns in fill-reducing order: DOF d is row and column dof_position_[d].
  std::vector<int> dof_position_;
  std::vector<int> column_starts_;
  std::vector<int> row_indices_;
  std::vector<int> diagonal_entry_;        // per DOF, its index in the values array
  std::vector<int> diagonal_of_position_;  // per matrix row, its diagonal's index in the values
  std::vector<StrutEntries> strut_entries_;
  double decoupled_stiffness_ = 1.0;  // diagonal of a fixed or untouched DOF
  double strut_weight_ = 0.0;         // N
  double node_weight_ = 0.0;          // N

  mutable std::mutex pool_mutex_;
  mutable std::vector<std::unique_ptr<Workspace>> pool_;
};

}  // namespace trussplan::detail
