// Reading and writing facility files: the file's labels (units, sources, notes) and its layout.
#include "trussplan/io/facility_file.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "json_reading.hpp"

namespace trussplan::io {
namespace {

using detail::json;

constexpr const char* kFormatName = "trussplan-facility";
constexpr int kFormatVersion = 1;

/// How the file labels one parameter of facility_parameters(): its unit (values are read in this
/// unit only) and the reference value's provenance.
struct Labels {
  const char* item;
  const char* unit;
  const char* source;  // "measured" or "assumed"
  const char* note;
};

const std::array<Labels, 18> kLabels = {{
    {"turntable.max_speed", "deg/s", "assumed",
     "Not published for the Langley turntable; a slow rate for a table carrying an 8 m truss."},
    {"turntable.max_acceleration", "deg/s^2", "assumed",
     "Not published; reaches top speed in 2 s."},
    {"turntable.moving_mass", "kg m^2", "assumed",
     "Moment of inertia of the empty table about its axis (a 500 kg disc of 2 m diameter); not "
     "published. The truss being turned is added state by state."},
    {"turntable.friction", "N m", "assumed",
     "Bearing and drive friction torque: energy per radian turned; not published."},
    {"carriage.max_speed", "m/s", "assumed",
     "Not published; the carriage moves the robot arm along lab x."},
    {"carriage.max_acceleration", "m/s^2", "assumed", "Not published; reaches top speed in 2 s."},
    {"carriage.moving_mass", "kg", "assumed",
     "The carriage with the robot arm it carries; not published."},
    {"carriage.friction", "N", "assumed",
     "Rail friction force: energy per metre travelled; not published."},
    {"base.max_speed", "m/s", "assumed", "Not published; the base moves the carriage along lab y."},
    {"base.max_acceleration", "m/s^2", "assumed", "Not published; reaches top speed in 2 s."},
    {"base.moving_mass", "kg", "assumed",
     "The base with the carriage and arm it carries; not published."},
    {"base.friction", "N", "assumed",
     "Rail friction force: energy per metre travelled; not published."},
    {"install_time_per_strut", "s", "assumed",
     "Fetching, inserting and locking one strut with the end effector; not a published figure."},
    {"strut_mass", "kg", "assumed",
     "A 2 m graphite-epoxy tube with its end fittings. The 2 m length is Langley's (in the truss "
     "file); the mass is not published."},
    {"node_mass", "kg", "assumed", "An aluminium node joint; not published."},
    {"youngs_modulus", "Pa", "assumed",
     "Graphite-epoxy with the fibres along the strut (typically 70-150 GPa); assumed."},
    {"strut_area", "m^2", "assumed",
     "Cross-section of the tube wall; assumed, consistent with the assumed strut mass."},
    {"gravity", "m/s^2", "measured",
     "Standard gravity (a defined value); local gravity at Langley, Virginia, is within 0.1% of "
     "it."},
}};

constexpr const char* kTravelLimitUnit = "deg";
constexpr const char* kTravelLimitNote =
    "The reference turntable turns without limit (docs/model.md section 7): null. Give a number "
    "of degrees either way from zero for a table with a cable stop.";
constexpr const char* kReferenceNotes =
    "The reference facility of the trussplan scenario. Public figures: 2 m struts and the 8 m, "
    "102-strut truss (both in the truss file, data/nasa-102.json). The robot's speeds and "
    "accelerations, the masses, friction, stiffness and install time are not public: each is "
    "labelled assumed and is a plausible value, not a measurement. See docs/facility.md.";
constexpr std::array<const char*, 3> kGroups = {"turntable", "carriage", "base"};

/// The labels of `p`; every parameter of the cost model must have them.
const Labels& labels_of(const FacilityParameter& p) {
  const std::string item = p.item();
  const auto it =
      std::find_if(kLabels.begin(), kLabels.end(), [&](const Labels& l) { return item == l.item; });
  if (it == kLabels.end()) {
    throw std::logic_error("facility parameter " + item + " has no unit in facility_file.cpp");
  }
  return *it;
}

bool in_group(const FacilityParameter& p, std::string_view group) {
  return p.group != nullptr && group == p.group;
}

std::string format_number(double value) {
  std::array<char, 64> buffer{};
  // Shortest form that reads back exactly, fixed or scientific as %g would choose ("0.0004",
  // "1e+11").
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value,
                                    std::chars_format::general);
  return std::string(buffer.data(), result.ptr);
}

std::string json_string(const std::string& text) {
  return json(text).dump();
}

/// "\"abc\"" for a string, else what describe() says.
std::string quoted_or_described(const json& value) {
  return value.is_string() ? "\"" + value.get<std::string>() + "\"" : detail::describe(value);
}

/// Reads one parsed document, naming each item by its path ("turntable.max_speed") in errors.
class FacilityReader : public detail::JsonReader {
 public:
  using JsonReader::JsonReader;

  Facility read(const json& document) const {
    require_format(document, "facility", kFormatName, kFormatVersion);

    std::vector<std::string_view> known = {"format", "version", "name", "notes"};
    for (const FacilityParameter& p : facility_parameters()) {
      const std::string_view key = p.group != nullptr ? p.group : p.name;
      if (std::find(known.begin(), known.end(), key) == known.end()) known.push_back(key);
    }
    known.push_back(kTurntableTravelLimitItem);
    reject_unknown_fields(document, known, "");
    for (const char* group : kGroups) {
      const json& axis = require(document, group, "");
      if (!axis.is_object()) {
        fail(group, "expected an object of axis parameters, got " + detail::describe(axis));
      }
      std::vector<std::string_view> axis_known;
      for (const FacilityParameter& p : facility_parameters()) {
        if (in_group(p, group)) axis_known.push_back(p.name);
      }
      reject_unknown_fields(axis, axis_known, group);
    }

    Facility facility;
    if (document.contains("name")) facility.name = read_string(document["name"], "name");
    if (document.contains("notes")) read_string(document["notes"], "notes");
    for (const FacilityParameter& p : facility_parameters()) {
      const Labels& labels = labels_of(p);
      const json& holder = p.group == nullptr ? document : document.at(p.group);
      const auto it = holder.find(p.name);
      if (it == holder.end()) fail(p.item(), "required parameter is missing");
      const std::optional<double> value = read_value(*it, p.item(), labels.unit, false);
      if (const auto problem = facility_bound_problem(*value, p.bound)) {
        fail(p.item(), *problem + ", got " + format_number(*value) + " " + labels.unit);
      }
      *p.field(facility) = *value;
    }
    const auto limit = document.find(kTurntableTravelLimitItem);
    if (limit == document.end()) {
      fail(kTurntableTravelLimitItem,
           "required parameter is missing (null for a table without limit)");
    }
    facility.turntable_travel_limit_degrees =
        read_value(*limit, kTurntableTravelLimitItem, kTravelLimitUnit, true);
    if (facility.turntable_travel_limit_degrees) {
      if (const auto problem = facility_bound_problem(*facility.turntable_travel_limit_degrees,
                                                      FacilityBound::Positive)) {
        fail(kTurntableTravelLimitItem, *problem + " (or null for no limit)");
      }
    }
    return facility;
  }

 private:
  /// A parameter: a bare number, or {"value": V, "unit": U, "source": S, "note": N} with only
  /// "value" required. Null is accepted only where `nullable` (returns empty).
  std::optional<double> read_value(const json& entry, const std::string& item, const char* unit,
                                   bool nullable) const {
    const json* value = &entry;
    if (entry.is_object()) {
      reject_unknown_fields(entry, {"value", "unit", "source", "note"}, item);
      const auto v = entry.find("value");
      if (v == entry.end()) fail(item, "the \"value\" field is missing");
      value = &*v;
      if (const auto u = entry.find("unit"); u != entry.end()) {
        if (!u->is_string() || u->get<std::string>() != unit) {
          fail(item + ".unit", std::string("expected \"") + unit + "\", got " +
                                   quoted_or_described(*u) +
                                   " (values are read in this unit only)");
        }
      }
      if (const auto s = entry.find("source"); s != entry.end()) {
        if (!s->is_string() ||
            (s->get<std::string>() != "measured" && s->get<std::string>() != "assumed")) {
          fail(item + ".source",
               "expected \"measured\" or \"assumed\", got " + quoted_or_described(*s));
        }
      }
      if (const auto n = entry.find("note"); n != entry.end()) read_string(*n, item + ".note");
    }
    if (value->is_null() && nullable) return std::nullopt;
    if (!value->is_number()) {
      fail(item, std::string("expected a number in ") + unit + (nullable ? " or null" : "") +
                     ", got " + detail::describe(*value));
    }
    return value->get<double>();
  }
};

}  // namespace

namespace detail {

Facility read_facility_document(const json& document, const std::string& source) {
  return FacilityReader(source).read(document);
}

}  // namespace detail

Facility parse_facility(std::string_view text, const std::string& source) {
  try {
    const FacilityReader reader(source);
    return reader.read(reader.parse(text));
  } catch (const InputError& e) {
    throw FacilityError(e.source(), e.item(), e.problem());
  }
}

Facility read_facility_file(const std::filesystem::path& file) {
  std::string text;
  try {
    text = detail::read_input_file(file);
  } catch (const InputError& e) {
    throw FacilityError(e.source(), e.item(), e.problem());
  }
  return parse_facility(text, file.string());
}

std::string facility_file_text(const Facility& facility) {
  if (const auto problem = facility_problem(facility)) {
    throw std::invalid_argument("facility: " + problem->item + ": " + problem->problem);
  }
  const Facility reference = default_facility();
  Facility copy = facility;
  Facility reference_copy = reference;
  const auto entry = [&](const char* unit, const std::string& value, bool same_as_reference,
                         const char* source, const char* note) {
    return "{\"value\": " + value + ", \"unit\": " + json_string(unit) +
           ", \"source\": " + json_string(same_as_reference ? source : "assumed") + ", \"note\": " +
           json_string(same_as_reference ? note : "Differs from the reference facility.") + "}";
  };
  const auto parameter_line = [&](const FacilityParameter& p, const char* indent) {
    const Labels& labels = labels_of(p);
    const double value = *p.field(copy);
    return std::string(indent) + json_string(p.name) + ": " +
           entry(labels.unit, format_number(value), value == *p.field(reference_copy),
                 labels.source, labels.note);
  };

  std::string out = "{\n";
  out += "  \"format\": " + json_string(kFormatName) + ",\n";
  out += "  \"version\": " + std::to_string(kFormatVersion) + ",\n";
  out += "  \"name\": " + json_string(facility.name) + ",\n";
  if (facility == reference) out += "  \"notes\": " + json_string(kReferenceNotes) + ",\n";
  for (const char* group : kGroups) {
    out += "  " + json_string(group) + ": {\n";
    bool first = true;
    for (const FacilityParameter& p : facility_parameters()) {
      if (!in_group(p, group)) continue;
      out += (first ? "" : ",\n") + parameter_line(p, "    ");
      first = false;
    }
    out += "\n  },\n";
  }
  for (const FacilityParameter& p : facility_parameters()) {
    if (p.group == nullptr) out += parameter_line(p, "  ") + ",\n";
  }
  const auto& limit = facility.turntable_travel_limit_degrees;
  out += "  " + json_string(kTurntableTravelLimitItem) + ": " +
         entry(kTravelLimitUnit, limit ? format_number(*limit) : "null",
               limit == reference.turntable_travel_limit_degrees, "assumed", kTravelLimitNote) +
         "\n}\n";
  return out;
}

}  // namespace trussplan::io
