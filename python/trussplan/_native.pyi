# Types of the compiled module trussplan._native (python/native_module.cpp). The package
# (trussplan/__init__.py, annotated inline) is the API; this is what it calls. Results cross as
# the command's texts: plan files, the JSON of enumerate, score, compare and check.
from typing import Any, Callable, Dict, List, Optional, Tuple

Outcome = Dict[str, Any]  # run_status, interrupted, text, and per call: csv, table, plan_files...

class CommandFailure(Exception):
    """args: (message, exit code of the command)."""

class RunSettings:
    def __init__(
        self,
        time_limit: Optional[float] = None,
        max_memory: Optional[str] = None,
        threads: Optional[int] = None,
        progress: Optional[Callable[[str, int, int], Any]] = None,
    ) -> None: ...

class Structure:
    @staticmethod
    def from_file(path: str) -> Structure: ...
    @staticmethod
    def from_json(text: str, source: str) -> Structure: ...
    @staticmethod
    def hexagon(rings: int, large_face: str) -> Structure: ...
    @staticmethod
    def parallelogram(width: int, length: int, large_face: str) -> Structure: ...
    @staticmethod
    def triangle(side: int, large_face: str) -> Structure: ...
    @staticmethod
    def from_nodes(nodes: List[Tuple[int, int, str]], name: str, notes: str) -> Structure: ...
    @property
    def name(self) -> str: ...
    @property
    def task_count(self) -> int: ...
    def info_json(self) -> str: ...
    def truss_json(self) -> str: ...

def plan(
    structure: Structure,
    cost: str,
    method: str,
    first: Optional[str],
    facility: Optional[str],
    settings: RunSettings,
) -> Outcome: ...
def enumerate(structure: Structure, first: Optional[str], settings: RunSettings) -> Outcome: ...
def check(text: str, source: str) -> Outcome: ...
def score(
    candidates: List[str],
    terms: str,
    dead_ends: bool,
    large_face: str,
    facility: Optional[str],
    candidate_time_limit: float,
    candidate_max_memory: Optional[str],
    settings: RunSettings,
) -> Outcome: ...
def compare(
    structure: Structure,
    terms: str,
    pareto: str,
    first: Optional[str],
    facility: Optional[str],
    settings: RunSettings,
) -> Outcome: ...
def disassemble(
    structure: Structure,
    cost: str,
    fixture: Optional[str],
    facility: Optional[str],
    settings: RunSettings,
) -> Outcome: ...
def repair(
    structure: Structure,
    strut: str,
    cost: str,
    fixture: Optional[str],
    facility: Optional[str],
    settings: RunSettings,
) -> Outcome: ...
def resume(
    structure: Optional[Structure],
    installed: List[str],
    state: Optional[str],
    plan_text: Optional[str],
    plan_source: str,
    steps: Optional[int],
    cost: Optional[str],
    fixture: Optional[str],
    facility: Optional[str],
    settings: RunSettings,
) -> Outcome: ...
def read_plan(text: str, source: str) -> None: ...
def write_file(path: str, text: str) -> None: ...
def rule_kernel() -> str: ...
def cost_units() -> Dict[str, str]: ...
