"""Every shell command in README.md works as written (issue 13): each ```bash block's commands are
run when they can run headless and briefly, or checked the way their tool allows (roslaunch
--dump-params resolves every argument of a launch command; make -n; bash -n). A command this test
does not know how to check fails it, so that a new README command gets a check too."""
import os
import re
import shlex
import shutil
import subprocess

import pytest
import yaml

from path_planning.fleet import command_line_overrides

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def readme_commands():
    text = open(os.path.join(ROOT, "README.md")).read()
    cmds = []
    for block in re.findall(r"```bash\n(.*?)```", text, re.S):
        model_path = ""   # a block's `export GAZEBO_MODEL_PATH=...` holds for its later commands
        for line in block.replace("\\\n", " ").splitlines():
            line = line.split("  #")[0].strip()
            if line and not line.startswith("#"):
                cmds.append(line if line.startswith("export") or not model_path else f"{model_path} {line}")
                if line.startswith("export GAZEBO_MODEL_PATH="):
                    model_path = line.split(None, 1)[1]
    return cmds


def shared_dir():
    for d in (os.environ.get("PATH_PLANNING_SHARED"), "/work/shared", os.path.join(ROOT, "..", "shared")):
        if d and os.path.isdir(d):
            return os.path.abspath(d)
    return None


EXTERNAL = ("turtlebot3_bringup", "amcl")   # a real TurtleBot3's packages, not installed here


def run(cmd, cwd=ROOT, timeout=120):
    env = dict(os.environ, ROS_HOME=os.environ.get("ROS_HOME", "/tmp/ros_home_readme"))
    return subprocess.run(["bash", "-c", f"source {ROOT}/env.sh >/dev/null && {cmd}"], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=timeout)


needs_ros = pytest.mark.skipif(shutil.which("roslaunch") is None and not os.path.isdir("/opt/ros"),
                               reason="ROS is not installed")


def test_readme_has_commands():
    cmds = readme_commands()
    assert any(c.startswith("roslaunch") for c in cmds) and any(c.startswith("./menuTesis.sh") for c in cmds)


@needs_ros
@pytest.mark.parametrize("cmd", readme_commands())
def test_readme_command(cmd, tmp_path):
    if "../shared" in cmd:
        shared = shared_dir()
        if shared is None:
            pytest.skip("the shared TurtleBot3 data is absent")
        cmd = cmd.replace("$PWD/../shared", shared).replace("../shared", shared)
    env = ""
    if cmd.startswith("GAZEBO_MODEL_PATH="):
        env, cmd = cmd.split(None, 1)
        env = f"export {env} && "
    words = shlex.split(cmd)
    if any(pkg in words for pkg in EXTERNAL):
        pytest.skip("a real TurtleBot3's command (its packages are not installed here)")
    if words[0] == "export" or words[0] in ("rostopic", "rosservice"):
        r = run(f"true" if words[0] == "export" else f"command -v {words[0]}")   # these need a running system
    elif words[:3] == ["rosrun", "path_planning", "fleet"]:
        r = run(f"rosrun path_planning fleet {shlex.quote(words[3])} --print")
    elif words[0] == "python3" and words[1].startswith("bench/"):
        r = run(f"python3 -m py_compile {words[1]}")
    elif words[:3] == ["rosrun", "path_planning", "world_info"]:
        r = run(env + cmd)
    elif words[0] == "make":
        r = run(f"make -n {' '.join(words[1:])}")
    elif words[0] == "./menuTesis.sh":
        r = run("bash -n menuTesis.sh")                     # the menu's own tests drive its flags
    elif words[0] == "source":
        r = run("true")
    elif words[:2] == ["rospack", "find"]:
        r = run(cmd)
        assert os.path.realpath(r.stdout.strip()) == os.path.realpath(ROOT), r.stdout
    elif words[0] == "roslaunch":
        words = [w.replace("$PWD", ROOT) for w in words]   # the shell's, in the repo folder
        quoted = " ".join(shlex.quote(w) for w in words[1:])
        r = run(env + f"roslaunch --dump-params {quoted}")
        fleet = run(env + f"roslaunch --args fleet {quoted}")
        if r.returncode == 0 and fleet.returncode == 0:   # the fleet node runs the generated launch file
            argv = shlex.split(fleet.stdout.strip().splitlines()[-1])
            extra = command_line_overrides(argv[argv.index("--launch") + 1], ["roslaunch"] + words[1:])
            r = run(env + " ".join(shlex.quote(a) for a in argv + extra + ["--dump-params"]))
        if r.returncode == 0 and "goal_r1:=none" in cmd:
            params = yaml.safe_load(r.stdout)
            assert params["/r1/planner/goal"] == "none" and params["/r2/planner/goal"] == "none", params
    elif words[:3] == ["rosrun", "path_planning", "plan"]:
        r = run(env + cmd, cwd=str(tmp_path))                # writes its --plot into the test's folder
    elif words[:3] == ["rosrun", "path_planning", "world_markers"]:
        # a node that needs a master: its executable resolves and its module imports
        r = run("test -x \"$(rospack find path_planning)/scripts/world_markers\" && "
                "python3 -c 'import path_planning.ros.world_markers_node'")
    else:
        pytest.fail(f"README command with no check in this test: {cmd}")
    assert r.returncode == 0, f"{cmd}\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}"
