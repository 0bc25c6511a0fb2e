#!/usr/bin/env bash
# `make test`: unit tests (pytest, no master) then every rostest through catkin. Exits non-zero on any
# failure: `make run_tests` (like catkin_make run_tests) itself exits 0 when a test fails, so the gate is catkin_test_results.
set -uo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD="$ROOT/build"
what=${1:-all}
set +u; source "$ROOT/env.sh" || exit 1; set -u
export ROS_HOME="$BUILD/ros_home" ROS_LOG_DIR="$BUILD/ros_home/log"
rc=0

if [ "$what" = all ] || [ "$what" = lint ]; then
  # A clone's folder need not be named path_planning: that one check is ignored.
  echo "== catkin_lint"
  out=$(catkin_lint -W2 --strict -q --ignore package_path_name "$ROOT" 2>&1) \
    || { echo "$out" | grep -v -E 'rosdep|unknown dependencies'; echo "catkin_lint found problems"; rc=1; }
fi

if [ "$what" = all ] || [ "$what" = unit ]; then
  echo "== unit tests (pytest)"
  (cd "$ROOT" && python3 -m pytest test/unit -q -p no:cacheprovider)
  unit_rc=$?
  [ $unit_rc -ne 0 ] && rc=1
fi

if [ "$what" = all ] || [ "$what" = rostest ]; then
  echo "== rostests (catkin_make run_tests)"
  rm -rf "$BUILD/test_results"
  (cd "$BUILD" && make run_tests > "$BUILD/run_tests.log" 2>&1)
  results="$BUILD/test_results/path_planning"
  catkin_test_results --verbose "$BUILD/test_results" || rc=1
  python3 "$ROOT/tools/check_test_results.py" "$results" "$ROOT/test" || rc=1
  [ $rc -ne 0 ] && echo "rostest log: $BUILD/run_tests.log"
fi
if [ "$what" = all ] || [ "$what" = integration ]; then
  echo "== integration tests (menuTesis.sh through its prompts, bags into real Rviz under Xvfb)"
  (cd "$ROOT" && python3 -m pytest test/integration -q -p no:cacheprovider) || rc=1
fi
exit $rc
