#!/usr/bin/env bash
# Rates of the whole training graph (train.launch: sim, symmetry node, learner) started with
# roslaunch on a private master port; each run ends on its own and the learner's done marker gives
# its rates (over the time after its start-up waits):
#   1. lockstep, learning off (~learning false): environment steps per second through the graph
#      (step message -> policy -> action message -> MuJoCo step, per step); 1b. the same with two
#      sims feeding the learner at once;
#   2. lockstep, learning on: environment and gradient steps per second (the gradient steps run
#      between step and action, learner_steps_per_env_step of them per env step once the replay is ready);
#   3. free-running: the learner thread's gradient steps per second while the sim runs paced at
#      the paper's 1000 steps per 30 s;
# and, for comparison, the in-process runner (train_move) with the settings of run 2.
# Usage (from a built workspace, devel/setup.bash sourced):
#   bash quadruped_mpo/bench/bench_learner_graph.sh [ENV_STEPS [POLICY_LAYERS CRITIC_LAYERS [BATCH]]]
# defaults: 5000 env steps, the train.launch networks 64,64 / 128,128, batch 256 (reference sizes:
# 256,256,256 512,512,256). QUADRUPED_BENCH_PORT picks the master port (default 11391).
set -euo pipefail
steps=${1:-5000}
policy=${2:-64,64}
critic=${3:-128,128}
batch=${4:-256}
port=${QUADRUPED_BENCH_PORT:-11391}
free_seconds=${QUADRUPED_BENCH_FREE_SECONDS:-30}
export ROS_MASTER_URI=http://localhost:$port
work=$(mktemp -d /tmp/bench_learner_graph.XXXXXX)
trap 'rm -rf "$work"' EXIT

# A value of the learner's done marker.
field() { sed -n "s/^$2=//p" "$1/done"; }

# One run of train.launch: NAME, the learner's settings beyond the benchmark's sizes (YAML lines,
# '' for none; written to $work/NAME.yaml for config:=), then train.launch arguments; its log in
# $work/NAME.log.
run() {
  local name=$1 settings=$2
  shift 2
  printf 'evaluation_interval: 0\npolicy_layers: [%s]\ncritic_layers: [%s]\nbatch_size: %s\nstatistics_period: 0\n%s\n' \
    "$policy" "$critic" "$batch" "$settings" >"$work/$name.yaml"
  if ! roslaunch -p "$port" quadruped_launch train.launch output_dir:="$work/$name" episode_steps:=1000 \
      config:="$work/$name.yaml" "$@" >"$work/$name.log" 2>&1 || [ ! -f "$work/$name/done" ]; then
    echo "bench_learner_graph: run '$name' failed; its log:" >&2
    tail -30 "$work/$name.log" >&2
    exit 1
  fi
}

echo "bench_learner_graph: $steps env steps per run, networks $policy / $critic, batch $batch, $(nproc) cores"

run off 'learning: false' max_environment_steps:="$steps"
printf '1. lockstep, learning off:  %8.1f env steps/s through the graph\n' "$(field "$work/off" environment_steps_per_second)"

# The same with two sims feeding the learner at once (each one of the agent's actors).
run off2 'learning: false' max_environment_steps:="$steps" num_sims:=2
printf '1b. the same, two sims:     %8.1f env steps/s through the graph\n' "$(field "$work/off2" environment_steps_per_second)"

run lockstep '' max_environment_steps:="$steps"
printf '2. lockstep, learning on:   %8.1f env steps/s, %7.2f gradient steps/s (%s gradient steps)\n' \
  "$(field "$work/lockstep" environment_steps_per_second)" "$(field "$work/lockstep" gradient_steps_per_second)" \
  "$(field "$work/lockstep" gradient_steps)"

# Free-running: min replay reached after 1000 steps (30 s at the pace) would leave little time;
# start learning at 200 transitions instead.
free_steps=$(awk -v s="$free_seconds" 'BEGIN { printf "%d", s * 1000 / 30 }')
run free 'min_replay_size: 200' mode:=free max_environment_steps:="$free_steps"
printf '3. free, sim paced 33.3/s:  %8.1f env steps/s, %7.2f gradient steps/s on the learner thread\n' \
  "$(field "$work/free" environment_steps_per_second)" "$(field "$work/free" gradient_steps_per_second)"

# The in-process runner with run 2's settings.
start=$(date +%s.%N)
rosrun quadruped_mpo train_move --condition augmented --batch-size "$batch" --env-steps "$steps" \
  --evaluation-interval 0 --policy-layers "$policy" --critic-layers "$critic" --output-dir "$work/inprocess" --quiet
end=$(date +%s.%N)
awk -v a="$start" -v b="$end" -v n="$steps" -v g="$(field "$work/lockstep" gradient_steps)" \
  'BEGIN { printf "4. in-process (train_move): %8.1f env steps/s, %7.2f gradient steps/s (incl. start-up)\n", n / (b - a), g / (b - a) }'
