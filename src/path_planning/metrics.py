"""Run records: the thesis's table columns plus what driving adds, as one row and as CSV.

Columns of Tables 3.1-3.4: iterations, nodes, path length [m], time. The thesis's "time" was wall
clock with every node drawn in Rviz (minutes); ours is planning time alone (``plan_time_s``), and
driving is reported separately in simulated seconds. ROS-free.
"""
from __future__ import annotations

import csv
import os
from dataclasses import asdict, dataclass, fields
from typing import Iterable, List, Optional


@dataclass
class RunRecord:
    """One robot's run: plan, then drive."""

    run_id: str = ""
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
    path_length: float = 0.0          # m
    plan_time_s: float = 0.0          # s, planning only (no drawing)
    arrived: bool = False
    driven_distance: float = 0.0      # m, from the robot's pose while it drove
    drive_time_s: float = 0.0         # s, simulated
    goal_error: float = float("nan")  # m, wheel axis to goal at the end
    contacts: int = 0                 # simulator contacts of this robot during the run
    replans: int = 0
    attempts: int = 1                 # planning attempts for this goal (retries with the next seed)
    reason: str = ""

    @classmethod
    def columns(cls) -> List[str]:
        return [f.name for f in fields(cls)]

    def to_dict(self) -> dict:
        return asdict(self)


def append_csv(path: str, records: Iterable[RunRecord]) -> None:
    """Append rows to ``path`` (header written when the file is new); the directory is created."""
    records = list(records)
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    new = not os.path.isfile(path) or os.path.getsize(path) == 0
    with open(path, "a", newline="") as f:
        w = csv.DictWriter(f, fieldnames=RunRecord.columns())
        if new:
            w.writeheader()
        for r in records:
            w.writerow(r.to_dict())
