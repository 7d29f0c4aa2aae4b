// The symmetries of a truss under gravity: the rotations about a vertical axis and the
// reflections in vertical planes that map the structure onto itself, layers kept.
//
// Why they matter: such a map keeps every strut's length and direction up to the map, keeps the
// vertical (the load), and keeps the grid's rules (attachment, approach hours and clearance are
// written in cells and hours, and the clearance test is a dot product, which an isometry keeps).
// So a state and its image are alike in every respect the model knows: the same tasks apply (up
// to the map), and with the image of the fixture held they sag the same. The engines use this
// to plan one first piece per orbit (search/state_symmetry.hpp).
//
// How they are found, for any truss: a map that sends the node set onto itself fixes the nodes'
// centroid, and its linear part sends the lattice's strut directions (every 60 degrees) onto
// themselves, so it is one of the twelve rotations by k * 60 degrees, each with or without a
// reflection, about the centroid. Each is tried on the nodes (same layer), the struts, the units
// and the pieces; those that map everything onto the structure are its symmetries. The 1- to
// 3-ring hexagons have six (three rotations and three reflections: a 60 degree turn would swap
// the top and bottom layers' patterns).
#pragma once

#include <vector>

#include "trussplan/core/structure.hpp"

namespace trussplan {

/// One symmetry: x -> centroid + R(60 * rotation_sixths) * F * (x - centroid), where F is the
/// reflection across the X axis (Y -> -Y) when `reflects`, else the identity.
struct Symmetry {
  int rotation_sixths = 0;  // 0..5
  bool reflects = false;
  /// Whether the map keeps the turntable axis (the structure's turntable origin) in place: then
  /// it keeps the facility's motions too, not only the truss's own mechanics.
  bool fixes_turntable_axis = false;
  std::vector<NodeId> node_image;    // by node id
  std::vector<StrutId> strut_image;  // by strut id
  std::vector<UnitId> unit_image;    // by unit id
  std::vector<PieceId> piece_image;  // by piece id

  /// The image of a direction (an approach hour or a pentahedron's apex).
  Hour image(Hour h) const {
    return Hour::from_index(rotation_sixths + (reflects ? -h.index() : h.index()));
  }
  bool is_identity() const { return rotation_sixths == 0 && !reflects; }
};

/// Every symmetry of `structure` (docs/model.md, section 8a), the identity first.
std::vector<Symmetry> vertical_symmetries(const Structure& structure);

}  // namespace trussplan
