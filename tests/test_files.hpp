// Files for the tests that read and write real ones: the shipped data, the bad-input fixtures,
// and a scratch directory of each test's own.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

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

}  // namespace trussplan::test
