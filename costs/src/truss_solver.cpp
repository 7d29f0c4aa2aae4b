#include "truss_solver.hpp"

#include "cholmod_view.hpp"

#include <cholmod.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace trussplan::detail {
namespace {

using Block = TrussSolver::Block;
using Triple = std::array<double, 3>;

enum NodeState : std::uint8_t { kUntouched = 0, kFree = 1, kFixed = 2 };

/// A fill-reducing elimination order of the nodes of the whole truss: AMD on its node graph.
std::vector<NodeId> amd_node_order(int node_count, std::span<const Strut> struts) {
  if (node_count == 0) return {};
  // The upper triangle of the node adjacency, by columns, each column's rows sorted and its
  // diagonal last.
  std::vector<std::vector<int>> rows_of_column(static_cast<std::size_t>(node_count));
  for (const Strut& strut : struts) {
    rows_of_column[std::max(strut.a, strut.b)].push_back(std::min(strut.a, strut.b));
  }
  std::vector<int> column_starts = {0};
  std::vector<int> rows;
  for (int column = 0; column < node_count; ++column) {
    auto& column_rows = rows_of_column[column];
    std::sort(column_rows.begin(), column_rows.end());
    rows.insert(rows.end(), column_rows.begin(), column_rows.end());
    rows.push_back(column);
    column_starts.push_back(static_cast<int>(rows.size()));
  }
  cholmod_common common;
  cholmod_start(&common);
  common.print = 0;
  common.error_handler = nullptr;
  cholmod_sparse pattern = upper_triangle_view(static_cast<std::size_t>(node_count), rows.size(),
                                               column_starts.data(), rows.data(), nullptr);
  std::vector<NodeId> order(static_cast<std::size_t>(node_count));
  const bool ordered = cholmod_amd(&pattern, nullptr, 0, order.data(), &common) != 0;
  cholmod_finish(&common);
  if (!ordered) throw std::runtime_error("AMD could not order the truss's node graph");
  return order;
}

/// a -= b c^T, all 3x3.
void subtract_product_transposed(Block& a, const Block& b, const Block& c) {
  for (int r = 0; r < 3; ++r) {
    for (int s = 0; s < 3; ++s) {
      a[3 * r + s] -=
          b[3 * r] * c[3 * s] + b[3 * r + 1] * c[3 * s + 1] + b[3 * r + 2] * c[3 * s + 2];
    }
  }
}

}  // namespace

/// Everything one call mutates. The per-node and per-strut arrays are sized for the whole truss
/// once; the factor's arrays grow to the largest state seen and are then recycled.
struct TrussSolver::Workspace {
  std::vector<std::uint8_t> node_state;
  std::vector<std::uint8_t> strut_installed;
  std::vector<int> local_of_node;     // a free node's place in the elimination order
  std::vector<NodeId> node_of_local;  // and back
  // The assembled matrix, by free node: its diagonal block, and in compressed columns the
  // installed struts to free nodes earlier in the order (their coupling blocks, -EA/L e e^T, are
  // the upper block triangle).
  std::vector<Block> diagonal;
  std::vector<int> coupling_starts;
  std::vector<int> coupling_row;
  std::vector<StrutId> coupling_strut;
  // The elimination tree, and L by compressed block columns, each column's rows increasing.
  std::vector<int> parent;
  std::vector<int> flag;
  std::vector<int> column_count;  // blocks of each column of L (analyse), then those filled so far
  std::vector<int> column_starts;
  std::vector<int> l_rows;
  std::vector<Block> l_blocks;
  // Each diagonal block's own unit lower factor (l10, l20, l21) and pivots (d0, d1, d2).
  std::vector<Triple> block_lower;
  std::vector<Triple> pivots;
  std::vector<Block> row_accumulator;  // the block row of L being computed, scattered
  std::vector<int> pattern;            // its nonzero blocks, in topological order
  std::vector<Triple> solution;        // the load, then the displacement, per free node

  explicit Workspace(const TrussSolver& solver) {
    const auto nodes = static_cast<std::size_t>(solver.node_count_);
    node_state.assign(nodes, kUntouched);
    strut_installed.assign(solver.struts_.size(), 0);
    local_of_node.assign(nodes, -1);
    node_of_local.assign(nodes, 0);
    diagonal.resize(nodes);
    coupling_starts.resize(nodes + 1);
    coupling_row.resize(solver.struts_.size());
    coupling_strut.resize(solver.struts_.size());
    parent.resize(nodes);
    flag.resize(nodes);
    column_count.resize(nodes);
    column_starts.resize(nodes + 1);
    block_lower.resize(nodes);
    pivots.resize(nodes);
    row_accumulator.assign(nodes, Block{});
    pattern.resize(nodes);
    solution.resize(nodes);
  }
};

TrussSolver::TrussSolver(const Structure& structure, const Facility& facility)
    : struts_(structure.struts().begin(), structure.struts().end()),
      node_count_(static_cast<int>(structure.nodes().size())),
      strut_weight_(facility.strut_mass * facility.gravity),
      node_weight_(facility.node_mass * facility.gravity) {
  node_in_order_ = amd_node_order(node_count_, struts_);

  incidence_starts_.assign(static_cast<std::size_t>(node_count_) + 1, 0);
  for (const Strut& strut : struts_) {
    ++incidence_starts_[strut.a + 1];
    ++incidence_starts_[strut.b + 1];
  }
  for (int node = 0; node < node_count_; ++node) {
    incidence_starts_[node + 1] += incidence_starts_[node];
  }
  incidence_.resize(2 * struts_.size());
  std::vector<int> filled(incidence_starts_.begin(), incidence_starts_.end() - 1);
  for (StrutId id = 0; id < static_cast<StrutId>(struts_.size()); ++id) {
    const Strut& strut = struts_[id];
    incidence_[filled[strut.a]++] = {id, strut.b};
    incidence_[filled[strut.b]++] = {id, strut.a};
  }

  for (const Strut& strut : struts_) {
    const auto pa = structure.position(strut.a);
    const auto pb = structure.position(strut.b);
    const std::array<double, 3> d = {pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]};
    const double length = std::hypot(d[0], d[1], d[2]);
    const double stiffness = facility.youngs_modulus * facility.strut_area / length;
    Block block;
    for (int r = 0; r < 3; ++r) {
      for (int s = 0; s < 3; ++s) {
        block[3 * r + s] = stiffness * d[r] * d[s] / (length * length);
      }
    }
    strut_block_.push_back(block);
  }

  // One workspace now, so that the first call finds it ready.
  pool_.release(std::make_unique<Workspace>(*this));
}

TrussSolver::~TrussSolver() = default;

StabilityResult TrussSolver::solve(std::span<const StrutId> installed,
                                   std::span<const NodeId> fixed_nodes) const {
  if (installed.empty()) return {};
  return pool_.with([this] { return std::make_unique<Workspace>(*this); },
                    [&](Workspace& w) { return solve_in(w, installed, fixed_nodes); });
}

StabilityResult TrussSolver::solve_in(Workspace& w, std::span<const StrutId> installed,
                                      std::span<const NodeId> fixed_nodes) const {
  mark_state(w, installed, fixed_nodes);
  const int free_nodes = number_free_nodes(w);
  StabilityResult result;
  result.free_dofs = 3 * free_nodes;
  if (free_nodes > 0) {
    assemble(w, free_nodes);
    analyse(w, free_nodes);
    result.mechanism = !factorise(w, free_nodes);
  }
  if (free_nodes > 0 && !result.mechanism) {
    solve_factorised(w, free_nodes);
    double max_squared = 0.0;
    for (int k = 0; k < free_nodes; ++k) {
      const Triple& u = w.solution[k];
      max_squared = std::max(max_squared, u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    }
    result.max_deflection = std::sqrt(max_squared);
    if (!std::isfinite(result.max_deflection)) {
      result.mechanism = true;
      result.max_deflection = 0.0;
    }
  }
  clear_marks(w, installed);
  return result;
}

void TrussSolver::mark_state(Workspace& w, std::span<const StrutId> installed,
                             std::span<const NodeId> fixed_nodes) const {
  for (const StrutId id : installed) {
    if (id < 0 || static_cast<std::size_t>(id) >= struts_.size()) {
      throw std::out_of_range("stability: strut id " + std::to_string(id) +
                              " is not in the structure");
    }
    w.strut_installed[id] = 1;  // a strut listed twice is still one strut
    w.node_state[struts_[id].a] = kFree;
    w.node_state[struts_[id].b] = kFree;
  }
  for (const NodeId id : fixed_nodes) {
    if (id < 0 || id >= node_count_) {
      throw std::out_of_range("stability: node id " + std::to_string(id) +
                              " is not in the structure");
    }
    if (w.node_state[id] == kFree) w.node_state[id] = kFixed;
  }
}

int TrussSolver::number_free_nodes(Workspace& w) const {
  int free_nodes = 0;
  for (const NodeId node : node_in_order_) {
    if (w.node_state[node] != kFree) continue;
    w.local_of_node[node] = free_nodes;
    w.node_of_local[free_nodes++] = node;
  }
  return free_nodes;
}

void TrussSolver::assemble(Workspace& w, int free_nodes) const {
  int couplings = 0;
  w.coupling_starts[0] = 0;
  for (int k = 0; k < free_nodes; ++k) {
    const NodeId node = w.node_of_local[k];
    Block diagonal{};
    int struts_here = 0;
    for (int e = incidence_starts_[node]; e < incidence_starts_[node + 1]; ++e) {
      const Incidence& incidence = incidence_[e];
      if (!w.strut_installed[incidence.strut]) continue;
      ++struts_here;
      const Block& block = strut_block_[incidence.strut];
      for (std::size_t r = 0; r < block.size(); ++r) {
        diagonal[r] += block[r];
      }
      if (w.node_state[incidence.other] == kFree && w.local_of_node[incidence.other] < k) {
        w.coupling_row[couplings] = w.local_of_node[incidence.other];
        w.coupling_strut[couplings++] = incidence.strut;
      }
    }
    w.coupling_starts[k + 1] = couplings;
    w.diagonal[k] = diagonal;
    // Self-weight in -z: the node's own and half of each installed strut it ends.
    w.solution[k] = {0.0, 0.0, -(node_weight_ + 0.5 * strut_weight_ * struts_here)};
  }
}

void TrussSolver::analyse(Workspace& w, int free_nodes) const {
  // Davis's LDL symbolic step on the block pattern: row k of L has a block in every column on the
  // tree paths from each coupling (i, k) up to k; walking them sets each node's parent (the first
  // row that reaches it) and counts the blocks of its column.
  for (int k = 0; k < free_nodes; ++k) {
    w.parent[k] = -1;
    w.flag[k] = k;
    w.column_count[k] = 0;
    for (int p = w.coupling_starts[k]; p < w.coupling_starts[k + 1]; ++p) {
      for (int i = w.coupling_row[p]; w.flag[i] != k; i = w.parent[i]) {
        if (w.parent[i] == -1) w.parent[i] = k;
        ++w.column_count[i];
        w.flag[i] = k;
      }
    }
  }
  w.column_starts[0] = 0;
  for (int k = 0; k < free_nodes; ++k) {
    w.column_starts[k + 1] = w.column_starts[k] + w.column_count[k];
  }
  const auto blocks = static_cast<std::size_t>(w.column_starts[free_nodes]);
  if (w.l_blocks.size() < blocks) {
    w.l_rows.resize(blocks);
    w.l_blocks.resize(blocks);
  }
}

bool TrussSolver::factorise(Workspace& w, int free_nodes) const {
  // Up-looking LDL' (Davis's LDL numeric step) on 3x3 blocks. For block row k, with
  // W_ki = L_ki D_i: A_ki = sum over j < i of W_kj L_ij^T + W_ki L_ii^T, so taking the columns i
  // of row k's pattern in topological order, W_ki = (A_ki - the earlier terms) L_ii^-T, and each
  // W_ki is subtracted at once from the rows of column i below it. Then L_ki = W_ki D_i^-1 and the
  // diagonal block A_kk - sum W_ki L_ki^T is factorised as a scalar 3x3 LDL'.
  std::fill_n(w.flag.begin(), free_nodes, -1);
  for (int k = 0; k < free_nodes; ++k) {
    w.flag[k] = k;
    w.column_count[k] = 0;
    int top = free_nodes;
    for (int p = w.coupling_starts[k]; p < w.coupling_starts[k + 1]; ++p) {
      int i = w.coupling_row[p];
      const Block& block = strut_block_[w.coupling_strut[p]];
      for (std::size_t r = 0; r < block.size(); ++r) {
        w.row_accumulator[i][r] = -block[r];
      }
      int length = 0;
      for (; w.flag[i] != k; i = w.parent[i]) {
        w.pattern[length++] = i;
        w.flag[i] = k;
      }
      while (length > 0) {
        w.pattern[--top] = w.pattern[--length];
      }
    }

    Block diagonal = w.diagonal[k];
    for (; top < free_nodes; ++top) {
      const int i = w.pattern[top];
      Block product = w.row_accumulator[i];  // becomes W_ki
      w.row_accumulator[i] = Block{};
      const auto [l10, l20, l21] = w.block_lower[i];
      for (int r = 0; r < 3; ++r) {
        product[3 * r + 1] -= l10 * product[3 * r];
        product[3 * r + 2] -= l20 * product[3 * r] + l21 * product[3 * r + 1];
      }
      const int begin = w.column_starts[i];
      for (int q = begin; q < begin + w.column_count[i]; ++q) {
        subtract_product_transposed(w.row_accumulator[w.l_rows[q]], product, w.l_blocks[q]);
      }
      Block l = product;
      for (int r = 0; r < 3; ++r) {
        for (int s = 0; s < 3; ++s) {
          l[3 * r + s] /= w.pivots[i][s];
        }
      }
      subtract_product_transposed(diagonal, product, l);
      const int at = begin + w.column_count[i]++;
      w.l_rows[at] = k;
      w.l_blocks[at] = l;
    }

    // The scalar LDL' of the diagonal block, its lower triangle. A pivot at or below the
    // tolerance times the DOF's assembled diagonal entry (or NaN) is the zero pivot of a
    // mechanism, up to rounding.
    const Block& assembled = w.diagonal[k];
    const auto stiff = [&](double pivot, int dof) {
      return pivot > kRelativePivotTolerance * assembled[4 * dof];
    };
    const double d0 = diagonal[0];
    if (!stiff(d0, 0)) return false;
    const double l10 = diagonal[3] / d0;
    const double l20 = diagonal[6] / d0;
    const double d1 = diagonal[4] - l10 * diagonal[3];
    if (!stiff(d1, 1)) return false;
    const double l21 = (diagonal[7] - l20 * diagonal[3]) / d1;
    const double d2 = diagonal[8] - l20 * diagonal[6] - l21 * l21 * d1;
    if (!stiff(d2, 2)) return false;
    w.block_lower[k] = {l10, l20, l21};
    w.pivots[k] = {d0, d1, d2};
  }
  return true;
}

void TrussSolver::solve_factorised(Workspace& w, int free_nodes) const {
  // L z = load, column by column.
  for (int j = 0; j < free_nodes; ++j) {
    Triple& z = w.solution[j];
    const auto [l10, l20, l21] = w.block_lower[j];
    z[1] -= l10 * z[0];
    z[2] -= l20 * z[0] + l21 * z[1];
    for (int q = w.column_starts[j]; q < w.column_starts[j + 1]; ++q) {
      const Block& l = w.l_blocks[q];
      Triple& below = w.solution[w.l_rows[q]];
      for (int r = 0; r < 3; ++r) {
        below[r] -= l[3 * r] * z[0] + l[3 * r + 1] * z[1] + l[3 * r + 2] * z[2];
      }
    }
  }
  // D y = z, then L^T u = y from the last column back.
  for (int j = 0; j < free_nodes; ++j) {
    for (int r = 0; r < 3; ++r) {
      w.solution[j][r] /= w.pivots[j][r];
    }
  }
  for (int j = free_nodes - 1; j >= 0; --j) {
    Triple y = w.solution[j];
    for (int q = w.column_starts[j]; q < w.column_starts[j + 1]; ++q) {
      const Block& l = w.l_blocks[q];
      const Triple& u = w.solution[w.l_rows[q]];
      for (int s = 0; s < 3; ++s) {
        y[s] -= l[s] * u[0] + l[3 + s] * u[1] + l[6 + s] * u[2];
      }
    }
    const auto [l10, l20, l21] = w.block_lower[j];
    y[1] -= l21 * y[2];
    y[0] -= l10 * y[1] + l20 * y[2];
    w.solution[j] = y;
  }
}

void TrussSolver::clear_marks(Workspace& w, std::span<const StrutId> installed) const {
  for (const StrutId id : installed) {
    w.strut_installed[id] = 0;
    w.node_state[struts_[id].a] = kUntouched;
    w.node_state[struts_[id].b] = kUntouched;
  }
}

}  // namespace trussplan::detail
