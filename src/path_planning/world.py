"""World model: rectangular obstacles in the plane, loaded from a Gazebo SDF world and the
virtual-obstacle sets of ``params/obstacles.yaml``.

The same ``.world`` file is read by the planners and by the simulator, so the walls the robots
plan around are the walls they bump into. ROS-free.
"""
from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field, replace
from typing import Dict, Iterable, List, Optional, Sequence, Tuple

import numpy as np

from path_planning.errors import WorldError
from path_planning.geometry import wrap_angle
from path_planning.yamlfile import read_mapping

DEFAULT_BOUNDS = (-6.0, 6.0, -6.0, 6.0)


@dataclass(frozen=True)
class Box:
    """A box obstacle: centre (cx, cy), yaw about z, full sizes along its own axes.

    ``kind`` is ``"wall"`` for walls that exist in the simulator, ``"virtual"`` for obstacles that
    exist only in Rviz and in the planners (the thesis's yellow obstacles).
    """

    name: str
    cx: float
    cy: float
    size_x: float
    size_y: float
    yaw: float = 0.0
    size_z: float = 0.5
    z: float = 0.0
    kind: str = "wall"

    def corners(self) -> np.ndarray:
        """The four corners in the world frame, counter-clockwise, shape (4, 2)."""
        hx, hy = self.size_x / 2.0, self.size_y / 2.0
        local = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        rot = np.array([[c, -s], [s, c]])
        return local @ rot.T + np.array([self.cx, self.cy])

    def aabb(self) -> Tuple[float, float, float, float]:
        """Axis-aligned bounds (x_min, x_max, y_min, y_max)."""
        c = self.corners()
        return float(c[:, 0].min()), float(c[:, 0].max()), float(c[:, 1].min()), float(c[:, 1].max())

    def contains(self, x: float, y: float, margin: float = 0.0) -> bool:
        """True if (x, y) is inside the box grown by ``margin`` (a rounded rectangle)."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        dx, dy = x - self.cx, y - self.cy
        lx, ly = c * dx + s * dy, -s * dx + c * dy
        ex = max(abs(lx) - self.size_x / 2.0, 0.0)
        ey = max(abs(ly) - self.size_y / 2.0, 0.0)
        return ex * ex + ey * ey <= margin * margin if margin > 0 else (ex == 0.0 and ey == 0.0)


@dataclass(frozen=True)
class World:
    """A set of box obstacles inside rectangular bounds (x_min, x_max, y_min, y_max)."""

    boxes: Tuple[Box, ...] = ()
    bounds: Tuple[float, float, float, float] = DEFAULT_BOUNDS
    source: str = ""

    @property
    def walls(self) -> Tuple[Box, ...]:
        return tuple(b for b in self.boxes if b.kind == "wall")

    @property
    def virtual(self) -> Tuple[Box, ...]:
        return tuple(b for b in self.boxes if b.kind == "virtual")

    def with_boxes(self, extra: Iterable[Box]) -> "World":
        return replace(self, boxes=self.boxes + tuple(extra))

    def with_bounds(self, bounds: Sequence[float]) -> "World":
        return replace(self, bounds=tuple(float(v) for v in bounds))

    def in_bounds(self, x: float, y: float) -> bool:
        x0, x1, y0, y1 = self.bounds
        return x0 <= x <= x1 and y0 <= y <= y1

    def box_at(self, x: float, y: float, margin: float = 0.0) -> Optional[Box]:
        """The first obstacle containing (x, y) grown by ``margin``, or None."""
        for b in self.boxes:
            if b.contains(x, y, margin):
                return b
        return None

    def box_arrays(self) -> Dict[str, np.ndarray]:
        """Centres, half sizes and yaw cos/sin as arrays, for vectorized geometry."""
        n = len(self.boxes)
        out = {
            "center": np.zeros((n, 2)),
            "half": np.zeros((n, 2)),
            "cos": np.ones(n),
            "sin": np.zeros(n),
        }
        for i, b in enumerate(self.boxes):
            out["center"][i] = (b.cx, b.cy)
            out["half"][i] = (b.size_x / 2.0, b.size_y / 2.0)
            out["cos"][i] = math.cos(b.yaw)
            out["sin"][i] = math.sin(b.yaw)
        return out


# --- SDF -----------------------------------------------------------------------------------------

def _pose6(text: Optional[str], where: str) -> Tuple[float, ...]:
    if text is None or not text.strip():
        return (0.0,) * 6
    try:
        vals = tuple(float(v) for v in text.split())
    except ValueError:
        raise WorldError(f"{where}: <pose> '{text.strip()}' is not six numbers") from None
    if len(vals) != 6:
        raise WorldError(f"{where}: <pose> '{text.strip()}' has {len(vals)} values, expected 6 (x y z roll pitch yaw)")
    return vals


def _compose(parent: Tuple[float, ...], child: Tuple[float, ...]) -> Tuple[float, ...]:
    """Planar composition of two poses (x, y, z, roll, pitch, yaw); roll and pitch are carried."""
    px, py, pz, _, _, pyaw = parent
    cx, cy, cz, cr, cp, cyaw = child
    c, s = math.cos(pyaw), math.sin(pyaw)
    return (px + c * cx - s * cy, py + s * cx + c * cy, pz + cz, cr, cp, pyaw + cyaw)


def load_world(path: str, bounds: Sequence[float] = DEFAULT_BOUNDS) -> World:
    """Read every ``<collision>`` box of every model of a Gazebo SDF world as a wall.

    Model pose, link pose and collision pose are composed (yaw included). Poses under
    ``<state>`` override the model and link poses when present, as Gazebo does when it loads a
    saved world. Includes (ground plane, sun) and non-box geometry are ignored.
    """
    if not os.path.isfile(path):
        raise WorldError(f"world file not found: {path} (pass an existing .world, e.g. worlds/mundo.world)")
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise WorldError(f"{path}: malformed XML: {exc}") from None
    world_el = root.find("world") if root.tag == "sdf" else None
    if world_el is None:
        raise WorldError(f"{path}: no <sdf><world> element")

    state_models: Dict[str, Tuple[float, ...]] = {}
    state_links: Dict[Tuple[str, str], Tuple[float, ...]] = {}
    for st in world_el.findall("state"):
        for m in st.findall("model"):
            mname = m.get("name", "")
            if m.find("pose") is not None:
                state_models[mname] = _pose6(m.findtext("pose"), f"{path}: <state> model '{mname}'")
            for ln in m.findall("link"):
                if ln.find("pose") is not None:
                    state_links[(mname, ln.get("name", ""))] = _pose6(
                        ln.findtext("pose"), f"{path}: <state> link '{mname}::{ln.get('name')}'")

    boxes: List[Box] = []
    for model in world_el.findall("model"):
        mname = model.get("name")
        if not mname:
            raise WorldError(f"{path}: a <model> has no name attribute")
        mpose = state_models.get(mname) or _pose6(model.findtext("pose"), f"{path}: model '{mname}'")
        for link in model.findall("link"):
            lname = link.get("name") or ""
            where = f"{path}: link '{mname}::{lname}'"
            if (mname, lname) in state_links:
                lpose = state_links[(mname, lname)]  # state link poses are world poses
            else:
                lpose = _compose(mpose, _pose6(link.findtext("pose"), where))
            for coll in link.findall("collision"):
                size_el = coll.find("geometry/box/size")
                if size_el is None:
                    continue
                cname = coll.get("name", "")
                try:
                    sx, sy, sz = (float(v) for v in (size_el.text or "").split())
                except ValueError:
                    raise WorldError(f"{where} collision '{cname}': <box><size> '{size_el.text}' is not three numbers") from None
                if min(sx, sy, sz) <= 0:
                    raise WorldError(f"{where} collision '{cname}': box size {sx} {sy} {sz} must be positive")
                x, y, z, _, _, yaw = _compose(lpose, _pose6(coll.findtext("pose"), f"{where} collision '{cname}'"))
                boxes.append(Box(name=lname or cname, cx=x, cy=y, size_x=sx, size_y=sy, size_z=sz,
                                 z=z, yaw=wrap_angle(yaw), kind="wall"))
    return World(boxes=tuple(boxes), bounds=tuple(float(v) for v in bounds), source=path)


# --- virtual obstacle sets -------------------------------------------------------------------------

@dataclass(frozen=True)
class ObstacleSet:
    """A named set of virtual obstacles, with an optional sampling region (x_min, x_max, y_min, y_max)."""

    name: str
    boxes: Tuple[Box, ...]
    region: Optional[Tuple[float, float, float, float]] = None


@dataclass
class ObstacleCatalog:
    """The contents of ``params/obstacles.yaml``: obstacle definitions and the tests' sets."""

    obstacles: Dict[str, Box]
    sets: Dict[str, dict] = field(default_factory=dict)
    prueba2_choices: Dict[int, Tuple[str, ...]] = field(default_factory=dict)
    source: str = ""

    @classmethod
    def load(cls, path: str) -> "ObstacleCatalog":
        data = read_mapping(path, WorldError, "obstacle file")
        obstacles = {}
        for name, o in (data.get("obstacles") or {}).items():
            try:
                obstacles[name] = Box(name=name, cx=float(o["cx"]), cy=float(o["cy"]), size_x=float(o["w"]),
                                      size_y=float(o["h"]), yaw=float(o.get("yaw", 0.0)), kind="virtual")
            except (KeyError, TypeError, ValueError):
                raise WorldError(f"{path}: obstacle '{name}' needs numeric cx, cy, w, h (got {o!r})") from None
        choices = {int(k): tuple(v) for k, v in (data.get("prueba2_choices") or {}).items()}
        cat = cls(obstacles=obstacles, sets=dict(data.get("sets") or {}), prueba2_choices=choices, source=path)
        for sname, s in cat.sets.items():
            for oname in cat._set_names(sname, s):
                if oname not in obstacles:
                    raise WorldError(f"{path}: set '{sname}' names unknown obstacle '{oname}'")
        for d, names in choices.items():
            for oname in names:
                if oname not in obstacles:
                    raise WorldError(f"{path}: prueba2 choice {d} names unknown obstacle '{oname}'")
        return cat

    @staticmethod
    def _set_names(sname: str, s) -> List[str]:
        if isinstance(s, list):
            return list(s)
        if isinstance(s, dict):
            return list(s.get("obstacles") or [])
        raise WorldError(f"set '{sname}' must be a list of obstacle names or a mapping with 'obstacles'")

    def set_names(self) -> List[str]:
        return sorted(self.sets)

    def get(self, name: str) -> ObstacleSet:
        """A named set; ``prueba2:4,1,7`` builds Prueba 2's set from three menu digits."""
        if name in ("", "none", None):
            return ObstacleSet(name="none", boxes=())
        if name.startswith("prueba2:"):
            return self.prueba2(name.split(":", 1)[1])
        if name not in self.sets:
            raise WorldError(f"unknown obstacle set '{name}' in {self.source}; known: "
                             f"{', '.join(self.set_names())}, or prueba2:D,D,D with digits 1-7")
        s = self.sets[name]
        region = None
        if isinstance(s, dict) and s.get("region") is not None:
            r = s["region"]
            region = (float(r["x_min"]), float(r["x_max"]), float(r["y_min"]), float(r["y_max"]))
        names = self._set_names(name, s)
        return ObstacleSet(name=name, boxes=tuple(self.obstacles[n] for n in names), region=region)

    def prueba2(self, digits) -> ObstacleSet:
        """Prueba 2's obstacles for menu digits (e.g. "4,1,7" or [4, 1, 7]); repeats allowed."""
        if isinstance(digits, str):
            parts = [p for p in digits.replace(" ", ",").split(",") if p]
        else:
            parts = list(digits)
        try:
            ds = [int(p) for p in parts]
        except ValueError:
            raise WorldError(f"Prueba 2 digits '{digits}' must be numbers 1-7, e.g. 4,1,7") from None
        bad = [d for d in ds if d not in self.prueba2_choices]
        if bad or not ds:
            raise WorldError(f"Prueba 2 digits {ds} must each be one of {sorted(self.prueba2_choices)}")
        names: List[str] = []
        for d in ds:
            for n in self.prueba2_choices[d]:
                if n not in names:
                    names.append(n)
        return ObstacleSet(name="prueba2:" + ",".join(str(d) for d in ds),
                           boxes=tuple(self.obstacles[n] for n in names))


def package_root() -> str:
    """The package's root directory (where worlds/, params/ and maps/ live)."""
    here = os.path.dirname(os.path.abspath(__file__))
    for cand in (os.path.join(here, "..", ".."), os.path.join(here, "..", "..", "..", "share", "path_planning")):
        cand = os.path.normpath(cand)
        if os.path.isfile(os.path.join(cand, "package.xml")):
            return cand
    try:
        import rospkg  # optional: an installed package
        return rospkg.RosPack().get_path("path_planning")
    except Exception:
        raise WorldError("cannot locate the path_planning package root (package.xml)") from None


def default_world_path() -> str:
    return os.path.join(package_root(), "worlds", "mundo.world")


def default_obstacles_path() -> str:
    return os.path.join(package_root(), "params", "obstacles.yaml")


def build_world(world_path: Optional[str] = None, obstacles: str = "none",
                obstacles_path: Optional[str] = None, bounds: Sequence[float] = DEFAULT_BOUNDS) -> Tuple[World, ObstacleSet]:
    """The planning world: SDF walls plus a named virtual obstacle set. Returns (world, set)."""
    world = load_world(world_path or default_world_path(), bounds)
    cat = ObstacleCatalog.load(obstacles_path or default_obstacles_path())
    oset = cat.get(obstacles)
    return world.with_boxes(oset.boxes), oset
