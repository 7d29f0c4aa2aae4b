#include "trussplan/costs/facility.hpp"

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <set>
#include <vector>

#include <nlohmann/json.hpp>

namespace trussplan {
namespace {

using json = nlohmann::json;

constexpr const char* kFormatName = "trussplan-facility";
constexpr int kFormatVersion = 1;

enum class Bound : std::uint8_t { Positive, NonNegative };

/// One numeric parameter of the file: where it lives in the file and in Facility, its unit and
/// range, and the reference value with its provenance. The reader, the writer, the validation and
/// default_facility() all walk this one table, so they cannot drift apart.
struct Parameter {
  const char* group;  // "turntable", "carriage", "base", or nullptr at the top level
  const char* name;
  const char* unit;
  Bound bound;
  double* (*field)(Facility&);
  double reference;
  const char* source;  // "measured" or "assumed"
  const char* note;
};

#define TRUSSPLAN_AXIS_FIELD(axis, member) [](Facility& f) { return &f.axis.member; }
#define TRUSSPLAN_FIELD(member) [](Facility& f) { return &f.member; }

const std::array<Parameter, 17> kParameters = {{
    {"turntable", "max_speed", "deg/s", Bound::Positive, TRUSSPLAN_AXIS_FIELD(turntable, max_speed),
     10.0, "assumed",
     "Not published for the Langley turntable; a slow rate for a table carrying an 8 m truss."},
    {"turntable", "max_acceleration", "deg/s^2", Bound::Positive,
     TRUSSPLAN_AXIS_FIELD(turntable, max_acceleration), 5.0, "assumed",
     "Not published; reaches top speed in 2 s."},
    {"turntable", "moving_mass", "kg m^2", Bound::NonNegative,
     TRUSSPLAN_AXIS_FIELD(turntable, moving_mass), 250.0, "assumed",
     "Moment of inertia of the empty table about its axis (a 500 kg disc of 2 m diameter); not "
     "published. The truss being turned is added state by state."},
    {"turntable", "friction", "N m", Bound::NonNegative, TRUSSPLAN_AXIS_FIELD(turntable, friction),
     20.0, "assumed",
     "Bearing and drive friction torque: energy per radian turned; not published."},
    {"carriage", "max_speed", "m/s", Bound::Positive, TRUSSPLAN_AXIS_FIELD(carriage, max_speed),
     0.1, "assumed", "Not published; the carriage moves the robot arm along lab x."},
    {"carriage", "max_acceleration", "m/s^2", Bound::Positive,
     TRUSSPLAN_AXIS_FIELD(carriage, max_acceleration), 0.05, "assumed",
     "Not published; reaches top speed in 2 s."},
    {"carriage", "moving_mass", "kg", Bound::NonNegative,
     TRUSSPLAN_AXIS_FIELD(carriage, moving_mass), 300.0, "assumed",
     "The carriage with the robot arm it carries; not published."},
    {"carriage", "friction", "N", Bound::NonNegative, TRUSSPLAN_AXIS_FIELD(carriage, friction),
     50.0, "assumed", "Rail friction force: energy per metre travelled; not published."},
    {"base", "max_speed", "m/s", Bound::Positive, TRUSSPLAN_AXIS_FIELD(base, max_speed), 0.1,
     "assumed", "Not published; the base moves the carriage along lab y."},
    {"base", "max_acceleration", "m/s^2", Bound::Positive,
     TRUSSPLAN_AXIS_FIELD(base, max_acceleration), 0.05, "assumed",
     "Not published; reaches top speed in 2 s."},
    {"base", "moving_mass", "kg", Bound::NonNegative, TRUSSPLAN_AXIS_FIELD(base, moving_mass),
     800.0, "assumed", "The base with the carriage and arm it carries; not published."},
    {"base", "friction", "N", Bound::NonNegative, TRUSSPLAN_AXIS_FIELD(base, friction), 100.0,
     "assumed", "Rail friction force: energy per metre travelled; not published."},
    {nullptr, "install_time_per_strut", "s", Bound::NonNegative,
     TRUSSPLAN_FIELD(install_time_per_strut), 60.0, "assumed",
     "Fetching, inserting and locking one strut with the end effector; not a published figure."},
    {nullptr, "strut_mass", "kg", Bound::NonNegative, TRUSSPLAN_FIELD(strut_mass), 2.0, "assumed",
     "A 2 m graphite-epoxy tube with its end fittings. The 2 m length is Langley's (in the truss "
     "file); the mass is not published."},
    {nullptr, "node_mass", "kg", Bound::NonNegative, TRUSSPLAN_FIELD(node_mass), 0.5, "assumed",
     "An aluminium node joint; not published."},
    {nullptr, "youngs_modulus", "Pa", Bound::Positive, TRUSSPLAN_FIELD(youngs_modulus), 1e11,
     "assumed", "Graphite-epoxy with the fibres along the strut (typically 70-150 GPa); assumed."},
    {nullptr, "strut_area", "m^2", Bound::Positive, TRUSSPLAN_FIELD(strut_area), 4e-4, "assumed",
     "Cross-section of the tube wall; assumed, consistent with the assumed strut mass."},
}};
// Gravity is listed apart from the table above only because it is the one measured value.
const Parameter kGravity = {nullptr,
                            "gravity",
                            "m/s^2",
                            Bound::NonNegative,
                            TRUSSPLAN_FIELD(gravity),
                            9.80665,
                            "measured",
                            "Standard gravity (a defined value); local gravity at Langley, "
                            "Virginia, is within 0.1% of it."};

#undef TRUSSPLAN_AXIS_FIELD
#undef TRUSSPLAN_FIELD

constexpr const char* kTravelLimitName = "turntable_travel_limit";
constexpr const char* kTravelLimitUnit = "deg";
constexpr const char* kTravelLimitNote =
    "The reference turntable turns without limit (scenario section 5): null. Give a number of "
    "degrees either way from zero for a table with a cable stop.";
constexpr const char* kReferenceName = "NASA Langley automated truss assembly (reference)";
constexpr const char* kReferenceNotes =
    "The reference facility of the trussplan scenario. Public figures: 2 m struts and the 8 m, "
    "102-strut truss (both in the truss file, data/nasa-102.json). The robot's speeds and "
    "accelerations, the masses, friction, stiffness and install time are not public: each is "
    "labelled assumed and is a plausible value, not a measurement. See docs/facility.md.";

std::vector<const Parameter*> all_parameters() {
  std::vector<const Parameter*> out;
  for (const Parameter& p : kParameters) {
    out.push_back(&p);
  }
  out.push_back(&kGravity);
  return out;
}

std::string item_of(const Parameter& p) {
  return p.group == nullptr ? std::string(p.name) : std::string(p.group) + "." + p.name;
}

std::optional<std::string> bound_problem(double value, Bound bound) {
  if (!std::isfinite(value)) return "must be a finite number";
  if (bound == Bound::Positive && !(value > 0.0)) return "must be positive";
  if (bound == Bound::NonNegative && value < 0.0) return "must not be negative";
  return std::nullopt;
}

std::string single_line(std::string text) {
  for (char& c : text) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  }
  return text;
}

std::string format_number(double value) {
  std::array<char, 64> buffer{};
  // Shortest form that reads back exactly, fixed or scientific as %g would choose ("0.0004",
  // "1e+11").
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value,
                                    std::chars_format::general);
  return std::string(buffer.data(), result.ptr);
}

std::string describe(const json& value) {
  switch (value.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::boolean:
      return "a boolean";
    case json::value_t::string:
      return "a string";
    case json::value_t::array:
      return "an array";
    case json::value_t::object:
      return "an object";
    default:
      return "a number";
  }
}

/// Reads one parsed document, naming each item by its path ("turntable.max_speed") in errors.
class FacilityReader {
 public:
  explicit FacilityReader(std::string source) : source_(std::move(source)) {}

  json parse(std::string_view text) const {
    // JSON keeps only the last of a repeated key; refuse it instead.
    std::vector<std::set<std::string>> open_objects;
    const json::parser_callback_t on_event = [&](int, json::parse_event_t event, json& parsed) {
      if (event == json::parse_event_t::object_start) {
        open_objects.emplace_back();
      } else if (event == json::parse_event_t::object_end) {
        open_objects.pop_back();
      } else if (event == json::parse_event_t::key &&
                 !open_objects.back().insert(parsed.get<std::string>()).second) {
        fail("field \"" + parsed.get<std::string>() + "\"",
             "appears more than once in the same object");
      }
      return true;
    };
    try {
      return json::parse(text, on_event);
    } catch (const json::parse_error& e) {
      fail(line_and_column(text, e.byte), std::string("malformed JSON: ") + reason(e.what()));
    } catch (const json::out_of_range& e) {
      fail("", std::string("malformed JSON: ") + reason(e.what()));
    }
  }

  Facility read(const json& document) const {
    if (!document.is_object()) {
      fail("", "expected a facility object {\"format\": \"trussplan-facility\", ...}, got " +
                   describe(document));
    }
    const auto format = document.find("format");
    if (format == document.end()) {
      fail("format", "required field is missing (is this a trussplan facility file?)");
    }
    if (!format->is_string() || format->get<std::string>() != kFormatName) {
      fail("format", std::string("expected \"") + kFormatName + "\", got " +
                         (format->is_string() ? "\"" + format->get<std::string>() + "\""
                                              : describe(*format)));
    }
    const auto version = document.find("version");
    if (version == document.end()) fail("version", "required field is missing");
    if (!version->is_number_integer() || version->get<std::int64_t>() != kFormatVersion) {
      fail("version", "unsupported version " + version->dump() + " (this program reads version " +
                          std::to_string(kFormatVersion) + ")");
    }

    std::set<std::string> known = {"format", "version", "name", "notes", kTravelLimitName};
    for (const Parameter* p : all_parameters()) {
      known.insert(p->group ? p->group : p->name);
    }
    reject_unknown(document, known, "");
    for (const char* group : {"turntable", "carriage", "base"}) {
      const auto it = document.find(group);
      if (it == document.end()) fail(group, "required field is missing");
      if (!it->is_object()) {
        fail(group, "expected an object of axis parameters, got " + describe(*it));
      }
      std::set<std::string> axis_known;
      for (const Parameter* p : all_parameters()) {
        if (p->group != nullptr && std::string(p->group) == group) axis_known.insert(p->name);
      }
      reject_unknown(*it, axis_known, group);
    }

    Facility facility;
    if (const auto name = document.find("name"); name != document.end()) {
      if (!name->is_string()) fail("name", "expected a string, got " + describe(*name));
      facility.name = name->get<std::string>();
    }
    if (const auto notes = document.find("notes"); notes != document.end() && !notes->is_string()) {
      fail("notes", "expected a string, got " + describe(*notes));
    }
    for (const Parameter* p : all_parameters()) {
      const json& holder = p->group == nullptr ? document : document.at(p->group);
      const auto it = holder.find(p->name);
      if (it == holder.end()) fail(item_of(*p), "required parameter is missing");
      const std::optional<double> value = read_value(*it, item_of(*p), p->unit, false);
      if (const auto problem = bound_problem(*value, p->bound)) {
        fail(item_of(*p), *problem + ", got " + format_number(*value) + " " + p->unit);
      }
      *p->field(facility) = *value;
    }
    const auto limit = document.find(kTravelLimitName);
    if (limit == document.end()) {
      fail(kTravelLimitName, "required parameter is missing (null for a table without limit)");
    }
    facility.turntable_travel_limit_degrees =
        read_value(*limit, kTravelLimitName, kTravelLimitUnit, true);
    if (facility.turntable_travel_limit_degrees) {
      if (const auto problem =
              bound_problem(*facility.turntable_travel_limit_degrees, Bound::Positive)) {
        fail(kTravelLimitName, *problem + " (or null for no limit)");
      }
    }
    return facility;
  }

 private:
  [[noreturn]] void fail(const std::string& item, const std::string& problem) const {
    throw FacilityError(source_, item, problem);
  }

  void reject_unknown(const json& object, const std::set<std::string>& known,
                      const std::string& path) const {
    for (const auto& [key, value] : object.items()) {
      if (!known.contains(key)) {
        std::string list;
        for (const std::string& k : known) {
          list += (list.empty() ? "" : ", ") + k;
        }
        fail(path.empty() ? key : path + "." + key, "unknown field (known: " + list + ")");
      }
    }
  }

  /// A parameter: a bare number, or {"value": V, "unit": U, "source": S, "note": N} with only
  /// "value" required. Null is accepted only where `nullable` (returns empty).
  std::optional<double> read_value(const json& entry, const std::string& item, const char* unit,
                                   bool nullable) const {
    const json* value = &entry;
    if (entry.is_object()) {
      reject_unknown(entry, {"value", "unit", "source", "note"}, item);
      const auto v = entry.find("value");
      if (v == entry.end()) fail(item, "the \"value\" field is missing");
      value = &*v;
      if (const auto u = entry.find("unit"); u != entry.end()) {
        if (!u->is_string() || u->get<std::string>() != unit) {
          fail(item + ".unit",
               std::string("expected \"") + unit + "\", got " +
                   (u->is_string() ? "\"" + u->get<std::string>() + "\"" : describe(*u)) +
                   " (values are read in this unit only)");
        }
      }
      if (const auto s = entry.find("source"); s != entry.end()) {
        if (!s->is_string() ||
            (s->get<std::string>() != "measured" && s->get<std::string>() != "assumed")) {
          fail(item + ".source",
               "expected \"measured\" or \"assumed\", got " +
                   (s->is_string() ? "\"" + s->get<std::string>() + "\"" : describe(*s)));
        }
      }
      if (const auto n = entry.find("note"); n != entry.end() && !n->is_string()) {
        fail(item + ".note", "expected a string, got " + describe(*n));
      }
    }
    if (value->is_null() && nullable) return std::nullopt;
    if (!value->is_number()) {
      fail(item, std::string("expected a number in ") + unit + (nullable ? " or null" : "") +
                     ", got " + describe(*value));
    }
    return value->get<double>();
  }

  static std::string line_and_column(std::string_view text, std::size_t byte) {
    // nlohmann reports the byte after the offending character (1-based); end of input is size+1.
    const std::size_t offset = std::min(byte == 0 ? 0 : byte - 1, text.size());
    std::size_t line = 1;
    std::size_t column = 1;
    for (std::size_t k = 0; k < offset; ++k) {
      if (text[k] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    return "line " + std::to_string(line) + ", column " + std::to_string(column);
  }

  /// nlohmann's message without its "[json.exception.parse_error.101] parse error at ...: " head.
  static std::string reason(std::string_view what) {
    const std::size_t bracket = what.find("] ");
    if (bracket != std::string_view::npos) what.remove_prefix(bracket + 2);
    const std::size_t colon = what.find(": ");
    if (what.starts_with("parse error") && colon != std::string_view::npos) {
      what.remove_prefix(colon + 2);
    }
    return std::string(what);
  }

  std::string source_;
};

std::string json_string(const std::string& text) {
  return json(text).dump();
}

}  // namespace

FacilityError::FacilityError(std::string file, std::string item, std::string problem)
    : std::runtime_error(
          single_line(item.empty() ? file + ": " + problem : file + ": " + item + ": " + problem)),
      file_(std::move(file)),
      item_(std::move(item)),
      problem_(std::move(problem)) {}

Facility default_facility() {
  Facility facility;
  facility.name = kReferenceName;
  for (const Parameter* p : all_parameters()) {
    *p->field(facility) = p->reference;
  }
  facility.turntable_travel_limit_degrees = std::nullopt;
  return facility;
}

std::optional<FacilityProblem> facility_problem(const Facility& facility) {
  Facility copy = facility;
  for (const Parameter* p : all_parameters()) {
    if (const auto problem = bound_problem(*p->field(copy), p->bound)) {
      return FacilityProblem{item_of(*p), *problem};
    }
  }
  if (facility.turntable_travel_limit_degrees) {
    if (const auto problem =
            bound_problem(*facility.turntable_travel_limit_degrees, Bound::Positive)) {
      return FacilityProblem{kTravelLimitName, *problem};
    }
  }
  return std::nullopt;
}

Facility parse_facility(std::string_view text, const std::string& source) {
  const FacilityReader reader(source);
  return reader.read(reader.parse(text));
}

Facility read_facility_file(const std::filesystem::path& file) {
  const std::string source = file.string();
  std::error_code error;
  if (std::filesystem::is_directory(file, error)) {
    throw FacilityError(source, "", "is a directory, not a file");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw FacilityError(source, "", std::string("cannot open: ") + std::strerror(errno));
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) {
    throw FacilityError(source, "", std::string("cannot read: ") + std::strerror(errno));
  }
  return parse_facility(text, source);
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
  const auto parameter_line = [&](const Parameter& p, const char* indent) {
    const double value = *p.field(copy);
    return std::string(indent) + json_string(p.name) + ": " +
           entry(p.unit, format_number(value), value == *p.field(reference_copy), p.source, p.note);
  };

  std::string out = "{\n";
  out += "  \"format\": " + json_string(kFormatName) + ",\n";
  out += "  \"version\": " + std::to_string(kFormatVersion) + ",\n";
  out += "  \"name\": " + json_string(facility.name) + ",\n";
  if (facility == reference) out += "  \"notes\": " + json_string(kReferenceNotes) + ",\n";
  for (const char* group : {"turntable", "carriage", "base"}) {
    out += "  " + json_string(group) + ": {\n";
    bool first = true;
    for (const Parameter* p : all_parameters()) {
      if (p->group == nullptr || std::string(p->group) != group) continue;
      out += (first ? "" : ",\n") + parameter_line(*p, "    ");
      first = false;
    }
    out += "\n  },\n";
  }
  for (const Parameter* p : all_parameters()) {
    if (p->group == nullptr) out += parameter_line(*p, "  ") + ",\n";
  }
  const auto& limit = facility.turntable_travel_limit_degrees;
  out += "  " + json_string(kTravelLimitName) + ": " +
         entry(kTravelLimitUnit, limit ? format_number(*limit) : "null",
               limit == reference.turntable_travel_limit_degrees, "assumed", kTravelLimitNote) +
         "\n}\n";
  return out;
}

}  // namespace trussplan
