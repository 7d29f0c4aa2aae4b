#include "run_control.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <thread>

#include "option_checks.hpp"
#include "subcommands.hpp"

namespace trussplan::apps {
namespace {

std::atomic<bool> g_interrupted{false};

/// SIGINT and SIGTERM ask the engine to stop (it polls the flag, reports what it has and exits 22).
/// Every later signal does the same, nothing more: `timeout` sends its signal both to the program
/// and to its process group, so one stop request can arrive twice.
extern "C" void on_stop_signal(int) {
  g_interrupted.store(true);
}

/// Redraws one line on stderr at most ten times a second, and only once a phase has run for a
/// second: short phases print nothing.
class ProgressBar final : public ProgressObserver {
 public:
  void begin(std::string_view phase, std::uint64_t total) override {
    phase_ = phase;
    total_ = total;
    start_ = std::chrono::steady_clock::now();
    draw(0, true);
  }
  void advance(std::uint64_t done) override { draw(done, false); }
  /// Clears the line: a session's output follows each phase on the same terminal.
  void end() override { clear(); }
  ~ProgressBar() override { clear(); }

 private:
  void clear() {
    if (!drawn_) return;
    std::fputs("\r\033[K", stderr);
    std::fflush(stderr);
    drawn_ = false;
  }

  void draw(std::uint64_t done, bool force) {
    const auto now = std::chrono::steady_clock::now();
    if (now - start_ < std::chrono::seconds(1)) return;
    if (!force && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    drawn_ = true;
    constexpr int kWidth = 30;
    const double fraction =
        total_ == 0 ? 0.0 : static_cast<double>(done) / static_cast<double>(total_);
    const int filled = static_cast<int>(std::lround(fraction * kWidth));
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    std::fprintf(stderr, "\r\033[K%-12.12s [%s%s] %5.1f%% %.1fs", phase_.c_str(),
                 std::string(static_cast<std::size_t>(filled), '=').c_str(),
                 std::string(static_cast<std::size_t>(kWidth - filled), ' ').c_str(),
                 fraction * 100.0, elapsed);
    std::fflush(stderr);
  }

  std::string phase_;
  std::uint64_t total_ = 0;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace

void RunControl::add_options(CLI::App& command) {
  const std::string group = "Budgets";
  command
      .add_option("--max-memory", max_memory_,
                  "Stop cleanly before the process's resident memory passes SIZE (e.g. 512M, 8G); "
                  "default 60% "
                  "of physical memory")
      ->group(group);
  command.add_option("--time-limit", time_limit_seconds_, "Stop cleanly after SECONDS (0: none)")
      ->check(seconds_check())
      ->group(group);
  command.add_option("--threads", threads_, "Worker threads (0: one per core)")
      ->check(CLI::Range(0, 256))
      ->group(group);
  command.add_flag("--quiet,-q", quiet_, "No progress bar");
}

int RunControl::threads() const {
  if (threads_ > 0) return threads_;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

EnumerationOptions RunControl::enumeration_options(const Budget& budget,
                                                   ProgressObserver* progress) const {
  EnumerationOptions options;
  options.budget = budget;
  options.threads = threads();
  options.progress = progress;
  return options;
}

std::size_t RunControl::max_memory_bytes() const {
  return max_memory_.empty() ? default_memory_budget()
                             : parse_byte_size("--max-memory", max_memory_);
}

Budget RunControl::budget() const {
  Budget b;
  b.max_memory_bytes = max_memory_bytes();
  b.max_resident_bytes = b.max_memory_bytes;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  b.interrupt = &g_interrupted;
  return with_deadline_from_now(b);
}

Budget RunControl::with_deadline_from_now(const Budget& budget) const {
  Budget b = budget;
  b.deadline.reset();
  if (time_limit_seconds_ > 0.0) {
    b.deadline = std::chrono::steady_clock::now() +
                 std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                     std::chrono::duration<double>(time_limit_seconds_));
  }
  return b;
}

void let_stop_signals_interrupt_reads() {
  struct sigaction action = {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: read() returns EINTR
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

std::unique_ptr<ProgressObserver> RunControl::progress() const {
  if (quiet_ || !isatty(STDERR_FILENO)) return nullptr;
  return std::make_unique<ProgressBar>();
}

ExitCode RunControl::exit_code(RunStatus status) {
  switch (status) {
    case RunStatus::Complete:
      return ExitCode::kSuccess;
    case RunStatus::OutOfMemory:
      return ExitCode::kMemoryBudget;
    case RunStatus::OutOfTime:
      return ExitCode::kTimeLimit;
    case RunStatus::Interrupted:
      return ExitCode::kInterrupted;
  }
  return ExitCode::kInternal;
}

}  // namespace trussplan::apps
