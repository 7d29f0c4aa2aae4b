// Prints the rule kernels (search/include/trussplan/search/rule_kernel.hpp) this processor runs,
// so that tests/CMakeLists.txt can run the suite under each. The same checks as
// rule_kernel_supported, which the configure step cannot link.
#include <cstdio>

int main() {
  std::printf("baseline");
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("bmi2") &&
      __builtin_cpu_supports("fma"))
    std::printf(";avx2");
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
      __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl"))
    std::printf(";avx512");
  return 0;
}
