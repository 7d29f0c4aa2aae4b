#include "trussplan/io/summary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <sstream>

#include "trussplan/io/grid_drawing.hpp"

namespace trussplan::io {
namespace {

constexpr std::array<UnitKind, 4> kUnitKinds = {UnitKind::TetrahedronUp, UnitKind::TetrahedronDown,
                                                UnitKind::Octahedron, UnitKind::Pentahedron};

int count_nodes(const Structure& s, Layer layer) {
  return static_cast<int>(std::count_if(s.nodes().begin(), s.nodes().end(),
                                        [&](const Node& n) { return n.layer == layer; }));
}

std::string origin_text(const Structure& s) {
  const auto [x, y] = s.turntable_origin();
  const std::string position = fmt::format("X = {:.6g} m, Y = {:.6g} m", x, y);
  if (!s.turntable_origin_given()) return position + " (centroid of the nodes)";
  if (const auto& cell = s.turntable_origin_cell()) {
    return "cell " + to_string(*cell) + ", " + position;
  }
  return position;
}

}  // namespace

std::string summary_text(const Structure& s) {
  const LatticeGeometry& g = s.geometry();
  std::string out;
  auto line = [&](std::string_view label, const std::string& value) {
    out += fmt::format("{:<12}{}\n", std::string(label) + ":", value);
  };
  line("name", s.name().empty() ? "(unnamed)" : s.name());
  if (!s.notes().empty()) line("notes", s.notes());
  line("geometry", fmt::format("strut length {:.6g} m, depth {:.6g} m{}", g.strut_length,
                               g.effective_depth(), g.depth == 0.0 ? " (regular)" : ""));
  line("nodes", fmt::format("{} ({} top, {} bottom)", s.nodes().size(), count_nodes(s, Layer::Top),
                            count_nodes(s, Layer::Bottom)));
  line("struts", fmt::format("{}{}", s.struts().size(),
                             s.has_all_lattice_struts() ? " (every lattice strut between the nodes)"
                                                        : " (an explicit subset of the lattice)"));
  std::string by_kind;
  for (UnitKind kind : kUnitKinds) {
    by_kind +=
        fmt::format("{}{} {}", by_kind.empty() ? "" : ", ", s.count_units(kind), to_string(kind));
  }
  line("units", fmt::format("{} ({})", s.units().size(), by_kind));
  line("tasks", std::to_string(s.task_count()));
  line("turntable", origin_text(s));
  out += "\n" + draw_grid(s) + "\n" + std::string(kGridLegend) + "\n";
  return out;
}

nlohmann::ordered_json summary_json(const Structure& s) {
  nlohmann::ordered_json units = {{"total", s.units().size()}};
  for (UnitKind kind : kUnitKinds) {
    units[to_string(kind)] = s.count_units(kind);
  }
  const auto [x, y] = s.turntable_origin();
  nlohmann::ordered_json origin_cell = nullptr;
  if (const auto& cell = s.turntable_origin_cell()) origin_cell = {cell->i, cell->j};
  nlohmann::ordered_json grid = nlohmann::ordered_json::array();
  std::istringstream drawing(draw_grid(s));
  for (std::string row; std::getline(drawing, row);) {
    grid.push_back(row);
  }
  return {
      {"name", s.name()},
      {"notes", s.notes()},
      {"strut_length", s.geometry().strut_length},
      {"depth", s.geometry().effective_depth()},
      {"nodes",
       {{"total", s.nodes().size()},
        {"top", count_nodes(s, Layer::Top)},
        {"bottom", count_nodes(s, Layer::Bottom)}}},
      {"struts",
       {{"total", s.struts().size()}, {"all_lattice_struts", s.has_all_lattice_struts()}}},
      {"units", units},
      {"tasks", s.task_count()},
      {"turntable_origin",
       {{"xy", {x, y}}, {"cell", origin_cell}, {"given", s.turntable_origin_given()}}},
      {"grid", grid},
  };
}

}  // namespace trussplan::io
