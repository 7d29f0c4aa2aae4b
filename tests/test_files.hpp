// Files for the tests that read and write real ones: the shipped data, the bad-input fixtures,
// and a scratch directory of each test's own.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace trussplan::test {

inline const std::filesystem::path kDataDir = TRUSSPLAN_DATA_DIR;
inline const std::filesystem::path kBadInputDir =
    std::filesystem::path(TRUSSPLAN_TEST_DIR) / "data" / "bad";

/// The whole contents of `file` ("" when it cannot be read).
inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// A fixture whose tests each get an empty directory `scratch_`, named after the process and the
/// test so that parallel ctest runs never share one, and removed after the test.
class ScratchDirectoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = std::filesystem::temp_directory_path() /
               ("trussplan-test-" + std::to_string(::getpid()) + "-" +
                ::testing::UnitTest::GetInstance()->current_test_info()->test_suite_name() + "-" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(scratch_);
    std::filesystem::create_directories(scratch_);
  }
  void TearDown() override { std::filesystem::remove_all(scratch_); }

  std::filesystem::path scratch_;
};

/// `word` in single quotes for the shell.
inline std::string quoted(const std::string& word) {
  std::string out = "'";
  for (char c : word)
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// What a command run through the shell did.
struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs `command` (already shell-quoted where needed) with stderr to `err_file`.
inline CommandResult run_command(const std::string& command,
                                 const std::filesystem::path& err_file) {
  const std::string line = command + " 2>" + quoted(err_file.string());
  CommandResult result;
  FILE* pipe = ::popen(line.c_str(), "r");
  if (pipe == nullptr) {
    ADD_FAILURE() << "cannot run " << line;
    return result;
  }
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;)
    result.out.append(buffer, n);
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.err = read_text(err_file);
  return result;
}

#ifdef TRUSSPLAN_EXE
/// A test that runs the built `trussplan` in its own scratch directory.
class CommandLineTest : public ScratchDirectoryTest {
 protected:
  using Result = CommandResult;
  /// Runs trussplan with `args` (already shell-quoted where needed).
  Result run(const std::string& args) const {
    return run_command(quoted(TRUSSPLAN_EXE) + " " + args, scratch_ / "stderr");
  }
  /// A shipped data file and a file of the scratch directory, quoted for the shell.
  static std::string data(const char* name) { return quoted((kDataDir / name).string()); }
  std::string path(const char* name) const { return quoted((scratch_ / name).string()); }
};
#endif

}  // namespace trussplan::test
