// `trussplan interactive` (docs/model.md section 8). After every task it shows the state
// on the grid and a numbered menu of the feasible next tasks, ranked by the cost criterion, each
// with its immediate cost, its exact optimal cost-to-go and a dead-end mark (TaskAdvisor); past
// one state word, where a value's search runs out of the answer's time, the best completion found
// and its proven bound. Reads commands line by line from standard input, so it works as well with
// a pipe as with a person.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

#include "output_file.hpp"
#include "plan_common.hpp"
#include "run_control.hpp"
#include "structure_source.hpp"
#include "subcommands.hpp"
#include "trussplan/io/drawings.hpp"
#include "trussplan/io/errors.hpp"
#include "trussplan/io/grid_drawing.hpp"
#include "trussplan/io/plan_file.hpp"
#include "trussplan/io/text_format.hpp"
#include "trussplan/search/advisor.hpp"
#include "trussplan/search/reference_rules.hpp"

namespace trussplan::apps {
namespace {

struct InteractiveOptions {
  StructureSource source;
  RunControl control;
  CostOptions cost;
  std::size_t menu_size = 12;
  std::string output;  // saved to when the session ends, however it ends
};

constexpr std::string_view kCommandHelp =
    "Enter: the system's choice (1) | N: option N | u [N]: undo 1 or N tasks\n"
    "o: follow the optimum to the end | a: the whole menu | q: quit\n"
    "s FILE: save the plan so far | d FILE.svg|.png: draw the state";

/// A cost under the session's weights, with the term's unit when one term is optimised.
class CostFormat {
 public:
  explicit CostFormat(const CostWeights& weights) {
    int used = 0;
    for (CostTerm t : kAllCostTerms) {
      if (weights.uses(t)) {
        ++used;
        if (weights.weights[index_of(t)] == 1.0) unit_ = unit_of(t);
      }
    }
    if (used != 1) unit_.clear();
  }
  static constexpr double kRoundingZero = 1e-9;
  std::string operator()(double value) const {
    if (!(value < std::numeric_limits<double>::infinity())) return "-";
    // A step between two poses at one lab point moves by rounding only (2.2e-16 m).
    if (std::abs(value) < kRoundingZero) value = 0.0;
    const std::string number = fmt::format("{:.6g}", value);
    return unit_.empty() ? number : number + " " + unit_;
  }

 private:
  std::string unit_;
};

template <int W>
class Session {
 public:
  /// `control`: past one state word every answer searches, and each gets --time-limit anew.
  Session(const Structure& s, const CostEvaluator& costs, const CostWeights& weights,
          TaskAdvisor<W>& advisor, const Budget& budget, const RunControl& control,
          std::size_t menu_size, std::string output)
      : s_(s),
        costs_(costs),
        weights_(weights),
        advisor_(advisor),
        session_budget_(budget),
        control_(control),
        answer_budget_(budget),
        menu_size_(menu_size),
        output_(std::move(output)),
        format_(weights),
        grid_cells_(grid_cell_widths(s)) {}

  /// Runs until `q`, the end of input, a stop signal or a budget stop; saves to --output
  /// whichever it was; the exit code.
  ExitCode run() {
    ExitCode code = ExitCode::kSuccess;
    try {
      optimum_ = advisor_.cost_to_go_bounds({}, answer_budget_);
      std::cout << fmt::format("{}: {}; cost {}; {}\n", s_.name(),
                               io::counted(s_.task_count(), "task"), weights_.expression,
                               optimum_.proven()
                                   ? "the optimum is " + format_(optimum_.best)
                                   : fmt::format("the best plan found costs {}, the optimum is "
                                                 "at least {} (not proven in --time-limit)",
                                                 format_(optimum_.best), format_(optimum_.bound)))
                << kCommandHelp << "\n";
      show(false);
      std::string line;
      // A stop signal ends the read at once (run_control.hpp: stop signals interrupt reads).
      while (!interrupted() && (prompt(), std::getline(std::cin, line)) && !interrupted()) {
        start_answer();
        if (!execute(line)) break;
      }
      if (interrupted()) {
        std::cout << "\ninterrupted after " << io::counted(done_.size(), "task") << "\n";
        code = ExitCode::kInterrupted;
      } else {
        std::cout << "\n";
      }
    } catch (const AdvisorStopped& e) {
      std::cout << e.what() << "\n";
      code = RunControl::exit_code(e.status());
    }
    if (!output_.empty()) {
      save(output_);
    } else if (code == ExitCode::kInterrupted && !done_.empty()) {
      std::cout << "nothing saved: -o FILE saves the plan so far however the session ends\n";
    }
    if (code == ExitCode::kSuccess && output_failed_) code = ExitCode::kOutput;
    return code;
  }

 private:
  void prompt() const { std::cout << "> " << std::flush; }
  bool interrupted() const {
    return session_budget_.interrupt != nullptr && session_budget_.interrupt->load();
  }
  /// Past one word each answer is new searches: they get the whole --time-limit, from now. With
  /// one word the tables built by the first answer serve the session, under its budget.
  void start_answer() {
    if (StateLayout(s_).word_count() > 1)
      answer_budget_ = control_.with_deadline_from_now(session_budget_);
  }

  /// One command; false to end the session.
  bool execute(const std::string& line) {
    std::istringstream words(line);
    std::string command;
    words >> command;
    if (command.empty()) return choose(1);
    if (command == "q" || command == "quit") return false;
    if (command == "a") {
      show(true);
      return true;
    }
    if (command == "h" || command == "?" || command == "help") {
      std::cout << kCommandHelp << "\n";
      return true;
    }
    if (command == "u") {
      std::size_t n = 1;
      std::string count;
      if (words >> count && !parse_count(count, n)) {
        std::cout << "u: \"" << count << "\" is not a number of tasks\n";
        return true;
      }
      if (done_.empty()) {
        std::cout << "nothing to undo\n";
        return true;
      }
      n = std::min(n, done_.size());
      done_.resize(done_.size() - n);
      std::cout << fmt::format("undid {} task{}\n", n, n == 1 ? "" : "s");
      show(false);
      return true;
    }
    if (command == "o") return follow_optimum();
    if (command == "s") {
      std::string file;
      std::getline(words >> std::ws, file);
      save(file);
      return true;
    }
    if (command == "d") {
      std::string file;
      std::getline(words >> std::ws, file);
      draw(file);
      return true;
    }
    std::size_t n = 0;
    if (parse_count(command, n)) return choose(n);
    std::cout << "unknown command \"" << command << "\"; " << kCommandHelp << "\n";
    return true;
  }

  static bool parse_count(const std::string& text, std::size_t& n) {
    if (text.empty() || text.size() > 6 ||
        text.find_first_not_of("0123456789") != std::string::npos) {
      return false;
    }
    n = std::stoul(text);
    return true;
  }

  bool choose(std::size_t n) {
    const std::vector<TaskOption> menu = advisor_.options(done_, answer_budget_);
    if (menu.empty()) {
      std::cout << (advisor_.complete(done_) ? "the truss is complete: s FILE saves the plan, q "
                                               "quits\n"
                                             : "no task can be done here: u undoes\n");
      return true;
    }
    if (n < 1 || n > menu.size()) {
      std::cout << fmt::format("no option {}: choose 1 to {}\n", n, menu.size());
      return true;
    }
    const TaskOption& picked = menu[n - 1];
    done_.push_back(picked.task);
    std::cout << fmt::format(
        "step {}: {}{}\n", done_.size(), describe(picked.task),
        picked.dead_end ? " (a dead end: the truss can no longer be completed)" : "");
    show(false);
    return true;
  }

  bool follow_optimum() {
    if (!advisor_.completable(done_)) {
      std::cout << "a dead end: no completion exists; u undoes\n";
      return true;
    }
    const AdvisedCompletion rest = advisor_.best_completion(done_, answer_budget_);
    for (const PlannedTask& t : rest.tasks) {
      done_.push_back(t);
      std::cout << fmt::format("step {}: {}\n", done_.size(), describe(t));
    }
    if (!rest.proven)
      std::cout << "(the best completion found in --time-limit, not proven optimal)\n";
    show(false);
    return true;
  }

  void save(const std::string& file) {
    if (file.empty()) {
      std::cout << "s: name the file, e.g. s plan.json\n";
      return;
    }
    const PlanResult result =
        interactive_plan(s_, costs_, weights_, done_, advisor_.complete(done_), optimum_.bound);
    try {
      write_output(file, io::plan_json(s_, costs_, weights_, result).dump(2) + "\n");
      std::cout << fmt::format("saved {} ({}) to {}\n", io::counted(done_.size(), "task"),
                               to_string(result.status), file);
    } catch (const std::exception& e) {
      output_failed_ = true;
      std::cout << "error: " << io::single_line(e.what()) << "\n";
    }
  }

  /// The state as a drawing: installed pieces filled, the menu's tasks outlined with their
  /// numbers, and the clearance line of the system's choice (option 1).
  void draw(const std::string& file) {
    const bool png = file.ends_with(".png");
    if (!png && !file.ends_with(".svg")) {
      std::cout << "d: name an .svg or .png file, e.g. d state.svg\n";
      return;
    }
    io::StateDrawing drawing;
    for (const PlannedTask& t : done_)
      drawing.installed.push_back(t.piece);
    const std::vector<TaskOption> menu = advisor_.options(done_, answer_budget_);
    for (std::size_t k = 0; k < menu.size(); ++k) {
      const PlannedTask& t = menu[k].task;
      const auto same_piece = [&](const io::DrawnTask& d) { return d.piece == t.piece; };
      auto at = std::find_if(drawing.options.begin(), drawing.options.end(), same_piece);
      if (at == drawing.options.end()) {
        drawing.options.push_back({t.piece, t.role, {}, std::to_string(k + 1)});
        at = drawing.options.end() - 1;
      }
      at->directions.push_back(t.direction);
    }
    if (!menu.empty()) drawing.chosen = menu.front().task;
    try {
      write_output(
          file, io::render_state(s_, drawing, png ? io::ChartFormat::Png : io::ChartFormat::Svg));
      std::cout << "drew the state after " << io::counted(done_.size(), "task") << " to " << file
                << "\n";
    } catch (const std::exception& e) {
      output_failed_ = true;
      std::cout << "error: " << io::single_line(e.what()) << "\n";
    }
  }

  /// What the tasks done so far cost.
  double spent() const {
    double total = 0.0;
    for (const CostVector& v : task_cost_breakdown(s_, costs_, done_))
      total += weights_.combine(v);
    return total;
  }

  std::string describe(const PlannedTask& t) const {
    return fmt::format("{} {} from {}", piece_label(s_.piece(t.piece)), io::table_role_word(t.role),
                       to_string(t.direction));
  }

  /// One width for the unit's mark ("[P12]") and one for the option number after it ("#12"), the
  /// widest the truss can need: the grid keeps its columns from screen to screen and a unit's
  /// symbol stays put when a number joins it.
  struct GridCells {
    std::size_t mark = 0;
    std::size_t number = 0;
  };
  static GridCells grid_cell_widths(const Structure& s) {
    GridCells widths;
    for (const Unit& u : s.units())
      widths.mark = std::max(widths.mark, io::unit_symbol(u).size() + 2);
    // An option is a (piece, direction) pair: at most six directions per piece.
    widths.number = 1 + std::to_string(6 * s.pieces().size()).size();
    return widths;
  }

  /// The state on the grid, then the menu (the first `menu_size_` options unless `all`).
  void show(bool all) {
    AssemblyReplay replay(s_);
    for (const PlannedTask& t : done_)
      replay.install(t.piece);
    const std::vector<TaskOption> menu = advisor_.options(done_, answer_budget_);
    // Each unit shows the number of its best option on the menu.
    std::vector<std::size_t> best_option(s_.units().size(), 0);
    for (std::size_t k = menu.size(); k-- > 0;) {
      best_option[static_cast<std::size_t>(s_.piece(menu[k].task.piece).unit)] = k + 1;
    }
    io::GridDrawingOptions drawing;
    drawing.unit_text = [&](UnitId id, const Unit& u) {
      std::string text = io::unit_symbol(u);
      int halves = 0;
      std::string half;
      for (std::size_t p = 0; p < s_.pieces().size(); ++p) {
        const Piece& piece = s_.pieces()[p];
        if (piece.unit == id && replay.installed(static_cast<PieceId>(p))) {
          ++halves;
          half = "P" + to_string(piece.apex);
        }
      }
      if (halves > 0) {
        text = "[" + (u.kind == UnitKind::Octahedron && halves == 1 ? half : text) + "]";
      }
      const std::size_t option = best_option[static_cast<std::size_t>(id)];
      const bool numbered = option > 0 && (all || option <= menu_size_);
      return fmt::format("{:>{}}{:<{}}", text, grid_cells_.mark,
                         numbered ? "#" + std::to_string(option) : "", grid_cells_.number);
    };
    const double spent_so_far = spent();
    const CostToGoBounds to_go = advisor_.cost_to_go_bounds(done_, answer_budget_);
    std::cout << "\n"
              << fmt::format("after {} of {} tasks: spent {}, {}{}\n", done_.size(),
                             s_.task_count(), format_(spent_so_far),
                             to_go.proven()
                                 ? "optimal cost to go " + format_(to_go.best)
                                 : fmt::format("cost to go {} (the best found), at "
                                               "least {}",
                                               format_(to_go.best), format_(to_go.bound)),
                             advisor_.completable(done_) ? "" : " (a dead end)")
              << io::draw_grid(s_, drawing)
              << "[X] installed, [Pm] half octahedron, #N: the unit's best option on the menu\n";
    if (menu.empty()) {
      if (advisor_.complete(done_)) {
        if (optimum_.proven()) {
          const double excess = spent_so_far - optimum_.best;
          std::cout << fmt::format("complete: {} in all; the optimum is {}", format_(spent_so_far),
                                   format_(optimum_.best));
          if (optimum_.best > 0) {
            std::cout << fmt::format(" ({:+.1f}%)", 100.0 * excess / optimum_.best);
          }
        } else {
          std::cout << fmt::format("complete: {} in all; the optimum is at least {}",
                                   format_(spent_so_far), format_(optimum_.bound));
        }
        std::cout << "\n";
      } else {
        std::cout << "no task can be done here: u undoes\n";
      }
      return;
    }
    const std::size_t shown = all ? menu.size() : std::min(menu.size(), menu_size_);
    const bool bounded =
        std::any_of(menu.begin(), menu.begin() + static_cast<std::ptrdiff_t>(shown),
                    [](const TaskOption& o) { return !o.proven(); });
    // 80 columns: a dead end says so where its cost to go would be. Where a search ran out of
    // time its option shows the best completion found and, in a column of its own, the proven
    // least cost to go.
    if (bounded) {
      std::cout << fmt::format("{:>4}  {:<30} {:>10} {:>10} {:>10} {:>10}\n", "#", "next task",
                               "now", "at least", "to go", "total");
    } else {
      std::cout << fmt::format("{:>4}  {:<30} {:>12} {:>12} {:>12}\n", "#", "next task", "now",
                               "to go", "total");
    }
    for (std::size_t k = 0; k < shown; ++k) {
      const TaskOption& o = menu[k];
      const std::string to_go = o.dead_end ? "dead end" : format_(o.cost_to_go);
      if (bounded) {
        std::cout << fmt::format("{:>4}  {:<30} {:>10} {:>10} {:>10} {:>10}\n", k + 1,
                                 describe(o.task), format_(o.immediate),
                                 o.dead_end ? "" : format_(o.cost_to_go_bound), to_go,
                                 format_(o.total()));
      } else {
        std::cout << fmt::format("{:>4}  {:<30} {:>12} {:>12} {:>12}\n", k + 1, describe(o.task),
                                 format_(o.immediate), to_go, format_(o.total()));
      }
    }
    if (bounded) {
      std::cout << "      at least: the proven least cost to go, where a search ran out of "
                   "--time-limit\n";
    }
    if (shown < menu.size()) {
      std::size_t dead = 0;
      for (std::size_t k = shown; k < menu.size(); ++k)
        dead += menu[k].dead_end ? 1 : 0;
      std::cout << fmt::format("      ... {} more ({} of them dead ends): a lists them all\n",
                               menu.size() - shown, dead);
    }
  }

  const Structure& s_;
  const CostEvaluator& costs_;
  const CostWeights& weights_;
  TaskAdvisor<W>& advisor_;
  const Budget& session_budget_;
  const RunControl& control_;
  Budget answer_budget_;  // what the advisor's searches for the current answer may use
  std::size_t menu_size_;
  std::string output_;
  CostFormat format_;
  GridCells grid_cells_;
  bool output_failed_ = false;  // an `s` or `d` could not write: the exit code says so
  std::vector<PlannedTask> done_;
  CostToGoBounds optimum_;
};

ExitCode run_interactive(const InteractiveOptions& options) {
  const Structure s = options.source.load();
  const CostWeights weights = options.cost.weights();
  const CostEvaluator costs(s, options.cost.facility());
  const Budget budget = options.control.budget();
  let_stop_signals_interrupt_reads();
  const std::unique_ptr<ProgressObserver> progress = options.control.progress();
  return with_completable_states(
      options.control, s, budget, progress.get(),
      [&](auto words, const auto& rules, const auto* backward) -> ExitCode {
        constexpr int W = decltype(words)::value;
        std::unique_ptr<TaskAdvisor<W>> made =
            backward != nullptr ? std::make_unique<TaskAdvisor<W>>(rules, *backward, costs, weights,
                                                                   options.control.threads())
                                : std::make_unique<TaskAdvisor<W>>(rules, costs, weights);
        TaskAdvisor<W>& advisor = *made;
        advisor.set_progress(progress.get());
        Session<W> session(s, costs, weights, advisor, budget, options.control, options.menu_size,
                           options.output);
        return session.run();
      });
}

}  // namespace

Subcommand add_interactive_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "interactive",
      "Plan step by step: a menu of the feasible next tasks with their exact cost-to-go");
  auto options = std::make_shared<InteractiveOptions>();
  options->source.add_options(*command);
  options->control.add_options(*command);
  options->cost.add_options(*command);
  command->add_option("--menu", options->menu_size, "Options listed after each task (a: all)")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  command
      ->add_option("-o,--output", options->output,
                   "Save the plan so far here when the session ends, however it ends (q, end of "
                   "input, Ctrl-C, SIGTERM, a budget)")
      ->check(output_path_check());
  return {command, [options] { return run_interactive(*options); }};
}

}  // namespace trussplan::apps
