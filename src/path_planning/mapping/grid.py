"""Log-odds occupancy grid with vectorized ray casting of every laser beam.

Each beam is traced from the scanner's cell to its end-point cell with an integer DDA (the cells a
Bresenham line visits), for all beams of a scan at once: the cells before the end point get the
"free" log-odds, the end-point cell of a beam that returned (finite range) gets the "occupied" one,
and a beam reading ``inf`` (nothing within range) changes nothing. Each cell is updated at most once
per scan, and a cell hit in a scan is not also cleared by it (Thrun, Burgard & Fox, *Probabilistic
Robotics*, §9.2, inverse sensor model). Each hit also records the direction the beam travelled
(one of ``DIRECTION_BINS`` 45° sectors, recorded with its two neighbours, so that a beam matches
cells hit by beams at most ~90° from its own direction): the two faces of a thin wall are hit from
opposite sides, and the scan matcher uses this to never match one face's points to the other.
Beams that graze a face from near the wall's end travel nearly the same way on both sides, so each
hit also records which way its surface faces (``facing``: the direction a beam would travel to hit
it head-on, :func:`facing_directions`, in the same sectors): the two faces face opposite ways
whatever the beams, and the relocalization (a wide search, no motion prior to hold it) checks it.
Cells follow map_server / nav_msgs order: ``logodds[j, i]``
is the cell whose lower-left corner is ``origin + (i, j)·resolution``. ROS-free.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Sequence, Tuple

import numpy as np

from path_planning.errors import ParamError
from path_planning.mapio import OccupancyGrid

DIRECTION_BINS = 8  # 45° sectors of beam direction; a hit is recorded in its sector and both neighbours


def direction_bin(angle: np.ndarray) -> np.ndarray:
    """Sector index 0..DIRECTION_BINS−1 of beam directions (rad, map frame); sector 0 is centred on +x."""
    step = 2.0 * math.pi / DIRECTION_BINS
    return np.mod(np.rint(np.asarray(angle, dtype=float) / step), DIRECTION_BINS).astype(np.int64)


@dataclass(frozen=True)
class GridSpec:
    """Geometry of the map: the thesis's map is 0.05 m/cell with its lower-left corner at (−10, −10)."""

    resolution: float = 0.05                 # m per cell
    origin: Tuple[float, float] = (-10.0, -10.0)  # m, lower-left corner of cell (0, 0)
    width: int = 400                         # cells along x
    height: int = 400                        # cells along y

    def __post_init__(self):
        if not (self.resolution > 0 and math.isfinite(self.resolution)):
            raise ParamError(f"grid resolution {self.resolution!r} must be > 0 m")
        if self.width < 1 or self.height < 1:
            raise ParamError(f"grid size {self.width}x{self.height} must be at least 1x1 cells")

    def to_cells(self, xy: np.ndarray) -> np.ndarray:
        """Continuous cell coordinates (u, v) of points (N, 2) in m; cell (i, j) spans [i, i+1) × [j, j+1)."""
        xy = np.asarray(xy, dtype=float)
        return (xy - np.asarray(self.origin)) / self.resolution

    def inside(self, i: np.ndarray, j: np.ndarray) -> np.ndarray:
        return (i >= 0) & (i < self.width) & (j >= 0) & (j < self.height)


@dataclass(frozen=True)
class SensorModel:
    """Inverse sensor model in log-odds, and the probabilities that make a cell occupied or free."""

    l_occ: float = 0.85     # log-odds added to a hit cell (p = 0.70)
    l_free: float = -0.4    # log-odds added to a traversed cell (p = 0.40)
    l_min: float = -4.0     # clamp, so that a moving obstacle or a wrong scan can be undone
    l_max: float = 4.0
    p_occupied: float = 0.65  # p above this → 100 (map_saver's occupied_thresh)
    p_free: float = 0.35      # p below this → 0; in between (and never seen) → −1

    def __post_init__(self):
        if not (self.l_occ > 0 > self.l_free):
            raise ParamError(f"l_occ {self.l_occ} must be > 0 and l_free {self.l_free} < 0")
        if not (self.l_min < 0 < self.l_max):
            raise ParamError(f"clamp [{self.l_min}, {self.l_max}] must contain 0")
        if not (0.0 < self.p_free < 0.5 < self.p_occupied < 1.0):
            raise ParamError(f"need 0 < p_free {self.p_free} < 0.5 < p_occupied {self.p_occupied} < 1")

    @staticmethod
    def logit(p: float) -> float:
        return math.log(p / (1.0 - p))


def facing_directions(ranges: np.ndarray, angles: np.ndarray, use: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """Per beam of a scan (scanner frame, beams in angle order around the circle): the direction a
    beam would travel to hit its end point's surface head-on (against the surface normal that faces
    the scanner; the surface through both neighbouring end points) and the cosine of the incidence
    (angle between beam and that normal); both NaN where there is no surface (an unused, isolated
    or neighbourless end point, a depth discontinuity). The two faces of a thin wall face opposite
    ways whatever the beams that hit them."""
    r = np.where(use, np.asarray(ranges, dtype=float), np.nan)
    a = np.asarray(angles, dtype=float)
    x, y = r * np.cos(a), r * np.sin(a)
    tx = np.roll(x, -1) - np.roll(x, 1)
    ty = np.roll(y, -1) - np.roll(y, 1)
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.hypot(tx, ty)
        gap = t > 4.0 * r * np.abs(np.roll(a, -1) - np.roll(a, 1)) + 0.1  # a depth discontinuity
        along = (np.cos(a) * -ty + np.sin(a) * tx) / t   # beam · normal (-ty, tx)/|t|
        bad = ~np.isfinite(along) | gap
        facing = np.where(bad, np.nan, np.arctan2(np.sign(along) * tx, -np.sign(along) * ty))
        return facing, np.where(bad, np.nan, np.abs(along))


def beam_endpoints(pose: Sequence[float], ranges: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """End points (N, 2) in the map of beams from a scanner at ``pose`` (x, y, yaw)."""
    x, y, yaw = pose
    a = yaw + np.asarray(angles, dtype=float)
    r = np.asarray(ranges, dtype=float)
    return np.column_stack([x + r * np.cos(a), y + r * np.sin(a)])


def trace_rays(spec: GridSpec, start: Sequence[float], ends: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """Integer-DDA traversal of every ray from ``start`` (x, y) to ``ends`` (N, 2), all at once.

    Returns ``(i, j, beam)`` of the cells strictly before each end cell (flattened, in-grid only)
    as ``(cells, beam_index)`` where ``cells`` is (M, 2) int (i, j).
    """
    s = np.floor(spec.to_cells(np.asarray(start, dtype=float)[None, :])).astype(np.int64)[0]
    e = np.floor(spec.to_cells(ends)).astype(np.int64)
    d = e - s
    steps = np.abs(d).max(axis=1)
    if steps.size == 0 or steps.max() == 0:
        return np.zeros((0, 2), dtype=np.int64), np.zeros(0, dtype=np.int64)
    k = np.arange(int(steps.max()))
    valid = k[None, :] < steps[:, None]
    n = np.maximum(steps, 1)[:, None].astype(float)
    ci = s[0] + np.rint(k[None, :] * (d[:, 0:1] / n)).astype(np.int64)
    cj = s[1] + np.rint(k[None, :] * (d[:, 1:2] / n)).astype(np.int64)
    beam = np.broadcast_to(np.arange(len(e))[:, None], valid.shape)
    ci, cj, beam = ci[valid], cj[valid], beam[valid]
    keep = spec.inside(ci, cj)
    return np.column_stack([ci[keep], cj[keep]]), beam[keep]


class LogOddsGrid:
    """An occupancy grid in log-odds, updated scan by scan."""

    def __init__(self, spec: GridSpec = GridSpec(), model: SensorModel = SensorModel()):
        self.spec = spec
        self.model = model
        self.logodds = np.zeros((spec.height, spec.width), dtype=np.float32)
        self.observed = np.zeros((spec.height, spec.width), dtype=bool)
        self.hit_directions = np.zeros((spec.height, spec.width), dtype=np.uint8)  # bit k: hit from sector k
        self.facing = np.zeros((spec.height, spec.width), dtype=np.uint8)  # bit k: a surface facing sector k
        self.hit_sum = np.zeros((2, spec.height, spec.width), dtype=np.float64)  # Σ x, Σ y of the hits (m)
        self.hit_count = np.zeros((spec.height, spec.width), dtype=np.float64)
        self.scans = 0

    def copy(self) -> "LogOddsGrid":
        out = LogOddsGrid(self.spec, self.model)
        out.logodds, out.observed = self.logodds.copy(), self.observed.copy()
        out.hit_directions, out.facing = self.hit_directions.copy(), self.facing.copy()
        out.hit_sum, out.hit_count = self.hit_sum.copy(), self.hit_count.copy()
        out.scans = self.scans
        return out

    def insert_scan(self, pose: Sequence[float], ranges: np.ndarray, angles: np.ndarray,
                    range_min: float = 0.0, range_max: float = math.inf, missing_ray_length: float = 0.0) -> int:
        """Insert one scan taken by a scanner at ``pose`` (x, y, yaw in the map). Returns the hit count.

        Beams with ``inf`` (or NaN, or below ``range_min``) are ignored; a finite reading at or
        beyond ``range_max`` clears the cells up to it but marks no hit. With ``missing_ray_length``
        > 0 an ``inf`` beam (nothing returned) clears that far, without a hit (cartographer's
        missing_data_ray_length): open space becomes known, not only space in front of walls.
        """
        ranges = np.asarray(ranges, dtype=float)
        angles = np.asarray(angles, dtype=float)
        if ranges.shape != angles.shape:
            raise ValueError(f"{ranges.size} ranges but {angles.size} beam angles")
        missing = np.isposinf(ranges) & (missing_ray_length > 0)
        if missing.any():
            ranges = np.where(missing, min(missing_ray_length, range_max), ranges)
        use = np.isfinite(ranges) & (ranges >= range_min)
        if not use.any():
            self.scans += 1
            return 0
        r = ranges[use]
        ends = beam_endpoints(pose, r, angles[use])
        free_cells, _ = trace_rays(self.spec, pose[:2], ends)
        hit = (r < range_max) & ~missing[use]
        hit_cells = np.floor(self.spec.to_cells(ends[hit])).astype(np.int64)
        facing, _ = facing_directions(ranges, angles, use & (ranges < range_max) & ~missing)
        facing = np.where(np.isfinite(facing), facing, angles)[use][hit]   # no surface: the beam's own
        inside = self.spec.inside(hit_cells[:, 0], hit_cells[:, 1])
        hit_cells = hit_cells[inside]
        w = self.spec.width
        hit_all = hit_cells[:, 1] * w + hit_cells[:, 0]
        hit_ends = ends[hit][inside]
        np.add.at(self.hit_sum[0].reshape(-1), hit_all, hit_ends[:, 0])
        np.add.at(self.hit_sum[1].reshape(-1), hit_all, hit_ends[:, 1])
        np.add.at(self.hit_count.reshape(-1), hit_all, 1.0)
        for bits, direction in ((self.hit_directions, angles[use][hit]), (self.facing, facing)):
            sector = direction_bin(pose[2] + direction[inside])
            np.bitwise_or.at(bits.reshape(-1), hit_all, ((1 << sector) | (1 << ((sector + 1) % DIRECTION_BINS))
                                                         | (1 << ((sector - 1) % DIRECTION_BINS))).astype(np.uint8))
        hit_flat = np.unique(hit_all)
        free_flat = np.setdiff1d(np.unique(free_cells[:, 1] * w + free_cells[:, 0]), hit_flat,
                                 assume_unique=True)
        flat = self.logodds.reshape(-1)
        m = self.model
        flat[free_flat] = np.maximum(flat[free_flat] + m.l_free, m.l_min)
        flat[hit_flat] = np.minimum(flat[hit_flat] + m.l_occ, m.l_max)
        seen = self.observed.reshape(-1)
        seen[free_flat] = True
        seen[hit_flat] = True
        self.scans += 1
        return int(hit_flat.size)

    def probability(self) -> np.ndarray:
        """p(occupied) per cell, (height, width)."""
        return 1.0 - 1.0 / (1.0 + np.exp(self.logodds.astype(np.float64)))

    def occupied_mask(self) -> np.ndarray:
        return self.logodds > SensorModel.logit(self.model.p_occupied)

    def occupancy(self) -> np.ndarray:
        """int8 (height, width): 100 occupied, 0 free, −1 unknown (as gmapping publishes)."""
        out = np.full(self.logodds.shape, -1, dtype=np.int8)
        out[self.logodds < SensorModel.logit(self.model.p_free)] = 0
        out[self.occupied_mask()] = 100
        return out

    def known_area(self) -> float:
        """Area (m²) of the cells that are occupied or free."""
        return float(np.count_nonzero(self.occupancy() >= 0)) * self.spec.resolution ** 2

    def to_grid(self, frame_id: str = "map") -> OccupancyGrid:
        """The map as mapio's :class:`OccupancyGrid` (what map_saver writes and /map carries)."""
        return OccupancyGrid(data=self.occupancy(), resolution=self.spec.resolution,
                             origin=(float(self.spec.origin[0]), float(self.spec.origin[1]), 0.0),
                             frame_id=frame_id)

    def likelihood_window(self, lo: Sequence[float], hi: Sequence[float], sigma: float,
                          p_random: float = 0.05, facing: bool = False) -> Tuple[np.ndarray, Tuple[int, int]]:
        """Log-likelihood fields over the box ``lo``–``hi`` (m) for scan matching, one per
        beam-direction sector (Thrun et al. §6.4, likelihood field; sectors: the module docstring),
        with ``facing`` one per direction a surface faces.

        Returns ``(field, (i0, j0))``: ``field[k, j − j0, i − i0]`` is
        ``log(p_random + (1 − p_random)·exp(−d²/2σ²))`` with d the distance (m) from cell (i, j)'s
        centre to the surface point (the mean of the hits) of the nearest occupied cell hit by a beam
        of sector k (facing sector k); cells off the grid count as empty. The surface point, not the
        cell's centre: a wall lies anywhere in its cells, and matching to their centres pulled the
        estimate by up to half a cell at each new wall, a creep the map then followed
        (bench/results/exploration.md).
        """
        from scipy.ndimage import distance_transform_edt

        spec = self.spec
        (i0, j0), (i1, j1) = np.floor(spec.to_cells(np.array([lo[:2], hi[:2]], dtype=float))).astype(int)
        i1, j1 = max(i1, i0) + 1, max(j1, j0) + 1
        i_lo, i_hi = max(i0, 0), min(i1, spec.width)
        j_lo, j_hi = max(j0, 0), min(j1, spec.height)
        bits = np.zeros((j1 - j0, i1 - i0), dtype=np.uint8)
        if i_lo < i_hi and j_lo < j_hi:
            occ = self.occupied_mask()[j_lo:j_hi, i_lo:i_hi]
            source = self.facing if facing else self.hit_directions
            bits[j_lo - j0:j_hi - j0, i_lo - i0:i_hi - i0] = np.where(occ, source[j_lo:j_hi, i_lo:i_hi], 0)
        field = np.full((DIRECTION_BINS,) + bits.shape, math.log(p_random))
        # each occupied cell's surface point: the mean of its hits
        px = np.zeros(bits.shape)
        py = np.zeros(bits.shape)
        if i_lo < i_hi and j_lo < j_hi:
            n = np.maximum(self.hit_count[j_lo:j_hi, i_lo:i_hi], 1.0)
            px[j_lo - j0:j_hi - j0, i_lo - i0:i_hi - i0] = self.hit_sum[0, j_lo:j_hi, i_lo:i_hi] / n
            py[j_lo - j0:j_hi - j0, i_lo - i0:i_hi - i0] = self.hit_sum[1, j_lo:j_hi, i_lo:i_hi] / n
        cx = spec.origin[0] + spec.resolution * (np.arange(i0, i1) + 0.5)[None, :]
        cy = spec.origin[1] + spec.resolution * (np.arange(j0, j1) + 0.5)[:, None]
        for k in range(DIRECTION_BINS):
            occ = (bits & (1 << k)) != 0
            if occ.any():
                _, (nj, ni) = distance_transform_edt(~occ, return_indices=True)  # the nearest occupied cell
                d = np.hypot(cx - px[nj, ni], cy - py[nj, ni])                  # to its surface point
                field[k] = np.log(p_random + (1.0 - p_random) * np.exp(-0.5 * (d / sigma) ** 2))
        return field, (int(i0), int(j0))
