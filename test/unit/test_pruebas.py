"""The thesis tests as data, trials, tables and the pruebas CLI (ROS-free)."""
import json
import math

import pytest

from path_planning import pruebas_cli
from path_planning.experiments import both_success_rate, load_pruebas, prueba_queries, run_trials, summarize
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
    assert [(r.length, r.iterations) for r in a] == [(r.length, r.iterations) for r in b]
    assert all(r.success and r.length >= r.optimal - 1e-6 for r in a)
    sums = summarize(a)
    assert {s.robot for s in sums} == {"r1", "r2"} and all(s.success_rate == 1.0 and s.trials == 3 for s in sums)
    assert both_success_rate(a) == 1.0
    s1 = [s for s in sums if s.robot == "r1"][0]
    lengths = sorted(r.length for r in a if r.robot == "r1")
    assert s1.columns["length"]["median"] == pytest.approx(lengths[1])
    assert "100% of 3" in summary_table(sums)


def test_run_table_has_the_thesis_layout_and_rows():
    rec = {"algorithm": "rrt", "robot": "r1", "iterations": 16, "nodes": 12, "path_length": 6.71,
           "plan_time_s": 0.06, "success": True, "arrived": True, "goal_error": 0.01, "contacts": 0,
           "sigma": 0.7, "iterations_budget": 1000}
    table = run_table([rec], load_pruebas()["thesis_results"][1])
    lines = table.splitlines()
    assert lines[0].startswith("Algoritmo | Robot | # Iteraciones | # Nodos | Distancia Recorrida [m] | Tiempo [s]")
    assert lines[2].split("|")[4].strip() == "6.71"
    assert "tesis" in lines[3] and "6.82" in lines[3]


def test_launch_args_and_bad_input(capsys):
    assert pruebas_cli.main(["launch-args", "--prueba", "2", "--algoritmo", "prm", "--obstaculos", "4,1,7"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert "obstacles_r1:=prueba2:4,1,7" in out and "goal_r2:=-3.0 4.5" in out
    for bad, needle in ((["--sigma-r1", "5"], "--sigma-r1 5.0"), (["--meta-r2", "9", "0"], "--meta-r2 9.0 0.0"),
                        (["--obstaculos", "4,8,1"], "three digits 1-7")):
        assert pruebas_cli.main(["launch-args", "--prueba", "1", "--algoritmo", "rrt"] + bad) == 2
        assert needle in capsys.readouterr().err


def test_table_and_summary_commands(tmp_path, capsys):
    rec = {"algorithm": "prm", "robot": "r1", "iterations": 50, "nodes": 50, "path_length": 7.0,
           "plan_time_s": 0.01, "success": True, "arrived": True, "goal_error": 0.02, "contacts": 0,
           "sigma": None, "iterations_budget": 1000}
    runs = []
    for i, ok in enumerate((True, False)):
        r2 = dict(rec, robot="r2", success=ok, path_length=8.0 if ok else 0.0)
        p = tmp_path / f"run{i}.json"
        p.write_text(json.dumps({"meta": {"prueba": 2}, "records": [rec, r2], "missing": []}))
        runs.append(str(p))
    assert pruebas_cli.main(["table", runs[0]]) == 0
    assert "PRM" in capsys.readouterr().out
    png = tmp_path / "plot.png"
    assert pruebas_cli.main(["summary", *runs, "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    assert "ambos robots con ruta: 1 (50%)" in out and png.stat().st_size > 1000


def test_prueba3_prm_samples_all_n_as_the_thesis():
    """Table 3.4 reports iterations = nodes = n: the thesis's maze tests (41/42) had no early stop."""
    for n1, n2 in ((90, 50), (150, 100)):
        qs = prueba_queries(3, "prm", iterations={"r1": n1, "r2": n2})
        assert [q.early_stop for q in qs] == [False, False]
        rows = run_trials(qs, 2, seed=3)
        assert [(r.iterations, r.nodes) for r in rows if r.robot == "r1"] == [(n1, n1)] * 2
        assert [(r.iterations, r.nodes) for r in rows if r.robot == "r2"] == [(n2, n2)] * 2
    assert all(q.early_stop for q in prueba_queries(1, "prm") + prueba_queries(2, "prm"))
    assert "early_stop_r1:=false" in pruebas_cli.launch_args(pruebas_cli.build_parser().parse_args(
        ["launch-args", "--prueba", "3", "--algoritmo", "prm"]))
