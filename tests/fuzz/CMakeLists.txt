# Fuzz targets: each fuzz_NAME.cpp defines LLVMFuzzerTestOneInput for one input format, and its
# seed corpus is corpus/NAME/. With TRUSSPLAN_FUZZ each becomes a libFuzzer executable fuzz_NAME
# (scripts/fuzz.sh runs them); with the tests each also becomes replay_NAME, which runs the same
# function over the seed corpus and over regressions/NAME/ (inputs that once crashed or hung),
# registered with ctest so that the normal suite keeps every crash found fixed.
set(TRUSSPLAN_FUZZ_TARGETS truss_reader plan_checker cost_expression)

foreach(name IN LISTS TRUSSPLAN_FUZZ_TARGETS)
  if(TRUSSPLAN_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE trussplan::io)
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()
  if(TRUSSPLAN_BUILD_TESTS)
    add_executable(replay_${name} fuzz_${name}.cpp replay_main.cpp)
    target_link_libraries(replay_${name} PRIVATE trussplan::io)
    add_test(NAME fuzz_replay.${name}
             COMMAND replay_${name} "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}"
                     "${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}")
    set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS "unit;fuzz" TIMEOUT 300)
  endif()
endforeach()
