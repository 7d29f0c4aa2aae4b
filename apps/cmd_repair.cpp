// `trussplan repair`: the minimum-cost replacement of one faulty strut (removals, replacement,
// reinstallation), or with --all-struts the survey of every strut's repair, worst first.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "output_file.hpp"
#include "restructure_session.hpp"
#include "trussplan/io/plan_file.hpp"
#include "trussplan/io/text_format.hpp"

namespace trussplan::apps {
namespace {

struct RepairOptions : RestructureOptions {
  std::string strut;
  bool all_struts = false;
};

template <int W>
ExitCode repair_one(const RepairOptions& options, RestructureSession<W>& session) {
  const Structure& s = session.structure;
  const StrutId strut = parse_strut(s, "--strut", options.strut);
  const RepairRun run = repair_strut(session, strut);
  const PlanResult& result = run.result;
  if (result.status != PlanStatus::Optimal) {
    emit_plan(s, session.costs, session.weights, result, nullptr, options.output, options.json);
    return exit_code_of(result);
  }
  const PlanResult& teardown = *run.teardown;
  const RepairPhases& phases = *run.phases;
  const std::string& text = run.file_text;
  if (!options.output.empty()) write_output(options.output, text);
  if (options.json || is_stdout(options.output)) {
    if (!is_stdout(options.output)) std::cout << text;
    return exit_code_of(result);
  }
  std::cout << io::plan_table(s, session.costs, session.weights, result, nullptr, run.replay);
  std::cout << io::wrap_long_lines(fmt::format(
      "repair of strut {} ({}): {} of {} pieces come off; removal {} (the first removal pays "
      "nothing), replacement {}, reinstallation {} ({})\n",
      strut, strut_ends(s, strut), phases.removed, s.task_count(),
      io::format_quantity(phases.removal), io::format_quantity(phases.replacement),
      io::format_quantity(phases.reinstallation), session.weights.expression));
  if (teardown.status == PlanStatus::Optimal) {
    const double saving = teardown.objective - result.objective;
    std::cout << fmt::format(
        "a full teardown and rebuild costs {}: the repair saves {} ({:.1f} %)\n",
        io::format_quantity(teardown.objective), io::format_quantity(saving),
        teardown.objective > 0 ? 100.0 * saving / teardown.objective : 0.0);
  } else {
    // A stopped comparison still bounds the teardown's cost, and with it the saving.
    std::cout << io::wrap_long_lines(fmt::format(
        "the teardown and rebuild to compare with was stopped ({}): it costs between {} and {}, "
        "so the repair saves between {} and {}\n",
        to_string(teardown.run_status), io::format_quantity(teardown.lower_bound),
        io::format_quantity(teardown.upper_bound),
        io::format_quantity(teardown.lower_bound - result.objective),
        io::format_quantity(teardown.upper_bound - result.objective)));
  }
  return exit_code_of(result);
}

struct SurveyRow {
  StrutId strut;
  RepairPhases phases;
  double cost;
};

template <int W>
ExitCode survey(const RepairOptions& options, RestructureSession<W>& session) {
  const Structure& s = session.structure;
  const std::unique_ptr<ProgressObserver> progress = options.control.progress();
  std::vector<SurveyRow> rows;
  const std::size_t count = s.struts().size();
  if (progress) progress->begin("repairs", count);
  RunStatus stopped = RunStatus::Complete;
  for (StrutId k = 0; k < static_cast<StrutId>(count); ++k) {
    const PlanResult r = session.planner.repair(k, session.fixture, session.budget);
    if (r.status == PlanStatus::Incomplete) {
      stopped = r.run_status;
      break;
    }
    if (r.status != PlanStatus::Optimal) {
      throw CommandFailure(ExitCode::kInfeasible,
                           fmt::format("strut {} ({}) cannot be repaired", k, strut_ends(s, k)));
    }
    rows.push_back(
        {k, phases_of(session.weights, r, io::replay_plan(s, session.costs, r)), r.objective});
    if (progress) progress->advance(static_cast<std::uint64_t>(k) + 1);
  }
  if (progress) progress->end();
  std::stable_sort(rows.begin(), rows.end(), [](const SurveyRow& a, const SurveyRow& b) {
    if (a.cost != b.cost) return a.cost > b.cost;
    return a.phases.removed > b.phases.removed;
  });
  std::string csv = "strut,from,to,pieces_removed,cost,removal,replacement,reinstallation\n";
  nlohmann::ordered_json j;
  j["truss"] = s.name();
  j["cost"] = session.weights.expression;
  j["fixture"] = piece_label(s.piece(session.fixture));
  j["complete"] = stopped == RunStatus::Complete;
  auto& list = j["repairs"] = nlohmann::ordered_json::array();
  std::string table =
      fmt::format("{:>5}  {:<17} {:>7} {:>12} {:>12} {:>12} {:>14}\n", "strut", "nodes", "removed",
                  "cost", "removal", "replacement", "reinstallation");
  for (const SurveyRow& row : rows) {
    const Strut& st = s.strut(row.strut);
    const Cell a = s.node(st.a).cell;
    const Cell b = s.node(st.b).cell;
    csv += fmt::format("{},\"{}\",\"{}\",{},{},{},{},{}\n", row.strut, to_string(a), to_string(b),
                       row.phases.removed, row.cost, row.phases.removal, row.phases.replacement,
                       row.phases.reinstallation);
    nlohmann::ordered_json item = {
        {"strut", row.strut}, {"from", {a.i, a.j}}, {"to", {b.i, b.j}}, {"cost", row.cost}};
    item.update(phases_json(row.phases));
    list.push_back(std::move(item));
    table += fmt::format("{:>5}  {:<17} {:>7} {:>12.6g} {:>12.6g} {:>12.6g} {:>14.6g}\n", row.strut,
                         strut_ends(s, row.strut), row.phases.removed, row.cost, row.phases.removal,
                         row.phases.replacement, row.phases.reinstallation);
  }
  if (!options.output.empty()) write_output(options.output, csv);
  if (options.json) {
    std::cout << j.dump(2) << "\n";
  } else if (!is_stdout(options.output)) {
    std::cout << fmt::format(
        "{}: repair of every strut, cost {}, fixture {}, worst first ({} of {} struts)\n", s.name(),
        session.weights.expression, piece_label(s.piece(session.fixture)), rows.size(), count);
    std::cout << table;
  }
  if (stopped != RunStatus::Complete) {
    std::cout << "stopped after " << rows.size() << " struts: " << to_string(stopped) << "\n";
    return RunControl::exit_code(stopped);
  }
  return ExitCode::kSuccess;
}

ExitCode run_repair(const RepairOptions& options) {
  if (options.all_struts == !options.strut.empty()) {
    throw UsageError("give either --strut ID|I,J-K,L or --all-struts");
  }
  const Structure s = options.source.load();
  const CostWeights weights = options.cost.weights();
  const CostEvaluator costs(s, options.cost.facility());
  return with_restructure_session(options, s, costs, weights, kNone, [&](auto& session) {
    session.require_fixture_can_hold_the_truss();
    return options.all_struts ? survey(options, session) : repair_one(options, session);
  });
}

}  // namespace

Subcommand add_repair_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "repair",
      "The minimum-cost replacement of a faulty strut, or (--all-struts) every strut's, worst "
      "first");
  auto options = std::make_shared<RepairOptions>();
  options->add_options(*command);
  command->add_option("--strut", options->strut,
                      "The faulty strut: its id (as plan files give it) or its nodes' cells, "
                      "I,J-K,L (e.g. 0,0-2,0)");
  command->add_flag("--all-struts", options->all_struts,
                    "Plan the repair of every strut and print the table, worst first");
  command
      ->add_option("-o,--output", options->output,
                   "Write the plan file (JSON) here; with --all-struts the table as CSV (-: "
                   "stdout, instead of the table)")
      ->check(output_path_check());
  command->add_flag("--json", options->json, "Print JSON to stdout instead of the table");
  return {command, [options] { return run_repair(*options); }};
}

}  // namespace trussplan::apps
