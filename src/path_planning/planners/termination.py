"""When a planner stops (cf. OMPL's PlannerTerminationCondition): an iteration budget, a CPU or wall
time limit, the first solution, a cost target — any one ends the search (their disjunction; a cost
target with the first solution off makes an anytime planner refine until the path is that short).

Planners call :meth:`Termination.exhausted` once per iteration and :meth:`Termination.satisfied`
with their best cost; :meth:`Termination.improved` records the anytime cost-vs-time history.
"""
from __future__ import annotations

import math
import time
from typing import List, Optional, Tuple

CLOCKS = {"cpu": time.process_time, "wall": time.perf_counter}


class Termination:
    """The budget of one planning call; ``why`` names what ended it."""

    def __init__(self, iterations: int, time_limit: Optional[float] = None, clock: str = "cpu",
                 first_solution: bool = True, cost: Optional[float] = None):
        self.iterations = int(iterations)
        self.time_limit = time_limit
        self.clock = CLOCKS[clock]
        self.clock_name = clock
        self.first_solution = bool(first_solution)
        self.cost = cost
        self.t0 = self.clock()
        self.why = ""
        self.history: List[Tuple[float, float]] = []   # (seconds since start, best cost) at each improvement
        self._timed = time_limit is not None

    def elapsed(self) -> float:
        return self.clock() - self.t0

    def exhausted(self, iteration: int) -> bool:
        """True when ``iteration`` (the count done so far) or the time limit reached the budget."""
        if iteration >= self.iterations:
            self.why = f"{self.iterations} iterations"
            return True
        if self._timed and self.clock() - self.t0 >= self.time_limit:
            self.why = f"{self.time_limit:g} s of {self.clock_name} time ({iteration} iterations)"
            return True
        return False

    def satisfied(self, best_cost: float) -> bool:
        """True when a solution of ``best_cost`` ends the search (first solution, or cost target met)."""
        if not math.isfinite(best_cost):
            return False
        if self.cost is not None and best_cost <= self.cost:
            self.why = f"cost {best_cost:.3f} <= target {self.cost:g}"
            return True
        if self.first_solution and self.cost is None:
            self.why = "first solution"
            return True
        return False

    def improved(self, best_cost: float) -> None:
        """Record a new best cost (for the anytime cost-vs-time curve)."""
        self.history.append((self.elapsed(), float(best_cost)))
