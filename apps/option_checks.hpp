// The checks of options that every subcommand shares, with messages a person can act on (CLI11's
// own range check prints its bounds to 17 digits, e.g. "0.000000 to 1.797...e308").
#pragma once

#include <CLI/CLI.hpp>

namespace trussplan::apps {

/// An option that names a file or folder to write: not empty ("-" is stdout, output_file.hpp).
CLI::Validator output_path_check();

/// An option in seconds: a finite number, 0 or more (0: no limit).
CLI::Validator seconds_check();

/// An option that counts something: a whole number, 0 or more.
CLI::Validator count_check();

}  // namespace trussplan::apps
