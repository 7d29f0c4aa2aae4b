// `trussplan draw`: pictures of a truss (docs/drawings.md): its hexagonal grid, a state with its
// feasible next tasks and a chosen task's clearance line, a whole plan, as SVG or PNG; and the
// state graph around a state as DOT.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "output_file.hpp"
#include "piece_spec.hpp"
#include "structure_source.hpp"
#include "subcommands.hpp"
#include "trussplan/io/drawings.hpp"
#include "trussplan/io/errors.hpp"
#include "trussplan/io/plan_file.hpp"
#include "trussplan/io/state_file.hpp"

namespace trussplan::apps {
namespace {

enum class Format { Svg, Png, Dot };

struct DrawOptions {
  StructureSource source;
  std::string state_file;
  std::vector<std::string> installed;
  std::string plan_file;
  int steps = -1;
  bool options = false;
  std::string choose;
  int graph_depth = -1;
  std::string format;
  std::string output;
};

Format output_format(const DrawOptions& options) {
  if (!options.format.empty()) {
    if (options.format == "svg") return Format::Svg;
    if (options.format == "png") return Format::Png;
    if (options.format == "dot") return Format::Dot;
    throw UsageError("--format " + options.format + ": expected svg, png or dot");
  }
  std::string ext = std::filesystem::path(options.output).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".svg") return Format::Svg;
  if (ext == ".png") return Format::Png;
  if (ext == ".dot" || ext == ".gv") return Format::Dot;
  throw UsageError("-o " + options.output + ": unknown extension \"" + ext +
                   "\" (use .svg, .png or .dot, or give --format)");
}

/// The task --choose names, "CELL:PIECE" or "CELL:PIECE@HOUR", if the rules allow it now.
PlannedTask chosen_task(const Structure& s, const std::string& spec,
                        const std::vector<io::DrawnTask>& feasible) {
  const auto at = spec.find('@');
  const PieceId piece = parse_piece_spec(s, "--choose", spec.substr(0, at));
  std::optional<Hour> hour;
  if (at != std::string::npos) {
    int clock = 0;
    if (!parse_int(std::string_view(spec).substr(at + 1), clock) || !Hour::is_clock_value(clock))
      throw UsageError("--choose " + spec + ": the hour after @ must be 2, 4, ..., 12");
    hour = Hour::from_clock(clock);
  }
  const auto it = std::find_if(feasible.begin(), feasible.end(),
                               [piece](const io::DrawnTask& o) { return o.piece == piece; });
  if (it == feasible.end()) {
    throw UsageError("--choose " + spec + ": " + piece_label(s.piece(piece)) +
                     " is not a feasible task in this state");
  }
  PlannedTask task;
  task.piece = piece;
  task.role = it->role;
  task.direction = it->directions.front();
  if (hour) {
    if (std::find(it->directions.begin(), it->directions.end(), *hour) == it->directions.end()) {
      std::string allowed;
      for (Hour h : it->directions)
        allowed += (allowed.empty() ? "" : ", ") + to_string(h);
      throw UsageError("--choose " + spec + ": " + piece_label(s.piece(piece)) +
                       " cannot be approached from " + to_string(*hour) + " now (only from " +
                       allowed + ")");
    }
    task.direction = *hour;
  }
  return task;
}

std::vector<PieceId> pieces_after(const io::PlanDocument& plan, int steps) {
  std::vector<PieceId> pieces = plan.scenario.start;
  for (int k = 0; k < steps; ++k) {
    const PlannedTask& t = plan.tasks[static_cast<std::size_t>(k)];
    if (t.action == TaskAction::Install) {
      pieces.push_back(t.piece);
    } else {
      pieces.erase(std::remove(pieces.begin(), pieces.end(), t.piece), pieces.end());
    }
  }
  return pieces;
}

ExitCode run_draw(const DrawOptions& options) {
  if (options.output.empty()) throw UsageError("-o OUT is required (.svg, .png or .dot)");
  const Format format = output_format(options);
  const int sources = (options.plan_file.empty() ? 0 : 1) + (options.state_file.empty() ? 0 : 1) +
                      (options.installed.empty() ? 0 : 1);
  if (sources > 1) throw UsageError("give at most one of --state, --installed and --plan");
  if (options.steps >= 0 && options.plan_file.empty())
    throw UsageError("--steps counts the tasks of --plan FILE");
  if (options.graph_depth >= 0 && format != Format::Dot)
    throw UsageError("--graph writes DOT: give -o FILE.dot or --format dot");
  if (options.graph_depth == 0 || options.graph_depth > 6)
    throw UsageError("--graph " + std::to_string(options.graph_depth) + ": depth 1 to 6");

  std::shared_ptr<const Structure> structure;
  std::optional<io::PlanDocument> plan;
  std::vector<PieceId> installed;
  std::string described;
  if (!options.plan_file.empty()) {
    plan = io::read_plan_file(options.plan_file);
    structure = plan->structure;
    const int total = static_cast<int>(plan->tasks.size());
    if (options.steps > total) {
      throw UsageError(
          fmt::format("--steps {}: {} has {} tasks", options.steps, options.plan_file, total));
    }
    if (options.steps >= 0) {
      installed = pieces_after(*plan, options.steps);
      described = fmt::format("after {} of {} tasks of {}", options.steps, total,
                              std::filesystem::path(options.plan_file).filename().string());
    }
  } else {
    structure = std::make_shared<const Structure>(options.source.load());
    if (!options.state_file.empty()) {
      installed = io::read_state_file(options.state_file, *structure);
      described = std::filesystem::path(options.state_file).filename().string();
    }
    if (!options.installed.empty())
      installed = parse_piece_specs(*structure, "--installed", options.installed);
  }
  const Structure& s = *structure;
  if (const std::string problem = io::state_problem(s, installed); !problem.empty()) {
    if (!options.state_file.empty()) throw io::InputError(options.state_file, "installed", problem);
    if (!options.plan_file.empty()) throw io::InputError(options.plan_file, "tasks", problem);
    throw UsageError("--installed: " + problem);
  }

  const bool whole_plan = plan && options.steps < 0;
  if (whole_plan && (options.options || !options.choose.empty() || format == Format::Dot)) {
    throw UsageError("--options, --choose and DOT draw a state: give --steps K with --plan");
  }
  std::string bytes;
  std::string what;
  if (format == Format::Dot) {
    if (options.options || !options.choose.empty())
      throw UsageError("--options and --choose draw pictures, not DOT");
    const int depth = options.graph_depth < 0 ? 1 : options.graph_depth;
    Budget budget;
    budget.max_memory_bytes = default_memory_budget();
    budget.max_resident_bytes = budget.max_memory_bytes;
    bytes = io::state_graph_dot(s, installed, depth, budget);
    what = fmt::format("the state graph to depth {} around {} installed pieces", depth,
                       installed.size());
  } else {
    const io::ChartFormat chart =
        format == Format::Svg ? io::ChartFormat::Svg : io::ChartFormat::Png;
    if (whole_plan) {
      bytes = io::render_plan(s, plan->tasks, plan->scenario, chart);
      what = fmt::format("the plan's {} tasks", plan->tasks.size());
    } else if (installed.empty() && !options.options && options.choose.empty() &&
               options.steps < 0 && options.state_file.empty()) {
      bytes = io::render_grid(s, chart);
      what = fmt::format("the grid of {} units", s.units().size());
    } else {
      io::StateDrawing drawing;
      drawing.installed = installed;
      if (!described.empty()) {
        drawing.title = (s.name().empty() ? "truss" : s.name()) + ": " + described;
        if (!plan) {
          drawing.title += fmt::format(", {} of {} tasks done", installed.size(), s.task_count());
        }
      }
      const std::vector<io::DrawnTask> feasible = io::feasible_tasks(s, installed);
      if (!options.choose.empty()) drawing.chosen = chosen_task(s, options.choose, feasible);
      if (options.options) {
        drawing.options = feasible;
        for (std::size_t k = 0; k < drawing.options.size(); ++k) {
          io::DrawnTask& o = drawing.options[k];
          o.label = std::to_string(k + 1);
          std::string hours;
          for (Hour h : o.directions)
            hours += (hours.empty() ? "" : ",") + to_string(h);
          std::cout << fmt::format("{:>3}  {:<10} {:<22} from {}\n", k + 1,
                                   piece_label(s.piece(o.piece)), to_string(o.role), hours);
        }
      }
      bytes = io::render_state(s, drawing, chart);
      what = fmt::format("a state of {} installed pieces", installed.size());
      if (options.options) what += fmt::format(", {} feasible tasks", feasible.size());
    }
  }
  write_output(options.output, bytes);
  if (!is_stdout(options.output))
    std::cout << fmt::format("wrote {} ({}, {} bytes)\n", options.output, what, bytes.size());
  return ExitCode::kSuccess;
}

}  // namespace

Subcommand add_draw_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "draw",
      "Draw the grid, a state (options, a task's clearance line) or a plan as SVG/PNG, or the "
      "state graph around a state as DOT");
  auto options = std::make_shared<DrawOptions>();
  options->source.add_options(*command);
  command->add_option("--state", options->state_file,
                      "State file: the installed pieces (docs/state-format.md)");
  command->add_option("--installed", options->installed,
                      "The installed pieces, CELL:PIECE each (e.g. 1,1:P8 0,0:T)");
  command->add_option("--plan", options->plan_file,
                      "A plan file (its truss): the whole plan, or with --steps a state of it");
  command
      ->add_option("--steps", options->steps, "With --plan: draw the state after this many tasks")
      ->check(count_check());
  command->add_flag("--options", options->options,
                    "Outline (and list) the feasible next tasks, numbered");
  command->add_option("--choose", options->choose,
                      "CELL:PIECE[@HOUR]: draw this feasible task's clearance line and approach "
                      "(default hour: its first feasible one)");
  command->add_option("--graph", options->graph_depth,
                      "DOT: the state graph to this depth of successors and predecessors (1-6, "
                      "default 1)");
  command->add_option("--format", options->format,
                      "svg, png or dot (default: from the extension of -o)");
  command
      ->add_option("-o,--output", options->output, "The file to write (-: stdout, with --format)")
      ->check(output_path_check());
  return {command, [options] { return run_draw(*options); }};
}

}  // namespace trussplan::apps
