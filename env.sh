# Source me for interactive use: ROS 1, this package's devel space and its venv.
#   source env.sh && roslaunch path_planning sim.launch
# Works from a shell where pyenv's python3 comes first on PATH: ROS tools then use Debian's Python.
_pp_root=$(cd "$(dirname "${BASH_SOURCE[0]:-$0}")" && pwd)
if [ ! -f "$_pp_root/build/devel/setup.bash" ] || [ ! -x "$_pp_root/.venv/bin/python3" ]; then
  echo "path_planning: not set up yet — run 'make setup' in $_pp_root first" >&2
  return 1 2>/dev/null || exit 1
fi
# catkin's setup scripts read "$@": source them from a function, so the caller's arguments (e.g. a
# script's --help) are not taken for theirs.
_pp_source() { local f=$1; shift; source "$f"; }
[ -f /opt/ros/noetic/setup.bash ] && _pp_source /opt/ros/noetic/setup.bash
_pp_source "$_pp_root/build/devel/setup.bash"
unset -f _pp_source
# The venv (--system-site-packages) sees Debian's ROS modules plus pybullet; its python3 comes first,
# so `python3`, `#!/usr/bin/env python3` tools (hztest, publishtest) and our nodes see the same modules.
export VIRTUAL_ENV="$_pp_root/.venv"
export PATH="$VIRTUAL_ENV/bin:/usr/bin:$PATH"
# Nodes start with #!/usr/bin/python3: the package's catkin env hook (env-hooks/) lets it see the venv.
export PYENV_VERSION=system
export PATH_PLANNING_ROOT="$_pp_root"
unset _pp_root
