"""map_server load rules and map_saver output, byte for byte."""
import os

import numpy as np
import pytest

from path_planning.mapio import MapError, OccupancyGrid, image_to_occupancy, load_map, read_pnm, save_map, write_pgm

YAML = "image: {image}\nresolution: 0.05\norigin: [-1.0, -2.0, 0.0]\nnegate: {negate}\noccupied_thresh: 0.65\nfree_thresh: 0.196\n{extra}"


def write_map(d, pixels, negate=0, extra="", image="m.pgm"):
    write_pgm(os.path.join(d, image), np.asarray(pixels, dtype=np.uint8))
    path = os.path.join(d, "m.yaml")
    with open(path, "w") as f:
        f.write(YAML.format(image=image, negate=negate, extra=extra))
    return path


def test_trinary_thresholds_and_row_flip(tmp_path):
    # top row: free (254), unknown (205), occupied (0); bottom row: 100 -> occ 0.61 (unknown), 50 -> occ 0.80
    path = write_map(tmp_path, [[254, 205, 0], [100, 50, 255]])
    g = load_map(path)
    assert g.data.dtype == np.int8 and g.data.shape == (2, 3)
    assert g.data[1].tolist() == [0, -1, 100]      # image row 0 is the map's top row (grid row H-1)
    assert g.data[0].tolist() == [-1, 100, 0]
    assert g.resolution == 0.05 and g.origin == (-1.0, -2.0, 0.0)
    assert g.flat().tolist() == [-1, 100, 0, 0, -1, 100]


def test_negate_flips_the_colours(tmp_path):
    g = load_map(write_map(tmp_path, [[254, 0]], negate=1))
    assert g.data[0].tolist() == [100, 0]


def test_scale_and_raw_modes():
    px = np.array([[[0], [60], [120], [160], [205], [254], [255]]], dtype=np.uint8)
    scale = image_to_occupancy(px, False, 0.65, 0.196, "scale")[0].tolist()
    occ = (255 - np.array([0, 60, 120, 160, 205, 254, 255])) / 255.0
    expect = [100 if o > 0.65 else 0 if o < 0.196 else int(1 + 98 * (o - 0.196) / (0.65 - 0.196)) for o in occ]
    assert scale == expect
    raw = image_to_occupancy(px, False, 0.65, 0.196, "raw")[0].tolist()
    assert raw == [0, 60, 120, -96, -51, -2, -1]     # unsigned char stored in int8, as map_server does
    # scale mode with an alpha channel: alpha excluded from the average, transparent -> unknown
    rgba = np.array([[[100, 100, 100, 0], [100, 100, 100, 255]]], dtype=np.uint8)
    v = image_to_occupancy(rgba, False, 0.65, 0.196, "scale", has_alpha=True)[0].tolist()
    assert v == [-1, int(1 + 98 * ((155 / 255) - 0.196) / (0.65 - 0.196))]


def test_relative_image_path_and_ascii_pgm(tmp_path):
    sub = tmp_path / "maps"
    sub.mkdir()
    (sub / "a.pgm").write_text("P2\n# comment\n2 1\n255\n0 254\n")
    (sub / "a.yaml").write_text(YAML.format(image="a.pgm", negate=0, extra="mode: trinary\n"))
    cwd = os.getcwd()
    try:
        os.chdir(tmp_path)  # the image is resolved against the YAML's directory, not the cwd
        g = load_map(str(sub / "a.yaml"))
    finally:
        os.chdir(cwd)
    assert g.data.tolist() == [[100, 0]]


@pytest.mark.parametrize("field", ["image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"])
def test_missing_field_names_file_and_field(tmp_path, field):
    path = write_map(tmp_path, [[254]])
    lines = [ln for ln in open(path).read().splitlines() if not ln.startswith(field + ":")]
    open(path, "w").write("\n".join(lines) + "\n")
    with pytest.raises(MapError) as e:
        load_map(path)
    assert path in str(e.value) and field in str(e.value)


def test_bad_mode_missing_image_and_bad_pgm(tmp_path):
    with pytest.raises(MapError, match="mode"):
        load_map(write_map(tmp_path, [[254]], extra="mode: fancy\n"))
    path = write_map(tmp_path, [[254]], image="nowhere.pgm")
    os.remove(os.path.join(tmp_path, "nowhere.pgm"))
    with pytest.raises(MapError) as e:
        load_map(path)
    assert os.path.join(str(tmp_path), "nowhere.pgm") in str(e.value)
    (tmp_path / "bad.pgm").write_bytes(b"P5\n4 4\n255\n\x00\x00")
    with pytest.raises(MapError, match="truncated"):
        read_pnm(str(tmp_path / "bad.pgm"))
    (tmp_path / "png.pgm").write_bytes(b"\x89PNG....")
    with pytest.raises(MapError, match="unsupported image format"):
        read_pnm(str(tmp_path / "png.pgm"))
    with pytest.raises(MapError, match="not found"):
        load_map(str(tmp_path / "none.yaml"))


def test_map_saver_bytes_and_round_trip(tmp_path):
    data = np.array([[0, 25, 26, 64], [65, 100, -1, 10]], dtype=np.int8)
    g = OccupancyGrid(data=data, resolution=0.05, origin=(-10.0, -10.0, 0.0))
    pgm, yml = save_map(g, str(tmp_path / "mapa"))
    raw = open(pgm, "rb").read()
    header = b"P5\n# CREATOR: map_saver.cpp 0.050 m/pix\n4 2\n255\n"
    assert raw.startswith(header)
    assert list(raw[len(header):]) == [0, 0, 205, 254, 254, 254, 205, 205]   # top row first
    assert open(yml).read() == (f"image: {pgm}\nresolution: 0.050000\norigin: [-10.000000, -10.000000, 0.000000]\n"
                                "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n\n")
    back = load_map(yml)
    assert back.data.tolist() == [[0, 0, -1, -1], [100, 100, -1, 0]]
    with pytest.raises(MapError):
        save_map(g, str(tmp_path / "x"), occ=30, free=40)
