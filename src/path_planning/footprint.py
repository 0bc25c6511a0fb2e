"""3-D collision solids and their footprints in the robot's height band. ROS-free.

A :class:`Solid` is one SDF ``<collision>`` at its full world pose (a 4×4 matrix). Its footprint is
the projection onto the floor of the part of it inside the band ``[z0, z1]``:

* an upright box is a :class:`~path_planning.world.Box` (exact), an upright cylinder and any
  sphere a :class:`~path_planning.world.Circle` (exact: a sphere's widest slice in the band);
* a mesh, and a box or cylinder tilted by roll/pitch, a :class:`~path_planning.world.Polygon`:
  the union of the mesh's triangles clipped to the band and projected, plus its cross-sections at
  the band's two planes (the boundary of "solid ∩ slab" is exactly these, so its projection is the
  footprint; exact for meshes, a tilted cylinder is first a 64-gon circumscribing it).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Optional, Tuple

import numpy as np

TILT_TOL = 1e-6          # |roll|, |pitch| below this (rad) count as upright
CYLINDER_SIDES = 64      # a tilted cylinder's mesh: a circumscribing 64-gon prism


@dataclass(eq=False)
class Solid:
    """One collision element: ``kind`` box | cylinder | sphere | mesh, in the world frame ``pose``."""

    name: str
    kind: str
    pose: np.ndarray                       # 4×4 world transform of the geometry's frame
    size: Tuple[float, ...] = ()           # box (sx, sy, sz); cylinder (radius, length); sphere (radius,)
    vertices: Optional[np.ndarray] = None  # mesh: (V, 3) in the geometry frame, scale applied
    faces: Optional[np.ndarray] = None     # mesh: (F, 3) vertex indices
    source: str = ""                       # the file and element it came from
    static: bool = True
    extra: dict = field(default_factory=dict)

    @property
    def tilted(self) -> bool:
        return abs(self.pose[2, 2] - 1.0) > TILT_TOL

    def world_vertices(self) -> np.ndarray:
        """The solid as a triangle mesh's vertices in the world frame (V, 3), with :meth:`mesh_faces`."""
        v, _ = self._mesh()
        return v @ self.pose[:3, :3].T + self.pose[:3, 3]

    def mesh_faces(self) -> np.ndarray:
        return self._mesh()[1]

    def _mesh(self):
        if self.kind == "mesh":
            return self.vertices, self.faces
        import trimesh
        if self.kind == "box":
            m = trimesh.creation.box(extents=self.size)
        elif self.kind == "cylinder":
            r, length = self.size
            m = trimesh.creation.cylinder(radius=r / math.cos(math.pi / CYLINDER_SIDES), height=length,
                                          sections=CYLINDER_SIDES)
        else:
            m = trimesh.creation.icosphere(subdivisions=2, radius=self.size[0])
        return np.asarray(m.vertices, float), np.asarray(m.faces, int)

    def aabb(self) -> Tuple[float, float, float, float]:
        """The solid's extent in the plane, at every height: (x_min, x_max, y_min, y_max)."""
        if self.kind == "mesh":
            v = self.world_vertices()
            return float(v[:, 0].min()), float(v[:, 0].max()), float(v[:, 1].min()), float(v[:, 1].max())
        return band_footprint(self, -math.inf, math.inf).aabb()

    def z_range(self) -> Tuple[float, float]:
        """Lowest and highest point (world z)."""
        R, t = self.pose[:3, :3], self.pose[:3, 3]
        if self.kind == "box":
            ext = 0.5 * np.abs(R) @ np.asarray(self.size)
            return float(t[2] - ext[2]), float(t[2] + ext[2])
        if self.kind == "cylinder":
            r, length = self.size
            cz = abs(R[2, 2])
            e = cz * length / 2.0 + r * math.sqrt(max(0.0, 1.0 - cz * cz))
            return float(t[2] - e), float(t[2] + e)
        if self.kind == "sphere":
            return float(t[2] - self.size[0]), float(t[2] + self.size[0])
        z = self.world_vertices()[:, 2]
        return float(z.min()), float(z.max())


def yaw_of(pose: np.ndarray) -> float:
    return math.atan2(pose[1, 0], pose[0, 0])


def band_footprint(s: Solid, z0: float, z1: float):
    """The solid's footprint in [z0, z1] as a Box, Circle or Polygon (kind "wall"); None when the
    solid does not reach into the band."""
    from .world import Box, Circle, Polygon  # the world's shape types; world imports this module
    lo, hi = s.z_range()
    if hi <= z0 or lo >= z1:
        return None
    t = s.pose[:3, 3]
    if s.kind == "sphere":
        r = s.size[0]
        dz = 0.0 if z0 <= t[2] <= z1 else min(abs(t[2] - z0), abs(t[2] - z1))
        return Circle(s.name, float(t[0]), float(t[1]), math.sqrt(max(r * r - dz * dz, 0.0)), lo, hi)
    if not s.tilted and s.kind == "box":
        sx, sy, sz = s.size
        return Box(s.name, float(t[0]), float(t[1]), sx, sy, yaw=yaw_of(s.pose), size_z=sz, z=float(t[2]))
    if not s.tilted and s.kind == "cylinder":
        return Circle(s.name, float(t[0]), float(t[1]), s.size[0], lo, hi)
    geom = mesh_footprint(s.world_vertices(), s.mesh_faces(), z0, z1)
    if geom is None or geom.is_empty:
        return None
    return Polygon(s.name, geom, lo, hi)


def mesh_footprint(v: np.ndarray, f: np.ndarray, z0: float, z1: float):
    """Footprint (a shapely (Multi)Polygon, possibly with holes) of a closed triangle mesh in [z0, z1]."""
    import shapely
    import trimesh
    mesh = trimesh.Trimesh(v, f)   # process: merged duplicate vertices make the sections' rings close
    zmin, zmax = float(v[:, 2].min()), float(v[:, 2].max())
    parts = []
    clipped = mesh
    if zmin < z0:
        clipped = trimesh.intersections.slice_mesh_plane(clipped, [0, 0, 1], [0, 0, z0])
    if clipped is not None and len(clipped.faces) and zmax > z1:
        clipped = trimesh.intersections.slice_mesh_plane(clipped, [0, 0, -1], [0, 0, z1])
    if clipped is not None and len(clipped.faces):
        tri = np.asarray(clipped.vertices)[np.asarray(clipped.faces)][..., :2]      # (F, 3, 2)
        area = 0.5 * np.abs(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]))
        tri = tri[area > 1e-12]
        if len(tri):
            parts.append(shapely.union_all(shapely.polygons(np.concatenate([tri, tri[:, :1]], axis=1))))
    for z in (z0, z1):
        if zmin < z < zmax:
            sec = _section(mesh, z)
            if sec is not None:
                parts.append(sec)
    if not parts:
        return None
    geom = shapely.union_all(parts)
    return shapely.simplify(geom, 0.0) if not geom.is_empty else geom


def _section(mesh, z: float):
    """The solid's cross-section at height z: faces of the section lines kept by even-odd parity."""
    import shapely
    from trimesh.intersections import mesh_plane
    segs = np.asarray(mesh_plane(mesh, [0, 0, 1], [0, 0, z]))
    if len(segs) == 0:
        return None
    seg2 = np.round(segs[..., :2], 7)  # one endpoint for a point two faces share
    faces = shapely.get_parts(shapely.polygonize(shapely.linestrings(seg2)))
    keep = []
    for face in faces:
        p = shapely.get_coordinates(face.representative_point())[0]
        a, b = seg2[:, 0], seg2[:, 1]
        cross = ((a[:, 1] > p[1]) != (b[:, 1] > p[1]))
        with np.errstate(divide="ignore", invalid="ignore"):
            xi = a[:, 0] + (p[1] - a[:, 1]) * (b[:, 0] - a[:, 0]) / (b[:, 1] - a[:, 1])
        if int(np.count_nonzero(cross & (xi > p[0]))) % 2 == 1:
            keep.append(face)
    return shapely.union_all(keep) if keep else None
