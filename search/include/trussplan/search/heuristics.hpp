// Admissible lower bounds on the cost still to pay from a search node (state, pose of the last
// task), for A*.
//
// RemainingCostBound is a weighted sum of one bound per term; each never overestimates its
// term, so neither does the sum (the weights are non-negative). The bounds are admissible but
// not necessarily consistent, so A* re-opens a node reached again more cheaply.
//
// Why each bound never overestimates:
// - rotation: every remaining peripheral pentahedron P_m can only be approached from hour m+6
//   and every half-built octahedron P_m only completed from hour m+6, so the turntable must
//   still visit each of those headings. The bound is the shortest walk on the circle of six
//   headings, from the current one, that visits them all: the best of going a steps one way and
//   b the other, for every arc that covers them (cost min(2a+b, a+2b) times 60 degrees). A
//   travel limit only makes real turns longer.
// - translation: lab positions are points in the plane and translation is their L1 distance,
//   which obeys the triangle inequality; every remaining unit must still be visited at one of
//   its allowed poses, so the rest of the plan is at least the distance to the farthest such
//   unit's nearest pose. Better, for any two remaining units u and v the plan reaches one of them
//   first and then the other, so it is at least min(d(here, u), d(here, v)) + d(u, v), with d
//   between units the distance of their nearest poses over all directions (a lower bound of the
//   poses actually allowed); the bound is the larger of the two over all units and pairs.
//   While the rest of a plan only installs, a tetrahedron's nearest pose is taken over the
//   directions still clear: occupancy only grows, so a direction blocked now stays blocked.
//   Best, the rest of the plan is a path from here through an actual pose of every remaining
//   unit; keeping only the poses of a subset of the units shortens it (L1 distances obey the
//   triangle inequality), and the shortened path is a spanning tree of here and the subset
//   whose every edge is at least the units' distance d (or the distance from here). So the
//   weight of a minimum spanning tree over here and any subset of the remaining units, with
//   those distances, is a bound too; it is taken over the farthest units (a spanning tree over
//   more units can weigh less: the extra units act as Steiner points). Strongest, over all the
//   remaining units: the first leg of the rest is at least the nearest remaining unit, and the
//   rest of it a walk through every remaining unit, so at least a minimum spanning tree over
//   them (path_bound). Units whose poses meet at the same lab points (a unit's images under the
//   truss's rotations) are one node of that tree, and two nodes are as far apart as their
//   nearest points that a remaining unit may still use: a pentahedron or a half-built
//   octahedron its one direction, a tetrahedron its directions still clear. On the 3-ring
//   under translation this raised A*'s proven bound after 20 s from 14.9 to 19.4 m.
// - time: per axis, the trapezoidal move time t(d) is non-decreasing and subadditive
//   (t(d1 + d2) <= t(d1) + t(d2): concave with t(0) = 0), and per-axis distances obey the triangle
//   inequality, so the time of the max-of-axes move obeys it too: the farthest remaining unit's
//   nearest pose is again a bound. A step takes at least its turntable's time and at least its
//   linear axes' time, so the rest of the plan takes at least (the largest of):
//   - the cheapest set of turns that covers the rotation bound's walk (a turn of angle a covers
//     ceil(a / 60) of its sixths: tabulate_turns);
//   - the first leg plus a spanning tree over the remaining units, as for translation, each
//     edge the linear axes' time between the two groups' points (path_bound);
//   - installing only, the sum over the remaining units of the cheapest step into one of the
//     unit's poses from another unit's: every unit is entered by a step of its own, and the
//     step before a unit's task is another unit's (an octahedron's second half is installed
//     from its first half's pose, but only after that half, a task of the same unit).
//   The install time of the struts not yet present is paid exactly (each strut is installed
//   once, by a task that is not the first).
// - energy: per axis m * min(vmax^2, a * d) + friction * d is non-decreasing and subadditive in
//   the distance, so the sum over axes obeys the triangle inequality for a fixed turntable
//   inertia; the inertia only grows as struts are added, so evaluating with the current one is
//   a bound. Again the farthest remaining unit's nearest pose. A step's energy is its
//   turntable's plus its linear axes', so the rest is at least the cheapest turns covering the
//   rotation walk plus the first leg and spanning tree of the linear axes' energy; or a spanning
//   tree whose edges are the cheapest whole steps between two units; or, installing only, the
//   sum of the cheapest steps into each remaining unit. A step's energy is linear in the
//   inertia carried (energy0 + I * energy1, both parts non-negative), so the cheapest step is
//   tabulated at a few inertias and read at the greatest one at most the current inertia, which
//   every later step carries at least. Two more forms of that sum, each entry at least the
//   cheaper of its cheapest step with no turn and its cheapest turn:
//   - with the turns it must take: every heading still to visit is arrived at by a turn of its
//     own, so that many steps turn, each at least at the current inertia
//     (turning_entering_energy);
//   - with an inertia schedule: a plan's later steps carry more than the current inertia, at
//     least the whole truss's less what the tasks after them can still add, which is at most
//     their units' shares of the inertia (scheduled_entering_energy). Only a unit of the same
//     group (units the turntable turns onto one another) can be entered by a pure turn, so the
//     entries come in runs through one group each, and a run's first entry, from another
//     group, saves nothing. The inertia an entry carries is also at least the current one plus
//     what the entries before it add: each adds at least the shares of the struts its task
//     installs (least_addition).
//   On the 3-ring at 60 s these raised A*'s proven bound from 5,270 to 5,916 J, the runs to
//   6,080 J and the inertia the entries add to 6,430 J.
// - stability: 0 (a deflection is never negative).
// - a weighted sum of two or more motion terms: installing only, every remaining unit is entered
//   by a step of its own from another unit's pose (as for time), and that step costs, in the
//   weighted sum, at least the cheapest weighted step into the unit (its energy at rest: energy
//   only grows with the inertia). The terms' own bounds may count such entries free, a pure turn
//   translating nothing and a step at one heading turning nothing; priced whole, no entry is
//   free. So the rest costs at least the sum of the entries plus the weighted install time, and
//   the larger of that and the weighted sum of the terms' bounds is taken. On the 3-ring under
//   0.0324 rotation + translation (a supported Pareto front's segment) it raised A*'s proven
//   bound after 60 s from 56.7 to 98.5.
//
// Plans that take pieces off (repair.hpp) use the same bounds over the units they must still
// visit. A unit with anything installed must be visited to remove it: a pentahedron P_m and a
// half octahedron P_m only from hour m+6 (a removal is approached as the installation it
// reverses), a tetrahedron or a full octahedron from any hour. A unit not complete in a state
// is still incomplete after any removals, so a plan that ends complete must visit it as the
// assembly bound says (a half octahedron P_m from hour m+6 whether it is completed or removed).
// Removals make the structure lighter, so the energy bound then uses no structure inertia.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <functional>
#include <limits>
#include <span>
#include <thread>
#include <utility>
#include <vector>

#include "trussplan/costs/cost_model.hpp"
#include "trussplan/costs/motion_costs.hpp"
#include "trussplan/search/rules.hpp"

namespace trussplan {

template <int W>
class RemainingCostBound {
 public:
  /// `threads` share the pass over every pair of poses that builds the motion tables.
  RemainingCostBound(const RuleTables<W>& rules, const CostEvaluator& costs,
                     const CostWeights& weights, int threads = 1)
      : rules_(rules), costs_(costs), motion_(costs.motion_costs()), weights_(weights) {
    const Structure& s = rules.structure();
    units_ = s.units().size();
    poses_ = units_ * 6;
    for (int h0 = 0; h0 < 6; ++h0) {
      for (unsigned mask = 0; mask < 64; ++mask)
        rotation_table_[h0][mask] = circle_walk(h0, mask);
    }
    install_per_strut_ = costs.install_time(1);
    tetrahedron_blocked_.assign(poses_, Bits<W>{});
    for (const TaskRule<W>& r : rules.rules()) {
      if (r.role != TaskRole::Tetrahedron) continue;
      for (int d = 0; d < r.direction_count; ++d) {
        tetrahedron_blocked_[static_cast<std::size_t>(r.unit) * 6 +
                             static_cast<std::size_t>(
                                 r.directions[static_cast<std::size_t>(d)].index())] =
            r.blocked[static_cast<std::size_t>(d)];
      }
    }
    // The directions any task of each unit may use: a pentahedron has one.
    std::vector<char> usable(poses_, 0);
    for (const TaskRule<W>& r : rules.rules()) {
      for (int d = 0; d < r.direction_count; ++d)
        usable[static_cast<std::size_t>(r.unit) * 6 +
               static_cast<std::size_t>(r.directions[static_cast<std::size_t>(d)].index())] = 1;
    }
    // Rotation alone reads none of the motion tables, nor the shared rows behind them.
    if (reads_step_rows(weights_)) tabulate_motion(usable, static_cast<std::size_t>(threads));
  }

  /// Which units the rest of a plan must visit: those not complete (an assembly), those with
  /// anything installed (a disassembly), or both (a plan that removes and installs).
  enum class Visits : std::uint8_t { Incomplete, Installed, Both };

  /// The bytes its tables over pairs of poses and units hold.
  std::size_t table_bytes() const {
    std::size_t doubles = 0;
    for (const auto* v :
         {&nearest_translation_, &nearest_time_, &nearest_moving_energy_, &unit_distance_,
          &unit_time_, &unit_energy_, &entry_energy_, &entry_mixed_})
      doubles += v->capacity();
    return doubles * sizeof(double);
  }

  /// A lower bound on the cost of completing `s` after a task at `pose` (-1: nothing done yet,
  /// bound 0), with turntable inertia `inertia` of the structure in `s` and `missing_struts`
  /// struts not yet installed.
  double lower_bound(const Bits<W>& s, int pose, double inertia, int missing_struts) const {
    return bound(s, pose, inertia, missing_struts, Visits::Incomplete, {}, true);
  }

  /// The same for a plan whose rest visits `visits` of `s`'s units and the installed units
  /// `also_removed` (pieces it must still take off); `struts_to_move` struts are still to be
  /// installed or removed. With removals, pass inertia 0.
  double lower_bound(const Bits<W>& s, int pose, double inertia, int struts_to_move, Visits visits,
                     std::span<const UnitId> also_removed = {}) const {
    return bound(s, pose, inertia, struts_to_move, visits, also_removed, false);
  }

 private:
  /// `installs_only`: the rest of the plan only installs, so occupancy only grows and a
  /// tetrahedron's blocked directions stay blocked.
  double bound(const Bits<W>& s, int pose, double inertia, int struts_to_move, Visits visits,
               std::span<const UnitId> also_removed, bool installs_only) const {
    if (pose < 0) return 0.0;
    const Structure& st = rules_.structure();
    unsigned headings = 0;
    double translation = 0.0;
    double time = 0.0;
    double energy = 0.0;
    const bool need_motion = reads_step_rows(weights_);
    // Of each remaining unit (the first remaining_count entries, left unset beyond: zeroing
    // them was a tenth of a bound's time): its id, translation from here, the directions it may
    // still use, the least motion time and the least energy from here.
    std::array<std::uint16_t, 256> remaining;
    std::array<double, 256> near;
    std::array<std::uint8_t, 256> directions;
    std::array<double, 256> near_time;
    std::array<double, 256> near_energy;
    std::size_t remaining_count = 0;
    // Installing only, every remaining unit is entered by a step of its own from another unit's
    // pose (a first half's task stands between its octahedron's two steps): these sum the
    // cheapest such steps.
    double entering_time = 0.0;
    double entering_energy = 0.0;
    double entering_mixed = 0.0;
    const bool mixed = !entry_mixed_.empty();
    const bool entering_counts =
        weights_.uses(CostTerm::Time) || weights_.uses(CostTerm::Energy) || mixed;
    const double* entries = weights_.uses(CostTerm::Energy)
                                ? &entry_energy_[inertia_step(inertia) * (poses_ + units_)]
                                : nullptr;
    // What the entries' bounds with turns and with an inertia schedule read (installing only).
    Entries entries_left;
    for (std::size_t u = 0; u < units_; ++u) {
      const Unit& unit = st.units()[u];
      const int offset = rules_.layout().offset(static_cast<UnitId>(u));
      int fixed_direction = -1;  // -1: any direction may still serve this unit
      if (unit.kind == UnitKind::Octahedron) {
        const unsigned code = s.field6(offset);
        const bool visit = visits == Visits::Both ||
                           (visits == Visits::Incomplete ? code != 63u : code != 0u) ||
                           listed(also_removed, u);
        if (!visit) continue;
        if (code != 0 && code != 63u) fixed_direction = (kApexSlotOfHalfCode[code] + 3) % 6;
      } else {
        const bool installed = s.test(offset);
        const bool visit = visits == Visits::Both ||
                           (visits == Visits::Incomplete ? !installed : installed) ||
                           listed(also_removed, u);
        if (!visit) continue;
        if (unit.kind == UnitKind::Pentahedron) fixed_direction = unit.apex.opposite().index();
      }
      if (fixed_direction >= 0) headings |= 1u << fixed_direction;
      if (!need_motion) continue;
      const std::size_t from = static_cast<std::size_t>(pose);
      const MotionCosts::Row steps = motion_.from(from);
      if (installs_only && entering_counts) {
        const std::size_t q = fixed_direction >= 0
                                  ? u * 6 + static_cast<std::size_t>(fixed_direction)
                                  : poses_ + u;  // the unit's cheapest entry over its poses
        // The robot may stand at one of the unit's poses already (a second half is installed
        // from its first half's; a rebuild may start where a removal ended): then it may cost
        // nothing.
        if (from / 6 != u) {
          entering_time += entry_time_[q];
          if (mixed) entering_mixed += entry_mixed_[q];
          if (entries != nullptr) {
            entering_energy += entries[q];
            if (entries_left.complete) {
              const unsigned value = unit.kind == UnitKind::Octahedron ? s.field6(offset) : 0u;
              entries_left.add_entry(q, least_addition(s, u, value));
            }
          }
        }
        if (entries != nullptr) {
          entries_left.add_unit(unit_inertia_[u],
                                unit.kind == UnitKind::Octahedron && s.field6(offset) == 0 ? 2 : 1);
        }
      }
      if (fixed_direction >= 0) {
        const std::size_t q = u * 6 + static_cast<std::size_t>(fixed_direction);
        const MotionStep step = steps[q];
        const bool ok = motion_.reachable(q);
        translation = std::max(translation, ok ? step.translation : kInf);
        time = std::max(time, ok ? step.time : kInf);
        energy = std::max(energy, ok ? step_energy(step, inertia) : kInf);
        if (ok && remaining_count < remaining.size()) {
          remaining[remaining_count] = static_cast<std::uint16_t>(u);
          directions[remaining_count] = static_cast<std::uint8_t>(1u << fixed_direction);
          near_time[remaining_count] = step.time;
          near_energy[remaining_count] = step_energy(step, inertia);
          near[remaining_count++] = step.translation;
        }
        continue;
      }
      // A tetrahedron not yet installed will be approached from a direction clear now: occupancy
      // only grows, so a blocked direction stays blocked.
      double near_u = nearest_translation_.empty() ? 0.0 : nearest_translation_[from * units_ + u];
      unsigned open = usable_directions_[u];
      if (installs_only && unit.is_tetrahedron() && !s.test(offset)) {
        near_u = kInf;
        open = 0;
        for (int d = 0; d < 6; ++d) {
          const std::size_t q = u * 6 + static_cast<std::size_t>(d);
          if (motion_.reachable(q) && !s.intersects(tetrahedron_blocked_[q])) {
            near_u = std::min(near_u, steps.translation(q));
            open |= 1u << d;
          }
        }
        open &= usable_directions_[u];
      }
      translation = std::max(translation, near_u);
      const std::size_t listed_at = remaining_count;  // remaining.size(): not listed
      if (remaining_count < remaining.size()) {
        remaining[remaining_count] = static_cast<std::uint16_t>(u);
        directions[remaining_count] = static_cast<std::uint8_t>(open);
        near_time[remaining_count] = nearest_time_.empty() ? 0.0 : nearest_time_[from * units_ + u];
        near[remaining_count++] = near_u;
      }
      if (!nearest_time_.empty()) time = std::max(time, nearest_time_[from * units_ + u]);
      if (!weights_.uses(CostTerm::Energy)) continue;
      double best_e = kInf;
      for (std::size_t q = u * 6; q < u * 6 + 6; ++q) {
        if (motion_.reachable(q)) best_e = std::min(best_e, step_energy(steps[q], inertia));
      }
      energy = std::max(energy, best_e);
      if (listed_at < remaining.size()) near_energy[listed_at] = best_e;
    }
    if (need_motion) {
      // The first leg of a path through the listed units: at least the least of `cost` to one.
      const auto first_leg = [&](auto&& cost) {
        double least = remaining_count == 0 ? 0.0 : kInf;
        for (std::size_t k = 0; k < remaining_count; ++k)
          least = std::min(least, cost(k));
        return least;
      };
      const std::size_t from = static_cast<std::size_t>(pose);
      const GroupPoints groups = group_points(remaining, directions, remaining_count);
      const std::size_t sixths = std::min<std::size_t>(
          static_cast<std::size_t>(std::lround(rotation_table_[pose % 6][headings] / 60.0)),
          kSixths - 1);
      if (weights_.uses(CostTerm::Time)) {
        const double tree = prim(near_time, remaining_count, [&](std::size_t a, std::size_t b) {
          return unit_time_[remaining[a] * units_ + remaining[b]];
        });
        const double first = first_leg([&](std::size_t k) { return near_time[k]; });
        time = std::max({time, turning_time_[sixths], entering_time, tree,
                         path_bound(Metric::Time, first, groups)});
      }
      if (weights_.uses(CostTerm::Energy)) {
        const double* step =
            unit_energy_.empty() ? nullptr : &unit_energy_[inertia_step(inertia) * units_ * units_];
        const double tree =
            step == nullptr ? 0.0
                            : prim(near_energy, remaining_count, [&](std::size_t a, std::size_t b) {
                                return step[remaining[a] * units_ + remaining[b]];
                              });
        const double first = first_leg(
            [&](std::size_t k) { return nearest_moving_energy_[from * units_ + remaining[k]]; });
        if (installs_only) {
          // Each heading still to visit other than this one is arrived at by a turn of its own.
          const auto turns =
              static_cast<std::size_t>(std::popcount(headings & ~(1u << (pose % 6))));
          entering_energy =
              std::max({entering_energy, turning_entering_energy(entries_left, turns, inertia),
                        scheduled_entering_energy(entries_left, inertia, group_of_[from / 6])});
        }
        energy =
            std::max({energy, entering_energy, tree,
                      turning_energy(sixths, inertia) + path_bound(Metric::Energy, first, groups)});
      }
      if (weights_.uses(CostTerm::Translation)) {
        const double first = first_leg([&](std::size_t k) { return near[k]; });
        translation = std::max(translation, path_bound(Metric::Translation, first, groups));
      }
    }
    // Two remaining units u, v: whichever comes first is reached from here, then the other from
    // it, so the rest is at least min(d(here, u), d(here, v)) + d(u, v).
    // Any set of pairs gives a bound; the pairs among the kPairUnits farthest units give nearly
    // all of it at a fraction of the cost of every pair.
    if (weights_.uses(CostTerm::Translation)) {
      if (remaining_count > kPairUnits) {
        // The kPairUnits farthest by insertion into a short list, farthest first: a few dozen
        // units, so cheaper than a general partial sort.
        std::array<std::uint16_t, kPairUnits> top_units{};
        std::array<double, kPairUnits> top_near{};
        std::size_t kept = 0;
        for (std::size_t k = 0; k < remaining_count; ++k) {
          if (kept == kPairUnits && near[k] <= top_near[kPairUnits - 1]) continue;
          std::size_t at = kept < kPairUnits ? kept++ : kPairUnits - 1;
          for (; at > 0 && top_near[at - 1] < near[k]; --at) {
            top_near[at] = top_near[at - 1];
            top_units[at] = top_units[at - 1];
          }
          top_near[at] = near[k];
          top_units[at] = remaining[k];
        }
        std::copy(top_units.begin(), top_units.end(), remaining.begin());
        std::copy(top_near.begin(), top_near.end(), near.begin());
        remaining_count = kPairUnits;
      }
      for (std::size_t a = 0; a < remaining_count; ++a) {
        for (std::size_t b = a + 1; b < remaining_count; ++b) {
          const double pair =
              std::min(near[a], near[b]) + unit_distance_[remaining[a] * units_ + remaining[b]];
          translation = std::max(translation, pair);
        }
      }
      translation = std::max(translation, spanning_tree(remaining, near, remaining_count));
    }
    CostVector bound{};
    bound[index_of(CostTerm::Rotation)] = rotation_table_[pose % 6][headings];
    bound[index_of(CostTerm::Translation)] = translation;
    bound[index_of(CostTerm::Time)] = time + install_per_strut_ * struts_to_move;
    bound[index_of(CostTerm::Energy)] = energy;
    bound[index_of(CostTerm::Stability)] = 0.0;
    const double terms = weights_.combine(bound);
    if (!mixed || !installs_only) return terms;
    // Each remaining unit's entry is a step of its own, whose weighted terms together cost at
    // least the cheapest such step: where the weights mix terms, no step is free in all of them
    // (a pure turn costs rotation, a step with no turn translation), which the sum of the terms'
    // bounds cannot see.
    return std::max(terms, entering_mixed + weights_.weights[index_of(CostTerm::Time)] *
                                                install_per_strut_ * struts_to_move);
  }

  /// Two or more of the motion terms weighed: each step's cheapest entry is then priced whole.
  static bool mixes_motion_terms(const CostWeights& w) {
    int used = 0;
    for (CostTerm t : {CostTerm::Rotation, CostTerm::Translation, CostTerm::Time, CostTerm::Energy})
      used += w.uses(t) ? 1 : 0;
    return used >= 2;
  }

  /// A step's weighted motion terms, its energy at rest (it only grows with the inertia
  /// carried). `step` holds the terms the weights read (tabulate_motion).
  double weighted_motion(std::size_t p, std::size_t q, const MotionStep& step) const {
    const double w = weights_.weights[index_of(CostTerm::Rotation)];
    return weighted_motion_at_rest(weights_.weights, w != 0.0 ? w * motion_.rotation(p, q) : 0.0,
                                   step);
  }

  /// The translation, time and energy tables of the bound (`usable`: some task is done from the
  /// pose), in one pass over the pairs of poses. Each step is computed where it is read
  /// (MotionCosts::compute) rather than read from the shared rows: filling those for every pose
  /// would keep 32 bytes a pair (870 MB on the 10-ring), where a search reads the rows of the
  /// poses it visits. Only the terms the weighted ones read are computed: translation alone,
  /// or with time (a step's energy costs as much again). `threads` share the pass (13 s of the
  /// 18-ring's tables under time on one core).
  void tabulate_motion(const std::vector<char>& usable, std::size_t threads) {
    // The nearest poses of two units, over every usable reachable direction of each, and the
    // cheapest step between them in time and in energy. A step's energy grows with the inertia
    // I of the structure carried (energy0 + I * energy1), so the cheapest step between two units
    // is taken at each of kInertiaSteps inertias from none to the whole truss's; a bound at
    // inertia I reads the greatest of them at most I (energy only grows with I). Taking the two
    // parts' least separately let a turn's small energy at rest and a same-heading step's zero
    // turn meet in one step that no pair of poses offers.
    //
    // Each table is kept only where a weighted term reads it: from each pose to each unit they
    // are 8 bytes a pair (393 MB each on the 18-ring), and the energy between units at each
    // inertia 256 bytes a pair of units, so that spanning tree is left out past kEnergyTreeUnits
    // units (2.1 GB and half the tables' time on the 18-ring).
    const bool translation = weights_.uses(CostTerm::Translation);
    const bool time = weights_.uses(CostTerm::Time);
    const bool energy = weights_.uses(CostTerm::Energy);
    const bool energy_tree = energy && units_ <= kEnergyTreeUnits;
    unit_distance_.assign(units_ * units_, kInf);
    if (time) unit_time_.assign(units_ * units_, kInf);
    if (energy) {
      whole_inertia_ = costs_.structure_inertia(rules_.structure().strut_ids());
      inertia_step_ = whole_inertia_ / (kInertiaSteps - 1);
      if (energy_tree) unit_energy_.assign(kInertiaSteps * units_ * units_, kInf);
      share_inertia_by_unit();
      entry_level_.assign(poses_ + units_, kInf);
      entry_turning_.assign(poses_ + units_, kInf);
    }
    // The nearest pose of each unit from each pose, over every reachable direction.
    if (translation) nearest_translation_.assign(poses_ * units_, kInf);
    if (time) nearest_time_.assign(poses_ * units_, kInf);
    if (energy) nearest_moving_energy_.assign(poses_ * units_, kInf);
    // The cheapest step into each pose from another unit's (entry_time_[p]), then into each
    // unit (entry_time_[poses_ + u]); in energy at each tabulated inertia, as between units.
    entry_time_.assign(poses_ + units_, kInf);
    if (energy) entry_energy_.assign(kInertiaSteps * (poses_ + units_), kInf);
    if (mixes_motion_terms(weights_)) entry_mixed_.assign(poses_ + units_, kInf);
    const bool mixed = !entry_mixed_.empty();
    // The poses p are split among the threads by whole units: each writes its own rows of the
    // tables by p and by p's unit, and keeps its own least entries into every pose, merged after.
    const std::size_t parts = std::clamp<std::size_t>(threads, 1, units_ == 0 ? 1 : units_);
    std::vector<EntryMinima> minima(parts);
    minima[0].take(*this, energy);
    for (std::size_t k = 1; k < parts; ++k)
      minima[k] = minima[0];
    const auto pass = [&](std::size_t part) {
      EntryMinima& e = minima[part];
      const std::size_t end = units_ * (part + 1) / parts * 6;
      for (std::size_t p = units_ * part / parts * 6; p < end; ++p) {
        const bool from_usable = motion_.reachable(p) && usable[p];
        for (std::size_t q = 0; q < poses_; ++q) {
          if (!motion_.reachable(q)) continue;
          MotionStep step{motion_.translation(p, q), 0.0, 0.0, 0.0};
          if (energy) {
            step = motion_.compute(p, q);
          } else if (time) {
            step.time = motion_.time(p, q);
          }
          const std::size_t nearest_at = p * units_ + q / 6;
          if (translation) {
            nearest_translation_[nearest_at] =
                std::min(nearest_translation_[nearest_at], step.translation);
          }
          if (time) nearest_time_[nearest_at] = std::min(nearest_time_[nearest_at], step.time);
          if (energy) {
            nearest_moving_energy_[nearest_at] =
                std::min(nearest_moving_energy_[nearest_at], moving_cost(Metric::Energy, p, q));
          }
          if (motion_.reachable(p) && p / 6 != q / 6) {
            // The step from p into q, which costs what the step from q into p does
            // (motion_costs.hpp).
            e.time[q] = std::min(e.time[q], step.time);
            if (mixed) e.mixed[q] = std::min(e.mixed[q], weighted_motion(p, q, step));
            if (energy) {
              const std::size_t by_direction = q * 6 + p % 6;
              e.at_rest[by_direction] = std::min(e.at_rest[by_direction], step.energy_at_rest);
              e.slope[by_direction] = std::min(e.slope[by_direction], step.energy_per_inertia);
            }
            if (energy && step.energy_per_inertia > 0.0) {
              e.turning[q] = std::min(e.turning[q], step.energy_at_rest);
              e.turn_slope = std::min(e.turn_slope, step.energy_per_inertia);
            } else if (energy) {
              e.level[q] = std::min(e.level[q], step.energy_at_rest);
            }
          }
          if (!from_usable || !usable[q]) continue;
          const std::size_t units_at = (p / 6) * units_ + q / 6;
          unit_distance_[units_at] = std::min(unit_distance_[units_at], step.translation);
          if (time) unit_time_[units_at] = std::min(unit_time_[units_at], step.time);
          for (std::size_t k = 0; energy_tree && k < kInertiaSteps; ++k) {
            double& least = unit_energy_[k * units_ * units_ + units_at];
            least = std::min(least, step_energy(step, tabulated_inertia(k)));
          }
        }
      }
    };
    {
      std::vector<std::jthread> helpers;
      for (std::size_t k = 1; k < parts; ++k)
        helpers.emplace_back(pass, k);
      pass(0);
    }
    for (std::size_t k = 1; k < parts; ++k)
      minima[0].merge(minima[k]);
    minima[0].give(*this);
    // A step's energy at inertia I is a + I b, and its b (the turn's share) depends on its two
    // directions alone: so into pose q the least at each tabulated inertia is the least over the
    // directions d of p of (least a) + I (least b), taken over the steps from d. Up to rounding
    // it is the least over every step; it is never more. One pass over the pairs keeps two
    // minima a pair instead of kInertiaSteps (15 s of the 18-ring's 18 s of energy tables).
    for (std::size_t q = 0; energy && q < poses_; ++q) {
      for (std::size_t d = 0; d < 6; ++d) {
        const double a = minima[0].at_rest[q * 6 + d];
        const double b = minima[0].slope[q * 6 + d];
        if (!(a < kInf)) continue;
        for (std::size_t k = 0; k < kInertiaSteps; ++k) {
          double& least = entry_energy_[k * (poses_ + units_) + q];
          least = std::min(least, a + tabulated_inertia(k) * b);
        }
      }
    }
    for (std::size_t q = 0; q < poses_; ++q) {
      const std::size_t unit = poses_ + q / 6;
      entry_time_[unit] = std::min(entry_time_[unit], entry_time_[q]);
      if (mixed) entry_mixed_[unit] = std::min(entry_mixed_[unit], entry_mixed_[q]);
      for (std::size_t k = 0; energy && k < kInertiaSteps; ++k) {
        double* entries = &entry_energy_[k * (poses_ + units_)];
        entries[unit] = std::min(entries[unit], entries[q]);
      }
      if (energy) {
        entry_level_[unit] = std::min(entry_level_[unit], entry_level_[q]);
        entry_turning_[unit] = std::min(entry_turning_[unit], entry_turning_[q]);
      }
    }
    if (!std::isfinite(entry_turn_slope_)) entry_turn_slope_ = 0.0;  // no step turns
    group_units(usable);
    // Past kEnergyTreeUnits units the entries' bounds serve only the last 256 units, which
    // would not repay another pass over every pair of poses (4.6 s on the 18-ring).
    if (energy_tree) tabulate_steps_from_other_groups();
    usable_directions_.assign(units_, 0);
    for (std::size_t p = 0; p < poses_; ++p) {
      if (usable[p] && motion_.reachable(p)) usable_directions_[p / 6] |= 1u << (p % 6);
    }
    tabulate_turns();
  }

  static constexpr double kInf = std::numeric_limits<double>::infinity();

  /// The least steps into each pose (then unit) that one thread of tabulate_motion has seen.
  /// With energy, also the least energy at rest and per inertia of the steps into each pose from
  /// each direction (by pose * 6 + direction).
  struct EntryMinima {
    std::vector<double> time, mixed, level, turning, at_rest, slope;
    double turn_slope = kInf;

    void take(RemainingCostBound& b, bool energy) {
      time = std::move(b.entry_time_);
      mixed = std::move(b.entry_mixed_);
      level = std::move(b.entry_level_);
      turning = std::move(b.entry_turning_);
      turn_slope = b.entry_turn_slope_;
      if (energy) {
        at_rest.assign(b.poses_ * 6, kInf);
        slope.assign(b.poses_ * 6, kInf);
      }
    }
    void give(RemainingCostBound& b) {
      b.entry_time_ = std::move(time);
      b.entry_mixed_ = std::move(mixed);
      b.entry_level_ = std::move(level);
      b.entry_turning_ = std::move(turning);
      b.entry_turn_slope_ = turn_slope;
    }
    void merge(const EntryMinima& o) {
      for (auto [mine, theirs] : {std::pair{&time, &o.time}, std::pair{&mixed, &o.mixed},
                                  std::pair{&level, &o.level}, std::pair{&turning, &o.turning},
                                  std::pair{&at_rest, &o.at_rest}, std::pair{&slope, &o.slope}}) {
        for (std::size_t k = 0; k < mine->size(); ++k)
          (*mine)[k] = std::min((*mine)[k], (*theirs)[k]);
      }
      turn_slope = std::min(turn_slope, o.turn_slope);
    }
  };

  /// entry_turning_out_: the least energy at rest of a turning step into each pose, then each
  /// unit, from a pose of a unit in another group (group_units); put_off_half_step_: the least
  /// energy of any step into an octahedron's pose from another group's.
  void tabulate_steps_from_other_groups() {
    const Structure& st = rules_.structure();
    entry_turning_out_.assign(poses_ + units_, kInf);
    put_off_half_step_ = kInf;
    for (std::size_t p = 0; p < poses_; ++p) {
      if (!motion_.reachable(p)) continue;
      for (std::size_t q = 0; q < poses_; ++q) {
        if (!motion_.reachable(q) || group_of_[p / 6] == group_of_[q / 6]) continue;
        const MotionStep step = motion_.compute(p, q);
        if (step.energy_per_inertia > 0.0)
          entry_turning_out_[q] = std::min(entry_turning_out_[q], step.energy_at_rest);
        if (st.units()[q / 6].kind == UnitKind::Octahedron)
          put_off_half_step_ = std::min(put_off_half_step_, step.energy_at_rest);
      }
    }
    for (std::size_t q = 0; q < poses_; ++q) {
      const std::size_t unit = poses_ + q / 6;
      entry_turning_out_[unit] = std::min(entry_turning_out_[unit], entry_turning_out_[q]);
    }
  }

  /// What the entries' bounds with turns and with an inertia schedule read of a node: the
  /// targets still to be entered (the entry tables' indices), each remaining unit's share of
  /// the inertia, and the tasks still to do. Past 256 remaining units it is not kept
  /// (`complete` false).
  struct Entries {
    std::array<std::uint32_t, 256> targets;
    std::array<double, 256> additions;  // [entry]: the least inertia its unit's task adds
    std::array<double, 256> unit_inertias;
    std::size_t entered = 0, units = 0, tasks = 0;
    bool complete = true;
    void add_entry(std::size_t target, double addition) {
      if (entered == targets.size()) {
        complete = false;
        return;
      }
      additions[entered] = addition;
      targets[entered++] = static_cast<std::uint32_t>(target);
    }
    void add_unit(double unit_inertia, std::size_t unit_tasks) {
      tasks += unit_tasks;
      if (units == unit_inertias.size()) {
        complete = false;
        return;
      }
      unit_inertias[units++] = unit_inertia;
    }
  };

  /// The entries' sum with the turns it must take: each heading still to visit other than the
  /// current one is arrived at by a turn of its own, `turns` turning steps at least. An entry
  /// into t costs at least A'_t = min(A_t, B_t + c * I) at the current inertia I (A_t, B_t, c
  /// as below), and at least B_t + c * I = A'_t + max(0, B_t + c * I - A_t) if it turns; a
  /// turning step that enters no unit costs at least the cheapest turn at I. So the rest costs
  /// at least the sum of the A'_t plus, for the `turns` cheapest, the least of the two extras.
  double turning_entering_energy(const Entries& entries, std::size_t turns, double inertia) const {
    if (!entries.complete) return 0.0;
    double cheapest_turn = kInf;
    for (const Turn& t : turns_) {
      if (std::isfinite(t.energy0))
        cheapest_turn = std::min(cheapest_turn, t.energy0 + inertia * t.energy1);
    }
    std::array<double, 256> extras;
    double sum = 0.0;
    for (std::size_t k = 0; k < entries.entered; ++k) {
      const std::size_t t = entries.targets[k];
      const double turning = entry_turning_[t] + entry_turn_slope_ * inertia;
      sum += std::min(entry_level_[t], turning);
      extras[k] = std::min(cheapest_turn, std::max(0.0, turning - entry_level_[t]));
    }
    if (!std::isfinite(sum)) return sum;
    const std::size_t from_entries = std::min(turns, entries.entered);
    std::partial_sort(extras.begin(), extras.begin() + static_cast<std::ptrdiff_t>(from_entries),
                      extras.begin() + static_cast<std::ptrdiff_t>(entries.entered));
    for (std::size_t k = 0; k < from_entries; ++k)
      sum += extras[k];
    return sum + static_cast<double>(turns - from_entries) * cheapest_turn;
  }

  /// The entries' sum again, each at an inertia it must carry at least, rather than all at the
  /// current one. The j-th of the n tasks still to do carries the whole truss's inertia less
  /// what tasks j..n add, and those n - j + 1 tasks touch as many units at most: so at least the
  /// whole inertia less the n - j + 1 largest remaining unit inertias, and at least the current
  /// inertia. The k-th entry is at least the k-th task. It also carries what the k - 1 entries
  /// before it add, each at least its least_addition: so at least the current inertia plus the
  /// k - 1 smallest of those. An entry into target t costs at least
  /// min(A_t, B_t + c * I) at inertia I (A_t its cheapest step with no turn, B_t the cheapest
  /// turning step's energy at rest, c the least energy per inertia of any turn), that is
  /// A_t - max(0, D_t - c * I) with D_t = A_t - B_t. The entries take distinct slots; over the
  /// slots' least inertias L_1 <= L_2 <= ..., the assignment that saves most pairs the largest
  /// D with the smallest L (max(0, x) is convex, so sum max(0, D - c * L) is largest paired in
  /// order), and that assignment's cost is below every real one. Sorts `entries`' unit
  /// inertias and additions.
  ///
  /// Only an entry from a unit of the same group (group_units: units the turntable turns onto
  /// one another) can be a pure turn, and a plan runs through a group's units in turn before it
  /// steps to another group, so not every early slot can save. The tasks come in runs within
  /// one group: the first run continues the group of the pose here (at most its h entries), and
  /// every later run holds at most R entries, R the most any group has, and begins with a step
  /// from another group's unit. That step is an entry or an octahedron's second half put off
  /// after its first, which the entries do not count and which costs at least S. An entry from
  /// another group costs at least min(E_t, F_t + c * I), E_t its cheapest step with no turn and
  /// F_t its cheapest turning step from another group at rest: A_t plus at least
  /// x(I) = max(0, min over the entries of min(E_t - A_t, F_t - A_t + c * I)), and it saves
  /// nothing where no F_t is below its A_t. Where S is at least the largest saving plus x, a
  /// plan costs least with the runs begun by entries, as late as they can be: slots h + 1,
  /// h + 1 + R, ... cost x more and save nothing, and the others pair with the largest savings.
  double scheduled_entering_energy(Entries& entries, double inertia, std::size_t here_group) const {
    if (!entries.complete || entries.entered == 0) return 0.0;
    const std::size_t n = entries.entered;
    std::array<double, 256> savings;  // D_t of each entry
    std::array<std::uint16_t, 256> groups;
    double level_sum = 0.0;
    double largest_saving = -kInf;
    // Some entry from another group's unit saves at rest (or the steps from other groups were
    // not tabulated).
    bool outside_saves = entry_turning_out_.empty();
    double level_extra = kInf, turning_extra = kInf;  // x(I) = max(0, min(these, this + c * I))
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t t = entries.targets[k];
      const double turning = entry_turning_[t];
      // With no step at one level, every entry turns: A_t stands at the dearest turn.
      const double level = std::min(entry_level_[t], turning + entry_turn_slope_ * whole_inertia_);
      if (!std::isfinite(level)) return kInf;
      level_sum += level;
      savings[k] = level - turning;  // -inf: no turning step, nothing saved
      largest_saving = std::max(largest_saving, savings[k]);
      groups[k] = group_of_target(t);
      if (outside_saves) continue;
      outside_saves = level > entry_turning_out_[t];
      level_extra = std::min(level_extra, entry_level_[t] - level);
      turning_extra = std::min(turning_extra, entry_turning_out_[t] - level);
    }
    const auto outside_extra = [&](double least) {
      return std::max(0.0, std::min(level_extra, turning_extra + entry_turn_slope_ * least));
    };
    // h and R; or no run breaks.
    std::size_t here_run = n, longest_run = n;
    if (!outside_saves && put_off_half_step_ >= largest_saving + outside_extra(whole_inertia_)) {
      std::sort(groups.begin(), groups.begin() + static_cast<std::ptrdiff_t>(n));
      here_run = 0;
      longest_run = 0;
      for (std::size_t first = 0, end = 0; first < n; first = end) {
        while (end < n && groups[end] == groups[first])
          ++end;
        if (groups[first] == here_group) here_run = end - first;
        longest_run = std::max(longest_run, end - first);
      }
    }
    std::sort(savings.begin(), savings.begin() + static_cast<std::ptrdiff_t>(n), std::greater<>());
    std::sort(entries.unit_inertias.begin(),
              entries.unit_inertias.begin() + static_cast<std::ptrdiff_t>(entries.units),
              std::greater<>());
    std::sort(entries.additions.begin(),
              entries.additions.begin() + static_cast<std::ptrdiff_t>(n));
    // The last m tasks add at most the m largest unit inertias (largest[m - 1], summed).
    std::array<double, 257> largest;
    largest[0] = 0.0;
    for (std::size_t k = 0; k < entries.units; ++k)
      largest[k + 1] = largest[k] + entries.unit_inertias[k];
    double saved = 0.0;
    double added = 0.0;  // by the entries before the k-th, at least
    for (std::size_t k = 0, next = 0; k < n; added += entries.additions[k++]) {
      const std::size_t later_tasks = std::min(entries.tasks - k, entries.units);
      // A margin for the rounding of the sums: the least inertia must not come out above.
      const double least = std::max(inertia + added * (1.0 - 1e-9),
                                    (whole_inertia_ - largest[later_tasks]) * (1.0 - 1e-9));
      if (k >= here_run && (k - here_run) % longest_run == 0) {  // a run's first entry
        saved -= outside_extra(least);
      } else {
        saved += std::max(0.0, savings[next++] - entry_turn_slope_ * least);
      }
    }
    return level_sum - saved;
  }

  std::uint16_t group_of_target(std::size_t target) const {
    return group_of_[target < poses_ ? target / 6 : target - poses_];
  }

  /// Each unit's share of the truss's inertia: each strut's divided evenly among the units that
  /// hold it, each node's among the units with a strut at it. The tasks at the end of a plan
  /// add a strut (or node) only if every task that could add it comes among them, so only if
  /// every unit holding it is theirs: what they add is at most their units' shares.
  void share_inertia_by_unit() {
    const Structure& st = rules_.structure();
    std::vector<int> strut_holders(st.struts().size(), 0);
    std::vector<int> node_holders(st.nodes().size(), 0);
    std::vector<std::vector<NodeId>> unit_nodes;
    for (const Unit& unit : st.units()) {
      std::vector<NodeId> nodes;
      for (const StrutId e : unit.struts) {
        ++strut_holders[static_cast<std::size_t>(e)];
        nodes.push_back(st.strut(e).a);
        nodes.push_back(st.strut(e).b);
      }
      std::sort(nodes.begin(), nodes.end());
      nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
      for (const NodeId n : nodes)
        ++node_holders[static_cast<std::size_t>(n)];
      unit_nodes.push_back(std::move(nodes));
    }
    strut_share_.resize(st.struts().size());
    for (std::size_t e = 0; e < st.struts().size(); ++e)
      strut_share_[e] = costs_.strut_inertia(static_cast<StrutId>(e)) / strut_holders[e];
    unit_inertia_.assign(units_, 0.0);
    for (std::size_t u = 0; u < units_; ++u) {
      for (const StrutId e : st.units()[u].struts)
        unit_inertia_[u] += strut_share_[static_cast<std::size_t>(e)];
      for (const NodeId n : unit_nodes[u])
        unit_inertia_[u] += costs_.node_inertia(n) / node_holders[static_cast<std::size_t>(n)];
    }
    list_first_pieces(strut_holders);
  }

  /// The tables of least_addition: each strut's holders and the values of their state bits that
  /// install it, and the struts that each unit's next task may install (by the unit's value).
  /// strut_share_ is filled before.
  void list_first_pieces(const std::vector<int>& strut_holders) {
    const Structure& st = rules_.structure();
    const auto piece_struts = [&](std::size_t u, Hour apex) -> const std::vector<StrutId>& {
      return st.piece(st.piece_of(static_cast<UnitId>(u), apex)).struts;
    };
    strut_holders_at_.assign(st.struts().size() + 1, 0);
    for (std::size_t e = 0; e < st.struts().size(); ++e)
      strut_holders_at_[e + 1] = strut_holders_at_[e] + static_cast<std::size_t>(strut_holders[e]);
    strut_holders_.assign(strut_holders_at_.back(), {});
    std::vector<std::size_t> filled(strut_holders_at_.begin(), strut_holders_at_.end() - 1);
    for (std::size_t u = 0; u < units_; ++u) {
      for (const StrutId e : st.units()[u].struts) {
        StrutHolder& holder = strut_holders_[filled[static_cast<std::size_t>(e)]++];
        holder.unit = static_cast<std::uint32_t>(u);
        holder.offset = rules_.layout().offset(static_cast<UnitId>(u));
        holder.octahedron = st.units()[u].kind == UnitKind::Octahedron;
      }
    }
    const auto hold = [&](std::size_t u, unsigned value, const std::vector<StrutId>& struts) {
      for (const StrutId e : struts) {
        const auto at = static_cast<std::size_t>(e);
        for (std::size_t k = strut_holders_at_[at]; k < strut_holders_at_[at + 1]; ++k) {
          if (strut_holders_[k].unit == u) strut_holders_[k].values |= std::uint64_t{1} << value;
        }
      }
    };
    next_struts_at_.assign(units_ * 64 + 1, 0);
    next_struts_.clear();
    for (std::size_t u = 0; u < units_; ++u) {
      const Unit& unit = st.units()[u];
      const bool octahedron = unit.kind == UnitKind::Octahedron;
      for_each_unit_value(
          st, static_cast<UnitId>(u),
          [&](unsigned value, const std::vector<StrutId>& struts) { hold(u, value, struts); });
      for (unsigned value = 0; value < 64; ++value) {
        if (!octahedron) {
          if (value == 0) {
            const std::vector<StrutId>& piece = piece_struts(u, unit.apex);
            next_struts_.insert(next_struts_.end(), piece.begin(), piece.end());
          }
        } else if (value == 0) {  // either half first: least_addition takes the cheaper
          for (const Hour h : kAllHours) {
            next_struts_.insert(next_struts_.end(), piece_struts(u, h).begin(),
                                piece_struts(u, h).end());
            next_struts_.push_back(kNone);  // ends one half's list
          }
        } else if (kApexSlotOfHalfCode[value] >= 0) {  // the other half
          const std::vector<StrutId>& half =
              piece_struts(u, Hour::from_index(kApexSlotOfHalfCode[value]));
          for (const StrutId e : unit.struts) {
            if (std::find(half.begin(), half.end(), e) == half.end()) next_struts_.push_back(e);
          }
        }
        next_struts_at_[u * 64 + value + 1] = next_struts_.size();
      }
    }
  }

  /// The least inertia that the next task at unit u adds to `s`: the shares (the strut's
  /// inertia divided evenly among the units that hold it) of the struts of its piece that `s`
  /// lacks, the cheaper half for an empty octahedron. Over any tasks at distinct units each
  /// missing strut is counted at most once per holder, so their sum is at most what they add.
  /// Nodes are left out (they only add).
  double least_addition(const Bits<W>& s, std::size_t u, unsigned value) const {
    const auto missing = [&](StrutId e) {
      const auto at = static_cast<std::size_t>(e);
      for (std::size_t k = strut_holders_at_[at]; k < strut_holders_at_[at + 1]; ++k) {
        if ((strut_holders_[k].values >> strut_holders_[k].value(s)) & 1u) return false;
      }
      return true;
    };
    double least = kInf, sum = 0.0;
    for (std::size_t k = next_struts_at_[u * 64 + value]; k < next_struts_at_[u * 64 + value + 1];
         ++k) {
      const StrutId e = next_struts_[k];
      if (e == kNone) {  // the end of one half of an empty octahedron
        least = std::min(least, sum);
        sum = 0.0;
      } else if (missing(e)) {
        sum += strut_share_[static_cast<std::size_t>(e)];
      }
    }
    return std::isfinite(least) ? least : sum;  // least: the halves of an empty octahedron
  }

  static constexpr std::size_t kPairUnits = 8;
  static constexpr std::size_t kSixths = 16;  // more than any circle walk's sixths (7)

  /// The linear axes' share of a step (moving_cost): translation, motion time, energy.
  enum class Metric : std::uint8_t { Translation, Time, Energy };
  static constexpr std::size_t kMetrics = 3;
  static constexpr std::array<CostTerm, kMetrics> kMetricTerms = {CostTerm::Translation,
                                                                  CostTerm::Time, CostTerm::Energy};

  /// The weight of a minimum spanning tree over here and the first `count` units of `units`
  /// (Prim's algorithm; `near` the distances from here).
  double spanning_tree(const std::array<std::uint16_t, 256>& units,
                       const std::array<double, 256>& near, std::size_t count) const {
    // Here is the tree's first node: each unit starts at its distance from here.
    return prim(near, count, [&](std::size_t a, std::size_t b) {
      return unit_distance_[units[a] * units_ + units[b]];
    });
  }

  /// Prim's algorithm over `count` nodes: the weight of the tree that starts from nodes at
  /// distances `best` from it and joins every node, `distance(a, b)` apart.
  template <typename Distance>
  static double prim(const std::array<double, 256>& start, std::size_t count, Distance&& distance) {
    std::array<double, 256> best;
    std::copy_n(start.begin(), count, best.begin());
    // The nodes not yet in the tree are the first `left` of `outside`; each pass adds the one
    // nearest the tree, then lowers the others' distances and finds the next in the same loop.
    std::array<std::uint16_t, 256> outside;
    std::size_t next = 0;
    for (std::size_t k = 0; k < count; ++k) {
      outside[k] = static_cast<std::uint16_t>(k);
      if (best[k] < best[next]) next = k;
    }
    double weight = 0.0;
    for (std::size_t left = count; left > 0;) {
      const std::size_t pick = outside[next];
      weight += best[pick];
      outside[next] = outside[--left];
      double least = kInf;
      next = 0;
      for (std::size_t i = 0; i < left; ++i) {
        const std::size_t k = outside[i];
        const double d = std::min(best[k], distance(pick, k));
        best[k] = d;
        if (d < least) {
          least = d;
          next = i;
        }
      }
    }
    return weight;
  }

  /// The groups of the remaining units (group_units) and, of each, the lab points still usable.
  struct GroupPoints {
    std::array<std::uint16_t, 256> present;  // the groups with a remaining unit (the first count)
    std::array<std::uint64_t, 256> points;   // [present group]: its points a remaining unit may use
    std::size_t count = 0;
    bool feasible = true;  // false: a remaining unit has no pose left, so there is no plan
  };

  /// A truss of more than 256 groups keeps the first 256: a path through every remaining unit
  /// is at least as long as one through some of them (each metric obeys the triangle
  /// inequality).
  GroupPoints group_points(const std::array<std::uint16_t, 256>& units,
                           const std::array<std::uint8_t, 256>& directions,
                           std::size_t count) const {
    GroupPoints out;
    std::array<bool, 256> seen{};
    for (std::size_t k = 0; k < count; ++k) {
      if (directions[k] == 0) {
        out.feasible = false;
        return out;
      }
      const std::size_t u = units[k];
      const std::uint16_t g = group_of_[u];
      if (g >= seen.size()) continue;
      if (!seen[g]) {
        seen[g] = true;
        out.present[out.count++] = g;
        out.points[g] = 0;
      }
      for (unsigned d = directions[k]; d != 0; d &= d - 1)
        out.points[g] |= point_bit_[u * 6 + static_cast<std::size_t>(std::countr_zero(d))];
    }
    return out;
  }

  /// The rest of the plan goes from here to a first remaining unit (at least `first`), then
  /// through all of them: at least a minimum spanning tree over them, each unit at a pose it
  /// may still use, under metric `m` of the linear axes (a step costs at least its carriage and
  /// base part, and that part depends only on the two lab points). The tree is taken over
  /// groups of units whose poses meet at the same lab points (the images of a unit under the
  /// truss's rotations: the turntable turns them onto one another), at 0 within a group; two
  /// groups are as far apart as their nearest two points that some remaining unit of each may
  /// still use.
  double path_bound(Metric m, double first, const GroupPoints& groups) const {
    if (!groups.feasible) return kInf;
    if (groups.count == 0) return 0.0;
    std::array<double, 256> best;
    std::fill_n(best.begin(), groups.count, kInf);
    best[0] = 0.0;  // any group may start the tree
    return first + prim(best, groups.count, [&](std::size_t a, std::size_t b) {
             const std::uint16_t ga = groups.present[a];
             const std::uint16_t gb = groups.present[b];
             return group_distance(m, ga, groups.points[ga], gb, groups.points[gb]);
           });
  }

  /// The least cost under `m` between the lab points `a_points` of group a and `b_points` of
  /// group b (a group of more than 64 points has no bits: then the least over all their points).
  double group_distance(Metric m, std::size_t a, std::uint64_t a_points, std::size_t b,
                        std::uint64_t b_points) const {
    const std::size_t metric = static_cast<std::size_t>(m);
    if (group_points_[a].size() > 64 || group_points_[b].size() > 64)
      return group_least_[metric][a * group_count_ + b];
    // Cheapest first: most states leave most points usable, so the first pair or two serve.
    const std::vector<PointPair>& pairs = point_pairs_[metric];
    const std::size_t at = a * group_count_ + b;
    for (std::size_t k = point_pairs_at_[at]; k < point_pairs_at_[at + 1]; ++k) {
      const PointPair& pair = pairs[k];
      if ((a_points >> pair.a & b_points >> pair.b & 1u) != 0) return pair.cost;
    }
    return kInf;
  }

  /// What the linear axes alone cost between poses p and q under `m`: a lower bound on a
  /// step's translation, motion time and energy alike.
  double moving_cost(Metric m, std::size_t p, std::size_t q) const {
    if (m == Metric::Translation) return motion_.translation(p, q);
    const LabPose& a = motion_.lab_pose(p);
    const LabPose& b = motion_.lab_pose(q);
    const double dx = std::abs(b.x - a.x);
    const double dy = std::abs(b.y - a.y);
    const Facility& f = costs_.facility();
    if (m == Metric::Time)
      return std::max(trapezoidal_move(dx, f.carriage).time, trapezoidal_move(dy, f.base).time);
    return axis_energy(dx, f.carriage) + axis_energy(dy, f.base);
  }

  /// The turntable's share: the rest of the plan turns at least the circle walk, in turns
  /// between two headings. A turn of angle t counts for ceil(t / 60) sixths of that walk, so
  /// the cheapest set of turns that counts for the walk's sixths is a bound on the turning
  /// (its time, and its energy at the current structure inertia, which only grows).
  void tabulate_turns() {
    const Facility& f = costs_.facility();
    turns_.assign(kSixths, Turn{kInf, kInf, kInf});  // kInf: no turn counts for so many
    for (std::size_t a = 0; a < 6; ++a) {
      for (std::size_t b = 0; b < 6; ++b) {
        // A turn depends only on the two directions: unit 0's poses serve for every unit.
        const double angle = motion_.rotation(a, b);
        if (!(angle > 0.0) || !std::isfinite(angle)) continue;
        const auto sixths = std::min<std::size_t>(
            static_cast<std::size_t>(std::ceil(angle / 60.0 - 1e-9)), kSixths - 1);
        Turn& t = turns_[sixths];
        t.time = std::min(t.time, trapezoidal_move(angle, f.turntable).time);
        const double e0 = turntable_energy(angle, f.turntable, 0.0);
        t.energy0 = std::min(t.energy0, e0);
        t.energy1 = std::min(t.energy1, turntable_energy(angle, f.turntable, 1.0) - e0);
      }
    }
    turning_time_[0] = 0.0;
    for (std::size_t n = 1; n < kSixths; ++n) {
      turning_time_[n] = kInf;
      for (std::size_t k = 1; k < kSixths; ++k) {
        turning_time_[n] =
            std::min(turning_time_[n], turning_time_[n - std::min(n, k)] + turns_[k].time);
      }
    }
  }

  /// The least energy of turns that count for `sixths` sixths at structure inertia `inertia`.
  double turning_energy(std::size_t sixths, double inertia) const {
    std::array<double, kSixths> best{};
    for (std::size_t n = 1; n <= sixths; ++n) {
      best[n] = kInf;
      for (std::size_t k = 1; k < kSixths; ++k) {
        if (!std::isfinite(turns_[k].energy0)) continue;  // no such turn (0 * inf is no number)
        best[n] = std::min(
            best[n], best[n - std::min(n, k)] + turns_[k].energy0 + inertia * turns_[k].energy1);
      }
    }
    return best[sixths];
  }

  /// Groups the units joined by distance-0 pairs (group_of_); gives each group's distinct lab
  /// points (group_points_, a pose at each; point_bit_ of each pose) and, per metric, every
  /// pair of points of every two groups, cheapest first (point_pairs_), and each pair of groups'
  /// least cost (group_least_, for a group of more than 64 points).
  void group_units(const std::vector<char>& usable) {
    std::vector<std::size_t> parent(units_);
    for (std::size_t u = 0; u < units_; ++u)
      parent[u] = u;
    const auto root = [&](std::size_t u) {
      while (parent[u] != u)
        u = parent[u] = parent[parent[u]];
      return u;
    };
    for (std::size_t u = 0; u < units_; ++u) {
      for (std::size_t v = u + 1; v < units_; ++v) {
        if (unit_distance_[u * units_ + v] <= 1e-12) parent[root(v)] = root(u);
      }
    }
    std::vector<std::size_t> index(units_, units_);
    group_of_.assign(units_, 0);
    group_count_ = 0;
    for (std::size_t u = 0; u < units_; ++u) {
      std::size_t& at = index[root(u)];
      if (at == units_) at = group_count_++;
      group_of_[u] = static_cast<std::uint16_t>(at);
    }
    group_points_.assign(group_count_, {});
    point_bit_.assign(poses_, 0);
    for (std::size_t p = 0; p < poses_; ++p) {
      if (!motion_.reachable(p) || !usable[p]) continue;
      std::vector<std::size_t>& pts = group_points_[group_of_[p / 6]];
      std::size_t at = 0;
      while (at < pts.size() && motion_.translation(pts[at], p) > 1e-12)
        ++at;
      if (at == pts.size()) pts.push_back(p);
      point_bit_[p] = at < 64 ? std::uint64_t{1} << at : 0;
    }
    for (std::size_t m = 0; m < kMetrics; ++m) {
      const auto metric = static_cast<Metric>(m);
      // Only the weighted terms' path bounds read their metric (three passes over every pair
      // of poses: seconds on the 18-ring).
      if (!weights_.uses(kMetricTerms[m])) continue;
      std::vector<double>& least = group_least_[m];
      least.assign(group_count_ * group_count_, kInf);
      for (std::size_t p = 0; p < poses_; ++p) {
        if (!motion_.reachable(p) || !usable[p]) continue;
        for (std::size_t q = 0; q < poses_; ++q) {
          if (!motion_.reachable(q) || !usable[q]) continue;
          const std::size_t a = group_of_[p / 6];
          const std::size_t b = group_of_[q / 6];
          double& d = least[a * group_count_ + b];
          d = std::min(d, a == b ? 0.0 : moving_cost(metric, p, q));
        }
      }
      point_pairs_at_.assign(group_count_ * group_count_ + 1, 0);
      std::vector<PointPair>& pairs = point_pairs_[m];
      pairs.clear();
      for (std::size_t a = 0; a < group_count_; ++a) {
        for (std::size_t b = 0; b < group_count_; ++b) {
          const std::size_t first = pairs.size();
          if (group_points_[a].size() <= 64 && group_points_[b].size() <= 64) {
            for (std::size_t i = 0; i < group_points_[a].size(); ++i) {
              for (std::size_t j = 0; j < group_points_[b].size(); ++j) {
                const double cost =
                    a == b ? 0.0 : moving_cost(metric, group_points_[a][i], group_points_[b][j]);
                pairs.push_back({cost, static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(j)});
              }
            }
          }
          std::stable_sort(pairs.begin() + static_cast<std::ptrdiff_t>(first), pairs.end(),
                           [](const PointPair& x, const PointPair& y) { return x.cost < y.cost; });
          point_pairs_at_[a * group_count_ + b + 1] = pairs.size();
        }
      }
    }
  }

  static bool listed(std::span<const UnitId> units, std::size_t u) {
    return std::find(units.begin(), units.end(), static_cast<UnitId>(u)) != units.end();
  }

  /// Shortest walk on six headings (60 degrees apart) from h0 visiting every heading in mask.
  static double circle_walk(int h0, unsigned mask) {
    if (mask == 0) return 0.0;
    double best = kInf;
    for (int a = 0; a < 6; ++a) {
      for (int b = 0; a + b < 6; ++b) {
        unsigned covered = 0;
        for (int k = -a; k <= b; ++k)
          covered |= 1u << ((h0 + k + 6) % 6);
        if ((covered & mask) != mask) continue;
        best = std::min(best, 60.0 * std::min(2 * a + b, a + 2 * b));
      }
    }
    return best;
  }

  /// A step's energy with a structure of inertia `inertia` turning.
  static double step_energy(const MotionStep& step, double inertia) {
    return step.energy_at_rest + inertia * step.energy_per_inertia;
  }

  const RuleTables<W>& rules_;
  const CostEvaluator& costs_;
  const MotionCosts& motion_;  // the evaluator's, shared by every engine
  const CostWeights weights_;  // a copy, as TaskCostModel's: the caller's may be a temporary
  std::size_t units_ = 0;
  std::size_t poses_ = 0;
  std::array<std::array<double, 64>, 6> rotation_table_{};
  std::vector<double> nearest_translation_, nearest_time_;  // [from pose][unit]
  std::vector<double> unit_distance_;                       // [unit][unit]
  std::vector<double> unit_time_;                           // [unit][unit]
  // A step's energy grows with the inertia of the structure carried; the cheapest steps are
  // tabulated at kInertiaSteps inertias, evenly from none to the whole truss's.
  static constexpr std::size_t kInertiaSteps = 32;
  static constexpr std::size_t kEnergyTreeUnits = 1024;  // 256 MiB of unit_energy_
  double inertia_step_ = 0.0;  // the whole truss's inertia / (kInertiaSteps - 1)
  double whole_inertia_ = 0.0;
  std::vector<double> unit_inertia_;  // [unit]: its share_inertia_by_unit, with energy costed
  // least_addition's tables, with energy costed: each strut's holders (from strut_holders_at_[e])
  // with the values of their bits that hold it; the struts a unit's next task may add, by the
  // unit's value (from next_struts_at_[u * 64 + value]); each strut's share of its inertia.
  struct StrutHolder {
    std::uint64_t values = 0;  // bit v: the unit's value v holds the strut
    std::uint32_t unit = 0;
    std::int32_t offset = 0;  // of the unit's bits
    bool octahedron = false;
    unsigned value(const Bits<W>& s) const {
      return octahedron ? s.field6(offset) : (s.test(offset) ? 1u : 0u);
    }
  };
  std::vector<StrutHolder> strut_holders_;
  std::vector<std::size_t> strut_holders_at_;
  std::vector<StrutId> next_struts_;
  std::vector<std::size_t> next_struts_at_;
  std::vector<double> strut_share_;
  // [pose, then unit], with energy costed: the cheapest step into it from another unit's pose
  // with no turn (entry_level_), and the least energy at rest of one that turns (entry_turning_);
  // a turn costs at least entry_turn_slope_ more per unit of inertia carried.
  std::vector<double> entry_level_, entry_turning_;
  std::vector<double> entry_turning_out_;  // the same from other groups' units only
  double put_off_half_step_ = kInf;        // tabulate_steps_from_other_groups
  double entry_turn_slope_ = kInf;
  std::vector<double> unit_energy_;   // [inertia step][unit][unit], with energy costed
  std::vector<double> entry_energy_;  // [inertia step][pose, then unit], with energy costed
  double tabulated_inertia(std::size_t k) const { return inertia_step_ * static_cast<double>(k); }
  /// The greatest tabulated inertia at most `inertia`: energy only grows with the inertia, so
  /// the tables there are bounds at `inertia`.
  std::size_t inertia_step(double inertia) const {
    if (!(inertia_step_ > 0.0)) return 0;
    auto k = static_cast<std::size_t>(
        std::min(static_cast<double>(kInertiaSteps - 1), std::max(0.0, inertia / inertia_step_)));
    while (k > 0 && tabulated_inertia(k) > inertia)
      --k;
    return k;
  }
  std::vector<unsigned> usable_directions_;             // [unit]: reachable, some task's
  std::vector<std::uint16_t> group_of_;                 // [unit]
  std::vector<std::vector<std::size_t>> group_points_;  // [group]: a pose at each point
  std::vector<std::uint64_t> point_bit_;                // [pose]: its point in its group
  struct PointPair {
    double cost;
    std::uint8_t a, b;  // a point of each group (its index in group_points_)
  };
  // [metric][group a][group b]: every pair of their points, cheapest first
  std::array<std::vector<PointPair>, kMetrics> point_pairs_;
  std::vector<std::size_t> point_pairs_at_;  // [group a][group b]: where their pairs start
  std::array<std::vector<double>, kMetrics> group_least_;  // [metric][group][group]
  std::vector<double> entry_time_;                         // [pose, then unit]
  // [pose, then unit], where the weights mix motion terms: the cheapest step into it from
  // another unit's pose, priced by the weighted sum (energy at rest).
  std::vector<double> entry_mixed_;
  std::vector<double> nearest_moving_energy_;  // [from pose][unit]: linear axes
  struct Turn {
    double time, energy0, energy1;  // energy at structure inertia I: energy0 + I * energy1
  };
  std::vector<Turn> turns_;                   // [sixths of the circle it counts for]: cheapest
  std::array<double, kSixths> turning_time_;  // [sixths]: least time of turns counting for them
  std::size_t group_count_ = 0;
  std::vector<Bits<W>> tetrahedron_blocked_;  // [pose of a tetrahedron]: its clearance mask
  double install_per_strut_ = 0.0;
};

}  // namespace trussplan
