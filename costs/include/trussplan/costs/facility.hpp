// The assembly facility: the three robot axes (turntable, carriage, base), the install time per
// strut, and the masses and stiffness of the hardware, as read from data/facility/*.json.
//
// The reference facility is the NASA Langley one of docs/model.md section 7. Only its strut
// length (2 m, which lives in the truss file) and the 102-strut, 8 m truss are public figures; the
// kinematic and mass figures are plausible assumptions, labelled as such in the data file and in
// docs/facility.md. Nothing here depends on a particular truss. Reading and writing facility files
// is io's (trussplan/io/facility_file.hpp).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>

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

/// Whether a parameter must be positive or only not negative (and finite, either way).
enum class FacilityBound : std::uint8_t { Positive, NonNegative };

/// One numeric parameter of a facility: its path in a facility file ("carriage.max_speed"), its
/// range and its reference value. default_facility(), facility_problem() and the facility file
/// reader and writer (io/include/trussplan/io/facility_file.hpp) all walk facility_parameters(),
/// so they cannot drift apart.
struct FacilityParameter {
  const char* group;  // "turntable", "carriage", "base", or nullptr at the top level
  const char* name;
  FacilityBound bound;
  double* (*field)(Facility&);
  double reference;

  /// "carriage.max_speed", or the name alone at the top level.
  std::string item() const;
};

/// Every numeric parameter, in the order of the facility file.
std::span<const FacilityParameter> facility_parameters();

/// The one parameter that is not a plain number: the turntable's travel limit, in degrees, or
/// null for none. Its item in a facility file; its bound is FacilityBound::Positive.
inline constexpr const char* kTurntableTravelLimitItem = "turntable_travel_limit";

/// "must be a finite number", "must be positive" or "must not be negative"; empty when `value`
/// is within `bound`.
std::optional<std::string> facility_bound_problem(double value, FacilityBound bound);

}  // namespace trussplan
