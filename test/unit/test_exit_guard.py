"""A node whose non-daemon thread hangs after ROS shutdown still exits, and says where it hung."""
import os
import subprocess
import sys
import textwrap

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))

HUNG_NODE = textwrap.dedent("""
    import threading
    import rospy
    from path_planning.ros import faults
    hooks = []
    rospy.init_node = lambda *a, **k: None
    rospy.on_shutdown = hooks.append
    faults.EXIT_GRACE = 0.3
    faults.init_node("hung")
    def blocked_on_a_peer():
        threading.Event().wait()
    threading.Thread(target=blocked_on_a_peer).start()   # not a daemon, like rospy's receive threads
    for h in hooks:
        h()                                               # what signal_shutdown does
""")


def test_a_node_hung_after_shutdown_exits_with_its_stacks():
    pytest.importorskip("rospy")
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "src") + os.pathsep + os.environ.get("PYTHONPATH", ""))
    proc = subprocess.run([sys.executable, "-c", HUNG_NODE], env=env, capture_output=True, text=True, timeout=30)
    assert proc.returncode == 1, proc.stderr
    assert "still running 0.3 s after shutdown" in proc.stderr
    assert "blocked_on_a_peer" in proc.stderr
