"""Package hygiene: the ROS-free core imports no rospy; CMake lists every script and rostest."""
import ast
import os
import re

ROS_MODULES = {"rospy", "rosgraph", "roslaunch", "rostest", "tf2_ros", "genpy", "rosbag"}


def _imports(path):
    tree = ast.parse(open(path).read(), path)
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                yield a.name.split(".")[0]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            yield node.module.split(".")[0]


def _msg_module(name):
    return name.endswith("_msgs") or name.endswith("_srvs")


def test_core_imports_no_ros(root):
    core = os.path.join(root, "src", "path_planning")
    offenders = []
    for dirpath, dirnames, files in os.walk(core):
        if os.path.relpath(dirpath, core).split(os.sep)[0] == "ros":
            continue
        for f in files:
            if f.endswith(".py"):
                p = os.path.join(dirpath, f)
                bad = {m for m in _imports(p) if m in ROS_MODULES or _msg_module(m)}
                if bad:
                    offenders.append(f"{os.path.relpath(p, root)}: {sorted(bad)}")
    assert not offenders, "ROS imports outside src/path_planning/ros/: " + "; ".join(offenders)


def test_cmake_lists_every_script_and_rostest(root):
    cmake = open(os.path.join(root, "CMakeLists.txt")).read()
    scripts = sorted(f for f in os.listdir(os.path.join(root, "scripts")) if not f.startswith("."))
    missing = [s for s in scripts if not re.search(rf"\bscripts/{re.escape(s)}\b", cmake)]
    assert not missing, f"add to catkin_install_python() in CMakeLists.txt: {missing}"
    tests = sorted(f for f in os.listdir(os.path.join(root, "test")) if f.endswith(".test"))
    assert tests, "no rostest files in test/"
    missing = [t for t in tests if f"add_rostest(test/{t})" not in cmake and f"add_rostest(test/{t} ARGS" not in cmake]
    assert not missing, f"add add_rostest() to CMakeLists.txt for: {missing}"


def test_scripts_are_executable_with_system_python(root):
    for d in ("scripts",):
        for f in os.listdir(os.path.join(root, d)):
            p = os.path.join(root, d, f)
            assert os.access(p, os.X_OK), f"{d}/{f} is not executable (chmod +x)"
            first = open(p).readline().strip()
            assert first == "#!/usr/bin/python3", f"{d}/{f}: shebang {first!r}; use #!/usr/bin/python3 (pyenv trap)"
