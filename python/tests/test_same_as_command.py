"""The package gives what the command gives: the same optima, counts and plan files, byte for
byte, on the shipped trusses."""

from __future__ import annotations

import json
import pickle

import numpy as np
import pandas as pd
import pytest

import trussplan

# Fields of the command's JSON that measure the run (time, memory), not the truss.
RUN_DEPENDENT = {"seconds", "peak_resident_bytes", "engine_peak_bytes", "memory_budget_bytes",
                 "peak_bytes", "memory_bytes", "threads"}


def without_run_fields(value):
    if isinstance(value, dict):
        return {k: without_run_fields(v) for k, v in value.items() if k not in RUN_DEPENDENT}
    if isinstance(value, list):
        return [without_run_fields(v) for v in value]
    return value


def test_info_is_the_commands(command, data):
    for truss in ("nasa-102.json", "hexagon-1.json", "strip-3x8.json"):
        cli = command(["info", str(data / truss), "--json"])
        assert cli.code == 0, cli.err
        assert trussplan.Structure.from_file(data / truss).info() == json.loads(cli.out)
    cli = command(["info", "--parallelogram", "3x5", "--large-face", "bottom", "--json"])
    assert trussplan.Structure.parallelogram(3, 5, large_face="bottom").info() == json.loads(cli.out)
    assert trussplan.Structure.hexagon(2).info()["tasks"] == 37
    nasa = trussplan.Structure.from_file(data / "nasa-102.json")
    assert pickle.loads(pickle.dumps(nasa)).info() == nasa.info()
    assert trussplan.Structure.from_nodes([(0, 0, "top"), (2, 0, "bottom"), (-1, 1, "bottom"),
                                           (-1, -1, "bottom")]).task_count == 1
    assert trussplan.Structure.triangle(4).info() == json.loads(command(["info", "--triangle", "4", "--json"]).out)


@pytest.mark.parametrize(
    "truss, options",
    [
        ("nasa-102.json", {"cost": "rotation"}),
        ("nasa-102.json", {"cost": "translation"}),
        ("hexagon-1.json", {"cost": "1*rotation+0.5*time", "method": "dp"}),
        ("nasa-102.json", {"cost": "rotation", "first": "1,1:P8"}),
        ("hexagon-1.json", {"cost": "energy", "method": "astar"}),
        ("rhombus-3x3.json", {"cost": "stability"}),
    ],
)
def test_plan_files_are_the_commands_bytes(command, data, tmp_path, truss, options):
    args = ["plan", str(data / truss), "-q", "-o", str(tmp_path / "cli.json")]
    for key, value in options.items():
        args += [f"--{key}", value]
    cli = command(args)
    assert cli.code == 0, cli.err
    expected = (tmp_path / "cli.json").read_bytes()
    plan = trussplan.plan(trussplan.Structure.from_file(data / truss), **options)
    assert plan.to_json().encode() == expected
    plan.save(tmp_path / "python.json")
    assert (tmp_path / "python.json").read_bytes() == expected
    assert trussplan.Plan.load(tmp_path / "python.json") == plan
    assert plan.status == "optimal" and plan.lower_bound == plan.upper_bound == plan.objective
    assert len(plan.tasks) == plan.structure.task_count


def test_the_nasa_optimum_and_its_records(data):
    plan = trussplan.plan(trussplan.Structure.from_file(data / "nasa-102.json"))
    assert plan.objective == 240.0 and len(plan) == 37
    assert plan.greedy["status"] == "dead end"
    first = plan.tasks[0]
    assert isinstance(first, trussplan.Task) and first.step == 1 and first.action == "install"
    assert sum(t.costs["rotation"] for t in plan.tasks) == plan.totals["rotation"] == 240.0
    frame = pd.DataFrame(plan.task_records())
    assert len(frame) == 37 and frame["rotation"].sum() == 240.0


@pytest.mark.parametrize("truss, first", [("rhombus-3x3.json", None), ("hexagon-1.json", "0,0:T"),
                                          ("strip-2x8.json", None), ("strip-3x8.json", None)])
def test_enumeration_counts_are_the_commands(command, data, truss, first):
    args = ["enumerate", str(data / truss), "--json", "-q"] + (["--first", first] if first else [])
    cli = command(args)
    assert cli.code == 0, cli.err
    expected = json.loads(cli.out)
    counted = trussplan.enumerate(trussplan.Structure.from_file(data / truss), first=first)
    assert without_run_fields(counted.data) == without_run_fields(expected)
    assert counted.complete_sequences == int(expected["complete_sequences"])
    assert isinstance(counted.complete_sequences, int)
    for name, key in (("reachable", "reachable"), ("alive", "alive"), ("dead_ends", "dead_ends")):
        column = getattr(counted, name)
        assert isinstance(column, np.ndarray) and column.dtype == np.int64
        assert column.tolist() == [layer[key] for layer in expected["layers"]]
    assert counted.reachable.sum() == counted.reachable_states
    if truss == "strip-3x8.json":
        # Its count passes 2^64: a Python int, every digit the command's.
        assert counted.complete_sequences > 2**64


def test_enumeration_layers_and_canonical_are_the_commands(command, data):
    # One state word: the direct passes, no canonical storage.
    cli = command(["enumerate", str(data / "nasa-102.json"), "--json", "-q"])
    assert cli.code == 0, cli.err
    expected = json.loads(cli.out)
    counted = trussplan.enumerate(trussplan.Structure.from_file(data / "nasa-102.json"))
    assert counted.alive_by_layer == tuple(expected["alive_by_layer"])
    assert counted.alive_by_layer == tuple(counted.alive.tolist())
    assert all(isinstance(n, int) for n in counted.alive_by_layer)
    assert sum(counted.alive_by_layer) == counted.alive_states
    assert len(counted.alive_by_layer) == len(counted.completable_by_layer) == counted.tasks + 1
    assert expected["canonical"] is None and counted.canonical is None
    assert "stopped_in" not in expected and counted.stopped_in is None
    # Stopped before the alive graph: every alive layer not counted, as past two words.
    with pytest.raises(trussplan.OutOfMemoryBudget) as full:
        trussplan.enumerate(trussplan.Structure.from_file(data / "nasa-102.json"), max_memory="1M")
    stopped = full.value.partial
    assert stopped.stopped_in == "the backward pass" and stopped.canonical is None
    assert stopped.alive_by_layer == (None,) * (stopped.tasks + 1)
    # Past two words (the 3-ring) a budget stops the backward pass: the canonical storage is
    # reported, and no alive layer, reachable state or sequence as counted.
    cli = command(["enumerate", "--hexagon", "3", "--max-memory", "1M", "--json", "-q"])
    expected = json.loads(cli.out)
    with pytest.raises(trussplan.OutOfMemoryBudget) as full:
        trussplan.enumerate(trussplan.Structure.hexagon(3), max_memory="1M")
    stopped = full.value.partial
    assert stopped.stopped_in == expected["stopped_in"] == "the backward pass"
    # Where a memory budget stops depends on the process: the layers stored may differ.
    assert isinstance(stopped.canonical, trussplan.CanonicalStates)
    assert stopped.canonical.symmetries == expected["canonical"]["symmetries"] == 6
    assert isinstance(stopped.canonical.states_stored, int) and stopped.canonical.states_stored >= 1
    assert stopped.alive_by_layer == tuple(expected["alive_by_layer"])
    assert len(stopped.alive_by_layer) == stopped.tasks + 1
    assert all(n is None for n in stopped.alive_by_layer)
    assert stopped.completable_by_layer[-1] == 1 and stopped.completable_by_layer[0] is None
    assert stopped.reachable.size == 0 and stopped.reachable_states is None
    assert stopped.alive_states is None and stopped.complete_sequences is None


def test_scores_are_the_commands(command, data, tmp_path):
    candidates = [str(data / "hexagon-1.json"), "trimmed:2:5-6", "strip:2x3-4"]
    cli = command(["score", *candidates, "--terms", "rotation,translation", "--json",
                   str(tmp_path / "scores.json"), "--csv", str(tmp_path / "scores.csv"), "-q"])
    assert cli.code == 0, cli.err
    rows = trussplan.score(candidates, terms=("rotation", "translation"))
    expected = json.loads((tmp_path / "scores.json").read_text())["candidates"]
    assert [r["candidate"] for r in rows] == [candidates[0], "trimmed:2:5", "trimmed:2:6",
                                              "strip:2x3", "strip:2x4"]
    frame = pd.DataFrame(rows)
    csv = pd.read_csv(tmp_path / "scores.csv")
    assert list(frame.columns) == list(csv.columns)
    for row, cli_row in zip(rows, expected):
        assert without_run_fields(row) == without_run_fields(trussplan._score_row(cli_row))
    assert frame["status"].tolist() == ["ok"] * 5
    assert frame.loc[0, "optimum_rotation_deg"] == trussplan.plan(
        trussplan.Structure.from_file(candidates[0])).objective


def test_comparison_and_pareto_plans_are_the_commands(command, data, tmp_path):
    truss = data / "hexagon-1.json"
    cli = command(["compare", str(truss), "--json", "-q", "--plans", str(tmp_path)])
    assert cli.code == 0, cli.err
    expected = json.loads(cli.out)
    comparison = trussplan.compare(trussplan.Structure.from_file(truss))
    assert without_run_fields(comparison.data) == without_run_fields(expected)
    assert comparison.pareto == ("rotation", "translation")
    assert len(comparison.front) == len(expected["pareto"]["points"]) > 1
    assert expected["pareto"]["method"] == "exact (bi-objective dynamic programming)"
    for k, point in enumerate(comparison.front, start=1):
        assert point.pareto_optimal  # the exact front's every point
        assert point.plan.to_json() == (tmp_path / f"pareto-{k:03}.json").read_text()
        assert trussplan.check(point.plan).totals["rotation"] == pytest.approx(point.first)
    for term, plan in comparison.plans.items():
        assert plan.to_json() == (tmp_path / f"min-{term}.json").read_text()
        assert comparison.matrix[term][term] == pytest.approx(plan.totals[term])
        assert comparison.relative[term][term] == 1.0
    assert set(pd.DataFrame(comparison.matrix).T.index) == set(comparison.terms)


def test_comparison_past_one_word_carries_the_supported_points():
    # The 3-ring (163 state bits): the front is its supported points, searched within the time
    # limit; stopped, the comparison comes with the exception, every point's plan checkable.
    with pytest.raises(trussplan.OutOfTime) as stopped:
        trussplan.compare(trussplan.Structure.hexagon(3), terms=("rotation",), time_limit=4)
    comparison = stopped.value.partial
    assert comparison.data["pareto"]["method"] == "supported points (A* on weighted sums)"
    assert comparison.data["pareto"]["status"] == "out of time"
    assert len(comparison.front) == len(comparison.data["pareto"]["points"]) >= 2
    assert comparison.front[0].first == 240.0  # the rotation optimum, proven by its row
    for point, raw in zip(comparison.front, comparison.data["pareto"]["points"]):
        assert point.pareto_optimal == raw["pareto_optimal"]
        assert trussplan.check(point.plan).totals["translation"] == pytest.approx(point.second)


def test_restructuring_plans_are_the_commands(command, data, tmp_path):
    truss = data / "hexagon-1.json"
    s = trussplan.Structure.from_file(truss)

    def cli_file(*args):
        out = tmp_path / "cli.json"
        done = command([*args, "-q", "-o", str(out)])
        assert done.code == 0, done.err
        return out.read_text()

    assert trussplan.disassemble(s, cost="translation").to_json() == cli_file(
        "disassemble", str(truss), "--cost", "translation")
    repaired = trussplan.repair(s, strut="0,0-2,0")
    assert repaired.to_json() == cli_file("repair", str(truss), "--strut", "0,0-2,0")
    assert repaired.data["phases"]["pieces_removed"] >= 1
    assert trussplan.repair(s, strut=3).to_json() == cli_file("repair", str(truss), "--strut", "3")
    resumed = trussplan.resume(s, installed=["-2,0:P12"], cost="time")
    assert resumed.to_json() == cli_file("resume", str(truss), "--installed=-2,0:P12", "--cost", "time")
    whole = trussplan.plan(s)
    whole.save(tmp_path / "whole.json")
    assert trussplan.resume(plan=trussplan.Plan.load(tmp_path / "whole.json"), steps=3).to_json() == cli_file(
        "resume", "--plan", str(tmp_path / "whole.json"), "--steps", "3")
    for p in (resumed, repaired):
        assert trussplan.check(p).ends == "complete"
