#!/usr/bin/env python3
"""The paired comparison of two conditions of a study (the paper's question: does the augmentation
help?), with intervals over seeds, written to STUDY_DIR/comparison.md.

    paired_study.py STUDY_DIR [--baseline normal] [--treatment augmented] [--marks G1,G2,...]
                    [--threshold R] [--righting-threshold 0.5] [--return-threshold 600]
                    [--interval 100000] [--resamples 10000] [--seed 0] [--output FILE]

Per panel (task, batch) and condition: the mean over seeds and its 95% bootstrap interval
(percentile, seeds resampled with replacement) of the evaluation return, the righting rate and the
upright starts' return at gradient-step marks (each seed's curve interpolated linearly between its
evaluations). Then, on the seeds both conditions ran (paired by seed: same start states, same
seed), the treatment-minus-baseline difference in normalised AUC (each seed's mean evaluation
return over [0, the panel's common last step]) with its bootstrap interval, and the smallest
difference this design would detect: (t_0.975 + t_0.8) * sd(differences) / sqrt(seeds), a
two-sided 5% test with 80% power. Last, the gradient steps each condition's mean curve needs to
reach a threshold (default: half-way from the panel's first evaluation to the best mean reached)
and their ratio.

Against environment steps, per seed: the steps to the first evaluation block whose righting rate
reaches --righting-threshold (0.5) and to the first whose mean return reaches --return-threshold
(600). A seed that never gets there is censored at its budget (its last evaluation's env steps) and
counted at the budget: the paired difference of these capped times is a restricted mean, which a
censored seed pulls toward zero (the table gives each arm's censored count, so a difference made
of censored seeds reads as such). Then the final return (mean of the last three blocks), the
righting rate at every --interval env steps (100,000), and for each paired measure its interval
and the smallest difference the design detects. Reads the curves plot_study.py reads; draws nothing.
"""

import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_study  # noqa: E402  (the study's readers: one definition of a curve's points)

# Student t quantiles for 1..30 degrees of freedom (two-sided 5%: 0.975; 80% power: 0.8), so that
# the script needs numpy only.
T975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145,
        2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048,
        2.045, 2.042]
T80 = [1.376, 1.061, 0.978, 0.941, 0.920, 0.906, 0.896, 0.889, 0.883, 0.879, 0.876, 0.873, 0.870, 0.868,
       0.866, 0.865, 0.863, 0.862, 0.861, 0.860, 0.859, 0.858, 0.858, 0.857, 0.856, 0.856, 0.855, 0.855,
       0.854, 0.854]


def t_quantiles(dof):
    i = min(max(dof, 1), 30) - 1
    return T975[i], T80[i]


def series(curve, metric):
    """(gradient steps, values) of one seed: evaluation return, righting rate or upright return."""
    if metric == "return":
        return plot_study.points(curve, "evaluation")
    return plot_study.block_series(curve, "righting_rate" if metric == "righting" else "upright_return")


def at(x, y, mark):
    return float(np.interp(mark, x, y)) if len(x) and x[0] <= mark <= x[-1] else math.nan


def auc(x, y, end):
    grid = np.linspace(0, end, 400)
    keep = (grid >= x[0]) & (grid <= x[-1])
    return float(np.trapz(np.interp(grid[keep], x, y), grid[keep]) / (grid[keep][-1] - grid[keep][0]))


def env_blocks(curve, column):
    """(env steps, value) of the evaluation blocks: righting_rate or evaluation_mean_return (none
    where the curve has no env steps)."""
    if "environment_steps" not in curve:
        return np.array([]), np.array([])
    x, y = plot_study.block_series(curve, column, "environment_steps")
    keep = ~np.isnan(x)
    return x[keep], y[keep]


def first_reach(curve, column, threshold):
    """(env steps of the first block at or above threshold, censored): censored runs give their budget."""
    x, y = env_blocks(curve, column)
    if len(x) == 0:
        return math.nan, True
    hits = np.nonzero(y >= threshold)[0]
    return (float(x[hits[0]]), False) if len(hits) else (float(x[-1]), True)


def final_return(curve, blocks=3):
    _, y = env_blocks(curve, "evaluation_mean_return")
    return float(np.mean(y[-blocks:])) if len(y) else math.nan


def paired_line(label, baseline, treatment, names, rng, resamples, digits, extra=""):
    """One table row: each arm's mean, the paired difference [interval], its sd and detectable size."""
    diffs = np.array(treatment) - np.array(baseline)
    mean, low, high = bootstrap(diffs, rng, resamples)
    sd = float(np.std(diffs, ddof=1)) if len(diffs) > 1 else math.nan
    t975, t80 = t_quantiles(len(diffs) - 1)
    mde = (t975 + t80) * sd / math.sqrt(len(diffs)) if len(diffs) > 1 else math.nan
    return "| %s | %.*f | %.*f | %.*f [%.*f, %.*f] | %.*f | %.*f |%s" % (
        label, digits, np.mean(baseline), digits, np.mean(treatment), digits, mean, digits, low, digits, high,
        digits, sd, digits, mde, extra)


def events_text(runs, names, paired, args, rng):
    """The env-step measures of one panel (see the module's text)."""
    lines = ["Against environment steps, %d paired seeds (%s, then %s):" % (len(paired), names[0], names[1]), "",
             "| measure | %s | %s | %s - %s [95%% bootstrap] | sd of the differences | detectable (80%% power) |"
             " censored (%s / %s) |" % (names[0], names[1], names[1], names[0], names[0], names[1]),
             "|---|---|---|---|---|---|---|"]
    for column, threshold, label in (("righting_rate", args.righting_threshold, "env steps to righting rate >= %g"),
                                     ("evaluation_mean_return", args.return_threshold, "env steps to return >= %g")):
        reach = {c: [first_reach(runs[c][seed], column, threshold) for seed in paired] for c in names}
        censored = " %d / %d |" % tuple(sum(cen for _, cen in reach[c]) for c in names)
        lines.append(paired_line(label % threshold, [t for t, _ in reach[names[0]]], [t for t, _ in reach[names[1]]],
                                 names, rng, args.resamples, 0, censored))
    finals = {c: [final_return(runs[c][seed]) for seed in paired] for c in names}
    lines.append(paired_line("final return (last 3 blocks)", finals[names[0]], finals[names[1]], names, rng,
                             args.resamples, 1, " - |"))
    budget = min(env_blocks(runs[c][seed], "righting_rate")[0][-1] for c in names for seed in paired
                 if len(env_blocks(runs[c][seed], "righting_rate")[0]))
    mark = args.interval
    while mark <= budget:
        rates = {c: [at(*env_blocks(runs[c][seed], "righting_rate"), mark) for seed in paired] for c in names}
        lines.append(paired_line("righting rate at %dk" % (mark // 1000), rates[names[0]], rates[names[1]], names,
                                 rng, args.resamples, 2, " - |"))
        mark += args.interval
    lines += ["", "A censored seed counts at its budget (%d env steps here at the shortest); its true time is later, "
              "so where the slower arm has more censored seeds the difference is smaller in size than the true one."
              % budget, ""]
    return lines


def bootstrap(values, rng, resamples):
    """(mean, low, high): the mean and its 95% percentile interval, seeds resampled."""
    v = np.asarray([x for x in values if not math.isnan(x)])
    if len(v) == 0:
        return math.nan, math.nan, math.nan
    means = v[rng.integers(0, len(v), size=(resamples, len(v)))].mean(axis=1)
    return float(v.mean()), float(np.percentile(means, 2.5)), float(np.percentile(means, 97.5))


def cell(stats, digits):
    mean, low, high = stats
    return "-" if math.isnan(mean) else "%.*f [%.*f, %.*f]" % (digits, mean, digits, low, digits, high)


def panel_text(task, batch, conditions, args, rng):
    names = [c for c in (args.baseline, args.treatment) if c in conditions]
    runs = {c: dict(conditions[c]) for c in names}  # seed -> curve
    ends = [x[-1] for x in (series(curve, "return")[0] for c in names for curve in runs[c].values()) if len(x)]
    if not ends:
        return []
    end = min(ends)
    marks = [float(m) for m in args.marks.split(",")] if args.marks else [end / 4, end / 2, end]
    lines = ["## %s, batch %d" % (task, batch), "",
             "Mean over seeds [95%% bootstrap interval] at gradient-step marks; %s." %
             ", ".join("%s %d seeds" % (c, len(runs[c])) for c in names), "",
             "| condition | measure | " + " | ".join("at %d" % m for m in marks) + " |",
             "|---|---|" + "---|" * len(marks)]
    for c in names:
        for metric, digits in (("return", 1), ("righting", 2), ("upright", 1)):
            cells = [cell(bootstrap([at(*series(curve, metric), m) for curve in runs[c].values()], rng,
                                    args.resamples), digits) for m in marks]
            lines.append("| %s | %s | %s |" % (c, {"return": "return", "righting": "righting rate",
                                                 "upright": "upright return"}[metric], " | ".join(cells)))
    lines.append("")
    if len(names) == 2:
        paired = sorted(set(runs[names[0]]) & set(runs[names[1]]))
        aucs = {c: [auc(*series(runs[c][s], "return"), end) for s in paired] for c in names}
        diffs = np.array(aucs[names[1]]) - np.array(aucs[names[0]])
        mean, low, high = bootstrap(diffs, rng, args.resamples)
        sd = float(np.std(diffs, ddof=1)) if len(diffs) > 1 else math.nan
        t975, t80 = t_quantiles(len(diffs) - 1)
        mde = (t975 + t80) * sd / math.sqrt(len(diffs)) if len(diffs) > 1 else math.nan
        lines += ["Normalised AUC of the evaluation return over [0, %d] gradient steps, %d paired seeds: %s %.1f, "
                  "%s %.1f; **%s - %s = %.1f [%.1f, %.1f]** (95%% bootstrap); sd of the paired differences %.1f; "
                  "smallest difference this design detects (5%% two-sided, 80%% power): %.1f." %
                  (end, len(paired), names[0], np.mean(aucs[names[0]]), names[1], np.mean(aucs[names[1]]),
                   names[1], names[0], mean, low, high, sd, mde), ""]
        grid = np.linspace(0, end, 400)
        means = {c: plot_study.mean_curve([series(curve, "return") for curve in runs[c].values()], grid)[0]
                 for c in names}
        threshold = args.threshold if args.threshold is not None else plot_study.half_way_threshold(means.values())
        reach = {c: plot_study.steps_to_threshold(grid[~np.isnan(m)], m[~np.isnan(m)], threshold)
                 for c, m in means.items()}
        text = ", ".join("%s %s" % (c, "not reached" if reach[c] is None else "%d" % reach[c]) for c in names)
        ratio = (" ; %s / %s = %.2f" % (names[1], names[0], reach[names[1]] / reach[names[0]])
                 if reach[names[0]] and reach[names[1]] is not None else "")
        lines += ["Gradient steps for the mean curve to reach %.1f: %s%s." % (threshold, text, ratio), ""]
        if all(len(env_blocks(runs[c][seed], "righting_rate")[0]) for c in names for seed in paired):
            lines += events_text(runs, names, paired, args, rng)
    return lines


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("study_dir")
    parser.add_argument("--baseline", default="normal")
    parser.add_argument("--treatment", default="augmented")
    parser.add_argument("--marks", help="gradient-step marks, comma separated (default: a quarter, half, end)")
    parser.add_argument("--threshold", type=float, help="return threshold (default: half-way to the best mean)")
    parser.add_argument("--righting-threshold", type=float, default=0.5,
                        help="righting rate whose first block the time-to-event row counts to (default 0.5)")
    parser.add_argument("--return-threshold", type=float, default=600.0,
                        help="evaluation return whose first block the time-to-event row counts to (default 600)")
    parser.add_argument("--interval", type=int, default=100000, help="env steps between righting-rate marks")
    parser.add_argument("--resamples", type=int, default=10000)
    parser.add_argument("--seed", type=int, default=0, help="of the bootstrap")
    parser.add_argument("--output", help="the markdown file to write (default STUDY_DIR/comparison.md)")
    args = parser.parse_args(argv)
    if args.resamples < 100:
        parser.error("--resamples must be at least 100, got %d" % args.resamples)
    if args.interval < 1:
        parser.error("--interval must be >= 1, got %d" % args.interval)
    if not os.path.isdir(args.study_dir):
        parser.error("%s is not a directory" % args.study_dir)
    panels = plot_study.load_study(args.study_dir)
    if not panels:
        print("paired_study: no runs in %s" % args.study_dir, file=sys.stderr)
        return 1
    lines = ["# Paired comparison: %s against %s" % (args.treatment, args.baseline), ""]
    for (task, batch) in sorted(panels):
        # Each panel's bootstrap draws from its own stream of --seed, so that a panel's intervals do
        # not depend on which other panels the directory holds.
        rng = np.random.default_rng(args.seed)
        lines += panel_text(task, batch, panels[(task, batch)], args, rng)
    text = "\n".join(lines) + "\n"
    with open(args.output or os.path.join(args.study_dir, "comparison.md"), "w") as out:
        out.write(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
