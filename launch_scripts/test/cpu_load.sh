#!/bin/sh
# A node of the recording test: keeps N busy processes (default 3) running for at most S seconds
# (default 120), so that the training graph is recorded under CPU load; stops them when stopped.
n=${1:-3}
seconds=${2:-120}
pids=""
for i in $(seq "$n"); do
  (while :; do :; done) &
  pids="$pids $!"
done
trap 'kill $pids 2>/dev/null; exit 0' INT TERM
sleep "$seconds" &
wait $!
kill $pids 2>/dev/null
