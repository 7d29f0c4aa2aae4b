// The assembly facility: the three robot axes (turntable, carriage, base), the install time per
// strut, and the masses and stiffness of the hardware, as read from data/facility/*.json.
//
// The reference facility is the NASA Langley one of reference-scenario section 5. Only its strut
// length (2 m, which lives in the truss file) and the 102-strut, 8 m truss are public figures; the
// kinematic and mass figures are plausible assumptions, labelled as such in the data file and in
// docs/facility.md. Nothing here depends on a particular truss.
#pragma once

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace trussplan {

/// The limits and load of one axis. For the turntable the units are angular: max_speed deg/s,
/// max_acceleration deg/s^2, moving_mass = the table's own moment of inertia in kg m^2 and
/// friction = a torque in N m (energy per radian turned). For the carriage and the base: m/s,
/// m/s^2, kg, and a force in N (energy per metre travelled).
struct AxisLimits {
  double max_speed = 0.0;
  double max_acceleration = 0.0;
  double moving_mass = 0.0;
  double friction = 0.0;

  friend bool operator==(const AxisLimits&, const AxisLimits&) = default;
};

struct Facility {
  std::string name;
  AxisLimits turntable;
  AxisLimits carriage;                  // moves along lab x
  AxisLimits base;                      // moves along lab y
  double install_time_per_strut = 0.0;  // s, for each strut a task adds
  double strut_mass = 0.0;              // kg
  double node_mass = 0.0;               // kg
  double youngs_modulus = 0.0;          // Pa, of the strut material
  double strut_area = 0.0;              // m^2, cross-section of one strut
  double gravity = 0.0;                 // m/s^2
  /// How far the turntable may turn from its zero angle either way, in degrees; empty = it turns
  /// freely (the reference). See CostEvaluator::rotation for what a limit changes.
  std::optional<double> turntable_travel_limit_degrees;

  friend bool operator==(const Facility&, const Facility&) = default;
};

/// The reference facility: the same values as data/facility/nasa-langley.json (a test keeps them
/// equal).
Facility default_facility();

/// A parameter out of range, by its path in a facility file ("carriage.max_speed").
struct FacilityProblem {
  std::string item;
  std::string problem;
};
/// The first parameter that makes the facility unusable (a speed, acceleration, stiffness, area or
/// travel limit that is not positive and finite; a mass, friction, install time or gravity that is
/// negative or not finite); empty when every value is usable.
std::optional<FacilityProblem> facility_problem(const Facility& facility);

/// A facility file that cannot be used: what() is the single line "FILE: ITEM: PROBLEM" (or
/// "FILE: PROBLEM" when the problem concerns the whole file, as when it cannot be read). ITEM is
/// the parameter's path in the file, e.g. "turntable.max_speed".
class FacilityError : public std::runtime_error {
 public:
  FacilityError(std::string file, std::string item, std::string problem);
  const std::string& file() const { return file_; }
  const std::string& item() const { return item_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  std::string item_;
  std::string problem_;
};

/// Reads a facility file (format in docs/facility.md). Every parameter is required; each is an
/// object {"value": V, "unit": U, "source": "measured"|"assumed", "note": TEXT} whose unit, when
/// given, must be the documented one, or a bare number in the documented unit. Unknown fields,
/// repeated fields and out-of-range values are errors: a misspelt parameter must not silently leave
/// the facility different from what its author meant.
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

}  // namespace trussplan
