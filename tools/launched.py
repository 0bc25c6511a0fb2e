"""A launch run for a benchmark or a soak: started in a session of its own, and stopped as
roslaunch expects (SIGINT to the whole session, SIGKILL if it lingers)."""
from __future__ import annotations

import contextlib
import os
import signal
import socket
import subprocess


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@contextlib.contextmanager
def launched(cmd, env=None, grace: float = 60.0):
    """``cmd`` (roslaunch, or rosrun of something that execs it) running in a new session, output
    discarded; yields the Popen (its pid is the session id). Stopped on exit."""
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    try:
        yield proc
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGINT)
        try:
            proc.wait(grace)
        except subprocess.TimeoutExpired:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
