#include "json_reading.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

namespace trussplan::io::detail {
namespace {

/// nlohmann reports how many bytes it read before it stopped; people want the line and column of
/// the last of them (column 1 when it stopped at the start of a line, as at the end of the input).
std::string line_and_column(std::string_view text, std::size_t bytes_read) {
  const std::string_view read = text.substr(0, std::min(bytes_read, text.size()));
  const std::size_t line = 1 + static_cast<std::size_t>(std::count(read.begin(), read.end(), '\n'));
  const std::size_t last_newline = read.rfind('\n');
  const std::size_t line_start = last_newline == std::string_view::npos ? 0 : last_newline + 1;
  return fmt::format("line {}, column {}", line, std::max<std::size_t>(bytes_read - line_start, 1));
}

/// The reason in a nlohmann exception's message, without its "[json.exception...] " prefix nor a
/// parse error's "parse error at line L, column C: " (the position is reported separately).
std::string json_error_reason(const json::exception& e) {
  std::string_view message = e.what();
  if (const auto bracket = message.find("] "); bracket != std::string_view::npos) {
    message.remove_prefix(bracket + 2);
  }
  if (message.starts_with("parse error")) {
    if (const auto colon = message.find(": "); colon != std::string_view::npos) {
      message.remove_prefix(colon + 2);
    }
  }
  return std::string(message);
}

/// True for "nodes", "nodes[2].layer", "turntable.max_speed": a path of field names and indices,
/// as opposed to a description such as "node (1,0)" or "line 4, column 9".
bool is_field_path(const std::string& item) {
  if (item.empty() || !(std::islower(static_cast<unsigned char>(item.front())) != 0)) return false;
  return std::all_of(item.begin(), item.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '.' || c == '[' ||
           c == ']';
  });
}

}  // namespace

std::string read_input_file(const std::filesystem::path& file) {
  const std::string source = file.string();
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) {
    throw InputError(source, "", "is a directory, not a file");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(source, "", std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(source, "", std::string("cannot read: ") + std::strerror(errno));
  return text.str();
}

std::string join(std::initializer_list<std::string_view> words) {
  std::string out;
  for (std::string_view w : words) {
    out += (out.empty() ? "" : ", ") + std::string(w);
  }
  return out;
}

std::string describe(const json& value) {
  constexpr std::size_t kLongest = 40;
  std::string text = value.dump(-1, ' ', false, json::error_handler_t::replace);
  if (text.size() > kLongest) text = text.substr(0, kLongest) + "...";
  switch (value.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::boolean:
      return "boolean " + text;
    case json::value_t::string:
      return "string " + text;
    case json::value_t::array:
      return "array " + text;
    case json::value_t::object:
      return "object " + text;
    default:
      return "number " + text;
  }
}

std::string field_path(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string index_path(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

std::string nested_item(const std::string& parent, const std::string& item) {
  if (item.empty()) return parent;
  return is_field_path(item) ? field_path(parent, item) : parent + ": " + item;
}

json JsonReader::parse(std::string_view text) const {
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
    fail(line_and_column(text, e.byte), "malformed JSON: " + json_error_reason(e));
  } catch (const json::out_of_range& e) {
    // A number too large for a double ("1e400"); nlohmann gives no position for it.
    fail("", "malformed JSON: " + json_error_reason(e));
  }
}

void JsonReader::fail(const std::string& item, const std::string& problem) const {
  throw InputError(source_, item, problem);
}

const json& JsonReader::require(const json& object, std::string_view key, const std::string& path,
                                std::string_view hint) const {
  const auto it = object.find(key);
  if (it == object.end()) {
    fail(field_path(path, key), "required field is missing" + std::string(hint));
  }
  return *it;
}

void JsonReader::reject_unknown_fields(const json& object,
                                       std::initializer_list<std::string_view> known,
                                       const std::string& path) const {
  reject_unknown_fields(object, std::span<const std::string_view>(known.begin(), known.size()),
                        path);
}

void JsonReader::reject_unknown_fields(const json& object, std::span<const std::string_view> known,
                                       const std::string& path) const {
  for (const auto& [key, value] : object.items()) {
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      std::string list;
      for (std::string_view k : known) {
        list += (list.empty() ? "" : ", ") + std::string(k);
      }
      fail(field_path(path, key), "unknown field (expected one of: " + list + ")");
    }
  }
}

std::int64_t JsonReader::read_integer(const json& value, const std::string& item) const {
  if (!value.is_number_integer()) fail(item, "expected an integer, got " + describe(value));
  if (value.is_number_unsigned() && value.get<std::uint64_t>() > std::uint64_t{INT64_MAX}) {
    fail(item, "integer out of range: " + value.dump());
  }
  return value.get<std::int64_t>();
}

double JsonReader::read_number(const json& value, const std::string& item) const {
  if (!value.is_number()) fail(item, "expected a number, got " + describe(value));
  return value.get<double>();
}

std::string JsonReader::read_string(const json& value, const std::string& item) const {
  if (!value.is_string()) fail(item, "expected a string, got " + describe(value));
  return value.get<std::string>();
}

Cell JsonReader::read_cell(const json& value, const std::string& item) const {
  if (!value.is_array() || value.size() != 2) {
    fail(item, "expected a cell [i, j] (two integers), got " + describe(value));
  }
  std::array<int, 2> ij{};
  for (std::size_t k = 0; k < 2; ++k) {
    const std::string index_item = index_path(item, k);
    const std::int64_t v = read_integer(value[k], index_item);
    if (v < -kMaxCellIndex || v > kMaxCellIndex) {
      fail(index_item,
           fmt::format("cell index {} out of range (-{} to {})", v, kMaxCellIndex, kMaxCellIndex));
    }
    ij[k] = static_cast<int>(v);
  }
  return {ij[0], ij[1]};
}

namespace {

/// For a file of another trussplan format given where one kind is read: what reads it, since
/// a plan file given as a truss (`draw plan.json`) is the likely slip.
std::string where_it_belongs(const json& format) {
  if (!format.is_string()) return "";
  const std::string name = format.get<std::string>();
  if (name == "trussplan-plan") {
    return " (a plan file: `trussplan check PLAN` replays it, and draw, resume and serve read it "
           "with --plan PLAN)";
  }
  if (name == "trussplan-state") return " (a state file: resume and draw read it with --state)";
  if (name == "trussplan-facility") return " (a facility file: give it with --facility)";
  if (name == "trussplan-truss") {
    return " (a truss file: give it as the FILE argument of plan, draw, compare and the others)";
  }
  return "";
}

}  // namespace

void JsonReader::require_format(const json& document, std::string_view kind,
                                std::string_view format_name, int format_version) const {
  if (!document.is_object()) {
    fail("", fmt::format("expected a {} object {{\"format\": \"{}\", ...}}, got {}", kind,
                         format_name, describe(document)));
  }
  const json& format =
      require(document, "format", "", fmt::format(" (is this a trussplan {} file?)", kind));
  if (!format.is_string() || format.get<std::string>() != format_name) {
    fail("format", fmt::format("expected \"{}\", got {}{}", format_name, describe(format),
                               where_it_belongs(format)));
  }
  const std::int64_t version = read_integer(require(document, "version", ""), "version");
  if (version != format_version) {
    fail("version", fmt::format("unsupported version {} (this program reads version {})", version,
                                format_version));
  }
}

}  // namespace trussplan::io::detail
