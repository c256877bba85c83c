#!/usr/bin/env python3
"""Why a run rights itself or not, read off its learning curves: where the training episodes that
start on the robot's back end (on its back, its side, upright), when the first of them ends
upright, and the learner's duals and critic values over the same windows.

    righting_analysis.py --output DIR [--window 100000] LABEL=RUN_DIR [LABEL=RUN_DIR ...]

Each RUN_DIR holds a learning_curve.csv (train_move or the learner node) with start_upright and
end_upright columns. Writes DIR/righting_analysis.md (also printed) and DIR/righting_analysis.png.
A back start is a start with torso_upright below 0.5, as the evaluation counts it
(EvaluationBlock in training_statistics.h); an episode ends upright above 0.5, on its back below
-0.5, and on its side between the two.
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

BACK_START_UPRIGHT = 0.5  # EvaluationBlock::kBackStartUpright
RIGHTED_UPRIGHT = 0.5     # EvaluationBlock::kRightedUpright
DUALS = ("temperature", "alpha_mean", "alpha_stddev", "kl_stddev", "q_mean")


def training_back_starts(curve):
    """(env steps, end upright, return) of the training episodes that started on the back."""
    training = ~np.isnan(curve["episode_return"])
    back = training & (curve["start_upright"] < BACK_START_UPRIGHT)
    return curve["environment_steps"][back], curve["end_upright"][back], curve["episode_return"][back]


def first_righted(curve):
    """Env steps of the first training back start that ended upright (None: never)."""
    steps, end, _ = training_back_starts(curve)
    righted = steps[end > RIGHTED_UPRIGHT]
    return int(righted[0]) if len(righted) else None


def first_block_righting(curve, rate):
    """Env steps of the first evaluation block whose righting rate is at least rate (None: never)."""
    keep = ~np.isnan(curve["righting_rate"])
    hits = curve["environment_steps"][keep][curve["righting_rate"][keep] >= rate]
    return int(hits[0]) if len(hits) else None


def windows(curve, window):
    """Per window of env steps: back starts' share ending on back / side / upright, their mean
    return, and the training rows' mean of each dual."""
    steps, end, ret = training_back_starts(curve)
    last = int(np.nanmax(curve["environment_steps"]))
    rows = []
    for lo in range(0, last, window):
        hi = lo + window
        inside = (steps > lo) & (steps <= hi)
        n = int(inside.sum())
        e = end[inside]
        row = {"from": lo, "to": hi, "back_starts": n,
               "on_back": float(np.mean(e < -RIGHTED_UPRIGHT)) if n else math.nan,
               "on_side": float(np.mean(np.abs(e) <= RIGHTED_UPRIGHT)) if n else math.nan,
               "upright": float(np.mean(e > RIGHTED_UPRIGHT)) if n else math.nan,
               "back_return": float(np.mean(ret[inside])) if n else math.nan}
        training = (~np.isnan(curve["episode_return"]) & (curve["environment_steps"] > lo)
                    & (curve["environment_steps"] <= hi))
        for dual in DUALS:
            values = curve[dual][training] if dual in curve else np.array([])
            values = values[~np.isnan(values)]
            row[dual] = float(np.mean(values)) if len(values) else math.nan
        rows.append(row)
    return rows


def fmt(x, digits=2):
    if x is None:
        return "never"
    if isinstance(x, float) and math.isnan(x):
        return "-"
    if isinstance(x, float):
        return "%.*f" % (digits, x)
    return str(x)


def report(runs, window):
    lines = ["# Righting analysis", "",
             "Training episodes that start on the back (torso_upright < 0.5 at reset), by where they end;",
             "the learner's means over the same windows of env steps (window %d)." % window, "",
             "| run | first training back start ending upright | first evaluation block righting >= 0.5 "
             "| back starts ending upright, all | ending on the side, all |",
             "|---|---|---|---|---|"]
    for label, curve in runs:
        _, end, _ = training_back_starts(curve)
        lines.append("| %s | %s | %s | %d of %d | %d of %d |" % (
            label, fmt(first_righted(curve)), fmt(first_block_righting(curve, 0.5)),
            int((end > RIGHTED_UPRIGHT).sum()), len(end), int((np.abs(end) <= RIGHTED_UPRIGHT).sum()), len(end)))
    lines += ["", "Per window: share of back starts ending on back / side / upright, their mean return, "
              "and the mean temperature, alpha_mean, alpha_stddev, kl_stddev and q_mean of the training rows.", "",
              "| run | env steps | back starts | back / side / upright | back-start return | temperature "
              "| alpha_mean | alpha_stddev | kl_stddev | q_mean |",
              "|---|---|---|---|---|---|---|---|---|---|"]
    for label, curve in runs:
        for row in windows(curve, window):
            lines.append("| %s | %dk-%dk | %d | %s / %s / %s | %s | %s | %s | %s | %s | %s |" % (
                label, row["from"] // 1000, row["to"] // 1000, row["back_starts"], fmt(row["on_back"]),
                fmt(row["on_side"]), fmt(row["upright"]), fmt(row["back_return"], 0), fmt(row["temperature"], 3),
                fmt(row["alpha_mean"], 3), "%.3g" % row["alpha_stddev"], "%.3g" % row["kl_stddev"],
                fmt(row["q_mean"], 1)))
    return "\n".join(lines) + "\n"


def plot(runs, window, path):
    fig, axes = plt.subplots(2, 3, figsize=(15, 8))
    panels = (("upright", "back starts ending upright (share)"), ("on_side", "back starts ending on the side (share)"),
              ("temperature", "temperature"), ("alpha_stddev", "alpha_stddev"), ("q_mean", "q_mean"),
              ("back_return", "back-start return"))
    for ax, (key, title) in zip(axes.flat, panels):
        for label, curve in runs:
            rows = windows(curve, window)
            ax.plot([r["to"] for r in rows], [r[key] for r in rows], marker=".", label=label)
        ax.set_title(title)
        ax.set_xlabel("environment steps")
        if key == "alpha_stddev":
            ax.set_yscale("log")
    axes.flat[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--output", required=True, help="directory for righting_analysis.md and .png")
    parser.add_argument("--window", type=int, default=100000, help="env steps per window")
    parser.add_argument("runs", nargs="+", metavar="LABEL=RUN_DIR")
    args = parser.parse_args(argv)
    if args.window < 1:
        parser.error("--window must be >= 1, got %d" % args.window)
    runs = []
    for spec in args.runs:
        label, sep, path = spec.partition("=")
        if not sep or not label or not path:
            parser.error("a run is LABEL=RUN_DIR, got '%s'" % spec)
        curve_path = os.path.join(path, CURVE)
        if not os.path.isfile(curve_path):
            parser.error("%s: no %s" % (spec, CURVE))
        curve = read_curve(curve_path)
        for column in ("start_upright", "end_upright", "episode_return", "environment_steps", "righting_rate"):
            if column not in curve:
                parser.error("%s has no %s column" % (curve_path, column))
        runs.append((label, curve))
    os.makedirs(args.output, exist_ok=True)
    text = report(runs, args.window)
    with open(os.path.join(args.output, "righting_analysis.md"), "w") as f:
        f.write(text)
    plot(runs, args.window, os.path.join(args.output, "righting_analysis.png"))
    sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
