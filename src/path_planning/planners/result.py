"""The one result type of every planner: a status that is truthy only on success, the path, the
tree/roadmap as data, and the thesis's table columns (iterations, nodes, length, time)."""
from __future__ import annotations

import enum
from dataclasses import dataclass, field
from typing import List, Optional

import numpy as np


class Status(enum.Enum):
    """Planning outcome (cf. OMPL's PlannerStatus). ``bool(status)`` is True only for SUCCESS."""

    SUCCESS = "success"
    INFEASIBLE = "infeasible"                # proven: no path exists (precheck, or a complete planner)
    BUDGET_EXHAUSTED = "budget exhausted"    # the budget (iterations, time, the thesis's stop) ran out first
    EXTRACTION_FAILED = "extraction failed"  # the thesis's greedy walk did not reach the start
    START_IN_COLLISION = "start in collision"
    GOAL_IN_COLLISION = "goal in collision"
    START_OUT_OF_BOUNDS = "start out of bounds"
    GOAL_OUT_OF_BOUNDS = "goal out of bounds"
    INVALID_PARAMS = "invalid parameters"

    def __bool__(self) -> bool:
        return self is Status.SUCCESS

    @property
    def is_input_error(self) -> bool:
        """Bad query or parameters (the CLI's exit 2), as opposed to a search that found nothing."""
        return self not in SEARCH_OUTCOMES

    @property
    def retryable(self) -> bool:
        """Only a run that ran out of budget may succeed with another seed."""
        return self is Status.BUDGET_EXHAUSTED


SEARCH_OUTCOMES = (Status.SUCCESS, Status.INFEASIBLE, Status.BUDGET_EXHAUSTED, Status.EXTRACTION_FAILED)


def path_length(path) -> float:
    p = np.asarray(path, dtype=float)
    return float(np.hypot(*np.diff(p, axis=0).T).sum()) if len(p) > 1 else 0.0


@dataclass
class PlanResult:
    """What a planner returns. ``tree_nodes`` (N, 2) and ``tree_edges`` (E, 2) index pairs are the
    tree or roadmap, for drawing; ``path`` (K, 2) runs start → goal (smoothed when asked);
    ``raw_path`` is the path before smoothing."""

    status: Status
    algorithm: str = ""
    path: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    raw_path: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    tree_nodes: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    tree_edges: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), dtype=int))
    iterations: int = 0          # samples drawn (RRT) / samples kept (PRM), as Tables 3.1-3.4 count
    nodes: int = 0               # nodes kept in the tree/roadmap, start and goal excluded
    length: float = 0.0          # m, of ``path``
    raw_length: float = 0.0      # m, of ``raw_path``
    time_s: float = 0.0          # planning time, s (no drawing)
    seed: Optional[int] = None
    checks: int = 0              # collision-checker calls (points + segments)
    reason: str = ""
    warnings: List[str] = field(default_factory=list)
    stats: dict = field(default_factory=dict)

    def __bool__(self) -> bool:
        return bool(self.status)

    @property
    def success(self) -> bool:
        return bool(self.status)

    def to_dict(self, tree: bool = False) -> dict:
        """JSON-ready summary (``tree=True`` adds the nodes and edges)."""
        out = {
            "status": self.status.name, "algorithm": self.algorithm, "success": self.success,
            "path": np.round(self.path, 4).tolist(), "iterations": int(self.iterations),
            "nodes": int(self.nodes), "length": round(float(self.length), 4),
            "raw_length": round(float(self.raw_length), 4), "time_s": float(self.time_s),
            "seed": self.seed, "checks": int(self.checks), "reason": self.reason,
            "warnings": list(self.warnings), "stats": self.stats,
        }
        if tree:
            out["tree_nodes"] = np.round(self.tree_nodes, 4).tolist()
            out["tree_edges"] = np.asarray(self.tree_edges, dtype=int).tolist()
        return out

    def summary(self) -> str:
        """One line for logs: ``rrt: SUCCESS, 36 nodes, 356 iterations, 15.79 m, 12.0 ms``."""
        s = f"{self.algorithm}: {self.status.name}, {self.nodes} nodes, {self.iterations} iterations"
        if self.success:
            s += f", {self.length:.2f} m"
        s += f", {self.time_s * 1e3:.1f} ms"
        return s + (f" ({self.reason})" if self.reason and not self.success else "")
