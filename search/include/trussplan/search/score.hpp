// Assemblability of one candidate truss: whether and from how many first pieces it can be
// assembled, how many complete sequences there are, how much of the reachable state graph is
// dead ends, the optimal cost under each chosen cost term, and one score: the probability that
// an assembler who picks every task uniformly at random among the feasible ones completes the
// truss (docs/scoring.md defines it and says in what it is monotone).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "trussplan/costs/cost_model.hpp"
#include "trussplan/search/budget.hpp"

namespace trussplan {

struct ScoreOptions {
  /// The terms whose optimum is computed (each alone), in this order. Stability with the first
  /// piece free costs one analysis per (first piece, state): minutes on the NASA truss.
  std::vector<CostTerm> terms = {CostTerm::Rotation, CostTerm::Translation, CostTerm::Time,
                                 CostTerm::Energy};
  /// Enumerate every reachable state (forward) for the dead-end counts; the costliest step on
  /// big candidates after stability.
  bool dead_ends = true;
  /// Restrict the first task to this piece (the walk then starts with it).
  std::optional<PieceId> first_piece;
  /// Threads for the candidate's enumerations (the searches for the optima run on one).
  int threads = 1;
  Budget budget;
};

struct CandidateScore {
  /// Complete, or the budget that stopped the candidate (`stopped_in` says where); the fields
  /// of the steps finished before are set, the others stay empty.
  RunStatus status = RunStatus::Complete;
  std::string stopped_in;
  int tasks = 0;
  int units = 0;
  int struts = 0;

  /// Set once the backward pass and the alive graph are done.
  std::optional<bool> assemblable;
  /// Pieces that can be installed first, and those from which a complete assembly exists.
  std::optional<std::uint64_t> first_pieces;
  std::optional<std::uint64_t> assemblable_first_pieces;
  /// Complete sequences of pieces (directions not counted), in decimal: it passes 2^64.
  std::optional<std::string> complete_sequences;
  std::optional<std::uint64_t> alive_states;
  /// The random-walk completion probability (docs/scoring.md).
  std::optional<double> score;

  /// Set once the forward pass is done (and ScoreOptions::dead_ends asked for it).
  std::optional<std::uint64_t> reachable_states;
  std::optional<std::uint64_t> dead_ends;
  std::optional<double> dead_end_fraction;

  /// The proven optimum of each term of ScoreOptions::terms, by CostTerm index; +infinity when
  /// no complete assembly exists.
  std::array<std::optional<double>, kCostTermCount> optimum;

  double seconds = 0.0;
  /// The largest sum of engine data held at once, as checked against the budget.
  std::size_t peak_bytes = 0;
};

/// Scores `costs.structure()` within `options.budget`. A structure whose state is
/// too wide for the engines throws std::length_error.
CandidateScore score_candidate(const CostEvaluator& costs, const ScoreOptions& options);

}  // namespace trussplan
