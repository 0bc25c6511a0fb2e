#!/usr/bin/env bash
# One-command set-up (`make setup`): ROS 1, the project venv, the catkin workspace. Idempotent: a
# second run checks and does no work.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
VENV="$ROOT/.venv"
BUILD="$ROOT/build"
SYS_PY=/usr/bin/python3
export PATH="/usr/bin:$PATH"   # pyenv's python3 cannot see ROS: keep Debian's first

log() { printf '[setup] %s\n' "$*"; }
as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }

# 1. ROS 1 -----------------------------------------------------------------------------------------
if [ -f /opt/ros/noetic/setup.bash ]; then
  log "using ROS Noetic from /opt/ros/noetic"
  set +u; source /opt/ros/noetic/setup.bash; set -u
  if command -v rosdep >/dev/null 2>&1; then
    rosdep install --from-paths "$ROOT" --ignore-src -y -q || log "rosdep could not install every key (see above)"
  fi
  for extra in xvfb imagemagick tmux python3-venv python3-pexpect; do
    dpkg-query -W -f='${Status}' "$extra" 2>/dev/null | grep -q 'ok installed' || missing_noetic+=" $extra"
  done
  if [ -n "${missing_noetic:-}" ]; then as_root apt-get install -y --no-install-recommends $missing_noetic; fi
else
  mapfile -t pkgs < <(grep -v '^\s*#' "$ROOT/tools/debian-packages.txt" | awk 'NF{print $1}')
  missing=()
  for p in "${pkgs[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'ok installed' || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    log "installing ${#missing[@]} Debian packages: ${missing[*]}"
    as_root apt-get update -q
    DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -q --no-install-recommends "${missing[@]}"
  else
    log "Debian ROS 1 packages present (${#pkgs[@]})"
  fi
fi

# 2. venv --------------------------------------------------------------------------------------------
# The stamp lives in build/ (this checkout's), so checkouts that share one venv (a symlinked .venv)
# each install what their own requirements.txt lists.
req_hash=$(sha1sum "$ROOT/tools/requirements.txt" | cut -d' ' -f1)
req_stamp="$BUILD/.requirements.sha1"
if [ ! -x "$VENV/bin/python3" ] || [ "$(cat "$req_stamp" 2>/dev/null)" != "$req_hash" ]; then
  log "installing into $VENV (system site packages): $(grep -v '^#' "$ROOT/tools/requirements.txt" | xargs)"
  [ -x "$VENV/bin/python3" ] || "$SYS_PY" -m venv --system-site-packages "$VENV"
  "$VENV/bin/python3" -m pip install -q --disable-pip-version-check --no-deps -r "$ROOT/tools/requirements.txt"
  mkdir -p "$BUILD" && echo "$req_hash" > "$req_stamp"
else
  log "venv up to date: $VENV"
fi
check=$("$VENV/bin/python3" - 2>&1 <<'PY'
import numpy, pybullet, rospy, sklearn, shapely, trimesh, collada
assert shapely.__version__ >= "2", f"shapely {shapely.__version__}: the package needs shapely 2"
assert numpy.__file__.startswith("/usr/") or "/opt/ros" in numpy.__file__, \
    f"numpy must be the system's (Debian's scikit-learn is built against it), not {numpy.__file__}"
PY
) || { echo "$check"; log "the venv cannot import what the package needs"; exit 1; }

# 3. catkin build (the package is its own workspace) ----------------------------------------------
# The repo is configured directly with cmake, as catkin_make_isolated does for each package: the
# devel space then names the repo itself as the package's source (rospack find prints the repo), and
# the build tree lives in build/, which rosrun skips when it looks for executables.
build_hash=$(cat "$ROOT/package.xml" "$ROOT/CMakeLists.txt" "$ROOT/setup.py" "$ROOT"/env-hooks/* "$ROOT"/srv/* | sha1sum | cut -d' ' -f1)
if [ ! -f "$BUILD/devel/setup.bash" ] || [ "$(cat "$BUILD/.build.sha1" 2>/dev/null)" != "$build_hash" ]; then
  log "building the package (cmake + make) in $BUILD"
  mkdir -p "$BUILD"
  set +u; [ -f /opt/ros/noetic/setup.bash ] && source /opt/ros/noetic/setup.bash; set -u
  (cd "$BUILD" && cmake "$ROOT" -DCATKIN_DEVEL_PREFIX="$BUILD/devel" -DCMAKE_INSTALL_PREFIX="$BUILD/install" \
      -DPYTHON_EXECUTABLE="$SYS_PY" -DCATKIN_ENABLE_TESTING=ON -DCMAKE_BUILD_TYPE=Release \
      -Dpath_planning_SHARED="${PATH_PLANNING_SHARED:-}" && make) \
      > "$BUILD/build.log" 2>&1 \
    || { tail -40 "$BUILD/build.log"; log "the catkin build failed (full log: $BUILD/build.log)"; exit 1; }
  echo "$build_hash" > "$BUILD/.build.sha1"
else
  log "catkin build up to date: $BUILD"
fi
log "ready: source $ROOT/env.sh"
