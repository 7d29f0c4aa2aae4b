// The exit codes of `trussplan`. This table is the one source for the program, its --help footer
// and the list in README.md. Codes 10-22 are the outcomes of planning and checking: no plan
// (10, 11), an invalid plan (12), a run stopped early (20-22).
#pragma once

#include <array>
#include <string>
#include <string_view>

namespace trussplan::apps {

enum class ExitCode : int {
  kSuccess = 0,
  kUsage = 2,
  kInput = 3,
  kOutput = 4,
  kInfeasible = 10,
  kDeadEnd = 11,
  kInvalidPlan = 12,
  kMemoryBudget = 20,
  kTimeLimit = 21,
  kInterrupted = 22,
  kInternal = 70,
};

struct ExitCodeMeaning {
  ExitCode code;
  std::string_view meaning;
};

inline constexpr std::array<ExitCodeMeaning, 11> kExitCodeMeanings = {{
    {ExitCode::kSuccess, "success"},
    {ExitCode::kUsage, "command-line usage error"},
    {ExitCode::kInput, "input error: unreadable or invalid file or model"},
    {ExitCode::kOutput, "an output file could not be written"},
    {ExitCode::kInfeasible,
     "proven infeasible: no plan exists (from the given first piece or fixture, if any)"},
    {ExitCode::kDeadEnd, "greedy walked into a dead end: no plan"},
    {ExitCode::kInvalidPlan, "the plan is invalid"},
    {ExitCode::kMemoryBudget, "stopped by the memory budget"},
    {ExitCode::kTimeLimit, "stopped by the time limit"},
    {ExitCode::kInterrupted, "interrupted by a signal"},
    {ExitCode::kInternal, "internal error (a bug: please report it)"},
}};

/// "Exit codes:\n  0   success\n  2   ..." for the --help footer.
inline std::string exit_codes_help() {
  std::string out = "Exit codes:\n";
  for (const auto& [code, meaning] : kExitCodeMeanings) {
    const std::string number = std::to_string(static_cast<int>(code));
    out += "  " + number + std::string(4 - number.size(), ' ') + std::string(meaning) + "\n";
  }
  return out;
}

}  // namespace trussplan::apps
