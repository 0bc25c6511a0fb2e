"""Scan-to-map pose correction: correlative scan matching around the odometry prediction.

The scan's end points are scored against a log-likelihood field of the current map (distance to
the nearest occupied cell, Gaussian of width ``sigma``), over every pose of a window around the
predicted pose: first exhaustively on a grid of one cell × ``coarse_yaw_step`` (all candidates in one
numpy expression), then on a finer grid around the best with bilinear interpolation. A Gaussian prior
on the offset from the prediction (the odometry motion model: its widths grow with the distance and
the turn since the last scan, Thrun et al. §5.4) keeps the pose where the scan alone cannot tell (a
single straight wall), so that the estimate there moves with odometry and not with the map's
discretization. End points are scored only against cells hit by beams travelling the same way (see
``grid``), so the far face of a thin wall never attracts them (the relocalization, which has no prior
to hold it, also checks which way the surfaces face). Olson, "Real-time correlative scan matching", ICRA 2009. ROS-free.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import partial
from typing import Optional, Sequence, Tuple

import numpy as np

from path_planning.errors import ParamError
from path_planning.geometry import wrap_angle
from path_planning.mapping.grid import LogOddsGrid, direction_bin, facing_directions


@dataclass(frozen=True)
class MatcherConfig:
    """Search window, likelihood and acceptance. Units in the comments."""

    search_xy: float = 0.15          # m, half width of the translation window
    search_yaw: float = 0.10         # rad, half width of the heading window
    coarse_yaw_step: float = 0.01    # rad
    fine_steps: int = 2              # refinement rounds, each halving the step
    sigma: float = 0.05              # m, width of the likelihood field
    p_random: float = 0.05           # probability of a reading unexplained by the map
    prior_xy: float = 0.02           # m, std of the prior on the translation offset at rest
    prior_xy_per_m: float = 0.2      # its growth per m travelled since the last scan
    prior_yaw: float = 0.01          # rad, std of the prior on the heading offset at rest
    prior_yaw_per_rad: float = 0.1   # its growth per rad turned since the last scan
    prior_yaw_per_m: float = 0.05    # rad, its growth per m travelled since the last scan
    prior_yaw_gyro: float = 0.005    # rad, the heading prior's std when a gyro measured the turn (its
                                     # drift between scans is far below this: what is left is the
                                     # matcher's own heading error, which it keeps from growing)
    max_points: int = 180            # beams used (evenly subsampled)
    effective_points: float = 30.0   # a scan's readings are correlated: weigh it as this many
                                     # independent ones against the prior
    min_points: int = 10             # fewer usable end points: keep the prediction (in open space a
                                     # few points on one wall still hold the heading)
    min_incidence_cos: float = 0.3   # drop end points hit at grazing incidence (> ~72° off the normal)
    min_inliers: float = 0.35        # fraction of end points within 2σ of the map at the best pose
    # global relocalization (after an untrusted stretch): an exhaustive search wide in heading and
    # position, accepted only when unambiguous
    reloc_xy: float = 0.6            # m, half width of its translation window
    reloc_yaw: float = 0.6           # rad, half width of its heading window (34°)
    reloc_yaw_gyro: float = 0.05     # rad, that half width when a gyro holds the heading (a wider
                                     # one let a lost robot relocalize 3.6° off its gyro's heading) ...
    reloc_turn_gyro: float = 0.015   # rad: ... and a pose found farther than this off the gyro's heading
                                     # is refused (one 1.9° off, where the gyro held the heading to 0.2°,
                                     # the gyro then kept there); the wider window stays the search's
                                     # so that a pose turned a little and as good makes a match ambiguous
    reloc_yaw_step: float = 0.02     # rad, its heading step ...
    reloc_xy_cells: int = 2          # ... and translation step (cells); the best is then refined
    reloc_points: int = 160          # end points it scores (evenly subsampled from the recent scans')
    reloc_min_points: int = 40       # end points within 2σ of the map at the found pose, at least ...
    reloc_min_inliers: float = 0.4   # ... and at least this share of them
    reloc_margin: float = 0.5        # nats per such end point the best pose must beat the best distinct one by
    reloc_distinct_xy: float = 0.15  # m: poses farther than this from the best (or ...
    reloc_distinct_yaw: float = 0.08  # rad: ... turned more than this) are distinct
    reloc_min_facing: float = 0.7    # share of them on surfaces facing their way, at least (false
                                     # relocalizations in mundo: 44-46 %, true ones 83-100 %)
    reloc_min_facing_move: float = 0.25  # ... and so weighted by what each says about a move of over two
                                         # cells ((n·d)², n its surface's normal, d the move's direction:
                                         # a wall along the move says nothing), at least (a robot 2 cm
                                         # from the truth moved 0.2 m onto far faces in mundo: 79 %
                                         # facing, 4 % weighted; true moves 38-100 %)
    reloc_min_constraint: float = 0.1  # the matched end points' wall normals must constrain every
                                      # direction this much (smallest eigenvalue of their mean n·nᵀ:
                                      # 0 along one wall, 0.5 at a square corner)

    def __post_init__(self):
        for name in ("search_xy", "search_yaw", "coarse_yaw_step", "sigma", "prior_xy", "prior_yaw", "prior_yaw_gyro"):
            if not getattr(self, name) > 0:
                raise ParamError(f"matcher parameter '{name}' must be > 0, got {getattr(self, name)!r}")
        for name in ("prior_xy_per_m", "prior_yaw_per_rad", "prior_yaw_per_m"):
            if not getattr(self, name) >= 0:
                raise ParamError(f"matcher parameter '{name}' must be >= 0, got {getattr(self, name)!r}")
        if not 0 < self.p_random < 1:
            raise ParamError(f"matcher parameter 'p_random' must be in (0, 1), got {self.p_random!r}")
        if not 0 <= self.reloc_min_constraint <= 0.5:
            raise ParamError(f"matcher parameter 'reloc_min_constraint' must be in [0, 0.5], "
                             f"got {self.reloc_min_constraint!r}")
        for name in ("reloc_min_facing", "reloc_min_facing_move"):
            if not 0 <= getattr(self, name) <= 1:
                raise ParamError(f"matcher parameter '{name}' must be in [0, 1], got {getattr(self, name)!r}")
        if not 0 <= self.reloc_min_inliers <= 1:
            raise ParamError(f"matcher parameter 'reloc_min_inliers' must be in [0, 1], got {self.reloc_min_inliers!r}")
        for name in ("reloc_xy", "reloc_yaw", "reloc_yaw_gyro", "reloc_turn_gyro", "reloc_yaw_step", "reloc_distinct_xy", "reloc_distinct_yaw",
                     "reloc_xy_cells"):
            if not getattr(self, name) > 0:
                raise ParamError(f"matcher parameter '{name}' must be > 0, got {getattr(self, name)!r}")
        if self.reloc_turn_gyro > self.reloc_yaw_gyro:
            raise ParamError(f"matcher parameter 'reloc_turn_gyro' ({self.reloc_turn_gyro!r} rad) must not exceed "
                             f"'reloc_yaw_gyro' ({self.reloc_yaw_gyro!r} rad): no pose is searched farther off")

    def prior_widths(self, motion: Sequence[float], gyro: bool = False) -> Tuple[float, float]:
        """Prior stds (m, rad) after moving ``motion`` = (distance m, |turn| rad) since the last scan;
        with ``gyro`` the turn was measured by a gyro, not by the wheels."""
        dist, turn = abs(float(motion[0])), abs(float(motion[1]))
        yaw = (self.prior_yaw_gyro if gyro else
               self.prior_yaw + self.prior_yaw_per_rad * turn + self.prior_yaw_per_m * dist)
        return self.prior_xy + self.prior_xy_per_m * dist, yaw


@dataclass(frozen=True)
class MatchResult:
    """The corrected pose, whether the match was accepted, its inlier fraction and points used."""

    pose: Tuple[float, float, float]
    accepted: bool
    inliers: float
    points: int

    def __bool__(self) -> bool:
        return self.accepted


@dataclass(frozen=True)
class RelocResult:
    """A relocalization: the pose found (the guess when refused), whether it was accepted, why not,
    its score per end point against the best distinct pose's (nats; the margin is their gap) and the
    guess's own (``stay``), the share of its end points on the map that lie on surfaces facing their
    way (``facing``; ``facing_move`` weighted by what each says about a move, 1 for none) and how
    well their wall normals constrain its weakest direction (``constraint``)."""

    pose: Tuple[float, float, float]
    accepted: bool
    reason: str
    score: float = -math.inf
    runner_up: float = -math.inf
    inliers: float = 0.0
    facing: float = 0.0
    constraint: float = 0.0
    stay: float = -math.inf
    facing_move: float = 1.0

    def __bool__(self) -> bool:
        return self.accepted


@dataclass(frozen=True)
class _Window:
    """A scan's likelihood field (sectors, h, w) of log-likelihoods, padded for the search, and its
    end points (base frame) with their direction sectors."""

    field: np.ndarray
    prior: Tuple[float, float]  # m, rad: stds of the motion prior
    origin: np.ndarray       # m, world position of field cell (0, 0)'s corner
    res: float               # m per cell
    n_xy: int                # translation window half width, cells
    px: np.ndarray
    py: np.ndarray
    sector: np.ndarray

    def to_field(self, x, y, yaw):
        """Field-index coordinates (u, v) of every end point for base poses (x, y, yaw) (arrays)."""
        c, s = np.cos(yaw)[..., None], np.sin(yaw)[..., None]
        wx = x[..., None] + c * self.px - s * self.py
        wy = y[..., None] + s * self.px + c * self.py
        return (wx - self.origin[0]) / self.res - 0.5, (wy - self.origin[1]) / self.res - 0.5


class CorrelativeMatcher:
    """Finds the scanner-origin pose that best explains a scan on a :class:`LogOddsGrid`."""

    def __init__(self, config: MatcherConfig = MatcherConfig()):
        self.config = config

    def match(self, grid: LogOddsGrid, guess: Sequence[float], ranges: np.ndarray, angles: np.ndarray,
              range_min: float, range_max: float,
              scan_offset: Sequence[float] = (0.0, 0.0, 0.0),
              motion: Sequence[float] = (0.0, 0.0), gyro: bool = False) -> MatchResult:
        """Correct the base pose ``guess`` (x, y, yaw); the scanner sits at ``scan_offset`` on the base;
        ``motion`` (m, rad) is the odometry's distance and turn since the last scan (the prior's width;
        ``gyro``: the turn is a gyro's).

        End points → likelihood window around them → coarse search (every heading, integer cell
        shifts) → bilinear refinement → accepted if enough end points lie near the map."""
        cfg = self.config
        guess = tuple(float(v) for v in guess)
        px, py, beam, _ = self._end_points(ranges, angles, range_min, range_max, scan_offset)
        n = int(px.size)
        if n < cfg.min_points:
            return MatchResult(guess, False, 0.0, n)
        sector = direction_bin(guess[2] + scan_offset[2] + beam)  # the window changes the heading by < one sector
        win = self._window(grid, guess, px, py, sector, cfg.prior_widths(motion, gyro))
        if win is None:
            return MatchResult(guess, False, 0.0, n)
        weight = cfg.effective_points / n
        bx, by, bt = self._refine(win, guess, weight, self._coarse(win, guess, weight))
        pose = (guess[0] + bx, guess[1] + by, wrap_angle(guess[2] + bt))
        inliers = self._inlier_fraction(win, pose)
        if inliers < cfg.min_inliers:
            return MatchResult(guess, False, inliers, n)
        return MatchResult(pose, True, inliers, n)

    def _end_points(self, ranges, angles, range_min: float, range_max: float, scan_offset):
        """The usable end points (x, y in the base frame), their beam angles and the directions
        their surfaces face (rad, scanner frame; :func:`facing_directions`), evenly subsampled to
        ``max_points``: in range, finite, on a surface not hit at grazing incidence."""
        cfg = self.config
        r = np.asarray(ranges, dtype=float)
        a = np.asarray(angles, dtype=float)
        with np.errstate(invalid="ignore"):
            use = np.isfinite(r) & (r >= range_min) & (r < range_max)
        facing, cos_inc = facing_directions(r, a, use)
        with np.errstate(invalid="ignore"):
            idx = np.flatnonzero(use & (cos_inc >= cfg.min_incidence_cos))
        if idx.size > cfg.max_points:
            idx = idx[np.linspace(0, idx.size - 1, cfg.max_points).round().astype(int)]
        r, a = r[idx], a[idx]
        ox, oy, oyaw = scan_offset
        return ox + r * np.cos(oyaw + a), oy + r * np.sin(oyaw + a), a, facing[idx]

    def end_points(self, ranges, angles, range_min: float, range_max: float,
                   scan_offset: Sequence[float] = (0.0, 0.0, 0.0)) -> Tuple[np.ndarray, ...]:
        """A scan's usable end points (x, y in the base frame), their beams' directions and the
        directions their surfaces face (rad, base frame), as :meth:`match` scores them and
        :meth:`relocalize` takes them."""
        px, py, beam, facing = self._end_points(ranges, angles, range_min, range_max, scan_offset)
        return px, py, beam + scan_offset[2], facing + scan_offset[2]

    def relocalize(self, grid: LogOddsGrid, guess: Sequence[float], px: np.ndarray, py: np.ndarray,
                   beam: np.ndarray, facing: np.ndarray, reach: Optional[float] = None,
                   gyro: bool = False) -> RelocResult:
        """Find the base pose within ``reach`` (default ``reloc_xy``) / ``reloc_yaw`` (``reloc_yaw_gyro``
        with a ``gyro`` holding the heading) of ``guess`` that puts the end points
        (``px``, ``py`` in the base frame, beam directions ``beam``; several scans' at once give more
        structure) on the map, with no motion prior: every heading (``reloc_yaw_step``) × every
        one-cell shift scored exhaustively (each beam against cells hit from its direction at that
        heading). Refused unless at least ``reloc_min_points`` end points (and ``reloc_min_inliers``
        of them) lie on the map there, the best pose is inside the window (not on its edge: the true
        one may lie beyond) and it beats every pose distinct from it by ``reloc_margin`` nats per such
        end point (a lone wall, a corridor, a repeated pattern are ambiguous). Two more checks use
        the directions the end points' surfaces face (``facing``): at least ``reloc_min_facing`` of
        the end points on the map must lie on cells whose surface faces their way (beams that graze
        a thin wall travel the same way on both of its faces: by beam direction alone a lost robot's
        scans matched far faces, 0.2 m off), for a pose more than two cells from the guess at least
        ``reloc_min_facing_move`` weighted by how much each end point's surface says about the move
        (walls along it match wherever along them the robot is), and their normals must constrain
        every direction by ``reloc_min_constraint`` (along one wall the score changes only where the
        map's knowledge of the wall ends, not where the wall does)."""
        cfg = self.config
        guess = tuple(float(v) for v in guess)
        if px.size < cfg.reloc_min_points:
            return RelocResult(guess, False, f"{px.size} usable end points (< {cfg.reloc_min_points})")
        if px.size > cfg.reloc_points:
            k = np.linspace(0, px.size - 1, cfg.reloc_points).round().astype(int)
            px, py, beam, facing = px[k], py[k], beam[k], facing[k]
        reach = cfg.reloc_xy if reach is None else reach
        win = self._window(grid, guess, px, py, None, (math.inf, math.inf), reach, turn=True)
        if win is None:
            return RelocResult(guess, False, "no map around the end points")
        n_yaw = int(math.ceil((cfg.reloc_yaw_gyro if gyro else cfg.reloc_yaw) / cfg.reloc_yaw_step))
        dyaw = cfg.reloc_yaw_step * np.arange(-n_yaw, n_yaw + 1)
        _, hp, wp = win.field.shape
        n_xy = int(math.ceil(reach / win.res))
        sh = np.arange(-n_xy, n_xy + 1, cfg.reloc_xy_cells)
        shift_y, shift_x = np.meshgrid(sh, sh, indexing="ij")
        shifts = (shift_y * wp + shift_x).ravel()
        flat = win.field.reshape(-1)
        score = np.empty((dyaw.size, shifts.size))
        inliers = np.empty((dyaw.size, shifts.size), dtype=np.int64)
        level = self._inlier_level()
        for k, d in enumerate(dyaw):   # one heading at a time: (shifts, points) stays small
            u, v = win.to_field(np.array(guess[0]), np.array(guess[1]), np.array(guess[2] + d))
            iu = np.clip(np.rint(u).astype(np.int64), n_xy, wp - 1 - n_xy)
            iv = np.clip(np.rint(v).astype(np.int64), n_xy, hp - 1 - n_xy)
            base = direction_bin(guess[2] + d + beam) * (hp * wp) + iv * wp + iu
            vals = flat[base[None, :] + shifts[:, None]]
            score[k] = vals.sum(axis=1)
            inliers[k] = np.count_nonzero(vals >= level, axis=1)
        best = np.unravel_index(int(np.argmax(score)), score.shape)
        off_x, off_y = win.res * shift_x.ravel()[None, :], win.res * shift_y.ravel()[None, :]
        bx, by, bt = float(off_x[0, best[1]]), float(off_y[0, best[1]]), float(dyaw[best[0]])
        found = (guess[0] + bx, guess[1] + by, wrap_angle(guess[2] + bt))
        n_in = int(inliers[best])
        if n_in < max(cfg.reloc_min_points, cfg.reloc_min_inliers * px.size):
            return RelocResult(guess, False, f"{n_in} of {px.size} end points on the map at best (need "
                                             f"{cfg.reloc_min_points} and {100 * cfg.reloc_min_inliers:.0f} %)",
                               inliers=n_in / px.size)
        stay = float(self._values(win, guess, direction_bin(guess[2] + beam)).sum()) / n_in
        distinct = ((np.hypot(off_x - bx, off_y - by) > cfg.reloc_distinct_xy)
                    | (np.abs(dyaw[:, None] - bt) > cfg.reloc_distinct_yaw))
        masked = np.where(distinct, score, -np.inf)
        second = np.unravel_index(int(np.argmax(masked)), score.shape)
        top, runner = float(score[best]) / n_in, float(masked[second]) / n_in
        if top - runner < cfg.reloc_margin:
            rx, ry, rt = float(off_x[0, second[1]]), float(off_y[0, second[1]]), float(dyaw[second[0]])
            return RelocResult(guess, False, f"ambiguous: a pose {math.hypot(rx - bx, ry - by):.2f} m, "
                                             f"{math.degrees(rt - bt):.0f}° from the best scores within "
                                             f"{top - runner:.2f} nats per matched end point", top, runner,
                               n_in / px.size)
        if abs(best[0] - n_yaw) == n_yaw or max(abs(bx), abs(by)) >= n_xy * win.res - 1e-9:
            return RelocResult(guess, False, f"the best pose ({bx:+.2f} m, {by:+.2f} m, {math.degrees(bt):+.0f}°) "
                                             f"is on the edge of the search window", top, runner, n_in / px.size)
        bx, by, bt = self._refine_points(win, guess, (bx, by, bt), direction_bin(guess[2] + bt + beam),
                                         cfg.reloc_xy_cells * win.res, cfg.reloc_yaw_step, cfg.fine_steps + 1)
        found = (guess[0] + bx, guess[1] + by, wrap_angle(guess[2] + bt))
        if gyro and abs(bt) > cfg.reloc_turn_gyro:
            return RelocResult(guess, False, f"the best pose is {math.degrees(bt):+.1f}° off the gyro's heading "
                                             f"(> {math.degrees(cfg.reloc_turn_gyro):.1f}°)", top, runner, n_in / px.size)
        on_map = self._on_map(win, found, direction_bin(found[2] + beam))
        facing_share, facing_move = 0.0, 1.0
        move = (found[0] - guess[0], found[1] - guess[1])
        if on_map.any():   # which way the surfaces face, in a window just around the end points at the pose found
            faces = self._window(grid, found, px, py, None, (math.inf, math.inf), 0.0, facing=True)
            ok = self._on_map(faces, found, direction_bin(found[2] + facing))[on_map]
            facing_share = float(np.mean(ok))
            if math.hypot(*move) > 2 * win.res:   # what the end points say about the move: across it
                weight = np.cos(found[2] + facing[on_map] - math.atan2(move[1], move[0])) ** 2   # (n·d)²
                facing_move = float(weight @ ok) / max(float(weight.sum()), 1e-9)
        constraint = self._constraint(found[2] + facing[on_map])
        result = partial(RelocResult, guess, False, score=top, runner_up=runner, inliers=n_in / px.size,
                         facing=facing_share, constraint=constraint, stay=stay, facing_move=facing_move)
        if facing_share < cfg.reloc_min_facing:
            return result(f"{100 * facing_share:.0f} % of the end points on the map lie on surfaces facing their way "
                          f"(< {100 * cfg.reloc_min_facing:.0f} %): the far faces of thin walls")
        if facing_move < cfg.reloc_min_facing_move:
            return result(f"weighted by what they say about the move of {math.hypot(*move):.2f} m, "
                          f"{100 * facing_move:.0f} % of the end points on the map lie on surfaces facing their way "
                          f"(< {100 * cfg.reloc_min_facing_move:.0f} %): the far faces of thin walls across it")
        if constraint < cfg.reloc_min_constraint:
            return result(f"the end points on the map constrain one direction by {constraint:.2f} "
                          f"(< {cfg.reloc_min_constraint}): one wall")
        return RelocResult(found, True, "", top, runner, n_in / px.size, facing_share, constraint, stay, facing_move)

    @staticmethod
    def _values(win: "_Window", pose, sector: np.ndarray) -> np.ndarray:
        """Each end point's log-likelihood at ``pose`` (nearest cell), scored in its ``sector`` of ``win``."""
        _, hp, wp = win.field.shape
        u, v = win.to_field(np.array(pose[0]), np.array(pose[1]), np.array(pose[2]))
        iu = np.clip(np.rint(u).astype(np.int64), 0, wp - 1)
        iv = np.clip(np.rint(v).astype(np.int64), 0, hp - 1)
        return win.field[sector, iv, iu]

    def _on_map(self, win: "_Window", pose, sector: np.ndarray) -> np.ndarray:
        """Which end points lie within 2σ of the map at ``pose``, each scored in its ``sector`` of
        ``win``."""
        return self._values(win, pose, sector) >= self._inlier_level()

    @staticmethod
    def _constraint(normals: np.ndarray) -> float:
        """How well end points on surfaces with these normals (rad) constrain a position in its
        weakest direction: the smallest eigenvalue of the mean n·nᵀ (≥ 0: it is positive
        semi-definite; along one wall the solver gives a rounding error either side of 0)."""
        c, s = np.cos(normals), np.sin(normals)
        info = np.array([[c @ c, c @ s], [c @ s, s @ s]]) / max(normals.size, 1)
        return max(float(np.linalg.eigvalsh(info)[0]), 0.0)

    def _refine(self, win: "_Window", guess, weight: float, best) -> Tuple[float, float, float]:
        """Bilinear scoring (weighted, plus the motion prior) around the coarse ``best``."""
        return self._refine_points(win, guess, best, win.sector, win.res, self.config.coarse_yaw_step,
                                   self.config.fine_steps, weight, True)

    def _refine_points(self, win: "_Window", guess, best, sector, xy_step: float, yaw_step: float, rounds: int,
                       weight: float = 1.0, prior: bool = False) -> Tuple[float, float, float]:
        """Bilinear scoring on a 3×3×3 grid around ``best`` (half the coarse steps), the step halving
        every round; with ``prior`` the motion prior too."""
        bx, by, bt = best
        step_xy, step_yaw = xy_step / 2.0, yaw_step / 2.0
        o = np.array([-1.0, 0.0, 1.0])
        for _ in range(rounds):
            cand_x, cand_y, cand_yaw = (g.ravel() for g in np.meshgrid(bx + step_xy * o, by + step_xy * o,
                                                                       bt + step_yaw * o, indexing="ij"))
            u, v = win.to_field(guess[0] + cand_x, guess[1] + cand_y, guess[2] + cand_yaw)
            s = weight * self._score_bilinear(win.field, sector, u, v)
            if prior:
                s = s + self._log_prior(win, cand_x, cand_y, cand_yaw)
            k = int(np.argmax(s))
            bx, by, bt = float(cand_x[k]), float(cand_y[k]), float(cand_yaw[k])
            step_xy, step_yaw = step_xy / 2.0, step_yaw / 2.0
        return bx, by, bt

    def _inlier_level(self) -> float:
        """The likelihood field's value at 2σ from the map: end points at or above it are inliers."""
        p = self.config.p_random
        return math.log(p + (1 - p) * math.exp(-2.0))

    def _window(self, grid: LogOddsGrid, guess, px, py, sector, prior, shift: Optional[float] = None,
                turn: bool = False, facing: bool = False) -> Optional["_Window"]:
        """The likelihood field around the end points at ``guess`` (by beam direction, with
        ``facing`` by the direction surfaces face), padded for translations up to ``shift`` m
        (default ``search_xy``) and, with ``turn``, for any rotation about the robot; None when the
        map there is still empty."""
        cfg = self.config
        res = grid.spec.resolution
        shift = cfg.search_xy if shift is None else shift
        n_xy = int(math.ceil(shift / res))
        pad = 2 * n_xy + 2
        c, s = math.cos(guess[2]), math.sin(guess[2])
        wx, wy = guess[0] + c * px - s * py, guess[1] + s * px + c * py
        if turn:   # a rotated end point stays on its circle about the robot
            r = float(np.hypot(px, py).max())
            wx, wy = np.array([guess[0] - r, guess[0] + r]), np.array([guess[1] - r, guess[1] + r])
        margin = shift + 3 * cfg.sigma + 2 * res
        field, (i0, j0) = grid.likelihood_window((wx.min() - margin, wy.min() - margin),
                                                 (wx.max() + margin, wy.max() + margin), cfg.sigma, cfg.p_random,
                                                 facing)
        floor = math.log(cfg.p_random)
        if not np.any(field > floor + 1e-6):
            return None
        field = np.pad(field, ((0, 0), (pad, pad), (pad, pad)), constant_values=floor)
        origin = np.array(grid.spec.origin) + res * (np.array([i0, j0]) - pad)
        return _Window(field, prior, origin, res, n_xy, px, py, sector)

    @staticmethod
    def _log_prior(win: "_Window", dx, dy, dyaw):
        sxy, syaw = win.prior
        return -0.5 * ((dx ** 2 + dy ** 2) / sxy ** 2 + (dyaw / syaw) ** 2)

    def _coarse(self, win: "_Window", guess, weight: float) -> Tuple[float, float, float]:
        """Best offset (dx, dy, dyaw) over the whole window: for each heading the scan is rotated
        once, and translations are integer index shifts of the field."""
        cfg = self.config
        _, hp, wp = win.field.shape
        n_xy = win.n_xy
        n_yaw = int(math.ceil(cfg.search_yaw / cfg.coarse_yaw_step))
        dyaw = cfg.coarse_yaw_step * np.arange(-n_yaw, n_yaw + 1)
        u, v = win.to_field(np.full(dyaw.shape, guess[0]), np.full(dyaw.shape, guess[1]), guess[2] + dyaw)
        iu = np.clip(np.rint(u).astype(np.int64), n_xy, wp - 1 - n_xy)
        iv = np.clip(np.rint(v).astype(np.int64), n_xy, hp - 1 - n_xy)
        base = win.sector[None, :] * (hp * wp) + iv * wp + iu                  # (headings, points)
        sh = np.arange(-n_xy, n_xy + 1)
        shift_y, shift_x = np.meshgrid(sh, sh, indexing="ij")
        shifts = (shift_y * wp + shift_x).ravel()                               # (shifts,)
        score = win.field.reshape(-1)[base[:, None, :] + shifts[None, :, None]].sum(axis=2)  # (headings, shifts)
        off_yaw = np.broadcast_to(dyaw[:, None], score.shape)
        off_x = np.broadcast_to(win.res * shift_x.ravel()[None, :], score.shape)
        off_y = np.broadcast_to(win.res * shift_y.ravel()[None, :], score.shape)
        score = weight * score + self._log_prior(win, off_x, off_y, off_yaw)
        best = np.unravel_index(int(np.argmax(score)), score.shape)
        return float(off_x[best]), float(off_y[best]), float(off_yaw[best])

    def _inlier_fraction(self, win: "_Window", pose) -> float:
        """Share of end points within 2σ of the map at ``pose``."""
        return float(np.mean(self._on_map(win, pose, win.sector)))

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


