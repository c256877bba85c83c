#!/usr/bin/env bash
# Builds every unit test (the plain gtests, not the rostests) with AddressSanitizer and
# UndefinedBehaviorSanitizer in build_asan (g++, -O1, frame pointers kept) and runs each binary.
# Exits non-zero when a test fails or a sanitizer reports anything (leaks included): both halt
# the process. The last line is "sanitize: N clean, N failed".
#   QUADRUPED_SANITIZE_JOBS   make -j (default 2)
#   QUADRUPED_SANITIZE_SKIP   space-separated test names not to run (e.g. test_study_end_to_end)
#   QUADRUPED_SANITIZE_ONLY   space-separated test names: run only these
#   QUADRUPED_SANITIZE_TIMEOUT seconds per test binary (default 900: ASan makes them 3-10x slower)
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
# catkin needs Debian's python3 (with catkin_pkg), not a pyenv or venv python found earlier on PATH.
export PATH=/usr/bin:/bin:$PATH
cd "$repo"
build=$repo/build_asan
jobs=${QUADRUPED_SANITIZE_JOBS:-2}
timeout_s=${QUADRUPED_SANITIZE_TIMEOUT:-900}
mkdir -p "$build"
touch "$build/CATKIN_IGNORE"

# No CMAKE_BUILD_TYPE: its flags would replace -O1. Sanitizers in the link of executables and
# libraries alike (the workspace's libraries are shared).
flags="-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined"
catkin_make --source . --build "$build" -DCATKIN_DEVEL_PREFIX="$build/devel" -DCMAKE_BUILD_TYPE= \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 -j"$jobs" \
  quadruped_msgs_generate_messages_cpp

# The gtests are the run_tests_<package>_gtest_<name> targets catkin_add_gtest made.
mapfile -t gtests < <(make -C "$build" help | sed -n 's/^\.\.\. run_tests_\([a-z_]*\)_gtest_\(test_[A-Za-z0-9_]*\)$/\1 \2/p' | sort -u)
if ((${#gtests[@]} == 0)); then
  echo "sanitize: no gtest targets found in $build" >&2
  exit 1
fi
selected=()
for entry in "${gtests[@]}"; do
  name=${entry#* }
  if [ -n "${QUADRUPED_SANITIZE_ONLY:-}" ] && [[ " $QUADRUPED_SANITIZE_ONLY " != *" $name "* ]]; then continue; fi
  if [[ " ${QUADRUPED_SANITIZE_SKIP:-} " == *" $name "* ]]; then
    echo "sanitize: skipping $name (QUADRUPED_SANITIZE_SKIP)"
    continue
  fi
  selected+=("$entry")
done
names=()
for entry in "${selected[@]}"; do names+=("${entry#* }"); done
echo "sanitize: building ${#names[@]} gtests: ${names[*]}"
# -k: a test that does not build (reported below as failed) must not hide the others' reports.
make -k -C "$build" -j"$jobs" "${names[@]}" || echo "sanitize: some gtests did not build (see above)"

# Any report stops the process with a non-zero status; leaks are reports too. The suppression
# file names what is not ours (leaks inside uninstrumented system libraries).
export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:check_initialization_order=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
suppressions=$repo/launch_scripts/scripts/lsan_suppressions.txt
[ -f "$suppressions" ] && export LSAN_OPTIONS=suppressions=$suppressions:print_suppressions=0
set +u; source "$build/devel/setup.bash"; set -u
logs=$build/sanitize_logs
rm -rf "$logs"
mkdir -p "$logs"
clean=0
failed=()
for entry in "${selected[@]}"; do
  package=${entry% *}
  name=${entry#* }
  binary=$build/devel/lib/$package/$name
  if [ ! -x "$binary" ]; then
    echo "sanitize: $name FAILED: it did not build (no $binary)" >&2
    failed+=("$name")
    continue
  fi
  start=$(date +%s)
  set +e
  (cd "$build" && timeout "$timeout_s" "$binary" --gtest_output=xml:"$logs/$name.xml") >"$logs/$name.log" 2>&1
  status=$?
  set -e
  seconds=$(($(date +%s) - start))
  reports=$(grep -cE '^==[0-9]+==ERROR: |runtime error: ' "$logs/$name.log" || true)
  if [ "$status" = 0 ] && [ "$reports" = 0 ]; then
    echo "sanitize: $name clean (${seconds} s, $(grep -cE '^\[       OK \]' "$logs/$name.log") tests)"
    clean=$((clean + 1))
  else
    echo "sanitize: $name FAILED (exit $status, $reports sanitizer reports, ${seconds} s); log $logs/$name.log"
    grep -E -A30 '^==[0-9]+==ERROR: |runtime error: |^\[  FAILED  \]' "$logs/$name.log" | head -60
    failed+=("$name")
  fi
done
echo "sanitize: ${clean} clean, ${#failed[@]} failed${failed[*]:+: ${failed[*]}}"
((${#failed[@]} == 0))
