"""Plans the robotic assembly of tetrahedral truss structures: the engines of the ``trussplan``
command, for scripts and notebooks (docs/python.md).

>>> import trussplan
>>> plan = trussplan.plan(trussplan.Structure.from_file("data/nasa-102.json"))
>>> plan.objective, len(plan.tasks)
(240.0, 37)

Every result comes from the same engines and the same writers as the command: a plan saved here
is the same bytes as ``trussplan plan -o``. Runs release the GIL, stop within a fraction of a second
on Ctrl-C (``Interrupted``, a ``KeyboardInterrupt`` with the partial result), and raise a named
exception, with the partial result, when a budget stops them or no plan exists. A bad input raises
``ValueError`` with the command's one-line message (``FILE: ITEM: PROBLEM``).
"""

from __future__ import annotations

import builtins
import json
import os
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Callable, Dict, Iterable, List, Optional, Sequence, Tuple, Union

from . import _native

if TYPE_CHECKING:
    import numpy as np  # imported where an Enumeration is made: the rest needs no NumPy

__all__ = [
    "Structure",
    "Plan",
    "Task",
    "Enumeration",
    "CanonicalStates",
    "Comparison",
    "ParetoPoint",
    "Verdict",
    "enumerate",
    "plan",
    "check",
    "score",
    "compare",
    "disassemble",
    "repair",
    "resume",
    "TrussplanError",
    "Stopped",
    "OutOfMemoryBudget",
    "OutOfTime",
    "Infeasible",
    "DeadEnd",
    "InvalidPlan",
    "Interrupted",
    "COST_TERMS",
    "COST_UNITS",
    "rule_kernel",
]

#: The five cost terms, as cost expressions and ``terms`` name them.
COST_TERMS: Tuple[str, ...] = ("rotation", "translation", "time", "energy", "stability")

#: Each term's unit ("deg", "m", ...), as the command's tables and CSV columns give it.
COST_UNITS: Dict[str, str] = dict(_native.cost_units())

PathLike = Union[str, "os.PathLike[str]"]
#: ``progress(phase, done, total)``: called about ten times a second while a run works.
ProgressCallback = Callable[[str, int, int], Any]


# --- Exceptions ------------------------------------------------------------------------------


class TrussplanError(Exception):
    """A run ended without the result asked for; ``partial`` holds what it has (or None)."""

    exit_code: int = 70

    def __init__(self, message: str, partial: Any = None) -> None:
        super().__init__(message)
        self.partial = partial


class Stopped(TrussplanError):
    """A budget stopped the run (the command's exit codes 20 and 21)."""


class OutOfMemoryBudget(Stopped):
    """The memory budget (``max_memory``) would have been passed: exit code 20."""

    exit_code = 20


class OutOfTime(Stopped):
    """The time limit (``time_limit``) passed: exit code 21."""

    exit_code = 21


class Infeasible(TrussplanError):
    """Proven: no complete assembly exists (from the given first piece or fixture): exit 10."""

    exit_code = 10


class DeadEnd(TrussplanError):
    """The greedy preference walked into a dead end (exit 11); ``partial`` is its plan."""

    exit_code = 11


class InvalidPlan(TrussplanError):
    """``check`` found a violation (exit 12): ``step`` (1-based; None when the problem is not one
    task's), ``piece``, ``item`` (the field of the file) and ``problem``."""

    exit_code = 12

    def __init__(
        self,
        message: str,
        step: Optional[int],
        piece: Optional[str],
        item: Optional[str],
        problem: str,
    ) -> None:
        super().__init__(message)
        self.step = step
        self.piece = piece
        self.item = item
        self.problem = problem


class Interrupted(KeyboardInterrupt):
    """Ctrl-C (SIGINT) stopped the run, as the command's exit code 22: ``partial`` holds what it
    had. A ``KeyboardInterrupt``, so that ``except Exception`` does not swallow it."""

    exit_code = 22

    def __init__(self, message: str, partial: Any = None) -> None:
        super().__init__(message)
        self.partial = partial


def _native_call(function: Callable[..., Any], *args: Any) -> Any:
    """Calls the compiled module, turning its CommandFailure into the package's exception."""
    try:
        return function(*args)
    except _native.CommandFailure as failure:
        message, code = failure.args
        if code == Infeasible.exit_code:
            raise Infeasible(message) from None
        raise TrussplanError(message) from None


def _raise_if_stopped(outcome: Dict[str, Any], what: str, partial: Any) -> None:
    """Raises the exception of a run that a budget or Ctrl-C stopped, carrying `partial`."""
    status = outcome["run_status"]
    if outcome["interrupted"] or status == "interrupted":
        raise Interrupted(f"{what}: interrupted", partial)
    if status == "out of memory budget":
        raise OutOfMemoryBudget(f"{what}: stopped by the memory budget", partial)
    if status == "out of time":
        raise OutOfTime(f"{what}: stopped by the time limit", partial)


def _settings(
    time_limit: Optional[float],
    max_memory: Union[int, str, None],
    threads: Optional[int],
    progress: Optional[ProgressCallback],
) -> Any:
    if max_memory is not None and not isinstance(max_memory, (int, str)):
        raise ValueError(f"max_memory {max_memory!r}: expected a number of bytes or a size such as 512M")
    if progress is not None and not callable(progress):
        raise ValueError(f"progress {progress!r}: expected a callable progress(phase, done, total)")
    return _native.RunSettings(
        None if time_limit is None else float(time_limit),
        None if max_memory is None else str(max_memory),
        threads,
        progress,
    )


def _path(value: Optional[PathLike]) -> Optional[str]:
    return None if value is None else os.fspath(value)


def _term_list(terms: Union[str, Iterable[str]]) -> str:
    return terms if isinstance(terms, str) else ",".join(terms)


# --- Structures ------------------------------------------------------------------------------


class Structure:
    """A two-layer tetrahedral truss: read from a truss file (docs/truss-format.md), generated,
    or built from nodes. Immutable."""

    __slots__ = ("_native",)

    def __init__(self, native: Any) -> None:
        self._native = native

    @classmethod
    def from_file(cls, path: PathLike) -> "Structure":
        """Reads a truss file; ``ValueError("FILE: ITEM: PROBLEM")`` on a bad one."""
        return cls(_native.Structure.from_file(os.fspath(path)))

    @classmethod
    def from_json(cls, text: str, source: str = "<string>") -> "Structure":
        """Reads truss-file text; `source` names it in error messages."""
        return cls(_native.Structure.from_json(text, source))

    @classmethod
    def hexagon(cls, rings: int, large_face: str = "top") -> "Structure":
        """The hexagon of `rings` rings (2: the NASA truss)."""
        return cls(_native.Structure.hexagon(rings, large_face))

    @classmethod
    def parallelogram(cls, width: int, length: int, large_face: str = "top") -> "Structure":
        """The parallelogram of `width` x `length` large-face nodes."""
        return cls(_native.Structure.parallelogram(width, length, large_face))

    @classmethod
    def triangle(cls, side: int, large_face: str = "top") -> "Structure":
        """The triangle with `side` large-face nodes a side."""
        return cls(_native.Structure.triangle(side, large_face))

    @classmethod
    def from_nodes(
        cls,
        nodes: Sequence[Tuple[int, int, str]],
        name: str = "",
        notes: str = "",
    ) -> "Structure":
        """Builds a truss of every lattice strut between `nodes`, each ``(i, j, "top"|"bottom")``
        (docs/model.md: cells, layers)."""
        return cls(_native.Structure.from_nodes([(int(i), int(j), str(layer)) for i, j, layer in nodes], name, notes))

    @property
    def name(self) -> str:
        return self._native.name

    @property
    def task_count(self) -> int:
        """Tasks of a complete assembly: one per tetrahedron and pentahedron, two per octahedron."""
        return self._native.task_count

    def info(self) -> Dict[str, Any]:
        """What ``trussplan info --json`` prints: nodes, struts, units by type, tasks, origin, grid."""
        return json.loads(self._native.info_json())

    def to_json(self) -> str:
        """The truss as a truss file's text."""
        return self._native.truss_json()

    def __reduce__(self) -> Tuple[Any, ...]:
        # Pickled as its truss file, so that structures pass to other processes.
        return (Structure.from_json, (self.to_json(), self.name or "<structure>"))

    def __repr__(self) -> str:
        return f"<trussplan.Structure {self.name or '(unnamed)'!r}: {self.task_count} tasks>"


# --- Plans -----------------------------------------------------------------------------------


@dataclass(frozen=True)
class Task:
    """One task of a plan, as the plan file records it (docs/plan-format.md)."""

    step: int
    piece: str
    kind: str
    role: str
    cell: Tuple[int, int]
    direction: int
    action: str
    costs: Dict[str, Optional[float]]
    apex: Optional[int] = None
    turntable_deg: Optional[float] = None
    carriage_m: Optional[float] = None
    base_m: Optional[float] = None
    struts: Tuple[Dict[str, Any], ...] = ()

    @classmethod
    def _from_json(cls, record: Dict[str, Any]) -> "Task":
        return cls(
            step=record["step"],
            piece=record["piece"],
            kind=record["kind"],
            role=record["role"],
            cell=tuple(record["cell"]),  # type: ignore[arg-type]
            direction=record["direction"],
            action=record.get("action", "install"),
            costs=dict(record["costs"]),
            apex=record.get("apex"),
            turntable_deg=record.get("turntable_deg"),
            carriage_m=record.get("carriage_m"),
            base_m=record.get("base_m"),
            struts=tuple(record.get("struts", ())),
        )


class Plan:
    """A plan as its plan file says it (docs/plan-format.md): ``status`` ("optimal", "feasible",
    "infeasible", "dead end", "incomplete", "partial"), ``method``, ``cost``, ``objective``,
    ``lower_bound``/``upper_bound`` (equal when optimal), ``tasks``, ``totals`` of every term, and
    the file's other fields in ``data``. ``to_json()`` is the file's text, byte for byte."""

    def __init__(self, text: str, source: str = "<plan>") -> None:
        self._text = text
        self._source = source
        self.data: Dict[str, Any] = json.loads(text)

    @classmethod
    def load(cls, path: PathLike) -> "Plan":
        """Reads a plan file (``ValueError("FILE: ITEM: PROBLEM")`` on a malformed one)."""
        name = os.fspath(path)
        try:
            with open(name, encoding="utf-8") as f:
                text = f.read()
        except OSError as e:
            raise ValueError(f"{name}: cannot read: {e.strerror}") from None
        _native.read_plan(text, name)
        return cls(text, name)

    def to_json(self) -> str:
        """The plan file's text."""
        return self._text

    def to_dict(self) -> Dict[str, Any]:
        return json.loads(self._text)

    def save(self, path: PathLike) -> None:
        """Writes the plan file atomically (a half-written file is never left). A run stopped
        before it found any plan has nothing to write, as ``plan -o`` then writes nothing."""
        if self.status == "incomplete" and len(self) == 0:
            raise ValueError(f"{os.fspath(path)}: no plan yet: the run stopped before it found one")
        _native.write_file(os.fspath(path), self._text)

    @property
    def source(self) -> str:
        """The file it was read from, or "<plan>"."""
        return self._source

    @property
    def status(self) -> str:
        return self.data["status"]

    @property
    def method(self) -> str:
        return self.data["method"]

    @property
    def cost(self) -> str:
        return self.data["cost"]

    @property
    def objective(self) -> Optional[float]:
        return self.data.get("objective")

    @property
    def lower_bound(self) -> Optional[float]:
        return self.data.get("lower_bound")

    @property
    def upper_bound(self) -> Optional[float]:
        return self.data.get("upper_bound")

    @property
    def gap(self) -> Optional[float]:
        """upper_bound - lower_bound (0 for an optimum; None without a plan)."""
        lo, hi = self.lower_bound, self.upper_bound
        return None if lo is None or hi is None else hi - lo

    @property
    def tasks(self) -> List[Task]:
        return [Task._from_json(t) for t in self.data.get("tasks", [])]

    @property
    def totals(self) -> Dict[str, Optional[float]]:
        return dict(self.data.get("totals", {}))

    @property
    def greedy(self) -> Optional[Dict[str, Any]]:
        """Beside an optimum: the greedy preference's status, objective and the saving."""
        return self.data.get("greedy")

    @property
    def statistics(self) -> Dict[str, Any]:
        return dict(self.data.get("statistics", {}))

    @property
    def structure(self) -> Structure:
        """The truss the plan embeds."""
        return Structure.from_json(json.dumps(self.data["truss"]), f"{self._source}: truss")

    def task_records(self) -> List[Dict[str, Any]]:
        """One flat row per task (piece, role, direction, pose, each term's cost), for
        ``pandas.DataFrame``."""
        rows = []
        for t in self.tasks:
            row: Dict[str, Any] = {
                "step": t.step,
                "piece": t.piece,
                "action": t.action,
                "role": t.role,
                "direction": t.direction,
                "turntable_deg": t.turntable_deg,
                "carriage_m": t.carriage_m,
                "base_m": t.base_m,
            }
            row.update(t.costs)
            rows.append(row)
        return rows

    def __len__(self) -> int:
        return len(self.data.get("tasks", []))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Plan) and other._text == self._text

    def __hash__(self) -> int:
        return hash(self._text)

    def __repr__(self) -> str:
        return (
            f"<trussplan.Plan {self.status} {self.method} {self.cost}={self.objective!r}, "
            f"{len(self)} tasks>"
        )


def _plan_outcome(outcome: Dict[str, Any], what: str) -> Plan:
    """The Plan of a planning run, or the exception its status calls for."""
    result = Plan(outcome["text"])
    _raise_if_stopped(outcome, what, result)
    if result.status == "infeasible":
        raise Infeasible(f"{what}: no complete assembly exists", result)
    if result.status == "dead end":
        raise DeadEnd(f"{what}: greedy walked into a dead end", result)
    return result


def plan(
    structure: Structure,
    cost: str = "rotation",
    method: str = "auto",
    first: Optional[str] = None,
    facility: Optional[PathLike] = None,
    time_limit: Optional[float] = None,
    max_memory: Union[int, str, None] = None,
    threads: Optional[int] = None,
    progress: Optional[ProgressCallback] = None,
) -> Plan:
    """The minimum-cost assembly plan, as ``trussplan plan``.

    `cost` is a term or a weighted sum ("rotation", "1*rotation+0.5*time"); `method` "auto",
    "dp", "astar" or "greedy"; `first` the first piece ("1,1:P8"); `facility` a facility file.
    Raises Infeasible, DeadEnd (greedy), OutOfTime, OutOfMemoryBudget or Interrupted, each
    carrying the plan so far (an incomplete plan keeps its proven bounds) as ``partial``.
    """
    outcome = _native_call(
        _native.plan,
        structure._native,
        cost,
        method,
        first,
        _path(facility),
        _settings(time_limit, max_memory, threads, progress),
    )
    return _plan_outcome(outcome, "plan")


def disassemble(
    structure: Structure,
    cost: str = "rotation",
    fixture: Optional[str] = None,
    facility: Optional[PathLike] = None,
    time_limit: Optional[float] = None,
    max_memory: Union[int, str, None] = None,
    threads: Optional[int] = None,
    progress: Optional[ProgressCallback] = None,
) -> Plan:
    """The minimum-cost removal of every piece, the fixture last, as ``trussplan disassemble``."""
    outcome = _native_call(
        _native.disassemble,
        structure._native,
        cost,
        fixture,
        _path(facility),
        _settings(time_limit, max_memory, threads, progress),
    )
    return _plan_outcome(outcome, "disassemble")


def repair(
    structure: Structure,
    strut: Union[int, str],
    cost: str = "rotation",
    fixture: Optional[str] = None,
    facility: Optional[PathLike] = None,
    time_limit: Optional[float] = None,
    max_memory: Union[int, str, None] = None,
    threads: Optional[int] = None,
    progress: Optional[ProgressCallback] = None,
) -> Plan:
    """The minimum-cost repair of a faulty `strut` (its id, or its nodes' cells "0,0-2,0"), as
    ``trussplan repair``; ``plan.data["phases"]`` and ``["teardown"]`` say what it costs and
    saves."""
    outcome = _native_call(
        _native.repair,
        structure._native,
        str(strut),
        cost,
        fixture,
        _path(facility),
        _settings(time_limit, max_memory, threads, progress),
    )
    return _plan_outcome(outcome, "repair")


def resume(
    structure: Optional[Structure] = None,
    installed: Optional[Sequence[str]] = None,
    state: Optional[PathLike] = None,
    plan: Optional[Plan] = None,
    steps: Optional[int] = None,
    cost: Optional[str] = None,
    fixture: Optional[str] = None,
    facility: Optional[PathLike] = None,
    time_limit: Optional[float] = None,
    max_memory: Union[int, str, None] = None,
    threads: Optional[int] = None,
    progress: Optional[ProgressCallback] = None,
) -> Plan:
    """The minimum-cost completion of a partial structure, as ``trussplan resume``: of
    `structure` with the `installed` pieces (["1,1:P8", "0,0:T"]) or a `state` file, or of the
    first `steps` tasks of `plan` (its truss, facility and cost unless given). A dead end first
    loses its cheapest pieces."""
    if plan is not None and structure is not None:
        raise ValueError("give structure= with installed= or state=, or plan= (its own truss)")
    if plan is None and structure is None:
        raise ValueError("give structure= with installed= or state=, or plan=")
    outcome = _native_call(
        _native.resume,
        None if structure is None else structure._native,
        list(installed or []),
        _path(state),
        None if plan is None else plan.to_json(),
        "<plan>" if plan is None else plan.source,
        steps,
        cost,
        fixture,
        _path(facility),
        _settings(time_limit, max_memory, threads, progress),
    )
    return _plan_outcome(outcome, "resume")


# --- Checking --------------------------------------------------------------------------------


@dataclass(frozen=True)
class Verdict:
    """A valid plan's replay: where it ends ("complete", "partial", "dead-end"), every term's
    total and the objective recomputed from the plan alone, and the steps whose state is a
    mechanism."""

    ends: str
    totals: Dict[str, Optional[float]]
    objective: Optional[float]
    mechanism_steps: Tuple[int, ...]
    data: Dict[str, Any] = field(repr=False, compare=False, default_factory=dict)


def check(plan: Union[Plan, PathLike]) -> Verdict:
    """Replays `plan` (a Plan or a plan file), as ``trussplan check``: every precondition and every
    recorded number. Raises InvalidPlan naming the step on the first violation."""
    if isinstance(plan, Plan):
        text, source = plan.to_json(), plan.source
    else:
        loaded = Plan.load(plan)
        text, source = loaded.to_json(), loaded.source
    verdict = json.loads(_native.check(text, source)["text"])
    violation = verdict["violation"]
    if violation is not None:
        raise InvalidPlan(
            f"{source}: {violation['message']}",
            violation["step"],
            violation["piece"],
            violation["item"],
            violation["problem"],
        )
    return Verdict(
        ends=verdict["ends"],
        totals=dict(verdict["totals"]),
        objective=verdict["objective"],
        mechanism_steps=tuple(verdict["mechanism_steps"]),
        data=verdict,
    )


# --- Enumeration -----------------------------------------------------------------------------


@dataclass(frozen=True)
class CanonicalStates:
    """How an enumeration past two state words stored its states: one per orbit under the
    ``symmetries`` (the group's order) of the truss, ``states_stored`` of them in all."""

    symmetries: int
    states_stored: int


@dataclass(frozen=True)
class Enumeration:
    """What ``trussplan enumerate`` counts. Per layer (tasks done) as NumPy arrays, for the layers
    the forward pass finished: ``reachable``, ``edges``, ``alive``, ``dead_ends``. Totals as
    Python ints, ``complete_sequences`` exact however big; a count a stopped run did not make is
    None, never 0. ``completable_by_layer``: the backward pass's counts (None where it did not
    reach); ``alive_by_layer``: the alive states per layer, as the alive pass counted them (None
    where it did not reach). Past two state words no forward pass runs (the per-layer arrays are
    empty, the reachable counts None) and ``canonical`` says how the states were stored (a
    ``CanonicalStates``; None up to two words). ``stopped_in``: the pass a budget stopped (None
    when complete). ``data`` is the command's JSON."""

    structure: str
    tasks: int
    first_piece: Optional[str]
    status: str
    stopped_in: Optional[str]
    reachable: np.ndarray
    edges: np.ndarray
    alive: np.ndarray
    dead_ends: np.ndarray
    completable_by_layer: Tuple[Optional[int], ...]
    alive_by_layer: Tuple[Optional[int], ...]
    canonical: Optional[CanonicalStates]
    reachable_states: Optional[int]
    total_edges: Optional[int]
    alive_states: Optional[int]
    alive_edges: Optional[int]
    dead_end_count: Optional[int]
    dead_end_fraction: Optional[float]
    complete_sequences: Optional[int]
    seconds: Dict[str, float]
    data: Dict[str, Any] = field(repr=False, compare=False, default_factory=dict)

    @classmethod
    def _from_json(cls, data: Dict[str, Any]) -> "Enumeration":
        import numpy as np

        layers = data["layers"]

        def column(name: str) -> np.ndarray:
            return np.array([layer[name] for layer in layers], dtype=np.int64)

        sequences = data["complete_sequences"]
        canonical = data["canonical"]
        return cls(
            structure=data["structure"],
            tasks=data["tasks"],
            first_piece=data["first_piece"],
            status=data["status"],
            stopped_in=data.get("stopped_in"),
            reachable=column("reachable"),
            edges=column("edges"),
            alive=column("alive"),
            dead_ends=column("dead_ends"),
            completable_by_layer=tuple(data["completable_by_layer"]),
            alive_by_layer=tuple(data["alive_by_layer"]),
            canonical=None if canonical is None else CanonicalStates(
                symmetries=canonical["symmetries"], states_stored=canonical["states_stored"]
            ),
            reachable_states=data["reachable_states"],
            total_edges=data["edges"],
            alive_states=data["alive_states"],
            alive_edges=data["alive_edges"],
            dead_end_count=data["dead_ends"],
            dead_end_fraction=data["dead_end_fraction"],
            complete_sequences=None if sequences is None else int(sequences),
            seconds=dict(data["seconds"]),
            data=data,
        )


def enumerate(
    structure: Structure,
    first: Optional[str] = None,
    time_limit: Optional[float] = None,
    max_memory: Union[int, str, None] = None,
    threads: Optional[int] = None,
    progress: Optional[ProgressCallback] = None,
    reachable: bool = False,
) -> Enumeration:
    """Every assembly state reachable from the empty one (or through the `first` piece), layer by
    layer, as ``trussplan enumerate``; past two state words the reachable states are counted only
    with `reachable` (``--reachable``). A budget or Ctrl-C raises with the counts made so far."""
    outcome = _native_call(
        _native.enumerate,
        structure._native,
        first,
        reachable,
        _settings(time_limit, max_memory, threads, progress),
    )
    result = Enumeration._from_json(json.loads(outcome["text"]))
    _raise_if_stopped(outcome, "enumerate", result)
    return result


# --- Scoring ---------------------------------------------------------------------------------


def _score_row(candidate: Dict[str, Any]) -> Dict[str, Any]:
    """A candidate of ``score --json`` as a flat row, the CSV's columns, with Python values."""
    row: Dict[str, Any] = {}
    for key, value in candidate.items():
        if key == "optimum":
            row.update({"optimum_" + term: optimum for term, optimum in value.items()})
        else:
            row[key] = value
    if row.get("complete_sequences") is not None:
        row["complete_sequences"] = int(row["complete_sequences"])
    return row


def score(
    candidates: Union[str, Sequence[Union[str, PathLike]]],
    terms: Union[str, Iterable[str]] = ("rotation", "translation", "time", "energy"),
    dead_ends: bool = True,
    large_face: str = "top",
    facility: Optional[PathLike] = None,
    candidate_time_limit: float = 60.0,
    candidate_max_memory: Union[int, str, None] = None,
    time_limit: Optional[float] = None,
    max_memory: Union[int, str, None] = None,
    threads: Optional[int] = None,
    progress: Optional[ProgressCallback] = None,
) -> List[Dict[str, Any]]:
    """Scores candidate trusses for assemblability, as ``trussplan score``: truss files and
    generated families ("hexagon:2", "trimmed:2:0-6", "strip:2-3x4-8", "triangle:3-5",
    "random:2:10-20:1-5"). One row per candidate with the CSV's columns (docs/scoring.md), ready
    for ``pandas.DataFrame(rows)``; a candidate over its own budget says so in its ``status`` and
    the batch goes on. The batch's `time_limit` or Ctrl-C raise with the rows so far."""
    specs = [candidates] if isinstance(candidates, str) else [os.fspath(c) for c in candidates]
    outcome = _native_call(
        _native.score,
        specs,
        _term_list(terms),
        dead_ends,
        large_face,
        _path(facility),
        float(candidate_time_limit),
        None if candidate_max_memory is None else str(candidate_max_memory),
        _settings(time_limit, max_memory, threads, progress),
    )
    rows = [_score_row(c) for c in json.loads(outcome["text"])["candidates"]]
    _raise_if_stopped(outcome, "score", rows)
    return rows


# --- Comparing terms -------------------------------------------------------------------------


@dataclass(frozen=True)
class ParetoPoint:
    """A point of the Pareto front: the two terms' totals, every term's total, and its plan.
    ``pareto_optimal``: proven so (always, on the exact front; past 64 state bits the front's
    supported points are searched for, and a point from a search that stopped is not proven)."""

    first: float
    second: float
    totals: Dict[str, Optional[float]]
    plan: Plan
    pareto_optimal: bool = True


@dataclass(frozen=True)
class Comparison:
    """What ``trussplan compare`` finds. ``matrix[row][column]``: the total under the column term
    of the optimal plan of the row term (``relative``: divided by the column term's optimum);
    ``pandas.DataFrame(c.matrix).T`` has the plans as rows. ``plans``: each term's optimal plan.
    ``pareto``: the two terms; ``front``: the Pareto front by increasing first term, exact up
    to 64 state bits, past them its supported points (``data["pareto"]["method"]`` says which).
    ``table`` is the command's text, ``data`` its JSON."""

    status: str
    terms: Tuple[str, ...]
    matrix: Dict[str, Dict[str, Optional[float]]]
    relative: Dict[str, Dict[str, Optional[float]]]
    plans: Dict[str, Plan]
    pareto: Tuple[str, str]
    front: Tuple[ParetoPoint, ...]
    table: str = field(repr=False)
    data: Dict[str, Any] = field(repr=False, compare=False, default_factory=dict)


def compare(
    structure: Structure,
    terms: Union[str, Iterable[str]] = ("rotation", "translation", "time", "energy"),
    pareto: Union[str, Tuple[str, str]] = ("rotation", "translation"),
    first: Optional[str] = None,
    facility: Optional[PathLike] = None,
    time_limit: Optional[float] = None,
    max_memory: Union[int, str, None] = None,
    threads: Optional[int] = None,
    progress: Optional[ProgressCallback] = None,
) -> Comparison:
    """The optimal plan under each term and its cost under every term, and the Pareto front of
    the two `pareto` terms with the plan behind each point, as ``trussplan compare``: exact up to
    64 state bits, past them its supported points (each point says whether it is proven
    Pareto-optimal)."""
    outcome = _native_call(
        _native.compare,
        structure._native,
        _term_list(terms),
        _term_list(pareto),
        first,
        _path(facility),
        _settings(time_limit, max_memory, threads, progress),
    )
    if outcome["infeasible"]:
        raise Infeasible("compare: no complete assembly exists")
    data = json.loads(outcome["text"]) if outcome["text"] != "null" else {}
    files = dict(outcome["plan_files"])
    matrix: Dict[str, Dict[str, Optional[float]]] = {}
    relative: Dict[str, Dict[str, Optional[float]]] = {}
    plans: Dict[str, Plan] = {}
    for row in data.get("plans", []):
        term = row["optimised"]
        matrix[term] = dict(row["totals"])
        relative[term] = dict(row["relative_to_optimum"])
        plans[term] = Plan(files[f"min-{term}.json"])
    pj = data.get("pareto", {})
    pair = tuple(pj.get("terms", (_term_list(pareto).split(",")))[:2])
    front = tuple(
        ParetoPoint(
            first=p[pair[0]],
            second=p[pair[1]],
            totals=dict(p["totals"]),
            plan=Plan(files[f"pareto-{k + 1:03}.json"]),
            pareto_optimal=bool(p.get("pareto_optimal", True)),
        )
        for k, p in builtins.enumerate(pj.get("points", []))
    )
    result = Comparison(
        status=data.get("status", outcome["run_status"]),
        terms=tuple(matrix),
        matrix=matrix,
        relative=relative,
        plans=plans,
        pareto=pair,  # type: ignore[arg-type]
        front=front,
        table=outcome["table"],
        data=data,
    )
    _raise_if_stopped(outcome, "compare", result)
    return result


def rule_kernel() -> str:
    """The rule kernel this processor runs ("baseline", "avx2" or "avx512")."""
    return _native.rule_kernel()
