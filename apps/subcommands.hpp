// How subcommands plug into `trussplan`.
//
// Each subcommand lives in its own file cmd_NAME.cpp and defines add_NAME_command, which adds the
// subcommand and its options to the CLI11 app and returns its entry point. To add a subcommand:
// write cmd_NAME.cpp, declare add_NAME_command below, add it to the list in main.cpp's run() and
// add the file to apps/CMakeLists.txt.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

#include "exit_codes.hpp"
#include "usage_error.hpp"

namespace trussplan::apps {

struct Subcommand {
  CLI::App* command;
  /// Runs the subcommand once its options are parsed. Reports problems by throwing UsageError,
  /// io::InputError, io::OutputError or CommandFailure, which main turns into a message and an
  /// exit code.
  std::function<ExitCode()> run;
};

Subcommand add_info_command(CLI::App& app);
Subcommand add_generate_command(CLI::App& app);
Subcommand add_enumerate_command(CLI::App& app);
Subcommand add_plan_command(CLI::App& app);
Subcommand add_check_command(CLI::App& app);
Subcommand add_disassemble_command(CLI::App& app);
Subcommand add_repair_command(CLI::App& app);
Subcommand add_resume_command(CLI::App& app);
Subcommand add_score_command(CLI::App& app);
Subcommand add_compare_command(CLI::App& app);
Subcommand add_interactive_command(CLI::App& app);
Subcommand add_draw_command(CLI::App& app);
Subcommand add_serve_command(CLI::App& app);

}  // namespace trussplan::apps
