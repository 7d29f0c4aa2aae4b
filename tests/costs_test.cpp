// Tests of the cost model: lab poses and the five terms by hand, stability against an independent
// dense solve and an analytic case, and cost expressions (facility files: facility_file_test.cpp).

// GCC 12 reports -Wmaybe-uninitialized false positives inside Eigen's AVX-512 kernels (the build
// uses -march=native); the dense reference solve below is the only Eigen user here.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "trussplan/costs/cost_model.hpp"
#include "trussplan/costs/motion_costs.hpp"

namespace trussplan {
namespace {

constexpr double kTolerance = 1e-9;
const double kRoot3 = std::sqrt(3.0);

Pose pose(int i, int j, int clock) {
  return {Cell{i, j}, Hour::from_clock(clock)};
}

NodeId node(const Structure& s, int i, int j) {
  const NodeId id = s.node_at(Cell{i, j});
  EXPECT_NE(id, kNone) << "no node at (" << i << "," << j << ")";
  return id;
}

StrutId strut(const Structure& s, NodeId a, NodeId b) {
  const StrutId id = s.strut_between(std::min(a, b), std::max(a, b));
  EXPECT_NE(id, kNone);
  return id;
}

UnitId unit_of_kind(const Structure& s, UnitKind kind, Cell cell) {
  for (UnitId u = 0; u < static_cast<UnitId>(s.units().size()); ++u) {
    if (s.unit(u).kind == kind && s.unit(u).cell == cell) return u;
  }
  ADD_FAILURE() << "no such unit";
  return kNone;
}

// ---------------------------------------------------------------------------------------------
// Cost terms and lab poses

TEST(CostTerm, NamesUnitsAndLookup) {
  const char* names[] = {"rotation", "translation", "time", "energy", "stability"};
  const char* units[] = {"deg", "m", "s", "J", "m"};
  for (int k = 0; k < kCostTermCount; ++k) {
    const auto term = static_cast<CostTerm>(k);
    EXPECT_STREQ(to_string(term), names[k]);
    EXPECT_STREQ(unit_of(term), units[k]);
    EXPECT_EQ(cost_term_from_string(names[k]), term);
  }
  EXPECT_FALSE(cost_term_from_string("Rotation"));
  EXPECT_FALSE(cost_term_from_string(""));
  EXPECT_FALSE(cost_term_from_string("rotations"));
}

TEST(LabPose, HandComputedOnTheOneRingHexagon) {
  // hexagon(1) has its turntable axis at cell (0,0); a = 2 m, so X = i/sqrt(3), Y = j.
  const Structure s = generate::hexagon(1);
  const CostEvaluator costs(s, default_facility());

  // Cell (1,1), direction 12 (phi 0): theta = 90, q = R(90) (1/sqrt3, 1) = (-1, 1/sqrt3).
  LabPose p = costs.lab_pose(pose(1, 1, 12));
  EXPECT_DOUBLE_EQ(p.theta_degrees, 90.0);
  EXPECT_NEAR(p.x, -1.0, kTolerance);
  EXPECT_NEAR(p.y, 1.0 / kRoot3, kTolerance);

  // Cell (2,0), direction 6 (phi 180): theta = -90, q = R(-90) (2/sqrt3, 0) = (0, -2/sqrt3).
  p = costs.lab_pose(pose(2, 0, 6));
  EXPECT_DOUBLE_EQ(p.theta_degrees, -90.0);
  EXPECT_NEAR(p.x, 0.0, kTolerance);
  EXPECT_NEAR(p.y, -2.0 / kRoot3, kTolerance);

  // Cell (-1,1), direction 2 (phi 60): theta = 30, (X, Y) = (-1/sqrt3, 1):
  // x = cos30 X - sin30 Y = -1/2 - 1/2 = -1, y = sin30 X + cos30 Y = -1/(2 sqrt3) + sqrt3/2.
  p = costs.lab_pose(pose(-1, 1, 2));
  EXPECT_DOUBLE_EQ(p.theta_degrees, 30.0);
  EXPECT_NEAR(p.x, -1.0, kTolerance);
  EXPECT_NEAR(p.y, 1.0 / kRoot3, kTolerance);

  // The approach direction always ends up along lab +y: the cell one step along direction d from
  // the axis lands on the lab y axis.
  for (const Hour d : kAllHours) {
    const Cell c = clock_offset(d);
    const LabPose q = costs.lab_pose(Pose{c, d});
    EXPECT_NEAR(q.x, 0.0, kTolerance) << to_string(d);
    EXPECT_GT(q.y, 0.0) << to_string(d);
  }
  // Angles are normalised to (-180, 180]: direction 10 (phi 300) gives 90 - 300 = -210 = 150.
  EXPECT_DOUBLE_EQ(costs.lab_pose(pose(0, 0, 10)).theta_degrees, 150.0);
  EXPECT_DOUBLE_EQ(costs.lab_pose(pose(0, 0, 8)).theta_degrees, -150.0);
  EXPECT_DOUBLE_EQ(costs.lab_pose(pose(0, 0, 4)).theta_degrees, -30.0);
}

TEST(LabPose, RelativeToAGivenTurntableOrigin) {
  // The 3x3 rhombus-like parallelogram has its axis at the nodes' centroid, not at a cell.
  const Structure s = generate::parallelogram(3, 3);
  const CostEvaluator costs(s, default_facility());
  const auto [ox, oy] = s.turntable_origin();
  const Cell c{3, 3};
  // Direction 12: theta = 90, q = (-(Y - oy), X - ox).
  const LabPose p = costs.lab_pose(Pose{c, Hour::from_clock(12)});
  EXPECT_NEAR(p.x, -(s.geometry().y_of(c) - oy), kTolerance);
  EXPECT_NEAR(p.y, s.geometry().x_of(c) - ox, kTolerance);
}

TEST(Rotation, ShortestAngularDistanceBetweenHeadings) {
  const Structure s = generate::hexagon(1);
  const CostEvaluator costs(s, default_facility());
  const auto rotation = [&](int from, int to) {
    return costs.rotation(pose(0, 0, from), pose(1, 1, to));
  };
  EXPECT_DOUBLE_EQ(rotation(12, 4), 120.0);
  EXPECT_DOUBLE_EQ(rotation(2, 10), 120.0);
  EXPECT_DOUBLE_EQ(rotation(10, 2), 120.0);
  EXPECT_DOUBLE_EQ(rotation(12, 6), 180.0);
  EXPECT_DOUBLE_EQ(rotation(2, 8), 180.0);
  EXPECT_DOUBLE_EQ(rotation(12, 2), 60.0);
  EXPECT_DOUBLE_EQ(rotation(10, 12), 60.0);
  EXPECT_DOUBLE_EQ(rotation(4, 4), 0.0);
  for (const Hour a : kAllHours) {
    for (const Hour b : kAllHours) {
      EXPECT_EQ(costs.rotation({Cell{}, a}, {Cell{}, b}), costs.rotation({Cell{}, b}, {Cell{}, a}));
      EXPECT_TRUE(costs.reachable({Cell{}, a}));
    }
  }
}

TEST(Rotation, TravelLimitForbidsWrappingAndUnreachableAngles) {
  const Structure s = generate::hexagon(1);
  Facility f = default_facility();
  f.turntable_travel_limit_degrees = 180.0;
  const CostEvaluator wide(s, f);
  // Direction 10 stands at 150 degrees, direction 8 at -150: the short way (60) crosses the stop
  // at 180, so the table turns back 300 degrees.
  EXPECT_DOUBLE_EQ(wide.rotation(pose(0, 0, 10), pose(0, 0, 8)), 300.0);
  EXPECT_DOUBLE_EQ(wide.rotation(pose(0, 0, 12), pose(0, 0, 6)), 180.0);  // 90 to -90
  EXPECT_DOUBLE_EQ(wide.rotation(pose(0, 0, 12), pose(0, 0, 2)), 60.0);   // 90 to 30

  f.turntable_travel_limit_degrees = 100.0;
  const CostEvaluator narrow(s, f);
  EXPECT_FALSE(narrow.reachable(pose(0, 0, 10)));  // 150 > 100
  EXPECT_FALSE(narrow.reachable(pose(0, 0, 8)));   // -150
  EXPECT_TRUE(narrow.reachable(pose(0, 0, 12)));   // 90
  EXPECT_TRUE(std::isinf(narrow.rotation(pose(0, 0, 12), pose(0, 0, 10))));
  EXPECT_TRUE(std::isinf(narrow.motion_time(pose(0, 0, 12), pose(0, 0, 10))));
  EXPECT_TRUE(std::isinf(narrow.motion_energy(pose(0, 0, 12), pose(0, 0, 10), 0.0)));
  EXPECT_DOUBLE_EQ(narrow.rotation(pose(0, 0, 12), pose(0, 0, 6)), 180.0);
}

// ---------------------------------------------------------------------------------------------
// The shared motion rows (motion_costs.hpp): what the engines read instead of tables of their own

/// The pose the engines number `index`: unit index / 6, from direction index % 6.
Pose pose_number(const Structure& s, std::size_t index) {
  return {s.unit(static_cast<UnitId>(index / 6)).cell,
          Hour::from_index(static_cast<int>(index % 6))};
}

/// Bit for bit, or both not a number (an unreachable pose's energy per inertia is inf - inf).
bool same_bits(double a, double b) {
  return a == b || (std::isnan(a) && std::isnan(b));
}

TEST(MotionCosts, EveryStepIsTheEvaluatorsOwnValueBitForBit) {
  const Structure s = generate::hexagon(2);
  for (const std::optional<double> limit :
       {std::optional<double>{}, std::optional<double>{100.0}}) {
    Facility f = default_facility();
    f.turntable_travel_limit_degrees = limit;
    const CostEvaluator costs(s, f);
    const MotionCosts& motion = costs.motion_costs();
    ASSERT_EQ(motion.pose_count(), s.units().size() * 6);
    for (std::size_t p = 0; p < motion.pose_count(); ++p) {
      const Pose a = pose_number(s, p);
      EXPECT_EQ(motion.reachable(p), costs.reachable(a)) << p;
      for (std::size_t q = 0; q < motion.pose_count(); ++q) {
        const Pose b = pose_number(s, q);
        const MotionStep step = motion.step(p, q);
        const double e0 = costs.motion_energy(a, b, 0.0);
        ASSERT_TRUE(same_bits(motion.rotation(p, q), costs.rotation(a, b))) << p << " " << q;
        ASSERT_TRUE(same_bits(step.translation, costs.translation(a, b))) << p << " " << q;
        ASSERT_TRUE(same_bits(step.time, costs.motion_time(a, b))) << p << " " << q;
        ASSERT_TRUE(same_bits(motion.time(p, q), step.time)) << p << " " << q;
        ASSERT_TRUE(same_bits(motion.translation(p, q), step.translation)) << p << " " << q;
        ASSERT_TRUE(same_bits(step.energy_at_rest, e0)) << p << " " << q;
        ASSERT_TRUE(same_bits(step.energy_per_inertia, costs.motion_energy(a, b, 1.0) - e0))
            << p << " " << q;
        // The bounds read the steps into a pose from that pose's row.
        const MotionStep back = motion.step(q, p);
        ASSERT_TRUE(same_bits(back.time, step.time) &&
                    same_bits(back.translation, step.translation) &&
                    same_bits(back.energy_at_rest, step.energy_at_rest) &&
                    same_bits(back.energy_per_inertia, step.energy_per_inertia))
            << p << " " << q;
      }
    }
  }
}

TEST(MotionCosts, FillsARowOnFirstUseAndSharesItWithTheEvaluatorsCopies) {
  const Structure s = generate::hexagon(2);
  const CostEvaluator costs(s, default_facility());
  const MotionCosts& motion = costs.motion_costs();
  EXPECT_EQ(motion.memory_bytes(), 0u);
  const MotionStep* row = motion.from(7).filled();
  ASSERT_NE(row, nullptr);
  const std::size_t row_bytes = motion.pose_count() * sizeof(MotionStep);
  EXPECT_EQ(motion.memory_bytes(), row_bytes);
  EXPECT_EQ(motion.from(7).filled(), row);  // filled once
  EXPECT_EQ(motion.unfilled(8).filled(), nullptr);
  EXPECT_EQ(motion.memory_bytes(), row_bytes);
  const CostEvaluator copy = costs;
  EXPECT_EQ(&copy.motion_costs(), &motion);
  EXPECT_EQ(copy.motion_costs().from(7).filled(), row);
  // Another evaluator of the same truss has rows of its own.
  const CostEvaluator other(s, default_facility());
  EXPECT_NE(&other.motion_costs(), &motion);
  EXPECT_EQ(other.motion_costs().memory_bytes(), 0u);
}

TEST(MotionCosts, PastItsRowCacheComputesEachStepWhenReadAndKeepsNoRow) {
  const Structure s = generate::hexagon(2);
  const CostEvaluator costs(s, default_facility());
  const MotionCosts& kept = costs.motion_costs();
  ASSERT_TRUE(kept.keeps_rows());
  const std::size_t all_rows = kept.pose_count() * kept.pose_count() * sizeof(MotionStep);
  EXPECT_TRUE(MotionCosts(s, default_facility(), all_rows).keeps_rows());
  const MotionCosts computed(s, default_facility(), all_rows - 1);
  ASSERT_FALSE(computed.keeps_rows());
  for (std::size_t p = 0; p < kept.pose_count(); ++p) {
    const MotionCosts::Row row = computed.from(p);
    EXPECT_EQ(row.filled(), nullptr);
    for (std::size_t q = 0; q < kept.pose_count(); ++q) {
      const MotionStep a = kept.step(p, q);
      const MotionStep b = row[q];
      ASSERT_TRUE(same_bits(a.translation, b.translation) && same_bits(a.time, b.time) &&
                  same_bits(a.energy_at_rest, b.energy_at_rest) &&
                  same_bits(a.energy_per_inertia, b.energy_per_inertia) &&
                  same_bits(row.translation(q), a.translation))
          << p << " " << q;
    }
  }
  EXPECT_EQ(computed.memory_bytes(), 0u);
}

TEST(MotionCosts, ThreadsFillingTheSameRowsAgreeOnThem) {
  const Structure s = generate::hexagon(3);
  const CostEvaluator costs(s, default_facility());
  const MotionCosts& motion = costs.motion_costs();
  std::vector<const MotionStep*> seen_a(motion.pose_count()), seen_b(motion.pose_count());
  std::thread a([&] {
    for (std::size_t p = 0; p < motion.pose_count(); ++p)
      seen_a[p] = motion.from(p).filled();
  });
  std::thread b([&] {
    for (std::size_t p = motion.pose_count(); p-- > 0;)
      seen_b[p] = motion.from(p).filled();
  });
  a.join();
  b.join();
  EXPECT_EQ(seen_a, seen_b);
  EXPECT_EQ(motion.memory_bytes(), motion.pose_count() * motion.pose_count() * sizeof(MotionStep));
}

TEST(Translation, HandComputedLabDistances) {
  const Structure s = generate::hexagon(1);
  const CostEvaluator costs(s, default_facility());
  // (1,1)@12 is at (-1, 1/sqrt3); (2,0)@6 at (0, -2/sqrt3): |dx| + |dy| = 1 + sqrt3.
  EXPECT_NEAR(costs.translation(pose(1, 1, 12), pose(2, 0, 6)), 1.0 + kRoot3, kTolerance);
  // (1,1)@6: theta -90, q = (Y, -X) = (1, -1/sqrt3): from (-1, 1/sqrt3), 2 + 2/sqrt3.
  EXPECT_NEAR(costs.translation(pose(1, 1, 12), pose(1, 1, 6)), 2.0 + 2.0 / kRoot3, kTolerance);
  // (-1,1)@2 is at (-1, 1/sqrt3) too: the same lab position as (1,1)@12.
  EXPECT_NEAR(costs.translation(pose(1, 1, 12), pose(-1, 1, 2)), 0.0, kTolerance);
  // The axis cell never moves.
  EXPECT_NEAR(costs.translation(pose(0, 0, 2), pose(0, 0, 8)), 0.0, kTolerance);
  EXPECT_DOUBLE_EQ(costs.translation(pose(2, 0, 6), pose(1, 1, 12)),
                   costs.translation(pose(1, 1, 12), pose(2, 0, 6)));
}

// ---------------------------------------------------------------------------------------------
// Time and energy

TEST(Motion, TrapezoidalAndTriangularProfiles) {
  const AxisLimits carriage{0.1, 0.05, 300.0, 50.0};  // top speed reached after v^2/a = 0.2 m
  EXPECT_EQ(trapezoidal_move(0.0, carriage).time, 0.0);
  EXPECT_EQ(trapezoidal_move(0.0, carriage).peak_speed, 0.0);
  // 1 m >= 0.2 m: t = d/v + v/a = 10 + 2 s at 0.1 m/s.
  EXPECT_NEAR(trapezoidal_move(1.0, carriage).time, 12.0, kTolerance);
  EXPECT_NEAR(trapezoidal_move(1.0, carriage).peak_speed, 0.1, kTolerance);
  // Exactly 0.2 m: both formulas give 4 s.
  EXPECT_NEAR(trapezoidal_move(0.2, carriage).time, 4.0, kTolerance);
  // 0.05 m < 0.2 m: t = 2 sqrt(d/a) = 2 s, peak sqrt(a d) = 0.05 m/s.
  EXPECT_NEAR(trapezoidal_move(0.05, carriage).time, 2.0, kTolerance);
  EXPECT_NEAR(trapezoidal_move(0.05, carriage).peak_speed, 0.05, kTolerance);
}

TEST(Motion, TimeIsTheSlowestAxisPlusInstallTime) {
  const Structure s = generate::hexagon(1);
  const CostEvaluator costs(s, default_facility());
  // (1,1)@12 -> (2,0)@6: turntable 180 deg at 10 deg/s, 5 deg/s^2: 18 + 2 = 20 s; carriage 1 m:
  // 12 s; base sqrt3 m: 17.32 + 2 = 19.32 s. The turntable is slowest.
  EXPECT_NEAR(costs.motion_time(pose(1, 1, 12), pose(2, 0, 6)), 20.0, kTolerance);
  EXPECT_DOUBLE_EQ(costs.install_time(4), 240.0);
  EXPECT_DOUBLE_EQ(costs.install_time(0), 0.0);
  EXPECT_DOUBLE_EQ(costs.motion_time(pose(1, 1, 12), pose(1, 1, 12)), 0.0);

  Facility fast_table = default_facility();
  fast_table.turntable.max_speed = 100.0;
  fast_table.turntable.max_acceleration = 1000.0;  // 180 deg: 1.8 + 0.1 = 1.9 s
  const CostEvaluator fast(s, fast_table);
  EXPECT_NEAR(fast.motion_time(pose(1, 1, 12), pose(2, 0, 6)), kRoot3 / 0.1 + 2.0, kTolerance);
}

TEST(Motion, EnergyByHand) {
  const Structure s = generate::hexagon(1);
  const CostEvaluator costs(s, default_facility());
  const double structure_inertia = 100.0;
  // (1,1)@12 -> (2,0)@6, default facility:
  //   turntable: 180 deg >= 20 deg, so it peaks at 10 deg/s = pi/18 rad/s:
  //              (250 + 100) (pi/18)^2 + 20 N m * pi rad
  //   carriage:  1 m >= 0.2 m, peak 0.1 m/s: 300 * 0.01 + 50 * 1
  //   base:      sqrt3 m, peak 0.1 m/s:      800 * 0.01 + 100 * sqrt3
  const double omega = std::numbers::pi / 18.0;
  const double expected =
      350.0 * omega * omega + 20.0 * std::numbers::pi + (3.0 + 50.0) + (8.0 + 100.0 * kRoot3);
  EXPECT_NEAR(costs.motion_energy(pose(1, 1, 12), pose(2, 0, 6), structure_inertia), expected,
              1e-9);
  // A heavier structure costs more to turn, and only through the turntable term.
  EXPECT_NEAR(costs.motion_energy(pose(1, 1, 12), pose(2, 0, 6), 200.0) - expected,
              100.0 * omega * omega, 1e-9);
  EXPECT_DOUBLE_EQ(costs.motion_energy(pose(1, 1, 12), pose(1, 1, 12), 1e6), 0.0);
  // Turntable only, a short turn: (0,0)@12 -> (0,0)@2 is 60 deg >= 20 deg, and the axis cell
  // does not move: 250 (pi/18)^2 + 20 (pi/3).
  EXPECT_NEAR(costs.motion_energy(pose(0, 0, 12), pose(0, 0, 2), 0.0),
              250.0 * omega * omega + 20.0 * std::numbers::pi / 3.0, 1e-9);
}

TEST(Motion, TaskCostsCombineAllFiveTerms) {
  const Structure s = generate::hexagon(1);
  const CostEvaluator costs(s, default_facility());
  const Pose a = pose(1, 1, 12);
  const Pose b = pose(2, 0, 6);
  const CostVector v = costs.task_costs(a, b, 6, 42.0, 1.5e-6);
  EXPECT_EQ(v[index_of(CostTerm::Rotation)], costs.rotation(a, b));
  EXPECT_EQ(v[index_of(CostTerm::Translation)], costs.translation(a, b));
  EXPECT_EQ(v[index_of(CostTerm::Time)], costs.motion_time(a, b) + 360.0);
  EXPECT_EQ(v[index_of(CostTerm::Energy)], costs.motion_energy(a, b, 42.0));
  EXPECT_EQ(v[index_of(CostTerm::Stability)], 1.5e-6);
}

TEST(Inertia, SingleStrutsByHand) {
  const Structure s = generate::hexagon(1);
  const CostEvaluator costs(s, default_facility());
  // Top (0,0) on the axis to top (0,2) at (0, 2 m): rod 2 kg * (0 + 0 + 4) / 3, plus the node
  // masses 0.5 * 0 + 0.5 * 4.
  const StrutId radial = strut(s, node(s, 0, 0), node(s, 0, 2));
  EXPECT_NEAR(costs.structure_inertia(std::vector<StrutId>{radial}), 8.0 / 3.0 + 2.0, kTolerance);
  // Top (0,2) at a = (0, 2) to top (3,1) at b = (sqrt3, 1): |a|^2 = 4, a.b = 2, |b|^2 = 4, so
  // 2 * 10 / 3, plus 0.5 * (4 + 4).
  const StrutId chord = strut(s, node(s, 0, 2), node(s, 3, 1));
  EXPECT_NEAR(costs.structure_inertia(std::vector<StrutId>{chord}), 20.0 / 3.0 + 4.0, kTolerance);
  // Together they share node (0,2): counted once. A strut listed twice counts once.
  EXPECT_NEAR(costs.structure_inertia(std::vector<StrutId>{radial, chord, chord}),
              8.0 / 3.0 + 20.0 / 3.0 + 0.5 * (0.0 + 4.0 + 4.0), kTolerance);
  EXPECT_EQ(costs.structure_inertia({}), 0.0);
  // The whole truss is more than any part and does not depend on the order.
  std::vector<StrutId> all = s.strut_ids();
  const double total = costs.structure_inertia(all);
  std::reverse(all.begin(), all.end());
  EXPECT_NEAR(costs.structure_inertia(all), total, 1e-9);
  EXPECT_GT(total, 20.0 / 3.0 + 4.0);
  // Its parts: the rod alone and each node alone, summing to the whole.
  EXPECT_NEAR(costs.strut_inertia(radial), 8.0 / 3.0, kTolerance);
  EXPECT_NEAR(costs.node_inertia(node(s, 0, 2)), 2.0, kTolerance);
  double parts = 0.0;
  for (const StrutId e : all)
    parts += costs.strut_inertia(e);
  for (NodeId n = 0; n < static_cast<NodeId>(s.nodes().size()); ++n)
    parts += costs.node_inertia(n);
  EXPECT_NEAR(parts, total, 1e-9);
}

// ---------------------------------------------------------------------------------------------
// Stability

/// An independent dense analysis: assembles K of the free nodes directly, solves with Eigen, and
/// calls a state a mechanism when K's smallest eigenvalue is negligible against its largest.
struct DenseResult {
  bool mechanism = false;
  double max_deflection = 0.0;
  int free_dofs = 0;
};

DenseResult dense_stability(const Structure& s, const Facility& f,
                            const std::vector<StrutId>& installed,
                            const std::vector<NodeId>& fixed) {
  const std::set<StrutId> struts(installed.begin(), installed.end());
  std::vector<int> state(s.nodes().size(), 0);  // 0 absent, 1 free, 2 fixed
  for (const StrutId id : struts) {
    state[s.strut(id).a] = state[s.strut(id).b] = 1;
  }
  for (const NodeId id : fixed) {
    if (state[id] == 1) state[id] = 2;
  }
  std::vector<int> index(s.nodes().size(), -1);
  int free_nodes = 0;
  for (std::size_t n = 0; n < state.size(); ++n) {
    if (state[n] == 1) index[n] = free_nodes++;
  }
  DenseResult result;
  result.free_dofs = 3 * free_nodes;
  if (free_nodes == 0) return result;
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(3 * free_nodes, 3 * free_nodes);
  Eigen::VectorXd load = Eigen::VectorXd::Zero(3 * free_nodes);
  for (const StrutId id : struts) {
    const auto pa = s.position(s.strut(id).a);
    const auto pb = s.position(s.strut(id).b);
    const Eigen::Vector3d d(pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]);
    const Eigen::Matrix3d block =
        f.youngs_modulus * f.strut_area / d.norm() * (d / d.norm()) * (d / d.norm()).transpose();
    const int ia = index[s.strut(id).a];
    const int ib = index[s.strut(id).b];
    for (const int i : {ia, ib}) {
      if (i < 0) continue;
      k.block<3, 3>(3 * i, 3 * i) += block;
      load(3 * i + 2) -= 0.5 * f.strut_mass * f.gravity;
    }
    if (ia >= 0 && ib >= 0) {
      k.block<3, 3>(3 * ia, 3 * ib) -= block;
      k.block<3, 3>(3 * ib, 3 * ia) -= block;
    }
  }
  for (int i = 0; i < free_nodes; ++i) {
    load(3 * i + 2) -= f.node_mass * f.gravity;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(k, Eigen::EigenvaluesOnly);
  const Eigen::VectorXd& lambda = eigen.eigenvalues();
  if (lambda(0) <= 1e-10 * lambda(lambda.size() - 1)) {
    result.mechanism = true;
    return result;
  }
  const Eigen::VectorXd u = k.ldlt().solve(load);
  for (int i = 0; i < free_nodes; ++i) {
    result.max_deflection = std::max(result.max_deflection, u.segment<3>(3 * i).norm());
  }
  return result;
}

void expect_matches_dense(const Structure& s, const CostEvaluator& costs,
                          const std::vector<StrutId>& installed, const std::vector<NodeId>& fixed,
                          const std::string& what) {
  const StabilityResult sparse = costs.stability(installed, fixed);
  const DenseResult dense = dense_stability(s, costs.facility(), installed, fixed);
  EXPECT_EQ(sparse.mechanism, dense.mechanism) << what;
  EXPECT_EQ(sparse.free_dofs, dense.free_dofs) << what;
  if (!dense.mechanism && !sparse.mechanism) {
    EXPECT_NEAR(sparse.max_deflection, dense.max_deflection, 1e-9 * dense.max_deflection) << what;
    EXPECT_EQ(sparse.cost(), sparse.max_deflection);
  }
}

TEST(Stability, TetrahedronOnThreeFixedNodesByHand) {
  // The tetrahedron-up at (0,0) of the 1-ring hexagon, its three bottom nodes (2,0), (-1,1),
  // (-1,-1) fixed, its top node (0,0) free: the apex hangs on three struts of length a whose
  // direction makes cos(alpha) = h/a = sqrt(2/3) with the vertical. By symmetry the apex moves
  // straight down by delta; each strut shortens by delta cos(alpha) and pushes back
  // EA/a delta cos^2(alpha), so the vertical stiffness is 3 EA/a (2/3) = 2 EA/a.
  // Load on the apex: its node mass and half of each of its three struts (the three base struts
  // load only fixed nodes): (0.5 + 3 * 2 / 2) kg * g = 3.5 g.
  // delta = 3.5 g / (2 EA/a) = 3.5 * 9.80665 / (2 * 1e11 * 4e-4 / 2) = 8.58082e-7 m.
  const Structure s = generate::hexagon(1);
  const CostEvaluator costs(s, default_facility());
  const Unit& tetrahedron = s.unit(unit_of_kind(s, UnitKind::TetrahedronUp, Cell{0, 0}));
  const std::vector<NodeId> base = {node(s, 2, 0), node(s, -1, 1), node(s, -1, -1)};
  const StabilityResult r = costs.stability(tetrahedron.struts, base);
  ASSERT_FALSE(r.mechanism);
  EXPECT_EQ(r.free_dofs, 3);
  const double ea_over_a = 1e11 * 4e-4 / 2.0;
  EXPECT_NEAR(r.max_deflection, 3.5 * 9.80665 / (2.0 * ea_over_a), 1e-15);
  EXPECT_NEAR(r.max_deflection, 8.58082e-7, 1e-12);
  // Linear in the load and inverse in the stiffness.
  Facility stiffer = default_facility();
  stiffer.youngs_modulus *= 2.0;
  EXPECT_NEAR(CostEvaluator(s, stiffer).stability(tetrahedron.struts, base).max_deflection,
              r.max_deflection / 2.0, 1e-15);
  expect_matches_dense(s, costs, tetrahedron.struts, base, "tetrahedron");
}

TEST(Stability, MechanismsAreReportedNotSolved) {
  const Structure s = generate::hexagon(1);
  const CostEvaluator costs(s, default_facility());
  const Unit& tetrahedron = s.unit(unit_of_kind(s, UnitKind::TetrahedronUp, Cell{0, 0}));
  const std::vector<NodeId> base = {node(s, 2, 0), node(s, -1, 1), node(s, -1, -1)};

  // A node held by a single strut swings freely about the other end.
  std::vector<StrutId> dangling = tetrahedron.struts;
  dangling.push_back(strut(s, node(s, 0, 0), node(s, 0, 2)));
  StabilityResult r = costs.stability(dangling, base);
  EXPECT_TRUE(r.mechanism);
  EXPECT_TRUE(std::isinf(r.cost()));
  EXPECT_EQ(r.free_dofs, 6);
  expect_matches_dense(s, costs, dangling, base, "dangling strut");

  // A free node held only by struts in one plane has no stiffness across it: here the centre top
  // node on three top-top struts to fixed top nodes, free to move vertically.
  const NodeId centre = node(s, 0, 0);
  const std::vector<StrutId> flat = {strut(s, centre, node(s, 0, 2)),
                                     strut(s, centre, node(s, 3, 1)),
                                     strut(s, centre, node(s, -3, -1))};
  r = costs.stability(flat, std::vector<NodeId>{node(s, 0, 2), node(s, 3, 1), node(s, -3, -1)});
  EXPECT_TRUE(r.mechanism);

  // A tetrahedron not connected to any fixed node floats.
  r = costs.stability(tetrahedron.struts, std::vector<NodeId>{node(s, 3, 1)});
  EXPECT_TRUE(r.mechanism);
  r = costs.stability(tetrahedron.struts, {});
  EXPECT_TRUE(r.mechanism);

  // After a mechanism, the same evaluator still solves stiff states correctly.
  r = costs.stability(tetrahedron.struts, base);
  EXPECT_FALSE(r.mechanism);
  EXPECT_GT(r.max_deflection, 0.0);
}

TEST(Stability, TrivialStatesDeflectNothing) {
  const Structure s = generate::hexagon(1);
  const CostEvaluator costs(s, default_facility());
  StabilityResult r = costs.stability({}, {});
  EXPECT_FALSE(r.mechanism);
  EXPECT_EQ(r.max_deflection, 0.0);
  EXPECT_EQ(r.free_dofs, 0);
  std::vector<NodeId> every_node(s.nodes().size());
  for (std::size_t n = 0; n < every_node.size(); ++n) {
    every_node[n] = static_cast<NodeId>(n);
  }
  r = costs.stability(s.strut_ids(), every_node);
  EXPECT_FALSE(r.mechanism);
  EXPECT_EQ(r.max_deflection, 0.0);
  EXPECT_EQ(r.free_dofs, 0);
}

TEST(Stability, IdsOutsideTheStructureThrowAndLeaveTheEvaluatorUsable) {
  const Structure s = generate::hexagon(1);
  const CostEvaluator costs(s, default_facility());
  const std::vector<StrutId> bad_strut = {0, 999};
  const std::vector<NodeId> bad_node = {-1};
  EXPECT_THROW(costs.stability(bad_strut, {}), std::out_of_range);
  EXPECT_THROW(costs.stability(s.strut_ids(), bad_node), std::out_of_range);
  EXPECT_THROW(costs.structure_inertia(bad_strut), std::out_of_range);
  const StrutId radial = strut(s, node(s, 0, 0), node(s, 0, 2));
  EXPECT_NEAR(costs.structure_inertia(std::vector<StrutId>{radial}), 8.0 / 3.0 + 2.0, kTolerance);
  const StabilityResult floating = costs.stability(s.strut_ids(), std::vector<NodeId>{});
  EXPECT_EQ(floating.free_dofs, 30);  // nothing fixed: the whole truss floats
  EXPECT_TRUE(floating.mechanism);
}

TEST(Stability, RepeatedStrutsAndUntouchedFixedNodesChangeNothing) {
  const Structure s = generate::hexagon(1);
  const CostEvaluator costs(s, default_facility());
  const Piece& first = s.piece(0);
  std::vector<StrutId> twice;
  for (const Piece& p : s.pieces()) {
    twice.insert(twice.end(), p.struts.begin(), p.struts.end());
  }
  const StabilityResult once = costs.stability(s.strut_ids(), first.nodes);
  const StabilityResult repeated = costs.stability(twice, first.nodes);
  ASSERT_FALSE(once.mechanism);
  EXPECT_NEAR(repeated.max_deflection, once.max_deflection, 1e-15);
  // Fixing a node no installed strut touches is ignored.
  const Unit& tetrahedron = s.unit(unit_of_kind(s, UnitKind::TetrahedronUp, Cell{0, 0}));
  const std::vector<NodeId> base = {node(s, 2, 0), node(s, -1, 1), node(s, -1, -1)};
  std::vector<NodeId> base_and_far = base;
  base_and_far.push_back(node(s, 3, 1));
  EXPECT_EQ(costs.stability(tetrahedron.struts, base).max_deflection,
            costs.stability(tetrahedron.struts, base_and_far).max_deflection);
}

/// Pieces in order of distance from `first`'s cell (ties by id): a plausible growth order.
std::vector<PieceId> pieces_by_distance(const Structure& s, PieceId first) {
  std::vector<PieceId> order(s.pieces().size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    order[k] = static_cast<PieceId>(k);
  }
  const Cell c = s.piece(first).cell;
  const auto distance = [&](PieceId p) {
    const double dx = s.geometry().x_of(s.piece(p).cell) - s.geometry().x_of(c);
    const double dy = s.geometry().y_of(s.piece(p).cell) - s.geometry().y_of(c);
    return dx * dx + dy * dy;
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](PieceId a, PieceId b) { return distance(a) < distance(b); });
  return order;
}

/// Rank of the rigidity matrix (one row per strut: its direction at both end nodes).
int rigidity_rank(const Structure& s) {
  Eigen::MatrixXd rigidity = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(s.struts().size()),
                                                   3 * static_cast<Eigen::Index>(s.nodes().size()));
  for (std::size_t k = 0; k < s.struts().size(); ++k) {
    const Strut& st = s.strut(static_cast<StrutId>(k));
    const auto a = s.position(st.a);
    const auto b = s.position(st.b);
    for (int r = 0; r < 3; ++r) {
      rigidity(static_cast<Eigen::Index>(k), 3 * st.a + r) = a[r] - b[r];
      rigidity(static_cast<Eigen::Index>(k), 3 * st.b + r) = b[r] - a[r];
    }
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(rigidity);
  lu.setThreshold(1e-10);
  return static_cast<int>(lu.rank());
}

TEST(Stability, OneRingHexagonFlexes) {
  // Why the complete 1-ring truss is a mechanism in this model: 10 nodes and 24 struts are exactly
  // the 3*10 - 6 a rigid body needs, but its struts carry one self-stress (the rigidity matrix has
  // rank 23), so one internal infinitesimal mechanism remains, whatever is fixed short of the
  // nodes it moves. The 2-ring truss (31 nodes, 102 struts) has rank 3*31 - 6 = 87: rigid.
  EXPECT_EQ(rigidity_rank(generate::hexagon(1)), 23);
  EXPECT_EQ(rigidity_rank(generate::hexagon(2)), 87);
}

TEST(Stability, MatchesADenseSolveOnHexagonStates) {
  for (const int rings : {1, 2}) {
    const Structure s = generate::hexagon(rings);
    const CostEvaluator costs(s, default_facility());
    // The whole truss with each tetrahedron's nodes fixed in turn.
    int tetrahedra = 0;
    for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p) {
      if (!s.piece(p).is_tetrahedron()) continue;
      ++tetrahedra;
      expect_matches_dense(
          s, costs, s.strut_ids(), s.piece(p).nodes,
          "whole " + std::to_string(rings) + "-ring, fixed " + piece_label(s.piece(p)));
      // The complete 1-ring truss keeps one internal mechanism (see OneRingHexagonFlexes); the
      // 2-ring truss is stiff whichever tetrahedron holds it.
      const StabilityResult whole = costs.stability(s.strut_ids(), s.piece(p).nodes);
      EXPECT_EQ(whole.mechanism, rings == 1) << piece_label(s.piece(p));
    }
    EXPECT_GT(tetrahedra, 0);
    // Partial states: the pieces nearest a first piece, growing one at a time.
    for (const PieceId first : {PieceId{0}, static_cast<PieceId>(s.pieces().size() - 1)}) {
      const std::vector<PieceId> order = pieces_by_distance(s, first);
      std::vector<StrutId> installed;
      for (std::size_t k = 0; k < order.size(); ++k) {
        const Piece& piece = s.piece(order[k]);
        installed.insert(installed.end(), piece.struts.begin(), piece.struts.end());
        expect_matches_dense(s, costs, installed, s.piece(first).nodes,
                             std::to_string(rings) + "-ring, first " + piece_label(s.piece(first)) +
                                 ", " + std::to_string(k + 1) + " pieces");
      }
    }
  }
}

TEST(Stability, MatchesADenseSolveOnRandomStrutSets) {
  // Random strut subsets are mostly mechanisms, which is the point: both verdicts get exercised.
  const Structure s = generate::hexagon(2);
  const CostEvaluator costs(s, default_facility());
  std::mt19937 random(12345);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  int mechanisms = 0;
  int stiff = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double keep = 0.5 + 0.5 * uniform(random);
    std::vector<StrutId> installed;
    for (const StrutId id : s.strut_ids()) {
      if (uniform(random) < keep) installed.push_back(id);
    }
    const std::vector<NodeId>& fixed =
        s.piece(static_cast<PieceId>(random() % s.pieces().size())).nodes;
    expect_matches_dense(s, costs, installed, fixed, "trial " + std::to_string(trial));
    (costs.stability(installed, fixed).mechanism ? mechanisms : stiff) += 1;
  }
  EXPECT_GT(mechanisms, 10);
  EXPECT_GT(stiff, 10);
}

TEST(Stability, ConcurrentCallsAgreeWithSerialOnes) {
  const Structure s = generate::hexagon(2);
  const CostEvaluator costs(s, default_facility());
  std::vector<std::vector<StrutId>> states;
  const std::vector<PieceId> order = pieces_by_distance(s, 0);
  std::vector<StrutId> installed;
  for (const PieceId p : order) {
    installed.insert(installed.end(), s.piece(p).struts.begin(), s.piece(p).struts.end());
    states.push_back(installed);
  }
  const std::vector<NodeId>& fixed = s.piece(0).nodes;
  std::vector<StabilityResult> serial;
  for (const auto& state : states) {
    serial.push_back(costs.stability(state, fixed));
  }
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int round = 0; round < 20; ++round) {
        for (std::size_t k = 0; k < states.size(); ++k) {
          const std::size_t i = (k + static_cast<std::size_t>(t) * 7) % states.size();
          const StabilityResult r = costs.stability(states[i], fixed);
          if (r.mechanism != serial[i].mechanism || r.max_deflection != serial[i].max_deflection) {
            ++mismatches[t];
          }
        }
      }
    });
  }
  for (std::thread& thread : threads) {
    thread.join();
  }
  for (int t = 0; t < 4; ++t) {
    EXPECT_EQ(mismatches[t], 0) << "thread " << t;
  }
}

TEST(CostEvaluator, RejectsAnUnusableFacilityAndShares) {
  const Structure s = generate::hexagon(1);
  Facility broken = default_facility();
  broken.carriage.max_speed = 0.0;
  EXPECT_THROW(CostEvaluator(s, broken), std::invalid_argument);
  const CostEvaluator a(s, default_facility());
  const CostEvaluator b = a;  // copies share the precomputed data
  EXPECT_EQ(b.facility(), default_facility());
  EXPECT_EQ(b.structure().struts().size(), s.struts().size());
}

// ---------------------------------------------------------------------------------------------
// Cost expressions

CostVector weights(double rotation, double translation, double time, double energy,
                   double stability) {
  return {rotation, translation, time, energy, stability};
}

TEST(CostExpression, ValidExpressions) {
  CostWeights w = parse_cost_expression("rotation");
  EXPECT_EQ(w.weights, weights(1, 0, 0, 0, 0));
  EXPECT_EQ(w.expression, "rotation");
  EXPECT_TRUE(w.uses(CostTerm::Rotation));
  EXPECT_FALSE(w.uses(CostTerm::Time));

  w = parse_cost_expression("1*rotation+0.5*time");
  EXPECT_EQ(w.weights, weights(1, 0, 0.5, 0, 0));
  EXPECT_EQ(w.expression, "1*rotation+0.5*time");

  EXPECT_EQ(parse_cost_expression("2 * energy + stability").weights, weights(0, 0, 0, 2, 1));
  EXPECT_EQ(parse_cost_expression("time+translation").weights, weights(0, 1, 1, 0, 0));
  EXPECT_EQ(parse_cost_expression("  .5*translation\t").expression, ".5*translation");
  EXPECT_EQ(parse_cost_expression("1e-3*time + 2.5E1*energy").weights, weights(0, 0, 0.001, 25, 0));
  // A term listed twice is summed.
  EXPECT_EQ(parse_cost_expression("rotation + 2*rotation").weights, weights(3, 0, 0, 0, 0));
  // A zero weight is allowed beside a positive one, and the term is then unused.
  w = parse_cost_expression("0*time + rotation");
  EXPECT_FALSE(w.uses(CostTerm::Time));
  EXPECT_EQ(single_term_weights(CostTerm::Energy).weights, weights(0, 0, 0, 1, 0));
  EXPECT_EQ(single_term_weights(CostTerm::Energy).expression, "energy");
}

TEST(CostExpression, CombineSkipsUnusedTerms) {
  const CostWeights w = parse_cost_expression("1*rotation+0.5*time");
  const double infinity = std::numeric_limits<double>::infinity();
  EXPECT_DOUBLE_EQ(w.combine({120.0, 3.0, 40.0, 900.0, infinity}), 140.0);
  EXPECT_TRUE(std::isinf(parse_cost_expression("stability").combine({1, 1, 1, 1, infinity})));
}

std::string expression_error(std::string_view text) {
  try {
    parse_cost_expression(text);
  } catch (const CostExpressionError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(CostExpression, InvalidExpressionsNamePositionAndProblem) {
  const std::string terms = "(terms: rotation, translation, time, energy, stability)";
  EXPECT_EQ(expression_error("1*rotaton"),
            "cost expression \"1*rotaton\": at 3: unknown term \"rotaton\" " + terms);
  EXPECT_EQ(expression_error(""), "cost expression \"\": at 1: expected a term " + terms);
  EXPECT_EQ(expression_error("rotation+"),
            "cost expression \"rotation+\": at 10: expected a term after '+'");
  EXPECT_EQ(expression_error("-1*rotation"),
            "cost expression \"-1*rotation\": at 1: weights cannot be negative");
  EXPECT_EQ(expression_error("rotation - time"),
            "cost expression \"rotation - time\": at 10: unexpected '-': weights cannot be "
            "negative, join terms with '+'");
  EXPECT_EQ(expression_error("2 rotation"),
            "cost expression \"2 rotation\": at 3: expected '*' between the weight and the "
            "term's name");
  EXPECT_EQ(expression_error("2*"),
            "cost expression \"2*\": at 3: expected a term's name " + terms);
  EXPECT_EQ(expression_error("1e999*time"),
            "cost expression \"1e999*time\": at 1: weight 1e999 is not a finite number");
  EXPECT_EQ(expression_error("1.2.3*time"),
            "cost expression \"1.2.3*time\": at 1: \"1.2.3\" is not a number");
  EXPECT_EQ(expression_error("0*rotation"),
            "cost expression \"0*rotation\": at 1: every weight is zero: the cost would make "
            "every plan optimal");
  EXPECT_EQ(expression_error("rotation*2"),
            "cost expression \"rotation*2\": at 9: unexpected '*', expected '+' or the end");
  EXPECT_EQ(expression_error("inf*rotation"),
            "cost expression \"inf*rotation\": at 1: unknown term \"inf\" " + terms);
  try {
    parse_cost_expression("time+rotaton");
  } catch (const CostExpressionError& e) {
    EXPECT_EQ(e.position(), 6u);
  }
}

}  // namespace
}  // namespace trussplan
