"""Declared parameters (cf. OMPL's ``declareParam``): a frozen dataclass whose fields carry their unit,
range and meaning, validated at construction. Each planner declares its own set this way; ROS-free.

    @dataclass(frozen=True)
    class Params(ParamSet):
        PREFIX = "rrt"
        sigma: float = param(0.8, "step length toward the sample", "m", 0.1, 0.9)

``Params(sigma=2)`` raises :class:`ParamError` naming ``rrt.sigma``, the value and the range.
"""
from __future__ import annotations

import difflib
import math
from dataclasses import MISSING, field, fields
from typing import Any, List, Mapping, Optional, Sequence

from .errors import ParamError


def check_number(name: str, value: Any, lo: float = -math.inf, hi: float = math.inf, *, integer: bool = False,
                 lo_open: bool = False, fix: str = "") -> Any:
    """``value`` as int/float when it is a number in [lo, hi] (or (lo, hi]), else :class:`ParamError`."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or (integer and not float(value).is_integer()):
        raise ParamError(f"{name}={value!r} must be {'an integer' if integer else 'a number'}{fix}")
    v = int(value) if integer else float(value)
    if not math.isfinite(v) or v < lo or v > hi or (lo_open and v == lo):
        rng = f"{'(' if lo_open else '['}{lo:g}, {hi:g}]"
        raise ParamError(f"{name}={value!r} is outside {rng}{fix}")
    return v


def param(default: Any, doc: str, unit: str = "", lo: float = -math.inf, hi: float = math.inf, *,
          integer: bool = False, lo_open: bool = False, choices: Optional[Sequence[str]] = None,
          optional: bool = False, fix: str = ""):
    """A declared field: number in [lo, hi] (``integer``, ``lo_open``), bool (a bool default), or one of
    ``choices``; ``optional`` also accepts None."""
    kind = "bool" if isinstance(default, bool) else "choice" if choices else "number"
    meta = dict(doc=doc, unit=unit, lo=lo, hi=hi, integer=integer, lo_open=lo_open, kind=kind,
                choices=tuple(choices or ()), optional=optional, fix=fix)
    return field(default=default, metadata={"param": meta})


def check_field(name: str, value: Any, meta: Mapping) -> Any:
    """Validate one declared value; returns it normalised (int/float)."""
    if value is None and meta["optional"]:
        return None
    if meta["kind"] == "bool":
        if not isinstance(value, bool):
            raise ParamError(f"{name}={value!r} must be true or false")
        return value
    if meta["kind"] == "choice":
        if value not in meta["choices"]:
            raise ParamError(f"{name}={value!r} is not one of {', '.join(meta['choices'])}")
        return value
    return check_number(name, value, meta["lo"], meta["hi"], integer=meta["integer"], lo_open=meta["lo_open"],
                        fix=meta["fix"] or (f" ({meta['unit']})" if meta["unit"] else ""))


class ParamSet:
    """Base of a frozen dataclass of declared parameters; ``PREFIX`` names them in errors."""

    PREFIX = ""

    def __post_init__(self):
        for f in fields(self):
            meta = f.metadata.get("param")
            if meta is not None:
                object.__setattr__(self, f.name, check_field(f"{self.PREFIX}.{f.name}" if self.PREFIX else f.name,
                                                             getattr(self, f.name), meta))

    @classmethod
    def names(cls) -> List[str]:
        return [f.name for f in fields(cls)]

    @classmethod
    def describe(cls) -> List[dict]:
        """Every declared parameter: name, default, unit, range or choices, meaning (for --help, docs)."""
        out = []
        for f in fields(cls):
            m = f.metadata.get("param", {})
            if m.get("kind") == "number":
                rng = f"{'(' if m['lo_open'] else '['}{m['lo']:g}, {m['hi']:g}]"
            elif m.get("kind") == "choice":
                rng = " | ".join(m["choices"])
            else:
                rng = "true | false"
            out.append(dict(name=f.name, default=None if f.default is MISSING else f.default,
                            unit=m.get("unit", ""), range=rng, doc=m.get("doc", "")))
        return out

    def to_dict(self) -> dict:
        return {f.name: getattr(self, f.name) for f in fields(self)}


def reject_unknown(data: Mapping, known, prefix: str) -> None:
    """:class:`ParamError` for the first key of ``data`` not in ``known``, with a did-you-mean."""
    for key in data:
        if key not in known:
            near = difflib.get_close_matches(str(key), sorted(known), n=1)
            hint = f"; did you mean '{prefix}{near[0]}'?" if near else f"; known: {', '.join(sorted(known))}"
            raise ParamError(f"unknown parameter '{prefix}{key}'{hint}")
