// The reference cost model of docs/model.md sections 6-7: where a task puts the robot axes (its
// lab pose) and what moving between two tasks costs in each of the five terms.
//
// A CostEvaluator is built once per (structure, facility) and precomputes everything that does not
// depend on the state: every strut's and node's contribution to the turntable inertia, and the
// fill-reducing node order of the whole truss for the stability solver. All methods are
// const and safe to call from many threads at once (the stability solver keeps a pool of
// workspaces, one per concurrent caller, reused across calls).
//
// Conventions: a Pose is the task's cell (for a pentahedron, the octahedron cell) and approach
// direction. Direction hour h has heading phi(h) = 30*h mod 360 degrees from +X toward +Y; the
// turntable turns the truss by theta = 90 - phi(d) so that the approach points along lab +y, and
// the cell's lab position is q = R(theta) (X_c - ox, Y_c - oy), (ox, oy) the turntable axis.
// The carriage moves along lab x, the base along lab y.
#pragma once

#include <compare>
#include <memory>
#include <span>

#include "trussplan/core/structure.hpp"
#include "trussplan/costs/cost_expression.hpp"
#include "trussplan/costs/cost_term.hpp"
#include "trussplan/costs/facility.hpp"
#include "trussplan/costs/stability.hpp"

namespace trussplan {

struct Pose {
  Cell cell;
  Hour direction;

  friend auto operator<=>(const Pose&, const Pose&) = default;
};

/// Where the three axes stand for a pose: the turntable angle in degrees, normalised to
/// (-180, 180], and the cell's lab position (x: carriage, y: base) in metres.
struct LabPose {
  double theta_degrees = 0.0;
  double x = 0.0;
  double y = 0.0;
};

/// One axis moving `distance` with a trapezoidal speed profile (a triangular one when the distance
/// is too short to reach top speed): its duration and the peak speed it reaches.
struct AxisMove {
  double time = 0.0;
  double peak_speed = 0.0;
};
/// d >= v^2/a: t = d/v + v/a at peak v; shorter: t = 2 sqrt(d/a) at peak sqrt(a d); d = 0: 0.
AxisMove trapezoidal_move(double distance, const AxisLimits& limits);
/// The energy of one linear axis moving `distance` metres: m v_peak^2 + friction * distance.
double axis_energy(double distance, const AxisLimits& axis);
/// The energy of the turntable turning `degrees`, carrying `structure_inertia` kg m^2 besides its
/// own: (m + I) omega_peak^2 + friction * angle, speed and angle in radians.
double turntable_energy(double degrees, const AxisLimits& turntable, double structure_inertia);

class MotionCosts;  // motion_costs.hpp

class CostEvaluator {
 public:
  /// Copies the structure and the facility; throws std::invalid_argument for a facility whose
  /// values cannot be used (non-positive speeds, accelerations, stiffness or area). Copies of an
  /// evaluator share its (immutable) precomputed data.
  CostEvaluator(const Structure& structure, Facility facility);

  const Facility& facility() const;
  const Structure& structure() const;

  LabPose lab_pose(Pose pose) const;
  /// Every step's motion terms between the structure's poses, filled lazily and shared by the
  /// evaluator's copies (motion_costs.hpp): what the engines read instead of tables of their own.
  const MotionCosts& motion_costs() const;

  /// Turntable travel in degrees. Without a travel limit (the reference): the shortest angular
  /// distance between the headings phi(d1) and phi(d2), 0..180. With a limit L the table cannot
  /// wrap through its stop at +-180 degrees: it turns |theta2 - theta1| between the normalised
  /// angles of lab_pose (up to 300), and a pose whose angle lies beyond +-L is unreachable, its
  /// rotation (and so its time and energy) +infinity. The cost stays a function of the two poses.
  double rotation(Pose from, Pose to) const;
  /// True unless a travel limit puts the pose's turntable angle out of reach.
  bool reachable(Pose pose) const;
  /// |dx| + |dy| of the two lab positions, metres.
  double translation(Pose from, Pose to) const;
  /// The axes move together: the longest of the three trapezoidal moves, seconds.
  double motion_time(Pose from, Pose to) const;
  /// install_time_per_strut * struts_added (a second half adds 4 struts, not 8).
  double install_time(int struts_added) const;
  /// Sum over the axes of m v_peak^2 (accelerating then braking, nothing recovered) plus
  /// friction * distance; the turntable's inertia is the table's plus `structure_inertia` and its
  /// speed and distance are taken in radians. Joules.
  double motion_energy(Pose from, Pose to, double structure_inertia) const;
  /// Moment of inertia about the turntable axis of the installed struts, kg m^2: each a thin
  /// uniform rod, m (|a|^2 + a.b + |b|^2) / 3 with a, b its endpoints' projected offsets from the
  /// axis, plus a node mass on every node those struts touch (each node once). Struts may repeat;
  /// an id outside the structure throws std::out_of_range.
  double structure_inertia(std::span<const StrutId> installed) const;
  /// One strut's own share of that (without its nodes), and one node's.
  double strut_inertia(StrutId id) const;
  double node_inertia(NodeId id) const;
  /// Self-weight analysis of the installed struts with the given nodes fixed (see stability.hpp).
  /// Struts may repeat; fixed nodes that no installed strut touches are ignored. No struts, or
  /// every touched node fixed: deflection 0. An id outside the structure throws
  /// std::out_of_range. Solved by a sparse LDL' of 3x3 node blocks in an order fixed per
  /// structure; costs grow with the free nodes: about 3.3 us a state on the 102-strut truss's
  /// plan states, 51 free DOFs on average (docs/performance.md, Stability plans).
  StabilityResult stability(std::span<const StrutId> installed,
                            std::span<const NodeId> fixed_nodes) const;
  /// The same analysis by CHOLMOD's sparse LDL' (the solver before issue 15): the independent
  /// reference tests and benchmarks hold stability() to. Same model, same arguments, same
  /// mechanism rule, the deflection equal up to rounding; several times slower.
  StabilityResult stability_reference(std::span<const StrutId> installed,
                                      std::span<const NodeId> fixed_nodes) const;

  /// All five terms of one task moving from pose `from` to `to`, in CostTerm order: rotation,
  /// translation, time (motion plus install), energy (turning the structure as it stood before
  /// the task, `inertia_before`), stability (`deflection_after`, the state after the task; pass
  /// StabilityResult::cost(), +infinity for a mechanism). The first task of a sequence pays none:
  /// callers do not call this for it.
  CostVector task_costs(Pose from, Pose to, int struts_added, double inertia_before,
                        double deflection_after) const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace trussplan
