// An independent oracle for the enumerator: depth-first over every order of pieces, with the
// production rules written directly from reference-scenario section 4 over cells and hours. It
// shares no code with search/ (no masks, no packed states); only the core Structure.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "trussplan/core/structure.hpp"

namespace trussplan::oracle {

struct Totals {
  std::set<std::string> reachable;  // every state reached, empty included
  std::set<std::string> alive;      // every state on some complete sequence
  std::uint64_t sequences = 0;      // complete sequences of pieces
  std::uint64_t edges = 0;          // (state, piece, direction) triples out of reachable states
};

class BruteForce {
 public:
  explicit BruteForce(const Structure& s) : s_(s), status_(s.units().size(), 0) {
    for (const Unit& u : s.units()) tasks_ += u.kind == UnitKind::Octahedron ? 2 : 1;
  }

  /// Explores every sequence; `first` restricts the first piece (kNone = any).
  Totals run(PieceId first = kNone) {
    Totals t;
    first_ = first;
    explore(0, t);
    return t;
  }

 private:
  // status: 0 empty; tetrahedron/pentahedron 1 installed; octahedron 1 + apex index of its
  // installed half, or 7 when full.
  static constexpr int kFull = 7;

  std::string key() const { return std::string(status_.begin(), status_.end()); }

  bool occupied(UnitId u) const { return status_[static_cast<std::size_t>(u)] != 0; }

  /// The faces of octahedral unit `o` held by what is installed there, by hour.
  bool holds_face(UnitId o, Hour hour) const {
    const int st = status_[static_cast<std::size_t>(o)];
    if (st == 0) return false;
    if (st == kFull) return true;
    const Hour apex = s_.unit(o).kind == UnitKind::Pentahedron ? s_.unit(o).apex
                                                                : Hour::from_index(st - 1);
    return hour == apex || hour == apex.plus(2) || hour == apex.plus(-2);
  }

  bool clear(Cell c, Hour d) const {
    const Cell dir = clock_offset(d);
    for (std::size_t u = 0; u < status_.size(); ++u) {
      if (status_[u] == 0) continue;
      const Cell x = s_.units()[u].cell;
      if ((x.i - c.i) * dir.i + 3 * (x.j - c.j) * dir.j > 0) return false;
    }
    return true;
  }

  bool tetrahedron_attached(const Unit& t) const {
    for (Hour h : kAllHours) {
      const UnitId o = s_.unit_at(t.cell - clock_offset(h));
      if (o != kNone && s_.unit(o).is_octahedral() && holds_face(o, h)) return true;
    }
    return false;
  }

  int tetrahedra_around(const Unit& o, Hour apex) const {
    int n = 0;
    for (int dh : {-2, 0, 2}) {
      const UnitId t = s_.unit_at(o.cell + clock_offset(apex.plus(dh)));
      if (t != kNone && s_.unit(t).is_tetrahedron() && occupied(t)) ++n;
    }
    return n;
  }

  /// Feasible directions of `piece` now, and the status its unit gets.
  int directions(const Piece& p, bool empty, int& new_status) const {
    const Unit& u = s_.unit(p.unit);
    const int st = status_[static_cast<std::size_t>(p.unit)];
    std::vector<Hour> allowed;
    if (p.is_tetrahedron()) {
      if (st != 0) return 0;
      if (!empty && !tetrahedron_attached(u)) return 0;
      allowed.assign(kAllHours.begin(), kAllHours.end());
      new_status = 1;
    } else if (p.kind == PieceKind::PeripheralPentahedron) {
      if (st != 0) return 0;
      if (!empty && tetrahedra_around(u, p.apex) < 2) return 0;
      allowed = {p.apex.opposite()};
      new_status = 1;
    } else if (st == 0) {  // first half
      if (!empty && tetrahedra_around(u, p.apex) < 2) return 0;
      allowed = {p.apex.opposite()};
      new_status = 1 + p.apex.index();
    } else if (st != kFull && Hour::from_index(st - 1) == p.apex.opposite()) {  // second half
      allowed = {p.apex};
      new_status = kFull;
    } else {
      return 0;
    }
    int n = 0;
    for (Hour d : allowed) n += (empty || clear(u.cell, d)) ? 1 : 0;
    return n;
  }

  /// Returns whether the complete truss is reachable from here; counts into t.
  bool explore(int done, Totals& t) {
    const std::string k = key();
    t.reachable.insert(k);
    if (done == tasks_) {
      ++t.sequences;
      t.alive.insert(k);
      return true;
    }
    const bool empty = done == 0;
    bool any = false;
    for (std::size_t pi = 0; pi < s_.pieces().size(); ++pi) {
      if (empty && first_ != kNone && static_cast<PieceId>(pi) != first_) continue;
      const Piece& p = s_.pieces()[pi];
      int new_status = 0;
      const int dirs = directions(p, empty, new_status);
      if (dirs == 0) continue;
      // Edges are counted once per distinct state; the DFS visits a state once per path.
      if (!counted_.count(k + std::to_string(pi))) {
        counted_.insert(k + std::to_string(pi));
        t.edges += static_cast<std::uint64_t>(dirs);
      }
      const int old = status_[p.unit];
      status_[p.unit] = static_cast<char>(new_status);
      any = explore(done + 1, t) || any;
      status_[p.unit] = static_cast<char>(old);
    }
    if (any) t.alive.insert(k);
    return any;
  }

  const Structure& s_;
  std::vector<char> status_;
  std::set<std::string> counted_;
  int tasks_ = 0;
  PieceId first_ = kNone;
};

}  // namespace trussplan::oracle
