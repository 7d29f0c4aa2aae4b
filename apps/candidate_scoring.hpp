// How `trussplan score` scores candidates, shared with the Python module: the candidate syntax
// (truss files and generated families with ranges: hexagon:2, trimmed:2:0-6, strip:2-3x4-8,
// triangle:3-5, random:2:10-20:1-5), the batch (candidates in parallel, each within its own time
// and memory budget) and its rows as CSV and JSON (docs/scoring.md defines every column).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "trussplan/core/structure.hpp"
#include "trussplan/costs/facility.hpp"
#include "trussplan/search/score.hpp"

namespace trussplan::apps {

struct Candidate {
  std::string spec;  // as given (a file, or a family with its values)
  std::optional<Structure> structure;
};

/// The candidates one argument names: a truss file (io::InputError for a bad one), or a generated
/// family with ranges (UsageError naming the candidate for a bad one).
void add_candidates(const std::string& arg, LargeFace large, std::vector<Candidate>& out);

/// One candidate's result: its status word (ok, over-time-budget, over-memory-budget,
/// interrupted, not-started, too-large or error) and where it stopped or what failed.
struct ScoreRow {
  std::string candidate;
  std::string name;
  std::string status;
  std::string problem;
  CandidateScore score;
};

struct ScoreBatchOptions {
  std::vector<CostTerm> terms;
  bool dead_ends = true;
  Facility facility = default_facility();
  /// The whole batch's: a candidate not started before its deadline or interruption is
  /// "not-started"; its memory is shared among the threads unless a candidate's is given.
  Budget overall;
  int threads = 1;
  std::size_t candidate_max_memory_bytes = 0;
  double candidate_time_limit = 60.0;  // seconds, 0: none
};

struct ScoreBatch {
  std::vector<ScoreRow> rows;  // in the candidates' order
  int threads = 1;             // used: at most one per candidate
  bool internal_error = false;
};

/// Scores every candidate (`progress` counts candidates done).
ScoreBatch score_candidates(const std::vector<Candidate>& candidates,
                            const ScoreBatchOptions& options, ProgressObserver* progress);

/// The optimum as reported: only for assemblable candidates (infeasible ones have no plan).
std::optional<double> reported_optimum(const CandidateScore& score, CostTerm term);

/// "optimum_rotation_deg": a term's column in the CSV.
std::string optimum_column(CostTerm term);

/// The rows as `score --csv` writes them.
std::string scores_csv(const std::vector<ScoreRow>& rows, const std::vector<CostTerm>& terms);

/// The rows as `score --json` writes them.
nlohmann::ordered_json scores_json(const std::vector<ScoreRow>& rows,
                                   const std::vector<CostTerm>& terms, int threads, double seconds);

}  // namespace trussplan::apps
