#include "trussplan/search/budget.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace trussplan {

const char* to_string(RunStatus status) {
  switch (status) {
    case RunStatus::Complete:
      return "complete";
    case RunStatus::OutOfMemory:
      return "out of memory budget";
    case RunStatus::OutOfTime:
      return "out of time";
    case RunStatus::Interrupted:
      return "interrupted";
  }
  return "?";
}

Budget Budget::share_of_time(std::size_t parts) const {
  Budget share = *this;
  const auto now = std::chrono::steady_clock::now();
  if (deadline && parts > 1 && *deadline > now)
    share.deadline = now + (*deadline - now) / static_cast<long>(parts);
  return share;
}

RunStatus Budget::check_time() const {
  if (interrupt != nullptr && interrupt->load(std::memory_order_relaxed))
    return RunStatus::Interrupted;
  if (deadline && std::chrono::steady_clock::now() > *deadline) return RunStatus::OutOfTime;
  return RunStatus::Complete;
}

// Under AddressSanitizer the process's resident memory is mostly the sanitizer's (shadow memory,
// the quarantine of freed blocks): a budget there holds the engines to their own counts only.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kResidentMemoryIsTheProgramsOwn = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kResidentMemoryIsTheProgramsOwn = false;
#else
constexpr bool kResidentMemoryIsTheProgramsOwn = true;
#endif
#else
constexpr bool kResidentMemoryIsTheProgramsOwn = true;
#endif

bool Budget::memory_exceeded(std::size_t counted, std::size_t planned) const {
  if (max_memory_bytes != 0 && counted + planned > max_memory_bytes) return true;
  if (max_resident_bytes == 0 || !kResidentMemoryIsTheProgramsOwn) return false;
  // A large allocation reads the size afresh; for a small one the last millisecond's will do.
  return current_resident_bytes(planned >= (std::size_t{1} << 20)) + planned > max_resident_bytes;
}

namespace {

std::size_t read_resident_bytes() {
  static const int fd = open("/proc/self/statm", O_RDONLY | O_CLOEXEC);
  static const long page_size = sysconf(_SC_PAGESIZE);
  if (fd < 0 || page_size <= 0) return 0;
  char text[128];
  const ssize_t n = pread(fd, text, sizeof text - 1, 0);
  if (n <= 0) return 0;
  text[n] = '\0';
  // "size resident shared ...", in pages.
  char* at = text;
  std::strtoull(at, &at, 10);
  return static_cast<std::size_t>(std::strtoull(at, nullptr, 10)) *
         static_cast<std::size_t>(page_size);
}

}  // namespace

std::size_t current_resident_bytes(bool fresh) {
  static std::atomic<std::int64_t> read_at_ns{0};
  static std::atomic<std::size_t> last{0};
  const std::int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                               std::chrono::steady_clock::now().time_since_epoch())
                               .count();
  if (!fresh && now - read_at_ns.load(std::memory_order_relaxed) < 1'000'000)
    return last.load(std::memory_order_relaxed);
  const std::size_t bytes = read_resident_bytes();
  last.store(bytes, std::memory_order_relaxed);
  read_at_ns.store(now, std::memory_order_relaxed);
  return bytes;
}

std::size_t default_memory_budget() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page_size <= 0) return std::size_t{4} << 30;
  return static_cast<std::size_t>(static_cast<double>(pages) * static_cast<double>(page_size) *
                                  0.6);
}

std::size_t peak_resident_bytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) {
      std::istringstream fields(line.substr(6));
      std::size_t kib = 0;
      fields >> kib;
      return kib * 1024;
    }
  }
  return 0;
}

}  // namespace trussplan
