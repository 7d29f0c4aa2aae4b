"""The worked study of docs/python.md runs and makes its DataFrame and its chart; the package is
typed and installs."""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import pandas as pd

import trussplan

PYTHON = Path(__file__).resolve().parents[1]


def test_the_study_scores_the_trimmed_hexagons_and_plots_the_front(tmp_path):
    script = PYTHON / "examples" / "study.py"
    done = subprocess.run(
        [sys.executable, str(script), "--out", str(tmp_path), "--terms", "rotation,translation"],
        capture_output=True, text=True, timeout=300, check=False, env=dict(os.environ),
    )
    assert done.returncode == 0, done.stderr
    scores = pd.read_csv(tmp_path / "scores.csv", index_col="candidate")
    assert list(scores.index) == [f"trimmed:2:{k}" for k in range(7)]
    assert scores.loc["trimmed:2:0", "tasks"] == 37  # untrimmed: the NASA truss's shape
    assert scores.loc["trimmed:2:0", "optimum_rotation_deg"] == 240.0
    assert scores["score"].between(0, 1).all()
    assert (scores["tasks"].diff().dropna() < 0).all()  # each corner takes units with it
    png = (tmp_path / "pareto.png").read_bytes()
    assert png.startswith(b"\x89PNG\r\n\x1a\n") and len(png) > 10_000
    fronts = sorted(tmp_path.glob("pareto-*.json"))
    assert len(fronts) > 1
    for plan_file in fronts:
        assert trussplan.check(plan_file).ends == "complete"


def test_every_public_name_is_documented_and_the_native_stub_matches():
    for name in trussplan.__all__:
        assert getattr(trussplan, name) is not None
        obj = getattr(trussplan, name)
        if callable(obj):
            assert obj.__doc__, name
    stub = ast.parse((PYTHON / "trussplan" / "_native.pyi").read_text())
    stubbed = {node.name for node in stub.body if isinstance(node, (ast.FunctionDef, ast.ClassDef))}
    native = {n for n in dir(trussplan._native) if not n.startswith("_")}
    assert stubbed == native
    assert (Path(trussplan.__file__).parent / "py.typed").exists()
