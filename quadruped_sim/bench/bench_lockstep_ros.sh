#!/usr/bin/env bash
# Lockstep steps per second over ROS (sim_node + a driver answering as fast as it can, loopback)
# against the library in-process. Starts its own roscore on a free port, so it runs beside
# anything else. Usage:
#   bash quadruped_sim/bench/bench_lockstep_ros.sh [devel_space] [steps] [publish_rate]
# devel_space defaults to the workspace's devel/; publish_rate 0 publishes the robot topics every step.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
devel=${1:-$repo/devel}
steps=${2:-5000}
publish_rate=${3:-0}
export PATH=/usr/bin:/bin:$PATH
set +u; source "$devel/setup.bash"; set -u

# A free TCP port for the master, and a private ROS_HOME for its logs.
port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://127.0.0.1:$port ROS_IP=127.0.0.1
ROS_HOME=$(mktemp -d); export ROS_HOME
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -INT "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  rm -rf "$ROS_HOME"
}
trap cleanup EXIT

roscore -p "$port" >"$ROS_HOME/roscore.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do rosparam list >/dev/null 2>&1 && break; sleep 0.1; done

rosrun quadruped_sim sim_node _mode:=lockstep _publish_rate:="$publish_rate" >"$ROS_HOME/sim_node.log" 2>&1 &
pids=($! "${pids[@]}")
echo "bench_lockstep_ros: $(uname -sr), $(nproc) cores, master on port $port, ~publish_rate $publish_rate"
rosrun quadruped_sim bench_lockstep_ros _steps:="$steps"
