"""The worked study of docs/python.md runs and makes its DataFrame and its chart; the package is
typed and installs."""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

import trussplan

PYTHON = Path(__file__).resolve().parents[1]


def test_the_study_scores_the_trimmed_hexagons_and_plots_the_front(tmp_path, data):
    # The study as docs/python.md runs it, on a smaller family and truss to keep the suite quick:
    # the 2-ring hexagon with 2 to 6 corners trimmed, the front of the 1-ring hexagon.
    script = PYTHON / "examples" / "study.py"
    done = subprocess.run(
        [sys.executable, str(script), "--out", str(tmp_path), "--family", "trimmed:2:2-6",
         "--terms", "rotation,translation", "--truss", str(data / "hexagon-1.json")],
        capture_output=True, text=True, timeout=300, check=False, env=dict(os.environ),
    )
    assert done.returncode == 0, done.stderr
    scores = pd.read_csv(tmp_path / "scores.csv", index_col="candidate")
    assert list(scores.index) == [f"trimmed:2:{k}" for k in range(2, 7)]
    assert (scores["tasks"].diff().dropna() < 0).all()  # each corner takes units with it
    assert scores["score"].between(0, 1).all() and scores["dead_end_fraction"].notna().all()
    assert scores.loc["trimmed:2:6", "score"] == pytest.approx(0.5306, abs=1e-4)  # docs/scoring.md
    assert {"optimum_rotation_deg", "optimum_translation_m"} <= set(scores.columns)
    png = (tmp_path / "pareto.png").read_bytes()
    assert png.startswith(b"\x89PNG\r\n\x1a\n") and len(png) > 10_000
    fronts = sorted(tmp_path.glob("pareto-*.json"))
    assert len(fronts) == 3  # the 1-ring hexagon's front, as `trussplan compare` finds it
    for plan_file in fronts:
        assert trussplan.check(plan_file).ends == "complete"
    assert "3 Pareto-optimal plans" in done.stdout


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


def test_the_readmes_three_lines_run(capsys):
    readme = (PYTHON.parent / "README.md").read_text()
    section = readme[readme.index("## Python"):]
    code = section[section.index("```python\n") + 10 : section.index("```\n", section.index("```python"))]
    assert len(code.strip().splitlines()) == 3
    cwd = os.getcwd()
    os.chdir(PYTHON.parent)
    try:
        exec(compile(code, "README.md", "exec"), {})
    finally:
        os.chdir(cwd)
    assert capsys.readouterr().out.split() == ["240.0", "37"]
