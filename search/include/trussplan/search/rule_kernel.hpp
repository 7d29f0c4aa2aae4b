// The vector rule kernel's data and its instruction sets. RuleTables (rules.hpp) lays every rule
// out as structure-of-arrays masks, eight rules to a block; a kernel evaluates every block on one
// state. The same source is compiled once per instruction set (search/src/rule_kernel_*.cpp) and
// the best one the processor runs is chosen at run time, so one binary runs at full speed on any
// x86-64 machine and a build needs no -march=native.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "trussplan/search/packed_state.hpp"

namespace trussplan {

/// The instruction sets a kernel is compiled for, slowest first.
enum class RuleKernel : std::uint8_t { Baseline, Avx2, Avx512 };
inline constexpr RuleKernel kAllRuleKernels[] = {RuleKernel::Baseline, RuleKernel::Avx2,
                                                 RuleKernel::Avx512};

/// "baseline" (x86-64, SSE2), "avx2" (x86-64-v3), "avx512" (x86-64-v4).
const char* to_string(RuleKernel kernel);
std::optional<RuleKernel> rule_kernel_from_string(std::string_view name);

/// Whether this processor can run `kernel`.
bool rule_kernel_supported(RuleKernel kernel);

/// The kernel TRUSSPLAN_KERNEL (baseline, avx2 or avx512) forces, if it is set and not empty.
/// Throws std::invalid_argument, naming the variable, for an unknown name or a kernel the
/// processor cannot run.
std::optional<RuleKernel> forced_rule_kernel();

/// The kernel every RuleTables uses unless told otherwise: the forced one, else the fastest the
/// processor runs. Decided once per process; throws as forced_rule_kernel.
RuleKernel active_rule_kernel();

namespace kernel {

inline constexpr int kLanes = 8;
/// Eight 64-bit lanes. GCC lowers the operations to whatever vectors the target has: one zmm
/// register with AVX-512, two ymm with AVX2, four xmm with SSE2.
using Lanes = std::uint64_t __attribute__((vector_size(8 * kLanes)));

/// Eight tetrahedron rules side by side (attachment by a face, six directions). Each mask has
/// one vector per state word. Padding lanes never match (unit_mask all ones).
// Aligned to a cache line whatever the target: a vector type's own alignment is only 16 bytes
// where the compiler targets no AVX, and the kernels of every instruction set share these.
template <int W>
struct alignas(64) TetrahedronBlock {
  Lanes unit_mask[W], attach[W];
  Lanes blocked[6][W];
};
/// Eight P_m rules (support by two tetrahedra or none, one direction). Padding lanes never
/// match (required all ones). `tested` is the rule's unit mask and its clearance together: the
/// two are disjoint and `required` lies in the unit, so that the state matches the rule on
/// `tested` exactly when its unit holds what the rule requires and the direction is clear.
template <int W>
struct alignas(64) PentahedronBlock {
  Lanes tested[W], required[W], required_after[W], support[W];
  Lanes needs_support;
};

/// The blocks of one RuleTables, tetrahedra first.
template <int W>
struct Blocks {
  const TetrahedronBlock<W>* tetrahedra = nullptr;
  std::size_t tetrahedron_count = 0;
  const PentahedronBlock<W>* pentahedra = nullptr;
  std::size_t pentahedron_count = 0;
  /// The words the state layout uses (at most W). Every rule's masks are zero beyond them, and
  /// padding lanes fail within them, so a kernel need not read the rest.
  int words = W;
};

/// Evaluates every block on `s` (installations, or with the removal form whether each rule
/// installed its piece last): dirs[b] gets block b's feasible directions per lane, bit
/// 8 * b + lane of `live` is set for each lane with any. `live` must start zeroed.
template <int W>
using EvaluateBlocks = void (*)(const Blocks<W>& blocks, const Bits<W>& s, Lanes* dirs,
                                std::uint64_t* live);

template <int W>
struct Functions {
  EvaluateBlocks<W> installations;
  EvaluateBlocks<W> removals;
};

/// The kernel compiled for `kernel` (which the processor must support).
template <int W>
const Functions<W>& functions(RuleKernel kernel);

}  // namespace kernel
}  // namespace trussplan
