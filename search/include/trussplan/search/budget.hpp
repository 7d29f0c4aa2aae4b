// Termination conditions and progress reporting shared by every engine.
#pragma once

#include <algorithm>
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
  /// Bytes the engine's own data may take, as the engine counts them; 0 means no limit. Callers
  /// that hold data of their own hand an engine a smaller one.
  std::size_t max_memory_bytes = 0;
  /// The cap on the whole process's resident memory (what `--max-memory` promises); 0 means no
  /// cap. Never split or reduced for a part of the work: the process is measured whole. It
  /// catches what the engines' own counts miss (allocator overhead, buffers freed but kept,
  /// tables of other parts).
  std::size_t max_resident_bytes = 0;
  std::optional<std::chrono::steady_clock::time_point> deadline;
  /// Set asynchronously (for example by a signal handler) to ask the engine to stop.
  const std::atomic<bool>* interrupt = nullptr;
  /// The most entries one table of an engine may number: A* nodes, alive states; 0 means as many
  /// as its ids can (2^31 - 1 node ids; 2^32 - 1 state ids, the absent marker being the next).
  /// An engine that would pass it stops as out of memory before an id wraps. Only the tests of
  /// that guard set it, small, so that they reach it.
  std::size_t max_ids = 0;

  /// Complete while time remains and no interruption was asked for.
  RunStatus check_time() const;
  /// True when the engine's `counted` bytes, or the process's resident memory, would pass the
  /// budget after `planned` more bytes are allocated and touched. Engines pass `planned` before
  /// an allocation that grows at once (a table sized for a whole layer, a rehash), so that the
  /// cap holds during it and not only after.
  bool memory_exceeded(std::size_t counted, std::size_t planned = 0) const;
  /// This budget for the first of `parts` pieces of work that share the time left equally: the
  /// deadline brought in to now plus that share; unchanged without a deadline or once past it.
  Budget share_of_time(std::size_t parts) const;
  /// How many ids a table whose id type numbers `type_limit` may hand out under this budget.
  std::size_t id_limit(std::size_t type_limit) const {
    return max_ids == 0 ? type_limit : std::min(max_ids, type_limit);
  }
};

/// The resident memory of this process now (/proc/self/statm), 0 when unknown. Re-read at most
/// every millisecond unless `fresh`: the read is a system call (3-4 us), and the engines poll
/// every few hundred microseconds.
std::size_t current_resident_bytes(bool fresh = false);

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
