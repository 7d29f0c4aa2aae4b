// What `trussplan info` reports about a structure: counts of nodes, struts, units by type and
// tasks, the geometry, the turntable origin and the grid drawing, as text or as JSON.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "trussplan/core/structure.hpp"

namespace trussplan::io {

/// Labelled lines ("nodes:  31 (19 top, 12 bottom)"), then the grid drawing and its legend.
std::string summary_text(const Structure& structure);

/// The same facts as an object, its fields in this order: name, notes, strut_length, depth, nodes
/// {total, top, bottom}, struts {total, all_lattice_struts}, units {total, tetrahedron-up, ...},
/// tasks, turntable_origin {xy, cell (or null), given}, grid (the drawing, one string per line).
nlohmann::ordered_json summary_json(const Structure& structure);

}  // namespace trussplan::io
