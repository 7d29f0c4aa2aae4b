# The `trussplan` command: one executable, one source file per subcommand (see subcommands.hpp).
add_executable(trussplan main.cpp structure_source.cpp run_control.cpp piece_spec.cpp cmd_info.cpp
                         cmd_generate.cpp cmd_enumerate.cpp cmd_plan.cpp cmd_check.cpp
                         plan_common.cpp cmd_disassemble.cpp cmd_repair.cpp cmd_resume.cpp
                         cmd_score.cpp cmd_compare.cpp cmd_interactive.cpp cmd_draw.cpp
                         cmd_serve.cpp viewer_json.cpp output_file.cpp option_checks.cpp)
target_link_libraries(trussplan PRIVATE trussplan::io trussplan::search CLI11::CLI11 fmt::fmt
                                        PkgConfig::HTTPLIB Threads::Threads)
target_compile_definitions(trussplan PRIVATE TRUSSPLAN_VERSION="${PROJECT_VERSION}")
# build/trussplan, where README.md and the scripts run it.
set_target_properties(trussplan PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
# `trussplan serve` serves the page built into build/web (web/CMakeLists.txt).
target_compile_definitions(trussplan PRIVATE TRUSSPLAN_WEB_DIR="${TRUSSPLAN_WEB_OUTPUT_DIR}")
if(TARGET trussplan_web)
  add_dependencies(trussplan trussplan_web)
endif()

install(TARGETS trussplan RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
