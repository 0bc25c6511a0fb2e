"""LDS-01-like planar lidar: beam geometry and the conversion of ray-test results to ranges.

Beam i points at angle_min + i·increment in the scanner frame (beam 0 forward, counter-clockwise,
as sensor_msgs/LaserScan and the TurtleBot3's Gazebo laser have it). A ray runs from range_min to
range_max; a beam that hits nothing reads ``inf`` (REP 117).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Optional, Sequence

import numpy as np


@dataclass(frozen=True)
class LidarModel:
    beams: int = 360
    range_min: float = 0.12   # m
    range_max: float = 3.5    # m
    noise: float = 0.0        # m, std of the Gaussian noise on hits
    angle_min: float = 0.0    # rad

    @property
    def increment(self) -> float:
        return 2.0 * math.pi / self.beams

    @property
    def angle_max(self) -> float:
        return self.angle_min + (self.beams - 1) * self.increment

    def angles(self) -> np.ndarray:
        return self.angle_min + self.increment * np.arange(self.beams)

    @cached_property
    def directions(self) -> np.ndarray:
        """Unit beam directions in the scanner frame (beams × 3), computed once."""
        a = self.angles()
        return np.stack([np.cos(a), np.sin(a), np.zeros_like(a)], axis=1)

    def rays(self, origin: np.ndarray, rotation: np.ndarray):
        """Ray start and end points (beams × 3 each) in the world, for a scanner at ``origin``
        (3,) with orientation ``rotation`` (3 × 3, scanner → world)."""
        d = self.directions @ rotation.T
        return origin + self.range_min * d, origin + self.range_max * d

    def rays_batch(self, origins: np.ndarray, rotations: np.ndarray):
        """``rays`` for n scanners at once: origins (n × 3), rotations (n × 3 × 3); returns start and
        end points ((n·beams) × 3 each), scanner after scanner."""
        d = np.matmul(self.directions, np.swapaxes(rotations, 1, 2))  # n × beams × 3
        o = origins[:, None, :]
        return (o + self.range_min * d).reshape(-1, 3), (o + self.range_max * d).reshape(-1, 3)

    def ranges(self, hit: Sequence[bool], fraction: Sequence[float],
               rng: Optional[np.random.Generator] = None) -> np.ndarray:
        """Ranges (m, float32) from per-beam hit flags and hit fractions along [range_min, range_max].
        Also takes n × beams arrays (n scanners at once: the noise is drawn scanner after scanner)."""
        hit = np.asarray(hit, dtype=bool)
        r = self.range_min + np.asarray(fraction, dtype=float) * (self.range_max - self.range_min)
        if self.noise > 0.0 and rng is not None:
            r = np.clip(r + rng.normal(0.0, self.noise, r.shape), self.range_min, self.range_max)
        return np.where(hit, r, np.inf).astype(np.float32)
