#!/usr/bin/env bash
# Runs every tests/*.test with real rostest (each on its own master at a random port) after `make build`.
# A test file passes only when rostest exits 0 AND its JUnit XML files under $ROS_HOME/test_results/<name>/
# (rostest's own, and one per checker) show no failure or error and at least one checker test case (rostest
# can report success when a checker died without writing results).
# Also runs the fault-injection suite tests/faults/*.test and prints its table (node x input x cases x outcome)
# and the measured Ctrl-C times (tests/ctrl_c.test).
# Ends with each failure's reason and a plain line `rostest: N passed, N failed (NAMES)`; exits 1 when anything
# failed.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
# shellcheck source=scripts/ros-env.sh
source scripts/ros-env.sh
export PATH="/usr/bin:$PATH"
export ROS_HOSTNAME=localhost
export ROS_HOME="${ROS_HOME:-$root/build/ros_home}"
unset ROS_MASTER_URI
results="$ROS_HOME/test_results"
rm -rf "$results" "$ROS_HOME/faults" "$ROS_HOME/ctrl_c.txt"
mkdir -p "$ROS_HOME"

passed=0
failed=0
failures=()
for test in tests/*.test tests/faults/*.test; do
  name=$(basename "$test" .test)
  echo "rostest: running $test"
  started=$SECONDS
  rostest --results-base-dir "$results/$name" "$test" > "$ROS_HOME/$name.log" 2>&1
  rc=$?
  verdict=$(python3 - "$results/$name" <<'PY'
import glob, os, sys
import xml.etree.ElementTree as ET
files = glob.glob(os.path.join(sys.argv[1], "**", "*.xml"), recursive=True)
checker_cases = bad = 0
for path in files:
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        print("unreadable results %s (%s)" % (path, e))
        sys.exit()
    for case in root.iter("testcase"):
        if not os.path.basename(path).startswith("rostest-"):
            checker_cases += 1
        if case.find("failure") is not None or case.find("error") is not None:
            bad += 1
if not files:
    print("no results written")
elif bad:
    print("%d test cases failed" % bad)
elif checker_cases == 0:
    print("no checker wrote a test case")
else:
    print("ok %d" % checker_cases)
PY
)
  if [ "$rc" -eq 0 ] && [[ "$verdict" == ok* ]]; then
    passed=$((passed + 1))
    echo "rostest: $name passed (${verdict#ok } test cases, $((SECONDS - started)) s)"
  else
    failed=$((failed + 1))
    failures+=("$name")
    echo "rostest: $name FAILED (exit $rc; $verdict; $((SECONDS - started)) s); log $ROS_HOME/$name.log:"
    tail -n 40 "$ROS_HOME/$name.log" | sed 's/^/  | /'
  fi
done
if [ -f "$ROS_HOME/faults/table.txt" ]; then
  echo "rostest: the fault-injection table ($ROS_HOME/faults/table.txt):"
  sed 's/^/  /' "$ROS_HOME/faults/table.txt"
fi
if [ -f "$ROS_HOME/ctrl_c.txt" ]; then
  sed 's/^/rostest: /' "$ROS_HOME/ctrl_c.txt"
fi
# CI shows the end of the output: name each failure again there, with the lines that say why.
for name in "${failures[@]}"; do
  echo "rostest: $name FAILED:"
  grep -E -A3 '\]\[(FAILURE|ERROR)\]' "$ROS_HOME/$name.log" | head -n 12 | sed 's/^/  | /'
done
echo "rostest: $passed passed, $failed failed${failures[*]:+ (${failures[*]})} in $SECONDS s"
[ "$failed" -eq 0 ]
