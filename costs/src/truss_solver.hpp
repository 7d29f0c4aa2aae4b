// Linear static analysis of a partly built pin-jointed truss under self-weight: a sparse LDL' of
// 3x3 node blocks, written for the many small systems a search asks for.
//
// Why not a library: a search asks for hundreds of thousands of states of one structure, each a
// different subset of its struts and possibly a different set of fixed nodes, and each system is
// small (51 to 81 free DOFs on the 102-strut truss, a few hundred on the 3-ring hexagon). CHOLMOD
// spent most of its 12 us per call on the NASA truss in symbolic bookkeeping sized for large
// matrices (row and column counts, elimination tree, transposes, postorder, allocating the
// factor); the numbers themselves are a few thousand flops. Here:
//
// - Node blocks: every strut couples the three DOFs of one node with the three of another, so the
//   matrix, its fill and the symbolic work are those of the node graph (a third of the size in
//   each dimension, a ninth of the entries), and the numeric work runs on dense 3x3 blocks.
// - Order once: an AMD order of the whole truss's node graph is computed in the constructor. A
//   state's free nodes are eliminated in that order restricted to them, which keeps the fill
//   low (the stiffness matrix of a state is a principal submatrix of the whole truss's, with the
//   uninstalled struts' entries zero) at no per-call ordering cost.
// - Cheap symbolic per call: the elimination tree and column counts of the free nodes' block
//   pattern by the up-looking method of Davis's LDL (O(blocks of L), integers only), then an
//   up-looking numeric LDL' row by row over the same tree.
// - No allocation per call: each Workspace's buffers only grow (to the largest state seen), so
//   any size of structure works, with no node limit and no fallback.
// - The same mechanism rule as before: inside each diagonal block the factorisation is scalar
//   LDL', so each DOF has its own pivot, and a pivot <= kRelativePivotTolerance times that DOF's
//   assembled diagonal entry (or not a number), or a displacement that is not finite, means a
//   mechanism. The pivots themselves differ from CHOLMOD's by rounding only (the DOFs are
//   eliminated in a different order), far below the gap between stiff states and mechanisms.
//
// The previous solver (CHOLMOD, cholmod_truss_solver.hpp) stays as the reference the tests hold
// this one to (CostEvaluator::stability_reference).
//
// Thread safety: each concurrent caller takes a Workspace from a pool guarded by a mutex and
// returns it afterwards, so callers never share one and the buffers are reused.
#pragma once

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

  /// A dense 3x3 block, row-major.
  using Block = std::array<double, 9>;

 private:
  struct Workspace;
  /// One strut seen from one of its end nodes.
  struct Incidence {
    StrutId strut;
    NodeId other;
  };

  StabilityResult solve_in(Workspace& w, std::span<const StrutId> installed,
                           std::span<const NodeId> fixed_nodes) const;
  /// Marks the installed struts and the nodes they touch (free, or fixed when listed).
  void mark_state(Workspace& w, std::span<const StrutId> installed,
                  std::span<const NodeId> fixed_nodes) const;
  /// Numbers the free nodes in elimination order; returns how many there are.
  int number_free_nodes(Workspace& w) const;
  /// Each free node's diagonal block and load, and the couplings to earlier free nodes.
  void assemble(Workspace& w, int free_nodes) const;
  /// The elimination tree and the number of blocks in each column of L.
  void analyse(Workspace& w, int free_nodes) const;
  /// LDL' of the assembled matrix; false when a pivot shows a mechanism.
  bool factorise(Workspace& w, int free_nodes) const;
  /// The displacements of the free nodes, in place of the load.
  void solve_factorised(Workspace& w, int free_nodes) const;
  void clear_marks(Workspace& w, std::span<const StrutId> installed) const;

  std::vector<Strut> struts_;
  int node_count_ = 0;
  std::vector<NodeId> node_in_order_;  // the fill-reducing elimination order of the whole truss
  std::vector<int> incidence_starts_;  // node n's struts: incidence_[starts[n] .. starts[n + 1])
  std::vector<Incidence> incidence_;
  std::vector<Block> strut_block_;  // EA/L e e^T, e the strut's unit direction
  double strut_weight_ = 0.0;       // N
  double node_weight_ = 0.0;        // N

  mutable WorkspacePool<Workspace> pool_;
};

}  // namespace trussplan::detail
