include(GoogleTest)

# The rule kernels this machine runs (rule_kernel.hpp): tests given EVERY_KERNEL run once under
# each other one too, with TRUSSPLAN_KERNEL set and the kernel's name as a suffix, so that counts,
# optima and plan files are checked on every instruction set the machine has.
try_run(kernels_ran kernels_compiled "${CMAKE_BINARY_DIR}/rule_kernels"
        "${PROJECT_SOURCE_DIR}/cmake/rule_kernels.cpp" RUN_OUTPUT_VARIABLE TRUSSPLAN_MACHINE_KERNELS)
if(NOT kernels_compiled OR NOT kernels_ran EQUAL 0)
  set(TRUSSPLAN_MACHINE_KERNELS "baseline")
endif()
message(STATUS "Rule kernels this machine runs: ${TRUSSPLAN_MACHINE_KERNELS}")

# trussplan_add_test(NAME SOURCES... [LIBS libs...] [PREFIX text] [LABEL label] [EVERY_KERNEL]): one
# GoogleTest executable, registered with ctest (each test's name preceded by PREFIX, if given),
# labelled `unit` unless LABEL says otherwise.
function(trussplan_add_test name)
  cmake_parse_arguments(ARG "EVERY_KERNEL" "PREFIX;LABEL" "LIBS" ${ARGN})
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE TRUSSPLAN_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                                             TRUSSPLAN_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  gtest_discover_tests(${name} TEST_PREFIX "${ARG_PREFIX}" DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS ${ARG_LABEL})
  if(ARG_EVERY_KERNEL)
    list(GET TRUSSPLAN_MACHINE_KERNELS -1 fastest)
    foreach(kernel IN LISTS TRUSSPLAN_MACHINE_KERNELS)
      if(NOT kernel STREQUAL fastest)  # the fastest is the default run above
        gtest_discover_tests(${name} TEST_PREFIX "${ARG_PREFIX}" TEST_SUFFIX ".${kernel}"
                             DISCOVERY_TIMEOUT 60
                             PROPERTIES LABELS kernel ENVIRONMENT "TRUSSPLAN_KERNEL=${kernel}")
      endif()
    endforeach()
  endif()
endfunction()

trussplan_add_test(core_test core_test.cpp LIBS trussplan::core)
trussplan_add_test(enumerate_test enumerate_test.cpp LIBS trussplan::search EVERY_KERNEL)
# Counts on canonical states, weighted by orbit sizes, against the direct engines.
trussplan_add_test(canonical_enumerate_test canonical_enumerate_test.cpp LIBS trussplan::io)
trussplan_add_test(io_test io_test.cpp LIBS trussplan::io)
# Runs the built `trussplan` binary end to end.
trussplan_add_test(cli_test cli_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(cli_test PRIVATE TRUSSPLAN_EXE="$<TARGET_FILE:trussplan>")
add_dependencies(cli_test trussplan)
# What a new user met: messages, option checks, layout, the interactive session's stops.
trussplan_add_test(newcomer_cli_test newcomer_cli_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(newcomer_cli_test PRIVATE TRUSSPLAN_EXE="$<TARGET_FILE:trussplan>")
add_dependencies(newcomer_cli_test trussplan)
trussplan_add_test(planner_test planner_test.cpp LIBS trussplan::search EVERY_KERNEL)
trussplan_add_test(plan_improvement_test plan_improvement_test.cpp LIBS trussplan::io)
target_include_directories(plan_improvement_test PRIVATE ${PROJECT_SOURCE_DIR}/search/src)
trussplan_add_test(completion_oracle_test completion_oracle_test.cpp LIBS trussplan::io)
# The flat state memo the cost model memoises inertias and deflections in.
trussplan_add_test(state_set_test state_set_test.cpp LIBS trussplan::search)
# The packed form of the searches' stored states, against the states themselves.
trussplan_add_test(state_codec_test state_codec_test.cpp LIBS trussplan::io)
target_include_directories(state_codec_test PRIVATE ${PROJECT_SOURCE_DIR}/search/src)
# The worked numbers and examples of docs/model.md, from the shipped data files.
trussplan_add_test(model_doc_test model_doc_test.cpp LIBS trussplan::io)
trussplan_add_test(rules_kernel_test rules_kernel_test.cpp LIBS trussplan::search)
target_include_directories(rules_kernel_test PRIVATE ${PROJECT_SOURCE_DIR}/search/src)
# The truss's symmetries under gravity: found from the model, they keep the rules and the sag.
trussplan_add_test(symmetry_test symmetry_test.cpp LIBS trussplan::search)
# The NASA truss's stability optimum with the first piece free against each first piece's.
trussplan_add_test(stability_slow_test stability_slow_test.cpp LIBS trussplan::io LABEL slow)
trussplan_add_test(repair_test repair_test.cpp LIBS trussplan::search)
# Disassembly past one state word: the removal oracle and the 3-ring's rotation optima (issue 13).
trussplan_add_test(disassembly_scale_test disassembly_scale_test.cpp LIBS trussplan::search)
# Every cost-to-go bound at every (state, pose) pair against the exact cost to go, and the guards
# that stop an engine before its ids wrap; both reach into the engine's own headers (search/src).
trussplan_add_test(bounds_test bounds_test.cpp LIBS trussplan::io)
trussplan_add_test(id_limits_test id_limits_test.cpp LIBS trussplan::search)
target_include_directories(bounds_test PRIVATE ${PROJECT_SOURCE_DIR}/search/src)
target_include_directories(id_limits_test PRIVATE ${PROJECT_SOURCE_DIR}/search/src)
target_include_directories(planner_test PRIVATE ${PROJECT_SOURCE_DIR}/search/src)
trussplan_add_test(advisor_test advisor_test.cpp LIBS trussplan::search)
trussplan_add_test(costs_test costs_test.cpp LIBS trussplan::costs Eigen3::Eigen)
# The stability solver against the CHOLMOD reference on real states of four trusses; the states'
# struts come from the engines' own cost model (search/src).
trussplan_add_test(stability_solver_test stability_solver_test.cpp LIBS trussplan::io)
target_include_directories(stability_solver_test PRIVATE ${PROJECT_SOURCE_DIR}/search/src)
trussplan_add_test(plan_file_test plan_file_test.cpp LIBS trussplan::io)
trussplan_add_test(facility_file_test facility_file_test.cpp LIBS trussplan::io)
trussplan_add_test(pareto_test pareto_test.cpp LIBS trussplan::io)
# The supported points of a front by weighted sums: on point sets, and A* past one word against
# the exact DP.
trussplan_add_test(supported_front_test supported_front_test.cpp LIBS trussplan::io)
# compare past one word against the exact front at the same width.
trussplan_add_test(term_comparison_test term_comparison_test.cpp LIBS trussplan_commands)
# Every engine and the checker against the facility's limits (the turntable's travel).
trussplan_add_test(facility_limits_test facility_limits_test.cpp LIBS trussplan::io)
# Plans through mechanisms: feasible, infinitely costly, accepted by check.
trussplan_add_test(mechanism_test mechanism_test.cpp LIBS trussplan::io)
trussplan_add_test(score_test score_test.cpp LIBS trussplan::io EVERY_KERNEL)
# score and compare end to end; expat parses the SVG charts.
pkg_check_modules(EXPAT REQUIRED IMPORTED_TARGET expat)
trussplan_add_test(score_cli_test score_cli_test.cpp LIBS nlohmann_json::nlohmann_json
                   PkgConfig::EXPAT)
target_compile_definitions(score_cli_test PRIVATE TRUSSPLAN_EXE="$<TARGET_FILE:trussplan>")
add_dependencies(score_cli_test trussplan)
# The drawings (grid, state, plan as SVG/PNG; the state graph as DOT); expat parses the SVG.
trussplan_add_test(drawing_test drawing_test.cpp LIBS trussplan::io PkgConfig::EXPAT PREFIX drawing.)
# `trussplan draw` end to end.
trussplan_add_test(draw_cli_test draw_cli_test.cpp PREFIX draw_cli.)
target_compile_definitions(draw_cli_test PRIVATE TRUSSPLAN_EXE="$<TARGET_FILE:trussplan>")
add_dependencies(draw_cli_test trussplan)
# The viewer of `trussplan serve` in headless Chromium (Debian's, driven by playwright-core from
# web/node_modules), and its API's answers to bad requests; screenshots go to test-artifacts/.
if(TARGET trussplan_web)
  find_program(TRUSSPLAN_CHROMIUM NAMES chromium chromium-browser)
  set(browser_args --trussplan $<TARGET_FILE:trussplan> --web "${PROJECT_SOURCE_DIR}/web"
                   --artifacts "${CMAKE_BINARY_DIR}/test-artifacts")
  add_test(NAME browser_bad_requests
           COMMAND "${TRUSSPLAN_NODE}" "${CMAKE_CURRENT_SOURCE_DIR}/browser/bad_requests.test.mjs"
                   ${browser_args})
  set_tests_properties(browser_bad_requests PROPERTIES LABELS browser TIMEOUT 120)
  add_test(NAME browser_past_one_word
           COMMAND "${TRUSSPLAN_NODE}" "${CMAKE_CURRENT_SOURCE_DIR}/browser/past_one_word.test.mjs"
                   ${browser_args})
  set_tests_properties(browser_past_one_word PROPERTIES LABELS browser TIMEOUT 120)
  if(TRUSSPLAN_CHROMIUM)
    add_test(NAME browser_viewer
             COMMAND "${TRUSSPLAN_NODE}" "${CMAKE_CURRENT_SOURCE_DIR}/browser/viewer.test.mjs"
                     ${browser_args} --chromium "${TRUSSPLAN_CHROMIUM}")
    set_tests_properties(browser_viewer PROPERTIES LABELS browser TIMEOUT 180)
  else()
    message(WARNING "chromium not found: the browser test of the viewer is not run "
                    "(scripts/install-deps.sh installs it)")
  endif()
endif()

# cmake --install, then the installed program alone: it plans and serves its page.
if(TARGET trussplan_web)
  add_test(NAME install.RunsFromItsPrefix
           COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh" "${CMAKE_BINARY_DIR}")
  set_tests_properties(install.RunsFromItsPrefix PROPERTIES LABELS unit)
endif()

# The budgets' promises, end to end on the release binary (a sanitizer's shadow memory and
# slowdown are not what a user runs): --max-memory caps resident memory, --time-limit stops
# within half a second. Each runs alone, so that the other tests' load does not skew its clock.
if(NOT TRUSSPLAN_SANITIZE AND NOT TRUSSPLAN_FUZZ)
  add_test(NAME budgets.MemoryCapBoundsResidentMemory
           COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/memory_cap_test.sh" $<TARGET_FILE:trussplan>
                   "${PROJECT_SOURCE_DIR}/data" 24 96)
  add_test(NAME budgets.TimeLimitStopsWithinHalfASecond
           COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/time_limit_test.sh" $<TARGET_FILE:trussplan>
                   "${PROJECT_SOURCE_DIR}/data" 2)
  set_tests_properties(budgets.MemoryCapBoundsResidentMemory budgets.TimeLimitStopsWithinHalfASecond
                       PROPERTIES LABELS unit RUN_SERIAL TRUE TIMEOUT 300)
endif()
