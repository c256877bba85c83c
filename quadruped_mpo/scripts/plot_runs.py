#!/usr/bin/env python3
"""Runs side by side: evaluation return and righting rate against environment steps, a line per
label (the mean over its seeds, thin lines per seed), and a markdown table at chosen marks.

    plot_runs.py --output DIR LABEL=RUN_DIR[,RUN_DIR...] [LABEL=...] [--marks 100000,300000]

Each RUN_DIR holds a train_move (or learner node) learning_curve.csv written with the fixed
evaluation set (its blocks' evaluation_mean_return, righting_rate and upright_return columns).
Writes DIR/returns.png, DIR/righting.png, DIR/back_starts.png (the back starts' mean return and
mean torso_upright at their end, per block: how far off its back the policy gets) and DIR/table.md
(also printed).
"""

import argparse
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_study import CURVE, read_curve  # noqa: E402

# EvaluationBlock::kBackStartUpright (training_statistics.h).
BACK_START_UPRIGHT = 0.5
COLUMNS = (("evaluation_mean_return", "evaluation return"), ("righting_rate", "righting rate"),
           ("upright_return", "upright-start return"))


def blocks(curve, column):
    """(environment steps, value) of the rows that close an evaluation block."""
    if column not in curve:
        raise ValueError("the curve has no %s column: written before the fixed evaluation set?" % column)
    y = curve[column]
    keep = ~np.isnan(curve["evaluation_mean_return"])
    return curve["environment_steps"][keep], y[keep]


def back_starts(curve, block_size):
    """(environment steps, mean return, mean end upright) of each block's back starts."""
    evaluation = ~np.isnan(curve["evaluation_return"])
    start, end = curve["start_upright"][evaluation], curve["end_upright"][evaluation]
    returns, steps = curve["evaluation_return"][evaluation], curve["environment_steps"][evaluation]
    xs, rs, us = [], [], []
    for i in range(0, len(returns) - block_size + 1, block_size):
        back = start[i:i + block_size] < BACK_START_UPRIGHT
        if back.any():
            xs.append(steps[i + block_size - 1])
            rs.append(returns[i:i + block_size][back].mean())
            us.append(end[i:i + block_size][back].mean())
    return np.array(xs), np.array(rs), np.array(us)


def block_size(curve):
    """Episodes per evaluation block: evaluation rows up to the first that closes a block."""
    closing = np.nonzero(~np.isnan(curve["evaluation_mean_return"]))[0]
    evaluation = np.nonzero(~np.isnan(curve["evaluation_return"]))[0]
    return int(np.sum(evaluation <= closing[0])) if len(closing) else 0


def at(x, y, mark):
    """The value of the last block at or before mark (NaN when the run never got there)."""
    if len(x) == 0 or x[-1] < mark * 0.98:
        return math.nan
    return y[np.nonzero(x <= mark * 1.02)[0][-1]]


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="+", help="LABEL=RUN_DIR[,RUN_DIR...]")
    parser.add_argument("--output", required=True, help="directory of the figures and the table")
    parser.add_argument("--marks", default="100000,200000,300000", help="environment-step marks of the table")
    args = parser.parse_args(argv)
    groups = []
    for spec in args.runs:
        if "=" not in spec:
            print("plot_runs: '%s' is not LABEL=RUN_DIR[,RUN_DIR...]" % spec, file=sys.stderr)
            return 2
        label, dirs = spec.split("=", 1)
        try:
            curves = [read_curve(os.path.join(d, CURVE)) for d in dirs.split(",")]
        except (OSError, ValueError) as e:
            print("plot_runs: %s: %s" % (label, e), file=sys.stderr)
            return 1
        groups.append((label, curves))
    marks = [float(m) for m in args.marks.split(",")]
    os.makedirs(args.output, exist_ok=True)

    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for column, name in COLUMNS[:2]:
        fig, ax = plt.subplots(figsize=(8, 4.8))
        for k, (label, curves) in enumerate(groups):
            color = colors[k % len(colors)]
            series = [blocks(c, column) for c in curves]
            for x, y in series:
                ax.plot(x, y, color=color, linewidth=0.7, alpha=0.35)
            end = min(x[-1] for x, _ in series if len(x))
            grid = np.linspace(0, end, 100)
            mean = np.mean([np.interp(grid, x, y) for x, y in series if len(x)], axis=0)
            ax.plot(grid, mean, color=color, linewidth=2.2, label="%s (%d seeds)" % (label, len(curves)))
        ax.set_xlabel("environment steps")
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
        ax.legend(loc="best", fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(args.output, "returns.png" if column == "evaluation_mean_return" else "righting.png"),
                    dpi=110)
        plt.close(fig)

    fig, (ax_return, ax_upright) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    for k, (label, curves) in enumerate(groups):
        color = colors[k % len(colors)]
        for j, c in enumerate(curves):
            x, r, u = back_starts(c, block_size(c))
            ax_return.plot(x, r, color=color, linewidth=1.2, label=label if j == 0 else None)
            ax_upright.plot(x, u, color=color, linewidth=1.2)
    ax_return.set_ylabel("back starts' return")
    ax_upright.set_ylabel("their torso_upright at the end")
    ax_upright.axhline(0.5, color="#999999", linewidth=0.8, linestyle="--")
    ax_upright.set_xlabel("environment steps")
    for ax in (ax_return, ax_upright):
        ax.grid(alpha=0.3)
    ax_return.legend(loc="best", fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(args.output, "back_starts.png"), dpi=110)
    plt.close(fig)

    header = "| run | seeds | " + " | ".join("%s at %dk" % (n, m / 1000) for m in marks for _, n in COLUMNS) + " |"
    lines = [header, "|---|---|" + "---|" * (len(marks) * len(COLUMNS))]
    for label, curves in groups:
        cells = []
        for m in marks:
            for column, _ in COLUMNS:
                values = [at(*blocks(c, column), m) for c in curves]
                values = [v for v in values if not math.isnan(v)]
                fmt = "%.2f" if column == "righting_rate" else "%.0f"
                cells.append(" / ".join(fmt % v for v in values) if values else "-")
        lines.append("| %s | %d | %s |" % (label, len(curves), " | ".join(cells)))
    text = "\n".join(lines) + "\n"
    with open(os.path.join(args.output, "table.md"), "w") as f:
        f.write(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
