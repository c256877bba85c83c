#!/usr/bin/env bash
# CPU of each process of a headless lockstep training graph (train.launch, learning on) and of the
# same graph with its visual part (visual:=true: the sims' robot topics, the robot_state_publishers,
# the mirrored twin), measured with pidstat over the same window of each run.
# Usage (from a built workspace, devel/setup.bash sourced; needs pidstat from sysstat):
#   quadruped_mpo/bench/bench_graph_cpu.sh [SECONDS [WARMUP]]   (defaults 30 and 15)
# Prints, per run, each process's mean %CPU (100 = one core) and their sum.
# QUADRUPED_BENCH_PORT picks the master port (default 11392).
set -euo pipefail
seconds=${1:-30}
warmup=${2:-15}
port=${QUADRUPED_BENCH_PORT:-11392}
export ROS_MASTER_URI=http://localhost:$port
command -v pidstat >/dev/null || { echo "bench_graph_cpu: pidstat not found (apt-get install sysstat)" >&2; exit 2; }
work=$(mktemp -d /tmp/bench_graph_cpu.XXXXXX)
launch_pid=
cleanup() {
  if [ -n "$launch_pid" ] && kill -0 "$launch_pid" 2>/dev/null; then
    kill -INT "$launch_pid"
    wait "$launch_pid" || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT

# The processes roslaunch started, and itself.
graph_pids() {
  echo "$launch_pid"
  pgrep -P "$launch_pid" || true
}

measure() {
  local name=$1
  shift
  echo "statistics_period: 0" >"$work/learner.yaml"
  roslaunch -p "$port" quadruped_launch train.launch output_dir:="$work/$name" max_environment_steps:=0 \
    config:="$work/learner.yaml" "$@" >"$work/$name.log" 2>&1 &
  launch_pid=$!
  sleep "$warmup"
  local pids
  pids=$(graph_pids | paste -sd, -)
  # One line per process: its mean %CPU over the window, by command name.
  LC_ALL=C pidstat -u -p "$pids" "$seconds" 1 | awk -v run="$name" '
    /^Average:/ && $0 !~ /%CPU/ { cpu[$NF] += $(NF-2); total += $(NF-2) }
    END { for (c in cpu) printf "%-10s %-24s %6.1f\n", run, c, cpu[c]; printf "%-10s %-24s %6.1f\n", run, "(all)", total }' | sort
  kill -INT "$launch_pid"
  wait "$launch_pid" || true
  launch_pid=
  sleep 3
}

echo "run        process                   %CPU   (window ${seconds} s after ${warmup} s, $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg))"
measure headless
measure visual visual:=true
