// Tests of the facility file: the shipped reference file is default_facility() byte for byte,
// round trips, the accepted shorthands, and every kind of bad file named by file, item and problem.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "test_files.hpp"
#include "trussplan/io/facility_file.hpp"

namespace trussplan {
namespace {

using io::facility_file_text;
using io::FacilityError;
using io::parse_facility;
using io::read_facility_file;

class FacilityFile : public test::ScratchDirectoryTest {
 protected:
  std::filesystem::path write(const std::string& name, const std::string& text) {
    const std::filesystem::path file = scratch_ / name;
    std::ofstream(file, std::ios::binary) << text;
    return file;
  }
  /// The reference file with `from` replaced by `to` (which must occur).
  std::string reference_with(const std::string& from, const std::string& to) {
    std::string text = test::read_text(kReferenceFile);
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
  }
  /// Reads `text` from a file and returns the error message ("" when it reads).
  std::string error_of(const std::string& text) {
    const std::filesystem::path file = write("bad.json", text);
    try {
      read_facility_file(file);
    } catch (const FacilityError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      EXPECT_EQ(message.rfind(file.string() + ": ", 0), 0u) << message;
      return message.substr(file.string().size() + 2);
    }
    return "";
  }

  const std::filesystem::path kReferenceFile = test::kDataDir / "facility" / "nasa-langley.json";
};

TEST_F(FacilityFile, ShippedFileIsTheDefaultByteForByte) {
  EXPECT_EQ(read_facility_file(kReferenceFile), default_facility());
  EXPECT_EQ(facility_file_text(default_facility()), test::read_text(kReferenceFile));
  EXPECT_FALSE(facility_problem(default_facility()));
  EXPECT_FALSE(default_facility().turntable_travel_limit_degrees);
}

TEST_F(FacilityFile, RoundTripOfAChangedFacility) {
  Facility f = default_facility();
  f.name = "bench rig \"B\"";
  f.turntable.max_speed = 12.5;
  f.base.friction = 0.1 + 0.2;  // not representable in short decimal: must still read back exactly
  f.strut_area = 3.3e-4;
  f.turntable_travel_limit_degrees = 270.0;
  const std::string text = facility_file_text(f);
  EXPECT_NE(text.find("Differs from the reference"), std::string::npos);
  EXPECT_EQ(read_facility_file(write("changed.json", text)), f);
  EXPECT_EQ(parse_facility(text, "text"), f);
}

TEST_F(FacilityFile, BareNumbersAndMissingLabelsAreAccepted) {
  const std::string text = reference_with(
      R"("install_time_per_strut": {"value": 60, "unit": "s", "source": "assumed", )",
      R"("install_time_per_strut": {"value": 45, )");
  Facility expected = default_facility();
  expected.install_time_per_strut = 45.0;
  std::string bare =
      reference_with(R"("gravity": {"value": 9.80665, "unit": "m/s^2", "source": )"
                     R"("measured", "note": "Standard gravity (a defined value); )"
                     R"(local gravity at Langley, Virginia, is within 0.1% of it."})",
                     R"("gravity": 9.81)");
  EXPECT_EQ(error_of(text), "");
  EXPECT_EQ(read_facility_file(write("t.json", text)), expected);
  EXPECT_DOUBLE_EQ(read_facility_file(write("bare.json", bare)).gravity, 9.81);
  const Facility limited = read_facility_file(
      write("limit.json", reference_with(R"("value": null)", R"("value": 200)")));
  EXPECT_EQ(limited.turntable_travel_limit_degrees, 200.0);
}

TEST_F(FacilityFile, BadFilesNameFileItemAndProblem) {
  // Unreadable.
  try {
    read_facility_file(scratch_ / "missing.json");
    ADD_FAILURE() << "no error";
  } catch (const FacilityError& e) {
    EXPECT_EQ(std::string(e.what()),
              (scratch_ / "missing.json").string() + ": cannot open: No such file or directory");
  }
  EXPECT_EQ(error_of("{\n  \"format\": \"trussplan-facility\",\n  \"version\": 1,\n}\n")
                .rfind("line 4, column 1: malformed JSON", 0),
            0u);
  EXPECT_EQ(error_of("[]"),
            "expected a facility object {\"format\": \"trussplan-facility\", ...}, got array []");
  EXPECT_EQ(error_of(reference_with("\"trussplan-facility\"", "\"trussplan-truss\"")),
            "format: expected \"trussplan-facility\", got string \"trussplan-truss\" (a truss "
            "file: give it as the FILE argument of plan, draw, compare and the others)");
  EXPECT_EQ(error_of(reference_with("\"version\": 1", "\"version\": 2")),
            "version: unsupported version 2 (this program reads version 1)");
  // A misspelt parameter, in an axis and at the top level.
  EXPECT_EQ(error_of(reference_with("\"max_acceleration\": {\"value\": 5,",
                                    "\"max_acceleraton\": {\"value\": 5,"))
                .rfind("turntable.max_acceleraton: unknown field (expected one of: max_speed, "
                       "max_acceleration, moving_mass, friction)",
                       0),
            0u);
  EXPECT_EQ(error_of(reference_with("\"strut_mass\"", "\"strut_weight\""))
                .rfind("strut_weight: unknown field", 0),
            0u);
  EXPECT_EQ(error_of(reference_with("\"unit\": \"deg/s\"", "\"unit\": \"rad/s\"")),
            "turntable.max_speed.unit: expected \"deg/s\", got \"rad/s\" (values are read in this "
            "unit only)");
  EXPECT_EQ(error_of(reference_with("\"source\": \"measured\"", "\"source\": \"guessed\"")),
            "gravity.source: expected \"measured\" or \"assumed\", got \"guessed\"");
  EXPECT_EQ(error_of(reference_with("{\"value\": 0.1, \"unit\": \"m/s\", \"source\": \"assumed\", "
                                    "\"note\": \"Not published; the base",
                                    "{\"value\": -0.1, \"unit\": \"m/s\", \"source\": "
                                    "\"assumed\", \"note\": \"Not published; the base")),
            "base.max_speed: must be positive, got -0.1 m/s");
  EXPECT_EQ(error_of(reference_with("{\"value\": 0.5, \"unit\": \"kg\"",
                                    "{\"value\": \"heavy\", \"unit\": \"kg\"")),
            "node_mass: expected a number in kg, got string \"heavy\"");
  EXPECT_EQ(error_of(reference_with("\"value\": null", "\"value\": 0")),
            "turntable_travel_limit: must be positive (or null for no limit)");
  EXPECT_EQ(error_of(reference_with("{\"value\": 1e+11,", "{\"valu\": 1e+11,"))
                .rfind("youngs_modulus.valu: unknown field", 0),
            0u);
  EXPECT_EQ(error_of(reference_with("\"name\":", "\"format\": \"trussplan-facility\", \"name\":")),
            "field \"format\": appears more than once in the same object");
  // A required parameter left out.
  std::string text = test::read_text(kReferenceFile);
  const std::size_t start = text.find("  \"strut_area\"");
  text.erase(start, text.find('\n', start) + 1 - start);
  EXPECT_EQ(error_of(text), "strut_area: required parameter is missing");
}

}  // namespace
}  // namespace trussplan
