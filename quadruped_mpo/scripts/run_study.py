#!/usr/bin/env python3
"""The study's grid: task x batch size x condition x seed, one train_move process per run.

    rosrun quadruped_mpo run_study.py --preset study --output-dir results/study [--jobs 2]
    rosrun quadruped_mpo run_study.py --preset small --output-dir /tmp/small
    rosrun quadruped_mpo run_study.py --preset study --output-dir /shared/study --backend slurm \
        --partition cpu --time 2:00:00 [--account A] [--sbatch=--qos=low] [--wait] [--dry-run]

--backend local (the default) runs the runs as processes here, --jobs at a time. --backend slurm
submits the grid as one Slurm job array (sbatch), one array task per run, each task one core
running the same train_move command as the local backend; the sbatch options are passed through
(--jobs, when given, caps how many tasks run at once). --dry-run prints the batch script instead of
submitting it; --wait holds until the array has ended (polling squeue) and then plots as the local
backend does. OUTPUT_DIR, train_move and this script must be on a file system that every node
sees under the same path.

Runs go to OUTPUT_DIR/<task>_<condition>_b<batch>_s<seed>/ (learning_curve.csv, checkpoint.bin,
settings.yaml, train.log and, when finished, done). Every run is started with --resume, so running
the same command again after an interruption skips the finished runs (train_move returns at once
for a run whose done marker meets the budget) and continues the others from their last checkpoint.
Each run is deterministic for its seed. At the end plot_study.py draws the figures and the summary
(--no-plot to skip). Exit status 0 when every run finished, 1 otherwise, 2 for bad arguments.
Stopped by SIGTERM, SIGHUP or SIGINT, the local backend stops its running train_move processes
first (they go on from their last checkpoint when the command is run again) and exits with
128 + the signal's number.
With --backend slurm and no --wait: 0 once the array is submitted (draw the figures with
plot_study.py OUTPUT_DIR when it has ended).
"""

import argparse
import concurrent.futures
import json
import os
import shlex
import shutil
import signal
import subprocess
import sys
import threading
import time

# The study presets: launch_scripts/config/study/NAME.yaml (grid, run budget, agent settings).
PRESET_GRID_KEYS = ("tasks", "batches", "conditions", "seeds")
PRESET_RUN_KEYS = ("env_steps", "gradient_steps", "episode_steps", "checkpoint_every")
SETTINGS_FILE = "study_settings.yaml"
# The options that override a setting of the preset's for every run.
OVERRIDE_KEYS = ("eval_interval", "eval_episodes", "min_replay", "policy_layers", "critic_layers", "num_samples",
                 "learning_rate")


def preset_directory():
    """The study presets' folder: $QUADRUPED_STUDY_PRESET_DIR, the source tree's, or the installed
    quadruped_launch package's."""
    explicit = os.environ.get("QUADRUPED_STUDY_PRESET_DIR")
    if explicit:
        return explicit
    source = os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "..", "launch_scripts", "config", "study")
    if os.path.isdir(source):
        return os.path.normpath(source)
    try:
        share = subprocess.run(["rospack", "find", "quadruped_launch"], capture_output=True, text=True,
                               check=False).stdout.strip()
    except OSError:
        share = ""
    return os.path.join(share, "config", "study") if share else source


def preset_names(directory):
    try:
        return sorted(name[:-5] for name in os.listdir(directory) if name.endswith(".yaml"))
    except OSError:
        return []


def load_preset(directory, name):
    """The preset's grid and run values (as the options' strings and numbers) and its settings
    (agent fields, for train_move --config). Exits naming the file and the key for a bad one."""
    import yaml  # Debian's python3-yaml
    path = os.path.join(directory, name + ".yaml")
    try:
        with open(path) as f:
            data = yaml.safe_load(f) or {}
    except (OSError, yaml.YAMLError) as e:
        sys.exit("run_study: study preset %s: %s" % (path, e))
    if not isinstance(data, dict):
        sys.exit("run_study: study preset %s is not a mapping" % path)
    unknown = set(data) - {"grid", "run", "settings"}
    if unknown:
        sys.exit("run_study: study preset %s: unknown section(s) %s (grid, run, settings)" % (path, ", ".join(sorted(unknown))))
    values = {}
    for section, keys in (("grid", PRESET_GRID_KEYS), ("run", PRESET_RUN_KEYS)):
        entries = data.get(section) or {}
        for key, value in entries.items():
            if key not in keys:
                sys.exit("run_study: study preset %s: %s.%s is not one of %s" % (path, section, key, ", ".join(keys)))
            values[key] = ",".join(str(v) for v in value) if isinstance(value, list) else value
    settings = data.get("settings") or {}
    if not isinstance(settings, dict):
        sys.exit("run_study: study preset %s: settings is not a mapping" % path)
    return values, settings


# train_move's --condition values (agent_config.h).
CONDITIONS = ("normal", "augmented", "mirror_loss", "equivariant")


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
    parser.add_argument("--preset", default="small",
                        help="a study preset of launch_scripts/config/study (%s)" % ", ".join(preset_names(preset_directory())))
    parser.add_argument("--output-dir", required=True)
    parser.add_argument("--backend", default="local", help="local (processes here, the default) | slurm (one job array)")
    parser.add_argument("--jobs", type=int, help="parallel runs (local: default one per core; slurm: array tasks at "
                        "once, default no cap)")
    parser.add_argument("--tasks", help="comma list of walk,run")
    parser.add_argument("--batches", help="comma list of batch sizes")
    parser.add_argument("--conditions", help="comma list of " + ",".join(CONDITIONS))
    parser.add_argument("--mirror-loss-weight", type=float,
                        help="train_move's --mirror-loss-weight for the mirror_loss runs (default: train_move's)")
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
    parser.add_argument("--checkpoint-every", type=int, help="training env steps between checkpoints")
    parser.add_argument("--train-move", help="path of the train_move executable")
    parser.add_argument("--plot-study", help="path of plot_study.py")
    parser.add_argument("--no-plot", action="store_true")
    parser.add_argument("--extra", default="", help="more train_move arguments, one string")
    slurm = parser.add_argument_group("slurm backend (passed to sbatch)")
    slurm.add_argument("--partition", help="sbatch --partition")
    slurm.add_argument("--time", help="sbatch --time of each array task, e.g. 2:00:00")
    slurm.add_argument("--cpus-per-task", type=int, help="sbatch --cpus-per-task (default 1: train_move uses one thread)")
    slurm.add_argument("--mem", help="sbatch --mem of each array task, e.g. 2G")
    slurm.add_argument("--account", help="sbatch --account")
    slurm.add_argument("--job-name", default="quadruped_study", help="sbatch --job-name (default %(default)s)")
    slurm.add_argument("--sbatch", action="append", default=[], metavar="OPTION",
                       help="one more sbatch option, repeatable: --sbatch=--qos=low --sbatch=--constraint=avx2")
    slurm.add_argument("--sbatch-program", default="sbatch", help="the sbatch to call (default: sbatch on PATH)")
    slurm.add_argument("--dry-run", action="store_true", help="print the batch script; submit nothing")
    slurm.add_argument("--wait", action="store_true", help="wait until the array has ended (polling squeue), then plot")
    args = parser.parse_args(argv)
    if args.backend not in ("local", "slurm"):
        parser.error("unknown backend %r in --backend (local or slurm)" % args.backend)
    if args.backend == "local":
        given = [name for name, value in (("--partition", args.partition), ("--time", args.time),
                                          ("--cpus-per-task", args.cpus_per_task), ("--mem", args.mem),
                                          ("--account", args.account), ("--sbatch", args.sbatch),
                                          ("--dry-run", args.dry_run), ("--wait", args.wait)) if value]
        if given:
            parser.error("%s %s only for --backend slurm" % (", ".join(given), "is" if len(given) == 1 else "are"))
    if args.cpus_per_task is not None and args.cpus_per_task < 1:
        parser.error("--cpus-per-task must be >= 1, got %d" % args.cpus_per_task)
    for option in args.sbatch:
        if not option.startswith("-"):
            parser.error("--sbatch %r is not an sbatch option (write --sbatch=--name=value)" % option)
    if args.jobs is None and args.backend == "local":
        args.jobs = os.cpu_count() or 1
    # Preset values fill what was not given.
    directory = preset_directory()
    if args.preset not in preset_names(directory):
        parser.error("unknown --preset %r (the files of %s: %s)" % (args.preset, directory, ", ".join(preset_names(directory))))
    values, args.settings = load_preset(directory, args.preset)
    for key, value in values.items():
        if getattr(args, key) is None:
            setattr(args, key, value)
    for key in PRESET_GRID_KEYS + ("env_steps",):
        if getattr(args, key) is None:
            parser.error("--%s is not given and the %s preset has none" % (key.replace("_", "-"), args.preset))
    if args.jobs is not None and args.jobs < 1:
        parser.error("--jobs must be >= 1, got %d" % args.jobs)
    for task in split(args.tasks):
        if task not in ("walk", "run"):
            parser.error("unknown task %r in --tasks" % task)
    for condition in split(args.conditions):
        if condition not in CONDITIONS:
            parser.error("unknown condition %r in --conditions (%s)" % (condition, ", ".join(CONDITIONS)))
    if args.mirror_loss_weight is not None and not (args.mirror_loss_weight >= 0 and
                                                    args.mirror_loss_weight != float("inf")):
        parser.error("--mirror-loss-weight must be finite and >= 0, got %r" % args.mirror_loss_weight)
    return args


def run_name(task, condition, batch, seed):
    return "%s_%s_b%d_s%d" % (task, condition, batch, seed)


def command(args, train_move, task, condition, batch, seed, run_dir):
    cmd = [train_move]
    if args.settings:
        cmd += ["--config", os.path.join(os.path.abspath(args.output_dir), SETTINGS_FILE)]
    cmd += ["--task", task, "--condition", condition, "--batch-size", str(batch),
            "--seed", str(seed), "--env-steps", str(args.env_steps)]
    # The options the preset or the command line set; the others are the settings file's or
    # train_move's defaults.
    for flag, value in (("--gradient-steps", args.gradient_steps), ("--evaluation-interval", args.eval_interval),
                        ("--evaluation-episodes", args.eval_episodes), ("--episode-steps", args.episode_steps),
                        ("--min-replay-size", args.min_replay), ("--policy-layers", args.policy_layers),
                        ("--critic-layers", args.critic_layers), ("--num-samples", args.num_samples),
                        ("--learning-rate", None if args.learning_rate is None else repr(args.learning_rate)),
                        ("--checkpoint-every", args.checkpoint_every)):
        if value is not None:
            cmd += [flag, str(value)]
    cmd += ["--threads", "1", "--output-dir", run_dir, "--resume"]
    # Only the runs that read it: the others' configs (and their checkpoints) stay as they were.
    if condition == "mirror_loss" and args.mirror_loss_weight is not None:
        cmd += ["--mirror-loss-weight", repr(args.mirror_loss_weight)]
    return cmd + args.extra.split()


# The local backend's running train_move processes, so that a signal that stops this script
# stops them too (a train_move left behind would go on writing into a grid nobody watches).
_children = set()
_children_lock = threading.Lock()
_stopping = threading.Event()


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
        # Started and registered under the lock, so that stop_children sees every process.
        with _children_lock:
            if _stopping.is_set():
                return 128 + signal.SIGTERM, "", 0.0
            proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env)
            _children.add(proc)
        rc = proc.wait()
        with _children_lock:
            _children.discard(proc)
    with open(path) as log:
        log.seek(offset)
        output = log.read()
    return rc, output, time.time() - start


def summary_line(output):
    for line in reversed(output.splitlines()):
        if line.startswith("train_move:"):
            return line[len("train_move: "):]
    return output.strip().splitlines()[-1] if output.strip() else "(no output)"


def sbatch_line(option):
    """One #SBATCH line; a value with spaces is double-quoted (sbatch strips the quotes)."""
    if "\n" in option or '"' in option:
        sys.exit("run_study: sbatch option %r: newlines and double quotes cannot go into a batch script" % option)
    name, sep, value = option.partition("=")
    if sep and any(c.isspace() for c in value):
        return '#SBATCH %s="%s"' % (name, value)
    if not sep and any(c.isspace() for c in option):
        sys.exit("run_study: sbatch option %r has a space: write it --name=value" % option)
    return "#SBATCH " + option


def settings_text(args):
    """The preset's agent settings as the YAML file every run reads (train_move --config)."""
    import yaml  # Debian's python3-yaml
    return ("# run_study.py --preset %s: the agent settings of every run of this study\n" % args.preset +
            yaml.safe_dump(args.settings, default_flow_style=None, sort_keys=False))


def batch_script(args, grid, commands):
    """The job array: task i runs the grid's run i (the same train_move command as the local
    backend, with --resume), its output appended to the run's train.log."""
    output_dir = os.path.abspath(args.output_dir)
    options = ["--job-name=%s" % args.job_name,
               "--array=0-%d%s" % (len(grid) - 1, "" if args.jobs is None else "%%%d" % args.jobs),
               "--ntasks=1", "--cpus-per-task=%d" % (args.cpus_per_task or 1),
               "--output=%s/slurm/%%A_%%a.out" % output_dir,
               # A requeued (preempted, failed node) task starts this script again: the run resumes.
               "--requeue", "--open-mode=append"]
    for name in ("partition", "time", "mem", "account"):
        if getattr(args, name):
            options.append("--%s=%s" % (name, getattr(args, name)))
    options += args.sbatch
    lines = ["#!/bin/bash",
             "# run_study.py --backend slurm: %d runs of the %s preset in %s, one array task per run." % (
                 len(grid), args.preset, output_dir),
             "# Every path here must be the same on every node (a shared file system)."]
    lines += [sbatch_line(option) for option in options]
    lines += ["set -euo pipefail",
              "export OMP_NUM_THREADS=1"]
    lines += ['case "${SLURM_ARRAY_TASK_ID:?run_study: this is a Slurm array job script: submit it with sbatch}" in']
    for index, (g, cmd) in enumerate(zip(grid, commands)):
        run_dir = os.path.join(output_dir, run_name(*g))
        lines.append("  %d) run_dir=%s; cmd=(%s) ;;" % (index, shlex.quote(run_dir), " ".join(shlex.quote(c) for c in cmd)))
    lines += ['  *) echo "run_study: no run $SLURM_ARRAY_TASK_ID in this array (0-%d)" >&2; exit 2 ;;' % (len(grid) - 1),
              "esac",
              'if [ ! -x "${cmd[0]}" ]; then',
              '  echo "run_study: ${cmd[0]} is not an executable on $(hostname): train_move must be on a file system'
              ' every node sees, under the same path" >&2',
              "  exit 2",
              "fi"]
    if args.settings:
        # The settings the runs read, written by the first task that finds them missing (a dry
        # run's script stands on its own); the rename makes a half-written file impossible.
        settings = shlex.quote(os.path.join(output_dir, SETTINGS_FILE))
        lines += ["if [ ! -f %s ]; then" % settings,
                  "  mkdir -p %s" % shlex.quote(output_dir),
                  "  cat > %s.$SLURM_ARRAY_TASK_ID.$$ <<'RUN_STUDY_SETTINGS'" % settings]
        lines += settings_text(args).rstrip("\n").split("\n")
        lines += ["RUN_STUDY_SETTINGS",
                  "  mv -f %s.$SLURM_ARRAY_TASK_ID.$$ %s" % (settings, settings),
                  "fi"]
    lines += ['mkdir -p "$run_dir"',
              'printf \'$ %s   # slurm job %s_%s on %s, restart %s\\n\' "${cmd[*]}" "${SLURM_ARRAY_JOB_ID:-?}" '
              '"$SLURM_ARRAY_TASK_ID" "$(hostname)" "${SLURM_RESTART_COUNT:-0}" >> "$run_dir/train.log"',
              'exec "${cmd[@]}" >> "$run_dir/train.log" 2>&1',
              ""]
    return "\n".join(lines)


def last_output(run_dir):
    """The train.log of a run, from its last invocation on."""
    try:
        with open(os.path.join(run_dir, "train.log")) as log:
            text = log.read()
    except OSError:
        return ""
    at = text.rfind("\n$ ")
    return text[at + 1:] if at >= 0 else text


def wait_for_array(sbatch, job):
    """Polls squeue (beside sbatch) every 2 s until no task of the array is pending or running."""
    squeue = os.path.join(os.path.dirname(sbatch), "squeue")
    if not os.access(squeue, os.X_OK):
        squeue = shutil.which("squeue") or squeue
    errors = 0
    while True:
        proc = subprocess.run([squeue, "--noheader", "--array", "--jobs", job, "--format=%i %T"],
                              capture_output=True, text=True, check=False)
        if proc.returncode == 0 and not proc.stdout.strip():
            return
        if proc.returncode != 0:
            if "Invalid job id" in proc.stderr:  # ended and already purged by slurmctld
                return
            errors += 1
            if errors >= 30:
                sys.exit("run_study: squeue keeps failing while waiting for job %s: %s" % (job, proc.stderr.strip()))
        else:
            errors = 0
        time.sleep(2)


def submit_slurm(args, grid, commands):
    """Submits (or with --dry-run prints) the array. Returns the number of runs not finished
    (with --wait), 0 after a plain submission, or None for a dry run."""
    script = batch_script(args, grid, commands)
    if args.dry_run:
        sys.stdout.write(script)
        return None
    sbatch = shutil.which(args.sbatch_program)
    if sbatch is None:
        print("run_study: --backend slurm needs sbatch (Slurm's client; Debian package slurm-client): %r not found%s"
              % (args.sbatch_program, " on PATH" if os.sep not in args.sbatch_program else ""), file=sys.stderr)
        sys.exit(2)
    slurm_dir = os.path.join(os.path.abspath(args.output_dir), "slurm")
    os.makedirs(slurm_dir, exist_ok=True)
    path = os.path.join(slurm_dir, "study.sbatch")
    with open(path + ".tmp", "w") as f:
        f.write(script)
    os.replace(path + ".tmp", path)
    cmd = [sbatch, "--parsable", path]
    print("run_study: %d runs (%s preset) as one Slurm job array: %s" % (len(grid), args.preset, " ".join(cmd)), flush=True)
    start = time.time()
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
    # --parsable prints "jobid[;cluster]".
    job = proc.stdout.strip().split(";")[0]
    if proc.returncode != 0 or not job.isdigit():
        sys.exit("run_study: sbatch failed (rc=%d): %s" % (proc.returncode,
                                                           (proc.stderr + proc.stdout).strip() or "no output"))
    print("run_study: submitted job array %s; each task logs to its run's train.log and to %s/%s_<task>.out"
          % (job, slurm_dir, job), flush=True)
    if not args.wait:
        print("run_study: watch it with `squeue -j %s`; when it has ended, `plot_study.py %s` draws the figures "
              "(submitting again resumes unfinished runs and skips finished ones)" % (job, args.output_dir), flush=True)
        return 0
    wait_for_array(sbatch, job)
    failed = 0
    for done, g in enumerate(grid, 1):
        run_dir = os.path.join(args.output_dir, run_name(*g))
        output = last_output(run_dir)
        finished = os.path.exists(os.path.join(run_dir, "done"))
        failed += not finished
        status = "skipped (done)" if "is done already" in output else ("ok" if finished else "FAILED")
        print("[%d/%d] %s: %s: %s" % (done, len(grid), run_name(*g), status, summary_line(output)), flush=True)
    print("run_study: job array %s ended: %d of %d runs finished in %.0f s%s" % (
        job, len(grid) - failed, len(grid), time.time() - start, "" if not failed else ", %d FAILED" % failed),
        flush=True)
    return failed


def stop_children(signum, frame):
    """The local backend's signal handler: stops every running train_move (SIGTERM, then waits
    for it), says so, and exits with 128 + signum."""
    _stopping.set()
    with _children_lock:
        procs = list(_children)
    for proc in procs:
        proc.terminate()
    for proc in procs:
        proc.wait()
    print("run_study: stopped by signal %d; %d running train_move process%s stopped; the same command resumes "
          "the grid from the runs' last checkpoints" % (signum, len(procs), "" if len(procs) == 1 else "es"),
          flush=True)
    os._exit(128 + signum)


def run_local(args, grid, commands):
    """Runs the grid here, --jobs at a time. Returns the number of failed runs."""
    for signum in (signal.SIGTERM, signal.SIGHUP, signal.SIGINT):
        signal.signal(signum, stop_children)
    print("run_study: %d runs (%s preset), %d at a time, in %s" % (len(grid), args.preset, args.jobs, args.output_dir),
          flush=True)
    failed = 0
    start = time.time()
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = {}
        for g, cmd in zip(grid, commands):
            run_dir = os.path.join(args.output_dir, run_name(*g))
            futures[pool.submit(run_one, cmd, run_dir)] = g
        for done, future in enumerate(concurrent.futures.as_completed(futures), 1):
            g = futures[future]
            rc, output, seconds = future.result()
            status = "skipped (done)" if "is done already" in output else ("ok" if rc == 0 else "FAILED rc=%d" % rc)
            failed += rc != 0
            print("[%d/%d] %s: %s in %.0f s: %s" % (done, len(grid), run_name(*g), status, seconds, summary_line(output)),
                  flush=True)
    print("run_study: %d of %d runs finished in %.0f s%s" % (len(grid) - failed, len(grid), time.time() - start,
                                                            "" if not failed else ", %d FAILED" % failed), flush=True)
    return failed


def main(argv):
    args = parse_args(argv)
    train_move = os.path.abspath(find_executable("train_move", args.train_move))
    grid = [(t, c, b, s) for t in split(args.tasks) for b in split(args.batches, int)
            for c in split(args.conditions) for s in split(args.seeds, int)]
    if not grid:
        sys.exit("run_study: the grid is empty (--tasks %r, --batches %r, --conditions %r, --seeds %r)"
                 % (args.tasks, args.batches, args.conditions, args.seeds))
    output_dir = os.path.abspath(args.output_dir) if args.backend == "slurm" else args.output_dir
    commands = [command(args, train_move, *g, os.path.join(output_dir, run_name(*g))) for g in grid]
    if args.backend == "slurm" and args.dry_run:
        submit_slurm(args, grid, commands)
        return 0

    os.makedirs(args.output_dir, exist_ok=True)
    # The preset's agent settings, which every run reads (train_move --config).
    if args.settings:
        with open(os.path.join(args.output_dir, SETTINGS_FILE + ".tmp"), "w") as f:
            f.write(settings_text(args))
        os.replace(os.path.join(args.output_dir, SETTINGS_FILE + ".tmp"), os.path.join(args.output_dir, SETTINGS_FILE))

    # The grid, its budgets and settings, for the record (and the plot's title).
    manifest = {key: getattr(args, key) for key in PRESET_GRID_KEYS + PRESET_RUN_KEYS + OVERRIDE_KEYS}
    manifest.update(preset=args.preset, settings=args.settings, runs=[run_name(*g) for g in grid], extra=args.extra,
                    backend=args.backend)
    with open(os.path.join(args.output_dir, "study.json.tmp"), "w") as f:
        json.dump(manifest, f, indent=1)
    os.replace(os.path.join(args.output_dir, "study.json.tmp"), os.path.join(args.output_dir, "study.json"))

    if args.backend == "slurm":
        failed = submit_slurm(args, grid, commands)
        if not args.wait:
            return 0
    else:
        failed = run_local(args, grid, commands)

    if not args.no_plot and failed == 0:
        plot = args.plot_study or os.path.join(os.path.dirname(os.path.abspath(__file__)), "plot_study.py")
        rc = subprocess.run([sys.executable, plot, args.output_dir], check=False).returncode
        if rc != 0:
            print("run_study: plot_study.py failed (rc=%d)" % rc, file=sys.stderr)
            return 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
