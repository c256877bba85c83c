#!/usr/bin/env bash
# Installs the Debian packages the suite needs (only those missing, so a second run is quick)
# and builds the workspace in Release. Both README commands start with this.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
# catkin needs Debian's python3 (with catkin_pkg), not a pyenv or venv python found earlier on PATH.
export PATH=/usr/bin:/bin:$PATH

# Install what is missing from the list; nothing slow when everything is there.
mapfile -t wanted < <(sed -e 's/#.*//' -e '/^[[:space:]]*$/d' "$repo/launch_scripts/scripts/debian_packages.txt" | awk '{print $1}')
missing=()
for pkg in "${wanted[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done
if ((${#missing[@]})); then
  echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}"
  if [ "$(id -u)" != 0 ]; then
    echo "setup: installing packages needs root (run as root or with sudo)" >&2
    exit 1
  fi
  apt-get update -q
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# Build the workspace (source space = repository root) in Release.
cd "$repo"
mkdir -p build devel
# The build and devel spaces live inside the source space: keep catkin from searching them.
touch build/CATKIN_IGNORE devel/CATKIN_IGNORE
jobs=${QUADRUPED_BUILD_JOBS:-$(nproc)}
# This build runs on the machine that built it, so it uses the CPU's vector units: the learner's
# matrix products are ~3x faster with AVX2/AVX-512 than with the portable SSE2 baseline. The flag
# is workspace-wide (Eigen's alignment must agree across libraries); QUADRUPED_CXX_FLAGS="" gives
# a portable build.
cxx_flags=${QUADRUPED_CXX_FLAGS--march=native}
catkin_make --source . -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 \
  -DCMAKE_CXX_FLAGS="$cxx_flags" -j"$jobs" "$@"
