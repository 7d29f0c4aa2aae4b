// The weighted cost of a task as the engines see it, with what depends on a state memoised; and
// the small helpers every engine over (state, pose) shares (planner.cpp, repair.cpp, ...).
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <unordered_map>
#include <vector>

#include "trussplan/core/symmetry.hpp"
#include "trussplan/costs/cost_model.hpp"
#include "trussplan/costs/motion_costs.hpp"
#include "trussplan/search/enumerate.hpp"
#include "trussplan/search/planner.hpp"
#include "trussplan/search/rules.hpp"
#include "trussplan/search/state_set.hpp"

namespace trussplan::detail {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// What the engines charge for a task that leaves a mechanism (stability +infinity): a plan
/// through a mechanism is feasible but unstable, so it must stay a plan, and +infinity already
/// means "no plan" to every engine (an unreached value, no incumbent, a pruned node). A finite
/// charge above any finite plan's cost keeps both meanings apart: the engines prefer every finite
/// plan, and where none exists they still find a plan, with the fewest mechanism steps (a sum of
/// k charges grows with k; finite costs are lost in it). reported_cost() turns it back into
/// +infinity before anything leaves an engine.
inline constexpr double kMechanismCharge = 1e100;

/// An engine's cost as the plan reports it: +infinity when it includes a mechanism's charge.
inline double reported_cost(double engine_cost) {
  return engine_cost >= kMechanismCharge ? kInfinity : engine_cost;
}

template <int W>
struct StateHash {
  std::size_t operator()(const Bits<W>& s) const { return static_cast<std::size_t>(s.hash()); }
};

/// The weighted cost of tasks, with what depends on a state memoised per state. A pose is
/// unit * 6 + direction index (a pentahedron's pose is its octahedron's cell).
template <int W>
class TaskCostModel {
 public:
  using State = Bits<W>;

  TaskCostModel(const RuleTables<W>& rules, const CostEvaluator& costs, const CostWeights& weights)
      : rules_(rules),
        costs_(costs),
        motion_(costs.motion_costs()),
        weights_(weights),
        structure_(rules.structure()) {
    poses_ = structure_.units().size() * 6;
    uses_energy_ = weights_.uses(CostTerm::Energy);
    rotation_only_ = !reads_step_rows(weights_);
    for (int rule = 0; rule < static_cast<int>(rules_.rules().size()); ++rule) {
      for (int slot = 0; slot < rules_.rule(rule).direction_count; ++slot)
        task_poses_.push_back(static_cast<std::size_t>(pose_of(rule, slot)));
    }
    std::sort(task_poses_.begin(), task_poses_.end());
    task_poses_.erase(std::unique(task_poses_.begin(), task_poses_.end()), task_poses_.end());
    strut_words_ = (structure_.struts().size() + 63) / 64;
    piece_struts_.assign(structure_.pieces().size() * strut_words_, 0);
    for (std::size_t k = 0; k < structure_.pieces().size(); ++k) {
      for (StrutId id : structure_.pieces()[k].struts) {
        piece_struts_[k * strut_words_ + static_cast<std::size_t>(id) / 64] |= std::uint64_t{1}
                                                                               << (id % 64);
      }
    }
    install_weight_ = weights_.weights[index_of(CostTerm::Time)] * costs_.install_time(1);
    fill_unit_struts();
  }

  const CostWeights& weights() const { return weights_; }
  std::size_t pose_count() const { return poses_; }
  Pose pose(int index) const {
    const Unit& u = structure_.unit(static_cast<UnitId>(index / 6));
    return {u.cell, Hour::from_index(index % 6)};
  }
  int pose_of(int rule, int direction_slot) const {
    const TaskRule<W>& r = rules_.rule(rule);
    return static_cast<int>(r.unit) * 6 +
           r.directions[static_cast<std::size_t>(direction_slot)].index();
  }
  bool reachable(int pose) const { return motion_.reachable(static_cast<std::size_t>(pose)); }
  /// The weighted motions from one pose, for a loop over the next poses: the shared row is
  /// looked up once (its pointer is an acquiring load, which a loop would otherwise repeat).
  class MotionsFrom {
   public:
    /// Weighted motion to pose `next` with the given structure turning on the table:
    /// CostWeights::combine's sum, term by term in its order.
    double to(int next, double inertia) const {
      const auto q = static_cast<std::size_t>(next);
      const double rotation = model_.weighted_rotation(from_, q);
      if (model_.rotation_only_) return rotation;
      const MotionStep step = row_[q];
      const double at_rest = model_.motion_at_rest(rotation, step);
      return model_.uses_energy_ ? at_rest + inertia * model_.per_inertia(step) : at_rest;
    }

   private:
    friend class TaskCostModel;
    // Rotation alone reads no row: it asks for none, so none is filled.
    MotionsFrom(const TaskCostModel& model, std::size_t from)
        : model_(model),
          from_(from),
          row_(model.rotation_only_ ? model.motion_.unfilled(from) : model.motion_.from(from)) {}
    const TaskCostModel& model_;
    std::size_t from_;
    MotionCosts::Row row_;
  };
  MotionsFrom motions_from(int pose) const { return {*this, static_cast<std::size_t>(pose)}; }
  /// Weighted motion from one pose to the next with the given structure turning on the table.
  double motion(int from, int to, double inertia) const {
    return motions_from(from).to(to, inertia);
  }
  /// Whether `g` keeps every weighted motion term and the poses the facility reaches: the cost
  /// between the images of any two task poses is the cost between them (to rounding). Energy
  /// also needs the turntable axis kept, about which the installed truss's inertia is taken. The
  /// install and stability terms need nothing: a symmetry keeps every strut and the vertical.
  ///
  /// A step's costs are closed forms of its turn, which its two directions give, and of the lab
  /// distances along x and along y between its two lab points (motion_costs.hpp). So `g` keeps
  /// every step between task poses when it keeps every turn between their directions (where a
  /// weighted term reads turns) and moves all their lab points by one map that keeps those
  /// distances: a shift, with a mirror in either axis or both (a reflection of the grid mirrors
  /// the lab x). That check is linear in the task poses; comparing every pair of steps took
  /// 2.6 s of a 10-ring plan, and filled every task pose's row.
  bool keeps_motion(const Symmetry& g) const {
    if (weights_.uses(CostTerm::Energy) && !g.fixes_turntable_axis) return false;
    std::vector<std::size_t> image(task_poses_.size());
    unsigned directions = 0;
    for (std::size_t k = 0; k < task_poses_.size(); ++k) {
      const std::size_t p = task_poses_[k];
      image[k] = static_cast<std::size_t>(pose_image(g, static_cast<int>(p)));
      if (motion_.reachable(p) != motion_.reachable(image[k])) return false;
      directions |= 1u << (p % 6);
    }
    const bool reads_turns = weights_.uses(CostTerm::Rotation) || weights_.uses(CostTerm::Time) ||
                             weights_.uses(CostTerm::Energy);
    for (unsigned a = directions; reads_turns && a != 0; a &= a - 1) {
      const auto from = static_cast<std::size_t>(std::countr_zero(a));
      const auto from_image =
          static_cast<std::size_t>(g.image(Hour::from_index(static_cast<int>(from))).index());
      for (unsigned b = directions; b != 0; b &= b - 1) {
        const auto to = static_cast<std::size_t>(std::countr_zero(b));
        const auto to_image =
            static_cast<std::size_t>(g.image(Hour::from_index(static_cast<int>(to))).index());
        // Turn angles are whole degrees, or +infinity beyond a travel limit: exact.
        if (motion_.rotation(from, to) != motion_.rotation(from_image, to_image)) return false;
      }
    }
    if (rotation_only_ || task_poses_.empty()) return true;
    // Rounding is relative to the lab's extent: two poses at one lab point are 0 apart in one
    // frame and 1e-16 in another (the 3-ring's rotations).
    const LabPose& origin = motion_.lab_pose(task_poses_.front());
    const LabPose& origin_image = motion_.lab_pose(image.front());
    double extent = 0.0;
    for (const std::size_t p : task_poses_) {
      const LabPose& at = motion_.lab_pose(p);
      extent = std::max({extent, std::abs(at.x - origin.x), std::abs(at.y - origin.y)});
    }
    const double tolerance = 1e-9 * (extent + 1.0);
    for (const double x_sign : {1.0, -1.0}) {
      for (const double y_sign : {1.0, -1.0}) {
        bool kept = true;
        for (std::size_t k = 0; kept && k < task_poses_.size(); ++k) {
          const LabPose& at = motion_.lab_pose(task_poses_[k]);
          const LabPose& at_image = motion_.lab_pose(image[k]);
          kept =
              std::abs((at_image.x - origin_image.x) - x_sign * (at.x - origin.x)) <= tolerance &&
              std::abs((at_image.y - origin_image.y) - y_sign * (at.y - origin.y)) <= tolerance;
        }
        if (kept) return true;
      }
    }
    return false;
  }
  /// The pose of the image task: the image unit, from the image direction.
  static int pose_image(const Symmetry& g, int pose) {
    return g.unit_image[static_cast<std::size_t>(pose / 6)] * 6 +
           g.image(Hour::from_index(pose % 6)).index();
  }
  /// True when no weighted term depends on the robot's pose (stability alone): then the cost to
  /// go of a state is the same whichever task led into it.
  bool pose_free() const {
    for (const CostTerm t :
         {CostTerm::Rotation, CostTerm::Translation, CostTerm::Time, CostTerm::Energy}) {
      if (weights_.uses(t)) return false;
    }
    return true;
  }

  /// Struts installed in `s`, as a bit set over strut ids: each unit's struts for the value its
  /// bits hold, from a table (the engines ask this of every state and edge).
  std::vector<std::uint64_t> present(const State& s) const {
    std::vector<std::uint64_t> bits(strut_words_, 0);
    for (std::size_t u = 0; u < structure_.units().size(); ++u) {
      const int offset = rules_.layout().offset(static_cast<UnitId>(u));
      const unsigned code = octahedral_[u] ? s.field6(offset) : (s.test(offset) ? 1u : 0u);
      if (code == 0) continue;
      const std::uint64_t* struts = &unit_struts_[(unit_entry_[u] + code) * strut_words_];
      for (std::size_t w = 0; w < strut_words_; ++w)
        bits[w] |= struts[w];
    }
    return bits;
  }
  static std::vector<StrutId> ids_of(const std::vector<std::uint64_t>& bits) {
    std::vector<StrutId> ids;
    for (std::size_t w = 0; w < bits.size(); ++w) {
      for (std::uint64_t b = bits[w]; b != 0; b &= b - 1) {
        ids.push_back(static_cast<StrutId>(w * 64 + static_cast<std::size_t>(std::countr_zero(b))));
      }
    }
    return ids;
  }

  /// Struts of `rule`'s piece not in `present`, and struts still missing after it.
  int struts_added(const std::vector<std::uint64_t>& present, int rule) const {
    const std::size_t piece = static_cast<std::size_t>(rules_.rule(rule).piece);
    int added = 0;
    for (std::size_t w = 0; w < strut_words_; ++w) {
      added += std::popcount(piece_struts_[piece * strut_words_ + w] & ~present[w]);
    }
    return added;
  }
  int missing_after(const std::vector<std::uint64_t>& present, int rule) const {
    const std::size_t piece = static_cast<std::size_t>(rules_.rule(rule).piece);
    int have = 0;
    for (std::size_t w = 0; w < strut_words_; ++w) {
      have += std::popcount(piece_struts_[piece * strut_words_ + w] | present[w]);
    }
    return static_cast<int>(structure_.struts().size()) - have;
  }
  /// w_time * install time of `added` struts.
  double install(int added) const { return install_weight_ * added; }

  /// The truss's inertia about the turntable axis in `s`, not memoised: for a pass that asks it
  /// once per state (a memo would only add a hash lookup and its memory).
  double inertia_unmemoised(const State& s) const {
    return weights_.uses(CostTerm::Energy) ? costs_.structure_inertia(ids_of(present(s))) : 0.0;
  }
  double inertia(const State& s) {
    if (!weights_.uses(CostTerm::Energy)) return 0.0;
    if (const double* known = inertia_.find(s)) return *known;
    const double value = costs_.structure_inertia(ids_of(present(s)));
    inertia_.insert(s, value);
    return value;
  }

  /// w_stability * deflection of `s` with the nodes of `first` fixed; kMechanismCharge when `s`
  /// is a mechanism.
  double stability(const State& s, PieceId first) {
    if (!weights_.uses(CostTerm::Stability)) return 0.0;
    auto& memo = stability_[first];
    if (const double* known = memo.find(s)) return *known;
    ++analyses_;
    const double value = stability_unmemoised(s, first);
    memo.insert(s, value);
    return value;
  }
  /// The same, not memoised and safe to call from several threads at once; the caller counts
  /// the analyses (count_analyses).
  double stability_unmemoised(const State& s, PieceId first) const {
    return weighted_stability(deflection(s, first));
  }
  /// The deflection of `s` with `first`'s nodes fixed, +infinity for a mechanism (thread-safe).
  double deflection(const State& s, PieceId first) const {
    return costs_.stability(ids_of(present(s)), structure_.piece(first).nodes).cost();
  }
  /// What the engines charge for a deflection: the weighted value, kMechanismCharge for +inf.
  double weighted_stability(double deflection) const {
    return std::isinf(deflection) ? kMechanismCharge
                                  : weights_.weights[index_of(CostTerm::Stability)] * deflection;
  }
  void count_analyses(std::uint64_t n) { analyses_ += n; }
  std::uint64_t analyses() const { return analyses_; }
  /// Drops the memoised deflections with `first` fixed (a caller done with that fixture).
  void forget_stability(PieceId first) { stability_.erase(first); }
  /// The memos and the shared motion rows filled so far (engines that share them count them
  /// each: a bound on what they hold).
  std::size_t memo_bytes() const {
    std::size_t bytes = inertia_.memory_bytes() + motion_.memory_bytes();
    for (const auto& [first, memo] : stability_)
      bytes += memo.memory_bytes();
    return bytes;
  }

  /// The piece that made `unit`'s current state (an octahedron's full state: its 12 half).
  PieceId installed_piece(const State& s, UnitId unit) const {
    const Unit& u = structure_.unit(unit);
    const int offset = rules_.layout().offset(unit);
    if (u.kind != UnitKind::Octahedron)
      return s.test(offset) ? structure_.piece_of(unit, u.apex) : kNone;
    const unsigned code = s.field6(offset);
    if (code == 0) return kNone;
    if (code == 63u) return structure_.piece_of(unit, Hour::from_index(0));
    return structure_.piece_of(unit, Hour::from_index(kApexSlotOfHalfCode[code]));
  }

 private:
  /// The weighted motion of a step with no structure on the turntable, from its weighted
  /// rotation and its row entry.
  double motion_at_rest(double weighted_rotation, const MotionStep& step) const {
    return weighted_motion_at_rest(weights_.weights, weighted_rotation, step);
  }
  /// combine's first term: 0 + w * rotation, or 0 when rotation is not weighted.
  double weighted_rotation(std::size_t p, std::size_t q) const {
    const double w = weights_.weights[index_of(CostTerm::Rotation)];
    return w != 0.0 ? 0.0 + w * motion_.rotation(p, q) : 0.0;
  }
  /// The weighted energy a step adds per kg m^2 of structure inertia turning.
  double per_inertia(const MotionStep& step) const {
    return weights_.weights[index_of(CostTerm::Energy)] * step.energy_per_inertia;
  }

  const RuleTables<W>& rules_;
  const CostEvaluator& costs_;
  const MotionCosts& motion_;            // the evaluator's, shared by every engine
  std::vector<std::size_t> task_poses_;  // every pose some task is done from, ascending
  // A copy: engines are handed temporaries (a term's weights made for one search), and a
  // reference outlived one in a test.
  const CostWeights weights_;
  const Structure& structure_;
  std::size_t poses_ = 0;
  bool rotation_only_ = false;  // no weighted term needs a step's row
  bool uses_energy_ = false;
  /// For each unit and each value of its state bits (an octahedron's six, others' one), the
  /// struts that value installs; unit_entry_[u] is the unit's first entry.
  void fill_unit_struts() {
    const std::size_t units = structure_.units().size();
    octahedral_.assign(units, 0);
    unit_entry_.assign(units, 0);
    std::size_t entries = 0;
    for (std::size_t u = 0; u < units; ++u) {
      octahedral_[u] = structure_.units()[u].kind == UnitKind::Octahedron ? 1 : 0;
      unit_entry_[u] = entries;
      entries += octahedral_[u] ? 64 : 2;
    }
    unit_struts_.assign(entries * strut_words_, 0);
    const auto add = [&](std::size_t entry, const std::vector<StrutId>& struts) {
      for (StrutId id : struts) {
        unit_struts_[entry * strut_words_ + static_cast<std::size_t>(id) / 64] |= std::uint64_t{1}
                                                                                  << (id % 64);
      }
    };
    for (std::size_t u = 0; u < units; ++u) {
      for_each_unit_value(structure_, static_cast<UnitId>(u),
                          [&](unsigned value, const std::vector<StrutId>& struts) {
                            add(unit_entry_[u] + value, struts);
                          });
    }
  }

  std::size_t strut_words_ = 0;
  std::vector<std::uint64_t> piece_struts_;
  std::vector<char> octahedral_;         // by unit
  std::vector<std::size_t> unit_entry_;  // by unit
  std::vector<std::uint64_t> unit_struts_;
  double install_weight_ = 0.0;
  FlatStateMemo<W, double> inertia_;
  std::unordered_map<PieceId, FlatStateMemo<W, double>> stability_;
  std::uint64_t analyses_ = 0;
};

/// The first pieces a plan may start with.
template <int W>
std::vector<PieceId> first_pieces(const RuleTables<W>& rules, const PlanOptions& options) {
  if (options.first_piece) return {*options.first_piece};
  std::vector<PieceId> out;
  for (const TaskRule<W>& r : rules.rules()) {
    if (r.role != TaskRole::SecondHalf) out.push_back(r.piece);
  }
  return out;
}

template <int W>
PlannedTask planned_task(const TaskRule<W>& r, int slot) {
  return {r.piece, r.role, r.directions[static_cast<std::size_t>(slot)]};
}

}  // namespace trussplan::detail
