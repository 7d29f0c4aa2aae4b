// The production rules of docs/model.md section 5 written out directly over cells and clock
// hours, with no masks and no packed states: the independent path. The plan checker replays
// plans with it and the tests' brute-force oracle enumerates with it, so that neither shares code
// with the optimizer's RuleTables.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "trussplan/core/structure.hpp"
#include "trussplan/search/rules.hpp"

namespace trussplan {

class AssemblyReplay {
 public:
  explicit AssemblyReplay(const Structure& structure);

  /// What installing `piece` now would be: its role (first or second half, ...) and the
  /// approach directions the rules allow; empty `directions` when it is infeasible, and then,
  /// with `explain`, `problem` says which rule fails (already installed, not attached, fewer than
  /// two supporting tetrahedra, clearance).
  struct Verdict {
    TaskRole role = TaskRole::Tetrahedron;
    std::vector<Hour> directions;
    std::string problem;
    bool feasible() const { return !directions.empty(); }
  };
  Verdict check(PieceId piece, bool explain = false) const;
  /// The problem with installing `piece` from `direction` now, or "" when it is feasible.
  std::string problem_with(PieceId piece, Hour direction) const;

  /// Installs `piece` (which must be feasible).
  void install(PieceId piece);
  /// Removes `piece`, the reverse of install (it must be the piece that made its unit's state).
  void remove(PieceId piece);

  bool empty() const { return tasks_done_ == 0; }
  bool complete() const { return tasks_done_ == total_tasks_; }
  int tasks_done() const { return tasks_done_; }
  /// One byte per unit: 0 empty; tetrahedra and pentahedra 1; octahedra 1 + the apex index of
  /// the installed half, or 7 when full.
  const std::string& key() const { return status_; }
  bool installed(PieceId piece) const;
  /// Whether the state could hold `piece` on top of what is installed, rules aside: its unit is
  /// empty, or (a half octahedron) holds the other half.
  bool fits(PieceId piece) const;
  /// Struts present now (sorted).
  std::vector<StrutId> present_struts() const;
  /// Struts of `piece` not yet present.
  std::vector<StrutId> struts_added_by(PieceId piece) const;

 private:
  static constexpr char kFull = 7;
  bool holds_face(UnitId octahedral, Hour hour) const;
  bool tetrahedron_attached(const Unit& t) const;
  int tetrahedra_installed_around(const Unit& o, Hour apex) const;
  /// The first installed unit strictly on the robot's side of the line through `c` facing `d`.
  UnitId first_obstacle(Cell c, Hour d) const;
  std::string clearance_problem(Cell c, Hour d) const;

  const Structure* s_;
  std::string status_;
  int tasks_done_ = 0;
  int total_tasks_ = 0;
};

}  // namespace trussplan
