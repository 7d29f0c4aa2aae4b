#include "trussplan/costs/facility.hpp"

#include <array>
#include <cmath>

namespace trussplan {
namespace {

#define TRUSSPLAN_AXIS_FIELD(axis, member) [](Facility& f) { return &f.axis.member; }
#define TRUSSPLAN_FIELD(member) [](Facility& f) { return &f.member; }

// The units, sources and notes of these figures are in io/src/facility_file.cpp (the file's
// labels); the values are the reference facility's.
const std::array<FacilityParameter, 18> kParameters = {{
    {"turntable", "max_speed", FacilityBound::Positive, TRUSSPLAN_AXIS_FIELD(turntable, max_speed),
     10.0},
    {"turntable", "max_acceleration", FacilityBound::Positive,
     TRUSSPLAN_AXIS_FIELD(turntable, max_acceleration), 5.0},
    {"turntable", "moving_mass", FacilityBound::NonNegative,
     TRUSSPLAN_AXIS_FIELD(turntable, moving_mass), 250.0},
    {"turntable", "friction", FacilityBound::NonNegative, TRUSSPLAN_AXIS_FIELD(turntable, friction),
     20.0},
    {"carriage", "max_speed", FacilityBound::Positive, TRUSSPLAN_AXIS_FIELD(carriage, max_speed),
     0.1},
    {"carriage", "max_acceleration", FacilityBound::Positive,
     TRUSSPLAN_AXIS_FIELD(carriage, max_acceleration), 0.05},
    {"carriage", "moving_mass", FacilityBound::NonNegative,
     TRUSSPLAN_AXIS_FIELD(carriage, moving_mass), 300.0},
    {"carriage", "friction", FacilityBound::NonNegative, TRUSSPLAN_AXIS_FIELD(carriage, friction),
     50.0},
    {"base", "max_speed", FacilityBound::Positive, TRUSSPLAN_AXIS_FIELD(base, max_speed), 0.1},
    {"base", "max_acceleration", FacilityBound::Positive,
     TRUSSPLAN_AXIS_FIELD(base, max_acceleration), 0.05},
    {"base", "moving_mass", FacilityBound::NonNegative, TRUSSPLAN_AXIS_FIELD(base, moving_mass),
     800.0},
    {"base", "friction", FacilityBound::NonNegative, TRUSSPLAN_AXIS_FIELD(base, friction), 100.0},
    {nullptr, "install_time_per_strut", FacilityBound::NonNegative,
     TRUSSPLAN_FIELD(install_time_per_strut), 60.0},
    {nullptr, "strut_mass", FacilityBound::NonNegative, TRUSSPLAN_FIELD(strut_mass), 2.0},
    {nullptr, "node_mass", FacilityBound::NonNegative, TRUSSPLAN_FIELD(node_mass), 0.5},
    {nullptr, "youngs_modulus", FacilityBound::Positive, TRUSSPLAN_FIELD(youngs_modulus), 1e11},
    {nullptr, "strut_area", FacilityBound::Positive, TRUSSPLAN_FIELD(strut_area), 4e-4},
    {nullptr, "gravity", FacilityBound::NonNegative, TRUSSPLAN_FIELD(gravity), 9.80665},
}};

#undef TRUSSPLAN_AXIS_FIELD
#undef TRUSSPLAN_FIELD

constexpr const char* kReferenceName = "NASA Langley automated truss assembly (reference)";

}  // namespace

std::string FacilityParameter::item() const {
  return group == nullptr ? std::string(name) : std::string(group) + "." + name;
}

std::span<const FacilityParameter> facility_parameters() {
  return kParameters;
}

std::optional<std::string> facility_bound_problem(double value, FacilityBound bound) {
  if (!std::isfinite(value)) return "must be a finite number";
  if (bound == FacilityBound::Positive && !(value > 0.0)) return "must be positive";
  if (bound == FacilityBound::NonNegative && value < 0.0) return "must not be negative";
  return std::nullopt;
}

Facility default_facility() {
  Facility facility;
  facility.name = kReferenceName;
  for (const FacilityParameter& p : kParameters) {
    *p.field(facility) = p.reference;
  }
  facility.turntable_travel_limit_degrees = std::nullopt;
  return facility;
}

std::optional<FacilityProblem> facility_problem(const Facility& facility) {
  Facility copy = facility;
  for (const FacilityParameter& p : kParameters) {
    if (const auto problem = facility_bound_problem(*p.field(copy), p.bound)) {
      return FacilityProblem{p.item(), *problem};
    }
  }
  if (facility.turntable_travel_limit_degrees) {
    if (const auto problem = facility_bound_problem(*facility.turntable_travel_limit_degrees,
                                                    FacilityBound::Positive)) {
      return FacilityProblem{kTurntableTravelLimitItem, *problem};
    }
  }
  return std::nullopt;
}

}  // namespace trussplan
