// Which rule kernel runs: the processor's best, or the one TRUSSPLAN_KERNEL names.
#include "trussplan/search/rule_kernel.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace trussplan {
namespace kernel {
// One per instruction set, each in its own translation unit (rule_kernel_impl.hpp).
namespace baseline {
template <int W>
const Functions<W>& functions();
}
namespace avx2 {
template <int W>
const Functions<W>& functions();
}
namespace avx512 {
template <int W>
const Functions<W>& functions();
}

template <int W>
const Functions<W>& functions(RuleKernel kernel) {
  switch (kernel) {
    case RuleKernel::Avx512:
      return avx512::functions<W>();
    case RuleKernel::Avx2:
      return avx2::functions<W>();
    case RuleKernel::Baseline:
      break;
  }
  return baseline::functions<W>();
}

template const Functions<1>& functions<1>(RuleKernel);
template const Functions<2>& functions<2>(RuleKernel);
template const Functions<3>& functions<3>(RuleKernel);
template const Functions<4>& functions<4>(RuleKernel);

}  // namespace kernel

const char* to_string(RuleKernel kernel) {
  switch (kernel) {
    case RuleKernel::Baseline:
      return "baseline";
    case RuleKernel::Avx2:
      return "avx2";
    case RuleKernel::Avx512:
      return "avx512";
  }
  return "?";
}

std::optional<RuleKernel> rule_kernel_from_string(std::string_view name) {
  for (RuleKernel k : kAllRuleKernels) {
    if (name == to_string(k)) return k;
  }
  return std::nullopt;
}

bool rule_kernel_supported(RuleKernel kernel) {
  switch (kernel) {
    case RuleKernel::Baseline:
      return true;
    case RuleKernel::Avx2:
      // x86-64-v3, as rule_kernel_avx2.cpp is compiled.
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("bmi2") &&
             __builtin_cpu_supports("fma");
    case RuleKernel::Avx512:
      // x86-64-v4, as rule_kernel_avx512.cpp is compiled.
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl");
  }
  return false;
}

std::optional<RuleKernel> forced_rule_kernel() {
  const char* forced = std::getenv("TRUSSPLAN_KERNEL");
  if (forced == nullptr || *forced == 0) return std::nullopt;
  const std::optional<RuleKernel> kernel = rule_kernel_from_string(forced);
  if (!kernel) {
    throw std::invalid_argument(std::string("TRUSSPLAN_KERNEL=") + forced +
                                ": expected baseline, avx2 or avx512");
  }
  if (!rule_kernel_supported(*kernel)) {
    throw std::invalid_argument(std::string("TRUSSPLAN_KERNEL=") + forced +
                                ": this processor cannot run that kernel");
  }
  return kernel;
}

namespace {

RuleKernel choose_rule_kernel() {
  if (const std::optional<RuleKernel> forced = forced_rule_kernel()) return *forced;
  for (RuleKernel k : {RuleKernel::Avx512, RuleKernel::Avx2}) {
    if (rule_kernel_supported(k)) return k;
  }
  return RuleKernel::Baseline;
}

}  // namespace

RuleKernel active_rule_kernel() {
  static const RuleKernel kernel = choose_rule_kernel();
  return kernel;
}

}  // namespace trussplan
