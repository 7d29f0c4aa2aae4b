// Fuzz target: the plan reader and the checker, as `trussplan check` runs them
// (io::read_plan_string, then io::check_plan: the production rules replayed by AssemblyReplay,
// every task's costs recomputed by task_cost_breakdown, the recorded values compared). Any input
// must either be refused with an InputError or get a verdict (valid, or the first violation);
// anything else (another exception, a crash, a sanitizer report, a hang) is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "trussplan/io/errors.hpp"
#include "trussplan/io/plan_check.hpp"
#include "trussplan/io/plan_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const trussplan::io::PlanDocument plan = trussplan::io::read_plan_string(text, "fuzz.json");
    const trussplan::io::PlanVerdict verdict = trussplan::io::check_plan(plan);
    if (verdict.violation) {
      (void)verdict.violation->where(static_cast<int>(plan.tasks.size()));
    }
  } catch (const trussplan::io::InputError&) {
    // Refused with a message: what a malformed plan file should get.
  }
  return 0;
}
