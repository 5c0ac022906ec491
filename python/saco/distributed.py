"""Benches spread over a Dask cluster.

``saco.distributed.bench(request, out_dir, client)`` runs the runs of a bench request as Dask
tasks (a chunk of runs each) and writes the folder ``saco bench`` writes: header.json,
request.json, runs.jsonl, summary.{json,md,csv}, tables and pictures. Each run depends only on
its planner, parameters, map, problem and seed, so the per-run results and the summary equal a
local ``saco bench`` of the same request.

The driver (this process) owns the folder for the whole bench (the lock ``saco bench`` takes)
and is the only writer of its runs log: a run enters the log once, when the task that computed
it has finished, whole and flushed. A worker that dies loses only the runs it had not handed
back; the scheduler runs its tasks again elsewhere. A driver that dies leaves a folder that
``saco bench --resume DIR`` or ``bench(None, DIR, client, resume=True)`` continues.

Workers import ``saco`` (install it on every machine with scripts/install-python.sh) and open
the request's maps by the paths the driver resolved: run them where those paths hold the same
files (a shared or copied folder). See docs/python.md, "Experiments on a Dask cluster".
"""

import math
import os

from . import _saco

__all__ = ["bench"]


def _run_chunk(text, request_file, working_dir, indices):
    """On a worker: the runs log lines [(run index, line), ...] of the runs `indices`.

    The parsed request, with its maps loaded and inflated, stays cached in the worker process,
    so the tasks after the first pay nothing for set-up.
    """
    from saco import _saco as native  # the worker's own copy

    return native._run_runs(text, request_file, working_dir, list(indices))


def _default_chunk(pending, workers):
    # About four tasks per worker balance the load without paying a task per run.
    return max(1, min(64, math.ceil(pending / (4 * max(workers, 1)))))


def bench(request, out_dir, client=None, *, chunk_size=None, pictures=True, resume=False,
          on_progress=None):
    """Runs a bench request over the workers of a ``dask.distributed`` Client.

    request: a request file (path) or a dict, as ``saco.bench``; None with ``resume=True``
    continues the bench in out_dir. client: a ``distributed.Client`` (default: the current
    one). chunk_size: runs per task (default: about four tasks per worker, at most 64 runs a
    task). on_progress(done, planned) is called after each task's runs are logged.

    Returns ``saco.bench``'s dict (out_dir, runs, planned_runs, resumed_runs, complete, files,
    warning, summary_markdown) plus ``tasks``. Raises the saco errors ``saco.bench`` raises;
    a task that fails (a worker killed more often than the scheduler's allowed-failures, an
    error in a run) raises here after the runs finished so far are logged: resume then.
    """
    from distributed import as_completed, get_client

    if client is None:
        client = get_client()
    if chunk_size is not None and (isinstance(chunk_size, bool) or int(chunk_size) != chunk_size
                                   or chunk_size < 1):
        raise _saco.ConfigError(f"chunk_size must be an integer >= 1, not {chunk_size!r}")
    out_dir = os.fspath(out_dir)
    session = _saco._open_bench_session(request, out_dir, bool(resume))
    futures = []
    try:
        pending = list(session.pending)
        done = session.resumed
        if on_progress is not None:
            on_progress(done, session.planned)
        if pending:
            workers = len(client.scheduler_info().get("workers", {}))
            size = int(chunk_size) if chunk_size else _default_chunk(len(pending), workers)
            text, request_file, working_dir = (session.text, session.request_file,
                                               session.working_dir)
            # The request text goes with each task (not scattered: data held only by a worker
            # that dies is lost, a task's arguments are not).
            futures = [
                client.submit(_run_chunk, text, request_file, working_dir,
                              pending[i:i + size], pure=False)
                for i in range(0, len(pending), size)
            ]
            logged = set()
            log_path = os.path.join(out_dir, "runs.jsonl.part")
            with open(log_path, "a", encoding="utf-8") as log:
                for future in as_completed(futures):
                    lines = future.result()
                    for index, line in lines:
                        if index in logged:
                            continue
                        log.write(line + "\n")
                        logged.add(index)
                    log.flush()
                    os.fsync(log.fileno())
                    future.release()
                    done += len(lines)
                    if on_progress is not None:
                        on_progress(done, session.planned)
        result = session.finish(bool(pictures))
        result["tasks"] = len(futures)
        return result
    finally:
        # After an error: the tasks not yet run are not needed (one call; a released future
        # is not cancelled again).
        left = [f for f in futures if not f.done()]
        if left:
            client.cancel(left)
        session.close()
