// The budget poll every engine makes between chunks of work.
#pragma once

#include <chrono>
#include <cstdint>

#include "trussplan/search/budget.hpp"

namespace trussplan::detail {

// Every engine polls the budget every kPollInterval units of work (states valued, nodes
// expanded, greedy steps): often enough that a stop lands within milliseconds even when each unit
// pays a few stability analyses (10-30 us each), rarely enough to cost nothing.
inline constexpr std::uint64_t kPollInterval = 64;

/// Complete while time remains, no interruption was asked for and `bytes`, with `planned` more
/// about to be allocated, fit the budget.
inline RunStatus budget_status(const Budget& budget, std::size_t bytes, std::size_t planned = 0) {
  const RunStatus status = budget.check_time();
  if (status != RunStatus::Complete) return status;
  return budget.memory_exceeded(bytes, planned) ? RunStatus::OutOfMemory : RunStatus::Complete;
}

/// The budget's verdict, else `work`'s: how some work the engine relies on (the completion
/// oracle's searches) ended.
inline RunStatus budget_status(const Budget& budget, std::size_t bytes, RunStatus work) {
  const RunStatus own = budget_status(budget, bytes);
  return own != RunStatus::Complete ? own : work;
}

/// `s` seconds as the steady clock counts them: deadlines are that clock's time points.
inline std::chrono::steady_clock::duration seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(s));
}

/// Seconds of the steady clock since `start`: what a run reports as its duration.
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace trussplan::detail
