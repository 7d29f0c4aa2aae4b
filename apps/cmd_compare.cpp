// `trussplan compare`: the optimal plan under each cost term and what each costs under every
// term (the comparison matrix), and the exact Pareto front of two terms with the plan behind each
// point; as a table, JSON, plan files and charts.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "output_file.hpp"
#include "piece_spec.hpp"
#include "run_control.hpp"
#include "structure_source.hpp"
#include "subcommands.hpp"
#include "term_list.hpp"
#include "trussplan/io/atomic_write.hpp"
#include "trussplan/io/charts.hpp"
#include "trussplan/io/facility_file.hpp"
#include "trussplan/io/plan_file.hpp"
#include "trussplan/search/pareto.hpp"
#include "trussplan/search/planner.hpp"

namespace trussplan::apps {
namespace {

namespace fs = std::filesystem;
using ordered_json = nlohmann::ordered_json;

struct CompareOptions {
  StructureSource source;
  RunControl control;
  std::string terms = "rotation,translation,time,energy";
  std::string pareto = "rotation,translation";
  std::string first;
  std::string facility_file;
  std::string output;
  std::string charts_dir;
  std::string chart_format = "svg";
  std::string plans_dir;
  bool json = false;
};

struct OptimalPlan {
  CostTerm term;
  PlanResult result;
  CostVector totals{};
};

CostVector totals_of(const Structure& s, const CostEvaluator& costs,
                     const std::vector<PlannedTask>& tasks) {
  CostVector totals{};
  for (const CostVector& c : task_cost_breakdown(s, costs, tasks)) {
    for (std::size_t t = 0; t < totals.size(); ++t)
      totals[t] += c[t];
  }
  return totals;
}

ordered_json number_or_null(double v) {
  return std::isfinite(v) ? ordered_json(v) : ordered_json();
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

/// "T^(0,0)@12 P8(1,1)@2 ...": piece and approach hour of every task.
std::string tasks_line(const Structure& s, const std::vector<PlannedTask>& tasks) {
  std::string out;
  for (const PlannedTask& t : tasks) {
    if (!out.empty()) out += ' ';
    out += piece_label(s.piece(t.piece)) + "@" + std::to_string(t.direction.clock());
  }
  return out;
}

std::string format_cost(double v) {
  return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string("inf");
}

std::string term_heading(CostTerm t) {
  return std::string(to_string(t)) + " (" + unit_of(t) + ")";
}

/// `plan` for a Pareto point or an optimum, as a plan file the checker replays.
void write_plan_file(const fs::path& file, const Structure& s, const CostEvaluator& costs,
                     const CostWeights& weights, const PlanResult& result) {
  io::write_file_atomically(file, io::plan_json(s, costs, weights, result).dump(2) + "\n");
}

void write_charts(const CompareOptions& options, const Structure& s,
                  const std::vector<CostTerm>& terms, const std::vector<OptimalPlan>& plans,
                  const std::pair<CostTerm, CostTerm>& pair, const ParetoResult* front) {
  const fs::path dir = options.charts_dir;
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) throw io::OutputError(dir, "cannot create the directory: " + error.message());
  std::vector<io::ChartFormat> formats;
  if (options.chart_format != "png") formats.push_back(io::ChartFormat::Svg);
  if (options.chart_format != "svg") formats.push_back(io::ChartFormat::Png);
  const std::string name = s.name().empty() ? "truss" : s.name();

  io::BarChart bars;
  bars.title = "What optimising one term costs in the others: " + name;
  bars.subtitle =
      "each bar: the plan's total of a term divided by that term's optimum (1 = optimal)";
  bars.y_label = "cost / optimum of the term";
  bars.reference = 1.0;
  bars.reference_label = "optimum";
  for (CostTerm t : terms)
    bars.series.push_back(to_string(t));
  for (const OptimalPlan& p : plans) {
    bars.groups.push_back(std::string("min ") + to_string(p.term) + " plan");
    std::vector<double> row;
    for (const OptimalPlan& column : plans) {
      const double optimum = column.totals[index_of(column.term)];
      const double v = p.totals[index_of(column.term)];
      row.push_back(optimum > 0.0 ? v / optimum : (v <= 0.0 ? 1.0 : INFINITY));
    }
    bars.values.push_back(std::move(row));
  }
  for (io::ChartFormat f : formats) {
    const std::string ext = f == io::ChartFormat::Svg ? ".svg" : ".png";
    io::write_file_atomically(dir / ("matrix" + ext), io::render_bar_chart(bars, f));
  }
  if (front == nullptr) return;
  io::ParetoChart chart;
  chart.title = "Pareto front of " + std::string(to_string(pair.first)) + " and " +
                to_string(pair.second) + ": " + name;
  chart.subtitle = std::to_string(front->points.size()) +
                   " plans, exact (bi-objective dynamic programming); no plan is cheaper in both";
  chart.x_label = term_heading(pair.first);
  chart.y_label = term_heading(pair.second);
  for (const ParetoPoint& p : front->points)
    chart.points.emplace_back(p.first, p.second);
  for (io::ChartFormat f : formats) {
    const std::string ext = f == io::ChartFormat::Svg ? ".svg" : ".png";
    io::write_file_atomically(
        dir / (std::string("pareto-") + to_string(pair.first) + "-" + to_string(pair.second) + ext),
        io::render_pareto_chart(chart, f));
  }
}

ExitCode run_compare(const CompareOptions& options) {
  const Structure s = options.source.load();
  const std::vector<CostTerm> terms = parse_term_list("--terms", options.terms);
  const std::vector<CostTerm> pair_terms = parse_term_list("--pareto", options.pareto);
  if (pair_terms.size() != 2) {
    throw UsageError("--pareto " + options.pareto +
                     ": expected two different terms, e.g. "
                     "rotation,translation");
  }
  const std::pair<CostTerm, CostTerm> pair{pair_terms[0], pair_terms[1]};
  Facility facility = default_facility();
  if (!options.facility_file.empty()) facility = io::read_facility_file(options.facility_file);
  const CostEvaluator costs(s, facility);
  std::optional<PieceId> first;
  if (!options.first.empty()) first = parse_piece_spec(s, "--first", options.first);
  const Budget budget = options.control.budget();
  std::unique_ptr<ProgressObserver> progress = options.control.progress();
  if (!options.plans_dir.empty()) {
    std::error_code error;
    fs::create_directories(options.plans_dir, error);
    if (error) {
      throw io::OutputError(options.plans_dir, "cannot create the directory: " + error.message());
    }
  }

  return dispatch_word_count(StateLayout(s).word_count(), [&](auto words) -> ExitCode {
    constexpr int W = decltype(words)::value;
    const RuleTables<W> rules(s);
    const LayeredStates<W> backward =
        enumerate_backward(rules, options.control.enumeration_options(budget, progress.get()));
    if (backward.summary.status != RunStatus::Complete) {
      progress.reset();
      std::cout << "stopped while finding the states that can still be completed: "
                << to_string(backward.summary.status) << "\n";
      return RunControl::exit_code(backward.summary.status);
    }
    CompletionOracle<W> oracle(rules, backward);  // one completable set for every term's plan
    ordered_json j;
    j["structure"] = s.name();
    j["tasks"] = s.task_count();
    j["first_piece"] = first ? ordered_json(options.first) : ordered_json();
    std::ostringstream text;
    text << (s.name().empty() ? "(unnamed structure)" : s.name()) << ": " << s.task_count()
         << " tasks, first piece " << (first ? options.first : std::string("free")) << "\n";

    // 1. The optimum of each term, and each optimal plan's totals under every term.
    std::vector<OptimalPlan> plans;
    RunStatus stopped = RunStatus::Complete;
    for (CostTerm term : terms) {
      PlanOptions plan;
      plan.weights = single_term_weights(term);
      plan.method = term == CostTerm::Rotation || term == CostTerm::Translation
                        ? PlanMethod::AStar
                        : PlanMethod::DynamicProgramming;
      plan.first_piece = first;
      plan.budget = budget;
      plan.progress = progress.get();
      OptimalPlan p{term, plan_assembly(rules, oracle, costs, plan), {}};
      if (p.result.status == PlanStatus::Infeasible) {
        progress.reset();
        std::cout << text.str() << "no complete assembly exists\n";
        return ExitCode::kInfeasible;
      }
      if (p.result.status != PlanStatus::Optimal) {
        stopped = p.result.run_status;
        text << "stopped while optimising " << to_string(term) << ": " << to_string(stopped)
             << "\n";
        break;
      }
      p.totals = totals_of(s, costs, p.result.tasks);
      plans.push_back(std::move(p));
    }
    // A term has many optimal plans in general; each row is the one that costs least in the
    // other terms, their totals summed relative to their optima: the lexicographic minimum of
    // (the row's term, that sum), by the Pareto engine keeping one label per node.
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
      lex.budget = budget;
      const ParetoResult best = pareto_front(rules, backward, costs, lex);
      if (best.run_status != RunStatus::Complete) {
        stopped = best.run_status;
        text << "stopped while choosing among the plans optimal under " << to_string(p.term) << ": "
             << to_string(stopped) << "\n";
        break;
      }
      if (best.points.empty())
        throw std::logic_error("no lexicographic optimum of a feasible truss");
      const CostVector totals = totals_of(s, costs, best.points.front().tasks);
      const double optimum = p.totals[index_of(p.term)];
      if (std::abs(totals[index_of(p.term)] - optimum) > 1e-6 * std::max(1.0, std::abs(optimum))) {
        throw std::logic_error(std::string("the lexicographic plan is not optimal under ") +
                               to_string(p.term));
      }
      p.result.tasks = best.points.front().tasks;
      p.totals = totals;
    }
    if (!options.plans_dir.empty()) {
      for (const OptimalPlan& p : plans) {
        write_plan_file(
            fs::path(options.plans_dir) / (std::string("min-") + to_string(p.term) + ".json"), s,
            costs, single_term_weights(p.term), p.result);
      }
    }
    auto& plans_json = j["plans"] = ordered_json::array();
    text << "\nThe optimal plan under each term (rows) and its total under every term (columns);\n"
            "of a term's optimal plans, the row is the one whose other --terms totals, each\n"
            "divided by its optimum, sum least. In brackets: the total divided by the column\n"
            "term's optimum.\n";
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
        totals[to_string(t)] = number_or_null(v);
        for (const OptimalPlan& column : plans) {
          if (column.term != t) continue;
          const double optimum = column.totals[index_of(t)];
          const double ratio = optimum > 0.0 ? v / optimum : (v <= 0.0 ? 1.0 : INFINITY);
          cell += " [" + (std::isfinite(ratio) ? fmt::format("{:.3f}", ratio) : "inf") + "]";
          relative[to_string(t)] = number_or_null(ratio);
        }
        text << fmt::format("{:>24}", cell);
      }
      text << "\n";
      plans_json.push_back({{"optimised", to_string(p.term)},
                            {"method", p.result.method},
                            {"seconds", p.result.stats.seconds},
                            {"totals", totals},
                            {"relative_to_optimum", relative},
                            {"tasks", tasks_json(s, p.result.tasks)}});
    }

    // 2. The Pareto front of the two chosen terms.
    std::optional<ParetoResult> front;
    if (stopped == RunStatus::Complete) {
      ParetoOptions po;
      po.first_term = pair.first;
      po.second_term = pair.second;
      po.first_piece = first;
      po.budget = budget;
      po.progress = progress.get();
      front = pareto_front(rules, backward, costs, po);
      ordered_json pj;
      pj["terms"] = {to_string(pair.first), to_string(pair.second)};
      pj["status"] = to_string(front->run_status);
      pj["seconds"] = front->stats.seconds;
      pj["labels"] = front->stats.labels;
      pj["max_labels_per_node"] = front->stats.max_labels;
      pj["nodes"] = front->stats.nodes;
      pj["memory_bytes"] = front->stats.memory_bytes;
      auto& points = pj["points"] = ordered_json::array();
      text << "\nPareto front of " << term_heading(pair.first) << " and "
           << term_heading(pair.second) << ": ";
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
        text << fmt::format("{:>4} {:>18} {:>18}  {}\n", "#", term_heading(pair.first),
                            term_heading(pair.second), "plan (piece@approach hour)");
        for (std::size_t k = 0; k < front->points.size(); ++k) {
          const ParetoPoint& p = front->points[k];
          // Every point is checked: its plan replays and its recomputed totals are the point.
          if (const auto v = find_violation(s, p.tasks)) {
            throw std::logic_error("Pareto point " + std::to_string(k + 1) +
                                   " does not replay: " + v->problem);
          }
          const CostVector totals = totals_of(s, costs, p.tasks);
          const auto off = [](double x, double y) {
            return std::abs(x - y) > 1e-6 * std::max(1.0, std::abs(y));
          };
          if (off(totals[index_of(pair.first)], p.first) ||
              off(totals[index_of(pair.second)], p.second)) {
            throw std::logic_error("Pareto point " + std::to_string(k + 1) +
                                   ": the replayed plan costs differ from the point");
          }
          text << fmt::format("{:>4} {:>18} {:>18}  {}\n", k + 1, format_cost(p.first),
                              format_cost(p.second), tasks_line(s, p.tasks));
          ordered_json point;
          point[to_string(pair.first)] = p.first;
          point[to_string(pair.second)] = p.second;
          ordered_json all;
          for (CostTerm t : kAllCostTerms)
            all[to_string(t)] = number_or_null(totals[index_of(t)]);
          point["totals"] = all;
          point["tasks"] = tasks_json(s, p.tasks);
          points.push_back(std::move(point));
          if (!options.plans_dir.empty()) {
            // The plan file's words: the engine is dynamic programming (bi-objective), and the
            // plan is Pareto-optimal, which the file's single objective cannot say: "feasible".
            PlanResult r;
            r.status = PlanStatus::Feasible;
            r.method = "dp";
            r.tasks = p.tasks;
            r.objective = r.upper_bound = p.first;
            r.lower_bound = p.first;
            write_plan_file(fs::path(options.plans_dir) / fmt::format("pareto-{:03}.json", k + 1),
                            s, costs, single_term_weights(pair.first), r);
          }
        }
        text << "every point's plan replays, and its totals recomputed from the plan are the "
                "point\n";
      }
      j["pareto"] = pj;
    }
    if (!options.charts_dir.empty() && !plans.empty()) {
      const bool complete = front && front->run_status == RunStatus::Complete;
      write_charts(options, s, terms, plans, pair, complete ? &*front : nullptr);
      text << "charts written to " << options.charts_dir << "\n";
    }
    progress.reset();  // clears the bar before the tables are printed
    j["status"] = to_string(stopped);
    const std::string json_text = j.dump(2) + "\n";
    if (!options.output.empty()) write_output(options.output, json_text);
    if (!is_stdout(options.output)) std::cout << (options.json ? json_text : text.str());
    return RunControl::exit_code(stopped);
  });
}

}  // namespace

Subcommand add_compare_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "compare",
      "The optimal plan under each cost term and its cost under every term, and the exact Pareto "
      "front of two terms");
  auto options = std::make_shared<CompareOptions>();
  options->source.add_options(*command);
  options->control.add_options(*command);
  command
      ->add_option("--terms", options->terms,
                   "Terms to optimise one by one, comma-separated (rotation, translation, time, "
                   "energy, stability; all = the five)")
      ->capture_default_str();
  command
      ->add_option("--pareto", options->pareto,
                   "The two terms of the Pareto front, comma-separated")
      ->capture_default_str();
  command->add_option("--first", options->first, "The first piece, CELL:PIECE (e.g. 1,1:P8)");
  command->add_option("--facility", options->facility_file,
                      "Facility file (default: data/facility/nasa-langley.json's values)");
  command
      ->add_option("-o,--output", options->output,
                   "Write the comparison as JSON here (-: stdout, instead of the tables)")
      ->check(output_path_check());
  command->add_flag("--json", options->json, "Print the comparison as JSON instead of tables");
  command
      ->add_option("--charts", options->charts_dir,
                   "Write matrix.svg and pareto-A-B.svg (the bar chart and the front) here")
      ->check(output_path_check());
  command->add_option("--chart-format", options->chart_format, "Chart files: svg, png or both")
      ->check(CLI::IsMember({"svg", "png", "both"}))
      ->capture_default_str();
  command
      ->add_option("--plans", options->plans_dir,
                   "Write every optimal plan (min-TERM.json) and the plan behind every Pareto "
                   "point (pareto-NNN.json) here as plan files")
      ->check(output_path_check());
  return {command, [options] { return run_compare(*options); }};
}

}  // namespace trussplan::apps
