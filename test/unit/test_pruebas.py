"""The thesis tests as data, trials, tables and the pruebas CLI (ROS-free)."""
import json

import pytest

from path_planning import pruebas_cli
from path_planning.experiments import (both_success_rate, draw_obstacles, load_pruebas, prueba_queries, run_trials,
                                       summarize)
from path_planning.metrics import RunRecord
from path_planning.report import run_table, summary_table
from path_planning.reproduction import _configs


def test_queries_follow_the_thesis(reference):
    qs = {q.robot: q for q in prueba_queries(3, "prm", iterations={"r1": 90})}
    ref = reference["queries"]["prueba3"]
    assert qs["r1"].start == tuple(ref["r1"]["start"]) and qs["r2"].goal == tuple(ref["r2"]["goal"])
    assert (qs["r1"].obstacles, qs["r2"].obstacles) == ("prueba3_prm_r1", "prueba3_prm_r2")
    assert qs["r1"].iterations == 90 and qs["r2"].iterations == 100
    q2 = prueba_queries(2, "rrt", draw=(5, 5, 2))
    assert q2[0].obstacles == "prueba2:5,5,2" and q2[0].sigma == 0.9
    with pytest.raises(ValueError, match="rrt or prm"):
        prueba_queries(1, "dijkstra")


def test_thesis_tables_are_transcribed(reference):
    th = load_pruebas()["thesis_results"]
    ref = reference["thesis_results"]
    assert [(r["robot"], r["length"]) for r in th[1]] == [(r["robot"], r["length"]) for r in ref["table_3_1_prueba1"]]
    assert [r["length"] for r in th[3] if r["alg"] == "RRT"] == [r["length"] for r in ref["table_3_3_prueba3_rrt"]]
    assert len(_configs(load_pruebas())) == 2 + 2 + 4 + 3


def test_trials_are_seeded_and_summarized():
    qs = prueba_queries(1, "rrt")
    a = run_trials(qs, 3, seed=5)
    b = run_trials(qs, 3, seed=5)
    assert all(isinstance(r, RunRecord) for r in a)
    assert [(r.path_length, r.iterations) for r in a] == [(r.path_length, r.iterations) for r in b]
    assert all(r.success and r.path_length >= r.optimal_length - 1e-6 for r in a)
    assert [r.trial for r in a if r.robot == "r1"] == [0, 1, 2] and {r.obstacles for r in a} == {"prueba1"}
    sums = summarize(a)
    assert {s.robot for s in sums} == {"r1", "r2"} and all(s.success_rate == 1.0 and s.trials == 3 for s in sums)
    assert both_success_rate(a) == 1.0
    s1 = [s for s in sums if s.robot == "r1"][0]
    lengths = sorted(r.path_length for r in a if r.robot == "r1")
    assert s1.median("path_length") == pytest.approx(lengths[1])
    assert "100% of 3" in summary_table(sums)


def test_prueba3_prm_samples_all_n_as_the_thesis():
    """Table 3.4 reports iterations = nodes = n: the thesis's maze tests (41/42) had no early stop."""
    for n1, n2 in ((90, 50), (150, 100)):
        qs = prueba_queries(3, "prm", iterations={"r1": n1, "r2": n2})
        assert [q.early_stop for q in qs] == [False, False]
        rows = run_trials(qs, 2, seed=3)
        assert [(r.iterations, r.nodes) for r in rows if r.robot == "r1"] == [(n1, n1)] * 2
        assert [(r.iterations, r.nodes) for r in rows if r.robot == "r2"] == [(n2, n2)] * 2
    assert all(q.early_stop for q in prueba_queries(1, "prm") + prueba_queries(2, "prm"))


def test_run_table_has_the_thesis_layout_and_rows():
    rec = RunRecord(algorithm="rrt", robot="r1", iterations=16, nodes=12, path_length=6.71, plan_time_s=0.06,
                    success=True, arrived=True, goal_error=0.01, sigma=0.7, iterations_budget=1000)
    table = run_table([rec], load_pruebas()["thesis_results"][1])
    lines = table.splitlines()
    assert lines[0].startswith("Algoritmo | Robot | # Iteraciones | # Nodos | Distancia Recorrida [m] | Tiempo [s]")
    assert lines[2].split("|")[4].strip() == "6.71"
    assert "tesis" in lines[3] and "6.82" in lines[3]
    failed = RunRecord(algorithm="rrt", robot="r2", status="NO_PATH")   # no path: no length, no goal error
    cells = [c.strip() for c in run_table([failed]).splitlines()[2].split("|")]
    assert cells[4] == "-" and cells[6:9] == ["no", "no", "-"]


def _dry(*flags):
    return ["run", "--prueba", "1", "--algoritmo", "rrt", "--dry-run", "--results", "/nonexistent", *flags]


def test_run_dry_run_prints_each_trials_launch(capsys):
    assert pruebas_cli.main(["run", "--prueba", "2", "--algoritmo", "prm", "--obstaculos", "4,1,7", "--dry-run",
                             "--trials", "2", "--seed", "4"]) == 0
    out = capsys.readouterr().out.splitlines()
    lines = [line for line in out if line.startswith("roslaunch -p ")]
    assert len(lines) == 2 and "--- Ensayo 2 de 2" in out
    assert "obstacles_r1:=prueba2:4,1,7" in lines[0] and "seed:=4" in lines[0] and "seed:=14" in lines[1]
    assert "early_stop_r1:=true" in lines[0]
    assert pruebas_cli.main(["run", "--prueba", "3", "--algoritmo", "prm", "--dry-run"]) == 0
    assert "early_stop_r2:=false" in capsys.readouterr().out


def test_prueba2_draw_is_seeded_numpy(capsys):
    assert draw_obstacles(3, 0) == draw_obstacles(3, 0) and len(draw_obstacles(3, 0)) == 3
    assert {tuple(draw_obstacles(3, k)) for k in range(8)} != {tuple(draw_obstacles(3, 0))}   # a session's draws vary
    assert all(1 <= d <= 7 for k in range(50) for d in draw_obstacles(k, k))
    assert pruebas_cli.main(["run", "--prueba", "2", "--algoritmo", "rrt", "--sorteo", "0", "--seed", "3",
                             "--dry-run"]) == 0
    d = draw_obstacles(3, 0)
    out = capsys.readouterr().out
    assert f"Los obstaculos arbitrarios son: el {d[0]}, el {d[1]} y el {d[2]}" in out
    assert f"obstacles_r1:=prueba2:{d[0]},{d[1]},{d[2]}" in out


@pytest.mark.parametrize("flags, needle", [
    (["--sigma-r1", "5"], "--sigma-r1: '5' is not a sigma in [0.1, 0.9]"),
    (["--meta-r2", "9", "0"], "--meta-r2: '9' is not a coordinate in [-6, 6]"),
    (["--obstaculos", "4,8,1"], "three digits 1-7"),
    (["--rtf", "abc"], "--rtf: 'abc' is not a real-time factor >= 0"),
    (["--trials", "0"], "--trials: '0' is not a positive integer"),
    (["--seed"], "--seed: expected one argument"),
    (["--meta-r1", "1"], "--meta-r1: expected 2 arguments"),
    (["--obstaculos", "4,1,7", "--sorteo", "1"], "not allowed with argument"),
])
def test_every_flag_value_is_checked_before_anything_starts(flags, needle, capsys):
    with pytest.raises(SystemExit) as e:
        pruebas_cli.main(_dry(*flags))
    assert e.value.code == 2 and needle in capsys.readouterr().err


def test_menu_config_gives_ranges_and_defaults_from_their_one_place(capsys):
    assert pruebas_cli.main(["menu-config", "--seed", "3", "--record"]) == 0
    cfg = dict(line.split("=", 1) for line in capsys.readouterr().out.splitlines())
    assert (cfg["COORD_MIN"], cfg["COORD_MAX"], cfg["SIGMA_MIN"], cfg["SIGMA_MAX"]) == ("-6.0", "6.0", "0.1", "0.9")
    assert cfg["GOAL_R1"] == "'-2.5 -0.5'" and cfg["P3_PRM_ITERATIONS"] == "100" and cfg["P3_RRT_SIGMA"] == "0.9"
    with pytest.raises(SystemExit):
        pruebas_cli.main(["menu-config", "--rtf", "-1"])


def _run_file(tmp_path, name, records, **extra):
    p = tmp_path / name
    p.write_text(json.dumps({"meta": {"prueba": 2}, "records": [r.to_dict() for r in records], "missing": [],
                             **extra}))
    return str(p)


def test_table_and_summary_commands_and_their_codes(tmp_path, capsys):
    rec = RunRecord(algorithm="prm", robot="r1", iterations=50, nodes=50, path_length=7.0, plan_time_s=0.01,
                    success=True, arrived=True, goal_error=0.02, iterations_budget=1000, status="SUCCESS")
    no_path = RunRecord(algorithm="prm", robot="r2", iterations_budget=1000, status="NO_PATH", reason="not connected")
    refused = RunRecord(algorithm="prm", robot="r2", iterations_budget=1000, status="GOAL_IN_COLLISION",
                        reason="goal inside Wall_1")
    ok = _run_file(tmp_path, "ok.json", [rec, RunRecord(**dict(rec.to_dict(), robot="r2"))])
    failed = _run_file(tmp_path, "failed.json", [rec, no_path])
    assert pruebas_cli.main(["table", ok]) == 0
    assert "PRM" in capsys.readouterr().out
    assert pruebas_cli.main(["table", failed]) == 1
    assert "r2 prm: NO_PATH: not connected" in capsys.readouterr().out
    assert pruebas_cli.main(["table", _run_file(tmp_path, "refused.json", [rec, refused])]) == 3
    assert "rechazada: GOAL_IN_COLLISION: goal inside Wall_1" in capsys.readouterr().out
    assert pruebas_cli.main(["table", _run_file(tmp_path, "missing.json", [rec], missing=["r2"])]) == 4
    png = tmp_path / "plot.png"
    assert pruebas_cli.main(["summary", ok, failed, "--plot", str(png)]) == 1
    out = capsys.readouterr().out
    assert "ambos robots con ruta: 1 (50%)" in out and png.stat().st_size > 1000


def test_unreadable_run_files_are_errors_naming_them(tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"records": [{"robot": "r1", "lenght": 3}]}))
    assert pruebas_cli.main(["table", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "bad.json record 0" in err and "'lenght'" in err
    assert pruebas_cli.main(["table", str(tmp_path / "gone.json")]) == 2
    assert "gone.json" in capsys.readouterr().err
