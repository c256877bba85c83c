#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (-fsanitize=fuzzer,address,undefined) in build_fuzz, runs
# each for a while, and merges what it found into the committed corpora (<package>/fuzz/corpus/
# <target>/): inputs that add coverage, and the reproducer of every crash, so that the normal
# suite's corpus tests (test_fuzz_*_corpus) replay them. Exits non-zero when a target crashed.
#   fuzz.sh [TARGET...]               default: every target
#   QUADRUPED_FUZZ_SECONDS=60         run time per target
#   QUADRUPED_FUZZ_JOBS=2             make -j
#   QUADRUPED_FUZZ_MERGE=1            0: leave the committed corpora alone (findings stay in build_fuzz)
#   QUADRUPED_FUZZ_MAX_SEED_BYTES=4096  larger findings are not merged (the corpora stay small)
# Needs clang and compiler-rt (Debian: clang libclang-rt-14-dev, listed in fuzz_packages.txt and
# installed here when missing); the normal build and test command do not.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
export PATH=/usr/bin:/bin:$PATH
cd "$repo"
seconds=${QUADRUPED_FUZZ_SECONDS:-60}
jobs=${QUADRUPED_FUZZ_JOBS:-2}
merge=${QUADRUPED_FUZZ_MERGE:-1}
max_seed=${QUADRUPED_FUZZ_MAX_SEED_BYTES:-4096}
build=$repo/build_fuzz

# target -> package (the corpus is <package>/fuzz/corpus/<target>, a dictionary <package>/fuzz/*.dict).
declare -A package=([fuzz_urdf_mirror]=quadruped_symmetry [fuzz_checkpoint]=quadruped_mpo [fuzz_sim_inputs]=quadruped_sim [fuzz_agent_steps]=quadruped_mpo [fuzz_policy_file]=quadruped_mpo)
declare -A dictionary=([fuzz_urdf_mirror]=urdf.dict)
# Seed folders read besides the corpus (the test fixtures themselves, not copies of them).
declare -A seeds=([fuzz_urdf_mirror]="quadruped_symmetry/test/fixtures quadruped_sim/urdf")
targets=("$@")
((${#targets[@]})) || targets=(fuzz_urdf_mirror fuzz_checkpoint fuzz_agent_steps fuzz_sim_inputs fuzz_policy_file)
for t in "${targets[@]}"; do
  [ -n "${package[$t]:-}" ] || { echo "fuzz: unknown target $t (one of ${!package[*]})" >&2; exit 2; }
done

# clang and libFuzzer's runtime, when missing.
mapfile -t wanted < <(sed -e 's/#.*//' -e '/^[[:space:]]*$/d' "$repo/launch_scripts/scripts/fuzz_packages.txt" | awk '{print $1}')
missing=()
for pkg in "${wanted[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done
if ((${#missing[@]})); then
  echo "fuzz: installing ${missing[*]}"
  [ "$(id -u)" = 0 ] || { echo "fuzz: installing packages needs root" >&2; exit 1; }
  apt-get update -q
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# Every library with coverage instrumentation and the sanitizers; only the fuzz binaries link libFuzzer.
mkdir -p "$build"
touch "$build/CATKIN_IGNORE"
flags="-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined"
catkin_make --source . --build "$build" -DCATKIN_DEVEL_PREFIX="$build/devel" -DCMAKE_BUILD_TYPE= \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DQUADRUPED_FUZZ=ON \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 -j"$jobs" \
  "${targets[@]}" $([[ " ${targets[*]} " == *" fuzz_checkpoint "* ]] && echo make_checkpoint_seeds)

export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
crashed=()
for t in "${targets[@]}"; do
  binary=$build/devel/lib/${package[$t]}/$t
  corpus=$repo/${package[$t]}/fuzz/corpus/$t
  found=$build/corpus/$t
  artifacts=$build/artifacts/$t
  # Reproducers of this run only (earlier ones were merged by their run).
  rm -rf "$artifacts"
  mkdir -p "$corpus" "$found" "$artifacts"
  # The checkpoint target's seeds are real checkpoints of its config, written fresh (the format may change).
  if [ "$t" = fuzz_checkpoint ]; then
    "$build/devel/lib/quadruped_mpo/make_checkpoint_seeds" "$corpus"
  fi
  options=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1
           -artifact_prefix="$artifacts/")
  [ -n "${dictionary[$t]:-}" ] && options+=(-dict="$repo/${package[$t]}/fuzz/${dictionary[$t]}")
  echo "fuzz: $t for ${seconds} s (corpus $corpus, findings $found)"
  set +e
  seed_dirs=()
  for dir in ${seeds[$t]:-}; do seed_dirs+=("$repo/$dir"); done
  "$binary" "${options[@]}" "$found" "$corpus" "${seed_dirs[@]}" 2>&1 | tee "$build/$t.log" | grep -E '^#[0-9]+ *(INITED|DONE|pulse)|ERROR|SUMMARY|invariant|stat::'
  status=${PIPESTATUS[0]}
  set -e
  if [ "$status" != 0 ]; then
    echo "fuzz: $t FAILED (exit $status); reproducer(s) in $artifacts, log $build/$t.log"
    crashed+=("$t")
  fi
  if [ "$merge" = 1 ]; then
    # Only small inputs that add coverage to the committed corpus, and every reproducer (regression tests).
    candidates=$build/merge_candidates/$t
    rm -rf "$candidates"
    mkdir -p "$candidates"
    find "$found" -type f -size -"$((max_seed + 1))"c -exec cp {} "$candidates/" \;
    "$binary" -merge=1 -timeout=10 -rss_limit_mb=2048 -max_len=65536 "$corpus" "$candidates" >"$build/$t.merge.log" 2>&1 ||
      echo "fuzz: $t: merge failed, see $build/$t.merge.log"
    for artifact in "$artifacts"/crash-* "$artifacts"/timeout-* "$artifacts"/leak-* "$artifacts"/oom-*; do
      [ -f "$artifact" ] || continue
      # Once per content: a reproducer renamed in the corpus (crash-what-it-shows) stays the only copy.
      if ! find "$corpus" -type f -exec cmp -s "$artifact" {} \; -print | grep -q .; then
        cp "$artifact" "$corpus/" && echo "fuzz: $t: kept $(basename "$artifact") in $corpus"
      fi
    done
    bytes=$(find "$corpus" -type f -printf '%s\n' | awk '{s += $1} END {print s + 0}')
    echo "fuzz: $t corpus now $(find "$corpus" -type f | wc -l) files, $bytes bytes"
    ((bytes < 200000)) || echo "fuzz: $t: the corpus is over 200 kB; prune it before committing"
  fi
done
echo "fuzz: ${#targets[@]} targets, ${#crashed[@]} crashed${crashed[*]:+: ${crashed[*]}}"
((${#crashed[@]} == 0))
