"""``world_info WORLD``: what the planners and the simulator load from a Gazebo world — counts per
shape kind, bounds and where they came from, the robot's height band, what is above the band and
what was skipped and why. Exit 0, or 2 when the world cannot be read (or, with --strict, when
something was skipped). ROS-free."""
from __future__ import annotations

import argparse
import collections
import sys
import time
from typing import List, Optional

from .sdf import STOCK
from .world import WorldError, load_world


def describe(world, seconds: float) -> str:
    kinds = collections.Counter(s.kind for s in world.solids)
    lines = [f"world: {world.source}  (loaded in {seconds * 1000:.0f} ms)",
             "collision elements: " + (", ".join(f"{n} {k}" for k, n in sorted(kinds.items())) or "none"),
             f"robot height band: z {world.band[0]:.3f} .. {world.band[1]:.3f} m",
             f"footprints in the band: {len(world.boxes)} boxes, {len(world.circles)} circles, "
             f"{len(world.polygons)} polygons",
             f"bounds: x {world.bounds[0]:.3f} .. {world.bounds[1]:.3f}, y {world.bounds[2]:.3f} .. "
             f"{world.bounds[3]:.3f} m ({world.bounds_from})"]
    if world.above_band:
        lines.append(f"outside the band (in the simulator only): {len(world.above_band)}: " + ", ".join(world.above_band))
    lines.append(f"skipped: {len(world.skipped)}" + "".join(f"\n  {el}: {why}" for el, why in world.skipped))
    if world.stock:
        lines.append("Gazebo's stock models, nothing to collide with: " + ", ".join(
            f"{uri} ({STOCK[uri]})" for uri in world.stock))
    lines.append("model path (model://): " + ":".join(world.model_path))
    return "\n".join(lines)


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="world_info", description=__doc__.split("\n\n")[0])
    ap.add_argument("world", help="Gazebo SDF .world file (model:// through GAZEBO_MODEL_PATH)")
    ap.add_argument("--bounds", nargs=4, type=float, metavar=("XMIN", "XMAX", "YMIN", "YMAX"))
    ap.add_argument("--robot-top", type=float, help="top of the robot's height band [m] (default: URDF + 0.05)")
    ap.add_argument("--strict", action="store_true", help="exit 2 when an element was skipped")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    try:
        world = load_world(args.world, args.bounds, args.robot_top, strict=args.strict, warn=lambda m: None)
    except WorldError as exc:
        print(f"world_info: error: {exc}", file=sys.stderr)
        return 2
    print(describe(world, time.perf_counter() - t0))
    return 0
