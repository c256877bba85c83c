#!/usr/bin/env python3
"""The study's grid: task x batch size x condition x seed, one train_move process per run.

    rosrun quadruped_mpo run_study.py --preset study --output-dir results/study [--jobs 2]
    rosrun quadruped_mpo run_study.py --preset small --output-dir /tmp/small

Runs go to OUTPUT_DIR/<task>_<condition>_b<batch>_s<seed>/ (learning_curve.csv, checkpoint.bin,
config.txt, train.log and, when finished, done). Every run is started with --resume, so running
the same command again after an interruption skips the finished runs (train_move returns at once
for a run whose done marker meets the budget) and continues the others from their last checkpoint.
Each run is deterministic for its seed. At the end plot_study.py draws the figures and the summary
(--no-plot to skip). Exit status 0 when every run finished, 1 otherwise, 2 for bad arguments.
"""

import argparse
import concurrent.futures
import json
import os
import shutil
import subprocess
import sys
import time

# Budgets and sizes of the presets. small: the end-to-end test (seconds on 2 cores, tiny networks,
# 50-step episodes). study: the report's figure, sized to about two hours on two dedicated cores:
# bench_agent_loop measured ~530-640 env steps/s of the training loop per core (either batch, at
# its default ratio 1/8 or 1/16) with these networks, so a 100k-step run takes ~3 CPU minutes
# plus its evaluation episodes, and 40 runs on 2 cores ~65-70 minutes (more on a shared machine).
# Both use Adam 3e-4 instead of the reference 1e-4: at 1e-4 a 100k-step run did not improve on
# standing (~500), at 3e-4 it walked (~800 from upright starts) by 50k steps.
PRESETS = {
    "small": {
        "tasks": "walk,run", "batches": "256,512", "conditions": "normal,augmented", "seeds": "0,1",
        "env_steps": 600, "gradient_steps": 0, "eval_interval": 3, "eval_episodes": 1, "episode_steps": 50,
        "min_replay": 100, "policy_layers": "16,16", "critic_layers": "16,16", "num_samples": 8,
        "learning_rate": 3e-4, "checkpoint_interval": 4,
    },
    "study": {
        "tasks": "walk,run", "batches": "256,512", "conditions": "normal,augmented", "seeds": "0,1,2,3,4",
        "env_steps": 100000, "gradient_steps": 0, "eval_interval": 5, "eval_episodes": 10, "episode_steps": 1000,
        "min_replay": 1000, "policy_layers": "64,64", "critic_layers": "128,128", "num_samples": 20,
        "learning_rate": 3e-4, "checkpoint_interval": 10,
    },
}


def split(text, kind=str):
    return [kind(part) for part in text.split(",") if part != ""]


def find_executable(name, explicit):
    """The program: explicit path, next to this script (devel/install lib dir), or on PATH."""
    if explicit:
        return explicit
    here = os.path.dirname(os.path.abspath(sys.argv[0]))
    candidate = os.path.join(here, name)
    if os.access(candidate, os.X_OK):
        return candidate
    found = shutil.which(name)
    if found:
        return found
    try:
        out = subprocess.run(["catkin_find", "--first-only", "quadruped_mpo", name],
                             capture_output=True, text=True, check=False).stdout.strip()
        if out:
            return out
    except OSError:
        pass
    sys.exit("run_study: cannot find %s (pass --%s PATH)" % (name, name.replace("_", "-")))


def parse_args(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--preset", choices=sorted(PRESETS), default="small")
    parser.add_argument("--output-dir", required=True)
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel runs (one per core)")
    parser.add_argument("--tasks", help="comma list of walk,run")
    parser.add_argument("--batches", help="comma list of batch sizes")
    parser.add_argument("--conditions", help="comma list of normal,augmented")
    parser.add_argument("--seeds", help="comma list of seeds")
    parser.add_argument("--env-steps", type=int, help="training environment steps per run")
    parser.add_argument("--gradient-steps", type=int, help="gradient steps per run (0: none)")
    parser.add_argument("--eval-interval", type=int, help="training episodes per evaluation episode")
    parser.add_argument("--eval-episodes", type=int, help="evaluation episodes each time (averaged in the plots)")
    parser.add_argument("--episode-steps", type=int)
    parser.add_argument("--min-replay", type=int)
    parser.add_argument("--policy-layers")
    parser.add_argument("--critic-layers")
    parser.add_argument("--num-samples", type=int)
    parser.add_argument("--learning-rate", type=float, help="Adam rate of policy and critic")
    parser.add_argument("--checkpoint-interval", type=int)
    parser.add_argument("--train-move", help="path of the train_move executable")
    parser.add_argument("--plot-study", help="path of plot_study.py")
    parser.add_argument("--no-plot", action="store_true")
    parser.add_argument("--extra", default="", help="more train_move arguments, one string")
    args = parser.parse_args(argv)
    # Preset values fill what was not given.
    for key, value in PRESETS[args.preset].items():
        if getattr(args, key) is None:
            setattr(args, key, value)
    if args.jobs < 1:
        parser.error("--jobs must be >= 1, got %d" % args.jobs)
    for task in split(args.tasks):
        if task not in ("walk", "run"):
            parser.error("unknown task %r in --tasks" % task)
    for condition in split(args.conditions):
        if condition not in ("normal", "augmented"):
            parser.error("unknown condition %r in --conditions" % condition)
    return args


def run_name(task, condition, batch, seed):
    return "%s_%s_b%d_s%d" % (task, condition, batch, seed)


def command(args, train_move, task, condition, batch, seed, run_dir):
    cmd = [train_move, "--task", task, "--condition", condition, "--batch-size", str(batch),
           "--seed", str(seed), "--env-steps", str(args.env_steps), "--gradient-steps", str(args.gradient_steps),
           "--eval-interval", str(args.eval_interval), "--eval-episodes", str(args.eval_episodes),
           "--episode-steps", str(args.episode_steps),
           "--min-replay", str(args.min_replay), "--policy-layers", args.policy_layers,
           "--critic-layers", args.critic_layers, "--num-samples", str(args.num_samples),
           "--learning-rate", repr(args.learning_rate),
           "--checkpoint-interval", str(args.checkpoint_interval), "--threads", "1",
           "--output-dir", run_dir, "--resume"]
    return cmd + args.extra.split()


def run_one(cmd, run_dir):
    """Runs one train_move; its output goes to run_dir/train.log as it comes (appended across
    resumes: `tail -f` it to watch a run). Returns the exit status, this invocation's output and
    the seconds it took."""
    os.makedirs(run_dir, exist_ok=True)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    start = time.time()
    path = os.path.join(run_dir, "train.log")
    with open(path, "a") as log:
        log.write("$ %s\n" % " ".join(cmd))
        log.flush()
        offset = log.tell()
        rc = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, env=env, check=False).returncode
    with open(path) as log:
        log.seek(offset)
        output = log.read()
    return rc, output, time.time() - start


def summary_line(output):
    for line in reversed(output.splitlines()):
        if line.startswith("train_move:"):
            return line[len("train_move: "):]
    return output.strip().splitlines()[-1] if output.strip() else "(no output)"


def main(argv):
    args = parse_args(argv)
    train_move = find_executable("train_move", args.train_move)
    os.makedirs(args.output_dir, exist_ok=True)
    grid = [(t, c, b, s) for t in split(args.tasks) for b in split(args.batches, int)
            for c in split(args.conditions) for s in split(args.seeds, int)]
    # The grid and its budgets, for the record (and the plot's title).
    manifest = {key: getattr(args, key) for key in PRESETS["study"]}
    manifest.update(preset=args.preset, runs=[run_name(*g) for g in grid], extra=args.extra)
    with open(os.path.join(args.output_dir, "study.json.tmp"), "w") as f:
        json.dump(manifest, f, indent=1)
    os.replace(os.path.join(args.output_dir, "study.json.tmp"), os.path.join(args.output_dir, "study.json"))

    print("run_study: %d runs (%s preset), %d at a time, in %s" % (len(grid), args.preset, args.jobs, args.output_dir),
          flush=True)
    failed = 0
    start = time.time()
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = {}
        for g in grid:
            run_dir = os.path.join(args.output_dir, run_name(*g))
            futures[pool.submit(run_one, command(args, train_move, *g, run_dir), run_dir)] = g
        for done, future in enumerate(concurrent.futures.as_completed(futures), 1):
            g = futures[future]
            rc, output, seconds = future.result()
            status = "skipped (done)" if "is done already" in output else ("ok" if rc == 0 else "FAILED rc=%d" % rc)
            failed += rc != 0
            print("[%d/%d] %s: %s in %.0f s: %s" % (done, len(grid), run_name(*g), status, seconds, summary_line(output)),
                  flush=True)
    print("run_study: %d of %d runs finished in %.0f s%s" % (len(grid) - failed, len(grid), time.time() - start,
                                                            "" if not failed else ", %d FAILED" % failed), flush=True)

    if not args.no_plot and failed == 0:
        plot = args.plot_study or os.path.join(os.path.dirname(os.path.abspath(__file__)), "plot_study.py")
        rc = subprocess.run([sys.executable, plot, args.output_dir], check=False).returncode
        if rc != 0:
            print("run_study: plot_study.py failed (rc=%d)" % rc, file=sys.stderr)
            return 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
