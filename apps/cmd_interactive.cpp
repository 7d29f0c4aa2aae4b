// `trussplan interactive` (docs/model.md section 8). After every task it shows the state
// on the grid and a numbered menu of the feasible next tasks, ranked by the cost criterion, each
// with its immediate cost, its exact optimal cost-to-go and a dead-end mark (TaskAdvisor). Reads
// commands line by line from standard input, so it works as well with a pipe as with a person.
#include <fmt/format.h>

#include <algorithm>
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
  std::string operator()(double value) const {
    if (!(value < std::numeric_limits<double>::infinity())) return "-";
    const std::string number = fmt::format("{:.6g}", value);
    return unit_.empty() ? number : number + " " + unit_;
  }

 private:
  std::string unit_;
};

template <int W>
class Session {
 public:
  Session(const Structure& s, const CostEvaluator& costs, const CostWeights& weights,
          TaskAdvisor<W>& advisor, const Budget& budget, std::size_t menu_size, std::string output)
      : s_(s),
        costs_(costs),
        weights_(weights),
        advisor_(advisor),
        budget_(budget),
        menu_size_(menu_size),
        output_(std::move(output)),
        format_(weights),
        grid_cells_(grid_cell_widths(s)) {}

  /// Runs until `q`, the end of input, a stop signal or a budget stop; saves to --output
  /// whichever it was; the exit code.
  ExitCode run() {
    ExitCode code = ExitCode::kSuccess;
    try {
      optimum_ = advisor_.cost_to_go({}, budget_);
      std::cout << fmt::format("{}: {}; cost {}; the optimum is {}\n", s_.name(),
                               io::counted(s_.task_count(), "task"), weights_.expression,
                               format_(optimum_))
                << kCommandHelp << "\n";
      show(false);
      std::string line;
      // A stop signal ends the read at once (run_control.hpp: stop signals interrupt reads).
      while (!interrupted() && (prompt(), std::getline(std::cin, line)) && !interrupted()) {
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
      // Past one word a menu is a search per option, which a newcomer does not expect of it.
      if (e.status() == RunStatus::OutOfTime && StateLayout(s_).word_count() > 1) {
        std::cout << "past 64 state bits each option's cost-to-go is a search of its own: give "
                     "more --time-limit, or plan\nthe whole truss with `trussplan plan`, which "
                     "returns a plan and its proven bounds within any time limit\n";
      }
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
  bool interrupted() const { return budget_.interrupt != nullptr && budget_.interrupt->load(); }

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
    const std::vector<TaskOption> menu = advisor_.options(done_, budget_);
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
    const std::vector<PlannedTask> rest = advisor_.optimal_completion(done_, budget_);
    for (const PlannedTask& t : rest) {
      done_.push_back(t);
      std::cout << fmt::format("step {}: {}\n", done_.size(), describe(t));
    }
    show(false);
    return true;
  }

  void save(const std::string& file) {
    if (file.empty()) {
      std::cout << "s: name the file, e.g. s plan.json\n";
      return;
    }
    const PlanResult result =
        interactive_plan(s_, costs_, weights_, done_, advisor_.complete(done_), optimum_);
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
    const std::vector<TaskOption> menu = advisor_.options(done_, budget_);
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
    const std::vector<TaskOption> menu = advisor_.options(done_, budget_);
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
    std::cout << "\n"
              << fmt::format("after {} of {} tasks: spent {}, optimal cost to go {}{}\n",
                             done_.size(), s_.task_count(), format_(spent_so_far),
                             format_(advisor_.cost_to_go(done_, budget_)),
                             advisor_.completable(done_) ? "" : " (a dead end)")
              << io::draw_grid(s_, drawing)
              << "[X] installed, [Pm] half octahedron, #N: the unit's best option on the menu\n";
    if (menu.empty()) {
      if (advisor_.complete(done_)) {
        const double excess = spent_so_far - optimum_;
        std::cout << fmt::format("complete: {} in all; the optimum is {}", format_(spent_so_far),
                                 format_(optimum_));
        if (optimum_ > 0) {
          std::cout << fmt::format(" ({:+.1f}%)", 100.0 * excess / optimum_);
        }
        std::cout << "\n";
      } else {
        std::cout << "no task can be done here: u undoes\n";
      }
      return;
    }
    // 80 columns: a dead end says so where its cost to go would be.
    std::cout << fmt::format("{:>4}  {:<30} {:>12} {:>12} {:>12}\n", "#", "next task", "now",
                             "to go", "total");
    const std::size_t shown = all ? menu.size() : std::min(menu.size(), menu_size_);
    for (std::size_t k = 0; k < shown; ++k) {
      const TaskOption& o = menu[k];
      std::cout << fmt::format("{:>4}  {:<30} {:>12} {:>12} {:>12}\n", k + 1, describe(o.task),
                               format_(o.immediate),
                               o.dead_end ? "dead end" : format_(o.cost_to_go), format_(o.total()));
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
  const Budget& budget_;
  std::size_t menu_size_;
  std::string output_;
  CostFormat format_;
  GridCells grid_cells_;
  bool output_failed_ = false;  // an `s` or `d` could not write: the exit code says so
  std::vector<PlannedTask> done_;
  double optimum_ = 0.0;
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
        Session<W> session(s, costs, weights, advisor, budget, options.menu_size, options.output);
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
