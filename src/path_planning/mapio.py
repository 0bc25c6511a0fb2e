"""map_server-compatible map files: load a YAML + PGM exactly as map_server does, save as map_saver does.

Rules (ros-planning/navigation noetic, ``map_server/src/main.cpp``, ``image_loader.cpp``,
``map_saver.cpp``; summarised in shared/ROS_NOTES.md §2):

* YAML: ``image``, ``resolution``, ``origin`` [x, y, yaw], ``negate``, ``occupied_thresh`` and
  ``free_thresh`` are required; ``mode`` is trinary (default), scale or raw. A relative ``image`` is
  resolved against the YAML file's directory.
* Pixel → cell: average the channels (alpha excluded only in scale/raw mode with an alpha channel),
  ``negate`` flips it, ``occ = (255 − avg) / 255``; occ > occupied → 100, occ < free → 0, otherwise
  −1 in trinary mode or for a fully transparent pixel, else ``1 + 98·(occ − free)/(occ_th − free)``
  truncated; raw mode stores the average itself (as map_server's unsigned char → int8). Image row j
  becomes grid row H−1−j, so ``data[0, 0]`` is the lower-left cell.
* map_saver: ``P5`` PGM with the ``# CREATOR: map_saver.cpp %.3f m/pix`` comment; 0 ≤ v ≤ free → 254,
  v ≥ occ → 0, anything else (unknown included) → 205; the YAML always carries the default
  thresholds and ``negate: 0``.

Images: binary or ASCII PGM (P5/P2) and PPM (P6/P3) with maxval ≤ 255, pure Python + numpy.
ROS-free.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from typing import Optional, Tuple

import numpy as np
import yaml

from path_planning.errors import MapError

MODES = ("trinary", "scale", "raw")


@dataclass
class OccupancyGrid:
    """A nav_msgs/OccupancyGrid as numpy: ``data[j, i]`` int8, row 0 at the bottom (map_server order)."""

    data: np.ndarray
    resolution: float
    origin: Tuple[float, float, float] = (0.0, 0.0, 0.0)
    frame_id: str = "map"
    source: str = ""
    meta: dict = field(default_factory=dict)

    @property
    def width(self) -> int:
        return int(self.data.shape[1])

    @property
    def height(self) -> int:
        return int(self.data.shape[0])

    def flat(self) -> np.ndarray:
        """Row-major int8 data as in the message (``data[x + y·width]``)."""
        return np.ascontiguousarray(self.data, dtype=np.int8).ravel()

    def extent(self) -> Tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max) of the grid for yaw 0."""
        x, y, _ = self.origin
        return (x, x + self.width * self.resolution, y, y + self.height * self.resolution)


# --- PNM images ------------------------------------------------------------------------------------

def _pnm_tokens(buf: bytes, count: int, pos: int, path: str) -> Tuple[list, int]:
    """Read ``count`` whitespace-separated header tokens (``#`` comments skipped)."""
    toks = []
    n = len(buf)
    while len(toks) < count:
        while pos < n and buf[pos:pos + 1].isspace():
            pos += 1
        if pos < n and buf[pos:pos + 1] == b"#":
            while pos < n and buf[pos:pos + 1] not in (b"\n", b"\r"):
                pos += 1
            continue
        start = pos
        while pos < n and not buf[pos:pos + 1].isspace() and buf[pos:pos + 1] != b"#":
            pos += 1
        if start == pos:
            raise MapError(f"{path}: truncated PNM header")
        toks.append(buf[start:pos])
    return toks, pos


def read_pnm(path: str) -> np.ndarray:
    """A PGM/PPM image as uint8 (H, W, C), top row first, scaled to 0..255 like SDL_image."""
    if not os.path.isfile(path):
        raise MapError(f"map image not found: {path}")
    with open(path, "rb") as f:
        buf = f.read()
    magic = buf[:2]
    if magic not in (b"P5", b"P2", b"P6", b"P3"):
        raise MapError(f"{path}: unsupported image format (magic {magic!r}); expected a PGM (P5/P2) "
                       f"or PPM (P6/P3) file — convert PNG maps with e.g. `convert map.png map.pgm`")
    channels = 1 if magic in (b"P5", b"P2") else 3
    toks, pos = _pnm_tokens(buf, 3, 2, path)
    try:
        w, h, maxval = (int(t) for t in toks)
    except ValueError:
        raise MapError(f"{path}: PNM header width/height/maxval {toks!r} are not integers") from None
    if w <= 0 or h <= 0 or not (0 < maxval <= 255):
        raise MapError(f"{path}: PNM header width {w}, height {h}, maxval {maxval} (need > 0, maxval <= 255)")
    n = w * h * channels
    if magic in (b"P5", b"P6"):
        pos += 1  # exactly one whitespace byte after maxval
        raw = np.frombuffer(buf, dtype=np.uint8, count=min(n, max(0, len(buf) - pos)), offset=min(pos, len(buf)))
        if raw.size < n:
            raise MapError(f"{path}: image data truncated ({raw.size} of {n} bytes)")
        px = raw.astype(np.int32)
    else:
        try:
            px = np.array(buf[pos:].split()[:n], dtype=np.int32)
        except ValueError:
            raise MapError(f"{path}: ASCII PNM data is not integers") from None
        if px.size < n:
            raise MapError(f"{path}: image data truncated ({px.size} of {n} values)")
    if np.any(px > maxval):
        raise MapError(f"{path}: pixel values exceed maxval {maxval}")
    if maxval < 255:
        px = px * 255 // maxval
    return px.astype(np.uint8).reshape(h, w, channels)


def write_pgm(path: str, pixels: np.ndarray, comment: Optional[str] = None) -> None:
    """Write a binary P5 PGM (``pixels`` uint8 (H, W), top row first)."""
    pixels = np.asarray(pixels, dtype=np.uint8)
    header = "P5\n" + (f"# {comment}\n" if comment else "") + f"{pixels.shape[1]} {pixels.shape[0]}\n255\n"
    with open(path, "wb") as f:
        f.write(header.encode("ascii"))
        f.write(np.ascontiguousarray(pixels).tobytes())


# --- map_server ------------------------------------------------------------------------------------

def image_to_occupancy(pixels: np.ndarray, negate: bool, occupied_thresh: float, free_thresh: float,
                       mode: str = "trinary", has_alpha: Optional[bool] = None) -> np.ndarray:
    """map_server's pixel rule; ``pixels`` uint8 (H, W, C) top row first → int8 (H, W) bottom row first."""
    if mode not in MODES:
        raise MapError(f"invalid mode '{mode}' (one of {', '.join(MODES)})")
    px = np.asarray(pixels)
    if px.ndim == 2:
        px = px[..., None]
    c = px.shape[2]
    if has_alpha is None:
        has_alpha = c in (2, 4)
    avg_c = c if (mode == "trinary" or not has_alpha) else c - 1
    color_avg = px[..., :avg_c].astype(np.int64).sum(axis=2) / float(avg_c)
    alpha = np.ones(px.shape[:2]) if c == 1 else px[..., c - 1].astype(float)  # map_server's own quirk
    if negate:
        color_avg = 255.0 - color_avg
    if mode == "raw":
        value = np.trunc(color_avg).astype(np.int64)
    else:
        occ = (255.0 - color_avg) / 255.0
        ratio = (occ - free_thresh) / (occupied_thresh - free_thresh) if occupied_thresh != free_thresh else 0.0
        scale = np.trunc(1.0 + 98.0 * ratio)
        value = np.where(occ > occupied_thresh, 100,
                         np.where(occ < free_thresh, 0,
                                  np.where((mode == "trinary") | (alpha < 1.0), -1, scale))).astype(np.int64)
    # map_server stores an unsigned char in the int8 data: wrap like C does.
    return (value & 0xFF).astype(np.uint8).view(np.int8)[::-1].copy()


def _field(meta: dict, key: str, path: str, kind):
    if key not in meta or meta[key] is None:
        raise MapError(f"{path}: the map does not contain a '{key}' field")
    try:
        return kind(meta[key])
    except (TypeError, ValueError):
        raise MapError(f"{path}: field '{key}' is invalid ({meta[key]!r})") from None


def load_map(yaml_path: str) -> OccupancyGrid:
    """Load a map_server YAML + image into an :class:`OccupancyGrid`."""
    if not os.path.isfile(yaml_path):
        raise MapError(f"map file not found: {yaml_path}")
    try:
        with open(yaml_path) as f:
            meta = yaml.safe_load(f)
    except yaml.YAMLError as exc:
        raise MapError(f"{yaml_path}: malformed YAML: {exc}") from None
    if not isinstance(meta, dict):
        raise MapError(f"{yaml_path}: expected a mapping of map fields, got {type(meta).__name__}")
    image = _field(meta, "image", yaml_path, str)
    if not image:
        raise MapError(f"{yaml_path}: field 'image' is empty")
    res = _field(meta, "resolution", yaml_path, float)
    if not (res > 0 and math.isfinite(res)):
        raise MapError(f"{yaml_path}: field 'resolution' must be > 0 m/pixel (got {res})")
    if meta.get("negate") is None:
        raise MapError(f"{yaml_path}: the map does not contain a 'negate' field")
    neg = meta["negate"]
    if isinstance(neg, bool) or not isinstance(neg, int):
        raise MapError(f"{yaml_path}: field 'negate' must be an integer, 0 or 1 (got {neg!r})")
    occ_th = _field(meta, "occupied_thresh", yaml_path, float)
    free_th = _field(meta, "free_thresh", yaml_path, float)
    origin = meta.get("origin")
    if not isinstance(origin, (list, tuple)) or len(origin) != 3:
        raise MapError(f"{yaml_path}: field 'origin' must be [x, y, yaw] (got {origin!r})")
    try:
        origin = tuple(float(v) for v in origin)
    except (TypeError, ValueError):
        raise MapError(f"{yaml_path}: field 'origin' must be three numbers (got {meta['origin']!r})") from None
    mode = meta.get("mode", "trinary")
    if mode not in MODES:
        raise MapError(f"{yaml_path}: field 'mode' is '{mode}': invalid mode tag (use trinary, scale or raw)")
    img_path = image if os.path.isabs(image) else os.path.join(os.path.dirname(os.path.abspath(yaml_path)), image)
    if not os.path.isfile(img_path):
        raise MapError(f"{yaml_path}: field 'image': map image not found: {img_path}")
    pixels = read_pnm(img_path)
    data = image_to_occupancy(pixels, bool(int(neg)), occ_th, free_th, mode, has_alpha=False)
    return OccupancyGrid(data=data, resolution=res, origin=origin, source=yaml_path,
                         meta=dict(meta, image_path=img_path, mode=mode))


# --- map_saver -------------------------------------------------------------------------------------

def save_map(grid: OccupancyGrid, mapname: str, occ: int = 65, free: int = 25) -> Tuple[str, str]:
    """Write ``mapname.pgm`` and ``mapname.yaml`` byte for byte as map_saver does. Returns both paths."""
    if not (1 <= occ <= 100):
        raise MapError(f"map_saver threshold occ {occ} must be in 1..100")
    if not (0 <= free <= 100):
        raise MapError(f"map_saver threshold free {free} must be in 0..100")
    if not free < occ:
        raise MapError(f"map_saver threshold free {free} must be below occ {occ}")
    data = np.asarray(grid.data, dtype=np.int8).astype(np.int16)
    pix = np.full(data.shape, 205, dtype=np.uint8)
    pix[(data >= 0) & (data <= free)] = 254
    pix[data >= occ] = 0
    pgm = mapname + ".pgm"
    res32 = float(np.float32(grid.resolution))  # OccupancyGrid.info.resolution is float32
    write_pgm(pgm, pix[::-1], comment="CREATOR: map_saver.cpp %.3f m/pix" % res32)
    x, y, yaw = grid.origin
    yml = mapname + ".yaml"
    with open(yml, "w") as f:
        f.write("image: %s\nresolution: %f\norigin: [%f, %f, %f]\nnegate: 0\noccupied_thresh: 0.65\n"
                "free_thresh: 0.196\n\n" % (pgm, res32, x, y, yaw))
    return pgm, yml


def grid_from_world(world, resolution: float = 0.05, origin: Tuple[float, float] = (-6.0, -6.0),
                    size: Tuple[float, float] = (12.0, 12.0)) -> OccupancyGrid:
    """Rasterize a box world: a cell is occupied (100) when its centre is inside a box, else free (0)."""
    from .collision import exact_checker

    w, h = int(round(size[0] / resolution)), int(round(size[1] / resolution))
    xs = origin[0] + resolution * (np.arange(w) + 0.5)
    ys = origin[1] + resolution * (np.arange(h) + 0.5)
    gx, gy = np.meshgrid(xs, ys)
    d = exact_checker(world, 0.0, bounds=(-1e9, 1e9, -1e9, 1e9), lattice=None).distance(np.column_stack([gx.ravel(), gy.ravel()]))
    data = np.where(d.reshape(h, w) <= 0.0, 100, 0).astype(np.int8)
    return OccupancyGrid(data=data, resolution=resolution, origin=(origin[0], origin[1], 0.0))
