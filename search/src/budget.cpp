#include "trussplan/search/budget.hpp"

#include <unistd.h>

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

RunStatus Budget::check_time() const {
  if (interrupt != nullptr && interrupt->load(std::memory_order_relaxed))
    return RunStatus::Interrupted;
  if (deadline && std::chrono::steady_clock::now() > *deadline) return RunStatus::OutOfTime;
  return RunStatus::Complete;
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
