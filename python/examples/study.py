#!/usr/bin/env python3
"""A worked study with trussplan (docs/python.md): how assemblable is a hexagon as its corners are
trimmed, and what does the NASA truss's rotation cost in translation?

1. Scores the family trimmed:2:0-6 (the 2-ring hexagon, the NASA truss's shape, with 0 to 6
   adjacent corners trimmed) into a pandas DataFrame: tasks, complete sequences, dead-end
   fraction, the optimum of each term, and the score (the probability that random feasible choices
   complete the truss). Writes it as scores.csv.
2. Computes the exact Pareto front of rotation against translation of the NASA truss and plots it
   with matplotlib (points and staircase) to pareto.png; writes the plan behind each point.

    python3 python/examples/study.py --out study/

Every number comes from the engines of the trussplan command (the same as `trussplan score` and
`trussplan compare`).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

import trussplan  # noqa: E402

HERE = Path(__file__).resolve().parent
DEFAULT_TRUSS = HERE.parent.parent / "data" / "nasa-102.json"


def score_family(family: str, terms: list[str]) -> pd.DataFrame:
    """One row per candidate of `family`, indexed by the candidate."""
    rows = trussplan.score([family], terms=terms)
    frame = pd.DataFrame(rows).set_index("candidate")
    columns = ["tasks", "units", "assemblable", "complete_sequences", "dead_end_fraction", "score"]
    columns += [c for c in frame.columns if c.startswith("optimum_")]
    return frame[columns]


def plot_front(comparison: trussplan.Comparison, truss_name: str, png: Path) -> None:
    first, second = comparison.pareto
    xs = [p.first for p in comparison.front]
    ys = [p.second for p in comparison.front]
    figure, axes = plt.subplots(figsize=(6.4, 4.4), dpi=100)
    axes.step(xs, ys, where="post", color="0.6", linewidth=1, label="staircase")
    axes.plot(xs, ys, "o", color="tab:blue", label=f"{len(xs)} Pareto-optimal plans")
    for k, (x, y) in enumerate(zip(xs, ys), start=1):
        axes.annotate(str(k), (x, y), textcoords="offset points", xytext=(4, 4), fontsize=8)
    axes.set_xlabel(f"{first} ({trussplan.COST_UNITS[first]})")
    axes.set_ylabel(f"{second} ({trussplan.COST_UNITS[second]})")
    axes.set_title(f"Pareto front of {first} and {second}: {truss_name}")
    axes.legend()
    figure.tight_layout()
    figure.savefig(png)
    plt.close(figure)


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("study"), help="folder for the outputs")
    parser.add_argument("--family", default="trimmed:2:0-6", help="candidates to score")
    parser.add_argument(
        "--terms", default="rotation,translation,time,energy", help="terms whose optimum to score"
    )
    parser.add_argument("--truss", type=Path, default=DEFAULT_TRUSS, help="the truss of the front")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)

    scores = score_family(args.family, args.terms.split(","))
    scores.to_csv(args.out / "scores.csv")
    with pd.option_context("display.width", 160, "display.max_columns", 20):
        print(scores)

    truss = trussplan.Structure.from_file(args.truss)
    comparison = trussplan.compare(truss, terms=("rotation", "translation"))
    plot_front(comparison, truss.name, args.out / "pareto.png")
    for k, point in enumerate(comparison.front, start=1):
        point.plan.save(args.out / f"pareto-{k:03}.json")
    print(f"{len(comparison.front)} Pareto-optimal plans of {truss.name}:")
    for point in comparison.front:
        print(f"  rotation {point.first:g}, translation {point.second:.4f}")
    print(f"wrote {os.fspath(args.out / 'scores.csv')} and {os.fspath(args.out / 'pareto.png')}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
