"""What every test of the package shares: the shipped data and the command to compare with.

ctest runs these with PYTHONPATH at build/python (the built package), TRUSSPLAN_EXE the command
and TRUSSPLAN_DATA_DIR the repository's data/ (python/CMakeLists.txt)."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path
from typing import List

import pytest

REPOSITORY = Path(__file__).resolve().parents[2]
DATA = Path(os.environ.get("TRUSSPLAN_DATA_DIR", REPOSITORY / "data"))
EXE = os.environ.get("TRUSSPLAN_EXE", str(REPOSITORY / "build" / "trussplan"))


class Command:
    """Runs `trussplan ARGS` and keeps what it printed."""

    def __init__(self, args: List[str], cwd: Path | None = None) -> None:
        done = subprocess.run(
            [EXE, *args], capture_output=True, text=True, cwd=cwd, timeout=120, check=False
        )
        self.code = done.returncode
        self.out = done.stdout
        self.err = done.stderr

    @property
    def error(self) -> str:
        """The one-line message of `trussplan: error: MESSAGE`."""
        lines = self.err.strip().splitlines()
        assert len(lines) == 1, self.err
        prefix = "trussplan: error: "
        assert lines[0].startswith(prefix), self.err
        return lines[0][len(prefix) :]


@pytest.fixture
def command():
    return Command


@pytest.fixture
def data() -> Path:
    return DATA
