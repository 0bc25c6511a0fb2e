"""The one results row: a robot's run (planned, then maybe driven) with the thesis's table columns,
as the node publishes it, the monitor writes it, ``runs.csv`` stores it, planning trials produce it
and the tables, plots and reproduction report read it. Also the result files' writers. ROS-free.

Columns of Tables 3.1-3.4: iterations, nodes, path length [m], time. The thesis's "time" was wall
clock with every node drawn in Rviz (minutes); ours is planning time alone (``plan_time_s``), and
driving is reported separately in simulated seconds. Values that do not exist are null (None), never
NaN: ``goal_error`` is null when the robot did not drive (``reason`` says why), ``optimal_length``
when nothing computed it (the node does not; planning trials do).
"""
from __future__ import annotations

import csv
import fcntl
import io
import json
import math
import os
import tempfile
from dataclasses import asdict, dataclass, fields
from typing import Iterable, List, Mapping, Optional, Sequence

from path_planning.errors import ResultsError

TRANSPORT_KEYS = ("final", "warnings")   # added by the node to a row on /rX/planner/result, not columns


@dataclass
class RunRecord:
    """One robot's run: plan, then drive (a planning trial leaves the driving columns at rest)."""

    run_id: str = ""
    trial: int = 0                    # index in a series of trials (0 for a single run)
    robot: str = ""
    algorithm: str = ""
    obstacles: str = ""
    seed: Optional[int] = None
    sigma: Optional[float] = None
    iterations_budget: int = 0
    start_x: float = 0.0
    start_y: float = 0.0
    goal_x: float = 0.0
    goal_y: float = 0.0
    status: str = ""
    success: bool = False
    iterations: int = 0
    nodes: int = 0
    path_length: float = 0.0          # m (0 without a path)
    plan_time_s: float = 0.0          # s, planning only (no drawing)
    optimal_length: Optional[float] = None  # m, shortest path at the same clearance (visibility graph)
    arrived: bool = False
    driven_distance: float = 0.0      # m, from the robot's pose while it drove
    drive_time_s: float = 0.0         # s, simulated
    goal_error: Optional[float] = None  # m, wheel axis to goal at the end; None: it did not drive
    contacts: int = 0                 # simulator contacts of this robot during the run
    replans: int = 0
    attempts: int = 1                 # planning attempts for this goal (retries with the next seed)
    reason: str = ""

    @classmethod
    def planned(cls, result, params, robot: str, start: Sequence[float], goal: Sequence[float], **kw) -> "RunRecord":
        """The row of a planning call: the query, the parameters and ``result``'s columns."""
        rec = cls(robot=robot, algorithm=params.algorithm, seed=result.seed,
                  sigma=params.rrt.sigma if params.algorithm == "rrt" else None,
                  iterations_budget=params.budget(), start_x=float(start[0]), start_y=float(start[1]),
                  goal_x=float(goal[0]), goal_y=float(goal[1]), **kw)
        rec.fill_plan(result)
        return rec

    def fill_plan(self, result) -> None:
        """The plan columns from a :class:`~path_planning.planners.result.PlanResult`."""
        self.status, self.success, self.reason = result.status.name, bool(result), result.reason
        self.iterations, self.nodes = int(result.iterations), int(result.nodes)
        self.path_length, self.plan_time_s = float(result.length), float(result.time_s)

    @classmethod
    def columns(cls) -> List[str]:
        return [f.name for f in fields(cls)]

    def to_dict(self) -> dict:
        """The row as JSON-ready data: every non-finite number becomes None."""
        return {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in asdict(self).items()}

    @classmethod
    def from_dict(cls, data: Mapping, where: str = "a results row") -> "RunRecord":
        """A row read back (JSON or CSV text); unknown keys are an error naming ``where``."""
        known = {f.name: f for f in fields(cls)}
        unknown = [k for k in data if k not in known and k not in TRANSPORT_KEYS]
        if unknown:
            raise ResultsError(f"{where}: unknown column(s) {', '.join(map(repr, unknown))}; "
                               f"known: {', '.join(known)}")
        kw = {}
        for k, v in data.items():
            if k in known:
                kw[k] = _parse(known[k].type, v, f"{where}: {k}")
        return cls(**kw)


def _parse(type_name, v, what: str):
    """A column value from JSON (typed) or CSV (text)."""
    t = str(type_name)
    if v is None or v == "":
        if "Optional" in t or t == "str":
            return None if "Optional" in t else ""
        raise ResultsError(f"{what} is empty (a {t})")
    try:
        if "bool" in t:
            return v if isinstance(v, bool) else str(v).strip().lower() in ("true", "1")
        if "int" in t:
            return int(v)
        if "float" in t:
            return float(v)
        return str(v)
    except (TypeError, ValueError):
        raise ResultsError(f"{what}={v!r} is not a {t}") from None


def write_json(path: str, data) -> None:
    """Write ``data`` as strict JSON (no NaN/Infinity: a non-finite number here is a bug), atomically."""
    write_text(path, json.dumps(data, indent=1, allow_nan=False))


def append_csv(path: str, records: Iterable[RunRecord]) -> Optional[str]:
    """Append rows to ``path`` (header written when the file is new), atomically and under a lock so
    that the two planners of a run never interleave. A file whose header is not the current columns
    is kept aside as ``<path>.<n>.old`` and a new one started; that name is returned (else None)."""
    rows = [r.to_dict() for r in records]
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path + ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        old, moved = "", None
        if os.path.isfile(path):
            with open(path, newline="") as f:
                old = f.read()
        header = ",".join(RunRecord.columns())
        if old and old.splitlines()[0] != header:
            n = 1
            while os.path.exists(f"{path}.{n}.old"):
                n += 1
            moved = f"{path}.{n}.old"
            os.replace(path, moved)
            old = ""
        buf = io.StringIO()
        w = csv.DictWriter(buf, fieldnames=RunRecord.columns(), lineterminator="\n")
        if not old:
            w.writeheader()
        w.writerows(rows)
        write_text(path, old + buf.getvalue())
    return moved


def write_text(path: str, text: str) -> None:
    """Write ``text`` to ``path`` atomically (a temporary file in the same directory, renamed over it)."""
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=d, prefix="." + os.path.basename(path) + ".", suffix=".part")
    try:
        with os.fdopen(fd, "w", newline="") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
