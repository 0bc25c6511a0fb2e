"""One way to derive seeds: numpy's SeedSequence over (base, robot, trial, attempt), so that no two
robots, trials or retries share a random stream (adding offsets to one base seed made r1's first
retry draw exactly r2's stream)."""
from __future__ import annotations

import zlib
from typing import Union

import numpy as np


def derive_seed(base: int, robot: Union[str, int] = 0, trial: int = 0, attempt: int = 0) -> int:
    """A 63-bit seed for ``plan`` from the run's base seed, the robot (name or index), the trial and
    the attempt (0 for the first plan; retries and replans count up)."""
    rid = zlib.crc32(robot.encode()) if isinstance(robot, str) else int(robot)
    state = np.random.SeedSequence([int(base), rid, int(trial), int(attempt)]).generate_state(2, np.uint32)
    return int((int(state[0]) << 31) ^ int(state[1])) & (2 ** 63 - 1)
