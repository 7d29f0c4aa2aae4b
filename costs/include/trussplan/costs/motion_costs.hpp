// The motion terms of a step between any two poses of a structure, filled lazily and shared by
// every engine: each CostEvaluator holds one (its copies share it), so an engine handed the
// evaluator reads the same rows rather than building tables over every pair of poses of its own
// (on the 6-ring's 1,842 poses such tables took 163 MB per engine; docs/performance.md).
//
// Poses are numbered unit * 6 + direction index, as the engines number them. A row (every step
// from one pose) is computed the first time a step from that pose is asked for, from the poses'
// lab positions; a pose no step starts from costs no row. Safe to use from many threads at once:
// a row is published with an atomic pointer, and two threads that fill one keep the first.
//
// Rows are kept only where all of them would fit in kRowCacheBytes (the 10-ring's 5,226 poses:
// 874 MB). On a larger truss a dive visits thousands of poses once each and reads a few dozen
// steps from each: filling their rows (550 KB each on the 18-ring) was most of its first plan's
// time and 2.8 GB. There each step is computed when read.
//
// Each value comes from the closed forms the evaluator's own functions use, so an engine's
// costs equal the evaluator's bit for bit. Steps are symmetric: the step from p to q costs what the
// step from q to p does.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <memory>
#include <vector>

#include "trussplan/costs/cost_model.hpp"

namespace trussplan {

/// One step's motion terms. Rotation depends on the two directions alone (MotionCosts::rotation).
struct MotionStep {
  double translation = 0.0;         // metres, |dx| + |dy|
  double time = 0.0;                // seconds, the motion alone (no installation)
  double energy_at_rest = 0.0;      // joules with no structure on the turntable
  double energy_per_inertia = 0.0;  // E(1) - E(0): the energy at inertia I is E(0) + I * this
};

/// A step's weighted motion with no structure on the turntable: its weighted rotation (0 when
/// rotation is not weighted), then translation, motion time and energy at rest, added in
/// CostWeights::combine's order so that the sum has the bits a plan's cost adds up to.
inline double weighted_motion_at_rest(const CostVector& w, double weighted_rotation,
                                      const MotionStep& step) {
  constexpr std::size_t kTranslation = index_of(CostTerm::Translation);
  constexpr std::size_t kTime = index_of(CostTerm::Time);
  constexpr std::size_t kEnergy = index_of(CostTerm::Energy);
  double cost = weighted_rotation;
  if (w[kTranslation] != 0.0) cost += w[kTranslation] * step.translation;
  if (w[kTime] != 0.0) cost += w[kTime] * step.time;
  if (w[kEnergy] != 0.0) cost += w[kEnergy] * step.energy_at_rest;
  return cost;
}

/// Whether a weighted sum reads the rows: it weighs translation, time or energy. Rotation alone
/// (or with stability) needs only MotionCosts::rotation.
inline bool reads_step_rows(const CostWeights& weights) {
  return weights.uses(CostTerm::Translation) || weights.uses(CostTerm::Time) ||
         weights.uses(CostTerm::Energy);
}

class MotionCosts {
 public:
  static constexpr std::size_t kRowCacheBytes = std::size_t{1} << 30;

  /// Numbers the poses of `structure` and finds their lab positions; fills no row yet. Rows are
  /// kept where all of them fit in `row_cache_bytes`. The structure must outlive it
  /// (CostEvaluator holds both).
  MotionCosts(const Structure& structure, Facility facility,
              std::size_t row_cache_bytes = kRowCacheBytes);
  ~MotionCosts();
  MotionCosts(const MotionCosts&) = delete;
  MotionCosts& operator=(const MotionCosts&) = delete;

  std::size_t pose_count() const { return poses_; }
  bool keeps_rows() const { return rows_ != nullptr; }

  /// The steps from one pose, by target pose: read from its row where rows are kept (the row is
  /// filled on first use), otherwise computed.
  class Row {
   public:
    MotionStep operator[](std::size_t to) const {
      return row_ != nullptr ? row_[to] : costs_->compute(from_, to);
    }
    double translation(std::size_t to) const {
      return row_ != nullptr ? row_[to].translation : costs_->translation(from_, to);
    }
    /// The filled row (nullptr where rows are not kept).
    const MotionStep* filled() const { return row_; }

   private:
    friend class MotionCosts;
    Row(const MotionCosts& costs, std::size_t from, const MotionStep* row)
        : costs_(&costs), from_(from), row_(row) {}
    const MotionCosts* costs_;
    std::size_t from_;
    const MotionStep* row_;
  };
  Row from(std::size_t pose) const {
    if (!keeps_rows()) return unfilled(pose);
    const MotionStep* row = rows_[pose].load(std::memory_order_acquire);
    return {*this, pose, row != nullptr ? row : fill(pose)};
  }
  /// The steps from `pose`, each computed when read, whether or not rows are kept.
  Row unfilled(std::size_t pose) const { return {*this, pose, nullptr}; }
  MotionStep step(std::size_t from_pose, std::size_t to_pose) const {
    return from(from_pose)[to_pose];
  }
  /// The step computed afresh and kept nowhere, for a table that reads each of many pairs once
  /// (the rows of all of them would hold 32 bytes a pair: 870 MB on the 10-ring).
  MotionStep compute(std::size_t from_pose, std::size_t to_pose) const;
  /// Its translation alone, the cheapest of its terms.
  double translation(std::size_t from_pose, std::size_t to_pose) const;
  /// Its motion time alone.
  double time(std::size_t from_pose, std::size_t to_pose) const;
  /// Turntable travel in degrees (CostEvaluator::rotation): +infinity to or from a pose beyond a
  /// travel limit.
  double rotation(std::size_t from_pose, std::size_t to_pose) const {
    return rotation_[from_pose % 6][to_pose % 6];
  }
  /// Whether a travel limit leaves the pose's turntable angle in reach (CostEvaluator::reachable).
  bool reachable(std::size_t pose) const { return reachable_[pose % 6]; }
  /// Where the axes stand for the pose (CostEvaluator::lab_pose).
  const LabPose& lab_pose(std::size_t pose) const { return lab_[pose]; }
  /// The rows filled so far.
  std::size_t memory_bytes() const { return filled_.load(std::memory_order_relaxed); }

 private:
  const MotionStep* fill(std::size_t pose) const;

  Facility facility_;
  std::size_t poses_ = 0;
  std::vector<LabPose> lab_;  // by pose
  std::array<std::array<double, 6>, 6> rotation_{};
  std::array<bool, 6> reachable_{};
  std::unique_ptr<std::atomic<MotionStep*>[]> rows_;
  mutable std::atomic<std::size_t> filled_{0};
};

}  // namespace trussplan
