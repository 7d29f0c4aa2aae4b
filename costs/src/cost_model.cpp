#include "trussplan/costs/cost_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "cholmod_truss_solver.hpp"
#include "truss_solver.hpp"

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
  const double v = trapezoidal_move(distance, axis).peak_speed;
  return axis.moving_mass * v * v + axis.friction * distance;
}

double turntable_energy(double degrees, const AxisLimits& turntable, double structure_inertia) {
  const double omega = trapezoidal_move(degrees, turntable).peak_speed * kRadiansPerDegree;
  return (turntable.moving_mass + structure_inertia) * omega * omega +
         turntable.friction * degrees * kRadiansPerDegree;
}

struct CostEvaluator::Impl {
  Structure structure;
  Facility facility;
  std::vector<double> strut_inertia;  // kg m^2, per strut, about the turntable axis
  std::vector<double> node_inertia;   // kg m^2, per node
  detail::TrussSolver solver;
  detail::CholmodTrussSolver reference_solver;

  Impl(const Structure& s, Facility f)
      : structure(s),
        facility(std::move(f)),
        solver(structure, facility),
        reference_solver(structure, facility) {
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
  const int theta = turntable_degrees(pose.direction);
  const auto [c, s] = cos_sin_of_multiple_of_30(theta);
  const LatticeGeometry& geometry = impl_->structure.geometry();
  const auto [ox, oy] = impl_->structure.turntable_origin();
  const double x = geometry.x_of(pose.cell) - ox;
  const double y = geometry.y_of(pose.cell) - oy;
  return {static_cast<double>(theta), c * x - s * y, s * x + c * y};
}

bool CostEvaluator::reachable(Pose pose) const {
  const auto& limit = impl_->facility.turntable_travel_limit_degrees;
  return !limit || std::abs(turntable_degrees(pose.direction)) <= *limit;
}

double CostEvaluator::rotation(Pose from, Pose to) const {
  if (!impl_->facility.turntable_travel_limit_degrees) {
    const int difference =
        floor_mod(from.direction.heading_degrees() - to.direction.heading_degrees(), 360);
    return static_cast<double>(std::min(difference, 360 - difference));
  }
  if (!reachable(from) || !reachable(to)) return kInfinity;
  return static_cast<double>(
      std::abs(turntable_degrees(to.direction) - turntable_degrees(from.direction)));
}

double CostEvaluator::translation(Pose from, Pose to) const {
  const LabPose a = lab_pose(from);
  const LabPose b = lab_pose(to);
  return std::abs(b.x - a.x) + std::abs(b.y - a.y);
}

double CostEvaluator::motion_time(Pose from, Pose to) const {
  const LabPose a = lab_pose(from);
  const LabPose b = lab_pose(to);
  const Facility& f = impl_->facility;
  return std::max({trapezoidal_move(rotation(from, to), f.turntable).time,
                   trapezoidal_move(std::abs(b.x - a.x), f.carriage).time,
                   trapezoidal_move(std::abs(b.y - a.y), f.base).time});
}

double CostEvaluator::install_time(int struts_added) const {
  return impl_->facility.install_time_per_strut * struts_added;
}

double CostEvaluator::motion_energy(Pose from, Pose to, double structure_inertia) const {
  const LabPose a = lab_pose(from);
  const LabPose b = lab_pose(to);
  const Facility& f = impl_->facility;
  const double angle = rotation(from, to);
  if (!std::isfinite(angle)) return kInfinity;
  return turntable_energy(angle, f.turntable, structure_inertia) +
         axis_energy(std::abs(b.x - a.x), f.carriage) + axis_energy(std::abs(b.y - a.y), f.base);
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

}  // namespace trussplan
