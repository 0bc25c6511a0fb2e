#!/usr/bin/env bash
# `make test`: unit tests (pytest, no master) then every rostest through catkin. Exits non-zero on any
# failure: `catkin_make run_tests` itself exits 0 when a test fails, so the gate is catkin_test_results.
set -uo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
WS="$ROOT/.catkin_ws"
what=${1:-all}
set +u; source "$ROOT/env.sh" || exit 1; set -u
export ROS_HOME="$WS/ros_home" ROS_LOG_DIR="$WS/ros_home/log"
rc=0

if [ "$what" = all ] || [ "$what" = lint ]; then
  # Linted through the workspace link: the clone's own folder name need not be path_planning.
  echo "== catkin_lint"
  catkin_lint -W2 --strict -q "$WS/src/path_planning" 2>&1 | grep -v -E 'rosdep|unknown dependencies' || true
  catkin_lint -W2 --strict -q "$WS/src/path_planning" >/dev/null 2>&1 || { echo "catkin_lint found problems"; rc=1; }
fi

if [ "$what" = all ] || [ "$what" = unit ]; then
  echo "== unit tests (pytest)"
  (cd "$ROOT" && python3 -m pytest test/unit -q -p no:cacheprovider)
  unit_rc=$?
  [ $unit_rc -ne 0 ] && rc=1
fi

if [ "$what" = all ] || [ "$what" = rostest ]; then
  echo "== rostests (catkin_make run_tests)"
  rm -rf "$WS/build/test_results"
  (cd "$WS" && catkin_make run_tests -DPYTHON_EXECUTABLE=/usr/bin/python3 > "$WS/run_tests.log" 2>&1)
  results="$WS/build/test_results/path_planning"
  catkin_test_results --verbose "$WS/build/test_results" || rc=1
  python3 "$ROOT/tools/check_test_results.py" "$results" "$ROOT/test" || rc=1
  [ $rc -ne 0 ] && echo "rostest log: $WS/run_tests.log"
fi
exit $rc
