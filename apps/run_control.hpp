// What every long-running subcommand shares: --max-memory, --time-limit, --threads and --quiet,
// a progress bar on stderr, and SIGINT/SIGTERM turned into a polite stop.
#pragma once

#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <memory>
#include <string>

#include "byte_size.hpp"
#include "exit_codes.hpp"
#include "trussplan/search/budget.hpp"
#include "trussplan/search/enumerate.hpp"

namespace trussplan::apps {

class RunControl {
 public:
  /// Adds --max-memory SIZE, --time-limit SECONDS, --threads N and --quiet to `command`.
  void add_options(CLI::App& command);

  /// The budget from the options; installs the SIGINT/SIGTERM handlers that interrupt it.
  Budget budget() const;
  /// `budget` with its deadline --time-limit from now (none without one): what each answer of a
  /// session gets that searches anew for every answer (interactive and serve past one state
  /// word), so that the time a person takes to choose counts against no search.
  Budget with_deadline_from_now(const Budget& budget) const;
  /// Worker threads: the --threads value, or one per core.
  int threads() const;
  /// A progress bar on stderr, or nullptr when stderr is no terminal or --quiet was given.
  std::unique_ptr<ProgressObserver> progress() const;
  std::size_t max_memory_bytes() const;
  /// What an enumeration run under these options gets: `budget`, --threads and `progress`.
  EnumerationOptions enumeration_options(const Budget& budget, ProgressObserver* progress) const;

  /// The exit code of a run that ended with `status`.
  static ExitCode exit_code(RunStatus status);

 private:
  std::string max_memory_;
  double time_limit_seconds_ = 0.0;
  int threads_ = 0;
  bool quiet_ = false;
};

/// Makes SIGINT and SIGTERM also end a blocking read (of a person's next command) instead of
/// letting it resume, so that a session stops at once; call after RunControl::budget. Only for
/// commands that read standard input: elsewhere an interrupted write would lose output.
void let_stop_signals_interrupt_reads();

/// Builds the rule tables of `s` and their complete backward enumeration (the states that can
/// still be completed) under `budget`, then returns body(words, rules, &backward), `words` the
/// packed-state width as a std::integral_constant. Past one state word the backward set does
/// not fit (5.8 x 10^8 states on the 3-ring) and is not built: body gets nullptr. A budget stop
/// while enumerating is one line on stdout and the stop's exit code.
template <typename Body>
ExitCode with_completable_states(const RunControl& control, const Structure& s,
                                 const Budget& budget, ProgressObserver* progress, Body&& body) {
  return dispatch_word_count(StateLayout(s).word_count(), [&](auto words) -> ExitCode {
    constexpr int W = decltype(words)::value;
    const RuleTables<W> rules(s);
    if (rules.layout().word_count() > 1)
      return body(words, rules, static_cast<const LayeredStates<W>*>(nullptr));
    const LayeredStates<W> backward =
        enumerate_backward(rules, control.enumeration_options(budget, progress));
    if (backward.summary.status != RunStatus::Complete) {
      std::cout << "stopped while finding the states that can still be completed: "
                << to_string(backward.summary.status) << "\n";
      return RunControl::exit_code(backward.summary.status);
    }
    return body(words, rules, &backward);
  });
}

}  // namespace trussplan::apps
