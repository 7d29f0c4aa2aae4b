// Termination conditions and progress reporting shared by every engine.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace trussplan {

/// How a run ended. Engines never report a partial result as complete.
enum class RunStatus : std::uint8_t { Complete, OutOfMemory, OutOfTime, Interrupted };
const char* to_string(RunStatus status);

/// What an engine may spend. Checked between chunks of work, never inside the innermost loop.
struct Budget {
  /// Bytes the engine's own data may take; 0 means no limit.
  std::size_t max_memory_bytes = 0;
  std::optional<std::chrono::steady_clock::time_point> deadline;
  /// Set asynchronously (for example by a signal handler) to ask the engine to stop.
  const std::atomic<bool>* interrupt = nullptr;

  /// Complete while time remains and no interruption was asked for.
  RunStatus check_time() const;
  bool memory_exceeded(std::size_t bytes) const {
    return max_memory_bytes != 0 && bytes > max_memory_bytes;
  }
};

/// A default memory budget: 60% of physical memory, so that the engine stops with a message
/// before the operating system kills it.
std::size_t default_memory_budget();
/// Peak resident set size of this process so far (VmHWM), 0 when unknown.
std::size_t peak_resident_bytes();

/// Progress of long work, reported by engines between chunks. Implementations draw a bar, log,
/// or do nothing; engines never depend on what they do.
class ProgressObserver {
 public:
  virtual ~ProgressObserver() = default;
  /// A new phase of `total` units of work (0 when unknown).
  virtual void begin(std::string_view phase, std::uint64_t total) = 0;
  /// `done` units of the current phase are finished; may be called from any one thread at a time.
  virtual void advance(std::uint64_t done) = 0;
  virtual void end() = 0;
};

}  // namespace trussplan
