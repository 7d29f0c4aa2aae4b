// `trussplan resume`: the minimum-cost completion of a partial structure (a state file, pieces
// on the command line, or the first steps of a plan), escaping a dead end first when it is one.
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <optional>

#include "output_file.hpp"
#include "restructure_session.hpp"
#include "trussplan/io/plan_file.hpp"
#include "trussplan/io/text_format.hpp"

namespace trussplan::apps {
namespace {

struct ResumeOptions : RestructureOptions {
  std::string state_file;
  std::vector<std::string> installed;
  std::string plan_file;
  std::optional<int> steps;  // of --plan's tasks done; all when not given
};

StartingPoint starting_point(const ResumeOptions& options) {
  const int sources = (options.plan_file.empty() ? 0 : 1) + (options.state_file.empty() ? 0 : 1) +
                      (options.installed.empty() ? 0 : 1);
  if (sources != 1)
    throw UsageError("give one of --state FILE, --installed PIECE... or --plan FILE");
  if (options.steps && options.plan_file.empty())
    throw UsageError("--steps counts the tasks of --plan FILE");
  if (!options.plan_file.empty()) {
    return starting_point_from_plan(io::read_plan_file(options.plan_file), options.plan_file,
                                    options.steps);
  }
  return starting_point_from_pieces(std::make_shared<const Structure>(options.source.load()),
                                    options.state_file, options.installed, "--installed");
}

ExitCode run_resume(const ResumeOptions& options) {
  const StartingPoint start = starting_point(options);
  const Structure& s = *start.structure;
  CostOptions cost = options.cost;
  if (start.cost && !options.cost.cost_given()) cost.cost = *start.cost;
  const CostWeights weights = cost.weights();
  const Facility facility =
      start.facility && options.cost.facility_file.empty() ? *start.facility : cost.facility();
  const CostEvaluator costs(s, facility);
  // The fixture: the plan's, else the first listed piece an assembly can start with.
  return with_restructure_session(options, s, costs, weights, start.fixture, [&](auto& session) {
    const PieceId fixture = resume_fixture(session, start, "--fixture", options.fixture);
    const PlanResult result =
        session.planner.resume(start.installed, start.previous, fixture, session.budget);
    emit_plan(s, costs, weights, result, nullptr, options.output, options.json);
    const bool table = !options.json && !is_stdout(options.output);
    const std::string installed = io::counted(start.installed.size(), "piece") + " installed";
    if (table && result.status == PlanStatus::Optimal) {
      const int removed = PlanScenario::removals_before_install(result.tasks);
      if (removed == 0) {
        std::cout << fmt::format("{} ({}) can be completed: nothing comes off\n", start.described,
                                 installed);
      } else {
        std::string pieces;
        for (int k = 0; k < removed; ++k)
          pieces += (k ? ", " : "") + piece_label(s.piece(result.tasks[k].piece));
        // A completable state may still be completed more cheaply with pieces off first (they
        // blocked approach directions, or a cheaper order needs them later).
        if (session.planner.completable(start.installed)) {
          std::cout << fmt::format(
              "{} ({}) can be completed, but taking {} off first is cheaper: {}\n", start.described,
              installed, removed, pieces);
        } else {
          std::cout << fmt::format(
              "{} ({}) is a dead end: the cheapest escape takes {} off first: {}\n",
              start.described, installed, removed, pieces);
        }
      }
    }
    if (table && result.status == PlanStatus::Infeasible) {
      std::cout << "no removals lead to a state from which the truss can be completed (the "
                   "fixture "
                << piece_label(s.piece(fixture))
                << " comes off only as the last piece, and a rebuild starts with it)\n";
    }
    return exit_code_of(result);
  });
}

}  // namespace

Subcommand add_resume_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "resume",
      "The minimum-cost completion of a partial structure; a dead end loses the cheapest pieces "
      "first");
  auto options = std::make_shared<ResumeOptions>();
  options->add_options(*command);
  command->add_option("--state", options->state_file,
                      "State file: the installed pieces (docs/state-format.md)");
  command->add_option("--installed", options->installed,
                      "The installed pieces, CELL:PIECE each (e.g. 1,1:P8 0,0:T), in an order "
                      "that installs them");
  command->add_option("--plan", options->plan_file,
                      "Resume a plan file (its truss, facility and cost) after --steps tasks");
  command
      ->add_option("--steps", options->steps,
                   "With --plan: how many of its tasks were done (default: all)")
      ->check(count_check());
  command->add_option("-o,--output", options->output, "Write the plan file (JSON) here (-: stdout)")
      ->check(output_path_check());
  command->add_flag("--json", options->json, "Print the plan file to stdout instead of the table");
  return {command, [options] { return run_resume(*options); }};
}

}  // namespace trussplan::apps
