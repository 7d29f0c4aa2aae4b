// `trussplan score`: the assemblability of many candidate trusses (files and generated
// families), in parallel, each within its own time and memory budget; a table on stdout, CSV and
// JSON files. docs/scoring.md defines every column and the score.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "candidate_scoring.hpp"
#include "output_file.hpp"
#include "run_control.hpp"
#include "subcommands.hpp"
#include "term_list.hpp"
#include "trussplan/io/facility_file.hpp"
#include "trussplan/io/text_format.hpp"

namespace trussplan::apps {
namespace {

using ordered_json = nlohmann::ordered_json;

struct ScoreCommandOptions {
  RunControl control;
  std::vector<std::string> candidates;
  std::string terms = "rotation,translation,time,energy";
  bool no_dead_ends = false;
  std::string large_face = "top";
  std::string facility_file;
  std::string csv_file;
  std::string json_file;
  double candidate_time_limit = 60.0;
  std::string candidate_max_memory;
};

/// A candidate's name in `width` columns: whole if it fits, else the end of its path (the file name
/// is what tells candidates apart), else its start and end around "...".
std::string fitted_name(const std::string& name, std::size_t width) {
  if (name.size() <= width) return name;
  const std::string file = std::filesystem::path(name).filename().string();
  if (file.size() + 4 <= width) {
    // The end of the path that fits after "...", from a folder boundary.
    const std::string tail = name.substr(name.size() - (width - 3));
    return "..." + tail.substr(tail.find('/'));
  }
  const std::size_t head = (width - 3) / 2;
  return name.substr(0, head) + "..." + name.substr(name.size() - (width - 3 - head));
}

void print_table(const std::vector<ScoreRow>& rows, const std::vector<CostTerm>& terms) {
  std::string header = fmt::format("{:<28} {:<18} {:>5} {:>5} {:>9} {:>14} {:>10}", "candidate",
                                   "status", "tasks", "asm", "first", "sequences", "dead ends");
  for (CostTerm t : terms)
    header +=
        fmt::format(" {:>12}", std::string(to_string(t)).substr(0, 5) + "(" + unit_of(t) + ")");
  header += fmt::format(" {:>10} {:>8}", "score", "seconds");
  std::cout << header << "\n";
  for (const ScoreRow& r : rows) {
    const CandidateScore& s = r.score;
    std::string line = fmt::format(
        "{:<28} {:<18} {:>5} {:>5} {:>9} {:>14} {:>10}", fitted_name(r.candidate, 28), r.status,
        s.tasks, s.assemblable ? (*s.assemblable ? "yes" : "no") : "",
        s.first_pieces ? fmt::format("{}/{}", *s.assemblable_first_pieces, *s.first_pieces) : "",
        s.complete_sequences ? (s.complete_sequences->size() > 14
                                    ? fmt::format("{:.3e}", std::stod(*s.complete_sequences))
                                    : *s.complete_sequences)
                             : "",
        s.dead_end_fraction ? fmt::format("{:.4f}%", *s.dead_end_fraction * 100.0) : "");
    for (CostTerm t : terms) {
      const auto v = reported_optimum(s, t);
      line += fmt::format(" {:>12}", v ? fmt::format("{:.6g}", *v) : "");
    }
    line += fmt::format(" {:>10} {:>8}", s.score ? fmt::format("{:.4g}", *s.score) : "",
                        r.status == "not-started" ? "" : fmt::format("{:.2f}", s.seconds));
    std::cout << line << "\n";
  }
}

ExitCode run_score(const ScoreCommandOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<CostTerm> terms = parse_term_list("--terms", options.terms);
  const LargeFace large = options.large_face == "bottom" ? LargeFace::Bottom : LargeFace::Top;
  std::vector<Candidate> candidates;
  for (const std::string& arg : options.candidates)
    add_candidates(arg, large, candidates);
  Facility facility = default_facility();
  if (!options.facility_file.empty()) facility = io::read_facility_file(options.facility_file);

  ScoreBatchOptions batch_options;
  batch_options.terms = terms;
  batch_options.dead_ends = !options.no_dead_ends;
  batch_options.facility = facility;
  batch_options.overall = options.control.budget();
  batch_options.threads = options.control.threads();
  if (!options.candidate_max_memory.empty()) {
    batch_options.candidate_max_memory_bytes =
        parse_byte_size("--candidate-max-memory", options.candidate_max_memory);
  }
  batch_options.candidate_time_limit = options.candidate_time_limit;
  ScoreBatch batch;
  {
    // The bar is cleared (observer destroyed) before the table is printed.
    const std::unique_ptr<ProgressObserver> observer = options.control.progress();
    batch = score_candidates(candidates, batch_options, observer.get());
  }
  const std::vector<ScoreRow>& rows = batch.rows;
  const int threads = batch.threads;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // "-" prints that format to stdout instead of the table.
  const std::string csv = scores_csv(rows, terms);
  const std::string json = scores_json(rows, terms, threads, seconds).dump(2) + "\n";
  if (!options.csv_file.empty()) write_output(options.csv_file, csv);
  if (!options.json_file.empty()) write_output(options.json_file, json);
  const bool to_stdout = is_stdout(options.csv_file) || is_stdout(options.json_file);
  if (!to_stdout) print_table(rows, terms);
  std::size_t ok = 0;
  std::size_t not_started = 0;
  for (const ScoreRow& r : rows) {
    ok += r.status == "ok" ? 1 : 0;
    not_started += r.status == "not-started" ? 1 : 0;
  }
  const std::size_t ran = rows.size() - not_started;
  const std::string summary = fmt::format(
      "{} in {:.2f} s on {} ({:.2f} candidates/s); {} complete, {} over a budget or failed, {} "
      "not started\n",
      io::counted(ran, "candidate"), seconds, io::counted(threads, "thread"),
      static_cast<double>(ran) / seconds, ok, ran - ok, not_started);
  // With CSV or JSON on stdout the summary goes to stderr, unless --quiet.
  if (!to_stdout) {
    std::cout << summary;
  } else if (options.control.progress() != nullptr) {
    std::cerr << summary;
  }
  if (batch.internal_error) throw std::runtime_error("a candidate failed with an internal error");
  return RunControl::exit_code(batch_options.overall.check_time());
}

}  // namespace

Subcommand add_score_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "score",
      "Score many candidate trusses for assemblability, in parallel, each within its own budget");
  auto options = std::make_shared<ScoreCommandOptions>();
  command
      ->add_option("CANDIDATE", options->candidates,
                   "Truss files, or generated families with numbers or ranges A-B: hexagon:RINGS, "
                   "trimmed:RINGS:CORNERS, strip:WIDTHxLENGTH, triangle:SIDE, "
                   "random:RINGS:UNITS:SEED")
      ->required();
  options->control.add_options(*command);
  command
      ->add_option("--terms", options->terms,
                   "Terms whose optimum to compute, comma-separated, or all (stability adds one "
                   "analysis per first piece and state: minutes on the NASA truss)")
      ->capture_default_str();
  command->add_flag("--no-dead-ends", options->no_dead_ends,
                    "Skip the forward enumeration (reachable states, dead ends)");
  command->add_option("--large-face", options->large_face, "Layer of generated shapes' large face")
      ->check(CLI::IsMember({"top", "bottom"}))
      ->capture_default_str();
  command->add_option("--facility", options->facility_file,
                      "Facility file (default: data/facility/nasa-langley.json's values)");
  command
      ->add_option("--csv", options->csv_file,
                   "Write the scores as CSV here (-: to stdout, instead of the table)")
      ->check(output_path_check());
  command
      ->add_option("--json", options->json_file,
                   "Write the scores as JSON here (-: to stdout, instead of the table)")
      ->check(output_path_check());
  command
      ->add_option("--candidate-time-limit", options->candidate_time_limit,
                   "Seconds one candidate may take before it is reported over budget (0: none)")
      ->check(seconds_check())
      ->capture_default_str()
      ->group("Budgets");
  command
      ->add_option("--candidate-max-memory", options->candidate_max_memory,
                   "Engine data one candidate may hold (default: --max-memory / threads)")
      ->group("Budgets");
  return {command, [options] { return run_score(*options); }};
}

}  // namespace trussplan::apps
