#include "truss_solver.hpp"

#include <cholmod.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <new>
#include <stdexcept>

namespace trussplan::detail {
namespace {

/// The (r, s), r <= s, entries of a symmetric 3x3 block in the order StrutEntries stores them.
constexpr std::array<std::array<int, 2>, 6> kUpperBlock = {
    {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}}};

enum NodeState : std::uint8_t { kUntouched = 0, kFree = 1, kFixed = 2 };

}  // namespace

/// Everything one call mutates. Built from the solver's pattern on first use in a thread that
/// finds the pool empty, then recycled.
struct TrussSolver::Workspace {
  cholmod_common common{};
  cholmod_sparse* matrix = nullptr;
  cholmod_factor* factor = nullptr;
  cholmod_dense* load = nullptr;
  cholmod_dense* displacement = nullptr;
  cholmod_dense* solve_y = nullptr;  // cholmod_solve2's reusable scratch
  cholmod_dense* solve_e = nullptr;
  std::vector<std::uint8_t> node_state;
  std::vector<std::uint8_t> strut_seen;

  explicit Workspace(const TrussSolver& solver) {
    cholmod_start(&common);
    common.print = 0;  // a mechanism is an expected outcome, not something to print
    common.error_handler = nullptr;
    // The matrices are small (3 DOF per node) and the factor is refactorised hundreds of
    // thousands of times: simplicial LDL' has the least overhead per call (supernodal was three
    // times slower on the 102-strut truss with the reference BLAS).
    common.supernodal = CHOLMOD_SIMPLICIAL;
    common.final_ll = false;
    // The solver's pattern is already in fill-reducing order (see the constructor).
    common.nmethods = 1;
    common.method[0].ordering = CHOLMOD_NATURAL;
    common.postorder = false;

    const auto n = static_cast<std::size_t>(solver.dof_count_);
    const std::size_t nnz = solver.row_indices_.size();
    matrix = cholmod_allocate_sparse(n, n, nnz, /*sorted=*/true, /*packed=*/true, /*stype=*/1,
                                     CHOLMOD_REAL, &common);
    load = cholmod_zeros(n, 1, CHOLMOD_REAL, &common);
    if (matrix == nullptr || load == nullptr) {
      destroy();
      throw std::bad_alloc();
    }
    std::copy(solver.column_starts_.begin(), solver.column_starts_.end(),
              static_cast<int*>(matrix->p));
    std::copy(solver.row_indices_.begin(), solver.row_indices_.end(), static_cast<int*>(matrix->i));
    std::fill_n(static_cast<double*>(matrix->x), nnz, 0.0);
    factor = cholmod_analyze(matrix, &common);
    if (factor == nullptr || factor->ordering != CHOLMOD_NATURAL) {
      destroy();
      throw std::runtime_error("CHOLMOD could not analyse the truss stiffness pattern");
    }
    node_state.assign(static_cast<std::size_t>(solver.node_count_), kUntouched);
    strut_seen.assign(solver.struts_.size(), 0);
  }
  ~Workspace() { destroy(); }
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;

  void destroy() {
    cholmod_free_dense(&solve_e, &common);
    cholmod_free_dense(&solve_y, &common);
    cholmod_free_dense(&displacement, &common);
    cholmod_free_dense(&load, &common);
    cholmod_free_factor(&factor, &common);
    cholmod_free_sparse(&matrix, &common);
    cholmod_finish(&common);
  }
};

TrussSolver::TrussSolver(const Structure& structure, const Facility& facility)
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

  // Order the DOFs once, with AMD and a postorder, then store the matrix already permuted and let
  // every workspace factorise it in natural order: CHOLMOD would otherwise build the permuted
  // copy A(p,p) (two transposes and their allocations) on every factorisation.
  dof_position_.resize(static_cast<std::size_t>(dof_count_));
  for (int dof = 0; dof < dof_count_; ++dof) {
    dof_position_[dof] = dof;
  }
  build_pattern(entries);
  {
    cholmod_common common;
    cholmod_start(&common);
    common.print = 0;
    common.supernodal = CHOLMOD_SIMPLICIAL;
    common.nmethods = 1;
    common.method[0].ordering = CHOLMOD_AMD;
    common.postorder = true;
    cholmod_sparse pattern = pattern_view(nullptr);
    cholmod_factor* symbolic = cholmod_analyze(&pattern, &common);
    if (symbolic == nullptr) {
      cholmod_finish(&common);
      throw std::runtime_error("CHOLMOD could not order the truss stiffness pattern");
    }
    const auto* permutation = static_cast<const int*>(symbolic->Perm);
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
  diagonal_entry_.resize(static_cast<std::size_t>(dof_count_));
  for (int dof = 0; dof < dof_count_; ++dof) {
    diagonal_entry_[dof] = entry(dof, dof);
  }
  diagonal_of_position_.resize(static_cast<std::size_t>(dof_count_));
  for (int dof = 0; dof < dof_count_; ++dof) {
    diagonal_of_position_[dof_position_[dof]] = diagonal_entry_[dof];
  }

  double stiffness_sum = 0.0;
  for (const Strut& strut : struts_) {
    const auto pa = structure.position(strut.a);
    const auto pb = structure.position(strut.b);
    const std::array<double, 3> d = {pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]};
    const double length = std::hypot(d[0], d[1], d[2]);
    const double stiffness = facility.youngs_modulus * facility.strut_area / length;
    stiffness_sum += stiffness;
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
  if (!struts_.empty()) decoupled_stiffness_ = stiffness_sum / static_cast<double>(struts_.size());

  // Build one workspace now: it checks that CHOLMOD accepts the pattern before any caller relies
  // on it, and the first call then finds it ready.
  release(std::make_unique<Workspace>(*this));
}

void TrussSolver::build_pattern(const std::vector<std::array<int, 2>>& dof_entries) {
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

cholmod_sparse TrussSolver::pattern_view(double* values) const {
  cholmod_sparse view{};
  view.nrow = view.ncol = static_cast<std::size_t>(dof_count_);
  view.nzmax = row_indices_.size();
  view.p = const_cast<int*>(column_starts_.data());
  view.i = const_cast<int*>(row_indices_.data());
  view.x = values;
  view.stype = 1;
  view.itype = CHOLMOD_INT;
  view.xtype = values == nullptr ? CHOLMOD_PATTERN : CHOLMOD_REAL;
  view.dtype = CHOLMOD_DOUBLE;
  view.sorted = true;
  view.packed = true;
  return view;
}

TrussSolver::~TrussSolver() = default;

std::unique_ptr<TrussSolver::Workspace> TrussSolver::acquire() const {
  {
    const std::lock_guard lock(pool_mutex_);
    if (!pool_.empty()) {
      std::unique_ptr<Workspace> workspace = std::move(pool_.back());
      pool_.pop_back();
      return workspace;
    }
  }
  return std::make_unique<Workspace>(*this);
}

void TrussSolver::release(std::unique_ptr<Workspace> workspace) const {
  const std::lock_guard lock(pool_mutex_);
  pool_.push_back(std::move(workspace));
}

StabilityResult TrussSolver::solve(std::span<const StrutId> installed,
                                   std::span<const NodeId> fixed_nodes) const {
  if (installed.empty()) return {};
  std::unique_ptr<Workspace> workspace = acquire();
  // When solve_in throws, the workspace may be half-updated: unique_ptr then destroys it rather
  // than handing it to the next caller.
  const StabilityResult result = solve_in(*workspace, installed, fixed_nodes);
  release(std::move(workspace));
  return result;
}

StabilityResult TrussSolver::solve_in(Workspace& w, std::span<const StrutId> installed,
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
  StabilityResult result;
  for (int node = 0; node < node_count_; ++node) {
    if (w.node_state[node] == kFree) result.free_dofs += 3;
  }
  if (result.free_dofs == 0) return result;

  auto* values = static_cast<double*>(w.matrix->x);
  auto* load = static_cast<double*>(w.load->x);
  std::fill_n(values, row_indices_.size(), 0.0);
  std::fill_n(load, dof_count_, 0.0);
  for (int node = 0; node < node_count_; ++node) {
    if (w.node_state[node] == kFree) {
      load[dof_position_[3 * node + 2]] -= node_weight_;
    } else {
      for (int r = 0; r < 3; ++r) {
        values[diagonal_entry_[3 * node + r]] = decoupled_stiffness_;
      }
    }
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
        values[entries.block_a[k]] += entries.block_value[k];
      }
      load[dof_position_[3 * strut.a + 2]] -= 0.5 * strut_weight_;
    }
    if (b_free) {
      for (std::size_t k = 0; k < 6; ++k) {
        values[entries.block_b[k]] += entries.block_value[k];
      }
      load[dof_position_[3 * strut.b + 2]] -= 0.5 * strut_weight_;
    }
    if (a_free && b_free) {
      for (std::size_t k = 0; k < 9; ++k) {
        values[entries.coupling[k]] -= entries.coupling_value[k];
      }
    }
  }
  for (const StrutId id : installed) {
    w.strut_seen[id] = 0;
  }

  cholmod_factorize(w.matrix, w.factor, &w.common);
  bool singular = w.common.status != CHOLMOD_OK;
  if (!singular) {
    // CHOLMOD's LDL' only refuses exactly zero pivots; rounding turns the zero pivot of a
    // mechanism into a tiny number of either sign, so compare each pivot with its diagonal.
    const auto* column_start = static_cast<const int*>(w.factor->p);
    const auto* factor_values = static_cast<const double*>(w.factor->x);
    for (int j = 0; j < dof_count_ && !singular; ++j) {
      const double pivot = factor_values[column_start[j]];
      const double diagonal = values[diagonal_of_position_[j]];
      singular = !(pivot > kRelativePivotTolerance * diagonal);
    }
  }
  if (singular) {
    result.mechanism = true;
    return result;
  }
  cholmod_solve2(CHOLMOD_A, w.factor, w.load, nullptr, &w.displacement, nullptr, &w.solve_y,
                 &w.solve_e, &w.common);
  if (w.displacement == nullptr || w.common.status != CHOLMOD_OK) {
    throw std::runtime_error("CHOLMOD failed to solve the truss equilibrium");
  }
  const auto* u = static_cast<const double*>(w.displacement->x);
  double max_squared = 0.0;
  for (int node = 0; node < node_count_; ++node) {
    if (w.node_state[node] != kFree) continue;
    double squared = 0.0;
    for (int r = 0; r < 3; ++r) {
      squared += u[dof_position_[3 * node + r]] * u[dof_position_[3 * node + r]];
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
