// The engines' cost-to-go bounds tested directly (issue 18): at every (state, pose) pair a search
// can reach, the bound h it uses is at most V, the least cost still to pay from there. The planner
// tests compare optima only, so a bound that overestimates in states the optimal path avoids
// would pass them; these check every pair.
//
// V comes from two places. On every truss, the dynamic programme over the alive graph
// (cost_to_go.hpp), at every alive state and every pose of a task that leads into it: the pairs
// A* meets. On small trusses, the independent recursion of restructure_oracle.hpp (rules from
// AssemblyReplay, costs from CostEvaluator), at every completable state and every reachable pose
// (the installing phases of repair and resumption meet states no assembly reaches), and at every
// node of the removing phase of a disassembly, a repair, a teardown and a resumption. The same
// recursion checks the programme's V on the alive pairs, so the large trusses' V is trusted too.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include "cost_to_go.hpp"  // search/src: the exact V of every alive pair
#include "restructure_oracle.hpp"
#include "task_cost_model.hpp"  // search/src: the arguments the engines give the bound
#include "trussplan/core/structure.hpp"
#include "trussplan/costs/cost_model.hpp"
#include "trussplan/io/truss_file.hpp"
#include "trussplan/search/completion_oracle.hpp"
#include "trussplan/search/enumerate.hpp"
#include "trussplan/search/heuristics.hpp"
#include "trussplan/search/reference_rules.hpp"
#include "trussplan/search/repair.hpp"
#include "trussplan/search/state_graph.hpp"

namespace trussplan {
namespace {

// Every truss here fits one state word (the 102-strut truss needs 61 bits).
using Rules = RuleTables<1>;
using State = Bits<1>;
using Oracle = oracle::BruteForceRestructure;

/// The bound may exceed V by rounding only.
bool exceeds(double h, double v) {
  return h > v + 1e-9 * (1.0 + v);
}

/// The objectives: each assembly term alone and three weighted sums (stability's bound is 0), one
/// of them the kind a supported Pareto front solves.
const char* const kObjectives[] = {"rotation",
                                   "translation",
                                   "time",
                                   "energy",
                                   "1*rotation+0.5*time",
                                   "2*translation+energy",
                                   "0.03*rotation+translation"};

const std::vector<CostWeights>& objectives() {
  static const std::vector<CostWeights> out = [] {
    std::vector<CostWeights> weights;
    for (const char* objective : kObjectives)
      weights.push_back(parse_cost_expression(objective));
    return weights;
  }();
  return out;
}

/// The reference facility, and with the turntable limited to 30 degrees either way (two hours
/// of six reachable) and to 90 (four); and with struts and nodes 20 times as heavy, so that on
/// these small trusses a turn carrying the truss costs more than a step along the carriage, as
/// it does on the larger ones. The facility model has no carriage or base range.
struct FacilityCase {
  const char* name;
  std::optional<double> travel_limit_degrees;
  double mass_factor = 1.0;
  Facility facility() const {
    Facility f = default_facility();
    f.turntable_travel_limit_degrees = travel_limit_degrees;
    f.strut_mass *= mass_factor;
    f.node_mass *= mass_factor;
    return f;
  }
};
void PrintTo(const FacilityCase& f, std::ostream* out) {
  *out << f.name;
}
const FacilityCase kFacilities[] = {
    {"free", std::nullopt}, {"30deg", 30.0}, {"90deg", 90.0}, {"heavy", std::nullopt, 20.0}};

/// How the bound compared with V over a set of pairs.
struct Tally {
  std::uint64_t pairs = 0;    // with a finite V
  std::uint64_t no_plan = 0;  // V infinite: no plan on from there (a travel limit's doing)
  std::uint64_t tight = 0;    // h equal to V (to rounding) where V > 0
  std::uint64_t over = 0;     // h above V: inadmissible
  double worst_ratio = 0.0;
  double ratio_sum = 0.0;  // of h / V over the pairs with V > 0
  std::string first_over;

  /// `where()` names the pair, asked only of the first one over.
  template <typename Where>
  void add(double h, double v, Where&& where) {
    if (v == std::numeric_limits<double>::infinity()) {
      ++no_plan;
      return;
    }
    ++pairs;
    if (v > 0.0) {
      worst_ratio = std::max(worst_ratio, h / v);
      ratio_sum += h / v;
      if (!exceeds(v, h)) ++tight;
    }
    if (exceeds(h, v)) {
      if (over++ == 0)
        first_over = where() + ": h " + std::to_string(h) + " > V " + std::to_string(v);
    }
  }
  /// One line for the log (docs/reliability.md quotes these counts).
  void report(const std::string& what) const {
    std::printf("%-58s %8llu pairs, %5.1f%% tight, max h/V %.4f, mean %.4f, %llu without a plan\n",
                what.c_str(), static_cast<unsigned long long>(pairs),
                pairs ? 100.0 * tight / pairs : 0.0, worst_ratio, pairs ? ratio_sum / pairs : 0.0,
                static_cast<unsigned long long>(no_plan));
  }
};

void expect_admissible(const Tally& t, const std::string& what) {
  t.report(what);
  EXPECT_GT(t.pairs + t.no_plan, 0u) << what;
  EXPECT_EQ(t.over, 0u) << what << ": " << t.first_over;
}

/// AssemblyReplay's key (a byte per unit) of a packed state.
std::string replay_key(const Rules& rules, const State& s) {
  const Structure& st = rules.structure();
  std::string key(st.units().size(), '\0');
  for (std::size_t u = 0; u < st.units().size(); ++u) {
    const int offset = rules.layout().offset(static_cast<UnitId>(u));
    if (st.units()[u].kind != UnitKind::Octahedron) {
      key[u] = s.test(offset) ? 1 : 0;
      continue;
    }
    const unsigned code = s.field6(offset);
    key[u] = static_cast<char>(code == 0 ? 0 : code == 63u ? 7 : 1 + kApexSlotOfHalfCode[code]);
  }
  return key;
}

/// The pieces installed in the state of AssemblyReplay key `key`, in an order that installs them
/// (a full octahedron as its halves P12, then P6).
std::vector<PieceId> pieces_of(const Structure& st, const std::string& key) {
  std::vector<PieceId> pieces;
  std::vector<PieceId> second_halves;
  for (std::size_t u = 0; u < st.units().size(); ++u) {
    const auto unit = static_cast<UnitId>(u);
    const int code = key[u];
    if (code == 0) continue;
    if (st.units()[u].kind != UnitKind::Octahedron) {
      pieces.push_back(st.piece_of(unit, st.units()[u].apex));
    } else if (code == 7) {
      pieces.push_back(st.piece_of(unit, Hour::from_index(0)));
      second_halves.push_back(st.piece_of(unit, Hour::from_index(3)));
    } else {
      pieces.push_back(st.piece_of(unit, Hour::from_index(code - 1)));
    }
  }
  pieces.insert(pieces.end(), second_halves.begin(), second_halves.end());
  return pieces;
}

/// The rule tables, the backward enumeration and the alive graph of one truss: what every
/// facility and objective share.
struct TrussTables {
  explicit TrussTables(const Structure& s)
      : structure(s),
        rules(s),
        backward(enumerate_backward(rules, EnumerationOptions{})),
        oracle(rules, backward),
        graph(AliveGraph<1>::build(rules, oracle)) {}

  const Structure& structure;
  const Rules rules;
  const LayeredStates<1> backward;
  CompletionOracle<1> oracle;
  const AliveGraph<1> graph;
};

/// The engines' cost model and bound on one truss for one facility and objective.
struct EngineModel {
  EngineModel(const TrussTables& t, const Facility& facility, const CostWeights& w)
      : tables(t),
        structure(t.structure),
        rules(t.rules),
        backward(t.backward),
        costs(structure, facility),
        weights(w),
        model(rules, costs, weights),
        bound(rules, costs, weights) {}

  /// What A* and the installing phases bound the node (s, pose) by: the bound with the inertia of
  /// `s` and the struts it still lacks.
  double assembly_bound(const State& s, int pose) {
    int installed = 0;
    for (std::uint64_t word : model.present(s))
      installed += std::popcount(word);
    const int missing = static_cast<int>(structure.struts().size()) - installed;
    return bound.lower_bound(s, pose, model.inertia(s), missing);
  }

  const TrussTables& tables;
  const Structure& structure;
  const Rules& rules;
  const LayeredStates<1>& backward;
  const CostEvaluator costs;
  const CostWeights weights;
  detail::TaskCostModel<1> model;
  const RemainingCostBound<1> bound;
};

std::string where(const EngineModel& engine, const State& s, int pose) {
  const Pose p = engine.model.pose(pose);
  return "state " + std::to_string(s.count()) + " bits (hash " + std::to_string(s.hash()) +
         "), pose (" + std::to_string(p.cell.i) + ", " + std::to_string(p.cell.j) + ") " +
         to_string(p.direction);
}

/// h <= V at every alive state and every reachable pose of a task that leads into it, V from the
/// dynamic programme; with `brute` set, the programme's V is checked against the recursion too.
Tally check_alive_pairs(EngineModel& engine, Oracle* brute) {
  const AliveGraph<1>& graph = engine.tables.graph;
  Tally tally;
  if (!graph.feasible()) return tally;
  detail::CostToGoTable<1> table(engine.rules, graph, engine.model, 0);
  EXPECT_EQ(table.build(Budget{}, 0), RunStatus::Complete);
  for (AliveGraph<1>::Id id = 0; id < graph.size(); ++id) {
    if (id == graph.source()) continue;  // only the first task has no pose before it: h = 0
    const State& s = graph.state(id);
    for (int pose : table.entry_poses(id)) {
      if (!engine.model.reachable(pose)) continue;  // no node of A* has it
      const double v = table.value(id, pose);
      tally.add(engine.assembly_bound(s, pose), v, [&] { return where(engine, s, pose); });
      if (brute != nullptr) {
        const double expected = brute->completion(
            pieces_of(engine.structure, replay_key(engine.rules, s)), 0, engine.model.pose(pose));
        if (std::isinf(expected)) {
          EXPECT_EQ(v, expected) << where(engine, s, pose);
        } else {
          EXPECT_NEAR(v, expected, 1e-9 * (1.0 + expected)) << where(engine, s, pose);
        }
      }
    }
  }
  return tally;
}

std::string truss_path(const std::string& name) {
  return std::string(TRUSSPLAN_DATA_DIR) + "/" + name + ".json";
}

// ---------------------------------------------------------------------------------------------
// Every alive pair of the shipped trusses and of generated shapes on both large faces.

struct TrussCase {
  std::string name;
  Structure (*make)();
};
void PrintTo(const TrussCase& t, std::ostream* out) {
  *out << t.name;
}

const TrussCase kAliveTrusses[] = {
    {"hexagon-1.json", [] { return io::read_truss_file(truss_path("hexagon-1")); }},
    {"rhombus-3x3.json", [] { return io::read_truss_file(truss_path("rhombus-3x3")); }},
    // Larger than the small trusses below, whose alive pairs the recursion checks too.
    {"parallelogram4x4_top", [] { return generate::parallelogram(4, 4, LargeFace::Top); }},
    {"parallelogram4x4_bottom", [] { return generate::parallelogram(4, 4, LargeFace::Bottom); }},
    {"triangle4_top", [] { return generate::triangle(4, LargeFace::Top); }},
    {"triangle4_bottom", [] { return generate::triangle(4, LargeFace::Bottom); }},
};

class AssemblyBoundAtAlivePairs
    : public testing::TestWithParam<std::tuple<TrussCase, FacilityCase, const char*>> {};

TEST_P(AssemblyBoundAtAlivePairs, NeverExceedsTheOptimalCostToGo) {
  const auto& [truss, facility, objective] = GetParam();
  const Structure s = truss.make();
  ASSERT_EQ(StateLayout(s).word_count(), 1);
  const TrussTables tables(s);
  ASSERT_TRUE(tables.graph.feasible());
  EngineModel engine(tables, facility.facility(), parse_cost_expression(objective));
  expect_admissible(check_alive_pairs(engine, nullptr),
                    truss.name + " " + facility.name + " " + objective);
}

/// The test's name for a (truss, facility, objective).
std::string alive_case_name(
    const testing::TestParamInfo<std::tuple<TrussCase, FacilityCase, const char*>>& info) {
  std::string name = std::get<0>(info.param).name + "_" + std::get<1>(info.param).name + "_" +
                     std::get<2>(info.param);
  std::replace_if(
      name.begin(), name.end(), [](char c) { return !std::isalnum(c); }, '_');
  return name;
}

INSTANTIATE_TEST_SUITE_P(Bounds, AssemblyBoundAtAlivePairs,
                         testing::Combine(testing::ValuesIn(kAliveTrusses),
                                          testing::ValuesIn(kFacilities),
                                          testing::ValuesIn(kObjectives)),
                         alive_case_name);
// The translation bound's strength: over the 1,605,768 alive pairs of the NASA truss, h averages
// at least half of V. The bound over the whole rest of the plan (a spanning tree over every
// remaining unit, heuristics.hpp) averages 0.516 (4.2 % of the pairs tight); over the farthest
// eight units only it averaged 0.462 (1.7 % tight), and A* expanded 2.3 times as many nodes.
TEST(TranslationBound, AveragesMostOfTheCostToGoOnTheNasaTruss) {
  const Structure s = io::read_truss_file(truss_path("nasa-102"));
  const TrussTables tables(s);
  EngineModel engine(tables, default_facility(), parse_cost_expression("translation"));
  const Tally t = check_alive_pairs(engine, nullptr);
  expect_admissible(t, "nasa-102 free translation");
  EXPECT_GE(t.ratio_sum / static_cast<double>(t.pairs), 0.5);
}

// The time and energy bounds' strength on the NASA truss. Both count the whole rest of the plan:
// the turntable's turns through the headings still to visit, a spanning tree of the linear axes'
// costs over the remaining units, and (installing only) one step into each remaining unit. With
// only the dearest single step to one remaining unit they averaged 0.937 (time) and 0.225
// (energy), and A* under time expanded 1,603,469 nodes instead of 277,746. Energy's cheapest steps
// between units were then taken part by part (least at rest, least per inertia: 0.555); taken
// whole at the inertia carried they average 0.719, and A* expands 12,862 nodes instead of 88,249.
// The truss turns about its centre cell, so its units fall into groups of six that the turntable
// turns onto one another, and only a unit of the same group can be entered by a pure turn: with
// the runs through the groups that this forces on the entries, energy averages 0.733 (7,592
// expansions); with each entry's inertia also at least what the entries before it add, 0.744
// (4,576 expansions).
TEST(MotionBounds, CountTheWholeRestOfThePlanOnTheNasaTruss) {
  const Structure s = io::read_truss_file(truss_path("nasa-102"));
  const TrussTables tables(s);
  for (const auto& [objective, least_mean] : {std::pair{"time", 0.97}, {"energy", 0.74}}) {
    EngineModel engine(tables, default_facility(), parse_cost_expression(objective));
    const Tally t = check_alive_pairs(engine, nullptr);
    expect_admissible(t, std::string("nasa-102 free ") + objective);
    EXPECT_GE(t.ratio_sum / static_cast<double>(t.pairs), least_mean) << objective;
  }
}

TEST(MotionBounds, ChargeTheTurnsAtTheInertiaTheyMustCarry) {
  const Structure s = io::read_truss_file(truss_path("nasa-102"));
  const TrussTables tables(s);
  EngineModel engine(tables, kFacilities[3].facility(), parse_cost_expression("energy"));
  const Tally t = check_alive_pairs(engine, nullptr);
  expect_admissible(t, "nasa-102 heavy energy");
  EXPECT_GE(t.ratio_sum / static_cast<double>(t.pairs), 0.6);
}

// A bound keeps only the tables its weighted terms read: each from every pose to every unit is
// 393 MB on the 18-ring, where all three were built whatever the cost.
TEST(EngineTables, HoldOnlyWhatTheirTermsRead) {
  const Structure s = io::read_truss_file(truss_path("nasa-102"));
  const Rules rules(s);
  const CostEvaluator costs(s, default_facility());
  const std::size_t pairs = s.units().size() * 6 * s.units().size();  // poses x units
  const RemainingCostBound<1> translation(rules, costs, parse_cost_expression("translation"));
  const RemainingCostBound<1> time(rules, costs, parse_cost_expression("time"));
  const RemainingCostBound<1> all(rules, costs, parse_cost_expression("translation+time+energy"));
  EXPECT_LT(translation.table_bytes(), 2 * pairs * sizeof(double));
  EXPECT_LT(time.table_bytes(), 2 * pairs * sizeof(double));
  EXPECT_GT(all.table_bytes(), 3 * pairs * sizeof(double));
}

// The threads that share the tables' pass over the pairs of poses each keep their own least
// entries, merged after: the bound is the one thread's, bit for bit, along a walk of assembly.
TEST(EngineTables, AreTheSameWhateverTheThreadsThatBuildThem) {
  const Structure s = io::read_truss_file(truss_path("nasa-102"));
  const Rules rules(s);
  const CostEvaluator costs(s, default_facility());
  const CostWeights all = parse_cost_expression("translation+time+energy");
  const RemainingCostBound<1> one(rules, costs, all, 1);
  const RemainingCostBound<1> two(rules, costs, all, 2);
  const RemainingCostBound<1> three(rules, costs, all, 3);
  EXPECT_EQ(one.table_bytes(), two.table_bytes());
  State state;
  int pose = 0;
  for (int step = 0; step < 40; ++step) {
    for (int q = 0; q < static_cast<int>(s.units().size()) * 6; q += 7) {
      for (const double inertia : {0.0, 150.0, 4000.0}) {
        const double h = one.lower_bound(state, q, inertia, 5);
        ASSERT_EQ(two.lower_bound(state, q, inertia, 5), h) << step << " " << q;
        ASSERT_EQ(three.lower_bound(state, q, inertia, 5), h) << step << " " << q;
      }
    }
    int next_rule = -1;
    State next;
    rules.for_each_successor(state, [&](int rule, const State& n, unsigned) {
      if (next_rule < 0 || (rule * 7 + step) % 5 == 0) {
        next_rule = rule;
        next = n;
      }
    });
    if (next_rule < 0) break;
    state = next;
    pose = static_cast<int>(rules.rule(next_rule).unit) * 6;
  }
  EXPECT_GT(pose, 0);
}

// A sum of motion terms prices each remaining unit's entry whole: along a walk of assembly of the
// NASA truss the bound of 0.03 rotation + translation is never below the weighted sum of the two
// terms' own bounds, and above it at most nodes (where the entries that each term's bound counts
// free, pure turns or steps at one heading, add up). (Admissibility is checked above.)
TEST(EngineTables, AMixOfMotionTermsPricesTheEntriesWhole) {
  const Structure s = io::read_truss_file(truss_path("nasa-102"));
  const Rules rules(s);
  const CostEvaluator costs(s, default_facility());
  const RemainingCostBound<1> mixed(rules, costs,
                                    parse_cost_expression("0.03*rotation+translation"));
  const RemainingCostBound<1> rotation(rules, costs, parse_cost_expression("rotation"));
  const RemainingCostBound<1> translation(rules, costs, parse_cost_expression("translation"));
  int nodes = 0;
  int above = 0;
  for (int walk = 0; walk < 20; ++walk) {
    State state;
    for (int step = 0; step < 60; ++step) {
      for (int q = 0; q < static_cast<int>(s.units().size()) * 6; q += 5) {
        const double sum = 0.03 * rotation.lower_bound(state, q, 0.0, 0) +
                           translation.lower_bound(state, q, 0.0, 0);
        const double h = mixed.lower_bound(state, q, 0.0, 0);
        if (!std::isfinite(sum)) {  // a unit left that no pose reaches: no plan
          ASSERT_FALSE(std::isfinite(h));
          continue;
        }
        ASSERT_GE(h, sum - 1e-9 * (1.0 + sum)) << walk << " " << step << " " << q;
        ++nodes;
        above += h > sum * (1.0 + 1e-6) ? 1 : 0;
      }
      int next_rule = -1;
      State next;
      rules.for_each_successor(state, [&](int rule, const State& n, unsigned) {
        if (next_rule < 0 || (rule * 7 + step + walk) % 5 == 0) {
          next_rule = rule;
          next = n;
        }
      });
      if (next_rule < 0) break;
      state = next;
    }
  }
  EXPECT_GT(nodes, 2000);
  EXPECT_GT(above, nodes / 2) << above << " of " << nodes;
}

TEST(EngineTables, KeepTheWeightsTheyWereGiven) {
  // The cost model and the bound kept a reference to the weights, so one built from a temporary
  // read a dead object (AddressSanitizer: stack use after scope). Each now keeps its own copy.
  const Structure s = io::read_truss_file(truss_path("nasa-102"));
  const Rules rules(s);
  const CostEvaluator costs(s, default_facility());
  const detail::TaskCostModel<1> model(rules, costs, parse_cost_expression("translation"));
  const RemainingCostBound<1> bound(rules, costs, parse_cost_expression("2*translation"));
  EXPECT_EQ(model.weights().expression, "translation");
  const int from = 0;
  const int to = 6 * 5 + 3;
  EXPECT_DOUBLE_EQ(model.motion(from, to, 0.0),
                   costs.translation(model.pose(from), model.pose(to)));
  // Every unit is still to be visited from the empty state, so the bound is positive.
  EXPECT_GT(bound.lower_bound(State{}, from, 0.0, 0), 0.0);
}

// The large shipped trusses: their programme takes a second or two a run. The NASA truss on the
// free table and at 90 degrees (at 30 only 325 pairs a run have a plan on, against 534,931 that
// have none), the 3 x 8 strip on the free table (the travel limits are checked above too).
const TrussCase kNasa{"nasa-102.json", [] { return io::read_truss_file(truss_path("nasa-102")); }};
const TrussCase kStrip{"strip-3x8.json",
                       [] { return io::read_truss_file(truss_path("strip-3x8")); }};
INSTANTIATE_TEST_SUITE_P(Large, AssemblyBoundAtAlivePairs,
                         testing::Combine(testing::Values(kNasa),
                                          testing::Values(kFacilities[0], kFacilities[2]),
                                          testing::ValuesIn(kObjectives)),
                         alive_case_name);
INSTANTIATE_TEST_SUITE_P(Strip, AssemblyBoundAtAlivePairs,
                         testing::Combine(testing::Values(kStrip), testing::Values(kFacilities[0]),
                                          testing::ValuesIn(kObjectives)),
                         alive_case_name);

// ---------------------------------------------------------------------------------------------
// Small trusses, V from the independent recursion: every completable state at every reachable
// pose, and every node of the removing phases.

const TrussCase kSmallTrusses[] = {
    {"hexagon1_top", [] { return generate::hexagon(1, LargeFace::Top); }},
    {"hexagon1_bottom", [] { return generate::hexagon(1, LargeFace::Bottom); }},
    {"parallelogram3x3_top", [] { return generate::parallelogram(3, 3, LargeFace::Top); }},
    {"parallelogram3x3_bottom", [] { return generate::parallelogram(3, 3, LargeFace::Bottom); }},
    {"triangle3_top", [] { return generate::triangle(3, LargeFace::Top); }},
    {"triangle3_bottom", [] { return generate::triangle(3, LargeFace::Bottom); }},
};

class BoundsOnSmallTrusses : public testing::TestWithParam<std::tuple<TrussCase, FacilityCase>> {
 protected:
  /// Calls f(engine, brute, what) for each objective on the truss and facility of the run, with
  /// the recursion `brute` on the same costs, `what` naming the three.
  template <typename F>
  void for_each_objective(F&& f) {
    const auto& [truss, facility] = GetParam();
    const Structure s = truss.make();
    ASSERT_EQ(StateLayout(s).word_count(), 1);
    const TrussTables tables(s);
    for (const CostWeights& w : objectives()) {
      EngineModel engine(tables, facility.facility(), w);
      Oracle brute(s, engine.costs, engine.weights);
      f(engine, brute, truss.name + " " + facility.name + " " + w.expression);
    }
  }
};

TEST_P(BoundsOnSmallTrusses, InstallingBoundNeverExceedsTheOptimumAtAnyCompletableState) {
  for_each_objective([](EngineModel& engine, Oracle& brute, const std::string& what) {
    // The programme's V at the alive pairs equals the recursion's (checked inside); their h <= V
    // is part of the tally below, over every completable state and reachable pose.
    check_alive_pairs(engine, &brute);
    Tally tally;
    const int poses = static_cast<int>(engine.model.pose_count());
    for (const auto& layer : engine.backward.layers) {
      for (const State& state : layer) {
        // From the empty state only a teardown installs after a pose: checked below.
        if (state.none()) continue;
        const std::vector<PieceId> pieces =
            pieces_of(engine.structure, replay_key(engine.rules, state));
        for (int pose = 0; pose < poses; ++pose) {
          if (!engine.model.reachable(pose)) continue;
          tally.add(engine.assembly_bound(state, pose),
                    brute.completion(pieces, 0, engine.model.pose(pose)),
                    [&] { return where(engine, state, pose); });
        }
      }
    }
    // A teardown rebuilds from its fixture after the last removal's pose.
    RestructurePlanner<1> planner(engine.rules, engine.backward, engine.costs, engine.weights);
    const PieceId fixture = planner.default_fixture();
    ASSERT_NE(fixture, kNone);
    for (int pose = 0; pose < poses; ++pose) {
      if (!engine.model.reachable(pose)) continue;
      tally.add(engine.assembly_bound(State{}, pose),
                brute.completion({}, fixture, engine.model.pose(pose)),
                [&] { return where(engine, State{}, pose); });
    }
    expect_admissible(tally, what + " installing");
  });
}

/// A node of a removing phase: what is installed after the removal `last`.
struct RemovalNode {
  std::string key;
  PlannedTask last;
};

/// Every node the removals from `start` reach (the fixture stays unless it is the last piece),
/// with every reachable pose of a removal that leads there.
std::vector<RemovalNode> removal_nodes(const Structure& s, const CostEvaluator& costs,
                                       const std::vector<PieceId>& start, PieceId fixture) {
  AssemblyReplay replay(s);
  for (PieceId p : start)
    replay.install(p);
  std::vector<RemovalNode> nodes;
  std::set<std::string> seen = {replay.key()};
  std::vector<std::string> frontier = {replay.key()};
  while (!frontier.empty()) {
    const std::string key = frontier.back();
    frontier.pop_back();
    AssemblyReplay at(s);
    for (PieceId p : pieces_of(s, key))
      at.install(p);
    for (PieceId p = 0; p < static_cast<PieceId>(s.pieces().size()); ++p) {
      if (!at.installed(p)) continue;
      at.remove(p);
      const AssemblyReplay::Verdict verdict = at.check(p);
      if ((at.installed(fixture) || at.empty()) && verdict.feasible()) {
        for (Hour d : verdict.directions) {
          if (!costs.reachable({s.piece(p).cell, d})) continue;
          PlannedTask last{p, verdict.role, d, TaskAction::Remove};
          nodes.push_back({at.key(), last});
        }
        if (seen.insert(at.key()).second) frontier.push_back(at.key());
      }
      at.install(p);
    }
  }
  return nodes;
}

/// h <= V at every node of `job`'s removing phase from `start`.
void check_removal_nodes(Tally& tally, const Structure& s, EngineModel& engine,
                         const RestructurePlanner<1>& planner, Oracle& brute,
                         RestructurePlanner<1>::Job job, Oracle::Job brute_job,
                         const std::vector<PieceId>& start, PieceId fixture,
                         StrutId strut = kNone) {
  for (const RemovalNode& node : removal_nodes(s, engine.costs, start, fixture)) {
    const std::vector<PieceId> installed = pieces_of(s, node.key);
    const Pose pose{s.piece(node.last.piece).cell, node.last.direction};
    tally.add(planner.removal_bound(job, installed, node.last, strut),
              brute.run(brute_job, installed, fixture, strut, pose), [&] {
                return "after removing piece " + std::to_string(node.last.piece) + " from " +
                       to_string(node.last.direction) + ", " + std::to_string(installed.size()) +
                       " pieces left";
              });
  }
}

/// States to resume from, as pieces, as a depth-first walk of the assembly from `fixture` meets
/// them: up to `count` dead ends (states that can no longer be completed, one task past one that
/// can; a resumption removes pieces first) and up to `count` states that can be completed.
std::vector<std::vector<PieceId>> resume_starts(EngineModel& engine, PieceId fixture,
                                                std::size_t count) {
  CompletionOracle<1> oracle(engine.rules, engine.backward);
  std::vector<std::vector<PieceId>> dead_ends, completable;
  std::set<State> seen;
  std::vector<State> frontier = {first_piece_state(engine.rules, fixture)};
  while (!frontier.empty() && (dead_ends.size() < count || completable.size() < count)) {
    const State s = frontier.back();
    frontier.pop_back();
    engine.rules.for_each_successor(s, [&](int, const State& next, unsigned) {
      if (!seen.insert(next).second) return;
      const bool alive = oracle.can_complete(next);
      auto& out = alive ? completable : dead_ends;
      if (out.size() < count && next != engine.rules.complete_state())
        out.push_back(pieces_of(engine.structure, replay_key(engine.rules, next)));
      if (alive) frontier.push_back(next);
    });
  }
  dead_ends.insert(dead_ends.end(), completable.begin(), completable.end());
  return dead_ends;
}

TEST_P(BoundsOnSmallTrusses, RemovalBoundsNeverExceedTheOptimumOfRepairAndResume) {
  using Job = RestructurePlanner<1>::Job;
  for_each_objective([](EngineModel& engine, Oracle& brute, const std::string& what) {
    const Structure& s = engine.structure;
    RestructurePlanner<1> planner(engine.rules, engine.backward, engine.costs, engine.weights);
    const PieceId fixture = planner.default_fixture();
    ASSERT_NE(fixture, kNone);
    const std::vector<PieceId> complete = s.complete_piece_list();
    const auto& held = s.piece(fixture).struts;

    Tally disassembly, repair, teardown, resume;
    check_removal_nodes(disassembly, s, engine, planner, brute, Job::Disassemble,
                        Oracle::Job::Disassemble, complete, fixture);
    check_removal_nodes(teardown, s, engine, planner, brute, Job::TeardownAndRebuild,
                        Oracle::Job::Teardown, complete, fixture);
    // Every strut the fixture does not hold (the others are a teardown's).
    for (StrutId strut = 0; strut < static_cast<StrutId>(s.struts().size()); ++strut) {
      if (std::find(held.begin(), held.end(), strut) != held.end()) continue;
      check_removal_nodes(repair, s, engine, planner, brute, Job::Repair, Oracle::Job::Repair,
                          complete, fixture, strut);
    }
    const std::vector<std::vector<PieceId>> starts = resume_starts(engine, fixture, 16);
    for (const std::vector<PieceId>& start : starts)
      check_removal_nodes(resume, s, engine, planner, brute, Job::Resume, Oracle::Job::Resume,
                          start, fixture);
    expect_admissible(disassembly, what + " disassembly");
    expect_admissible(repair, what + " repair");
    expect_admissible(teardown, what + " teardown");
    expect_admissible(resume, what + " resume");
  });
}

INSTANTIATE_TEST_SUITE_P(Bounds, BoundsOnSmallTrusses,
                         testing::Combine(testing::ValuesIn(kSmallTrusses),
                                          testing::ValuesIn(kFacilities)),
                         [](const auto& info) {
                           return std::get<0>(info.param).name + "_" +
                                  std::string(std::get<1>(info.param).name);
                         });

}  // namespace
}  // namespace trussplan
