// An independent oracle for the enumerator: depth-first over every order of pieces, with the
// production rules of AssemblyReplay (written directly over cells and hours). It shares no code
// with the enumerator's masks and packed states.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "trussplan/core/structure.hpp"
#include "trussplan/search/reference_rules.hpp"

namespace trussplan::oracle {

struct Totals {
  std::set<std::string> reachable;  // every state reached, empty included
  std::set<std::string> alive;      // every state on some complete sequence
  std::uint64_t sequences = 0;      // complete sequences of pieces
  std::uint64_t edges = 0;          // (state, piece, direction) triples out of reachable states
};

class BruteForce {
 public:
  explicit BruteForce(const Structure& s) : s_(s), replay_(s) {}

  /// Explores every sequence; `first` restricts the first piece (kNone = any).
  Totals run(PieceId first = kNone) {
    Totals t;
    first_ = first;
    explore(t);
    return t;
  }

 private:
  /// Returns whether the complete truss is reachable from here; counts into t.
  bool explore(Totals& t) {
    const std::string k = replay_.key();
    t.reachable.insert(k);
    if (replay_.complete()) {
      ++t.sequences;
      t.alive.insert(k);
      return true;
    }
    const bool empty = replay_.empty();
    bool any = false;
    for (std::size_t pi = 0; pi < s_.pieces().size(); ++pi) {
      const auto piece = static_cast<PieceId>(pi);
      if (empty && first_ != kNone && piece != first_) continue;
      const AssemblyReplay::Verdict v = replay_.check(piece);
      if (!v.feasible()) continue;
      // Edges are counted once per distinct state; the DFS visits a state once per path.
      if (counted_.insert(k + "/" + std::to_string(pi)).second) t.edges += v.directions.size();
      replay_.install(piece);
      any = explore(t) || any;
      replay_.remove(piece);
    }
    if (any) t.alive.insert(k);
    return any;
  }

  const Structure& s_;
  AssemblyReplay replay_;
  std::set<std::string> counted_;
  PieceId first_ = kNone;
};

}  // namespace trussplan::oracle
