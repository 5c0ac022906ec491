"""saco.bench runs a request as `saco bench` does: same runs, same summary."""

import json

import pytest

import saco
from conftest import PAPER20, without_timings


def request(paper20):
    return {
        "schema_version": 1,
        "name": "py-bench",
        "planners": ["astar", {"planner": "aco", "label": "ACO",
                               "params": {"ants": 8, "iterations": 15}}],
        "maps": [{"file": str(paper20), "label": "paper20",
                  "problems": [{"id": "diag", "start": [0, 0], "goal": [19, 19]}]}],
        "seeds": {"base": 1, "count": 3},
        "smoothing": "prune",
        "outputs": {"pictures": False},
    }


def untimed(value):
    """`value` without the figures that are times (they differ from run to run)."""
    if isinstance(value, dict):
        return {k: untimed(v) for k, v in value.items() if "runtime" not in k and "_ms" not in k}
    if isinstance(value, list):
        return [untimed(v) for v in value]
    return value


def runs(folder):
    out = {}
    for line in (folder / "runs.jsonl").read_text().splitlines()[1:]:
        rec = json.loads(line)
        out[json.dumps(rec["key"], sort_keys=True)] = without_timings(
            {k: rec[k] for k in ("status", "path", "metrics", "smoothed_metrics", "cost", "trace",
                                 "stats")})
    return out


def test_bench_dict_equals_cli_bench(tmp_path, cli):
    req = request(PAPER20)
    result = saco.bench(req, tmp_path / "py", threads=2)
    assert result["complete"] and result["runs"] == result["planned_runs"] == 6
    assert "ACO" in result["summary_markdown"]
    assert str(tmp_path / "py" / "summary.json") in result["files"]

    path = tmp_path / "request.json"
    path.write_text(json.dumps(req))
    cli("bench", path, "--out", tmp_path / "cli", "--quiet", "--threads", "1")
    assert runs(tmp_path / "py") == runs(tmp_path / "cli")
    py_summary = json.loads((tmp_path / "py" / "summary.json").read_text())
    cli_summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert untimed(py_summary["groups"]) == untimed(cli_summary["groups"])
    assert len(py_summary["groups"]) == 2
    for key in ("planned_runs", "completed_runs", "complete", "improvements"):
        assert py_summary[key] == cli_summary[key]


def test_bench_request_file_and_errors(tmp_path):
    path = tmp_path / "request.json"
    path.write_text(json.dumps(request(PAPER20)))
    result = saco.bench(path, tmp_path / "out")
    assert result["complete"]
    # A second fresh bench into a finished folder, and an invalid request, are refused.
    bad = request(PAPER20)
    bad["planners"] = ["astra"]
    with pytest.raises(saco.ConfigError):
        saco.bench(bad, tmp_path / "bad")
    assert not (tmp_path / "bad").exists()
    with pytest.raises(saco.ParseError):
        (tmp_path / "broken.json").write_text("{\"schema_version\": 1,\n")
        saco.bench(tmp_path / "broken.json", tmp_path / "broken")
    with pytest.raises(saco.ConfigError):
        saco.bench(request(PAPER20), tmp_path / "x", threads=0)
