#!/usr/bin/env python3
"""Gait symmetry of a study's final policies: gait_symmetry on every finished run of a
run_study.py directory, summarised per task, batch and condition.

    gait_study.py STUDY_DIR [--episodes N] [--gait-symmetry PATH] [--resamples 10000] [--seed 0]

Writes STUDY_DIR/gait_symmetry.md (mean and standard deviation over seeds of the policy mirror
error, the two torque symmetry indices and the evaluation returns; then, per task and batch, each
measure's augmented - normal difference paired by seed, with its 95% bootstrap interval, the
smallest difference the design detects and a sign test, as paired_study.py gives the curves') and
STUDY_DIR/<run>/gait_symmetry.txt (gait_symmetry's own output, kept so a rerun skips the run).
A finished run with none of the three (no gait_symmetry.txt, checkpoint.bin or policy.bin: a
committed run whose checkpoint was not kept) is listed under the table as not measured.
"""

import argparse
import math
import os
import re
import shutil
import statistics
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import paired_study  # noqa: E402  (one definition of a paired row: interval and detectable size)

RUN_NAME = re.compile(r"^(walk|run)_(normal|augmented|mirror_loss|equivariant)_b(\d+)_s(\d+)$")
METRICS = ("policy_mirror_error", "torque_symmetry_index_instantaneous", "torque_symmetry_index_robinson")
GAIT_OUTPUT = "gait_symmetry.txt"             # gait_symmetry's output, kept in the run directory
POLICY_FILES = ("checkpoint.bin", "policy.bin")  # what gait_symmetry --run-dir reads, in that order


def find_gait_symmetry(explicit):
    if explicit:
        return explicit
    here = os.path.dirname(os.path.abspath(sys.argv[0]))
    candidate = os.path.join(here, "gait_symmetry")
    if os.access(candidate, os.X_OK):
        return candidate
    found = shutil.which("gait_symmetry")
    if found:
        return found
    sys.exit("gait_study: no gait_symmetry executable (give --gait-symmetry PATH)")


def parse(text):
    """gait_symmetry's 'key: value' lines; the returns line as a list."""
    values = {}
    for line in text.splitlines():
        key, _, value = line.partition(":")
        if key in METRICS:
            values[key] = float(value)
        elif key == "episodes":
            values["returns"] = [float(r) for r in value.split("returns:")[1].split()]
    missing = [m for m in METRICS + ("returns",) if m not in values]
    if missing:
        raise ValueError("gait_symmetry printed no %s" % ", ".join(missing))
    return values


def keeps_policy(run_dir):
    """Whether the run keeps a policy gait_symmetry can measure: its checkpoint or policy file."""
    return any(os.path.exists(os.path.join(run_dir, f)) for f in POLICY_FILES)


def measurable(run_dir):
    """Whether the run has a gait output or a policy to measure."""
    return os.path.exists(os.path.join(run_dir, GAIT_OUTPUT)) or keeps_policy(run_dir)


def measure(tool, run_dir, episodes):
    out_path = os.path.join(run_dir, GAIT_OUTPUT)
    has_policy = keeps_policy(run_dir)
    if os.path.exists(out_path):
        with open(out_path) as f:
            text = f.read()
        try:
            values = parse(text)
            # An output of another episode count is measured again where the policy is kept.
            if len(values["returns"]) == episodes or not has_policy:
                return values
        except ValueError:
            if not has_policy:
                raise ValueError("%s is malformed and the run keeps no policy to measure again" % out_path)
    result = subprocess.run([tool, "--run-dir", run_dir, "--episodes", str(episodes)],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    if result.returncode != 0:
        raise RuntimeError("gait_symmetry failed on %s:\n%s" % (run_dir, result.stdout))
    values = parse(result.stdout)
    with open(out_path, "w") as f:
        f.write(result.stdout)
    return values


def episode_counts(groups):
    """The runs' episode counts as the table's header says them: "10", or "3 or 10" when kept
    outputs of runs without a policy differ."""
    counts = sorted({len(v["returns"]) for runs in groups.values() for _, v in runs})
    return " or ".join(str(c) for c in counts)


def spread(values):
    mean = statistics.mean(values)
    sd = statistics.stdev(values) if len(values) > 1 else 0.0
    return "%.3f ± %.3f" % (mean, sd)


def sign_test(lower, higher):
    """Two-sided sign test p of `lower` differences below zero against `higher` above (ties left out)."""
    n = lower + higher
    if n == 0:
        return 1.0
    tail = sum(math.comb(n, k) for k in range(max(lower, higher), n + 1)) / 2.0 ** n
    return min(1.0, 2 * tail)


def paired_lines(groups, resamples, seed):
    """Per task and batch with both conditions on 2 seeds or more: augmented - normal of each measure."""
    lines = []
    for task, batch in sorted({(t, b) for t, b, _ in groups}, key=lambda k: (k[0] != "walk", k[1])):
        normal, augmented = (dict(groups.get((task, batch, c), [])) for c in ("normal", "augmented"))
        seeds = sorted(set(normal) & set(augmented))
        if len(seeds) < 2:
            continue
        # Each panel's bootstrap from its own stream of --seed, as paired_study.py's.
        rng = np.random.default_rng(seed)
        lines += ["", "## %s, batch %d: augmented - normal, paired by seed (%d seeds: %s)" %
                  (task, batch, len(seeds), ", ".join(str(s) for s in seeds)), "",
                  "| measure | normal | augmented | augmented - normal [95% bootstrap] | sd of the differences | "
                  "detectable (80% power) | seeds where augmented is lower (sign test p, ties left out) |",
                  "|---|---|---|---|---|---|---|"]
        for metric, label in zip(METRICS, ("mirror error", "SI inst.", "SI Robinson")):
            base = [normal[s][metric] for s in seeds]
            treat = [augmented[s][metric] for s in seeds]
            lower, higher = sum(t < b for b, t in zip(base, treat)), sum(t > b for b, t in zip(base, treat))
            lines.append(paired_study.paired_line(label, base, treat, ("normal", "augmented"), rng, resamples, 3,
                                                  " %d of %d (%.3f) |" % (lower, len(seeds), sign_test(lower, higher))))
    return lines


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("study_dir")
    parser.add_argument("--episodes", type=int, default=10, help="evaluation episodes per policy (10)")
    parser.add_argument("--gait-symmetry", help="path of the gait_symmetry executable")
    parser.add_argument("--resamples", type=int, default=10000, help="bootstrap resamples of the paired rows")
    parser.add_argument("--seed", type=int, default=0, help="of the bootstrap")
    args = parser.parse_args(argv)
    if args.resamples < 100:
        parser.error("--resamples must be at least 100, got %d" % args.resamples)
    tool = find_gait_symmetry(args.gait_symmetry)

    # Every finished run (a done marker), grouped by task, batch and condition.
    groups = {}
    unmeasured = []
    for name in sorted(os.listdir(args.study_dir)):
        match = RUN_NAME.match(name)
        run_dir = os.path.join(args.study_dir, name)
        if not match or not os.path.exists(os.path.join(run_dir, "done")):
            continue
        if not measurable(run_dir):
            unmeasured.append(name)
            print("gait_study: %s: not measured (no gait_symmetry.txt, checkpoint.bin or policy.bin)" % name)
            continue
        task, condition, batch, seed = match.group(1), match.group(2), int(match.group(3)), int(match.group(4))
        values = measure(tool, run_dir, args.episodes)
        groups.setdefault((task, batch, condition), []).append((seed, values))
        print("gait_study: %s: mirror error %.3f, SI %.3f / %.3f" % (
            name, values[METRICS[0]], values[METRICS[1]], values[METRICS[2]]))
    if not groups:
        sys.exit("gait_study: no finished runs in %s" % args.study_dir)

    lines = ["# Gait symmetry of the final policies", "",
             "gait_symmetry on each run's final policy (its checkpoint, or its policy.bin): %s evaluation episodes of the mean policy "
             "from the same start states for every run. Mirror error = E||mu(M s) - M mu(s)|| over the "
             "visited states; SI inst. = instantaneous left/right torque symmetry index, SI Robinson = "
             "phase-free one (both in [0, 2], 0 symmetric); mean ± standard deviation over seeds." % episode_counts(groups),
             "", "| task | batch | condition | seeds | mirror error | SI inst. | SI Robinson | mean return | best episode |",
             "|---|---|---|---|---|---|---|---|---|"]
    for (task, batch, condition) in sorted(groups, key=lambda k: (k[0] != "walk", k[1], k[2] != "normal")):
        runs = groups[(task, batch, condition)]
        returns = [statistics.mean(v["returns"]) for _, v in runs]
        best = max(max(v["returns"]) for _, v in runs)
        lines.append("| %s | %d | %s | %d | %s | %s | %s | %.1f ± %.1f | %.1f |" % (
            task, batch, condition, len(runs), spread([v[METRICS[0]] for _, v in runs]),
            spread([v[METRICS[1]] for _, v in runs]), spread([v[METRICS[2]] for _, v in runs]),
            statistics.mean(returns), statistics.stdev(returns) if len(returns) > 1 else 0.0, best))
    lines += paired_lines(groups, args.resamples, args.seed)
    if unmeasured:
        lines += ["", "Not measured (finished, but neither a checkpoint nor a policy file is kept): %s." %
                  ", ".join(unmeasured)]
    out = os.path.join(args.study_dir, "gait_symmetry.md")
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("gait_study: wrote %s" % out)


if __name__ == "__main__":
    main(sys.argv[1:])
