"""World model: obstacle footprints in the plane, loaded from a Gazebo SDF world and the
virtual-obstacle sets of ``params/obstacles.yaml``.

The same ``.world`` file is read by the planners and by the simulator, so the walls the robots plan
around are the walls they bump into: the planners see each collision element's footprint in the
robot's height band (:class:`Box`, :class:`Circle`, :class:`Polygon`), the simulator the 3-D solids
(``World.solids``). ROS-free.
"""
from __future__ import annotations

import logging
import math
import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field, replace
from typing import Dict, Iterable, List, Optional, Sequence, Tuple

import numpy as np

from path_planning.errors import WorldError
from path_planning.sdf import pose_matrix
from path_planning.yamlfile import read_mapping

BOUNDS_MARGIN = 0.5    # m beyond the obstacles' extent, when the world gives no bounds
HEIGHT_MARGIN = 0.05   # m above the robot's height: the top of the band in which obstacles count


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
class Circle:
    """A round footprint: an upright cylinder, or a sphere's widest slice in the robot's band."""

    name: str
    cx: float
    cy: float
    radius: float
    z_min: float = 0.0
    z_max: float = 0.5
    kind: str = "wall"

    def aabb(self) -> Tuple[float, float, float, float]:
        r = self.radius
        return self.cx - r, self.cx + r, self.cy - r, self.cy + r

    def contains(self, x: float, y: float, margin: float = 0.0) -> bool:
        return math.hypot(x - self.cx, y - self.cy) <= self.radius + margin


@dataclass(frozen=True, eq=False)
class Polygon:
    """Any other footprint (a mesh's, a tilted element's): a shapely (Multi)Polygon, holes allowed."""

    name: str
    geom: object
    z_min: float = 0.0
    z_max: float = 0.5
    kind: str = "wall"

    def aabb(self) -> Tuple[float, float, float, float]:
        x0, y0, x1, y1 = self.geom.bounds
        return float(x0), float(x1), float(y0), float(y1)

    def rings(self) -> List[np.ndarray]:
        """Every boundary ring (exteriors and holes), each (K, 2) without the repeated last vertex."""
        import shapely
        out = []
        for part in shapely.get_parts(self.geom):
            for ring in [part.exterior, *part.interiors]:
                out.append(np.asarray(ring.coords)[:-1, :2])
        return out

    def contains(self, x: float, y: float, margin: float = 0.0) -> bool:
        import shapely
        return bool(shapely.distance(self.geom, shapely.Point(x, y)) <= margin)


@dataclass(frozen=True)
class World:
    """Obstacle footprints inside rectangular bounds (x_min, x_max, y_min, y_max).

    ``boxes`` holds the SDF's upright boxes and the virtual obstacles; ``circles`` and ``polygons``
    the other footprints. ``solids`` are the 3-D collision elements (for the simulator),
    ``above_band`` the names of those entirely outside the band, ``skipped`` what was not used and
    why, ``stock`` the unresolved includes of Gazebo's floor and light (``sdf.STOCK``: nothing to
    collide with), ``band`` the robot's height band (z_min, z_max) and ``bounds_from`` where the
    bounds came from.
    """

    boxes: Tuple[Box, ...] = ()
    bounds: Tuple[float, float, float, float] = (-6.0, 6.0, -6.0, 6.0)
    source: str = ""
    circles: Tuple[Circle, ...] = ()
    polygons: Tuple[Polygon, ...] = ()
    solids: tuple = ()
    band: Tuple[float, float] = (0.0, math.inf)
    skipped: Tuple[Tuple[str, str], ...] = ()
    above_band: Tuple[str, ...] = ()
    bounds_from: str = "explicit"
    model_path: Tuple[str, ...] = ()
    stock: Tuple[str, ...] = ()

    @property
    def walls(self) -> Tuple[Box, ...]:
        return tuple(b for b in self.boxes if b.kind == "wall")

    @property
    def virtual(self) -> Tuple[Box, ...]:
        return tuple(b for b in self.boxes if b.kind == "virtual")

    @property
    def shapes(self) -> tuple:
        """Every footprint: boxes, circles, polygons."""
        return self.boxes + self.circles + self.polygons

    @property
    def boxes_only(self) -> bool:
        return not self.circles and not self.polygons

    def with_boxes(self, extra: Iterable[Box]) -> "World":
        return replace(self, boxes=self.boxes + tuple(extra))

    def box_at(self, x: float, y: float, margin: float = 0.0):
        """The first obstacle (any shape) containing (x, y) grown by ``margin``, or None."""
        for b in self.shapes:
            if b.contains(x, y, margin):
                return b
        return None

    def box_arrays(self) -> Dict[str, np.ndarray]:
        """Centres, half sizes and yaw cos/sin of the boxes as arrays, for vectorized geometry."""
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

def robot_height(urdf_path: Optional[str] = None) -> float:
    """Height [m] of the robot's highest collision point above base_footprint, from its URDF."""
    path = urdf_path or os.path.join(package_root(), "urdf", "turtlebot3_burger.urdf")
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as exc:
        raise WorldError(f"robot URDF {path}: {exc}") from None
    parent = {j.find("child").get("link"): j for j in root.findall("joint") if j.find("child") is not None}

    def origin(el) -> np.ndarray:
        o = el.find("origin") if el is not None else None
        xyz = [float(v) for v in (o.get("xyz", "0 0 0") if o is not None else "0 0 0").split()]
        rpy = [float(v) for v in (o.get("rpy", "0 0 0") if o is not None else "0 0 0").split()]
        return pose_matrix(xyz + rpy)

    def link_pose(name: str) -> np.ndarray:
        j = parent.get(name)
        return np.eye(4) if j is None else link_pose(j.find("parent").get("link")) @ origin(j)

    top = 0.0
    for link in root.findall("link"):
        for coll in link.findall("collision"):
            m = link_pose(link.get("name")) @ origin(coll)
            g = coll.find("geometry")
            R, z = m[:3, :3], m[2, 3]
            if g.find("box") is not None:
                e = 0.5 * np.abs(R[2]) @ np.array([float(v) for v in g.find("box").get("size").split()])
            elif g.find("cylinder") is not None:
                c = g.find("cylinder")
                r, h, cz = float(c.get("radius")), float(c.get("length")), abs(R[2, 2])
                e = cz * h / 2.0 + r * math.sqrt(max(0.0, 1.0 - cz * cz))
            elif g.find("sphere") is not None:
                e = float(g.find("sphere").get("radius"))
            else:
                continue
            top = max(top, z + e)
    if top <= 0.0:
        raise WorldError(f"robot URDF {path}: no box, cylinder or sphere collision to take the height from")
    return top


def _extent(shapes) -> Optional[Tuple[float, float, float, float]]:
    """(x_min, x_max, y_min, y_max) over shapes or solids (anything with ``aabb()``), or None."""
    boxes = [s.aabb() for s in shapes]
    if not boxes:
        return None
    a = np.array(boxes)
    return float(a[:, 0].min()), float(a[:, 1].max()), float(a[:, 2].min()), float(a[:, 3].max())


def _sidecar_bounds(path: str) -> Optional[Tuple[float, ...]]:
    """Bounds from ``<world>.yaml`` beside the world file (``bounds: [x_min, x_max, y_min, y_max]``)."""
    side = path + ".yaml"
    if not os.path.isfile(side):
        return None
    data = read_mapping(side, WorldError, "world settings file")
    unknown = set(data) - {"bounds"}
    if unknown:
        raise WorldError(f"{side}: unknown key(s) {sorted(unknown)}; known: bounds")
    return _check_bounds(data.get("bounds"), side)


def _check_bounds(b, where: str) -> Tuple[float, float, float, float]:
    try:
        x0, x1, y0, y1 = (float(v) for v in b)
    except (TypeError, ValueError):
        raise WorldError(f"{where}: bounds {b!r} must be four numbers x_min x_max y_min y_max") from None
    if not (x0 < x1 and y0 < y1):
        raise WorldError(f"{where}: bounds {b!r} need x_min < x_max and y_min < y_max")
    return x0, x1, y0, y1


def load_world(path: str, bounds: Optional[Sequence[float]] = None, robot_top: Optional[float] = None,
               strict: bool = False, warn=None) -> World:
    """Every collision element of a Gazebo SDF world, its footprint in the robot's height band.

    ``bounds``: explicit (x_min, x_max, y_min, y_max); else ``<path>.yaml``'s ``bounds``; else the
    extent of every obstacle (in band or not) plus :data:`BOUNDS_MARGIN`. ``robot_top``: the band's
    top (default: the Burger's URDF height + :data:`HEIGHT_MARGIN`). What cannot be used is listed in
    ``World.skipped`` and in one warning through ``warn`` (default: :mod:`logging`); ``strict``
    raises it as a :class:`WorldError` instead.
    """
    from .footprint import band_footprint
    from .sdf import SdfError, SdfReader, model_path
    if not os.path.isfile(path):
        raise WorldError(f"world file not found: {path} (pass an existing .world, e.g. worlds/mundo.world)")
    top = robot_height() + HEIGHT_MARGIN if robot_top is None else float(robot_top)
    try:
        content = SdfReader(model_path(path, os.path.join(package_root(), "models"))).world(path)
    except SdfError as exc:
        raise WorldError(str(exc)) from None
    names = _unique_names([s.name for s in content.solids], [s.extra["named"] for s in content.solids])
    boxes, circles, polys, above = [], [], [], []
    for s, n in zip(content.solids, names):
        s.name = n
        fp = band_footprint(s, 0.0, top)
        if fp is None:
            above.append(n)
        elif isinstance(fp, Box):
            boxes.append(fp)
        elif isinstance(fp, Circle):
            circles.append(fp)
        else:
            polys.append(fp)
    if bounds is not None:
        b, how = _check_bounds(bounds, path), "explicit"
    elif _sidecar_bounds(path) is not None:
        b, how = _sidecar_bounds(path), f"{os.path.basename(path)}.yaml"
    else:
        ext = _extent([s for s in content.solids])
        if ext is None:
            raise WorldError(f"{path}: no obstacle to take the bounds from; pass bounds explicitly"
                             + (f" (skipped: {_skipped_text(content.skipped)})" if content.skipped else ""))
        m = BOUNDS_MARGIN
        b, how = (ext[0] - m, ext[1] + m, ext[2] - m, ext[3] + m), f"obstacle extent + {m} m"
    world = World(boxes=tuple(boxes), circles=tuple(circles), polygons=tuple(polys), bounds=b, source=path,
                  band=(0.0, top), skipped=tuple(content.skipped), above_band=tuple(above),
                  solids=tuple(content.solids), bounds_from=how, model_path=tuple(content.search),
                  stock=tuple(content.stock))
    if content.skipped:
        msg = (f"{path}: {len(content.skipped)} element(s) not used: {_skipped_text(content.skipped)}"
               f" (model path searched for model://: {', '.join(content.search)}; add folders with GAZEBO_MODEL_PATH)")
        if strict:
            raise WorldError(msg)
        (warn or logging.getLogger("path_planning.world").warning)(msg)
    return world


def _skipped_text(skipped) -> str:
    return "; ".join(f"{el}: {why}" for el, why in skipped)


def _unique_names(full: List[str], named: List[bool]) -> List[str]:
    """Short names for scoped ones (model::…::link::collision): the link (plus the collision when the
    link has several), after its model's name when ``named`` (an included or nested model), and
    after as many more enclosing models as make it unique in the world."""
    parts = [f.split("::") for f in full]
    per_link: Dict[str, int] = {}
    for p in parts:
        per_link["::".join(p[:-1])] = per_link.get("::".join(p[:-1]), 0) + 1

    def cand(p: List[str], n: int) -> str:
        own = [p[-1]] if per_link["::".join(p[:-1])] > 1 or len(p) < 2 else []
        return "::".join(p[max(0, len(p) - 1 - n):len(p) - 1] + own)

    k = [2 if n and len(p) > 2 else 1 for p, n in zip(parts, named)]
    while True:
        out = [cand(p, n) for p, n in zip(parts, k)]
        count: Dict[str, int] = {}
        for o in out:
            count[o] = count.get(o, 0) + 1
        dup = [i for i, o in enumerate(out) if count[o] > 1 and k[i] < len(parts[i]) - 1]
        if not dup:
            return out
        for i in dup:
            k[i] += 1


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


def parse_bounds(value) -> Optional[Tuple[float, float, float, float]]:
    """Bounds from a CLI flag, launch arg or param: "" / None (from the world), "x0 x1 y0 y1", or a list."""
    if value is None or (isinstance(value, str) and not value.strip()):
        return None
    if isinstance(value, str):
        value = value.replace(",", " ").split()
    return _check_bounds(value, "bounds")


def build_world(world_path: Optional[str] = None, obstacles: str = "none",
                obstacles_path: Optional[str] = None, bounds: Optional[Sequence[float]] = None,
                strict: bool = False, warn=None) -> Tuple[World, ObstacleSet]:
    """The planning world: SDF obstacles plus a named virtual obstacle set. Returns (world, set)."""
    world = load_world(world_path or default_world_path(), bounds, strict=strict, warn=warn)
    cat = ObstacleCatalog.load(obstacles_path or default_obstacles_path())
    oset = cat.get(obstacles)
    return world.with_boxes(oset.boxes), oset
