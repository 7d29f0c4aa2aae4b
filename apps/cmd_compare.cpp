// `trussplan compare`: the optimal plan under each cost term and what each costs under every
// term (the comparison matrix), and the exact Pareto front of two terms with the plan behind each
// point; as a table, JSON, plan files and charts.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "output_file.hpp"
#include "piece_spec.hpp"
#include "run_control.hpp"
#include "structure_source.hpp"
#include "subcommands.hpp"
#include "term_comparison.hpp"
#include "term_list.hpp"
#include "trussplan/io/atomic_write.hpp"
#include "trussplan/io/charts.hpp"
#include "trussplan/io/facility_file.hpp"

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

void write_charts(const CompareOptions& options, const Structure& s,
                  const std::vector<CostTerm>& terms, const std::vector<OptimalPlan>& plans,
                  const std::pair<CostTerm, CostTerm>& pair, const FrontChart* front) {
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
  chart.subtitle = front->subtitle;
  chart.x_label = term_heading(pair.first);
  chart.y_label = term_heading(pair.second);
  chart.points = front->points;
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

  ComparisonRequest request;
  request.terms = terms;
  request.pareto = pair;
  request.first_piece = first;
  request.first_text = options.first;
  request.enumeration = options.control.enumeration_options(budget, progress.get());
  TermComparison comparison = compare_terms(s, costs, request);
  if (comparison.stopped_before_plans || comparison.infeasible) {
    progress.reset();
    std::cout << comparison.text;
    return comparison.infeasible ? ExitCode::kInfeasible : RunControl::exit_code(comparison.status);
  }
  if (!options.plans_dir.empty()) {
    for (const auto& [name, text] : comparison.plan_files)
      io::write_file_atomically(fs::path(options.plans_dir) / name, text);
  }
  if (!options.charts_dir.empty() && !comparison.plans.empty()) {
    write_charts(options, s, terms, comparison.plans, pair,
                 comparison.chart ? &*comparison.chart : nullptr);
    comparison.text += "charts written to " + options.charts_dir + "\n";
  }
  progress.reset();  // clears the bar before the tables are printed
  const std::string json_text = comparison.json.dump(2) + "\n";
  if (!options.output.empty()) write_output(options.output, json_text);
  if (!is_stdout(options.output)) std::cout << (options.json ? json_text : comparison.text);
  return RunControl::exit_code(comparison.status);
}

}  // namespace

Subcommand add_compare_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "compare",
      "The optimal plan under each cost term and its cost under every term, and the Pareto front "
      "of two terms (exact; past 64 state bits its supported points)");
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
