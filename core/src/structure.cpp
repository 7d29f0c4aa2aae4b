#include "trussplan/core/structure.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <set>
#include <utility>

namespace trussplan {

ModelError::ModelError(std::string item, std::string problem)
    : std::runtime_error(item + ": " + problem),
      item_(std::move(item)),
      problem_(std::move(problem)) {}

std::string to_string(const Node& n) {
  return std::string(to_string(n.layer)) + " " + to_string(n.cell);
}

const char* to_string(UnitKind kind) {
  switch (kind) {
    case UnitKind::TetrahedronUp:
      return "tetrahedron-up";
    case UnitKind::TetrahedronDown:
      return "tetrahedron-down";
    case UnitKind::Octahedron:
      return "octahedron";
    case UnitKind::Pentahedron:
      return "pentahedron";
  }
  return "?";
}

std::string unit_label(const Unit& u) {
  switch (u.kind) {
    case UnitKind::TetrahedronUp:
      return "T^" + to_string(u.cell);
    case UnitKind::TetrahedronDown:
      return "Tv" + to_string(u.cell);
    case UnitKind::Octahedron:
      return "O" + to_string(u.cell);
    case UnitKind::Pentahedron:
      return "P" + to_string(u.apex) + to_string(u.cell);
  }
  return "?";
}

std::string piece_label(const Piece& p) {
  switch (p.kind) {
    case PieceKind::TetrahedronUp:
      return "T^" + to_string(p.cell);
    case PieceKind::TetrahedronDown:
      return "Tv" + to_string(p.cell);
    case PieceKind::PeripheralPentahedron:
    case PieceKind::HalfOctahedron:
      return "P" + to_string(p.apex) + to_string(p.cell);
  }
  return "?";
}

namespace {

std::uint64_t pair_key(NodeId a, NodeId b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

Layer layer_of_role(CellRole role) {
  return role == CellRole::TopNode ? Layer::Top : Layer::Bottom;
}

/// Node hours of an octahedron: 12, 4 and 8 are top nodes, 2, 6 and 10 bottom nodes.
Layer layer_of_hour(Hour h) {
  return h.index() % 2 == 0 ? Layer::Top : Layer::Bottom;
}

bool is_lattice_strut(const Node& p, const Node& q) {
  const Cell d = q.cell - p.cell;
  if (p.layer == q.layer) {
    return std::find(kSameLayerStrutOffsets.begin(), kSameLayerStrutOffsets.end(), d) !=
           kSameLayerStrutOffsets.end();
  }
  const Cell top_to_bottom = p.layer == Layer::Top ? d : -d;
  return std::find(kTopToBottomOffsets.begin(), kTopToBottomOffsets.end(), top_to_bottom) !=
         kTopToBottomOffsets.end();
}

std::string strut_item(Cell a, Cell b) {
  return "strut " + to_string(a) + "-" + to_string(b);
}

/// Node cells of the tetrahedron centred at `c` (first its apex node at `c` itself).
std::array<Cell, 4> tetrahedron_cells(Cell c, bool up) {
  if (up) return {c, c + Cell{2, 0}, c + Cell{-1, 1}, c + Cell{-1, -1}};
  return {c, c + Cell{-2, 0}, c + Cell{1, 1}, c + Cell{1, -1}};
}

}  // namespace

NodeId Structure::node_at(Cell c) const {
  const auto it = node_by_cell_.find(c);
  return it == node_by_cell_.end() ? kNone : it->second;
}

UnitId Structure::unit_at(Cell c) const {
  const auto it = unit_by_cell_.find(c);
  return it == unit_by_cell_.end() ? kNone : it->second;
}

StrutId Structure::strut_between(NodeId a, NodeId b) const {
  if (a == kNone || b == kNone) return kNone;
  const auto it = strut_by_nodes_.find(pair_key(a, b));
  return it == strut_by_nodes_.end() ? kNone : it->second;
}

std::vector<PieceId> Structure::complete_piece_list() const {
  std::vector<PieceId> out;
  std::vector<PieceId> second_halves;
  for (std::size_t u = 0; u < units_.size(); ++u) {
    const Unit& unit = units_[u];
    if (unit.kind != UnitKind::Octahedron) {
      out.push_back(piece_of(static_cast<UnitId>(u), unit.apex));
      continue;
    }
    out.push_back(piece_of(static_cast<UnitId>(u), Hour::from_index(0)));
    second_halves.push_back(piece_of(static_cast<UnitId>(u), Hour::from_index(3)));
  }
  out.insert(out.end(), second_halves.begin(), second_halves.end());
  return out;
}

PieceId Structure::piece_of(UnitId unit, Hour apex) const {
  const auto& row = pieces_by_unit_[static_cast<std::size_t>(unit)];
  const Unit& u = units_[static_cast<std::size_t>(unit)];
  if (u.kind == UnitKind::Octahedron) return row[static_cast<std::size_t>(apex.index())];
  if (u.kind == UnitKind::Pentahedron && apex != u.apex) return kNone;
  return row[0];
}

UnitId Structure::tetrahedron_at_hour(UnitId octahedral_unit, Hour hour) const {
  return tetrahedron_by_hour_[static_cast<std::size_t>(octahedral_unit)]
                             [static_cast<std::size_t>(hour.index())];
}

std::span<const Structure::FaceNeighbour> Structure::face_neighbours(UnitId tetrahedron) const {
  return face_neighbours_[static_cast<std::size_t>(tetrahedron)];
}

int Structure::count_units(UnitKind kind) const {
  return static_cast<int>(
      std::count_if(units_.begin(), units_.end(), [&](const Unit& u) { return u.kind == kind; }));
}

int Structure::task_count() const {
  int tasks = 0;
  for (const Unit& u : units_)
    tasks += u.kind == UnitKind::Octahedron ? 2 : 1;
  return tasks;
}

std::array<double, 3> Structure::position(NodeId id) const {
  const Node& n = node(id);
  return {geometry_.x_of(n.cell), geometry_.y_of(n.cell),
          n.layer == Layer::Top ? geometry_.effective_depth() : 0.0};
}

Structure Structure::build(std::vector<Node> nodes, StructureOptions options) {
  if (!(options.geometry.strut_length > 0.0) || options.geometry.strut_length > 1e6) {
    throw ModelError("strut_length", "must be a positive length in metres");
  }
  if (options.geometry.depth < 0.0 || options.geometry.depth > 1e6) {
    throw ModelError("depth", "must be a positive length in metres (or 0 for the regular depth)");
  }
  if (nodes.empty()) throw ModelError("nodes", "the structure has no nodes");

  Structure s;
  s.name_ = options.name;
  s.notes_ = options.notes;
  s.geometry_ = options.geometry;

  // Nodes: on the lattice, in the layer their cell implies, each once.
  for (const Node& n : nodes) {
    const std::string item = "node " + to_string(n.cell);
    if (!n.cell.on_grid()) throw ModelError(item, "not a grid cell (i + j must be even)");
    const CellRole role = role_of(n.cell);
    if (role == CellRole::Octahedral) {
      throw ModelError(item, "off the lattice: cells with i mod 3 == 1 hold no node");
    }
    if (layer_of_role(role) != n.layer) {
      throw ModelError(item, std::string("off the lattice: given as a ") + to_string(n.layer) +
                                 " node, but this cell holds a " + to_string(layer_of_role(role)) +
                                 " node");
    }
  }
  std::sort(nodes.begin(), nodes.end(),
            [](const Node& a, const Node& b) { return a.cell < b.cell; });
  for (std::size_t k = 1; k < nodes.size(); ++k) {
    if (nodes[k].cell == nodes[k - 1].cell) {
      throw ModelError("node " + to_string(nodes[k].cell), "listed more than once");
    }
  }
  s.nodes_ = std::move(nodes);
  for (std::size_t k = 0; k < s.nodes_.size(); ++k) {
    s.node_by_cell_.emplace(s.nodes_[k].cell, static_cast<NodeId>(k));
  }

  // Struts: the explicit subset, validated, or every lattice strut between present nodes.
  std::vector<Strut> struts;
  if (options.struts) {
    s.all_lattice_struts_ = false;
    std::set<std::uint64_t> seen;
    for (const auto& [ca, cb] : *options.struts) {
      const std::string item = strut_item(ca, cb);
      const NodeId a = s.node_at(ca);
      const NodeId b = s.node_at(cb);
      if (a == kNone)
        throw ModelError(item, "end " + to_string(ca) + " is not a node of the structure");
      if (b == kNone)
        throw ModelError(item, "end " + to_string(cb) + " is not a node of the structure");
      if (a == b) throw ModelError(item, "both ends are the same node");
      if (!is_lattice_strut(s.node(a), s.node(b))) {
        throw ModelError(item,
                         "wrong length: its nodes are not one strut length apart on the lattice");
      }
      if (!seen.insert(pair_key(a, b)).second) throw ModelError(item, "listed more than once");
      struts.push_back({std::min(a, b), std::max(a, b)});
    }
  } else {
    for (std::size_t k = 0; k < s.nodes_.size(); ++k) {
      const Node& n = s.nodes_[k];
      auto add = [&](Cell other) {
        const NodeId m = s.node_at(other);
        if (m != kNone && m > static_cast<NodeId>(k)) struts.push_back({static_cast<NodeId>(k), m});
      };
      for (Cell d : kSameLayerStrutOffsets)
        add(n.cell + d);
      for (Cell d : kTopToBottomOffsets)
        add(n.layer == Layer::Top ? n.cell + d : n.cell - d);
    }
  }
  std::sort(struts.begin(), struts.end());
  s.struts_ = std::move(struts);
  for (std::size_t k = 0; k < s.struts_.size(); ++k) {
    s.strut_by_nodes_.emplace(pair_key(s.struts_[k].a, s.struts_[k].b), static_cast<StrutId>(k));
  }
  if (s.all_lattice_struts_ == false) {
    // An explicit list that happens to name every lattice strut is the full structure.
    std::size_t lattice = 0;
    for (std::size_t a = 0; a < s.nodes_.size(); ++a) {
      for (std::size_t b = a + 1; b < s.nodes_.size(); ++b) {
        lattice += is_lattice_strut(s.nodes_[a], s.nodes_[b]) ? 1 : 0;
      }
    }
    s.all_lattice_struts_ = lattice == s.struts_.size();
  }

  // Units, derived. `collect` returns the node and strut ids of a node set if all are present.
  auto collect = [&](std::span<const Cell> cells, std::vector<NodeId>& ids,
                     std::vector<StrutId>& strut_ids, auto&& is_edge) {
    ids.clear();
    strut_ids.clear();
    for (Cell c : cells) {
      const NodeId id = s.node_at(c);
      if (id == kNone) return false;
      ids.push_back(id);
    }
    for (std::size_t x = 0; x < cells.size(); ++x) {
      for (std::size_t y = x + 1; y < cells.size(); ++y) {
        if (!is_edge(x, y)) continue;
        const StrutId sid = s.strut_between(ids[x], ids[y]);
        if (sid == kNone) return false;
        strut_ids.push_back(sid);
      }
    }
    std::sort(ids.begin(), ids.end());
    std::sort(strut_ids.begin(), strut_ids.end());
    return true;
  };
  auto all_pairs = [](std::size_t, std::size_t) { return true; };

  std::set<Cell> octahedral_cells;
  for (const Node& n : s.nodes_) {
    for (Hour h : kAllHours) {
      if (layer_of_hour(h) == n.layer) octahedral_cells.insert(n.cell - clock_offset(h));
    }
  }
  std::vector<Unit> units;
  for (const Node& n : s.nodes_) {
    const bool up = n.layer == Layer::Top;
    const auto cells = tetrahedron_cells(n.cell, up);
    Unit u;
    u.kind = up ? UnitKind::TetrahedronUp : UnitKind::TetrahedronDown;
    u.cell = n.cell;
    if (collect(cells, u.nodes, u.struts, all_pairs)) units.push_back(std::move(u));
  }
  for (Cell c : octahedral_cells) {
    int present = 0;
    Hour missing;
    for (Hour h : kAllHours) {
      if (s.node_at(c + clock_offset(h)) != kNone) {
        ++present;
      } else {
        missing = h;
      }
    }
    std::vector<Hour> hours;
    Unit u;
    u.cell = c;
    if (present == 6) {
      u.kind = UnitKind::Octahedron;
      hours.assign(kAllHours.begin(), kAllHours.end());
    } else if (present == 5) {
      u.kind = UnitKind::Pentahedron;
      u.apex = missing.opposite();
      for (Hour h : kAllHours) {
        if (h != missing) hours.push_back(h);
      }
    } else {
      continue;
    }
    std::vector<Cell> cells;
    for (Hour h : hours)
      cells.push_back(c + clock_offset(h));
    auto not_opposite = [&](std::size_t x, std::size_t y) {
      return hours[x].opposite() != hours[y];
    };
    if (collect(cells, u.nodes, u.struts, not_opposite)) units.push_back(std::move(u));
  }
  std::sort(units.begin(), units.end(),
            [](const Unit& a, const Unit& b) { return a.cell < b.cell; });
  s.units_ = std::move(units);
  for (std::size_t k = 0; k < s.units_.size(); ++k) {
    s.unit_by_cell_.emplace(s.units_[k].cell, static_cast<UnitId>(k));
  }

  // Every node and strut must belong to a unit.
  std::vector<char> node_covered(s.nodes_.size(), 0);
  std::vector<char> strut_covered(s.struts_.size(), 0);
  for (const Unit& u : s.units_) {
    for (NodeId id : u.nodes)
      node_covered[static_cast<std::size_t>(id)] = 1;
    for (StrutId id : u.struts)
      strut_covered[static_cast<std::size_t>(id)] = 1;
  }
  if (options.drop_unused && (std::count(node_covered.begin(), node_covered.end(), 0) != 0 ||
                              std::count(strut_covered.begin(), strut_covered.end(), 0) != 0)) {
    std::vector<Node> kept_nodes;
    for (std::size_t k = 0; k < s.nodes_.size(); ++k) {
      if (node_covered[k]) kept_nodes.push_back(s.nodes_[k]);
    }
    std::vector<std::pair<Cell, Cell>> kept_struts;
    for (std::size_t k = 0; k < s.struts_.size(); ++k) {
      if (strut_covered[k]) {
        kept_struts.emplace_back(s.node(s.struts_[k].a).cell, s.node(s.struts_[k].b).cell);
      }
    }
    if (kept_nodes.empty()) throw ModelError("nodes", "no unit can be formed from these nodes");
    options.drop_unused = false;
    options.struts = std::move(kept_struts);
    return build(std::move(kept_nodes), std::move(options));
  }
  for (std::size_t k = 0; k < s.nodes_.size(); ++k) {
    if (!node_covered[k]) {
      throw ModelError("node " + to_string(s.nodes_[k].cell),
                       "belongs to no unit (no tetrahedron, octahedron or pentahedron holds it)");
    }
  }
  for (std::size_t k = 0; k < s.struts_.size(); ++k) {
    if (!strut_covered[k]) {
      throw ModelError(strut_item(s.node(s.struts_[k].a).cell, s.node(s.struts_[k].b).cell),
                       "belongs to no unit (no tetrahedron, octahedron or pentahedron holds it)");
    }
  }

  // Connected through struts.
  {
    std::vector<std::vector<NodeId>> adjacent(s.nodes_.size());
    for (const Strut& st : s.struts_) {
      adjacent[static_cast<std::size_t>(st.a)].push_back(st.b);
      adjacent[static_cast<std::size_t>(st.b)].push_back(st.a);
    }
    std::vector<char> reached(s.nodes_.size(), 0);
    std::vector<NodeId> stack{0};
    reached[0] = 1;
    while (!stack.empty()) {
      const NodeId n = stack.back();
      stack.pop_back();
      for (NodeId m : adjacent[static_cast<std::size_t>(n)]) {
        if (!reached[static_cast<std::size_t>(m)]) {
          reached[static_cast<std::size_t>(m)] = 1;
          stack.push_back(m);
        }
      }
    }
    for (std::size_t k = 0; k < s.nodes_.size(); ++k) {
      if (!reached[k]) {
        throw ModelError(
            "node " + to_string(s.nodes_[k].cell),
            "disconnected: no chain of struts joins it to node " + to_string(s.nodes_[0].cell));
      }
    }
  }

  // Pieces, neighbour and face tables.
  const std::size_t unit_count = s.units_.size();
  s.tetrahedron_by_hour_.assign(unit_count, {kNone, kNone, kNone, kNone, kNone, kNone});
  s.face_neighbours_.assign(unit_count, {});
  s.pieces_by_unit_.assign(unit_count, {kNone, kNone, kNone, kNone, kNone, kNone});
  for (std::size_t k = 0; k < unit_count; ++k) {
    const Unit& u = s.units_[k];
    const auto uid = static_cast<UnitId>(k);
    auto add_piece = [&](PieceKind kind, Hour apex, std::size_t slot) {
      Piece p;
      p.kind = kind;
      p.unit = uid;
      p.cell = u.cell;
      p.apex = apex;
      if (kind == PieceKind::HalfOctahedron) {
        const NodeId left_out = s.node_at(u.cell + clock_offset(apex.opposite()));
        for (NodeId id : u.nodes) {
          if (id != left_out) p.nodes.push_back(id);
        }
        for (StrutId id : u.struts) {
          if (s.strut(id).a != left_out && s.strut(id).b != left_out) p.struts.push_back(id);
        }
      } else {
        p.nodes = u.nodes;
        p.struts = u.struts;
      }
      s.pieces_by_unit_[k][slot] = static_cast<PieceId>(s.pieces_.size());
      s.pieces_.push_back(std::move(p));
    };
    switch (u.kind) {
      case UnitKind::TetrahedronUp:
        add_piece(PieceKind::TetrahedronUp, {}, 0);
        break;
      case UnitKind::TetrahedronDown:
        add_piece(PieceKind::TetrahedronDown, {}, 0);
        break;
      case UnitKind::Pentahedron:
        add_piece(PieceKind::PeripheralPentahedron, u.apex, 0);
        break;
      case UnitKind::Octahedron:
        for (Hour h : kAllHours)
          add_piece(PieceKind::HalfOctahedron, h, static_cast<std::size_t>(h.index()));
        break;
    }
    if (u.is_octahedral()) {
      for (Hour h : kAllHours) {
        // Only the faces the unit actually has: a pentahedron lacks the three at its base side.
        if (u.kind == UnitKind::Pentahedron) {
          const int rel = floor_mod(h.index() - u.apex.index(), 6);
          if (rel != 0 && rel != 1 && rel != 5) continue;
        }
        const UnitId t = s.unit_at(u.cell + clock_offset(h));
        if (t != kNone && s.units_[static_cast<std::size_t>(t)].is_tetrahedron()) {
          s.tetrahedron_by_hour_[k][static_cast<std::size_t>(h.index())] = t;
          s.face_neighbours_[static_cast<std::size_t>(t)].push_back({uid, h});
        }
      }
    }
  }

  // Turntable axis.
  if (options.turntable_origin) {
    s.origin_ = *options.turntable_origin;
    s.origin_cell_ = options.turntable_origin_cell;
    s.origin_given_ = true;
  } else {
    double sx = 0.0;
    double sy = 0.0;
    for (const Node& n : s.nodes_) {
      sx += s.geometry_.x_of(n.cell);
      sy += s.geometry_.y_of(n.cell);
    }
    s.origin_ = {sx / static_cast<double>(s.nodes_.size()),
                 sy / static_cast<double>(s.nodes_.size())};
  }
  return s;
}

void Structure::check_invariants() const {
  auto fail = [](const std::string& what) { throw std::logic_error("invariant: " + what); };
  std::vector<std::pair<Cell, Cell>> strut_cells;
  for (const Strut& st : struts_)
    strut_cells.emplace_back(node(st.a).cell, node(st.b).cell);
  StructureOptions options;
  options.geometry = geometry_;
  options.struts = strut_cells;
  const Structure again = build(std::vector<Node>(nodes_.begin(), nodes_.end()), options);
  if (again.units_.size() != units_.size()) fail("units differ when rebuilt");
  for (std::size_t k = 0; k < units_.size(); ++k) {
    const Unit& a = units_[k];
    const Unit& b = again.units_[k];
    if (a.kind != b.kind || a.cell != b.cell || a.nodes != b.nodes || a.struts != b.struts ||
        (a.kind == UnitKind::Pentahedron && a.apex != b.apex)) {
      fail("unit " + unit_label(a) + " differs when rebuilt");
    }
  }
  for (std::size_t k = 1; k < nodes_.size(); ++k) {
    if (!(nodes_[k - 1].cell < nodes_[k].cell)) fail("nodes not sorted");
  }
  const bool regular = geometry_.depth == 0.0;
  for (const Strut& st : struts_) {
    if (!(st.a < st.b)) fail("strut ends not ordered");
    const auto p = position(st.a);
    const auto q = position(st.b);
    const double len = std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]);
    if (regular && std::abs(len - geometry_.strut_length) > 1e-9 * geometry_.strut_length) {
      fail("strut length " + std::to_string(len) + " is not a");
    }
  }
  std::size_t expected_pieces = 0;
  for (std::size_t k = 0; k < units_.size(); ++k) {
    const Unit& u = units_[k];
    const std::size_t want_nodes = u.is_tetrahedron() ? 4 : u.kind == UnitKind::Octahedron ? 6 : 5;
    const std::size_t want_struts = u.is_tetrahedron()               ? 6
                                    : u.kind == UnitKind::Octahedron ? 12
                                                                     : 8;
    if (u.nodes.size() != want_nodes || u.struts.size() != want_struts) {
      fail("unit " + unit_label(u) + " has the wrong number of nodes or struts");
    }
    expected_pieces += u.kind == UnitKind::Octahedron ? 6 : 1;
    if (unit_at(u.cell) != static_cast<UnitId>(k)) fail("cell table of " + unit_label(u));
    if (u.is_tetrahedron()) {
      for (const FaceNeighbour& f : face_neighbours(static_cast<UnitId>(k))) {
        if (tetrahedron_at_hour(f.unit, f.hour) != static_cast<UnitId>(k)) {
          fail("face table of " + unit_label(u));
        }
        // A shared face is three shared nodes and three shared struts.
        const Unit& o = unit(f.unit);
        std::vector<StrutId> shared;
        std::set_intersection(u.struts.begin(), u.struts.end(), o.struts.begin(), o.struts.end(),
                              std::back_inserter(shared));
        if (shared.size() != 3) fail("face of " + unit_label(u) + " with " + unit_label(o));
      }
    }
  }
  if (pieces_.size() != expected_pieces) fail("piece count");
  for (const Piece& p : pieces_) {
    const std::size_t want =
        p.kind == PieceKind::HalfOctahedron || p.kind == PieceKind::PeripheralPentahedron ? 8 : 6;
    if (p.struts.size() != want) fail("piece " + piece_label(p) + " strut count");
  }
}

}  // namespace trussplan
