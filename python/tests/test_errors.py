"""Bad inputs raise ValueError with the command's one-line message; an invalid plan, no plan and a
budget stop raise the package's named exceptions with what the run had."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import trussplan

BAD = Path(__file__).resolve().parents[2] / "tests" / "data" / "bad"


@pytest.mark.parametrize("bad", sorted(p.name for p in BAD.glob("*.json")))
def test_a_bad_truss_file_is_the_commands_message(command, bad):
    cli = command(["info", str(BAD / bad)])
    assert cli.code == 3
    with pytest.raises(ValueError) as raised:
        trussplan.Structure.from_file(BAD / bad)
    assert str(raised.value) == cli.error
    assert "\n" not in str(raised.value)


def test_bad_arguments_name_the_argument_and_the_problem(data):
    nasa = trussplan.Structure.from_file(data / "nasa-102.json")
    cases = [
        (lambda: trussplan.Structure.from_file(data / "no-such.json"), "no-such.json: "),
        (lambda: trussplan.Structure.hexagon(0), "hexagon(0): "),
        (lambda: trussplan.Structure.parallelogram(1, 1), "parallelogram(1, 1): "),
        (lambda: trussplan.Structure.hexagon(2, large_face="side"), 'large_face side: expected "top"'),
        (lambda: trussplan.Structure.from_nodes([(0, 0, "middle")]), "nodes[0].layer: "),
        (lambda: trussplan.Structure.from_nodes([(1, 0, "top")]), "nodes: "),
        (lambda: trussplan.plan(nasa, cost="rotaton"), 'cost: cost expression "rotaton": at 1: '),
        (lambda: trussplan.plan(nasa, method="best"), "method best: expected auto, dp, astar"),
        (lambda: trussplan.plan(nasa, first="9,9:T"), "first 9,9:T: "),
        (lambda: trussplan.plan(nasa, max_memory="lots"), "max_memory lots: not a size"),
        (lambda: trussplan.plan(nasa, time_limit=-1), "time_limit "),
        (lambda: trussplan.plan(nasa, facility=data / "hexagon-1.json"), "hexagon-1.json: "),
        (lambda: trussplan.score(["hexagn:2"]), 'candidate hexagn:2: no such file, and "hexagn"'),
        (lambda: trussplan.score(["trimmed:2:9"]), "candidate trimmed:2:9: "),
        (lambda: trussplan.score(["hexagon:1"], terms="speed"), 'terms speed: "speed" is not a cost term'),
        (lambda: trussplan.compare(nasa, pareto=("rotation",)), "pareto rotation: expected two"),
        (lambda: trussplan.repair(nasa, strut=999), "strut 999: no such strut"),
        (lambda: trussplan.resume(nasa), "give one of state=FILE"),
        (lambda: trussplan.resume(nasa, installed=["1,1:P8", "1,1:P8"]), "installed 1,1:P8: given twice"),
        (lambda: trussplan.Plan.load(data / "nasa-102.json"), "nasa-102.json: format: "),
    ]
    for call, start in cases:
        with pytest.raises(ValueError) as raised:
            call()
        assert str(raised.value).startswith(start) or start in str(raised.value), (start, raised.value)
        assert "\n" not in str(raised.value)


def test_an_unwritable_plan_file_is_an_os_error(data, tmp_path):
    plan = trussplan.plan(trussplan.Structure.from_file(data / "hexagon-1.json"))
    target = tmp_path / "no-such-folder" / "plan.json"
    with pytest.raises(OSError) as raised:
        plan.save(target)
    assert str(raised.value).startswith(f"{target}: cannot write: ")
    assert not target.parent.exists()


def test_the_first_pieces_message_is_the_commands(command, data):
    cli = command(["plan", str(data / "nasa-102.json"), "--first", "0,0:P8", "-q"])
    with pytest.raises(ValueError) as raised:
        trussplan.plan(trussplan.Structure.from_file(data / "nasa-102.json"), first="0,0:P8")
    # The command names its option (--first) and points to its help; the rest is the same.
    assert cli.error.replace("--first", "first").startswith(str(raised.value))


def test_an_invalid_plan_names_the_step_as_the_command_does(command, data, tmp_path):
    plan = trussplan.plan(trussplan.Structure.from_file(data / "hexagon-1.json"))
    record = plan.to_dict()
    record["tasks"][3]["costs"]["rotation"] += 60.0
    broken = tmp_path / "broken.json"
    broken.write_text(json.dumps(record, indent=2) + "\n")
    cli = command(["check", str(broken)])
    assert cli.code == 12
    with pytest.raises(trussplan.InvalidPlan) as raised:
        trussplan.check(broken)
    assert str(raised.value) == cli.error
    assert raised.value.step == 4 and raised.value.piece == plan.tasks[3].piece
    assert raised.value.exit_code == 12
    with pytest.raises(trussplan.InvalidPlan) as again:
        trussplan.check(trussplan.Plan(broken.read_text(), "mine"))
    assert str(again.value).startswith("mine: step 4 (")
    verdict = trussplan.check(plan)
    assert verdict.ends == "complete" and verdict.totals == pytest.approx(plan.totals)


def test_no_plan_raises_with_the_result(data):
    strip = trussplan.Structure.from_file(data / "strip-2x8.json")
    with pytest.raises(trussplan.Infeasible) as raised:
        trussplan.plan(strip)
    assert raised.value.partial.status == "infeasible" and len(raised.value.partial) == 0
    with pytest.raises(trussplan.Infeasible):
        trussplan.compare(strip)
    with pytest.raises(trussplan.Infeasible):
        trussplan.disassemble(strip)
    with pytest.raises(trussplan.DeadEnd) as dead:
        trussplan.plan(trussplan.Structure.from_file(data / "nasa-102.json"), method="greedy")
    assert dead.value.partial.status == "dead end" and len(dead.value.partial) > 0


def test_budgets_raise_with_the_partial_result():
    big = trussplan.Structure.hexagon(3)
    with pytest.raises(trussplan.OutOfTime) as late:
        trussplan.plan(big, cost="translation", time_limit=0.3)
    partial = late.value.partial
    assert isinstance(late.value, trussplan.Stopped) and late.value.exit_code == 21
    assert partial.status == "incomplete" and partial.lower_bound <= partial.upper_bound
    with pytest.raises(trussplan.OutOfMemoryBudget) as full:
        trussplan.enumerate(big, max_memory="1M")
    counted = full.value.partial
    assert counted.status == "out of memory budget" and counted.complete_sequences is None
    with pytest.raises(trussplan.OutOfTime) as batch:
        trussplan.score(["hexagon:3", "hexagon:1"], time_limit=0.3, threads=1)
    assert [row["status"] for row in batch.value.partial][1] == "not-started"
