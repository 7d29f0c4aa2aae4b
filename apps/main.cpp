// `trussplan`: plans the robotic assembly of tetrahedral trusses. Parses the command line, runs
// the chosen subcommand and turns every failure into one line on stderr and a documented exit code.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string_view>
#include <vector>

#include "exit_codes.hpp"
#include "subcommands.hpp"
#include "trussplan/io/errors.hpp"
#include "trussplan/search/packed_state.hpp"
#include "trussplan/search/rule_kernel.hpp"

namespace trussplan::apps {
namespace {

int fail(ExitCode code, std::string_view message) {
  std::cerr << "trussplan: error: " << io::single_line(message) << '\n';
  return static_cast<int>(code);
}

/// The help that lists what the user got wrong: the subcommand's own, once one was named.
std::string help_hint(CLI::App& app) {
  const std::vector<CLI::App*> named = app.get_subcommands();
  if (named.empty()) return " (see trussplan --help)";
  return " (see trussplan " + named.front()->get_name() + " --help)";
}

/// "trussplan 1.2.0, rule kernel avx512 (the fastest this processor runs)".
std::string version_line() {
  const bool forced = forced_rule_kernel().has_value();
  return std::string("trussplan ") + TRUSSPLAN_VERSION + ", rule kernel " +
         to_string(active_rule_kernel()) +
         (forced ? " (forced by TRUSSPLAN_KERNEL)" : " (the fastest this processor runs)");
}

int run(int argc, char** argv) {
  try {
    active_rule_kernel();
  } catch (const std::invalid_argument& e) {
    return fail(ExitCode::kUsage, e.what());
  }
  CLI::App app{"Plans the robotic assembly of two-layer tetrahedral truss structures.",
               "trussplan"};
  app.set_version_flag("--version", version_line());
  app.set_help_all_flag("--help-all", "Print the help of every subcommand, with all its options");
  app.require_subcommand(1);
  app.footer(exit_codes_help());
  const std::vector<Subcommand> subcommands = {
      add_info_command(app),    add_generate_command(app),    add_enumerate_command(app),
      add_plan_command(app),    add_check_command(app),       add_disassemble_command(app),
      add_repair_command(app),  add_resume_command(app),      add_score_command(app),
      add_compare_command(app), add_interactive_command(app), add_draw_command(app),
      add_serve_command(app),
  };

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version arrive as "errors" with exit code 0: CLI11 prints them.
    if (e.get_exit_code() == 0) return app.exit(e);
    // CLI11 reports a misspelt subcommand or option as a missing subcommand; name what was given.
    std::string message = e.what();
    if (app.get_subcommands().empty() && !app.remaining().empty()) {
      const std::string given = app.remaining().front();
      message =
          (given.starts_with('-') ? "unknown option \"" : "unknown subcommand \"") + given + "\"";
    }
    return fail(ExitCode::kUsage, message + help_hint(app));
  }
  for (const Subcommand& subcommand : subcommands) {
    if (subcommand.command->parsed()) {
      ExitCode code = ExitCode::kSuccess;
      try {
        code = subcommand.run();
      } catch (const UsageError& e) {
        return fail(ExitCode::kUsage, e.what() + help_hint(app));
      }
      std::cout.flush();
      if (!std::cout) return fail(ExitCode::kOutput, "standard output could not be written");
      return static_cast<int>(code);
    }
  }
  return fail(ExitCode::kInternal, "internal error: no subcommand ran");
}

}  // namespace
}  // namespace trussplan::apps

int main(int argc, char** argv) {
  using trussplan::apps::ExitCode;
  using trussplan::apps::fail;
  try {
    return trussplan::apps::run(argc, argv);
  } catch (const trussplan::apps::UsageError& e) {
    return fail(ExitCode::kUsage, e.what());
  } catch (const trussplan::io::InputError& e) {
    return fail(ExitCode::kInput, e.what());
  } catch (const trussplan::io::OutputError& e) {
    return fail(ExitCode::kOutput, e.what());
  } catch (const trussplan::apps::CommandFailure& e) {
    return fail(e.code(), e.what());
  } catch (const trussplan::StateTooWide& e) {
    return fail(ExitCode::kInput, e.what());
  } catch (const std::exception& e) {
    return fail(ExitCode::kInternal, std::string("internal error: ") + e.what());
  } catch (...) {
    return fail(ExitCode::kInternal, "internal error: unknown exception");
  }
}
