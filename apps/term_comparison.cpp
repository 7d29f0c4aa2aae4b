#include "term_comparison.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "byte_size.hpp"
#include "plan_run.hpp"
#include "trussplan/io/plan_file.hpp"
#include "trussplan/search/completion_oracle.hpp"
#include "trussplan/search/pareto.hpp"
#include "trussplan/search/reference_rules.hpp"
#include "trussplan/search/supported_front.hpp"

namespace trussplan::apps {
namespace {

using ordered_json = nlohmann::ordered_json;

CostVector totals_of(const Structure& s, const CostEvaluator& costs,
                     const std::vector<PlannedTask>& tasks) {
  CostVector totals{};
  for (const CostVector& c : task_cost_breakdown(s, costs, tasks)) {
    for (std::size_t t = 0; t < totals.size(); ++t)
      totals[t] += c[t];
  }
  return totals;
}

ordered_json tasks_json(const Structure& s, const std::vector<PlannedTask>& tasks) {
  ordered_json out = ordered_json::array();
  for (const PlannedTask& t : tasks) {
    out.push_back({{"piece", piece_label(s.piece(t.piece))},
                   {"role", to_string(t.role)},
                   {"direction", t.direction.clock()}});
  }
  return out;
}

/// How many tasks of a front point's plan its row shows: a whole plan (37 tasks on the NASA
/// truss, 91 on the 3-ring) made every row hundreds of characters long. -o and --plans have it.
constexpr std::size_t kTasksShown = 8;

/// "T^(0,0)@12 P8(1,1)@2 ... (+29 more)": piece and approach hour of the first tasks.
std::string tasks_line(const Structure& s, const std::vector<PlannedTask>& tasks) {
  std::string out;
  for (std::size_t k = 0; k < std::min(tasks.size(), kTasksShown); ++k) {
    if (!out.empty()) out += ' ';
    out += piece_label(s.piece(tasks[k].piece)) + "@" + std::to_string(tasks[k].direction.clock());
  }
  if (tasks.size() > kTasksShown) out += fmt::format(" ... (+{} more)", tasks.size() - kTasksShown);
  return out;
}

std::string format_cost(double v) {
  return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string("inf");
}

/// Each plan as a plan file, and the matrix: each row's totals under every term, in brackets
/// each divided by the column term's row total; `heading` says what the rows are.
void write_plans(const Structure& s, const CostEvaluator& costs,
                 const std::vector<OptimalPlan>& plans, const std::string& heading,
                 std::ostringstream& text, ordered_json& j, TermComparison& out) {
  for (const OptimalPlan& p : plans) {
    out.plan_files.emplace_back(std::string("min-") + to_string(p.term) + ".json",
                                plan_file_text(s, costs, single_term_weights(p.term), p.result));
  }
  auto& plans_json = j["plans"] = ordered_json::array();
  text << heading;
  text << fmt::format("{:<18}", "plan");
  for (CostTerm t : kAllCostTerms)
    text << fmt::format("{:>24}", term_heading(t));
  text << "\n";
  for (const OptimalPlan& p : plans) {
    text << fmt::format("{:<18}", std::string("min ") + to_string(p.term));
    ordered_json totals;
    ordered_json relative;
    for (CostTerm t : kAllCostTerms) {
      const double v = p.totals[index_of(t)];
      std::string cell = format_cost(v);
      totals[to_string(t)] = io::number_or_null(v);
      for (const OptimalPlan& column : plans) {
        if (column.term != t) continue;
        const double optimum = column.totals[index_of(t)];
        const double ratio = optimum > 0.0 ? v / optimum : (v <= 0.0 ? 1.0 : INFINITY);
        cell += " [" + (std::isfinite(ratio) ? fmt::format("{:.3f}", ratio) : "inf") + "]";
        relative[to_string(t)] = io::number_or_null(ratio);
      }
      text << fmt::format("{:>24}", cell);
    }
    text << "\n";
    plans_json.push_back({{"optimised", to_string(p.term)},
                          {"method", p.result.method},
                          {"seconds", p.result.stats.seconds},
                          {"status", to_string(p.result.status)},
                          {"lower_bound", io::number_or_null(p.result.lower_bound)},
                          {"totals", totals},
                          {"relative_to_optimum", relative},
                          {"tasks", tasks_json(s, p.result.tasks)}});
  }
}

/// The options of the plan of one term alone.
PlanOptions term_plan_options(const ComparisonRequest& request, CostTerm term, PlanMethod method,
                              const Budget& budget) {
  PlanOptions plan;
  plan.weights = single_term_weights(term);
  plan.method = method;
  plan.first_piece = request.first_piece;
  plan.budget = budget;
  plan.progress = request.enumeration.progress;
  plan.threads = request.enumeration.threads;
  return plan;
}

/// The report's first line and the JSON's structure fields.
void start_report(const Structure& s, const ComparisonRequest& request, ordered_json& j,
                  std::ostringstream& text) {
  const bool first = request.first_piece.has_value();
  j["structure"] = s.name();
  j["tasks"] = s.task_count();
  j["first_piece"] = first ? ordered_json(request.first_text) : ordered_json();
  text << (s.name().empty() ? "(unnamed structure)" : s.name()) << ": " << s.task_count()
       << " tasks, first piece " << (first ? request.first_text : std::string("free")) << "\n";
}

/// The chart of a front's points (exact or supported: each has `first` and `second`).
template <typename Points>
FrontChart front_chart(const Points& points, std::string subtitle) {
  FrontChart chart{{}, std::move(subtitle)};
  for (const auto& p : points)
    chart.points.emplace_back(p.first, p.second);
  return chart;
}

/// Which engine gave a front: the exact one, or the supported points of weighted sums.
enum class FrontKind { Exact, Supported };

/// The front table's heading; the supported points' has a status column.
std::string front_table_heading(const std::pair<CostTerm, CostTerm>& pair, FrontKind kind) {
  return fmt::format("{:>4} {:>18} {:>18}  {}{}\n", "#", term_heading(pair.first),
                     term_heading(pair.second),
                     kind == FrontKind::Supported ? fmt::format("{:<15} ", "proven") : "",
                     "plan (piece@approach hour; -o and --plans have it whole)");
}

/// Front point k (from 0), checked: its plan replays and its totals recomputed from the plan are
/// the point. Then its row of the table, its JSON and its plan file pareto-NNN.json.
void write_front_point(const Structure& s, const CostEvaluator& costs,
                       const std::pair<CostTerm, CostTerm>& pair, std::size_t k, double first,
                       double second, const std::vector<PlannedTask>& tasks, FrontKind kind,
                       bool pareto_optimal, std::ostringstream& text, ordered_json& points,
                       TermComparison& out) {
  if (const auto v = find_violation(s, tasks)) {
    throw std::logic_error("Pareto point " + std::to_string(k + 1) +
                           " does not replay: " + v->problem);
  }
  const CostVector totals = totals_of(s, costs, tasks);
  const auto off = [](double x, double y) {
    return std::abs(x - y) > 1e-6 * std::max(1.0, std::abs(y));
  };
  if (off(totals[index_of(pair.first)], first) || off(totals[index_of(pair.second)], second)) {
    throw std::logic_error("Pareto point " + std::to_string(k + 1) +
                           ": the replayed plan costs differ from the point");
  }
  const std::string proven =
      kind == FrontKind::Exact
          ? std::string()
          : fmt::format("{:<15} ", pareto_optimal ? "Pareto-optimal" : "not proven");
  text << fmt::format("{:>4} {:>18} {:>18}  {}{}\n", k + 1, format_cost(first), format_cost(second),
                      proven, tasks_line(s, tasks));
  ordered_json point;
  point[to_string(pair.first)] = first;
  point[to_string(pair.second)] = second;
  point["pareto_optimal"] = pareto_optimal;
  ordered_json all;
  for (CostTerm t : kAllCostTerms)
    all[to_string(t)] = io::number_or_null(totals[index_of(t)]);
  point["totals"] = all;
  point["tasks"] = tasks_json(s, tasks);
  points.push_back(std::move(point));
  // The plan file's words: the engine (bi-objective DP, or A* on a weighted sum), and a plan
  // that is a point of the front, which the file's single objective cannot say: "feasible".
  PlanResult r;
  r.status = PlanStatus::Feasible;
  r.method = kind == FrontKind::Exact ? "dp" : "astar";
  r.tasks = tasks;
  r.objective = r.upper_bound = first;
  r.lower_bound = first;
  out.plan_files.emplace_back(fmt::format("pareto-{:03}.json", k + 1),
                              plan_file_text(s, costs, single_term_weights(pair.first), r));
}

/// The supported points of the front of the request's two terms past one state word: each
/// weighted sum solved by A* on the lazy oracle; a term alone is the row already planned for it.
template <int W>
SupportedFront supported_front_past_one_word(const Structure& s, const CostEvaluator& costs,
                                             const ComparisonRequest& request,
                                             const RuleTables<W>& rules,
                                             CompletionOracle<W>& oracle,
                                             const std::vector<OptimalPlan>& rows) {
  const CostTerm first = request.pareto.first;
  const CostTerm second = request.pareto.second;
  const WeightedSolver solve = [&](const CostWeights& weights, const Budget& budget) {
    for (const OptimalPlan& row : rows) {
      if (single_term_weights(row.term).weights == weights.weights) return row.result;
    }
    PlanOptions plan = term_plan_options(request, first, PlanMethod::AStar, budget);
    plan.weights = weights;
    return plan_assembly(rules, oracle, costs, plan);
  };
  const FrontObjectives objectives = [&](const std::vector<PlannedTask>& tasks) {
    const CostVector totals = totals_of(s, costs, tasks);
    return std::pair{totals[index_of(first)], totals[index_of(second)]};
  };
  SupportedFrontOptions options;
  options.first = single_term_weights(first);
  options.second = single_term_weights(second);
  options.budget = request.enumeration.budget;
  return supported_front(solve, objectives, options);
}

/// "0.02 rotation + translation": the terms of positive weight, a weight of 1 left out.
std::string weighted_terms(double w1, CostTerm first, double w2, CostTerm second) {
  std::string out;
  for (const auto& [w, term] : {std::pair{w1, first}, std::pair{w2, second}}) {
    if (w <= 0.0) continue;
    if (!out.empty()) out += " + ";
    out += (w == 1.0 ? std::string() : fmt::format("{:.6g} ", w)) + to_string(term);
  }
  return out;
}

/// The supported front's table, its JSON ("pareto") and its points' plan files.
void write_supported_front(const Structure& s, const CostEvaluator& costs,
                           const std::pair<CostTerm, CostTerm>& pair, const SupportedFront& front,
                           std::ostringstream& text, ordered_json& j, TermComparison& out) {
  const std::size_t proven = static_cast<std::size_t>(
      std::count_if(front.points.begin(), front.points.end(),
                    [](const SupportedPoint& p) { return p.pareto_optimal; }));
  ordered_json pj;
  pj["terms"] = {to_string(pair.first), to_string(pair.second)};
  pj["method"] = "supported points (A* on weighted sums)";
  pj["status"] = to_string(front.run_status);
  pj["seconds"] = front.seconds;
  pj["solves"] = front.solves;
  auto& points = pj["points"] = ordered_json::array();
  text << "\nPareto front of " << term_heading(pair.first) << " and " << term_heading(pair.second)
       << ": its supported points, each the proven optimum of a weighted sum of the two\n("
       << (front.run_status == RunStatus::Complete
               ? std::string("all found")
               : std::string("incomplete: ") + to_string(front.run_status))
       << "; " << front.solves << " A* solves, " << fmt::format("{:.2f}", front.seconds) << " s); "
       << proven << " of " << front.points.size() << " plans proven Pareto-optimal\n";
  if (!front.points.empty()) text << front_table_heading(pair, FrontKind::Supported);
  for (std::size_t k = 0; k < front.points.size(); ++k) {
    const SupportedPoint& p = front.points[k];
    write_front_point(s, costs, pair, k, p.first, p.second, p.tasks, FrontKind::Supported,
                      p.pareto_optimal, text, points, out);
  }
  auto& cuts = pj["cuts"] = ordered_json::array();
  for (const FrontCut& c : front.cuts) {
    cuts.push_back(
        {{"weights",
          {{to_string(pair.first), c.weight_first}, {to_string(pair.second), c.weight_second}}},
         {"bound", io::number_or_null(c.bound)},
         {"tight", c.tight}});
    text << (&c == &front.cuts.front() ? "proven, no plan has " : ",\n                    ")
         << weighted_terms(c.weight_first, pair.first, c.weight_second, pair.second) << " < "
         << format_cost(c.bound);
  }
  if (!front.cuts.empty()) text << "\n";
  if (!front.points.empty()) {
    text << "every point's plan replays, and its totals recomputed from the plan are the point\n";
  }
  text << "The front's other points, if any, lie above the segments joining the supported ones: "
          "past one state word\n(64 bits) the completable states are not enumerated, and the "
          "exact front's dynamic programming needs them.\n";
  pj["reason"] =
      "past one state word the exact front's dynamic programming needs every "
      "completable state; the points between two supported ones are not searched for";
  j["pareto"] = pj;
  if (!front.points.empty()) {
    out.chart = front_chart(front.points, std::to_string(front.points.size()) +
                                              " supported points, " + std::to_string(proven) +
                                              " proven Pareto-optimal (A* on weighted sums)");
  }
}

/// A row optimal under one of the front's two terms takes the front's Pareto-optimal plan of the
/// same optimum where it is cheaper in the other term (an end's refinement): of the term's
/// optimal plans the rows show one no other dominates in the two, as far as the front found.
void take_refined_ends(const Structure& s, const CostEvaluator& costs,
                       const std::pair<CostTerm, CostTerm>& pair, const SupportedFront& front,
                       std::vector<OptimalPlan>& rows) {
  for (OptimalPlan& row : rows) {
    if (row.result.status != PlanStatus::Optimal) continue;
    if (row.term != pair.first && row.term != pair.second) continue;
    const bool first = row.term == pair.first;
    const CostTerm other = first ? pair.second : pair.first;
    const double optimum = row.totals[index_of(row.term)];
    for (const SupportedPoint& p : front.points) {
      const double own = first ? p.first : p.second;
      const double cheaper = first ? p.second : p.first;
      if (p.pareto_optimal && std::abs(own - optimum) <= 1e-9 * std::max(1.0, std::abs(optimum)) &&
          cheaper < row.totals[index_of(other)]) {
        row.result.tasks = p.tasks;
        row.totals = totals_of(s, costs, p.tasks);
      }
    }
  }
}

/// Past one state word the completable states are not enumerated (the 3-ring has 5.8 x 10^8 of
/// them): each term's plan comes from A* on the lazy completion oracle, proven optimal or, at
/// its equal share of the time limit, the best plan found and the proven bounds on the optimum.
/// The Pareto front gets the supported points (supported_front.hpp) in a share of its own.
/// Choosing among a term's optimal plans the one cheapest in the others takes every completable
/// state: the rows are each term's plan found, or for the front's two terms its refined end.
template <int W>
void compare_past_one_word(const Structure& s, const CostEvaluator& costs,
                           const ComparisonRequest& request, const RuleTables<W>& rules,
                           TermComparison& out) {
  CompletionOracle<W> oracle(rules);
  ordered_json j;
  std::ostringstream text;
  start_report(s, request, j, text);
  RunStatus stopped = RunStatus::Complete;
  bool all_optimal = true;
  for (std::size_t k = 0; k < request.terms.size(); ++k) {
    const CostTerm term = request.terms[k];
    // A* only: dynamic programming needs every alive state.
    // The Pareto front's supported points get a share like each term's.
    const PlanOptions plan =
        term_plan_options(request, term, PlanMethod::AStar,
                          request.enumeration.budget.share_of_time(request.terms.size() + 1 - k));
    OptimalPlan p{term, plan_assembly(rules, oracle, costs, plan), {}};
    if (p.result.status == PlanStatus::Infeasible) {
      out.infeasible = true;
      out.text = text.str() + "no complete assembly exists\n";
      return;
    }
    const PlanResult& r = p.result;
    text << fmt::format("{:<12}", to_string(term));
    if (r.status == PlanStatus::Optimal) {
      text << "optimum " << format_cost(r.objective) << " (" << r.stats.states_expanded
           << " A* expansions, " << fmt::format("{:.2f}", r.stats.seconds) << " s)\n";
    } else {
      all_optimal = false;
      if (r.run_status == RunStatus::Interrupted) stopped = r.run_status;
      if (stopped == RunStatus::Complete) stopped = r.run_status;
      text << "stopped (" << to_string(r.run_status) << ") after "
           << fmt::format("{:.2f}", r.stats.seconds) << " s: the optimum is between "
           << format_cost(r.lower_bound) << " and " << format_cost(r.upper_bound)
           << (r.tasks.empty() ? " (no plan found)" : "") << "\n";
    }
    if (r.tasks.empty()) continue;
    p.totals = totals_of(s, costs, r.tasks);
    out.plans.push_back(std::move(p));
    if (stopped == RunStatus::Interrupted) break;
  }
  std::optional<SupportedFront> front;
  if (stopped != RunStatus::Interrupted) {
    front = supported_front_past_one_word(s, costs, request, rules, oracle, out.plans);
    if (front->run_status != RunStatus::Complete && stopped != RunStatus::Interrupted)
      stopped = front->run_status;
    take_refined_ends(s, costs, request.pareto, *front, out.plans);
  }
  write_plans(s, costs, out.plans,
              all_optimal
                  ? "\nThe optimal plan found under each term (rows) and its total under every "
                    "term\n(columns). In brackets: the total divided by the column term's "
                    "optimum.\n"
                  : "\nThe best plan found under each term (rows; optimal where the line above "
                    "says so)\nand its total under every term (columns). In brackets: the total "
                    "divided by the\ncolumn term's row total.\n",
              text, j, out);
  if (front) write_supported_front(s, costs, request.pareto, *front, text, j, out);
  j["status"] = to_string(stopped);
  out.status = stopped;
  out.json = std::move(j);
  out.text = text.str();
}

template <int W>
void compare_with(const Structure& s, const CostEvaluator& costs, const ComparisonRequest& request,
                  TermComparison& out) {
  const std::optional<PieceId>& first = request.first_piece;
  const std::pair<CostTerm, CostTerm>& pair = request.pareto;
  const RuleTables<W> rules(s);
  if (rules.layout().word_count() > 1) {
    compare_past_one_word(s, costs, request, rules, out);
    return;
  }
  const LayeredStates<W> backward = enumerate_backward(rules, request.enumeration);
  if (backward.summary.status != RunStatus::Complete) {
    out.status = backward.summary.status;
    out.stopped_before_plans = true;
    out.text = std::string("stopped while finding the states that can still be completed: ") +
               to_string(backward.summary.status) + "\n";
    return;
  }
  CompletionOracle<W> oracle(rules, backward);  // one completable set for every term's plan
  ordered_json j;
  std::ostringstream text;
  start_report(s, request, j, text);

  // 1. The optimum of each term, and each optimal plan's totals under every term.
  std::vector<OptimalPlan>& plans = out.plans;
  RunStatus stopped = RunStatus::Complete;
  for (CostTerm term : request.terms) {
    const PlanOptions plan =
        term_plan_options(request, term, single_term_method(term), request.enumeration.budget);
    OptimalPlan p{term, plan_assembly(rules, oracle, costs, plan), {}};
    if (p.result.status == PlanStatus::Infeasible) {
      out.infeasible = true;
      out.text = text.str() + "no complete assembly exists\n";
      return;
    }
    if (p.result.status != PlanStatus::Optimal) {
      stopped = p.result.run_status;
      text << "stopped while optimising " << to_string(term) << ": " << to_string(stopped) << "\n";
      break;
    }
    p.totals = totals_of(s, costs, p.result.tasks);
    plans.push_back(std::move(p));
  }
  // A term has many optimal plans in general; each row is the one that costs least in the
  // other terms, their totals summed relative to their optima: the lexicographic minimum of
  // (the row's term, that sum), by the Pareto engine keeping one label per node.
  DeflectionsByFixture deflections;  // the rows' passes share their stability analyses
  for (OptimalPlan& p : plans) {
    if (stopped != RunStatus::Complete) break;
    CostWeights others;
    for (const OptimalPlan& o : plans) {
      const double optimum = o.totals[index_of(o.term)];
      if (o.term != p.term && std::isfinite(optimum) && optimum > 0.0) {
        others.weights[index_of(o.term)] = 1.0 / optimum;
      }
    }
    if (std::none_of(others.weights.begin(), others.weights.end(),
                     [](double w) { return w > 0.0; })) {
      continue;
    }
    ParetoOptions lex;
    lex.first_weights = single_term_weights(p.term);
    lex.second_weights = others;
    lex.lexicographic = true;
    lex.first_piece = first;
    lex.budget = request.enumeration.budget;
    lex.threads = request.enumeration.threads;
    lex.deflections = &deflections;
    const ParetoResult best = pareto_front(rules, backward, costs, lex);
    if (best.run_status != RunStatus::Complete) {
      stopped = best.run_status;
      text << "stopped while choosing among the plans optimal under " << to_string(p.term) << ": "
           << to_string(stopped) << "\n";
      break;
    }
    if (best.points.empty()) throw std::logic_error("no lexicographic optimum of a feasible truss");
    const CostVector totals = totals_of(s, costs, best.points.front().tasks);
    const double optimum = p.totals[index_of(p.term)];
    if (std::abs(totals[index_of(p.term)] - optimum) > 1e-6 * std::max(1.0, std::abs(optimum))) {
      throw std::logic_error(std::string("the lexicographic plan is not optimal under ") +
                             to_string(p.term));
    }
    p.result.tasks = best.points.front().tasks;
    p.totals = totals;
  }
  write_plans(s, costs, plans,
              "\nThe optimal plan under each term (rows) and its total under every term "
              "(columns);\nof a term's optimal plans, the row is the one whose other --terms "
              "totals, each\ndivided by its optimum, sum least. In brackets: the total divided "
              "by the column\nterm's optimum.\n",
              text, j, out);

  // 2. The Pareto front of the two chosen terms.
  std::optional<ParetoResult>& front = out.front;
  if (stopped == RunStatus::Complete) {
    ParetoOptions po;
    po.first_term = pair.first;
    po.second_term = pair.second;
    po.first_piece = first;
    po.budget = request.enumeration.budget;
    po.threads = request.enumeration.threads;
    po.deflections = &deflections;
    po.progress = request.enumeration.progress;
    front = pareto_front(rules, backward, costs, po);
    ordered_json pj;
    pj["terms"] = {to_string(pair.first), to_string(pair.second)};
    pj["method"] = "exact (bi-objective dynamic programming)";
    pj["status"] = to_string(front->run_status);
    pj["seconds"] = front->stats.seconds;
    pj["labels"] = front->stats.labels;
    pj["max_labels_per_node"] = front->stats.max_labels;
    pj["nodes"] = front->stats.nodes;
    pj["memory_bytes"] = front->stats.memory_bytes;
    auto& points = pj["points"] = ordered_json::array();
    text << "\nPareto front of " << term_heading(pair.first) << " and " << term_heading(pair.second)
         << ": ";
    if (front->run_status != RunStatus::Complete) {
      stopped = front->run_status;
      text << "incomplete (" << to_string(stopped) << ") after " << front->stats.labels
           << " labels (" << fmt::format("{:.2f}", front->stats.seconds) << " s)\n";
    } else {
      text << front->points.size() << " plans, exact ("
           << fmt::format("{:.3f} s, {} labels on {} (state, pose) nodes, at most {} on one, {}",
                          front->stats.seconds, front->stats.labels, front->stats.nodes,
                          front->stats.max_labels, format_bytes(front->stats.memory_bytes))
           << ")\n";
      text << front_table_heading(pair, FrontKind::Exact);
      for (std::size_t k = 0; k < front->points.size(); ++k) {
        const ParetoPoint& p = front->points[k];
        write_front_point(s, costs, pair, k, p.first, p.second, p.tasks, FrontKind::Exact, true,
                          text, points, out);
      }
      text << "every point's plan replays, and its totals recomputed from the plan are the "
              "point\n";
      out.chart = front_chart(front->points,
                              std::to_string(front->points.size()) +
                                  " plans, exact (bi-objective dynamic programming); no plan is "
                                  "cheaper in both");
    }
    j["pareto"] = pj;
  }
  j["status"] = to_string(stopped);
  out.status = stopped;
  out.json = std::move(j);
  out.text = text.str();
}

}  // namespace

std::string term_heading(CostTerm t) {
  return std::string(to_string(t)) + " (" + unit_of(t) + ")";
}

TermComparison compare_terms(const Structure& s, const CostEvaluator& costs,
                             const ComparisonRequest& request) {
  TermComparison out;
  dispatch_word_count(StateLayout(s).word_count(), [&](auto words) {
    compare_with<decltype(words)::value>(s, costs, request, out);
  });
  return out;
}

}  // namespace trussplan::apps
