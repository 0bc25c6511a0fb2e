"""Planner parameters: frozen, typed, validated; defaults equal the thesis's (§2.3).

:class:`PlannerParams` holds the parameters every planner shares (algorithm, budget, clearance,
extraction, smoothing, termination) and one declared parameter set per registered planner
(``params.rrt``, ``params.prm``, ``params.rrt_connect``...; each planner module declares its own, see
:mod:`path_planning.planners.registry`). Built from a mapping (``params/planner.yaml``, ROS private
params, CLI flags) by :meth:`PlannerParams.from_dict`, which rejects unknown keys with a did-you-mean
and out-of-range values with a message that names the value and the fix. Flat overrides
(``with_overrides(sigma=0.7)``) go to the chosen algorithm's set only; a key the algorithm lacks is an
error naming the planners that have it. ROS-free.

Sigma outside [0.1, 0.9] is an error, not the thesis menu's clamp: a clamp would silently plan with a
value the user did not ask for, and the menu already announces the range ("factor sigma [0.1 0.9]").
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field, fields, replace
from typing import Any, Dict, List, Mapping, Optional, Tuple

from .paramspec import ParamError, ParamSet, check_number, param, reject_unknown
from .yamlfile import read_mapping

__all__ = ["ParamError", "PlannerParams", "load_params", "parse_region", "EXTRACTIONS", "CLOCKS"]

EXTRACTIONS = ("astar", "thesis")
CLOCKS = ("cpu", "wall")


def _registry():
    from .planners import registry   # late: the planner modules are loaded on first use
    return registry


def _default_sets() -> tuple:
    return tuple(m.Params() for m in _registry().modules())


@dataclass(frozen=True)
class PlannerParams(ParamSet):
    """Everything a planning call needs besides the world and the query."""

    algorithm: str = field(default_factory=lambda: _registry().DEFAULT)   # a registered planner
    iterations: Optional[int] = param(None, "sample budget n; null: the planner's own (the thesis's 1000 for rrt, prm)",
                                      "", 1, 10 ** 7, integer=True, optional=True, fix=" (a positive sample budget)")
    seed: Optional[int] = param(None, "numpy Generator seed; null: drawn from entropy and reported", "", 0,
                                2 ** 63 - 1, integer=True, optional=True, fix=" (a non-negative integer or null)")
    clearance: float = param(0.3, "obstacles grown by this (the thesis's espacioRutaParedes)", "m", 0.0, 3.0,
                             fix=" (metres; the thesis uses 0.3)")
    extraction: str = param("astar", "astar | thesis (the thesis's greedy KD-tree walk: rrt and prm only)",
                            choices=EXTRACTIONS)
    smooth: bool = param(False, "shortcut smoothing (never leaves free space)")
    smooth_iterations: int = param(200, "random shortcut attempts when smoothing", "", 0, 10 ** 6, integer=True)
    region: Optional[Tuple[float, float, float, float]] = None  # sampling region x_min, x_max, y_min, y_max
    precheck: bool = param(True, "coarse free-space connectivity test before sampling (proves INFEASIBLE)")
    time_limit: Optional[float] = param(None, "time budget of the search, null: none", "s", 0.0, 3600.0,
                                        lo_open=True, optional=True, fix=" (seconds > 0, or null)")
    clock: str = param("cpu", "what time_limit measures: cpu (process time) or wall", choices=CLOCKS)
    stop_at_first: bool = param(False, "anytime planners stop at their first solution")
    cost_target: Optional[float] = param(None, "anytime planners stop once the path is this short, null: never",
                                         "m", 0.0, 1e6, lo_open=True, optional=True, fix=" (metres > 0, or null)")
    sets: tuple = field(default_factory=_default_sets, repr=False)   # one parameter set per planner

    def __post_init__(self):
        reg = _registry()
        if self.algorithm not in reg.names():
            raise ParamError(f"algorithm={self.algorithm!r} is not one of {', '.join(reg.names())}")
        super().__post_init__()
        if self.region is not None:
            object.__setattr__(self, "region", parse_region(self.region))
        by_name = {s.PREFIX: s for s in self.sets}
        for m in reg.modules():
            if not isinstance(by_name.get(m.NAME), m.Params):
                raise ParamError(f"{m.NAME} parameters must be a {m.__name__}.Params (use PlannerParams.from_dict "
                                 f"for mappings)")
        object.__setattr__(self, "sets", tuple(by_name[m.NAME] for m in reg.modules()))
        if self.extraction == "thesis" and "thesis_walk" not in reg.module(self.algorithm).CAPABILITIES:
            walkers = [m.NAME for m in reg.modules() if "thesis_walk" in m.CAPABILITIES]
            raise ParamError(f"extraction=thesis (the thesis's greedy walk) is for {', '.join(walkers)}, "
                             f"not {self.algorithm}; use extraction=astar")

    def __getattr__(self, name):   # params.rrt, params.prm_star, ...: that planner's set
        for s in self.__dict__.get("sets", ()):
            if s.PREFIX == name:
                return s
        raise AttributeError(f"PlannerParams has no attribute or planner {name!r}")

    @property
    def planner(self) -> ParamSet:
        """The chosen algorithm's parameter set."""
        return getattr(self, self.algorithm)

    @classmethod
    def shared_names(cls) -> List[str]:
        return [f.name for f in fields(cls) if f.name != "sets"]

    @classmethod
    def from_dict(cls, data: Optional[Mapping[str, Any]], base: Optional["PlannerParams"] = None) -> "PlannerParams":
        """Build from a (nested) mapping; keys not given keep ``base``'s values (default: the thesis's)."""
        base = base or cls()
        data = dict(data or {})
        names = _registry().names()
        reject_unknown(data, set(cls.shared_names()) | set(names), "")
        kw, sets = {}, {s.PREFIX: s for s in base.sets}
        for key, value in data.items():
            if key in names:
                if value is None:
                    continue
                if not isinstance(value, Mapping):
                    raise ParamError(f"{key} must be a mapping of {key} parameters (got {value!r})")
                reject_unknown(value, set(sets[key].names()), key + ".")
                sets[key] = replace(sets[key], **dict(value))
            else:
                kw[key] = value
        return replace(base, sets=tuple(sets.values()), **kw)

    def split_overrides(self, **kw) -> Tuple["PlannerParams", Dict[str, List[str]]]:
        """Apply flat overrides (``sigma=0.7``, ``neighbours=6``, ``algorithm=...``): shared keys, and keys
        of the resulting algorithm's set. Returns the parameters and the keys the algorithm lacks that
        other planners have ({key: [planners]}), which were *not* applied — the caller reports them.
        ``None`` means "not given" (except for ``seed``, where it draws one). Unknown keys raise."""
        algorithm = kw.get("algorithm") or self.algorithm
        shared = set(self.shared_names())
        owners: Dict[str, List[str]] = {}
        for s in self.sets:
            for n in s.names():
                owners.setdefault(n, []).append(s.PREFIX)
        flat, nested, foreign = {}, {}, {}
        for k, v in kw.items():
            if v is None and k != "seed":
                continue
            if k in shared:
                flat[k] = v
            elif algorithm in owners.get(k, ()):
                nested[k] = v
            elif k in owners:
                foreign[k] = owners[k]
            else:
                reject_unknown({k: v}, shared | set(owners), "")
        if nested:
            flat[algorithm] = nested
        return PlannerParams.from_dict(flat, base=self), foreign

    def with_overrides(self, **kw) -> "PlannerParams":
        """:meth:`split_overrides`, where a key the algorithm lacks is an error (nothing is dropped silently)."""
        params, foreign = self.split_overrides(**kw)
        if foreign:
            k, who = next(iter(foreign.items()))
            raise ParamError(f"'{k}' is not a parameter of {params.algorithm} (it is one of {', '.join(who)}); "
                             f"set it as {who[0]}.{k} in the params file, or choose that algorithm")
        return params

    def budget(self) -> int:
        """The iteration budget: ``iterations``, or the chosen planner's own ``ITERATIONS``."""
        return self.iterations if self.iterations is not None else _registry().module(self.algorithm).ITERATIONS

    def termination(self):
        """The :class:`~path_planning.planners.termination.Termination` of one call with these parameters."""
        from .planners.termination import Termination
        anytime = "anytime" in _registry().module(self.algorithm).CAPABILITIES
        return Termination(self.budget(), self.time_limit, self.clock,
                           first_solution=self.stop_at_first or not anytime, cost=self.cost_target)

    def to_dict(self) -> dict:
        out = {n: getattr(self, n) for n in self.shared_names()}
        out["region"] = list(self.region) if self.region else None
        for s in self.sets:
            out[s.PREFIX] = s.to_dict()
        return out


def parse_region(region: Any) -> Tuple[float, float, float, float]:
    """A sampling region from [x_min, x_max, y_min, y_max] or {x_min:, x_max:, y_min:, y_max:}."""
    keys = ("x_min", "x_max", "y_min", "y_max")
    if isinstance(region, Mapping):
        reject_unknown(region, set(keys), "region.")
        missing = [k for k in keys if k not in region]
        if missing:
            raise ParamError(f"region {dict(region)!r} lacks {', '.join(missing)}")
        region = [region[k] for k in keys]
    if not isinstance(region, (list, tuple)) or len(region) != 4:
        raise ParamError(f"region={region!r} must be [x_min, x_max, y_min, y_max]")
    vals = tuple(check_number(f"region.{k}", v) for k, v in zip(keys, region))
    if not (vals[0] < vals[1] and vals[2] < vals[3]):
        raise ParamError(f"region={list(vals)} must have x_min < x_max and y_min < y_max")
    return vals


def load_params(path: Optional[str] = None) -> PlannerParams:
    """Parameters from a YAML file (default ``params/planner.yaml``); missing keys keep the thesis's."""
    if path is None:
        from .world import package_root
        path = os.path.join(package_root(), "params", "planner.yaml")
    data = read_mapping(path, ParamError, "parameter file")
    try:
        return PlannerParams.from_dict(data)
    except ParamError as exc:
        raise ParamError(f"{path}: {exc}") from None

