#!/usr/bin/env bash
# Sets up and builds the workspace, then runs every test (gtest and rostest) with catkin's runner.
# Exits non-zero on any failure; the last line is "N passed, N failed".
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bash "$repo/launch_scripts/scripts/setup.sh"
export PATH=/usr/bin:/bin:$PATH
cd "$repo"
set +u; source devel/setup.bash; set -u

# Stale results of an earlier run must not count.
rm -rf build/test_results
# One test at a time: rostests start their own masters, and CI has two cores.
# Same configuration as setup.sh's (catkin_make keeps the cached flags), then the tests.
catkin_make --source . run_tests -j1

# catkin_make run_tests exits 0 on failures; catkin_test_results is the verdict.
set +e
summary=$(catkin_test_results --all build/test_results)
status=$?
set -e
echo "$summary"
# Count test cases (catkin_test_results counts gtest suites twice) for the closing line.
read -r passed failed < <(/usr/bin/python3 - build/test_results <<'PY'
import pathlib, sys, xml.etree.ElementTree as ET
passed = failed = 0
for f in pathlib.Path(sys.argv[1]).rglob("*.xml"):
    try:
        cases = ET.parse(f).getroot().iter("testcase")
    except ET.ParseError:
        failed += 1
        continue
    for case in cases:
        if case.find("failure") is not None or case.find("error") is not None:
            failed += 1
        elif case.find("skipped") is None:
            passed += 1
print(passed, failed)
PY
)
if [ "$((passed + failed))" = 0 ]; then
  echo "no test results found under build/test_results" >&2
  status=1
fi
echo "${passed} passed, ${failed} failed"
exit $status
