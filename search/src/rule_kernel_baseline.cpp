// The rule kernel for the baseline instruction set (its -march is set in search/CMakeLists.txt).
#define TRUSSPLAN_KERNEL_NAMESPACE baseline
#include "rule_kernel_impl.hpp"
