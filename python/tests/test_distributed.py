"""saco.distributed.bench on a LocalCluster of two worker processes: the runs and the summary of
`saco bench` for the same request, also when a worker is killed in the middle."""

import json
import logging
import os
import signal

import pytest

import saco
from conftest import MAPS, PAPER20
from test_bench import runs, untimed

distributed = pytest.importorskip("distributed")
import saco.distributed  # noqa: E402  (after the skip: needs dask.distributed)


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=":0", silence_logs=logging.ERROR)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def request(seeds):
    return {
        "schema_version": 1,
        "name": "dask-bench",
        "planners": ["astar", {"planner": "saco", "label": "SACO",
                               "params": {"ants": 10, "iterations": 30}},
                    {"planner": "aco", "params": {"ants": 8, "iterations": 20}}],
        "maps": [{"file": str(PAPER20), "label": "paper20",
                  "problems": [{"id": "diag", "start": [0, 0], "goal": [19, 19]}]},
                 {"file": str(MAPS / "paper" / "paper30_recon.txt"), "label": "paper30",
                  "problems": [{"id": "diag", "start": [0, 0], "goal": [29, 29]},
                               {"id": "mid", "start": [6, 5], "goal": [23, 24]}]}],
        "seeds": {"base": 1, "count": seeds},
        "smoothing": "prune",
        "outputs": {"pictures": False},
    }


def summary(folder):
    s = json.loads((folder / "summary.json").read_text())
    return untimed(s["groups"]), {k: s[k] for k in ("planned_runs", "completed_runs", "complete")}


def logged_keys(folder):
    lines = (folder / "runs.jsonl").read_text().splitlines()[1:]
    return [json.dumps(json.loads(line)["key"], sort_keys=True) for line in lines]


def local_bench(cli, req, folder, tmp_path):
    path = tmp_path / f"{folder.name}.request.json"
    path.write_text(json.dumps(req))
    cli("bench", path, "--out", folder, "--quiet", "--threads", "2")


def test_same_runs_and_summary_as_saco_bench(tmp_path, cli, client):
    req = request(seeds=4)
    result = saco.distributed.bench(req, tmp_path / "dask", client, chunk_size=5)
    assert result["complete"] and result["runs"] == result["planned_runs"] == 36
    assert result["tasks"] == 8
    for name in ("header.json", "request.json", "runs.jsonl", "summary.json", "summary.md",
                 "summary.csv"):
        assert (tmp_path / "dask" / name).is_file(), name
    assert not (tmp_path / "dask" / "runs.jsonl.part").exists()
    local_bench(cli, req, tmp_path / "local", tmp_path)
    assert runs(tmp_path / "dask") == runs(tmp_path / "local")
    assert summary(tmp_path / "dask") == summary(tmp_path / "local")
    assert sorted(logged_keys(tmp_path / "dask")) == sorted(logged_keys(tmp_path / "local"))
    # The folder is an ordinary bench folder: a resume finds every run done.
    again = saco.bench(None, tmp_path / "dask", resume=True)
    assert again["complete"] and again["resumed_runs"] == 36


def test_a_killed_worker_loses_no_run(tmp_path, cli, client):
    req = request(seeds=12)  # 108 runs, one a task
    pids = client.run(os.getpid)
    killed = []

    def kill_one(done, planned):
        # Once a few tasks are in, kill a worker that is running one.
        if done >= 6 and not killed:
            victim = sorted(pids.values())[0]
            os.kill(victim, signal.SIGKILL)
            killed.append(victim)

    result = saco.distributed.bench(req, tmp_path / "dask", client, chunk_size=1,
                                    on_progress=kill_one)
    assert killed, "the bench ended before a worker could be killed"
    assert result["complete"] and result["runs"] == 108
    keys = logged_keys(tmp_path / "dask")
    assert len(keys) == len(set(keys)) == 108  # each completed run logged exactly once
    local_bench(cli, req, tmp_path / "local", tmp_path)
    assert runs(tmp_path / "dask") == runs(tmp_path / "local")
    assert summary(tmp_path / "dask") == summary(tmp_path / "local")
    client.wait_for_workers(2, timeout=60)  # the nanny restarted it


def test_a_stopped_driver_is_resumed(tmp_path, client):
    req = request(seeds=2)

    class Stop(Exception):
        pass

    def stop_early(done, planned):
        if done >= 4:
            raise Stop()

    with pytest.raises(Stop):
        saco.distributed.bench(req, tmp_path / "dask", client, chunk_size=2,
                               on_progress=stop_early)
    assert (tmp_path / "dask" / "runs.jsonl.part").is_file()
    result = saco.distributed.bench(None, tmp_path / "dask", client, resume=True)
    assert result["complete"] and result["runs"] == 18
    assert 4 <= result["resumed_runs"] < 18
    keys = logged_keys(tmp_path / "dask")
    assert len(keys) == len(set(keys)) == 18


def test_folder_owned_and_errors(tmp_path, client):
    with pytest.raises(saco.ConfigError, match="chunk_size"):
        saco.distributed.bench(request(1), tmp_path / "x", client, chunk_size=0)
    bad = request(1)
    bad["planners"] = ["no-such-planner"]
    with pytest.raises(saco.ConfigError, match="no-such-planner"):
        saco.distributed.bench(bad, tmp_path / "y", client)
    assert not (tmp_path / "y" / "runs.jsonl.part").exists()


def plan_on_worker(m, start, goal, planner, params, seed):
    """A custom query on a worker: a Map sent as an argument (pickled), its result as a dict."""
    r = m.plan(start, goal, planner=planner, params=params, seed=seed)
    return os.getpid(), r.to_dict()


def test_a_map_sent_to_workers_plans_there_as_here(tmp_path, client):
    # The map's file exists only on the driver's side: the workers get the prepared map.
    local = tmp_path / "paper30.txt"
    local.write_bytes((MAPS / "paper" / "paper30_recon.txt").read_bytes())
    m = saco.load_map(local)
    local.unlink()
    queries = [((0, 0), (29, 29), "astar", None, 1),
               ((0, 0), (29, 29), "saco", {"ants": 8, "iterations": 10}, 5),
               ((6, 5), (23, 24), "iaco", {"ants": 6, "iterations": 8}, 2)]
    futures = [client.submit(plan_on_worker, m, *q, pure=False) for q in queries]
    worker_pids = set(client.run(os.getpid).values())
    for q, future in zip(queries, futures):
        pid, doc = future.result()
        assert pid in worker_pids and pid != os.getpid()
        here = m.plan(q[0], q[1], planner=q[2], params=q[3], seed=q[4]).to_dict()
        assert untimed_plan(doc) == untimed_plan(here)


def untimed_plan(doc):
    doc["stats"] = {k: v for k, v in doc["stats"].items() if not k.endswith("_ms")}
    return doc
