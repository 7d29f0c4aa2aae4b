#include "trussplan/search/reference_rules.hpp"

#include <algorithm>

namespace trussplan {

AssemblyReplay::AssemblyReplay(const Structure& structure)
    : s_(&structure),
      status_(structure.units().size(), '\0'),
      total_tasks_(structure.task_count()) {}

bool AssemblyReplay::holds_face(UnitId o, Hour hour) const {
  const char st = status_[static_cast<std::size_t>(o)];
  if (st == 0) return false;
  if (st == kFull) return true;
  const Hour apex =
      s_->unit(o).kind == UnitKind::Pentahedron ? s_->unit(o).apex : Hour::from_index(st - 1);
  return hour == apex || hour == apex.plus(2) || hour == apex.plus(-2);
}

bool AssemblyReplay::tetrahedron_attached(const Unit& t) const {
  for (Hour h : kAllHours) {
    const UnitId o = s_->unit_at(t.cell - clock_offset(h));
    if (o != kNone && s_->unit(o).is_octahedral() && holds_face(o, h)) return true;
  }
  return false;
}

int AssemblyReplay::tetrahedra_installed_around(const Unit& o, Hour apex) const {
  int n = 0;
  for (int dh : {-2, 0, 2}) {
    const UnitId t = s_->unit_at(o.cell + clock_offset(apex.plus(dh)));
    if (t != kNone && s_->unit(t).is_tetrahedron() && status_[static_cast<std::size_t>(t)] != 0)
      ++n;
  }
  return n;
}

UnitId AssemblyReplay::first_obstacle(Cell c, Hour d) const {
  const Cell dir = clock_offset(d);
  for (std::size_t u = 0; u < status_.size(); ++u) {
    if (status_[u] == 0) continue;
    const Cell x = s_->units()[u].cell;
    if ((x.i - c.i) * dir.i + 3 * (x.j - c.j) * dir.j > 0) return static_cast<UnitId>(u);
  }
  return kNone;
}

std::string AssemblyReplay::clearance_problem(Cell c, Hour d) const {
  const UnitId obstacle = first_obstacle(c, d);
  if (obstacle == kNone) return "";
  return "clearance: " + unit_label(s_->unit(obstacle)) +
         " lies on the robot's side when approaching " + to_string(c) + " from hour " +
         to_string(d);
}

AssemblyReplay::Verdict AssemblyReplay::check(PieceId piece, bool explain) const {
  Verdict v;
  // Reasons are words for people: built only when asked for, since searches check millions.
  auto fail = [&](auto&& reason) {
    if (explain) v.problem = reason();
    return v;
  };
  const Piece& p = s_->piece(piece);
  const Unit& u = s_->unit(p.unit);
  const char st = status_[static_cast<std::size_t>(p.unit)];
  std::vector<Hour> allowed;
  if (p.is_tetrahedron()) {
    v.role = TaskRole::Tetrahedron;
    if (st != 0) return fail([&] { return piece_label(p) + " is already installed"; });
    if (!empty() && !tetrahedron_attached(u)) {
      return fail(
          [&] { return "attachment: no installed piece holds a face of " + piece_label(p); });
    }
    allowed.assign(kAllHours.begin(), kAllHours.end());
  } else if (p.kind == PieceKind::PeripheralPentahedron || st == 0) {
    v.role = p.kind == PieceKind::PeripheralPentahedron ? TaskRole::PeripheralPentahedron
                                                        : TaskRole::FirstHalf;
    if (st != 0) return fail([&] { return piece_label(p) + " is already installed"; });
    if (!empty() && tetrahedra_installed_around(u, p.apex) < 2) {
      return fail([&] {
        return "attachment: " + piece_label(p) + " needs two of the tetrahedra at hours " +
               to_string(p.apex.plus(-2)) + ", " + to_string(p.apex) + ", " +
               to_string(p.apex.plus(2)) + " installed";
      });
    }
    allowed = {p.apex.opposite()};
  } else {
    v.role = TaskRole::SecondHalf;
    if (st == kFull) {
      return fail([&] { return "the octahedron at " + to_string(u.cell) + " is already full"; });
    }
    if (Hour::from_index(st - 1) != p.apex.opposite()) {
      return fail([&] {
        return piece_label(p) + " cannot complete the octahedron at " + to_string(u.cell) +
               ": its installed half is P" + to_string(Hour::from_index(st - 1));
      });
    }
    allowed = {p.apex};
  }
  for (Hour d : allowed) {
    if (empty() || first_obstacle(u.cell, d) == kNone) v.directions.push_back(d);
  }
  if (v.directions.empty() && explain) v.problem = clearance_problem(u.cell, allowed.front());
  return v;
}

std::string AssemblyReplay::problem_with(PieceId piece, Hour direction) const {
  const Verdict v = check(piece, true);
  if (!v.feasible()) return v.problem;
  if (std::find(v.directions.begin(), v.directions.end(), direction) != v.directions.end())
    return "";
  const Piece& p = s_->piece(piece);
  if (!p.is_tetrahedron()) {
    const Hour required = v.role == TaskRole::SecondHalf ? p.apex : p.apex.opposite();
    if (direction != required) {
      return "approach direction: " + piece_label(p) + " as " + to_string(v.role) +
             " must be approached from hour " + to_string(required) + ", not " +
             to_string(direction);
    }
  }
  return clearance_problem(p.cell, direction);
}

void AssemblyReplay::install(PieceId piece) {
  const Piece& p = s_->piece(piece);
  char& st = status_[static_cast<std::size_t>(p.unit)];
  if (p.kind == PieceKind::HalfOctahedron) {
    st = st == 0 ? static_cast<char>(1 + p.apex.index()) : kFull;
  } else {
    st = 1;
  }
  ++tasks_done_;
}

void AssemblyReplay::remove(PieceId piece) {
  const Piece& p = s_->piece(piece);
  char& st = status_[static_cast<std::size_t>(p.unit)];
  if (p.kind == PieceKind::HalfOctahedron && st == kFull) {
    st = static_cast<char>(1 + p.apex.opposite().index());
  } else {
    st = 0;
  }
  --tasks_done_;
}

bool AssemblyReplay::fits(PieceId piece) const {
  const Piece& p = s_->piece(piece);
  const char st = status_[static_cast<std::size_t>(p.unit)];
  if (p.kind != PieceKind::HalfOctahedron || st == 0) return st == 0;
  return st != kFull && st - 1 == p.apex.opposite().index();
}

bool AssemblyReplay::installed(PieceId piece) const {
  const Piece& p = s_->piece(piece);
  const char st = status_[static_cast<std::size_t>(p.unit)];
  if (p.kind != PieceKind::HalfOctahedron) return st != 0;
  return st == kFull || st == 1 + p.apex.index();
}

std::vector<StrutId> AssemblyReplay::present_struts() const {
  // Marks, not a std::set: a plan's report asks this of every step, so a set's nodes made the
  // report quadratic in a tree's allocations (a second and a half of a 10-ring plan).
  std::vector<char> present(s_->struts().size(), 0);
  for (std::size_t u = 0; u < status_.size(); ++u) {
    const char st = status_[u];
    if (st == 0) continue;
    const Unit& unit = s_->units()[u];
    const std::vector<StrutId>& struts =
        unit.kind == UnitKind::Octahedron && st != kFull
            ? s_->piece(s_->piece_of(static_cast<UnitId>(u), Hour::from_index(st - 1))).struts
            : unit.struts;
    for (const StrutId id : struts)
      present[static_cast<std::size_t>(id)] = 1;
  }
  std::vector<StrutId> out;
  for (std::size_t id = 0; id < present.size(); ++id) {
    if (present[id] != 0) out.push_back(static_cast<StrutId>(id));
  }
  return out;
}

std::vector<StrutId> AssemblyReplay::struts_added_by(PieceId piece) const {
  const std::vector<StrutId> present = present_struts();
  std::vector<StrutId> added;
  const auto& struts = s_->piece(piece).struts;
  std::set_difference(struts.begin(), struts.end(), present.begin(), present.end(),
                      std::back_inserter(added));
  return added;
}

}  // namespace trussplan

#include "trussplan/search/planner.hpp"

namespace trussplan {

namespace {

std::string unfinished_units(const Structure& structure, const AssemblyReplay& replay) {
  std::string missing;
  int count = 0;
  for (std::size_t u = 0; u < structure.units().size(); ++u) {
    const char st = replay.key()[u];
    const Unit& unit = structure.units()[u];
    const bool done = unit.kind == UnitKind::Octahedron ? st == 7 : st != 0;
    if (done) continue;
    if (count++ < 5) missing += (missing.empty() ? "" : ", ") + unit_label(unit);
  }
  if (count > 5) missing += ", ...";
  return std::to_string(count) + (count == 1 ? " unit" : " units") + " unfinished: " + missing;
}

std::string installed_units(const Structure& structure, const AssemblyReplay& replay) {
  std::string listed;
  int count = 0;
  for (std::size_t u = 0; u < structure.units().size(); ++u) {
    if (replay.key()[u] == 0) continue;
    if (count++ < 5) listed += (listed.empty() ? "" : ", ") + unit_label(structure.units()[u]);
  }
  if (count > 5) listed += ", ...";
  return std::to_string(count) + " units still installed: " + listed;
}

/// The piece of `replay`'s state that holds `strut`, or kNone.
PieceId holder_of(const Structure& structure, const AssemblyReplay& replay, StrutId strut) {
  for (PieceId p = 0; p < static_cast<PieceId>(structure.pieces().size()); ++p) {
    const auto& struts = structure.piece(p).struts;
    if (replay.installed(p) && std::find(struts.begin(), struts.end(), strut) != struts.end())
      return p;
  }
  return kNone;
}

}  // namespace

std::optional<PlanViolation> find_violation(const Structure& structure,
                                            const std::vector<PlannedTask>& tasks,
                                            const PlanScenario& scenario) {
  const auto piece_count = static_cast<PieceId>(structure.pieces().size());
  AssemblyReplay replay(structure);
  // The start must be a state: its pieces installable in the order given, whatever the rules.
  for (PieceId p : scenario.start) {
    if (p < 0 || p >= piece_count) return PlanViolation{0, "the start names no such piece"};
    if (!replay.fits(p)) {
      return PlanViolation{0, "the start cannot hold " + piece_label(structure.piece(p)) +
                                  " (its unit is full, or holds the other half)"};
    }
    replay.install(p);
  }
  const PieceId fixture = scenario.fixture_of(tasks);
  if (scenario.kind != PlanKind::Assembly && fixture != kNone &&
      (fixture < 0 || fixture >= piece_count)) {
    return PlanViolation{0, "the fixture names no such piece"};
  }
  if ((scenario.kind == PlanKind::Disassembly || scenario.kind == PlanKind::Repair) &&
      !replay.complete()) {
    return PlanViolation{0, std::string("a ") + to_string(scenario.kind) +
                                " starts from the complete truss, but the start has " +
                                unfinished_units(structure, replay)};
  }
  if (scenario.kind != PlanKind::Assembly && fixture != kNone && !replay.empty() &&
      !replay.installed(fixture)) {
    return PlanViolation{0, "the fixture " + piece_label(structure.piece(fixture)) +
                                " is not installed in the start"};
  }
  const int removals = PlanScenario::removals_before_install(tasks);
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    const int step = static_cast<int>(k) + 1;
    const PlannedTask& t = tasks[k];
    if (t.piece < 0 || t.piece >= piece_count) return PlanViolation{step, "no such piece"};
    const Piece& p = structure.piece(t.piece);
    const bool allowed = t.action == TaskAction::Install
                             ? scenario.kind != PlanKind::Disassembly
                             : scenario.kind != PlanKind::Assembly && step <= removals;
    if (!allowed) {
      return PlanViolation{
          step,
          std::string(scenario.kind == PlanKind::Assembly ? "an " : "a ") +
              to_string(scenario.kind) + " plan cannot " + to_string(t.action) + " " +
              piece_label(p) + " here" +
              (t.action == TaskAction::Remove ? " (removals come before every installation)" : "")};
    }
    if (t.action == TaskAction::Remove) {
      if (!replay.installed(t.piece)) {
        return PlanViolation{step, piece_label(p) + " is not installed, so it cannot be removed"};
      }
      replay.remove(t.piece);
      if (fixture != kNone && !replay.installed(fixture) && !replay.empty()) {
        return PlanViolation{step, "removing " + piece_label(p) + " takes off the fixture " +
                                       piece_label(structure.piece(fixture)) +
                                       " before the last piece"};
      }
    }
    // A removal is the reverse of an installation in the state it leaves: the same test.
    const AssemblyReplay::Verdict v = replay.check(t.piece, true);
    const char* verb = t.action == TaskAction::Install ? "installed" : "reinstalled";
    if (v.role != t.role && v.feasible()) {
      return PlanViolation{step, piece_label(p) + " would be " + verb + " as " + to_string(v.role) +
                                     ", but the plan says " + to_string(t.role)};
    }
    std::string problem = replay.problem_with(t.piece, t.direction);
    if (!problem.empty()) {
      if (t.action == TaskAction::Remove) {
        problem = "removing " + piece_label(p) +
                  " is not the reverse of a feasible installation: " + problem;
      }
      return PlanViolation{step, problem};
    }
    if (t.action == TaskAction::Install) {
      if (replay.empty() && scenario.kind != PlanKind::Assembly && fixture != kNone &&
          t.piece != fixture) {
        return PlanViolation{step, "the truss is rebuilt from " + piece_label(p) +
                                       ", not from the fixture " +
                                       piece_label(structure.piece(fixture))};
      }
      replay.install(t.piece);
    }
    if (scenario.kind == PlanKind::Repair && step == removals) {
      const PieceId holder = holder_of(structure, replay, scenario.replaced_strut);
      if (holder != kNone) {
        return PlanViolation{step, "strut " + std::to_string(scenario.replaced_strut) +
                                       " is replaced while " +
                                       piece_label(structure.piece(holder)) + " still holds it"};
      }
    }
  }
  if (scenario.kind == PlanKind::Repair && removals == 0) {
    return PlanViolation{1, "a repair must remove the pieces that hold strut " +
                                std::to_string(scenario.replaced_strut) + " before replacing it"};
  }
  if (scenario.kind == PlanKind::Disassembly) {
    if (!replay.empty()) {
      return PlanViolation{static_cast<int>(tasks.size()) + 1,
                           "the plan ends with " + installed_units(structure, replay)};
    }
    return std::nullopt;
  }
  if (!replay.complete()) {
    return PlanViolation{
        static_cast<int>(tasks.size()) + 1,
        "the plan ends with the truss incomplete (" + unfinished_units(structure, replay) + ")"};
  }
  return std::nullopt;
}

}  // namespace trussplan
