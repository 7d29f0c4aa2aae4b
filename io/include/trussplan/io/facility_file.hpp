// Reading and writing facility files (format in docs/facility.md). The facility's values and
// their checks are the cost model's (trussplan/costs/facility.hpp); this is the file.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>

#include "trussplan/costs/facility.hpp"
#include "trussplan/io/errors.hpp"

namespace trussplan::io {

/// A facility file that cannot be used: an InputError whose what() is the single line
/// "FILE: ITEM: PROBLEM" (or "FILE: PROBLEM" when the problem concerns the whole file, as when it
/// cannot be read). ITEM is the parameter's path in the file, e.g. "turntable.max_speed".
class FacilityError : public InputError {
 public:
  FacilityError(std::string file, std::string item, std::string problem)
      : InputError(std::move(file), std::move(item), std::move(problem)) {}
  const std::string& file() const { return source(); }
};

/// Reads a facility file. Every parameter is required; each is an object {"value": V, "unit": U,
/// "source": "measured"|"assumed", "note": TEXT} whose unit, when given, must be the documented
/// one, or a bare number in the documented unit. Unknown fields, repeated fields and out-of-range
/// values are errors: a misspelt parameter must not silently leave the facility different from
/// what its author meant.
Facility read_facility_file(const std::filesystem::path& file);
/// Parses the text of a facility file; `source` names it in errors.
Facility parse_facility(std::string_view text, const std::string& source);

/// The facility as the text of a facility file that read_facility_file reads back to an equal
/// Facility (every value written in the shortest form that reads back exactly). A value equal to
/// the reference's is written with the reference's source and note, any other as "assumed" with a
/// note saying it differs from the reference; so facility_file_text(default_facility()) is
/// data/facility/nasa-langley.json byte for byte. Throws std::invalid_argument for a facility with
/// a facility_problem.
std::string facility_file_text(const Facility& facility);

}  // namespace trussplan::io
