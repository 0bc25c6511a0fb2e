"""Read every collision element of a Gazebo SDF world (SDF 1.4–1.7) as a 3-D :class:`Solid`.

Walks ``<model>`` (nested to any depth) and ``<include>`` (``model://NAME`` through
GAZEBO_MODEL_PATH, the package's ``models/`` and the world file's folder, as Gazebo does;
``package://``, ``file://`` and relative URIs too), composing world ∘ model ∘ … ∘ link ∘ collision
poses in 3-D. ``<state>`` poses override the model and link poses of top-level models, as Gazebo
does when it loads a saved world. Whatever cannot be used (an unresolved include, a heightmap, a
mesh file that is missing) is listed in ``skipped`` with the element and the reason: nothing is
dropped silently. ROS-free (``package://`` asks rospkg when it is there).
"""
from __future__ import annotations

import functools
import math
import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from .errors import WorldError
from .footprint import Solid

UNSUPPORTED = ("plane", "heightmap", "polyline", "image")


class SdfError(WorldError):
    """A world or model file that cannot be read; the message names the file and the element."""


# Gazebo's stock models that hold nothing in the robots' height band: an unresolved include of one
# is noted (World.stock), not warned about (every TurtleBot3 world and mundo.world include both).
STOCK = {"model://ground_plane": "Gazebo's floor (the plane the robots drive on)",
         "model://sun": "Gazebo's light"}


@dataclass
class SdfContent:
    solids: List[Solid] = field(default_factory=list)
    skipped: List[Tuple[str, str]] = field(default_factory=list)   # (element, why)
    stock: List[str] = field(default_factory=list)                  # unresolved STOCK includes
    files: List[str] = field(default_factory=list)                  # every file read
    search: List[str] = field(default_factory=list)                 # the model path searched


def pose_matrix(vals: Sequence[float]) -> np.ndarray:
    """4×4 transform of an SDF pose (x y z roll pitch yaw), R = Rz(yaw)·Ry(pitch)·Rx(roll)."""
    x, y, z, r, p, w = vals
    cr, sr, cp, sp, cw, sw = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(w), math.sin(w)
    m = np.eye(4)
    m[:3, :3] = [[cw * cp, cw * sp * sr - sw * cr, cw * sp * cr + sw * sr],
                 [sw * cp, sw * sp * sr + cw * cr, sw * sp * cr - cw * sr],
                 [-sp, cp * sr, cp * cr]]
    m[:3, 3] = (x, y, z)
    return m


def _pose(el: Optional[ET.Element], where: str) -> np.ndarray:
    text = el.findtext("pose") if el is not None else None
    if text is None or not text.strip():
        return np.eye(4)
    try:
        vals = tuple(float(v) for v in text.split())
    except ValueError:
        raise SdfError(f"{where}: <pose> '{text.strip()}' is not six numbers") from None
    if len(vals) != 6:
        raise SdfError(f"{where}: <pose> '{text.strip()}' has {len(vals)} values, expected 6 (x y z roll pitch yaw)")
    return pose_matrix(vals)


def _numbers(text: Optional[str], n: int, where: str, what: str) -> Tuple[float, ...]:
    try:
        vals = tuple(float(v) for v in (text or "").split())
    except ValueError:
        vals = ()
    if len(vals) != n:
        raise SdfError(f"{where}: {what} '{(text or '').strip()}' is not {n} number{'s' if n > 1 else ''}")
    return vals


def model_path(world_file: str, package_models: Optional[str]) -> List[str]:
    """Folders searched for ``model://NAME``, in Gazebo's order, then the package's and the world's."""
    dirs = [d for d in os.environ.get("GAZEBO_MODEL_PATH", "").split(":") if d]
    dirs += [d for d in (package_models, os.path.dirname(os.path.abspath(world_file))) if d]
    out = []
    for d in dirs:
        d = os.path.abspath(os.path.expanduser(d))
        if d not in out:
            out.append(d)
    return out


class SdfReader:
    """One world file's walk; ``search`` is the model path (see :func:`model_path`)."""

    def __init__(self, search: Sequence[str]):
        self.search = list(search)
        self.out = SdfContent(search=self.search)

    # -- URIs -----------------------------------------------------------------------------------
    def resolve(self, uri: str, base_dir: str) -> Tuple[Optional[str], str]:
        """(path or None, where it was looked for) of a model or file URI."""
        uri = uri.strip()
        if uri.startswith("model://"):
            rest = uri[len("model://"):].lstrip("/")
            tried = [os.path.join(d, rest) for d in self.search]
            for p in tried:
                if os.path.exists(p):
                    return p, ""
            return None, "not in the model path"
        if uri.startswith("package://"):
            pkg, _, rest = uri[len("package://"):].partition("/")
            try:
                import rospkg
                p = os.path.join(rospkg.RosPack().get_path(pkg), rest)
            except Exception as exc:  # rospkg absent or package unknown
                return None, f"package '{pkg}' not found through rospack ({type(exc).__name__})"
            return (p, "") if os.path.exists(p) else (None, f"{p} does not exist")
        if uri.startswith("file://"):
            p = uri[len("file://"):]
            p = p if os.path.isabs(p) else os.path.join(base_dir, p)
            return (p, "") if os.path.exists(p) else (None, f"{p} does not exist")
        p = uri if os.path.isabs(uri) else os.path.join(base_dir, uri)
        return (p, "") if os.path.exists(p) else (None, f"{p} does not exist")

    @staticmethod
    def model_file(folder: str) -> str:
        """The SDF of a model folder: model.config's newest ``<sdf>`` (up to 1.7), else model.sdf."""
        cfg = os.path.join(folder, "model.config")
        best, best_v = None, -1.0
        if os.path.isfile(cfg):
            try:
                for el in ET.parse(cfg).getroot().findall("sdf"):
                    try:
                        v = float(el.get("version", "0"))
                    except ValueError:
                        v = 0.0
                    if el.text and v <= 1.7 and v > best_v:
                        best, best_v = os.path.join(folder, el.text.strip()), v
            except ET.ParseError as exc:
                raise SdfError(f"{cfg}: malformed XML: {exc}") from None
        if best and os.path.isfile(best):
            return best
        return os.path.join(folder, "model.sdf")

    # -- walk -----------------------------------------------------------------------------------
    def world(self, path: str) -> SdfContent:
        root = self._parse(path)
        world_el = root.find("world") if root.tag == "sdf" else None
        if world_el is None:
            raise SdfError(f"{path}: no <sdf><world> element")
        state_models: Dict[str, np.ndarray] = {}
        state_links: Dict[Tuple[str, str], np.ndarray] = {}
        for st in world_el.findall("state"):
            for m in st.findall("model"):
                mname = m.get("name", "")
                if m.find("pose") is not None:
                    state_models[mname] = _pose(m, f"{path}: <state> model '{mname}'")
                for ln in m.findall("link"):
                    if ln.find("pose") is not None:
                        state_links[(mname, ln.get("name", ""))] = _pose(
                            ln, f"{path}: <state> link '{mname}::{ln.get('name')}'")
        base = os.path.dirname(os.path.abspath(path))
        for el in world_el:
            if el.tag == "model":
                self.model(el, np.eye(4), (), path, base, state_models, state_links)
            elif el.tag == "include":
                self.include(el, np.eye(4), (), path, base)
        return self.out

    def _parse(self, path: str) -> ET.Element:
        try:
            root = ET.parse(path).getroot()
        except ET.ParseError as exc:
            raise SdfError(f"{path}: malformed XML: {exc}") from None
        self.out.files.append(path)
        return root

    def include(self, el: ET.Element, parent: np.ndarray, scope: Tuple[str, ...], path: str, base: str,
                static: bool = False) -> None:
        uri = (el.findtext("uri") or "").strip()
        where = f"{path}: <include> '{uri}'"
        if not uri:
            raise SdfError(f"{path}: an <include> has no <uri>")
        folder, why = self.resolve(uri, base)
        if folder is None and uri.rstrip("/") in STOCK:
            self.out.stock.append(uri.rstrip("/"))
            return
        if folder is None:
            self.out.skipped.append((f"include {uri}" + (f" (in {'::'.join(scope)})" if scope else ""),
                                     f"unresolved: {why}"))
            return
        mfile = self.model_file(folder) if os.path.isdir(folder) else folder
        if not os.path.isfile(mfile):
            self.out.skipped.append((f"include {uri}", f"{folder} has no model.sdf"))
            return
        root = self._parse(mfile)
        model = root.find("model") if root.tag == "sdf" else (root if root.tag == "model" else None)
        if model is None:
            self.out.skipped.append((f"include {uri}", f"{mfile} has no <model>"))
            return
        name = (el.findtext("name") or "").strip() or model.get("name") or os.path.basename(folder)
        pose = parent @ _pose(el, where) if el.find("pose") is not None else parent @ _pose(model, where)
        st = el.findtext("static")
        is_static = static or (st or "").strip().lower() in ("1", "true")
        self.model(model, pose, scope, mfile, os.path.dirname(mfile), {}, {}, name=name, own_pose=False,
                   static=is_static, named=True)

    def model(self, model: ET.Element, parent: np.ndarray, scope: Tuple[str, ...], path: str, base: str,
              state_models, state_links, name: Optional[str] = None, own_pose: bool = True,
              static: bool = False, named: bool = False) -> None:
        """Walk a model; ``named``: its elements' short names start with the model's (included or nested)."""
        mname = name or model.get("name")
        if not mname:
            raise SdfError(f"{path}: a <model> has no name attribute")
        where = f"{path}: model '{'::'.join(scope + (mname,))}'"
        top = not scope
        if top and mname in state_models:
            mpose = state_models[mname]
        else:
            mpose = parent @ _pose(model, where) if own_pose else parent
        static = static or (model.findtext("static") or "").strip().lower() in ("1", "true")
        sc = scope + (mname,)
        for child in model:
            if child.tag == "model":
                self.model(child, mpose, sc, path, base, {}, {}, static=static)
            elif child.tag == "include":
                self.include(child, mpose, sc, path, base, static)
            elif child.tag == "link":
                lname = child.get("name") or ""
                if top and (mname, lname) in state_links:
                    lpose = state_links[(mname, lname)]   # state link poses are world poses
                else:
                    lpose = mpose @ _pose(child, f"{where} link '{lname}'")
                for coll in child.findall("collision"):
                    self.collision(coll, lpose, sc + (lname,), path, base, static, named or not top)

    def collision(self, coll: ET.Element, lpose: np.ndarray, scope: Tuple[str, ...], path: str, base: str,
                  static: bool, named: bool) -> None:
        cname = coll.get("name", "")
        full = "::".join(scope + (cname,))
        where = f"{path}: collision '{full}'"
        pose = lpose @ _pose(coll, where)
        geo = coll.find("geometry")
        kinds = [g for g in (geo if geo is not None else [])]
        if not kinds:
            self.out.skipped.append((full, "no <geometry>"))
            return
        g = kinds[0]
        common = dict(name=full, pose=pose, source=where, static=static, extra={"named": named})
        if g.tag == "box":
            size = _numbers(g.findtext("size"), 3, where, "<box><size>")
            if min(size) <= 0:
                raise SdfError(f"{where}: box size {' '.join(map(str, size))} must be positive")
            self.out.solids.append(Solid(kind="box", size=size, **common))
        elif g.tag == "cylinder":
            r = _numbers(g.findtext("radius"), 1, where, "<cylinder><radius>")[0]
            length = _numbers(g.findtext("length"), 1, where, "<cylinder><length>")[0]
            if r <= 0 or length <= 0:
                raise SdfError(f"{where}: cylinder radius {r} and length {length} must be positive")
            self.out.solids.append(Solid(kind="cylinder", size=(r, length), **common))
        elif g.tag == "sphere":
            r = _numbers(g.findtext("radius"), 1, where, "<sphere><radius>")[0]
            if r <= 0:
                raise SdfError(f"{where}: sphere radius {r} must be positive")
            self.out.solids.append(Solid(kind="sphere", size=(r,), **common))
        elif g.tag == "mesh":
            self.mesh(g, common, base, where, full)
        elif g.tag in UNSUPPORTED:
            self.out.skipped.append((full, f"<{g.tag}> geometry is not supported"))
        else:
            self.out.skipped.append((full, f"unknown geometry <{g.tag}>"))

    def mesh(self, g: ET.Element, common: dict, base: str, where: str, full: str) -> None:
        uri = (g.findtext("uri") or "").strip()
        if g.find("submesh") is not None:
            self.out.skipped.append((full, f"mesh {uri}: <submesh> is not supported"))
            return
        scale = _numbers(g.findtext("scale"), 3, where, "<mesh><scale>") if g.find("scale") is not None else (1, 1, 1)
        path, why = self.resolve(uri, base)
        if path is None:
            self.out.skipped.append((full, f"mesh {uri} unresolved: {why}"))
            return
        try:
            v, f = load_mesh(path)
        except Exception as exc:  # trimesh raises many types; the element is named either way
            self.out.skipped.append((full, f"mesh {path} unreadable: {exc}"))
            return
        common["extra"].update(uri=uri, file=path, scale=scale)
        self.out.solids.append(Solid(kind="mesh", vertices=v * np.asarray(scale, float), faces=f, **common))


@functools.lru_cache(maxsize=64)
def load_mesh(path: str) -> Tuple[np.ndarray, np.ndarray]:
    """Vertices (metres, COLLADA ``<unit>`` applied) and faces of an STL, OBJ or COLLADA file
    (cached: worlds use one mesh many times; callers must not modify the arrays)."""
    import trimesh
    loaded = trimesh.load(path, force="mesh", process=False)
    v = np.asarray(loaded.vertices, float)
    f = np.asarray(loaded.faces, int)
    if len(f) == 0:
        raise ValueError("no triangles")
    if path.lower().endswith(".dae"):
        v = v * _collada_meter(path)
    return v, f


def _collada_meter(path: str) -> float:
    """COLLADA's ``<asset><unit meter>``, which Gazebo applies and trimesh leaves to the caller."""
    for _, el in ET.iterparse(path):
        if el.tag.endswith("}unit") or el.tag == "unit":
            try:
                return float(el.get("meter", "1"))
            except ValueError:
                return 1.0
        if el.tag.endswith("}asset"):
            break
    return 1.0
