# Google Benchmark programs; long measurements live here, never in the timed tests.
function(trussplan_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE trussplan::search benchmark::benchmark)
endfunction()

trussplan_add_benchmark(enumerate_bench enumerate_bench.cpp)
