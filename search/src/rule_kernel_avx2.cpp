// The rule kernel for the avx2 instruction set (its -march is set in search/CMakeLists.txt).
#define TRUSSPLAN_KERNEL_NAMESPACE avx2
#include "rule_kernel_impl.hpp"
