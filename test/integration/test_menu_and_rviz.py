"""menuTesis.sh driven through its prompts (pexpect), and its recorded bag played into real Rviz
under Xvfb: the screenshot shows both robots' paths in their colours."""
import glob
import json
import os
import shutil
import subprocess
import time

import numpy as np
import pexpect
import pytest

MENU_TIMEOUT = 240


def spawn_menu(root, env, *args):
    return pexpect.spawn(os.path.join(root, "menuTesis.sh"), list(args), env=env, encoding="utf-8",
                         timeout=60, cwd=root)


def test_invalid_choices_and_coordinates_reprompt_then_eof_exits(root, ros_env):
    m = spawn_menu(root, ros_env)
    m.expect("Seleccione una prueba:")
    m.sendline("9")
    m.expect("9 es una opción inválida")
    m.expect("Seleccione una prueba:")
    m.sendline("1")
    m.expect("PRUEBA 1")
    m.expect("Seleccione un algoritmo:")
    m.sendline("x")
    m.expect("x es una opción inválida")
    m.sendline("3")                                    # Atras
    m.expect("Seleccione una prueba:")
    m.sendline("1")
    m.expect("Seleccione un algoritmo:")
    m.sendline("1")
    m.expect(r"coordenada X de la meta del Robot 1 \[-2.5\]:")
    m.sendline("abc")
    m.expect("Coordenada fuera del rango")
    m.expect(r"coordenada X de la meta del Robot 1")
    m.sendline("7.5")
    m.expect("Coordenada fuera del rango")
    m.sendeof()                                        # nothing runs: end of input ends the menu
    m.expect(pexpect.EOF)
    m.close()
    assert m.exitstatus == 0


@pytest.fixture(scope="module")
def prueba2_run(root, ros_env):
    """Main menu -> Prueba 2 -> PRM, recorded; returns the menu's output and the bag."""
    m = spawn_menu(root, ros_env, "--record", "--seed", "3")
    m.expect("Seleccione una prueba:")
    m.sendline("2")
    m.expect("PRUEBA 2")
    m.expect("Seleccione un algoritmo:")
    m.sendline("2")
    m.expect(r"Los obstaculos arbitrarios son: el (\d), el (\d) y el (\d)")
    digits = [int(d) for d in m.match.groups()]
    m.expect(r"Ejecutando Prueba 2 con PRM", timeout=30)
    m.expect("Seleccione una prueba:", timeout=MENU_TIMEOUT)
    out = m.before
    m.sendline("4")                                    # Salir
    m.expect(pexpect.EOF)
    m.close()
    bags = glob.glob(os.path.join(ros_env["PATH_PLANNING_RESULTS"], "prueba2-prm-*.bag"))
    return {"out": out, "digits": digits, "status": m.exitstatus, "bag": bags[0] if bags else None}


def test_prueba2_prm_prints_the_table(prueba2_run):
    out = prueba2_run["out"]
    assert prueba2_run["status"] == 0
    assert all(1 <= d <= 7 for d in prueba2_run["digits"])
    assert "Algoritmo | Robot | # Iteraciones | # Nodos | Distancia Recorrida [m] | Tiempo [s]" in out
    rows = [line for line in out.splitlines() if line.startswith("PRM ")]
    assert {r.split("|")[1].strip() for r in rows} == {"R1", "R2"}, out
    for r in rows:
        cells = [c.strip() for c in r.split("|")]
        assert cells[6] == "si" and cells[7] == "si", f"a robot did not reach its goal: {r}"
        assert cells[9] == "0", f"contacts: {r}"
    assert "Bag: " in out and prueba2_run["bag"]


def _screenshot(display, env, path):
    subprocess.run(["import", "-display", display, "-window", "root", path], check=True, env=env, timeout=30)
    out = subprocess.run(["convert", path, "-depth", "8", "rgb:-"], check=True, stdout=subprocess.PIPE, timeout=30)
    w, h = (int(v) for v in subprocess.run(["identify", "-format", "%w %h", path], check=True,
                                           stdout=subprocess.PIPE, text=True).stdout.split())
    return np.frombuffer(out.stdout, dtype=np.uint8).reshape(h, w, 3)


def _colour_pixels(img):
    view = img[80:860, 380:1260].astype(int)     # the 3D view, right of the Displays panel
    red = (view[..., 0] > 200) & (view[..., 1] < 70) & (view[..., 2] < 70)
    black = (view.sum(axis=2) < 30)
    return int(red.sum()), int(black.sum())


@pytest.mark.skipif(not shutil.which("Xvfb") or not shutil.which("rviz"), reason="needs Xvfb and rviz")
def test_bag_replayed_into_rviz_shows_both_paths(prueba2_run, ros_env, tmp_path):
    assert prueba2_run["bag"], "the run recorded no bag"
    display = ":%d" % (90 + os.getpid() % 800)
    env = dict(ros_env, DISPLAY=display)
    xvfb = subprocess.Popen(["Xvfb", display, "-screen", "0", "1280x900x24", "+extension", "GLX", "-nolisten", "tcp"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    launch = None
    try:
        time.sleep(2)
        launch = subprocess.Popen(["roslaunch", "path_planning", "view_bag.launch", f"bag:={prueba2_run['bag']}",
                                   "pause:=true"], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
        # Rviz is drawn once the view is no longer the bare black screen (a loaded host takes a while).
        deadline = time.time() + 120
        before = (0, 10 ** 9)
        while time.time() < deadline and before[1] > 10000:
            time.sleep(3)
            before = _colour_pixels(_screenshot(display, env, str(tmp_path / "before.png")))
        time.sleep(3)
        before = _colour_pixels(_screenshot(display, env, str(tmp_path / "before.png")))
        launch.terminate()
        launch.wait(30)
        launch = subprocess.Popen(["roslaunch", "path_planning", "view_bag.launch", f"bag:={prueba2_run['bag']}",
                                   "rate:=5"], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
        deadline = time.time() + 60
        after = (0, 0)
        while time.time() < deadline:
            time.sleep(3)
            after = _colour_pixels(_screenshot(display, env, str(tmp_path / "after.png")))
            if after[0] > 300 and after[1] > 300:
                break
        assert after[0] > 300, f"r1's red path not on screen: {after} (before {before}); {tmp_path / 'after.png'}"
        assert after[1] > 300, f"r2's black path not on screen: {after} (before {before})"
        assert before[0] < 50 and before[1] < 50, f"colours on screen before the bag played: {before}"
    finally:
        if launch is not None and launch.poll() is None:
            launch.terminate()
            launch.wait(30)
        xvfb.terminate()
        xvfb.wait(10)


def test_ctrl_c_mid_run_stops_everything_and_leaves_a_readable_bag(root, ros_env, tmp_path):
    env = dict(ros_env, PATH_PLANNING_RESULTS=str(tmp_path))
    m = spawn_menu(root, env, "--prueba", "3", "--algoritmo", "rrt", "--record", "--rtf", "1")
    m.expect("Ejecutando Prueba 3 con RRT", timeout=60)
    deadline = time.time() + 60
    while time.time() < deadline and not glob.glob(str(tmp_path / "*.bag.active")):
        time.sleep(0.5)
    assert glob.glob(str(tmp_path / "*.bag.active")), "the recorder never started"
    time.sleep(5)
    m.sendintr()                                      # Ctrl-C, to the whole foreground group
    m.expect("Interrumpido", timeout=30)
    m.expect(pexpect.EOF, timeout=60)
    m.close()
    assert m.exitstatus == 130 or m.signalstatus is not None
    time.sleep(2)
    port = env["ROS_MASTER_URI"].rsplit(":", 1)[1]
    ours = subprocess.run(["pgrep", "-af", f"{tmp_path}|:{port}|-p {port}"], stdout=subprocess.PIPE, text=True).stdout
    assert not ours.strip(), f"processes left running:\n{ours}"
    bags = glob.glob(str(tmp_path / "*.bag"))
    assert len(bags) == 1 and not glob.glob(str(tmp_path / "*.bag.active")), os.listdir(tmp_path)
    info = subprocess.run(["rosbag", "info", bags[0]], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, env=env, timeout=60)
    assert info.returncode == 0 and "/r1/odom" in info.stdout, info.stdout


def _scripted(root, env, *args, timeout=MENU_TIMEOUT):
    return subprocess.run([os.path.join(root, "menuTesis.sh"), *args], env=env, cwd=root, stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, text=True, timeout=timeout)


def test_bad_flags_exit_2_before_anything_starts(root, ros_env, tmp_path):
    env = dict(ros_env, PATH_PLANNING_RESULTS=str(tmp_path))
    for args, needle in ((["--prueba", "1", "--algoritmo", "rrt", "--rtf", "abc"], "--rtf: 'abc' is not"),
                         (["--prueba", "1", "--algoritmo", "rrt", "--seed"], "--seed: expected one argument"),
                         (["--rtf", "abc"], "--rtf: 'abc' is not"),           # the interactive menu checks first
                         (["--mapeo", "--seed", "3"], "--mapeo takes only --rviz")):
        r = _scripted(root, env, *args, timeout=60)
        assert r.returncode == 2, (args, r.stdout, r.stderr)
        assert needle in r.stderr and "Traceback" not in r.stderr and "Seleccione" not in r.stdout, (args, r.stderr)
    assert not os.listdir(tmp_path), "a bad flag started something"


def test_a_refused_goal_exits_3(root, ros_env, tmp_path):
    # r1's goal inside Wall_47 (mundo.world); r2 drives half a metre
    env = dict(ros_env, PATH_PLANNING_RESULTS=str(tmp_path))
    r = _scripted(root, env, "--prueba", "1", "--algoritmo", "rrt", "--meta-r1", "0.05", "3.1", "--meta-r2", "2.5", "3.0")
    assert r.returncode == 3, r.stdout + r.stderr
    assert "r1 rrt: meta (0.05, 3.10) rechazada: GOAL_IN_COLLISION" in r.stdout, r.stdout


def test_a_robot_without_a_path_exits_1(root, ros_env, tmp_path):
    env = dict(ros_env, PATH_PLANNING_RESULTS=str(tmp_path))
    r = _scripted(root, env, "--prueba", "3", "--algoritmo", "prm", "--iteraciones-r1", "2", "--iteraciones-r2", "2")
    assert r.returncode == 1, r.stdout + r.stderr
    rows = [line for line in r.stdout.splitlines() if line.startswith("PRM ")]
    assert len(rows) == 2 and all(row.split("|")[6].strip() == "no" for row in rows), r.stdout
    with open(glob.glob(str(tmp_path / "*.json"))[0]) as f:
        json.loads(f.read(), parse_constant=lambda c: pytest.fail(f"{c} in the run's JSON"))
