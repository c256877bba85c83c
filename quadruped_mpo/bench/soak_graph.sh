#!/usr/bin/env bash
# A soak of the training graph: train.launch headless (sim, symmetry node, learner) for a budget of
# environment steps, every node's resident memory, open file descriptors and threads sampled from
# /proc each --period seconds into OUTPUT/resources.csv, then drawn (soak_plot.py) with the
# replay's planned growth. A benchmark, not a test: it runs as long as its budget needs.
#   bash soak_graph.sh --output DIR [--env-steps 300000] [--mode lockstep|free] [--seed 304] [--period 60]
#                 [--minutes 0 (no time limit; else stop the graph after this many)]
# Needs a built workspace (launch_scripts/scripts/setup.sh); run it from a copy that no rebuild
# touches while it runs. Writes DIR/run (the learner's output: curve, checkpoint, done), DIR/launch.log,
# DIR/resources.csv and DIR/resources.png.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
output="" env_steps=300000 mode=lockstep seed=304 period=60 minutes=0
while (($#)); do
  case "$1" in
    --output) output=$2 ;;
    --env-steps) env_steps=$2 ;;
    --mode) mode=$2 ;;
    --seed) seed=$2 ;;
    --period) period=$2 ;;
    --minutes) minutes=$2 ;;
    --help|-h) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "soak_graph: unknown argument '$1'" >&2; exit 2 ;;
  esac
  shift 2
done
[ -n "$output" ] || { echo "soak_graph: --output DIR is missing" >&2; exit 2; }
for n in "$env_steps" "$seed" "$period" "$minutes"; do
  [[ "$n" =~ ^[0-9]+$ ]] || { echo "soak_graph: '$n' is not a whole number" >&2; exit 2; }
done
[ "$period" -ge 1 ] || { echo "soak_graph: --period must be >= 1" >&2; exit 2; }
[[ "$mode" == lockstep || "$mode" == free ]] || { echo "soak_graph: --mode is lockstep or free, not '$mode'" >&2; exit 2; }
mkdir -p "$output"
export PATH=/usr/bin:/bin:$PATH
set +u; source "$repo/devel/setup.bash"; set -u
export ROS_MASTER_URI=http://127.0.0.1:${QUADRUPED_SOAK_PORT:-11398}
export ROS_HOME=$output/ros_home

# The graph, in its own process group so that the end takes all of it.
setsid roslaunch -p "${ROS_MASTER_URI##*:}" quadruped_launch train.launch mode:="$mode" seed:="$seed" \
  max_environment_steps:="$env_steps" output_dir:="$output/run" > "$output/launch.log" 2>&1 &
launch=$!
start=$(date +%s)
echo "time_s,node,pid,rss_kb,fds,threads,environment_steps" > "$output/resources.csv"
# One sample of every process of the graph: roslaunch's descendants (rosmaster, the nodes).
sample() {
  local now=$(( $(date +%s) - start )) steps=0
  # Training env steps so far: the curve's last row (its second column).
  [ -f "$output/run/learning_curve.csv" ] && steps=$(tail -n 1 "$output/run/learning_curve.csv" | cut -d, -f2)
  [[ "$steps" =~ ^[0-9]+$ ]] || steps=0
  for pid in $(ps -o pid= --ppid "$launch" 2>/dev/null) $launch; do
    [ -r "/proc/$pid/status" ] || continue
    local name rss threads fds
    # The node's __name:=, else the program (the first word that is not a python).
    name=$(tr '\0' ' ' < "/proc/$pid/cmdline" | awk '{for (i = 1; i <= NF; ++i) if ($i ~ /^__name:=/) {sub("__name:=", "", $i); print $i; exit}
      for (i = 1; i <= NF; ++i) if ($i !~ /python/) {n = split($i, p, "/"); print p[n]; exit}}')
    rss=$(awk '/^VmRSS/ {print $2}' "/proc/$pid/status")
    threads=$(awk '/^Threads/ {print $2}' "/proc/$pid/status")
    fds=$(ls "/proc/$pid/fd" 2>/dev/null | wc -l)
    echo "$now,$name,$pid,${rss:-0},$fds,${threads:-0},$steps" >> "$output/resources.csv"
  done
}
while kill -0 "$launch" 2>/dev/null; do
  sample
  if [ "$minutes" -gt 0 ] && [ $(( $(date +%s) - start )) -ge $(( minutes * 60 )) ]; then
    echo "soak_graph: $minutes minutes: stopping the graph" >> "$output/launch.log"
    kill -INT -- -"$launch" 2>/dev/null || true
    break
  fi
  sleep "$period"
done
wait "$launch" || true
/usr/bin/python3 "$repo/quadruped_mpo/bench/soak_plot.py" "$output" || true
echo "soak_graph: $(( $(date +%s) - start )) s; $output/resources.csv, $output/resources.png"
