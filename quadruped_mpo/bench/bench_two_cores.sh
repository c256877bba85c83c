#!/usr/bin/env bash
# One training run on one core and on two: the wall time of a default walk run (normal MPO, seed
# 0, evaluation blocks included) in-process (train_move) and through the ROS graph (train.launch),
# on the lockstep schedule with 1 and 2 learner threads and on the pipelined one (the gradient
# steps on a worker thread while the environment steps on) with 1 and 2, each as a share of the
# 1-thread lockstep run's time. Runs one after another; run it on a quiet machine.
# Usage (from a built workspace, devel/setup.bash sourced):
#   bash quadruped_mpo/bench/bench_two_cores.sh [IN_PROCESS_ENV_STEPS [ROS_ENV_STEPS]]
# defaults: 100000 and 30000. QUADRUPED_BENCH_PORT picks the master port (default 11392).
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
steps=${1:-100000}
ros_steps=${2:-30000}
port=${QUADRUPED_BENCH_PORT:-11392}
export ROS_MASTER_URI=http://localhost:$port
work=$(mktemp -d /tmp/bench_two_cores.XXXXXX)
trap 'rm -rf "$work"' EXIT
now() { date +%s.%N; }
share() { awk -v t="$1" -v b="$2" 'BEGIN { printf "%.3f", t / b }'; }

echo "bench_two_cores: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores; walk, normal, seed 0"

# In-process: SCHEDULE THREADS -> seconds.
inprocess() {
  local start end
  start=$(now)
  rosrun quadruped_mpo train_move --task walk --condition normal --seed 0 --env-steps "$steps" \
    --schedule "$1" --threads "$2" --output-dir "$work/train_move_$1_$2" --quiet
  end=$(now)
  awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }'
}
base=$(inprocess lockstep 1)
printf 'train_move, %d env steps: lockstep, 1 thread   %7.1f s  1.000\n' "$steps" "$base"
for run in "lockstep 2" "pipelined 1" "pipelined 2"; do
  set -- $run
  t=$(inprocess "$1" "$2")
  printf 'train_move, %d env steps: %-9s %d thread%s %7.1f s  %s\n' "$steps" "$1" "$2" "$([ "$2" = 1 ] && echo ' ' || echo s)" "$t" "$(share "$t" "$base")"
done

# Through the graph: MODE THREADS -> seconds of the whole roslaunch (start-up included).
graph() {
  local name=ros_$1_$2 start end
  printf 'threads: %s\ncheckpoint_every_steps: 0\n' "$2" >"$work/$name.yaml"
  start=$(now)
  if ! roslaunch -p "$port" quadruped_launch train.launch task:=walk condition:=normal seed:=0 mode:="$1" \
      max_environment_steps:="$ros_steps" config:="$work/$name.yaml" output_dir:="$work/$name" >"$work/$name.log" 2>&1 ||
      ! grep -q "^reason=the budget was reached" "$work/$name/done"; then
    echo "bench_two_cores: the graph run $name failed; its log:" >&2
    tail -30 "$work/$name.log" >&2
    exit 1
  fi
  end=$(now)
  awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }'
}
ros_base=$(graph lockstep 1)
printf 'train.launch, %d env steps: lockstep, 1 thread   %7.1f s  1.000\n' "$ros_steps" "$ros_base"
for run in "lockstep 2" "pipelined 2"; do
  set -- $run
  t=$(graph "$1" "$2")
  printf 'train.launch, %d env steps: %-9s %d threads %7.1f s  %s\n' "$ros_steps" "$1" "$2" "$t" "$(share "$t" "$ros_base")"
done
