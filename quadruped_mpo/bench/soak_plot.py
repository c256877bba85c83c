#!/usr/bin/env python3
"""The soak's figure and summary (soak_graph.sh): each node's resident memory, open file
descriptors and threads against time, and for the learner the replay's planned growth: its RSS after
warm-up plus 680 bytes per training env step (a transition is 170 float32: observation and next
observation of 78, action of 12, reward, discount), so that a leak shows as growth beyond the line.

    soak_plot.py SOAK_DIR            reads SOAK_DIR/resources.csv, writes resources.png and summary.md
"""

import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

TRANSITION_BYTES = 170 * 4
WARM_UP_S = 120  # samples before this are the start-up (loading, the first replay chunks)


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
            lines += ["", "Learner: RSS %.0f MB after warm-up, %.0f MB at the end, the replay's planned growth %.0f MB "
                      "(%d env steps x %d bytes): %+.0f MB beyond the plan." % (
                          rss[warm], rss[-1], planned[-1] - rss[warm], int(samples[-1]["environment_steps"]) - steps0,
                          TRANSITION_BYTES, excess), ""]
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
