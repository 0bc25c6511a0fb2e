"""Scan-to-map pose correction: correlative scan matching around the odometry prediction.

The scan's end points are scored against a log-likelihood field of the current map (distance to
the nearest occupied cell, Gaussian of width ``sigma``), over every pose of a window around the
predicted pose: first exhaustively on a grid of one cell × ``coarse_yaw_step`` (all candidates in one
numpy expression), then on a finer grid around the best with bilinear interpolation. A Gaussian prior
on the offset from the prediction keeps the pose where the scan alone cannot tell (a single straight
wall). End points are scored only against cells hit by beams travelling the same way (see
``grid``), so the far face of a thin wall never attracts them. Olson, "Real-time correlative scan matching", ICRA 2009. ROS-free.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Sequence, Tuple

import numpy as np

from path_planning.geometry import wrap_angle
from path_planning.mapping.grid import LogOddsGrid, direction_bin


@dataclass(frozen=True)
class MatcherConfig:
    """Search window, likelihood and acceptance. Units in the comments."""

    search_xy: float = 0.15          # m, half width of the translation window
    search_yaw: float = 0.10         # rad, half width of the heading window
    coarse_yaw_step: float = 0.01    # rad
    fine_steps: int = 2              # refinement rounds, each halving the step
    sigma: float = 0.05              # m, width of the likelihood field
    p_random: float = 0.05           # probability of a reading unexplained by the map
    prior_xy: float = 0.07           # m, std of the prior on the translation offset
    prior_yaw: float = 0.05          # rad, std of the prior on the heading offset
    max_points: int = 180            # beams used (evenly subsampled)
    effective_points: float = 10.0   # a scan's readings are correlated: weigh it as this many
                                     # independent ones against the prior
    min_points: int = 40             # fewer usable end points: keep the prediction
    min_incidence_cos: float = 0.3   # drop end points hit at grazing incidence (> ~72° off the normal)
    min_inliers: float = 0.35        # fraction of end points within 2σ of the map at the best pose

    def __post_init__(self):
        for name in ("search_xy", "search_yaw", "coarse_yaw_step", "sigma", "prior_xy", "prior_yaw"):
            if not getattr(self, name) > 0:
                raise ValueError(f"matcher parameter '{name}' must be > 0, got {getattr(self, name)!r}")
        if not 0 < self.p_random < 1:
            raise ValueError(f"matcher parameter 'p_random' must be in (0, 1), got {self.p_random!r}")


@dataclass(frozen=True)
class MatchResult:
    """The corrected pose, whether the match was accepted, its inlier fraction and points used."""

    pose: Tuple[float, float, float]
    accepted: bool
    inliers: float
    points: int

    def __bool__(self) -> bool:
        return self.accepted


class CorrelativeMatcher:
    """Finds the scanner-origin pose that best explains a scan on a :class:`LogOddsGrid`."""

    def __init__(self, config: MatcherConfig = MatcherConfig()):
        self.config = config

    def match(self, grid: LogOddsGrid, guess: Sequence[float], ranges: np.ndarray, angles: np.ndarray,
              range_min: float, range_max: float,
              scan_offset: Sequence[float] = (0.0, 0.0, 0.0)) -> MatchResult:
        """Correct the base pose ``guess`` (x, y, yaw); the scanner sits at ``scan_offset`` on the base."""
        cfg = self.config
        guess = tuple(float(v) for v in guess)
        r = np.asarray(ranges, dtype=float)
        a = np.asarray(angles, dtype=float)
        with np.errstate(invalid="ignore"):
            use = np.isfinite(r) & (r >= range_min) & (r < range_max)
        use &= self._not_grazing(r, a, use)
        idx = np.flatnonzero(use)
        if idx.size > cfg.max_points:
            idx = idx[np.linspace(0, idx.size - 1, cfg.max_points).round().astype(int)]
        if idx.size < cfg.min_points:
            return MatchResult(guess, False, 0.0, int(idx.size))
        r, a = r[idx], a[idx]
        ox, oy, oyaw = scan_offset
        px = ox + r * np.cos(oyaw + a)  # end points in the base frame
        py = oy + r * np.sin(oyaw + a)
        sector = direction_bin(guess[2] + oyaw + a)  # the window changes the heading by < one sector
        res = grid.spec.resolution
        n_xy = int(math.ceil(cfg.search_xy / res))
        pad = 2 * n_xy + 2
        c, s = math.cos(guess[2]), math.sin(guess[2])
        wx, wy = guess[0] + c * px - s * py, guess[1] + s * px + c * py
        margin = cfg.search_xy + 3 * cfg.sigma + 2 * res
        field, (i0, j0) = grid.likelihood_window((wx.min() - margin, wy.min() - margin),
                                                 (wx.max() + margin, wy.max() + margin), cfg.sigma, cfg.p_random)
        floor = math.log(cfg.p_random)
        if not np.any(field > floor + 1e-6):
            return MatchResult(guess, False, 0.0, int(idx.size))
        field = np.pad(field, ((0, 0), (pad, pad), (pad, pad)), constant_values=floor)
        _, hp, wp = field.shape
        org = np.array(grid.spec.origin) + res * (np.array([i0, j0]) - pad)

        def to_field(x, y, yaw):
            """Field-index coordinates (u, v) of every end point for base poses (x, y, yaw) (arrays)."""
            c, s = np.cos(yaw)[..., None], np.sin(yaw)[..., None]
            wx = x[..., None] + c * px - s * py
            wy = y[..., None] + s * px + c * py
            return (wx - org[0]) / res - 0.5, (wy - org[1]) / res - 0.5

        weight = cfg.effective_points / idx.size

        def log_prior(dx, dy, dyaw):
            return -0.5 * ((dx ** 2 + dy ** 2) / cfg.prior_xy ** 2 + (dyaw / cfg.prior_yaw) ** 2)

        # Coarse: for each heading, rotate once; translations are integer index shifts.
        n_yaw = int(math.ceil(cfg.search_yaw / cfg.coarse_yaw_step))
        dyaw = cfg.coarse_yaw_step * np.arange(-n_yaw, n_yaw + 1)
        u, v = to_field(np.full(dyaw.shape, guess[0]), np.full(dyaw.shape, guess[1]), guess[2] + dyaw)
        iu = np.clip(np.rint(u).astype(np.int64), n_xy, wp - 1 - n_xy)
        iv = np.clip(np.rint(v).astype(np.int64), n_xy, hp - 1 - n_xy)
        base = sector[None, :] * (hp * wp) + iv * wp + iu                      # (A, M)
        sh = np.arange(-n_xy, n_xy + 1)
        SY, SX = np.meshgrid(sh, sh, indexing="ij")
        shifts = (SY * wp + SX).ravel()                                         # (K²,)
        flat = field.reshape(-1)
        score = flat[base[:, None, :] + shifts[None, :, None]].sum(axis=2)      # (A, K²)
        DT = np.broadcast_to(dyaw[:, None], score.shape)
        DX = np.broadcast_to(res * SX.ravel()[None, :], score.shape)
        DY = np.broadcast_to(res * SY.ravel()[None, :], score.shape)
        score = weight * score + log_prior(DX, DY, DT)
        best = np.unravel_index(int(np.argmax(score)), score.shape)
        bx, by, bt = float(DX[best]), float(DY[best]), float(DT[best])
        # Fine: bilinear interpolation on ever smaller steps around the best.
        step_xy, step_yaw = res / 2.0, cfg.coarse_yaw_step / 2.0
        o = np.array([-1.0, 0.0, 1.0])
        for _ in range(cfg.fine_steps):
            FX, FY, FT = (g.ravel() for g in np.meshgrid(bx + step_xy * o, by + step_xy * o,
                                                         bt + step_yaw * o, indexing="ij"))
            s = self._score_bilinear(field, sector, *to_field(guess[0] + FX, guess[1] + FY, guess[2] + FT))
            k = int(np.argmax(weight * s + log_prior(FX, FY, FT)))
            bx, by, bt = float(FX[k]), float(FY[k]), float(FT[k])
            step_xy, step_yaw = step_xy / 2.0, step_yaw / 2.0
        pose = (guess[0] + bx, guess[1] + by, wrap_angle(guess[2] + bt))
        u, v = to_field(np.array(pose[0]), np.array(pose[1]), np.array(pose[2]))
        iu = np.clip(np.rint(u).astype(np.int64), 0, wp - 1)
        iv = np.clip(np.rint(v).astype(np.int64), 0, hp - 1)
        inlier_level = math.log(cfg.p_random + (1 - cfg.p_random) * math.exp(-2.0))  # within 2σ
        inliers = float(np.mean(field[sector, iv, iu] >= inlier_level))
        if inliers < cfg.min_inliers:
            return MatchResult(guess, False, inliers, int(idx.size))
        return MatchResult(pose, True, inliers, int(idx.size))

    def _not_grazing(self, r: np.ndarray, a: np.ndarray, use: np.ndarray) -> np.ndarray:
        """True for end points whose surface (through both neighbouring end points, beams in angle
        order around the circle) faces the beam within ``min_incidence_cos``; isolated points fail."""
        rr = np.where(use, r, np.nan)
        x, y = rr * np.cos(a), rr * np.sin(a)
        tx = np.roll(x, -1) - np.roll(x, 1)
        ty = np.roll(y, -1) - np.roll(y, 1)
        with np.errstate(invalid="ignore", divide="ignore"):
            t = np.hypot(tx, ty)
            gap = t > 4.0 * rr * np.abs(np.roll(a, -1) - np.roll(a, 1)) + 0.1  # a depth discontinuity
            cos_inc = np.abs(np.cos(a) * ty - np.sin(a) * tx) / t
            return np.isfinite(cos_inc) & (cos_inc >= self.config.min_incidence_cos) & ~gap

    @staticmethod
    def _score_bilinear(field: np.ndarray, sector: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        _, h, w = field.shape
        u = np.clip(u, 0.0, w - 1.000001)
        v = np.clip(v, 0.0, h - 1.000001)
        i, j = np.floor(u).astype(np.int64), np.floor(v).astype(np.int64)
        fu, fv = u - i, v - j
        k = np.broadcast_to(sector, i.shape)
        f = (field[k, j, i] * (1 - fu) * (1 - fv) + field[k, j, i + 1] * fu * (1 - fv)
             + field[k, j + 1, i] * (1 - fu) * fv + field[k, j + 1, i + 1] * fu * fv)
        return f.sum(axis=-1)


