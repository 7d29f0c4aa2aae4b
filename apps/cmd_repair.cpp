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

std::string strut_ends(const Structure& s, StrutId id) {
  const Strut& st = s.strut(id);
  return to_string(s.node(st.a).cell) + "-" + to_string(s.node(st.b).cell);
}

/// "17" (a strut id, as plan files and `info --json` give them) or "I,J-K,L" (the cells of its
/// two nodes, in either order).
StrutId parse_strut(const Structure& s, const std::string& spec) {
  const std::string where = "--strut " + spec;
  const int count = static_cast<int>(s.struts().size());
  int id = 0;
  if (parse_int(spec, id)) {
    if (id < 0 || id >= count) {
      throw UsageError(
          fmt::format("{}: no such strut: the truss has struts 0 to {}", where, count - 1));
    }
    return static_cast<StrutId>(id);
  }
  std::string text = spec;
  std::erase_if(text, [](char c) { return c == '(' || c == ')' || c == ' '; });
  // The dash between the nodes: the first '-' that follows a digit (a cell may be negative).
  std::size_t dash = std::string::npos;
  for (std::size_t k = 1; k < text.size(); ++k) {
    if (text[k] == '-' && std::isdigit(static_cast<unsigned char>(text[k - 1]))) {
      dash = k;
      break;
    }
  }
  Cell ends[2];
  bool ok = dash != std::string::npos;
  const std::string parts[2] = {ok ? text.substr(0, dash) : "", ok ? text.substr(dash + 1) : ""};
  for (int k = 0; k < 2 && ok; ++k) {
    const std::size_t comma = parts[k].find(',');
    ok = comma != std::string::npos && parse_int(parts[k].substr(0, comma), ends[k].i) &&
         parse_int(parts[k].substr(comma + 1), ends[k].j);
  }
  if (!ok) {
    throw UsageError(where + ": expected a strut id (0 to " + std::to_string(count - 1) +
                     ") or the cells of its two nodes, such as 0,0-2,0");
  }
  for (StrutId k = 0; k < static_cast<StrutId>(count); ++k) {
    const Strut& st = s.strut(k);
    const Cell a = s.node(st.a).cell;
    const Cell b = s.node(st.b).cell;
    if ((a == ends[0] && b == ends[1]) || (a == ends[1] && b == ends[0])) return k;
  }
  throw UsageError(where + ": the truss has no strut between nodes " + to_string(ends[0]) +
                   " and " + to_string(ends[1]));
}

/// A repair's cost split into its phases.
struct RepairPhases {
  int removed = 0;
  double removal = 0.0;
  double replacement = 0.0;
  double reinstallation = 0.0;
};

RepairPhases phases_of(const Structure& s, const CostEvaluator& costs, const CostWeights& w,
                       const PlanResult& r) {
  RepairPhases out;
  out.removed = PlanScenario::removals_before_install(r.tasks);
  const std::vector<CostVector> per_task = task_cost_breakdown(s, costs, r.tasks, r.scenario);
  for (std::size_t k = 0; k < per_task.size(); ++k) {
    (static_cast<int>(k) < out.removed ? out.removal : out.reinstallation) +=
        w.combine(per_task[k]);
  }
  out.replacement = w.combine(replacement_costs(costs, r.scenario));
  return out;
}

nlohmann::ordered_json phases_json(const RepairPhases& p) {
  return {{"pieces_removed", p.removed},
          {"removal", p.removal},
          {"replacement", p.replacement},
          {"reinstallation", p.reinstallation}};
}

template <int W>
ExitCode repair_one(const RepairOptions& options, RestructureSession<W>& session) {
  const Structure& s = session.structure;
  const StrutId strut = parse_strut(s, options.strut);
  const PlanResult result = session.planner.repair(strut, session.fixture, session.budget);
  if (result.status != PlanStatus::Optimal) {
    emit_plan(s, session.costs, session.weights, result, nullptr, "", options.json);
    return exit_code_of(result);
  }
  const PlanResult teardown =
      session.planner.teardown_and_rebuild(strut, session.fixture, session.budget);
  const RepairPhases phases = phases_of(s, session.costs, session.weights, result);
  nlohmann::ordered_json j = io::plan_json(s, session.costs, session.weights, result);
  j["phases"] = phases_json(phases);
  if (teardown.status == PlanStatus::Optimal) {
    j["teardown"] = {{"objective", teardown.objective},
                     {"saving", teardown.objective - result.objective}};
  }
  const std::string text = j.dump(2) + "\n";
  if (!options.output.empty()) write_output(options.output, text);
  if (options.json || is_stdout(options.output)) {
    if (!is_stdout(options.output)) std::cout << text;
    return exit_code_of(result);
  }
  std::cout << io::plan_table(s, session.costs, session.weights, result);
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
    std::cout << "the teardown and rebuild to compare with was stopped: "
              << to_string(teardown.run_status) << "\n";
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
    rows.push_back({k, phases_of(s, session.costs, session.weights, r), r.objective});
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
