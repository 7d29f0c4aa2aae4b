#include "trussplan/io/truss_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

namespace trussplan::io {
namespace {

using nlohmann::json;

/// Cell indices beyond this are refused, so that lattice arithmetic on them cannot overflow.
constexpr std::int64_t kMaxCellIndex = 1'000'000;

// Not constexpr: a constant initializer_list cannot point at its backing array.
const std::initializer_list<std::string_view> kTopLevelFields = {
    "format", "version", "name",   "notes",           "strut_length",
    "depth",  "nodes",   "struts", "turntable_origin"};

std::string join(std::initializer_list<std::string_view> words) {
  std::string out;
  for (std::string_view w : words) {
    out += (out.empty() ? "" : ", ") + std::string(w);
  }
  return out;
}

/// "string \"abc\"", "number 1.5", "array [0,1]": what was found where something else was expected.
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

/// Reads one parsed document, naming each item by its path ("nodes[3].layer") in errors.
class TrussReader {
 public:
  explicit TrussReader(std::string source) : source_(std::move(source)) {}

  /// Parses `text`, refusing keys repeated within one object: JSON itself would silently keep only
  /// the last of them.
  json parse(std::string_view text) const {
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

  Structure read(const json& document) const {
    if (!document.is_object()) {
      fail("", "expected a truss object {\"format\": \"trussplan-truss\", ...}, got " +
                   describe(document));
    }
    // Format and version first: for a file of some other kind, that is the problem to report.
    const json& format = require(document, "format", "", " (is this a trussplan truss file?)");
    if (!format.is_string() || format.get<std::string>() != kTrussFormatName) {
      fail("format", fmt::format("expected \"{}\", got {}", kTrussFormatName, describe(format)));
    }
    const std::int64_t version = read_integer(require(document, "version", ""), "version");
    if (version != kTrussFormatVersion) {
      fail("version", fmt::format("unsupported version {} (this program reads version {})", version,
                                  kTrussFormatVersion));
    }
    reject_unknown_fields(document, kTopLevelFields, "");

    StructureOptions options;
    if (document.contains("name")) options.name = read_string(document["name"], "name");
    if (document.contains("notes")) options.notes = read_string(document["notes"], "notes");
    if (document.contains("strut_length")) {
      options.geometry.strut_length = read_number(document["strut_length"], "strut_length");
    }
    if (document.contains("depth")) {
      options.geometry.depth = read_number(document["depth"], "depth");
      // Core reads depth 0 as "regular"; in a file that is spelt by leaving the field out.
      if (!(options.geometry.depth > 0.0)) {
        fail("depth",
             "must be a positive length in metres (leave it out for the regular depth "
             "strut_length * sqrt(2/3))");
      }
    }
    std::vector<Node> nodes = read_nodes(require(document, "nodes", ""));
    if (document.contains("struts")) options.struts = read_struts(document["struts"]);
    if (document.contains("turntable_origin")) {
      read_origin(document["turntable_origin"], options);
    }
    try {
      return Structure::build(std::move(nodes), std::move(options));
    } catch (const ModelError& e) {
      fail(e.item(), e.problem());
    }
  }

 private:
  [[noreturn]] void fail(const std::string& item, const std::string& problem) const {
    throw InputError(source_, item, problem);
  }

  const json& require(const json& object, std::string_view key, const std::string& path,
                      std::string_view hint = "") const {
    const auto it = object.find(key);
    if (it == object.end()) {
      fail(field_path(path, key), "required field is missing" + std::string(hint));
    }
    return *it;
  }

  void reject_unknown_fields(const json& object, std::initializer_list<std::string_view> known,
                             const std::string& path) const {
    for (const auto& [key, value] : object.items()) {
      if (std::find(known.begin(), known.end(), key) == known.end()) {
        fail(field_path(path, key), "unknown field (expected one of: " + join(known) + ")");
      }
    }
  }

  std::int64_t read_integer(const json& value, const std::string& item) const {
    if (!value.is_number_integer()) fail(item, "expected an integer, got " + describe(value));
    if (value.is_number_unsigned() && value.get<std::uint64_t>() > std::uint64_t{INT64_MAX}) {
      fail(item, "integer out of range: " + value.dump());
    }
    return value.get<std::int64_t>();
  }

  double read_number(const json& value, const std::string& item) const {
    if (!value.is_number()) fail(item, "expected a number, got " + describe(value));
    return value.get<double>();
  }

  std::string read_string(const json& value, const std::string& item) const {
    if (!value.is_string()) fail(item, "expected a string, got " + describe(value));
    return value.get<std::string>();
  }

  Cell read_cell(const json& value, const std::string& item) const {
    if (!value.is_array() || value.size() != 2) {
      fail(item, "expected a cell [i, j] (two integers), got " + describe(value));
    }
    std::array<int, 2> ij{};
    for (std::size_t k = 0; k < 2; ++k) {
      const std::string index_item = index_path(item, k);
      const std::int64_t v = read_integer(value[k], index_item);
      if (v < -kMaxCellIndex || v > kMaxCellIndex) {
        fail(index_item, fmt::format("cell index {} out of range (-{} to {})", v, kMaxCellIndex,
                                     kMaxCellIndex));
      }
      ij[k] = static_cast<int>(v);
    }
    return {ij[0], ij[1]};
  }

  std::vector<Node> read_nodes(const json& value) const {
    if (!value.is_array()) {
      fail("nodes", "expected an array of nodes {\"cell\": [i, j], \"layer\": \"top\"}, got " +
                        describe(value));
    }
    std::vector<Node> nodes;
    for (std::size_t k = 0; k < value.size(); ++k) {
      const std::string path = index_path("nodes", k);
      const json& node = value[k];
      if (!node.is_object()) {
        fail(path, "expected a node {\"cell\": [i, j], \"layer\": \"top\"}, got " + describe(node));
      }
      reject_unknown_fields(node, {"cell", "layer"}, path);
      const Cell cell = read_cell(require(node, "cell", path), field_path(path, "cell"));
      const std::string layer_item = field_path(path, "layer");
      const json& layer = require(node, "layer", path);
      Layer parsed_layer = Layer::Top;
      if (layer == "top") {
        parsed_layer = Layer::Top;
      } else if (layer == "bottom") {
        parsed_layer = Layer::Bottom;
      } else {
        fail(layer_item, "expected \"top\" or \"bottom\", got " +
                             (layer.is_string() ? layer.dump() : describe(layer)));
      }
      nodes.push_back({cell, parsed_layer});
    }
    return nodes;
  }

  std::vector<std::pair<Cell, Cell>> read_struts(const json& value) const {
    if (!value.is_array()) {
      fail("struts", "expected an array of struts [[i1, j1], [i2, j2]], got " + describe(value));
    }
    std::vector<std::pair<Cell, Cell>> struts;
    for (std::size_t k = 0; k < value.size(); ++k) {
      const std::string path = index_path("struts", k);
      const json& strut = value[k];
      if (!strut.is_array() || strut.size() != 2) {
        fail(path,
             "expected a strut [[i1, j1], [i2, j2]] (two node cells), got " + describe(strut));
      }
      struts.emplace_back(read_cell(strut[0], index_path(path, 0)),
                          read_cell(strut[1], index_path(path, 1)));
    }
    return struts;
  }

  void read_origin(const json& value, StructureOptions& options) const {
    const std::string path = "turntable_origin";
    if (!value.is_object() || value.empty()) {
      fail(path,
           "expected {\"cell\": [i, j]} or {\"xy\": [X, Y]} (metres), got " + describe(value));
    }
    reject_unknown_fields(value, {"cell", "xy"}, path);
    if (value.size() > 1) fail(path, "give either \"cell\" or \"xy\", not both");
    if (value.contains("cell")) {
      const std::string item = field_path(path, "cell");
      const Cell cell = read_cell(value["cell"], item);
      if (!cell.on_grid()) fail(item, to_string(cell) + " is not a grid cell (i + j must be even)");
      options.turntable_origin_cell = cell;
      options.turntable_origin = {options.geometry.x_of(cell), options.geometry.y_of(cell)};
      return;
    }
    const std::string item = field_path(path, "xy");
    const json& xy = value["xy"];
    if (!xy.is_array() || xy.size() != 2) {
      fail(item, "expected [X, Y] (two numbers, metres), got " + describe(xy));
    }
    options.turntable_origin = {read_number(xy[0], index_path(item, 0)),
                                read_number(xy[1], index_path(item, 1))};
  }

  std::string source_;
};

std::string json_text(const json& value) {
  return value.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string cell_text(Cell c) {
  return fmt::format("[{}, {}]", c.i, c.j);
}

/// "[\n    a,\n    b\n  ]": one element per line, so a diff of two truss files reads node by node.
std::string lines_array(const std::vector<std::string>& elements) {
  if (elements.empty()) return "[]";
  std::string out = "[\n";
  for (std::size_t k = 0; k < elements.size(); ++k) {
    out += "    " + elements[k] + (k + 1 < elements.size() ? ",\n" : "\n");
  }
  return out + "  ]";
}

}  // namespace

Structure read_truss_string(std::string_view text, const std::string& source_name) {
  const TrussReader reader(source_name);
  return reader.read(reader.parse(text));
}

Structure read_truss_file(const std::filesystem::path& file) {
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
  return read_truss_string(text.str(), source);
}

std::string write_truss_json(const Structure& s) {
  std::vector<std::pair<std::string, std::string>> fields;
  fields.emplace_back("format", json_text(kTrussFormatName));
  fields.emplace_back("version", std::to_string(kTrussFormatVersion));
  if (!s.name().empty()) fields.emplace_back("name", json_text(s.name()));
  if (!s.notes().empty()) fields.emplace_back("notes", json_text(s.notes()));
  fields.emplace_back("strut_length", json_text(s.geometry().strut_length));
  if (s.geometry().depth != 0.0) fields.emplace_back("depth", json_text(s.geometry().depth));
  if (s.turntable_origin_given()) {
    if (const auto& cell = s.turntable_origin_cell()) {
      fields.emplace_back("turntable_origin", "{\"cell\": " + cell_text(*cell) + "}");
    } else {
      const auto [x, y] = s.turntable_origin();
      fields.emplace_back("turntable_origin",
                          "{\"xy\": [" + json_text(x) + ", " + json_text(y) + "]}");
    }
  }
  std::vector<std::string> nodes;
  for (const Node& n : s.nodes()) {
    nodes.push_back(
        fmt::format("{{\"cell\": {}, \"layer\": \"{}\"}}", cell_text(n.cell), to_string(n.layer)));
  }
  fields.emplace_back("nodes", lines_array(nodes));
  if (!s.has_all_lattice_struts()) {
    std::vector<std::string> struts;
    for (const Strut& st : s.struts()) {
      struts.push_back("[" + cell_text(s.node(st.a).cell) + ", " + cell_text(s.node(st.b).cell) +
                       "]");
    }
    fields.emplace_back("struts", lines_array(struts));
  }
  std::string out = "{\n";
  for (std::size_t k = 0; k < fields.size(); ++k) {
    out += "  " + json_text(fields[k].first) + ": " + fields[k].second +
           (k + 1 < fields.size() ? ",\n" : "\n");
  }
  return out + "}\n";
}

}  // namespace trussplan::io
