#include "cholmod_truss_solver.hpp"

#include "cholmod_view.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "truss_solver.hpp"

namespace trussplan::detail {
namespace {

/// The (r, s), r <= s, entries of a symmetric 3x3 block in the order StrutEntries stores them.
constexpr std::array<std::array<int, 2>, 6> kUpperBlock = {
    {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}}};

enum NodeState : std::uint8_t { kUntouched = 0, kFree = 1, kFixed = 2 };

/// Sets up a cholmod_common for this solver's calls.
void start_common(cholmod_common& common, int ordering) {
  cholmod_start(&common);
  common.print = 0;  // a mechanism is an expected outcome, not something to print
  common.error_handler = nullptr;
  // The matrices are small (3 DOF per node): simplicial LDL' has the least overhead per call
  // (supernodal was three times slower on the 102-strut truss with the reference BLAS).
  common.supernodal = CHOLMOD_SIMPLICIAL;
  common.final_ll = false;
  common.nmethods = 1;
  common.method[0].ordering = ordering;
  common.postorder = ordering != CHOLMOD_NATURAL;
}

}  // namespace

/// Everything one call mutates, sized for the whole truss once and then recycled.
struct CholmodTrussSolver::Workspace {
  cholmod_common common{};
  cholmod_dense* displacement = nullptr;  // cholmod_solve2's reusable output and scratch
  cholmod_dense* solve_y = nullptr;
  cholmod_dense* solve_e = nullptr;
  std::vector<std::uint8_t> node_state;
  std::vector<std::uint8_t> strut_seen;
  std::vector<int> local_of_position;  // per position of the whole pattern, the free DOF's index
  std::vector<int> local_entry;        // per entry of the whole pattern, its index in the state's
  std::vector<int> entry_of_local;     // and back
  std::vector<int> column_starts;      // the state's matrix: upper triangle, compressed columns
  std::vector<int> rows;
  std::vector<double> values;
  std::vector<int> diagonal_entry;
  std::vector<double> load;

  explicit Workspace(const CholmodTrussSolver& solver) {
    start_common(common, CHOLMOD_NATURAL);  // the matrices come in fill-reducing order
    const auto n = static_cast<std::size_t>(solver.dof_count_);
    const std::size_t nnz = solver.row_indices_.size();
    node_state.assign(static_cast<std::size_t>(solver.node_count_), kUntouched);
    strut_seen.assign(solver.struts_.size(), 0);
    local_of_position.assign(n, -1);
    local_entry.assign(nnz, -1);
    entry_of_local.assign(nnz, -1);
    column_starts.assign(n + 1, 0);
    rows.assign(nnz, 0);
    values.assign(nnz, 0.0);
    diagonal_entry.assign(n, 0);
    load.assign(n, 0.0);
  }
  ~Workspace() {
    cholmod_free_dense(&solve_e, &common);
    cholmod_free_dense(&solve_y, &common);
    cholmod_free_dense(&displacement, &common);
    cholmod_finish(&common);
  }
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;
};

CholmodTrussSolver::CholmodTrussSolver(const Structure& structure, const Facility& facility)
    : struts_(structure.struts().begin(), structure.struts().end()),
      node_count_(static_cast<int>(structure.nodes().size())),
      dof_count_(3 * node_count_),
      strut_weight_(facility.strut_mass * facility.gravity),
      node_weight_(facility.node_mass * facility.gravity) {
  if (dof_count_ == 0) return;
  // The entries of the whole truss's matrix, as (row, column) DOF pairs: every node's own 3x3
  // block and each strut's coupling block.
  std::vector<std::array<int, 2>> entries;
  for (int node = 0; node < node_count_; ++node) {
    for (const auto& [r, s] : kUpperBlock) {
      entries.push_back({3 * node + r, 3 * node + s});
    }
  }
  for (const Strut& strut : struts_) {
    for (int r = 0; r < 3; ++r) {
      for (int s = 0; s < 3; ++s) {
        entries.push_back({3 * strut.a + r, 3 * strut.b + s});
      }
    }
  }

  // Order the DOFs once, with AMD and a postorder, and store the pattern in that order.
  dof_position_.resize(static_cast<std::size_t>(dof_count_));
  for (int dof = 0; dof < dof_count_; ++dof) {
    dof_position_[dof] = dof;
  }
  build_pattern(entries);
  {
    cholmod_common common;
    start_common(common, CHOLMOD_AMD);
    cholmod_sparse pattern =
        upper_triangle_view(static_cast<std::size_t>(dof_count_), row_indices_.size(),
                            column_starts_.data(), row_indices_.data(), nullptr);
    cholmod_factor* symbolic = cholmod_analyze(&pattern, &common);
    if (symbolic == nullptr) {
      cholmod_finish(&common);
      throw std::runtime_error("CHOLMOD could not order the truss stiffness pattern");
    }
    const auto* permutation = static_cast<const int*>(symbolic->Perm);
    dof_at_position_.assign(permutation, permutation + dof_count_);
    for (int k = 0; k < dof_count_; ++k) {
      dof_position_[permutation[k]] = k;
    }
    cholmod_free_factor(&symbolic, &common);
    cholmod_finish(&common);
  }
  build_pattern(entries);

  const auto entry = [&](int dof_row, int dof_column) {
    int row = dof_position_[dof_row];
    int column = dof_position_[dof_column];
    if (row > column) std::swap(row, column);  // the matrix is symmetric; the upper half is kept
    const auto begin = row_indices_.begin() + column_starts_[column];
    const auto end = row_indices_.begin() + column_starts_[column + 1];
    return static_cast<int>(std::lower_bound(begin, end, row) - row_indices_.begin());
  };
  node_block_entries_.resize(static_cast<std::size_t>(node_count_));
  for (int node = 0; node < node_count_; ++node) {
    for (std::size_t k = 0; k < kUpperBlock.size(); ++k) {
      node_block_entries_[node][k] =
          entry(3 * node + kUpperBlock[k][0], 3 * node + kUpperBlock[k][1]);
    }
  }
  for (const Strut& strut : struts_) {
    const auto pa = structure.position(strut.a);
    const auto pb = structure.position(strut.b);
    const std::array<double, 3> d = {pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]};
    const double length = std::hypot(d[0], d[1], d[2]);
    const double stiffness = facility.youngs_modulus * facility.strut_area / length;
    StrutEntries strut_entries{};
    for (std::size_t k = 0; k < kUpperBlock.size(); ++k) {
      const auto [r, s] = kUpperBlock[k];
      strut_entries.block_a[k] = entry(3 * strut.a + r, 3 * strut.a + s);
      strut_entries.block_b[k] = entry(3 * strut.b + r, 3 * strut.b + s);
      strut_entries.block_value[k] = stiffness * d[r] * d[s] / (length * length);
    }
    for (int r = 0; r < 3; ++r) {
      for (int s = 0; s < 3; ++s) {
        strut_entries.coupling[3 * r + s] = entry(3 * strut.a + r, 3 * strut.b + s);
        strut_entries.coupling_value[3 * r + s] = stiffness * d[r] * d[s] / (length * length);
      }
    }
    strut_entries_.push_back(strut_entries);
  }

  // One workspace now, so that the first call finds it ready.
  pool_.release(std::make_unique<Workspace>(*this));
}

void CholmodTrussSolver::build_pattern(const std::vector<std::array<int, 2>>& dof_entries) {
  std::vector<std::vector<int>> rows_of_column(static_cast<std::size_t>(dof_count_));
  for (const auto& [dof_row, dof_column] : dof_entries) {
    const int row = dof_position_[dof_row];
    const int column = dof_position_[dof_column];
    rows_of_column[std::max(row, column)].push_back(std::min(row, column));
  }
  column_starts_.assign(static_cast<std::size_t>(dof_count_) + 1, 0);
  row_indices_.clear();
  for (int column = 0; column < dof_count_; ++column) {
    auto& rows = rows_of_column[column];
    std::sort(rows.begin(), rows.end());
    rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
    column_starts_[column + 1] = column_starts_[column] + static_cast<int>(rows.size());
    row_indices_.insert(row_indices_.end(), rows.begin(), rows.end());
  }
}

CholmodTrussSolver::~CholmodTrussSolver() = default;

StabilityResult CholmodTrussSolver::solve(std::span<const StrutId> installed,
                                          std::span<const NodeId> fixed_nodes) const {
  if (installed.empty()) return {};
  return pool_.with([this] { return std::make_unique<Workspace>(*this); },
                    [&](Workspace& w) { return solve_in(w, installed, fixed_nodes); });
}

StabilityResult CholmodTrussSolver::solve_in(Workspace& w, std::span<const StrutId> installed,
                                             std::span<const NodeId> fixed_nodes) const {
  // Which nodes take part: touched by an installed strut, and of those, which are held.
  std::fill(w.node_state.begin(), w.node_state.end(), kUntouched);
  for (const StrutId id : installed) {
    if (id < 0 || static_cast<std::size_t>(id) >= struts_.size()) {
      throw std::out_of_range("stability: strut id " + std::to_string(id) +
                              " is not in the structure");
    }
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

  // The free DOFs, numbered in the order of the whole pattern: their matrix is a principal
  // submatrix of the whole one, already in (restricted) fill-reducing order.
  int size = 0;
  for (int position = 0; position < dof_count_; ++position) {
    const bool free = w.node_state[dof_at_position_[position] / 3] == kFree;
    w.local_of_position[position] = free ? size++ : -1;
  }
  StabilityResult result;
  result.free_dofs = size;
  if (size == 0) return result;
  // The entries the state needs: each free node's own block and the coupling block of each
  // installed strut between two free nodes. Leaving out the entries of struts not installed
  // (zeros) keeps the factor's fill to the state's own.
  constexpr int kWanted = -2;
  for (int node = 0; node < node_count_; ++node) {
    if (w.node_state[node] != kFree) continue;
    for (const int e : node_block_entries_[node]) {
      w.local_entry[e] = kWanted;
    }
  }
  for (const StrutId id : installed) {
    if (w.node_state[struts_[id].a] != kFree || w.node_state[struts_[id].b] != kFree) continue;
    for (const int e : strut_entries_[id].coupling) {
      w.local_entry[e] = kWanted;
    }
  }
  int nonzeros = 0;
  w.column_starts[0] = 0;
  for (int position = 0; position < dof_count_; ++position) {
    const int column = w.local_of_position[position];
    if (column < 0) continue;
    for (int e = column_starts_[position]; e < column_starts_[position + 1]; ++e) {
      if (w.local_entry[e] != kWanted) continue;
      w.rows[nonzeros] = w.local_of_position[row_indices_[e]];
      w.entry_of_local[nonzeros] = e;
      w.local_entry[e] = nonzeros++;
    }
    w.column_starts[column + 1] = nonzeros;
    w.diagonal_entry[column] = nonzeros - 1;  // rows are sorted and the diagonal is the last
  }

  // Stiffness of the installed struts between free nodes; self-weight on the free nodes.
  std::fill_n(w.values.begin(), nonzeros, 0.0);
  std::fill_n(w.load.begin(), size, 0.0);
  const auto local_dof = [&](int dof) { return w.local_of_position[dof_position_[dof]]; };
  for (int node = 0; node < node_count_; ++node) {
    if (w.node_state[node] == kFree) w.load[local_dof(3 * node + 2)] -= node_weight_;
  }
  for (const StrutId id : installed) {
    if (w.strut_seen[id]) continue;  // a strut listed twice is still one strut
    w.strut_seen[id] = 1;
    const Strut& strut = struts_[id];
    const StrutEntries& entries = strut_entries_[id];
    const bool a_free = w.node_state[strut.a] == kFree;
    const bool b_free = w.node_state[strut.b] == kFree;
    if (a_free) {
      for (std::size_t k = 0; k < 6; ++k) {
        w.values[w.local_entry[entries.block_a[k]]] += entries.block_value[k];
      }
      w.load[local_dof(3 * strut.a + 2)] -= 0.5 * strut_weight_;
    }
    if (b_free) {
      for (std::size_t k = 0; k < 6; ++k) {
        w.values[w.local_entry[entries.block_b[k]]] += entries.block_value[k];
      }
      w.load[local_dof(3 * strut.b + 2)] -= 0.5 * strut_weight_;
    }
    if (a_free && b_free) {
      for (std::size_t k = 0; k < 9; ++k) {
        w.values[w.local_entry[entries.coupling[k]]] -= entries.coupling_value[k];
      }
    }
  }
  for (const StrutId id : installed) {
    w.strut_seen[id] = 0;
  }
  for (int k = 0; k < nonzeros; ++k) {
    w.local_entry[w.entry_of_local[k]] = -1;
  }

  cholmod_sparse matrix =
      upper_triangle_view(static_cast<std::size_t>(size), static_cast<std::size_t>(nonzeros),
                          w.column_starts.data(), w.rows.data(), w.values.data());
  cholmod_factor* factor = cholmod_analyze(&matrix, &w.common);
  if (factor == nullptr) throw std::runtime_error("CHOLMOD could not analyse a truss state");
  cholmod_factorize(&matrix, factor, &w.common);

  // CHOLMOD's LDL' refuses only exactly zero pivots; rounding turns the zero pivot of a mechanism
  // into a tiny number of either sign, so each pivot is compared with its diagonal entry.
  bool singular = w.common.status != CHOLMOD_OK;
  const auto* factor_columns = static_cast<const int*>(factor->p);
  const auto* factor_values = static_cast<const double*>(factor->x);
  for (int j = 0; j < size && !singular; ++j) {
    const double pivot = factor_values[factor_columns[j]];
    singular = !(pivot > TrussSolver::kRelativePivotTolerance * w.values[w.diagonal_entry[j]]);
  }
  if (singular) {
    cholmod_free_factor(&factor, &w.common);
    result.mechanism = true;
    return result;
  }
  cholmod_dense load{};
  load.nrow = load.nzmax = load.d = static_cast<std::size_t>(size);
  load.ncol = 1;
  load.x = w.load.data();
  load.xtype = CHOLMOD_REAL;
  load.dtype = CHOLMOD_DOUBLE;
  cholmod_solve2(CHOLMOD_A, factor, &load, nullptr, &w.displacement, nullptr, &w.solve_y,
                 &w.solve_e, &w.common);
  cholmod_free_factor(&factor, &w.common);
  if (w.displacement == nullptr || w.common.status != CHOLMOD_OK) {
    throw std::runtime_error("CHOLMOD failed to solve the truss equilibrium");
  }

  const auto* u = static_cast<const double*>(w.displacement->x);
  double max_squared = 0.0;
  for (int node = 0; node < node_count_; ++node) {
    if (w.node_state[node] != kFree) continue;
    double squared = 0.0;
    for (int r = 0; r < 3; ++r) {
      const double component = u[local_dof(3 * node + r)];
      squared += component * component;
    }
    max_squared = std::max(max_squared, squared);
  }
  result.max_deflection = std::sqrt(max_squared);
  if (!std::isfinite(result.max_deflection)) {
    result.mechanism = true;
    result.max_deflection = 0.0;
  }
  return result;
}

}  // namespace trussplan::detail
