// The budget poll every engine makes between chunks of work.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>

#include "trussplan/search/budget.hpp"

namespace trussplan::detail {

// Every engine polls the budget every kPollInterval units of work (states valued, nodes
// expanded, greedy steps): often enough that a stop lands within milliseconds even when each unit
// pays a few stability analyses (10-30 us each), rarely enough to cost nothing.
inline constexpr std::uint64_t kPollInterval = 64;

/// When an engine whose units of work vary widely in cost polls next: every kPollInterval units
/// where they are cheap, every unit where they are slow (one A* expansion on the 18-ring bounds
/// 50 nodes, 40 ms: 64 of them overran a deadline by 2.4 s). After each poll the interval is
/// scaled so that the next comes about kPollSeconds later. The first unit is always done: an A*
/// stopped before its root's expansion would have no bound but 0.
class PollSchedule {
 public:
  static constexpr double kPollSeconds = 0.002;

  bool due(std::uint64_t done) const { return done >= next_; }
  /// A poll was made after `done` units.
  void polled(std::uint64_t done) {
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - last_).count();
    const double scaled = elapsed > 0.0 ? static_cast<double>(interval_) * kPollSeconds / elapsed
                                        : static_cast<double>(kPollInterval);
    interval_ =
        static_cast<std::uint64_t>(std::clamp(scaled, 1.0, static_cast<double>(kPollInterval)));
    last_ = now;
    next_ = done + interval_;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  std::uint64_t interval_ = 1;
  std::uint64_t next_ = 2;
};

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
