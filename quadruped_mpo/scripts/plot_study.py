#!/usr/bin/env python3
"""Figures and summary of train_move learning curves (headless: matplotlib's Agg backend).

    plot_study.py STUDY_DIR [--metric evaluation|episode] [--threshold R] [--marks G1,G2,...]
    plot_study.py RUN_DIR_OR_CSV [--output PNG]

A study directory (run_study.py's output: one subdirectory per run with learning_curve.csv and
settings.yaml) gives, in STUDY_DIR:
  returns.png        the paper's figure: a 2x2 grid (walk, run) x (batch 256, 512), return against
                     gradient steps, normal blue and augmented pink, thin lines per seed, thick mean;
  mirror_error.png   the policy mirror error E||mu(M s) - M mu(s)|| over training, same layout;
  righting.png       the righting rate of each evaluation block (the share of its back starts that
                     end upright), same layout (curves written before it was logged have none);
  summary.md         per panel and condition: mean and spread of the return at fixed gradient-step
                     marks, the normalised area under the curve, and the gradient steps the mean
                     curve needs to reach a return threshold, with the ratio augmented / normal.
A single run (a directory holding learning_curve.csv, or the CSV itself) gives learning_curve.png
beside it (or --output): episode and evaluation returns (and the upright starts' return) above,
the righting rate below, against gradient steps (--x environment_steps: against env steps).
"""

import argparse
import csv
import math
import os
import sys
import warnings

import matplotlib
import yaml

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLORS = {"normal": "#1f5fbf", "augmented": "#e0529c",  # blue, pink (the paper's)
          "mirror_loss": "#2a9d3f", "equivariant": "#e08a1e"}  # green, orange
CONDITIONS = tuple(COLORS)  # drawn and tabulated in this order, those a study has
CURVE = "learning_curve.csv"
SETTINGS = "settings.yaml"


def read_curve(path):
    """Columns of a learning-curve CSV as float arrays ("nan" for empty fields)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise ValueError("%s is empty" % path)
    header, body = rows[0], [r for r in rows[1:] if len(r) == len(rows[0])]
    columns = {name: np.array([float(r[i]) if r[i] != "" else math.nan for r in body]) for i, name in enumerate(header)}
    for needed in ("gradient_step", "episode_return", "evaluation_return"):
        if needed not in columns:
            raise ValueError("%s has no %s column (header: %s)" % (path, needed, ",".join(header)))
    return columns


def read_config(path):
    config = {}
    with open(path) as f:
        for line in f:
            if "=" in line:
                key, value = line.rstrip("\n").split("=", 1)
                config[key] = value
    return config


def run_key(run_dir):
    """(task, batch, condition, seed) of a run directory from its settings.yaml (the agent's fields at
    the top, the driver's under run:), or from the config.txt of a directory without one (the older
    runs kept under doc/); None without either."""
    path = os.path.join(run_dir, SETTINGS)
    if os.path.isfile(path):
        with open(path) as f:
            settings = yaml.safe_load(f) or {}
        run = settings.get("run") or {}
        return (str(run.get("task", "?")), int(settings.get("batch_size", 0)), str(settings.get("condition", "normal")),
                int(settings.get("seed", 0)))
    path = os.path.join(run_dir, "config.txt")
    if os.path.isfile(path):
        config = read_config(path)
        return (config.get("task", "?"), int(config.get("mpo.batch_size", "0")), config.get("condition", "normal"),
                int(config.get("mpo.seed", "0")))
    return None


def block_series(curve, column, x_column="gradient_step"):
    """(x, column) of the rows that close an evaluation block; empty for curves without the column
    (written before the fixed evaluation set)."""
    if column not in curve:
        return np.array([]), np.array([])
    y = curve[column]
    keep = ~np.isnan(y)
    return curve[x_column][keep], y[keep]


def righting(curve, x_column="gradient_step"):
    """(x, righting rate) of the evaluation blocks."""
    return block_series(curve, "righting_rate", x_column)


def points(curve, metric, x_column="gradient_step"):
    """(gradient steps, returns) of the chosen rows: evaluation rows (the episodes of one evaluation,
    at one gradient step, averaged), or training episodes."""
    y = curve["evaluation_return"] if metric == "evaluation" else curve["episode_return"]
    keep = ~np.isnan(y)
    x, y = curve[x_column][keep], y[keep]
    if metric != "evaluation" or len(x) == 0:
        return x, y
    steps = np.unique(x)
    return steps, np.array([y[x == s].mean() for s in steps])


def mean_curve(runs, grid):
    """Seeds' curves linearly interpolated on grid (within each run's range), then averaged."""
    values = []
    for x, y in runs:
        if len(x) == 0:
            continue
        v = np.interp(grid, x, y)
        v[(grid < x[0]) | (grid > x[-1])] = math.nan
        values.append(v)
    if not values:
        return np.full(len(grid), math.nan), np.full(len(grid), math.nan)
    values = np.array(values)
    # Grid points outside every run are NaN: numpy warns about their empty means.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return np.nanmean(values, axis=0), np.nanstd(values, axis=0)


def load_study(study_dir):
    """{(task, batch): {condition: [(seed, curve), ...]}} from the run subdirectories."""
    panels = {}
    for name in sorted(os.listdir(study_dir)):
        run_dir = os.path.join(study_dir, name)
        csv_path = os.path.join(run_dir, CURVE)
        settings = run_key(run_dir) if os.path.isfile(csv_path) else None
        if settings is None:
            continue
        task, batch, condition, seed = settings
        panels.setdefault((task, batch), {}).setdefault(condition, []).append((seed, read_curve(csv_path)))
    return panels


def panel_layout(panels):
    tasks = [t for t in ("walk", "run") if any(k[0] == t for k in panels)] or sorted({k[0] for k in panels})
    batches = sorted({k[1] for k in panels})
    return tasks, batches


def draw_grid(panels, series, ylabel, path, title, xlabel="gradient steps"):
    """One subplot per (task, batch); series(curve) -> (x, y) of one run."""
    tasks, batches = panel_layout(panels)
    fig, axes = plt.subplots(len(tasks), len(batches), figsize=(max(7.5, 5.5 * len(batches)), 4 * len(tasks)),
                             squeeze=False)
    for r, task in enumerate(tasks):
        for c, batch in enumerate(batches):
            ax = axes[r][c]
            for condition in CONDITIONS:
                runs = [series(curve) for _, curve in panels.get((task, batch), {}).get(condition, [])]
                runs = [(x, y) for x, y in runs if len(x)]
                if not runs:
                    continue
                for x, y in runs:
                    ax.plot(x, y, color=COLORS[condition], linewidth=0.7, alpha=0.35)
                grid = np.linspace(0, max(x[-1] for x, _ in runs), 200)
                mean, _ = mean_curve(runs, grid)
                ax.plot(grid, mean, color=COLORS[condition], linewidth=2.5,
                        label="%s (%d seeds)" % (condition, len(runs)))
            ax.set_title("%s, batch %d" % (task, batch))
            ax.set_xlabel(xlabel)
            ax.set_ylabel(ylabel)
            ax.grid(alpha=0.3)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(loc="best", fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def half_way_threshold(means):
    """Half-way from where the untrained policies stand (the first evaluation of the lowest mean
    curve) to the highest mean either condition reaches: half the peak alone is met before any
    learning when the start is already above it."""
    start = min(m[~np.isnan(m)][0] for m in means if np.any(~np.isnan(m)))
    peak = max(np.nanmax(m) for m in means if np.any(~np.isnan(m)))
    return start + 0.5 * (peak - start)


def steps_to_threshold(grid, mean, threshold):
    reached = np.nonzero(mean >= threshold)[0]
    return grid[reached[0]] if len(reached) else None


def summary(panels, metric, marks_arg, threshold_arg):
    """The markdown summary table."""
    lines = ["# Study summary", "",
             "Return = %s return; means over seeds with the standard deviation across seeds, each seed's "
             "curve linearly interpolated between its points. AUC = area under the mean curve over "
             "[0, the panel's common last gradient step], divided by that range (the mean return over "
             "training). Threshold: %s; steps = first gradient step at which the mean curve reaches it."
             % (metric, ("%g" % threshold_arg) if threshold_arg is not None
                else "half-way from the panel's starting mean return (its first evaluation, before learning) "
                     "to the highest mean return either condition reaches"), ""]
    tasks, batches = panel_layout(panels)
    for task in tasks:
        for batch in batches:
            conditions = panels.get((task, batch), {})
            runs = {c: [r for r in (points(curve, metric) for _, curve in conditions.get(c, [])) if len(r[0])]
                    for c in CONDITIONS}
            ends = [x[-1] for rs in runs.values() for x, _ in rs]
            if not ends:
                continue
            end = min(ends)
            marks = [float(m) for m in marks_arg.split(",")] if marks_arg else [end / 4, end / 2, end]
            grid = np.linspace(0, end, 400)
            means = {c: mean_curve(rs, grid)[0] for c, rs in runs.items() if rs}
            threshold = threshold_arg if threshold_arg is not None else half_way_threshold(means.values())
            lines += ["## %s, batch %d" % (task, batch), "",
                      "| condition | seeds | " + " | ".join("return at %d steps" % m for m in marks) +
                      " | AUC | steps to %.1f |" % threshold,
                      "|---|---|" + "---|" * (len(marks) + 2)]
            reach = {}
            for condition, rs in runs.items():
                if not rs:
                    continue
                cells = []
                for m in marks:
                    mean, std = mean_curve(rs, np.array([m]))
                    cells.append("%.1f ± %.1f" % (mean[0], std[0]) if not math.isnan(mean[0]) else "-")
                m = means[condition]
                valid = ~np.isnan(m)
                auc = np.trapz(m[valid], grid[valid]) / (grid[valid][-1] - grid[valid][0]) if valid.sum() > 1 else math.nan
                reach[condition] = steps_to_threshold(grid[valid], m[valid], threshold)
                lines.append("| %s | %d | %s | %.1f | %s |" % (condition, len(rs), " | ".join(cells), auc,
                                                            "%d" % reach[condition] if reach[condition] is not None
                                                            else "not reached"))
            if reach.get("normal") and reach.get("augmented") is not None:  # (normal > 0: a ratio)
                lines += ["", "Gradient steps to the threshold, augmented / normal: %.2f" %
                          (reach["augmented"] / reach["normal"])]
            elif "normal" in reach and "augmented" in reach:
                lines += ["", "Gradient steps to the threshold, augmented / normal: n/a (%s)" %
                          ", ".join("%s %s" % (c, "not reached" if v is None else "at %d" % v) for c, v in reach.items())]
            lines.append("")
    return "\n".join(lines) + "\n"


def plot_single(csv_path, output, x_column="gradient_step"):
    curve = read_curve(csv_path)
    fig, (ax, ax_right) = plt.subplots(2, 1, figsize=(7, 6.5), sharex=True, gridspec_kw={"height_ratios": [2.2, 1]})
    x, y = points(curve, "episode", x_column)
    ax.plot(x, y, ".", color="#777777", markersize=4, label="training episodes")
    x, y = points(curve, "evaluation", x_column)
    if len(x):
        ax.plot(x, y, "-o", color=COLORS["augmented"], linewidth=2, markersize=4, label="evaluation (mean policy)")
    x, y = block_series(curve, "upright_return", x_column)
    if len(x):
        ax.plot(x, y, "--", color=COLORS["normal"], linewidth=1.2, label="evaluation, upright starts")
    ax.set_ylabel("episode return")
    ax.set_title(os.path.basename(os.path.dirname(os.path.abspath(csv_path))))
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    x, y = righting(curve, x_column)
    ax_right.plot(x, y, "-o", color="#2a9d5c", linewidth=1.5, markersize=3)
    ax_right.set_ylim(-0.05, 1.05)
    ax_right.set_ylabel("righting rate")
    ax_right.set_xlabel(x_column.replace("_", " ").replace("step", "steps").replace("stepss", "steps"))
    ax_right.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(output, dpi=110)
    plt.close(fig)
    print("plot_study: wrote %s" % output)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("path", help="a study directory, a run directory or a learning_curve.csv")
    parser.add_argument("--metric", choices=("evaluation", "episode"), default="evaluation")
    parser.add_argument("--threshold", type=float, help="return threshold of the summary")
    parser.add_argument("--marks", help="gradient-step marks of the summary, comma separated")
    parser.add_argument("--output", help="single run: the PNG to write")
    parser.add_argument("--x", choices=("gradient_step", "environment_steps"), default="gradient_step",
                        help="single run: the horizontal axis")
    args = parser.parse_args(argv)

    path = args.path
    single = path if os.path.isfile(path) else os.path.join(path, CURVE)
    if os.path.isfile(single):
        plot_single(single, args.output or os.path.join(os.path.dirname(os.path.abspath(single)), "learning_curve.png"),
                    args.x)
        return 0
    if not os.path.isdir(path):
        print("plot_study: %s is neither a directory nor a CSV file" % path, file=sys.stderr)
        return 1
    panels = load_study(path)
    if not panels:
        print("plot_study: no runs (subdirectories with %s and %s) in %s" % (CURVE, SETTINGS, path), file=sys.stderr)
        return 1
    metric = args.metric
    # Without evaluation episodes fall back to the training returns.
    if metric == "evaluation" and not any(len(points(c, "evaluation")[0]) for p in panels.values()
                                          for rs in p.values() for _, c in rs):
        metric = "episode"
    draw_grid(panels, lambda c: points(c, metric), "%s return" % metric, os.path.join(path, "returns.png"),
              # Four conditions: a shorter title, so that it fits over a single panel.
              "Move: MPO normal (blue) vs. augmented with mirrored data (pink)"
              if set(c for p in panels.values() for c in p) <= {"normal", "augmented"}
              else "Move: normal (blue), augmented (pink),\nmirror_loss (green), equivariant (orange)")

    def mirror_series(curve):
        y = curve["policy_mirror_error"]
        keep = ~np.isnan(y) & np.isnan(curve["evaluation_return"])  # training rows: the batches' mean
        return curve["gradient_step"][keep], y[keep]

    draw_grid(panels, mirror_series, "policy mirror error", os.path.join(path, "mirror_error.png"),
              "Policy mirror error E||mu(M s) - M mu(s)|| on replay batches")
    draw_grid(panels, righting, "righting rate", os.path.join(path, "righting.png"),
              "Righting rate: the share of the evaluation set's back starts that end upright")
    # The same two against environment steps (the data a run has seen, whatever its replay ratio).
    if all("environment_steps" in c for p in panels.values() for rs in p.values() for _, c in rs):
        draw_grid(panels, lambda c: points(c, metric, "environment_steps"), "%s return" % metric,
                  os.path.join(path, "returns_env_steps.png"), "Move: return against environment steps",
                  "environment steps")
        draw_grid(panels, lambda c: righting(c, "environment_steps"), "righting rate",
                  os.path.join(path, "righting_env_steps.png"), "Righting rate against environment steps",
                  "environment steps")
    text = summary(panels, metric, args.marks, args.threshold)
    with open(os.path.join(path, "summary.md.tmp"), "w") as f:
        f.write(text)
    os.replace(os.path.join(path, "summary.md.tmp"), os.path.join(path, "summary.md"))
    print(text)
    print("plot_study: wrote %s, %s, %s and %s (and the env-step figures where the curves have env steps)" %
          tuple(os.path.join(path, n) for n in ("returns.png", "mirror_error.png", "righting.png", "summary.md")))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
