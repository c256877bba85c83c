#!/usr/bin/env python3
"""The soak's figure and summary (soak_graph.sh): each node's resident memory, open file
descriptors and threads against time, and for the learner the replay's planned growth: its RSS after
warm-up plus 680 bytes per training env step (a transition is 170 float32: observation and next
observation of 78, action of 12, reward, discount), so that a leak shows as growth beyond the line.

    soak_plot.py SOAK_DIR            reads SOAK_DIR/resources.csv, writes resources.png and summary.md

The summary also says what the run's curve (SOAK_DIR/run/learning_curve.csv), the learner's
progress lines (SOAK_DIR/launch.log) and its done marker say of lost or repeated steps.
"""

import csv
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

TRANSITION_BYTES = 170 * 4
WARM_UP_S = 120  # samples before this are the start-up (loading, the first replay chunks)


def curve_lines(soak_dir):
    """What the run's curve says of lost or repeated steps: its episode numbers, its env steps, and
    each training episode's stored and foreign steps (the learner's progress lines in launch.log)."""
    curve = os.path.join(soak_dir, "run", "learning_curve.csv")
    if not os.path.exists(curve):
        return []
    with open(curve, newline="") as f:
        rows = list(csv.DictReader(f))
    episodes = [int(r["episode"]) for r in rows]
    steps = [int(r["environment_steps"]) for r in rows]
    training = [r for r in rows if r["episode_return"] != "nan"]
    lines = ["", "Curve: %d rows (%d training, %d evaluation), episodes %s, env steps %s." % (
        len(rows), len(training), len(rows) - len(training),
        "1-%d without a gap or a repeat" % len(rows) if episodes == list(range(1, len(rows) + 1)) else
        "NOT consecutive: %s" % episodes,
        "never going back" if all(b >= a for a, b in zip(steps, steps[1:])) else "GOING BACK")]
    # "episode N train  env_steps S ... foreign_steps F": per training episode, stored + foreign steps.
    progress = re.compile(r"episode (\d+) train\s+env_steps (\d+)")
    foreign_count = re.compile(r"foreign_steps (\d+)")
    colour = re.compile(r"\x1b\[[0-9;]*m")
    seen, lengths = {}, []
    log = os.path.join(soak_dir, "launch.log")
    if os.path.exists(log):
        with open(log, errors="replace") as f:
            for line in f:
                line = colour.sub("", line)
                m = progress.search(line)
                if m:
                    f_match = foreign_count.search(line, m.end())
                    seen[int(m.group(1))] = (int(m.group(2)), int(f_match.group(1)) if f_match else 0)
        # Evaluation episodes print no progress line: a training episode after them also carries
        # their foreign steps (which are no env steps), so it is counted apart.
        previous, previous_episode, after_evaluation = (0, 0), 0, []
        for episode in sorted(seen):
            stored, foreign = seen[episode]
            length = stored - previous[0] + foreign - previous[1]
            (lengths if episode == previous_episode + 1 else after_evaluation).append(length)
            previous, previous_episode = (stored, foreign), episode
        if seen:
            last = seen[max(seen)]
            lines.append("Training episodes in the progress lines: %d; steps per episode (stored + foreign) %s%s; "
                         "in all %d stored, %d foreign." % (
                             len(seen), ", ".join("%d x%d" % (n, lengths.count(n)) for n in sorted(set(lengths))),
                             "; after an evaluation block (its foreign steps too) %s" % ", ".join(map(str, after_evaluation))
                             if after_evaluation else "", last[0], last[1]))
    done = os.path.join(soak_dir, "run", "done")
    if os.path.exists(done):
        with open(done) as f:
            values = dict(line.strip().split("=", 1) for line in f if "=" in line)
        lines.append("Done: reason '%s', environment_steps %s, replay_size %s, foreign_steps %s, "
                     "interrupted_episodes %s." % tuple(values.get(k, "?") for k in (
                         "reason", "environment_steps", "replay_size", "foreign_steps", "interrupted_episodes")))
    return lines


def main(argv):
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    path = os.path.join(argv[0], "resources.csv")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        print("soak_plot: %s has no samples" % path, file=sys.stderr)
        return 1
    nodes = {}
    for r in rows:
        nodes.setdefault(r["node"], []).append(r)
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.5))
    lines = ["# Soak: resources of the training graph", "", "From `%s` (%d samples)." % (path, len(rows)), "",
             "| node | RSS MB first / after warm-up / last | fds first / last (max) | threads first / last (max) |",
             "|---|---|---|---|"]
    learner_lines = []  # after the table
    for name, samples in sorted(nodes.items()):
        t = [int(s["time_s"]) / 60.0 for s in samples]
        rss = [int(s["rss_kb"]) / 1024.0 for s in samples]
        fds = [int(s["fds"]) for s in samples]
        threads = [int(s["threads"]) for s in samples]
        axes[0].plot(t, rss, marker=".", label=name)
        axes[1].plot(t, fds, marker=".", label=name)
        axes[2].plot(t, threads, marker=".", label=name)
        warm = next((i for i, s in enumerate(samples) if int(s["time_s"]) >= WARM_UP_S), 0)
        lines.append("| %s | %.0f / %.0f / %.0f | %d / %d (%d) | %d / %d (%d) |" % (
            name, rss[0], rss[warm], rss[-1], fds[0], fds[-1], max(fds), threads[0], threads[-1], max(threads)))
        if name == "learner":
            steps0 = int(samples[warm]["environment_steps"])
            planned = [rss[warm] + (int(s["environment_steps"]) - steps0) * TRANSITION_BYTES / 2 ** 20
                       for s in samples[warm:]]
            axes[0].plot(t[warm:], planned, "k--", linewidth=1, label="learner: replay's planned growth")
            excess = rss[-1] - planned[-1]
            learner_lines += ["", "Learner: RSS %.0f MB after warm-up, %.0f MB at the end, the replay's planned growth %.0f MB "
                      "(%d env steps x %d bytes): %+.0f MB beyond the plan." % (
                          rss[warm], rss[-1], planned[-1] - rss[warm], int(samples[-1]["environment_steps"]) - steps0,
                          TRANSITION_BYTES, excess), ""]
    lines += learner_lines + curve_lines(argv[0])
    for ax, title in zip(axes, ("resident memory (MB)", "open file descriptors", "threads")):
        ax.set_title(title)
        ax.set_xlabel("minutes")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(argv[0], "resources.png"), dpi=100)
    with open(os.path.join(argv[0], "summary.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
