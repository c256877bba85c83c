#!/usr/bin/env bash
# The README's main job: set up, build, then a short training run (filled in by the learner work).
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bash "$repo/launch_scripts/scripts/setup.sh"
echo "train: the learner is not built yet" >&2
exit 1
