"""Map files: our saver's output loads by map_server's rules; hand-made PGMs for trinary, scale and
negate; bad files; the committed maps/mapa against the world; the map_server/map_saver scripts."""
import os
import subprocess
import sys

import numpy as np
import pytest

from path_planning.mapio import MapError, OccupancyGrid, load_map, save_map
from path_planning.mapping.grid import GridSpec, LogOddsGrid
from path_planning.mapping.metrics import map_quality
from path_planning.world import load_world


def write(path, text):
    with open(path, "w") as f:
        f.write(text)
    return str(path)


def pgm(path, rows):
    """A hand-made binary PGM, ``rows`` top row first."""
    rows = np.asarray(rows, dtype=np.uint8)
    with open(path, "wb") as f:
        f.write(b"P5\n# hand made\n%d %d\n255\n" % (rows.shape[1], rows.shape[0]))
        f.write(rows.tobytes())


YAML = "image: {image}\nresolution: 0.05\norigin: [-1.0, -2.0, 0.0]\nnegate: {negate}\n" \
       "occupied_thresh: 0.65\nfree_thresh: 0.196\n{mode}"


def test_saver_output_is_map_saver_and_round_trips(tmp_path):
    g = LogOddsGrid(GridSpec(resolution=0.05, origin=(-10.0, -10.0), width=40, height=30))
    rng = np.random.default_rng(0)
    for _ in range(5):
        g.insert_scan((-9.0, -9.2, rng.uniform(-3, 3)), rng.uniform(0.2, 1.5, 90), np.linspace(0, 6.2, 90))
    grid = g.to_grid()
    assert set(np.unique(grid.data)) == {-1, 0, 100}
    os.chdir(tmp_path)
    pgm_path, yml = save_map(grid, "mapa")
    text = open(yml).read()
    assert text == ("image: mapa.pgm\nresolution: 0.050000\norigin: [-10.000000, -10.000000, 0.000000]\n"
                    "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n\n")
    raw = open(pgm_path, "rb").read()
    header = b"P5\n# CREATOR: map_saver.cpp 0.050 m/pix\n40 30\n255\n"
    assert raw.startswith(header) and len(raw) == len(header) + 40 * 30
    pix = np.frombuffer(raw[len(header):], np.uint8).reshape(30, 40)
    assert set(np.unique(pix)) <= {0, 205, 254}
    assert (pix[::-1] == np.select([grid.data == 100, grid.data == 0], [0, 254], 205)).all()  # top row first
    back = load_map(str(tmp_path / "mapa.yaml"))
    assert (back.data == grid.data).all()
    assert back.resolution == 0.05 and back.origin == (-10.0, -10.0, 0.0)


def test_hand_made_pgm_by_the_rules_trinary_scale_negate(tmp_path):
    # top row: black, white, 205 grey, mid grey 128; bottom row: 90, 200, 254, 0
    pgm(tmp_path / "m.pgm", [[0, 255, 205, 128], [90, 200, 254, 0]])
    # occ = (255 − p)/255: top 1.0 0.0 0.19608 0.498 | bottom 0.647 0.216 0.0039 1.0 (grid rows bottom first)
    tri = load_map(write(tmp_path / "t.yaml", YAML.format(image="m.pgm", negate=0, mode="")))
    assert tri.data.tolist() == [[-1, -1, 0, 100], [100, 0, -1, -1]]   # 205 is just not below 0.196
    sc = load_map(write(tmp_path / "s.yaml", YAML.format(image="m.pgm", negate=0, mode="mode: scale\n")))
    # scale: trunc(1 + 98·(occ − 0.196)/(0.65 − 0.196)) between the thresholds: 98, 5 | 1, 66
    assert sc.data.tolist() == [[98, 5, 0, 100], [100, 0, 1, 66]]
    neg = load_map(write(tmp_path / "n.yaml", YAML.format(image="m.pgm", negate=1, mode="")))
    # negate: occ = p/255, so black is free and white is occupied
    assert neg.data.tolist() == [[-1, 100, 100, 0], [0, 100, 100, -1]]
    raw = load_map(write(tmp_path / "r.yaml", YAML.format(image="m.pgm", negate=0, mode="mode: raw\n")))
    assert raw.data.astype(np.uint8).tolist() == [[90, 200, 254, 0], [0, 255, 205, 128]]


def test_relative_image_path_resolves_against_the_yaml_folder(tmp_path):
    (tmp_path / "maps").mkdir()
    pgm(tmp_path / "maps" / "m.pgm", [[0, 254]])
    y = write(tmp_path / "maps" / "m.yaml", YAML.format(image="m.pgm", negate=0, mode=""))
    os.chdir("/")
    assert load_map(y).data.tolist() == [[100, 0]]


@pytest.mark.parametrize("change, words", [
    (lambda t: t.replace("image: m.pgm", "image: missing.pgm"), ["missing.pgm"]),
    (lambda t: t.replace("resolution: 0.05\n", ""), ["resolution"]),
    (lambda t: t + "mode: fancy\n", ["mode", "fancy"]),
    (lambda t: t.replace("image: m.pgm", "image: bad.pgm"), ["bad.pgm"]),
])
def test_bad_map_files_name_the_file_and_the_field(tmp_path, change, words):
    pgm(tmp_path / "m.pgm", [[0, 254]])
    with open(tmp_path / "bad.pgm", "wb") as f:
        f.write(b"P5\n4 4\n255\n\x00\x01")  # corrupt: 2 of 16 bytes
    y = write(tmp_path / "x.yaml", change(YAML.format(image="m.pgm", negate=0, mode="")))
    with pytest.raises(MapError) as e:
        load_map(y)
    for w in words:
        assert w in str(e.value)


def test_committed_map_is_the_thesis_format_and_matches_the_world(root):
    grid = load_map(os.path.join(root, "maps", "mapa.yaml"))
    assert grid.resolution == pytest.approx(0.05)
    assert grid.origin == (-10.0, -10.0, 0.0)
    assert os.path.getsize(os.path.join(root, "maps", "mapa.pgm")) < 2_000_000
    assert grid.meta["image"] == "mapa.pgm"
    q = map_quality(grid, load_world(os.path.join(root, "worlds", "mundo.world")))
    assert q.f1 >= 0.85, q


def _script(root, name, *args):
    env = dict(os.environ, PYTHONPATH=os.path.join(root, "src") + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.run(["/usr/bin/python3", os.path.join(root, "scripts", name), *args], env=env,
                          capture_output=True, text=True, timeout=30)


def test_map_server_script_exits_naming_a_missing_file(root, tmp_path):
    r = _script(root, "map_server", str(tmp_path / "nope.yaml"))
    assert r.returncode == 2 and "nope.yaml" in r.stderr
    r = _script(root, "map_server")
    assert r.returncode == 2 and "usage" in r.stderr


def test_map_saver_script_rejects_bad_thresholds(root):
    r = _script(root, "map_saver", "--occ", "20", "--free", "30")
    assert r.returncode == 2 and "--free 30 must be below --occ 20" in r.stderr


def test_message_round_trip():
    pytest.importorskip("rospy")
    from path_planning.ros.map_msgs import from_msg, to_msg

    data = np.array([[0, 100, -1], [50, 0, 100]], np.int8)
    g = OccupancyGrid(data, 0.05, (-10.0, -10.0, 0.3))
    msg = to_msg(g)
    assert msg.info.width == 3 and msg.info.height == 2 and list(msg.data[:3]) == [0, 100, -1]
    back = from_msg(msg)
    assert (back.data == data).all() and np.allclose(back.origin, g.origin) and back.resolution == pytest.approx(0.05)
