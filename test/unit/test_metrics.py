"""The one results row and the result files: strict JSON, atomic writes, one CSV header."""
import json
import math
import multiprocessing

import pytest

from path_planning.errors import ResultsError
from path_planning.metrics import RunRecord, append_csv, write_json


def test_row_round_trips_and_never_holds_nan():
    rec = RunRecord(robot="r1", algorithm="rrt", sigma=0.7, goal_error=float("nan"), path_length=float("inf"))
    d = rec.to_dict()
    assert d["goal_error"] is None and d["path_length"] is None
    json.dumps(d, allow_nan=False)
    back = RunRecord.from_dict(json.loads(json.dumps(dict(d, path_length=3.5, final=True, warnings=[]))))
    assert back == RunRecord(robot="r1", algorithm="rrt", sigma=0.7, path_length=3.5)
    with pytest.raises(ResultsError, match="'lenght'"):
        RunRecord.from_dict({"lenght": 3}, "x.json")


def test_write_json_is_strict_and_atomic(tmp_path):
    p = tmp_path / "run.json"
    write_json(str(p), {"a": 1})
    with pytest.raises(ValueError):
        write_json(str(p), {"a": math.nan})
    assert json.loads(p.read_text()) == {"a": 1}              # the old file survives a failed write
    assert [f.name for f in tmp_path.iterdir()] == ["run.json"]  # and no temporary is left


def _append(args):
    path, i = args
    append_csv(path, [RunRecord(run_id=f"run{i}", robot="r1")])


def test_csv_appends_from_two_processes_never_interleave(tmp_path):
    path = str(tmp_path / "runs.csv")
    with multiprocessing.Pool(2) as pool:
        pool.map(_append, [(path, i) for i in range(20)])
    lines = open(path).read().splitlines()
    assert lines[0] == ",".join(RunRecord.columns()) and len(lines) == 21
    assert sorted(line.split(",")[0] for line in lines[1:]) == sorted(f"run{i}" for i in range(20))


def test_csv_with_an_old_header_is_kept_aside(tmp_path):
    path = tmp_path / "runs.csv"
    path.write_text("run_id,robot\nold,r1\n")
    moved = append_csv(str(path), [RunRecord(run_id="new")])
    assert moved == str(path) + ".1.old" and "old,r1" in open(moved).read()
    assert path.read_text().splitlines()[0] == ",".join(RunRecord.columns())
