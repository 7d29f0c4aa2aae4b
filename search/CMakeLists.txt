# Production rules as precomputed masks, packed states, and the engines over the state graph.
add_library(trussplan_search src/rules.cpp src/budget.cpp src/enumerate.cpp
                             src/canonical_enumerate.cpp src/state_graph.cpp
                             src/reference_rules.cpp src/planner.cpp src/repair.cpp
                             src/pareto.cpp src/supported_front.cpp src/score.cpp src/advisor.cpp src/rule_kernel.cpp
                             src/rule_kernel_baseline.cpp src/rule_kernel_avx2.cpp
                             src/rule_kernel_avx512.cpp)
# One rule kernel per instruction set, chosen at run time (rule_kernel.hpp). Each file's -march
# comes after the project's, so it holds even in a -march=native build.
set_source_files_properties(src/rule_kernel_baseline.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64")
set_source_files_properties(src/rule_kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64-v3")
set_source_files_properties(src/rule_kernel_avx512.cpp PROPERTIES COMPILE_OPTIONS
                                                                 "-march=x86-64-v4")
add_library(trussplan::search ALIAS trussplan_search)
target_include_directories(trussplan_search PUBLIC include PRIVATE src)
target_link_libraries(trussplan_search PUBLIC trussplan::core trussplan::costs Boost::headers
                                        PRIVATE Threads::Threads)
