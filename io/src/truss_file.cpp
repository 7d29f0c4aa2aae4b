#include "trussplan/io/truss_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <initializer_list>
#include <utility>
#include <vector>

#include "json_reading.hpp"

namespace trussplan::io {
namespace {

using detail::describe;
using detail::field_path;
using detail::index_path;
using detail::json;

// Not constexpr: a constant initializer_list cannot point at its backing array.
const std::initializer_list<std::string_view> kTopLevelFields = {
    "format", "version", "name",   "notes",           "strut_length",
    "depth",  "nodes",   "struts", "turntable_origin"};

/// Reads one parsed document, naming each item by its path ("nodes[3].layer") in errors.
class TrussReader : public detail::JsonReader {
 public:
  using JsonReader::JsonReader;

  Structure read(const json& document) const {
    require_format(document, "truss", kTrussFormatName, kTrussFormatVersion);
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

Structure detail::read_truss_document(const json& document, const std::string& source) {
  return TrussReader(source).read(document);
}

Structure read_truss_string(std::string_view text, const std::string& source_name) {
  const TrussReader reader(source_name);
  return reader.read(reader.parse(text));
}

Structure read_truss_file(const std::filesystem::path& file) {
  return read_truss_string(detail::read_input_file(file), file.string());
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
