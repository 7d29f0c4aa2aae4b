# Google Benchmark programs; long measurements live here, never in the timed tests.
function(trussplan_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE trussplan::search benchmark::benchmark)
endfunction()

trussplan_add_benchmark(enumerate_bench enumerate_bench.cpp)
trussplan_add_benchmark(plan_bench plan_bench.cpp)
target_link_libraries(plan_bench PRIVATE trussplan::io)
target_compile_definitions(plan_bench PRIVATE TRUSSPLAN_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
trussplan_add_benchmark(stability_bench stability_bench.cpp)
target_link_libraries(stability_bench PRIVATE trussplan::io)
target_compile_definitions(stability_bench PRIVATE TRUSSPLAN_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
