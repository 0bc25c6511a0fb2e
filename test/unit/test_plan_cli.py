"""The `plan` CLI: thesis row or JSON, exit codes 0/1/2, messages that name the bad value, plots;
the independent audit itself; and the ROS-free core."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from path_planning import cli
from path_planning.audit import audit_path
from path_planning.world import Box


def main(capsys, *argv):
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_found_prints_the_thesis_row_and_json(capsys, tmp_path):
    code, out, _ = main(capsys, "--obstacles", "prueba3", "--start", "1", "-2", "--goal", "-1", "4.5",
                        "--algorithm", "rrt", "--sigma", "0.7", "--seed", "2", "--iterations", "4000")
    assert code == 0
    head, row = out.strip().splitlines()
    assert head.split()[:4] == ["Algoritmo", "#", "Iteraciones", "#"] and "Distancia [m]" in head
    assert row.split()[0] == "RRT" and row.split()[-1] == "SUCCESS"
    code, out, _ = main(capsys, "--obstacles", "prueba3_prm_r2", "--start", "5.5", "-1.5", "--goal", "-3", "-3.5",
                        "--algorithm", "visibility", "--json", "--plot", str(tmp_path / "p.png"))
    d = json.loads(out)
    assert code == 0 and d["status"] == "SUCCESS" and d["warnings"]
    assert {"path", "iterations", "nodes", "length", "time_s"} <= set(d)
    assert open(tmp_path / "p.png", "rb").read(8) == b"\x89PNG\r\n\x1a\n"


def test_no_path_exits_1_with_the_reason(capsys):
    code, out, err = main(capsys, "--obstacles", "prueba2_all", "--start", "0", "-1.5", "--goal", "5", "-4.5", "--json")
    assert code == 1 and json.loads(out)["status"] == "INFEASIBLE" and "different free regions" in json.loads(out)["reason"]


@pytest.mark.parametrize("argv, words", [
    (["--start", "1.8", "0.5", "--goal", "-2.5", "-0.5"], ["START_IN_COLLISION", "(1.80, 0.50)", "Wall_50"]),
    (["--start", "3", "-2", "--goal", "0.05", "3.1"], ["GOAL_IN_COLLISION", "(0.05, 3.10)", "Wall_47"]),
    (["--start", "3", "-2", "--goal", "-2.5", "-0.5", "--algorithm", "rrt", "--sigma", "1.2"], ["rrt.sigma=1.2", "[0.1, 0.9]"]),
    (["--start", "3", "-2", "--goal", "-2.5", "-0.5", "--algorithm", "prm", "--sigma", "0.7"],
     ["'sigma' is not a parameter of prm"]),
    (["--start", "3", "-2", "--goal", "-2.5", "-0.5", "--param", "prm.neighbors=6"], ["did you mean 'prm.neighbours'"]),
    (["--start", "3", "-2", "--goal", "-2.5", "-0.5", "--obstacles", "prueba9"], ["prueba9"]),
    (["--start", "3", "-2", "--goal", "-2.5", "-0.5", "--map", "/nowhere/mapa.yaml"], ["/nowhere/mapa.yaml"]),
])
def test_bad_input_exits_2_naming_the_value(capsys, argv, words):
    code, out, err = main(capsys, *argv)
    assert code == 2
    for w in words:
        assert w in out + err


def test_bad_arguments_exit_2(capsys):
    with pytest.raises(SystemExit) as e:
        cli.main(["--start", "3", "--goal", "-2.5", "-0.5"])
    assert e.value.code == 2 and "--start" in capsys.readouterr().err


def test_malformed_world_and_missing_map_image_name_the_file(capsys, tmp_path):
    bad = tmp_path / "bad.world"
    bad.write_text("<sdf><world><model name='m'><link name='l'><collision name='c'><geometry><box>"
                   "<size>1 x 1</size></box></geometry></collision></link></model></world></sdf>")
    code, _, err = main(capsys, "--world", str(bad), "--start", "0", "0", "--goal", "1", "1")
    assert code == 2 and str(bad) in err and "<size>" in err
    (tmp_path / "m.yaml").write_text("image: gone.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                                     "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    code, _, err = main(capsys, "--map", str(tmp_path / "m.yaml"), "--start", "0", "0", "--goal", "1", "1")
    assert code == 2 and str(tmp_path / "gone.pgm") in err


def test_map_plus_virtual_obstacles(capsys, tmp_path):
    from path_planning.mapio import grid_from_world, save_map
    from path_planning.world import build_world
    world, _ = build_world(None, "prueba1")
    save_map(grid_from_world(world, 0.05), str(tmp_path / "mapa"))
    code, out, _ = main(capsys, "--map", str(tmp_path / "mapa.yaml"), "--obstacles", "prueba2:4,1,7",
                        "--start", "0", "-1.5", "--goal", "5", "-4.5", "--seed", "1", "--json", "--smooth")
    d = json.loads(out)
    assert code == 0, d["reason"]
    world2, _ = build_world(None, "prueba2:4,1,7")
    ok, why = audit_path(np.array(d["path"]), world2.boxes, 0.3 - 0.05, world2.bounds)  # map cells: ±1 cell
    assert ok, why


def test_script_runs_without_ros(root):
    p = subprocess.run([os.path.join(root, "scripts", "plan"), "--start", "3", "-2", "--goal", "-2.5", "-0.5",
                        "--seed", "0", "--json"], capture_output=True, text=True, env=dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:1"))
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["status"] == "SUCCESS"


def test_audit_catches_bad_paths():
    boxes = [Box("w", 0.0, 0.0, 1.0, 1.0, yaw=0.3)]
    bounds = (-3, 3, -3, 3)
    assert audit_path(np.array([[-2.0, -2.0], [-2.0, 2.0]]), boxes, 0.3, bounds)[0]
    assert not audit_path(np.array([[-2.0, 0.0], [2.0, 0.0]]), boxes, 0.3, bounds)[0]          # through it
    assert not audit_path(np.array([[-2.0, 0.8], [2.0, 0.8]]), boxes, 0.3, bounds)[0]          # 0.17 m: in the margin
    assert audit_path(np.array([[-2.0, 0.95], [2.0, 0.95]]), boxes, 0.3, bounds)[0]            # 0.32 m: clear
    assert not audit_path(np.array([[0.0, 2.0], [0.0, 3.5]]), boxes, 0.3, bounds)[0]           # out of bounds
    # way out: from 0.1 m off the face, moving straight away, is valid; moving along it is not
    c, s = np.cos(0.3), np.sin(0.3)
    p = np.array([c * 0.6, s * 0.6])
    assert audit_path(np.array([p, p * 3]), boxes, 0.3, bounds)[0]
    assert not audit_path(np.array([p, p + np.array([-s, c]) * 0.3, [2.5, 2.5]]), boxes, 0.3, bounds)[0]


def test_core_modules_do_not_import_rospy(root):
    """Runtime check (test_package.py checks the sources): importing the core pulls in no ROS."""
    code = ("import sys; import path_planning.planners, path_planning.cli, path_planning.mapio, "
            "path_planning.audit, path_planning.params, path_planning.collision; "
            "bad = [m for m in sys.modules if m.split('.')[0] in ('rospy', 'roslib', 'rosgraph', 'tf2_ros')]; "
            "print(bad); sys.exit(1 if bad else 0)")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       env=dict(os.environ, PYTHONPATH=os.path.join(root, "src")))
    assert p.returncode == 0, p.stdout + p.stderr


def test_default_planner_and_list(capsys):
    """Without --algorithm: the registry's default (it answers); --list-planners shows every planner's parameters."""
    from path_planning.planners import registry
    code, out, _ = main(capsys, "--obstacles", "prueba3", "--start", "1", "-2", "--goal", "-1", "4.5", "--seed", "1",
                        "--json")
    assert code == 0 and json.loads(out)["algorithm"] == registry.DEFAULT
    code, out, _ = main(capsys, "--list-planners")
    assert code == 0 and all(f"{n}" in out for n in registry.names()) and "prm.neighbours = 4" in out
