#include "trussplan/costs/cost_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "cholmod_truss_solver.hpp"
#include "truss_solver.hpp"
#include "trussplan/costs/motion_costs.hpp"

namespace trussplan {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;

/// An angle in degrees normalised to (-180, 180].
int normalised_degrees(int degrees) {
  const int r = floor_mod(degrees, 360);
  return r > 180 ? r - 360 : r;
}

/// Exact cosine and sine of a multiple of 30 degrees (turntable angles always are): the lab
/// positions of the lattice then carry no rounding from std::cos, and a zero stays a zero.
std::array<double, 2> cos_sin_of_multiple_of_30(int degrees) {
  constexpr double kHalfRoot3 = 0.86602540378443864676;  // sqrt(3)/2
  static constexpr std::array<std::array<double, 2>, 12> kTable = {{{1.0, 0.0},
                                                                    {kHalfRoot3, 0.5},
                                                                    {0.5, kHalfRoot3},
                                                                    {0.0, 1.0},
                                                                    {-0.5, kHalfRoot3},
                                                                    {-kHalfRoot3, 0.5},
                                                                    {-1.0, 0.0},
                                                                    {-kHalfRoot3, -0.5},
                                                                    {-0.5, -kHalfRoot3},
                                                                    {0.0, -1.0},
                                                                    {0.5, -kHalfRoot3},
                                                                    {kHalfRoot3, -0.5}}};
  return kTable[static_cast<std::size_t>(floor_mod(degrees, 360) / 30)];
}

/// The turntable angle of a direction: theta = 90 - phi(d), normalised.
int turntable_degrees(Hour direction) {
  return normalised_degrees(90 - direction.heading_degrees());
}

// The closed forms of the motion terms, shared by CostEvaluator and MotionCosts so that the
// engines' rows equal the evaluator's values bit for bit.

LabPose lab_pose_in(const Structure& structure, Pose pose) {
  const int theta = turntable_degrees(pose.direction);
  const auto [c, s] = cos_sin_of_multiple_of_30(theta);
  const LatticeGeometry& geometry = structure.geometry();
  const auto [ox, oy] = structure.turntable_origin();
  const double x = geometry.x_of(pose.cell) - ox;
  const double y = geometry.y_of(pose.cell) - oy;
  return {static_cast<double>(theta), c * x - s * y, s * x + c * y};
}

bool reachable_in(const Facility& facility, Hour direction) {
  const auto& limit = facility.turntable_travel_limit_degrees;
  return !limit || std::abs(turntable_degrees(direction)) <= *limit;
}

double rotation_in(const Facility& facility, Hour from, Hour to) {
  if (!facility.turntable_travel_limit_degrees) {
    const int difference = floor_mod(from.heading_degrees() - to.heading_degrees(), 360);
    return static_cast<double>(std::min(difference, 360 - difference));
  }
  if (!reachable_in(facility, from) || !reachable_in(facility, to)) return kInfinity;
  return static_cast<double>(std::abs(turntable_degrees(to) - turntable_degrees(from)));
}

double translation_in(const LabPose& a, const LabPose& b) {
  return std::abs(b.x - a.x) + std::abs(b.y - a.y);
}

/// A step's three axis moves: the turn of `angle` degrees, and the carriage's and the base's
/// between lab positions a and b. Every motion term of the step is a closed form of these.
struct StepMoves {
  double angle, dx, dy;
  AxisMove turn, carriage, base;

  StepMoves(const Facility& f, double turn_degrees, const LabPose& a, const LabPose& b)
      : angle(turn_degrees),
        dx(std::abs(b.x - a.x)),
        dy(std::abs(b.y - a.y)),
        turn(trapezoidal_move(angle, f.turntable)),
        carriage(trapezoidal_move(dx, f.carriage)),
        base(trapezoidal_move(dy, f.base)) {}

  /// The linear axes' energies (carriage, base), which no inertia changes.
  struct Linear {
    double carriage, base;
  };

  double time() const { return std::max({turn.time, carriage.time, base.time}); }
  Linear linear_energy(const Facility& f) const {
    return {axis_energy_of(carriage, dx, f.carriage), axis_energy_of(base, dy, f.base)};
  }
  /// The energy with the structure's `inertia` on the turntable, summed turntable, carriage,
  /// base in that order (so that every caller's sum has the same bits).
  double energy(const Facility& f, double inertia, const Linear& linear) const {
    if (!std::isfinite(angle)) return kInfinity;
    return turntable_energy_of(turn, angle, f.turntable, inertia) + linear.carriage + linear.base;
  }

  static double axis_energy_of(const AxisMove& move, double distance, const AxisLimits& axis) {
    return axis.moving_mass * move.peak_speed * move.peak_speed + axis.friction * distance;
  }
  static double turntable_energy_of(const AxisMove& move, double degrees,
                                    const AxisLimits& turntable, double structure_inertia) {
    const double omega = move.peak_speed * kRadiansPerDegree;
    return (turntable.moving_mass + structure_inertia) * omega * omega +
           turntable.friction * degrees * kRadiansPerDegree;
  }
};

/// The motion time of a step turning `angle` degrees between lab positions a and b.
double motion_time_in(const Facility& f, double angle, const LabPose& a, const LabPose& b) {
  return StepMoves(f, angle, a, b).time();
}

double motion_energy_in(const Facility& f, double angle, const LabPose& a, const LabPose& b,
                        double structure_inertia) {
  const StepMoves moves(f, angle, a, b);
  return moves.energy(f, structure_inertia, moves.linear_energy(f));
}

}  // namespace

double StabilityResult::cost() const {
  return mechanism ? kInfinity : max_deflection;
}

AxisMove trapezoidal_move(double distance, const AxisLimits& limits) {
  if (!(distance > 0.0)) return {};
  const double v = limits.max_speed;
  const double a = limits.max_acceleration;
  if (distance >= v * v / a) return {distance / v + v / a, v};
  return {2.0 * std::sqrt(distance / a), std::sqrt(a * distance)};
}

double axis_energy(double distance, const AxisLimits& axis) {
  return StepMoves::axis_energy_of(trapezoidal_move(distance, axis), distance, axis);
}

double turntable_energy(double degrees, const AxisLimits& turntable, double structure_inertia) {
  return StepMoves::turntable_energy_of(trapezoidal_move(degrees, turntable), degrees, turntable,
                                        structure_inertia);
}

struct CostEvaluator::Impl {
  Structure structure;
  Facility facility;
  std::vector<double> strut_inertia;  // kg m^2, per strut, about the turntable axis
  std::vector<double> node_inertia;   // kg m^2, per node
  detail::TrussSolver solver;
  detail::CholmodTrussSolver reference_solver;
  MotionCosts motion;

  Impl(const Structure& s, Facility f)
      : structure(s),
        facility(std::move(f)),
        solver(structure, facility),
        reference_solver(structure, facility),
        motion(structure, facility) {
    // Not a structured binding: clang 14 cannot capture one in a lambda.
    const auto origin = structure.turntable_origin();
    const double ox = std::get<0>(origin);
    const double oy = std::get<1>(origin);
    const auto offset = [&](NodeId id) {
      const auto p = structure.position(id);
      return std::array<double, 2>{p[0] - ox, p[1] - oy};
    };
    for (NodeId id = 0; id < static_cast<NodeId>(structure.nodes().size()); ++id) {
      const auto r = offset(id);
      node_inertia.push_back(facility.node_mass * (r[0] * r[0] + r[1] * r[1]));
    }
    for (const Strut& strut : structure.struts()) {
      // A thin uniform rod from a to b: integral of m |a + t (b - a)|^2 dt over [0, 1].
      const auto a = offset(strut.a);
      const auto b = offset(strut.b);
      strut_inertia.push_back(
          facility.strut_mass *
          (a[0] * a[0] + a[1] * a[1] + a[0] * b[0] + a[1] * b[1] + b[0] * b[0] + b[1] * b[1]) /
          3.0);
    }
  }
};

namespace {

Facility checked(Facility facility) {
  if (const auto problem = facility_problem(facility)) {
    throw std::invalid_argument("facility \"" + facility.name + "\": " + problem->item + ": " +
                                problem->problem);
  }
  return facility;
}

}  // namespace

CostEvaluator::CostEvaluator(const Structure& structure, Facility facility)
    : impl_(std::make_shared<const Impl>(structure, checked(std::move(facility)))) {}

const Facility& CostEvaluator::facility() const {
  return impl_->facility;
}
const Structure& CostEvaluator::structure() const {
  return impl_->structure;
}

LabPose CostEvaluator::lab_pose(Pose pose) const {
  return lab_pose_in(impl_->structure, pose);
}

const MotionCosts& CostEvaluator::motion_costs() const {
  return impl_->motion;
}

bool CostEvaluator::reachable(Pose pose) const {
  return reachable_in(impl_->facility, pose.direction);
}

double CostEvaluator::rotation(Pose from, Pose to) const {
  return rotation_in(impl_->facility, from.direction, to.direction);
}

double CostEvaluator::translation(Pose from, Pose to) const {
  return translation_in(lab_pose(from), lab_pose(to));
}

double CostEvaluator::motion_time(Pose from, Pose to) const {
  return motion_time_in(impl_->facility, rotation(from, to), lab_pose(from), lab_pose(to));
}

double CostEvaluator::install_time(int struts_added) const {
  return impl_->facility.install_time_per_strut * struts_added;
}

double CostEvaluator::motion_energy(Pose from, Pose to, double structure_inertia) const {
  return motion_energy_in(impl_->facility, rotation(from, to), lab_pose(from), lab_pose(to),
                          structure_inertia);
}

double CostEvaluator::strut_inertia(StrutId id) const {
  return impl_->strut_inertia.at(static_cast<std::size_t>(id));
}

double CostEvaluator::node_inertia(NodeId id) const {
  return impl_->node_inertia.at(static_cast<std::size_t>(id));
}

double CostEvaluator::structure_inertia(std::span<const StrutId> installed) const {
  const Structure& s = impl_->structure;
  // Per-thread marks, cleared before returning: a strut or node listed twice (pieces share
  // struts and nodes) is counted once, without allocating on every call.
  thread_local std::vector<std::uint8_t> strut_seen;
  thread_local std::vector<std::uint8_t> node_seen;
  if (strut_seen.size() < s.struts().size()) strut_seen.resize(s.struts().size(), 0);
  if (node_seen.size() < s.nodes().size()) node_seen.resize(s.nodes().size(), 0);
  double total = 0.0;
  for (const StrutId id : installed) {
    if (id < 0 || static_cast<std::size_t>(id) >= s.struts().size()) {
      for (const StrutId seen : installed) {
        if (seen >= 0 && static_cast<std::size_t>(seen) < s.struts().size()) {
          strut_seen[seen] = 0;
          node_seen[s.strut(seen).a] = node_seen[s.strut(seen).b] = 0;
        }
      }
      throw std::out_of_range("structure_inertia: strut id " + std::to_string(id) +
                              " is not in the structure");
    }
    if (strut_seen[id]) continue;
    strut_seen[id] = 1;
    total += impl_->strut_inertia[id];
    for (const NodeId node : {s.strut(id).a, s.strut(id).b}) {
      if (!node_seen[node]) {
        node_seen[node] = 1;
        total += impl_->node_inertia[node];
      }
    }
  }
  for (const StrutId id : installed) {
    strut_seen[id] = 0;
    node_seen[s.strut(id).a] = node_seen[s.strut(id).b] = 0;
  }
  return total;
}

StabilityResult CostEvaluator::stability(std::span<const StrutId> installed,
                                         std::span<const NodeId> fixed_nodes) const {
  return impl_->solver.solve(installed, fixed_nodes);
}

StabilityResult CostEvaluator::stability_reference(std::span<const StrutId> installed,
                                                   std::span<const NodeId> fixed_nodes) const {
  return impl_->reference_solver.solve(installed, fixed_nodes);
}

CostVector CostEvaluator::task_costs(Pose from, Pose to, int struts_added, double inertia_before,
                                     double deflection_after) const {
  CostVector costs{};
  costs[index_of(CostTerm::Rotation)] = rotation(from, to);
  costs[index_of(CostTerm::Translation)] = translation(from, to);
  costs[index_of(CostTerm::Time)] = motion_time(from, to) + install_time(struts_added);
  costs[index_of(CostTerm::Energy)] = motion_energy(from, to, inertia_before);
  costs[index_of(CostTerm::Stability)] = deflection_after;
  return costs;
}

MotionCosts::MotionCosts(const Structure& structure, Facility facility, std::size_t row_cache_bytes)
    : facility_(std::move(facility)), poses_(structure.units().size() * 6) {
  if (poses_ == 0 || poses_ <= row_cache_bytes / sizeof(MotionStep) / poses_)
    rows_ = std::make_unique<std::atomic<MotionStep*>[]>(poses_);
  for (const Hour a : kAllHours) {
    reachable_[static_cast<std::size_t>(a.index())] = reachable_in(facility_, a);
    for (const Hour b : kAllHours) {
      rotation_[static_cast<std::size_t>(a.index())][static_cast<std::size_t>(b.index())] =
          rotation_in(facility_, a, b);
    }
  }
  lab_.reserve(poses_);
  for (const Unit& unit : structure.units()) {
    for (const Hour h : kAllHours)
      lab_.push_back(lab_pose_in(structure, {unit.cell, h}));
  }
}

MotionCosts::~MotionCosts() {
  for (std::size_t p = 0; keeps_rows() && p < poses_; ++p)
    delete[] rows_[p].load(std::memory_order_relaxed);
}

MotionStep MotionCosts::compute(std::size_t from_pose, std::size_t to_pose) const {
  const LabPose& a = lab_[from_pose];
  const LabPose& b = lab_[to_pose];
  const double angle = rotation(from_pose, to_pose);
  MotionStep step;
  step.translation = translation_in(a, b);
  // The three moves once, where the terms one by one computed them five times.
  const StepMoves moves(facility_, angle, a, b);
  const StepMoves::Linear linear = moves.linear_energy(facility_);
  step.time = moves.time();
  step.energy_at_rest = moves.energy(facility_, 0.0, linear);
  step.energy_per_inertia = moves.energy(facility_, 1.0, linear) - step.energy_at_rest;
  return step;
}

double MotionCosts::translation(std::size_t from_pose, std::size_t to_pose) const {
  return translation_in(lab_[from_pose], lab_[to_pose]);
}

double MotionCosts::time(std::size_t from_pose, std::size_t to_pose) const {
  return motion_time_in(facility_, rotation(from_pose, to_pose), lab_[from_pose], lab_[to_pose]);
}

const MotionStep* MotionCosts::fill(std::size_t pose) const {
  auto row = std::make_unique<MotionStep[]>(poses_);
  for (std::size_t q = 0; q < poses_; ++q)
    row[q] = compute(pose, q);
  MotionStep* expected = nullptr;
  if (rows_[pose].compare_exchange_strong(expected, row.get(), std::memory_order_acq_rel,
                                          std::memory_order_acquire)) {
    filled_.fetch_add(poses_ * sizeof(MotionStep), std::memory_order_relaxed);
    return row.release();
  }
  return expected;  // another thread filled it first
}

}  // namespace trussplan
