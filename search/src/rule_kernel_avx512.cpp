// The rule kernel for the avx512 instruction set (its -march is set in search/CMakeLists.txt).
#define TRUSSPLAN_KERNEL_NAMESPACE avx512
#include "rule_kernel_impl.hpp"
