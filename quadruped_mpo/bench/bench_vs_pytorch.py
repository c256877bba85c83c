#!/usr/bin/python3
"""The speed table of the README's Benchmarks, in one command: the MPO learner step against
PyTorch's (shared/bench/torch_mpo_step.py), interleaved, with every thread pool pinned.

    bench_vs_pytorch.py [--runs 10] [--batches 256,512] [--steps 20] [--cpus 0,1]
                        [--bench devel/lib/quadruped_mpo/bench_mpo_step]
                        [--torch-script ../shared/bench/torch_mpo_step.py] [--markdown FILE]
                        [--bfloat16] [--no-torch] [--precision float32|float32_onednn|float32_mixed]

What it measures, each figure as min / median / max over --runs runs:
- one thread, per batch size: bench_mpo_step (normal) and the PyTorch step, alternately (run r of
  one right after run r of the other, the order swapped every run, so that a slow spell of the
  machine falls on both), each pinned to the first of --cpus with OMP_NUM_THREADS,
  OPENBLAS_NUM_THREADS and MKL_NUM_THREADS at 1 (PyTorch also torch.set_num_threads(1) through the
  script's --threads 1);
- the kernel OpenBLAS picked for PyTorch (OPENBLAS_VERBOSE=2 makes it say so as it loads);
- the core's GEMM peak: OpenBLAS sgemm (numpy, 2048^3, one thread, best of 5) and Eigen's, as
  bench_mpo_step --gemm-peak measures it; the step's GFLOP/s against it (FLOPs counted from the
  layer sizes, see step_gflop);
- two threads: bench_mpo_step --threads 2 on both --cpus against --threads 1, interleaved, and the
  ceiling two threads could reach here: two one-thread processes at once, one per core (the sum of
  their rates over one process's alone);
- with --bfloat16: bench_mpo_step --precision bfloat16 against float32, interleaved, on 1 and 2
  threads (the avx512_bf16 products of product_precision.h; needs such a CPU);
- --no-torch leaves out PyTorch and the two-thread table (the bfloat16 table alone, quickly);
- --precision float32_onednn: the project's step (against PyTorch and on two threads) with its
  float32 products through oneDNN's sgemm, and its peak oneDNN's (bench_gemm_ceiling's 2048^3 row);
  --precision float32_mixed: through each shape's kernel (OpenBLAS's for the large products,
  oneDNN's for the rest), and the peak the higher of the two.
The machine should be otherwise idle: the script cannot tell a busy machine from a slow one, but it
prints the load average before and after.
"""

import argparse
import os
import re
import statistics
import subprocess
import sys
import time

RATE = re.compile(r"([0-9.]+) gradient steps/s")
PINNED_ENV = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


def step_gflop(batch, samples=20, obs=78, act=12, policy=(256, 256, 256), critic=(512, 512, 256)):
    """GFLOP of one normal step (2 per multiply-add), counting the products of MpoLearner::update:
    the target policy at s', the target critic at N samples per state (its observation share of
    the first layer once per state), the critic fit (forward, weight and input gradients; no input
    gradient for the first layer), the policy's forward and backward likewise, and the policy
    mirror error statistic (two policy passes over 64 states). Elementwise work is left out."""
    def macs(sizes):
        return sum(a * b for a, b in zip(sizes[:-1], sizes[1:]))
    pol = (obs,) + tuple(policy) + (2 * act,)
    cri = (obs + act,) + tuple(critic) + (1,)
    pol_macs, cri_macs = macs(pol), macs(cri)
    first_pol, first_cri = pol[0] * pol[1], cri[0] * cri[1]
    target_policy = batch * pol_macs
    target_critic = batch * obs * cri[1] + samples * batch * (cri_macs - obs * cri[1])
    critic_fit = batch * (3 * cri_macs - first_cri)
    policy_fit = batch * (3 * pol_macs - first_pol)
    mirror_error = 2 * min(batch, 64) * pol_macs  # on the batch's first 64 next states
    return 2.0 * (target_policy + target_critic + critic_fit + policy_fit + mirror_error) / 1e9


def preset_sizes(bench):
    """The default preset's policy_layers, critic_layers and num_samples, as bench_mpo_step --help
    prints them (its defaults are MpoConfig's: one source)."""
    out = subprocess.run([bench, "--help"], capture_output=True, text=True, check=False)
    found = {}
    for flag, key in (("--policy-layers", "policy_layers"), ("--critic-layers", "critic_layers"),
                      ("--num-samples", "num_samples")):
        m = re.search(re.escape(flag) + r" \S+\s+.*\(([0-9,]+)\)", out.stdout)
        if m is None:
            sys.exit("bench_vs_pytorch: %s --help does not give the default of %s:\n%s" % (bench, flag, out.stdout))
        found[key] = m.group(1)
    return found


def split_sizes(text):
    sizes = [int(part) for part in text.split(",") if part]
    if not sizes or min(sizes) < 1:
        sys.exit("bench_vs_pytorch: layer sizes must be positive integers, got %r" % text)
    return sizes


def pinned_env(extra_env=None):
    """This process's environment with every thread pool at one thread (and extra_env)."""
    env = dict(os.environ)
    env.update(PINNED_ENV)
    env.update(extra_env or {})
    return env


def run(cmd, cpus, extra_env=None):
    out = subprocess.run(["taskset", "-c", cpus] + cmd, capture_output=True, text=True, env=pinned_env(extra_env),
                         check=False)
    if out.returncode != 0:
        sys.exit("bench_vs_pytorch: %s failed (exit %d):\n%s" % (" ".join(cmd), out.returncode, out.stderr))
    return out.stdout + out.stderr


def rate(text, what):
    found = RATE.findall(text)
    if not found:
        sys.exit("bench_vs_pytorch: no 'gradient steps/s' in the output of %s:\n%s" % (what, text))
    return float(found[-1])


def spread(values):
    return min(values), statistics.median(values), max(values)


def fmt(values):
    lo, med, hi = spread(values)
    return "%.1f / %.1f / %.1f" % (lo, med, hi)


def openblas_sgemm_peak(cpu):
    code = ("import numpy as np, time\n"
            "a = np.random.rand(2048, 2048).astype(np.float32); b = a.copy(); a @ b\n"
            "best = 0.0\n"
            "for _ in range(5):\n"
            "    t = time.perf_counter(); a @ b; best = max(best, 2 * 2048 ** 3 / (time.perf_counter() - t) / 1e9)\n"
            "print('%.1f' % best)\n")
    return float(run(["/usr/bin/python3", "-c", code], cpu).split()[-1])


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    repo = os.path.abspath(os.path.join(here, "..", ".."))
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--batches", default="256,512")
    parser.add_argument("--steps", type=int, default=20, help="timed gradient steps per run (each side)")
    parser.add_argument("--cpus", default="0,1", help="two CPUs: the first for one-thread runs, both for two")
    parser.add_argument("--bench", default=os.path.join(repo, "devel", "lib", "quadruped_mpo", "bench_mpo_step"))
    parser.add_argument("--torch-script", default=os.path.join(repo, "..", "shared", "bench", "torch_mpo_step.py"))
    parser.add_argument("--markdown", help="also write the table to this file")
    parser.add_argument("--bfloat16", action="store_true", help="also bfloat16 products against float32")
    parser.add_argument("--no-torch", action="store_true", help="no PyTorch rows and no two-thread table")
    parser.add_argument("--precision", default="float32", choices=("float32", "float32_onednn", "float32_mixed"),
                        help="the project's float32 products: Eigen's (float32), oneDNN's sgemm, or each shape's "
                        "kernel of OpenBLAS's and oneDNN's")
    parser.add_argument("--policy-layers", help="policy hidden sizes A,B,... (default: the default preset's, from "
                        "bench_mpo_step --help)")
    parser.add_argument("--critic-layers", help="critic hidden sizes (default: the default preset's)")
    parser.add_argument("--num-samples", type=int, help="action samples per state (default: the default preset's)")
    parser.add_argument("--reference", action="store_true", help="the reference sizes: policy 256,256,256, "
                        "critic 512,512,256")
    args = parser.parse_args()
    cpus = args.cpus.split(",")
    if args.runs < 1 or len(cpus) != 2:
        parser.error("--runs must be >= 1 and --cpus two CPUs, got %d and %r" % (args.runs, args.cpus))
    for path, flag in ((args.bench, "--bench"), (args.torch_script, "--torch-script")):
        if flag == "--torch-script" and args.no_torch:
            continue
        if not os.path.exists(path):
            parser.error("%s: %s does not exist" % (flag, path))
    batches = [int(b) for b in args.batches.split(",")]
    sizes = preset_sizes(args.bench)
    if args.reference:
        sizes.update(policy_layers="256,256,256", critic_layers="512,512,256")
    for key in ("policy_layers", "critic_layers", "num_samples"):
        if getattr(args, key) is not None:
            sizes[key] = str(getattr(args, key))
    policy, critic = tuple(split_sizes(sizes["policy_layers"])), tuple(split_sizes(sizes["critic_layers"]))
    samples = int(sizes["num_samples"])
    gflop = lambda b: step_gflop(b, samples=samples, policy=policy, critic=critic)
    ours = lambda b, t, p=args.precision: [args.bench, "--mode", "normal", "--batch", str(b), "--threads", str(t),
                                      "--steps", str(args.steps), "--precision", p,
                                      "--policy-layers", sizes["policy_layers"], "--critic-layers", sizes["critic_layers"],
                                      "--num-samples", str(samples)]
    theirs = lambda b: ["/usr/bin/python3", args.torch_script, "--batch", str(b), "--threads", "1", "--steps", str(args.steps),
                        "--policy", sizes["policy_layers"], "--critic", sizes["critic_layers"], "--samples", str(samples)]
    load_before = os.getloadavg()

    # The kernel OpenBLAS picked, and the GEMM peaks of one core.
    if not args.no_torch:
        verbose = run(theirs(batches[0])[:2] + ["--batch", "16", "--threads", "1", "--steps", "1"], cpus[0],
                      {"OPENBLAS_VERBOSE": "2"})
        core = re.search(r"Core: (\S+)", verbose)
        kernel = core.group(1) if core else "not reported (is PyTorch using OpenBLAS?)"
        blas_peak = openblas_sgemm_peak(cpus[0])
    eigen_peak = float(re.search(r"([0-9.]+) GFLOP/s", run([args.bench, "--gemm-peak"], cpus[0])).group(1))
    peak = eigen_peak if args.no_torch else max(blas_peak, eigen_peak)
    onednn_peak = None
    if args.precision in ("float32_onednn", "float32_mixed"):
        # bench_gemm_ceiling's first row: each kernel's 2048^3 rate, Eigen's, oneDNN's, OpenBLAS's.
        ceiling = os.path.join(os.path.dirname(args.bench), "bench_gemm_ceiling")
        found = re.search(r"peak: 2048\^3.*?([0-9.]+)\s+([0-9.]+)\s+([0-9.]+)\s+GFLOP/s", run([ceiling], cpus[0]))
        if not found:
            sys.exit("bench_vs_pytorch: no peak row in the output of %s" % ceiling)
        onednn_peak = float(found.group(2))
        peak = max(peak, onednn_peak)
        if args.precision == "float32_mixed":
            peak = max(peak, float(found.group(3)))

    rows, two, low = [], [], []
    for b in batches if args.bfloat16 else []:
        # float32 and bfloat16 alternately, the order swapped every run, on 1 thread and on 2.
        for t, where in ((1, cpus[0]), (2, args.cpus)):
            f32, bf16 = [], []
            for r in range(args.runs):
                pair = [(f32, ours(b, t)), (bf16, ours(b, t, "bfloat16"))]
                for into, cmd in (pair if r % 2 == 0 else pair[::-1]):
                    into.append(rate(run(cmd, where), " ".join(cmd)))
            low.append((b, t, f32, bf16))
            print("batch %d, %d thread(s): float32 %s, bfloat16 %s gradient steps/s" % (b, t, fmt(f32), fmt(bf16)),
                  flush=True)
    for b in [] if args.no_torch else batches:
        mine, torch_rates = [], []
        for r in range(args.runs):
            pair = [("mine", ours(b, 1)), ("torch", theirs(b))]
            for who, cmd in (pair if r % 2 == 0 else pair[::-1]):
                (mine if who == "mine" else torch_rates).append(rate(run(cmd, cpus[0]), " ".join(cmd)))
        rows.append((b, mine, torch_rates))
        print("batch %d, 1 thread: project %s, PyTorch %s gradient steps/s (min / median / max of %d)" %
              (b, fmt(mine), fmt(torch_rates), args.runs), flush=True)
    for b in [] if args.no_torch else batches:
        one, both, pair_sum = [], [], []
        for r in range(args.runs):
            one.append(rate(run(ours(b, 1), cpus[0]), "1 thread"))
            both.append(rate(run(ours(b, 2), args.cpus), "2 threads"))
            # The ceiling: two one-thread processes at once, one per core.
            procs = [subprocess.Popen(["taskset", "-c", c] + ours(b, 1), stdout=subprocess.PIPE, text=True,
                                      env=pinned_env()) for c in cpus]
            pair_sum.append(sum(rate(p.communicate()[0], "pair") for p in procs))
        two.append((b, one, both, pair_sum))
        print("batch %d: 1 thread %s, 2 threads %s, two 1-thread processes together %s" %
              (b, fmt(one), fmt(both), fmt(pair_sum)), flush=True)

    flags = " ".join(f for f, on in (("--bfloat16", args.bfloat16), ("--no-torch", args.no_torch),
                                      ("--reference", args.reference),
                                      ("--precision " + args.precision, args.precision != "float32")) if on)
    lines = [
        "Measured %s by `quadruped_mpo/bench/bench_vs_pytorch.py --runs %d --steps %d%s` (load average %.2f before, "
        "%.2f after). Networks: policy %s, critic %s, N %d, normal MPO; "
        "min / median / max of %d interleaved runs each; threads pinned (taskset, OMP/OPENBLAS/MKL_NUM_THREADS=1, "
        "torch.set_num_threads(1))." % (time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), args.runs, args.steps,
                                        " " + flags if flags else "", load_before[0], os.getloadavg()[0],
                                        sizes["policy_layers"], sizes["critic_layers"], samples, args.runs),
        "",
    ]
    onednn_text = ", oneDNN %.1f GFLOP/s" % onednn_peak if onednn_peak is not None else ""
    if args.no_torch:
        lines += ["One core's sgemm peak: Eigen %.1f GFLOP/s%s." % (eigen_peak, onednn_text)]
    else:
        lines += [
            "OpenBLAS kernel (PyTorch's BLAS): %s. One core's sgemm peak: OpenBLAS %.1f GFLOP/s, Eigen %.1f GFLOP/s%s." %
            (kernel, blas_peak, eigen_peak, onednn_text),
            "",
            "| batch | project, steps/s | PyTorch, steps/s | ratio to PyTorch's median | ratio to PyTorch's best | "
            "GFLOP per step | project GFLOP/s (median) | share of the sgemm peak |",
            "|---|---|---|---|---|---|---|---|",
        ]
    for b, mine, torch_rates in rows:
        g = gflop(b)
        med = statistics.median(mine)
        lines.append("| %d | %s | %s | %.2fx | %.2fx | %.2f | %.0f | %.0f%% |" %
                     (b, fmt(mine), fmt(torch_rates), med / statistics.median(torch_rates), med / max(torch_rates),
                      g, med * g, 100 * med * g / peak))
    if two:
        lines += ["", "| batch | 1 thread | 2 threads | speed-up (medians) | two 1-thread processes at once (sum) | "
                  "ceiling (sum / 1 thread, medians) |", "|---|---|---|---|---|---|"]
    for b, one, both, pair_sum in two:
        lines.append("| %d | %s | %s | %.2fx | %s | %.2fx |" %
                     (b, fmt(one), fmt(both), statistics.median(both) / statistics.median(one), fmt(pair_sum),
                      statistics.median(pair_sum) / statistics.median(one)))
    if low:
        lines += ["", "| batch | threads | float32, steps/s | bfloat16, steps/s | bfloat16 / float32 (medians) | "
                  "bfloat16 step GFLOP/s (median) | per core, against one core's float32 sgemm peak |", "|---|---|---|---|---|---|---|"]
    for b, t, f32, bf16 in low:
        g, med = gflop(b), statistics.median(bf16)
        lines.append("| %d | %d | %s | %s | %.2fx | %.0f | %.0f%% |" %
                     (b, t, fmt(f32), fmt(bf16), med / statistics.median(f32), med * g, 100 * med * g / t / peak))
    table = "\n".join(lines) + "\n"
    print("\n" + table)
    if args.markdown:
        with open(args.markdown, "w") as out:
            out.write(table)


if __name__ == "__main__":
    main()
