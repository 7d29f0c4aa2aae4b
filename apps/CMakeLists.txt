# What the `trussplan` command and the Python module (python/) share: how each command drives the
# engines (planning with its greedy comparison, the enumeration report, candidate scoring, the
# term comparison, restructuring), so that both give the same results and the same files.
add_library(trussplan_commands STATIC piece_spec.cpp byte_size.cpp plan_run.cpp enumeration_report.cpp
                                      candidate_scoring.cpp term_comparison.cpp restructuring.cpp
                                      plan_verdict.cpp)
target_include_directories(trussplan_commands PUBLIC .)
target_link_libraries(trussplan_commands PUBLIC trussplan::io trussplan::search fmt::fmt
                                         PRIVATE Threads::Threads)

# The `trussplan` command: one executable, one source file per subcommand (see subcommands.hpp).
add_executable(trussplan main.cpp structure_source.cpp run_control.cpp cmd_info.cpp
                         cmd_generate.cpp cmd_enumerate.cpp cmd_plan.cpp cmd_check.cpp
                         plan_common.cpp cmd_disassemble.cpp cmd_repair.cpp cmd_resume.cpp
                         cmd_score.cpp cmd_compare.cpp cmd_interactive.cpp cmd_draw.cpp
                         cmd_serve.cpp viewer_json.cpp output_file.cpp option_checks.cpp)
target_link_libraries(trussplan PRIVATE trussplan_commands trussplan::io trussplan::search
                                        CLI11::CLI11 fmt::fmt PkgConfig::HTTPLIB Threads::Threads)
target_compile_definitions(trussplan PRIVATE TRUSSPLAN_VERSION="${PROJECT_VERSION}")
# build/trussplan, where README.md and the scripts run it.
set_target_properties(trussplan PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
# `trussplan serve` serves the page built into build/web (web/CMakeLists.txt).
target_compile_definitions(trussplan PRIVATE TRUSSPLAN_WEB_DIR="${TRUSSPLAN_WEB_OUTPUT_DIR}")
if(TARGET trussplan_web)
  add_dependencies(trussplan trussplan_web)
endif()

install(TARGETS trussplan RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
