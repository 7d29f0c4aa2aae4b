// How `trussplan compare` compares the cost terms, shared with the Python module: the optimal
// plan under each term (of its optimal plans, the one that costs least in the others), the matrix
// of every such plan's totals under all five terms, and the Pareto front of two terms with the
// plan behind each point, each checked by replay; as the command's tables, its JSON and its plan
// files. The front is exact where the state graph is enumerated (one state word); past it, its
// supported points (supported_front.hpp).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "trussplan/core/structure.hpp"
#include "trussplan/costs/cost_model.hpp"
#include "trussplan/search/enumerate.hpp"
#include "trussplan/search/pareto.hpp"
#include "trussplan/search/planner.hpp"

namespace trussplan::apps {

struct ComparisonRequest {
  std::vector<CostTerm> terms;
  std::pair<CostTerm, CostTerm> pareto{CostTerm::Rotation, CostTerm::Translation};
  std::optional<PieceId> first_piece;
  std::string first_text;  // the spec the first piece was read from
  /// The budget, threads and progress of every engine of the run.
  EnumerationOptions enumeration;
};

struct OptimalPlan {
  CostTerm term;
  PlanResult result;
  CostVector totals{};
};

/// The front's points as its chart draws them, and what the chart says they are.
struct FrontChart {
  std::vector<std::pair<double, double>> points;
  std::string subtitle;
};

struct TermComparison {
  /// Complete, or the budget that stopped the run (the front is then missing or incomplete).
  RunStatus status = RunStatus::Complete;
  /// Stopped while finding the states that can still be completed: nothing else was done.
  bool stopped_before_plans = false;
  /// No complete assembly exists (from the first piece, if given).
  bool infeasible = false;
  std::vector<OptimalPlan> plans;     // the matrix's rows, in the order of the terms
  std::optional<ParetoResult> front;  // the exact front, run once every term's plan was found
  std::optional<FrontChart> chart;    // a complete exact front, or supported points found
  nlohmann::ordered_json json;        // as `compare --json` prints it
  std::string text;                   // the tables `compare` prints
  /// Every plan as a plan file, as `compare --plans DIR` writes them: (file name, text).
  std::vector<std::pair<std::string, std::string>> plan_files;
};

/// "rotation (deg)": a term and its unit, as the tables and charts head it.
std::string term_heading(CostTerm term);

TermComparison compare_terms(const Structure& structure, const CostEvaluator& costs,
                             const ComparisonRequest& request);

}  // namespace trussplan::apps
