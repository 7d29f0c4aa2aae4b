// The two ways a command reports a problem, shared with the Python module (python/): a wrong
// argument (UsageError; the module raises ValueError with the same message) and an outcome with an
// exit code of its own (CommandFailure).
#pragma once

#include <stdexcept>
#include <string>

#include "exit_codes.hpp"

namespace trussplan::apps {

/// A wrong or missing command-line argument found after parsing; exits with ExitCode::kUsage.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A verdict or outcome that ends the command with its own exit code and a one-line message (as
/// `trussplan check` does for an invalid plan, exit code 12).
class CommandFailure : public std::runtime_error {
 public:
  CommandFailure(ExitCode code, const std::string& message)
      : std::runtime_error(message), code_(code) {}
  ExitCode code() const { return code_; }

 private:
  ExitCode code_;
};

}  // namespace trussplan::apps
