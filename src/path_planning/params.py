"""Planner parameters: frozen, typed, validated dataclasses; defaults equal the thesis's (§2.3).

Built from a mapping (``params/planner.yaml``, ROS private params, CLI flags) by
:meth:`PlannerParams.from_dict`, which rejects unknown keys and out-of-range values with a message
that names the value and the fix. Misuse in code (``PlannerParams(rrt=RRTParams(sigma=-1))``) raises
:class:`ParamError` at construction. ROS-free.

Sigma outside [0.1, 0.9] is an error, not the thesis menu's clamp: a clamp would silently plan with a
value the user did not ask for, and the menu already announces the range ("factor sigma [0.1 0.9]").
"""
from __future__ import annotations

import difflib
import math
import os
from dataclasses import dataclass, field, fields, replace
from typing import Any, Mapping, Optional, Tuple

from .errors import ParamError
from .yamlfile import read_mapping

ALGORITHMS = ("rrt", "prm", "visibility")
EXTRACTIONS = ("astar", "thesis")
SIGMA_RANGE = (0.1, 0.9)


def _num(name: str, value: Any, lo: float = -math.inf, hi: float = math.inf, *, integer: bool = False,
         lo_open: bool = False, fix: str = "") -> Any:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or (integer and not float(value).is_integer()):
        raise ParamError(f"{name}={value!r} must be {'an integer' if integer else 'a number'}{fix}")
    v = int(value) if integer else float(value)
    if not math.isfinite(v) or v < lo or v > hi or (lo_open and v == lo):
        rng = f"{'(' if lo_open else '['}{lo:g}, {hi:g}]"
        raise ParamError(f"{name}={value!r} is outside {rng}{fix}")
    return v


@dataclass(frozen=True)
class RRTParams:
    """RRT (thesis §2.3.1)."""

    sigma: float = 0.8          # m, step length from x_near toward the sample, thesis range [0.1, 0.9]
    goal_bias: float = 0.1      # probability of steering toward the goal instead of a random sample
    goal_radius: float = 1.5    # m, a new node this close to the goal with a free segment links it

    def __post_init__(self):
        _num("rrt.sigma", self.sigma, *SIGMA_RANGE, fix=" (the thesis's range; pass e.g. --sigma 0.7)")
        _num("rrt.goal_bias", self.goal_bias, 0.0, 1.0, fix=" (a probability)")
        _num("rrt.goal_radius", self.goal_radius, 0.0, 12.0, lo_open=True, fix=" (metres, > 0)")


@dataclass(frozen=True)
class PRMParams:
    """PRM (thesis §2.3.2)."""

    sample_clearance: float = 0.4  # m, a sample must clear every obstacle by this much
    neighbours: int = 4            # each sample is linked to its k nearest collision-free neighbours
    goal_radius: float = 1.0       # m, sampling stops when a sample lands this close to the goal...
    min_samples: int = 40          # ...with a free segment, after more than this many samples
    expand: bool = False           # extension: keep sampling until start and goal connect (not the thesis)
    early_stop: bool = True        # the 1 m stopping rule above; false: all n samples (thesis's Prueba 3)

    def __post_init__(self):
        _num("prm.sample_clearance", self.sample_clearance, 0.0, 5.0, fix=" (metres)")
        _num("prm.neighbours", self.neighbours, 1, 64, integer=True)
        _num("prm.goal_radius", self.goal_radius, 0.0, 12.0, lo_open=True, fix=" (metres, > 0)")
        _num("prm.min_samples", self.min_samples, 0, 10 ** 7, integer=True)
        for name in ("expand", "early_stop"):
            if not isinstance(getattr(self, name), bool):
                raise ParamError(f"prm.{name}={getattr(self, name)!r} must be true or false")


@dataclass(frozen=True)
class PlannerParams:
    """Everything a planning call needs besides the world and the query."""

    algorithm: str = "rrt"                 # rrt | prm | visibility (the optimal reference)
    iterations: int = 1000                 # sample budget n
    seed: Optional[int] = None             # numpy Generator seed; None: drawn from entropy, reported
    clearance: float = 0.3                 # m, "espacioRutaParedes": obstacles grown by this
    extraction: str = "astar"              # astar | thesis (the thesis's greedy KD-tree walk)
    smooth: bool = False                   # shortcut smoothing (never leaves free space)
    smooth_iterations: int = 200           # random shortcut attempts when smoothing
    region: Optional[Tuple[float, float, float, float]] = None  # sampling region x_min, x_max, y_min, y_max
    precheck: bool = True                  # coarse free-space connectivity test before sampling
    rrt: RRTParams = field(default_factory=RRTParams)
    prm: PRMParams = field(default_factory=PRMParams)

    def __post_init__(self):
        if self.algorithm not in ALGORITHMS:
            raise ParamError(f"algorithm={self.algorithm!r} is not one of {', '.join(ALGORITHMS)}")
        if self.extraction not in EXTRACTIONS:
            raise ParamError(f"extraction={self.extraction!r} is not one of {', '.join(EXTRACTIONS)}")
        _num("iterations", self.iterations, 1, 10 ** 7, integer=True, fix=" (a positive sample budget)")
        if self.seed is not None:
            _num("seed", self.seed, 0, 2 ** 63 - 1, integer=True, fix=" (a non-negative integer or null)")
        _num("clearance", self.clearance, 0.0, 3.0, fix=" (metres; the thesis uses 0.3)")
        _num("smooth_iterations", self.smooth_iterations, 0, 10 ** 6, integer=True)
        for name in ("smooth", "precheck"):
            if not isinstance(getattr(self, name), bool):
                raise ParamError(f"{name}={getattr(self, name)!r} must be true or false")
        if self.region is not None:
            object.__setattr__(self, "region", parse_region(self.region))
        if not isinstance(self.rrt, RRTParams) or not isinstance(self.prm, PRMParams):
            raise ParamError("rrt and prm must be RRTParams and PRMParams (use PlannerParams.from_dict for mappings)")

    @classmethod
    def from_dict(cls, data: Optional[Mapping[str, Any]], base: Optional["PlannerParams"] = None) -> "PlannerParams":
        """Build from a (nested) mapping; keys not given keep ``base``'s values (default: the thesis's)."""
        base = base or cls()
        data = dict(data or {})
        top = {f.name for f in fields(cls)}
        _reject_unknown(data, top, "")
        kw = {}
        for key, value in data.items():
            if key in ("rrt", "prm"):
                sub_cls = RRTParams if key == "rrt" else PRMParams
                if value is None:
                    continue
                if not isinstance(value, Mapping):
                    raise ParamError(f"{key} must be a mapping of {key} parameters (got {value!r})")
                _reject_unknown(value, {f.name for f in fields(sub_cls)}, key + ".")
                kw[key] = replace(getattr(base, key), **dict(value))
            else:
                kw[key] = value
        return replace(base, **kw)

    def with_overrides(self, **kw) -> "PlannerParams":
        """Flat overrides, e.g. ``sigma=0.7`` or ``neighbours=6`` go to their sub-structure."""
        rrt_keys = {f.name for f in fields(RRTParams)}
        prm_keys = {f.name for f in fields(PRMParams)}
        nested = {"rrt": {}, "prm": {}}
        flat = {}
        for k, v in kw.items():
            if v is None and k != "seed":
                continue
            if k in rrt_keys:
                nested["rrt"][k] = v
            elif k in prm_keys:
                nested["prm"][k] = v
            else:
                flat[k] = v
        flat.update({k: v for k, v in nested.items() if v})
        return PlannerParams.from_dict(flat, base=self)

    def to_dict(self) -> dict:
        out = {f.name: getattr(self, f.name) for f in fields(self) if f.name not in ("rrt", "prm")}
        out["region"] = list(self.region) if self.region else None
        out["rrt"] = {f.name: getattr(self.rrt, f.name) for f in fields(RRTParams)}
        out["prm"] = {f.name: getattr(self.prm, f.name) for f in fields(PRMParams)}
        return out


def parse_region(region: Any) -> Tuple[float, float, float, float]:
    """A sampling region from [x_min, x_max, y_min, y_max] or {x_min:, x_max:, y_min:, y_max:}."""
    keys = ("x_min", "x_max", "y_min", "y_max")
    if isinstance(region, Mapping):
        _reject_unknown(region, set(keys), "region.")
        missing = [k for k in keys if k not in region]
        if missing:
            raise ParamError(f"region {dict(region)!r} lacks {', '.join(missing)}")
        region = [region[k] for k in keys]
    if not isinstance(region, (list, tuple)) or len(region) != 4:
        raise ParamError(f"region={region!r} must be [x_min, x_max, y_min, y_max]")
    vals = tuple(_num(f"region.{k}", v) for k, v in zip(keys, region))
    if not (vals[0] < vals[1] and vals[2] < vals[3]):
        raise ParamError(f"region={list(vals)} must have x_min < x_max and y_min < y_max")
    return vals


def _reject_unknown(data: Mapping, known: set, prefix: str) -> None:
    for key in data:
        if key not in known:
            near = difflib.get_close_matches(str(key), sorted(known), n=1)
            hint = f"; did you mean '{prefix}{near[0]}'?" if near else f"; known: {', '.join(sorted(known))}"
            raise ParamError(f"unknown parameter '{prefix}{key}'{hint}")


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
