#!/usr/bin/env bash
# The README's main job: set up and build, then a short visible training run of MPO with mirrored
# data on the quadruped's walk task through the ROS graph (roslaunch train.launch: sim, symmetry
# node, learner in lockstep, two learner threads), and its learning curve.
# Leaves learning_curve.csv, learning_curve.png and checkpoint.bin in the results directory it
# names at the end (default results/main_job/ in the repository; QUADRUPED_RESULTS_DIR overrides).
# QUADRUPED_TRAIN_ENV_STEPS sets the budget (default 40000 environment steps: a few minutes on 2
# cores). The study itself: rosrun quadruped_mpo run_study.py --preset study --output-dir DIR.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bash "$repo/launch_scripts/scripts/setup.sh"
# Debian's python3 (catkin, matplotlib), not a pyenv one found earlier on PATH.
export PATH=/usr/bin:/bin:$PATH
cd "$repo"
set +u; source devel/setup.bash; set -u

results=${QUADRUPED_RESULTS_DIR:-$repo/results/main_job}
env_steps=${QUADRUPED_TRAIN_ENV_STEPS:-40000}
# Two learner threads: 1.1-1.4x faster than one on a 2-core Zen 5, 8% slower on a 2-core Skylake
# whose sim shared the second core (README, Benchmarks); the curve is the same for any count.
threads=${QUADRUPED_TRAIN_THREADS:-2}
echo "train: walk, augmented, the project's defaults, seed 0, ${env_steps} environment steps, ${threads} learner threads -> ${results}"

# A fresh run each time (resume:=auto would continue an earlier one instead), through the ROS
# graph: roslaunch starts a master if none runs, the sim in lockstep, the symmetry node and the
# learner (the same Agent as the in-process runner train_move: same seed, same curve); the
# learner ends the launch once the budget is reached, after its checkpoint. Every hyper-parameter
# is the project's default (`train_move --help` lists them; config:=.../config/paper.yaml gives the
# paper's MPO); the learner's threads and checkpoint cadence come from this run's config file.
rm -rf "$results"
mkdir -p "$results"
printf 'threads: %s\ncheckpoint_every_steps: 10000\n' "$threads" >"$results/learner.yaml"
roslaunch quadruped_launch train.launch task:=walk condition:=augmented seed:=0 \
  max_environment_steps:="$env_steps" config:="$results/learner.yaml" output_dir:="$results"
if ! grep -q "^reason=the budget was reached" "$results/done" 2>/dev/null; then
  echo "train: the learner did not finish its budget (see the log above and $results/done)" >&2
  exit 1
fi
# The in-process runner does the same run without ROS:
#   rosrun quadruped_mpo train_move --task walk --condition augmented --seed 0 \
#     --env-steps "$env_steps" --output-dir DIR

# The learning curve as a picture, headless.
MPLBACKEND=Agg rosrun quadruped_mpo plot_study.py "$results" --output "$results/learning_curve.png"

echo "train: results in $results:"
echo "  learning_curve.csv  (one row per episode; the last row of each evaluation block carries its
                       evaluation_mean_return, righting_rate and upright_return)"
echo "  learning_curve.png  (returns against gradient steps above, the righting rate below)"
echo "  checkpoint.bin      (agent checkpoint: learner, replay, counters)"
