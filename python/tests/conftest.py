"""Shared fixtures: the saco CLI of the same build (SACO_CLI, set by ctest), the source tree."""

import json
import os
import subprocess
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("SACO_SOURCE_DIR", Path(__file__).resolve().parents[2]))
MAPS = SOURCE_DIR / "data" / "maps"
PAPER20 = MAPS / "paper" / "paper20_recon.txt"


@pytest.fixture(scope="session")
def cli():
    """Runs the saco executable: cli(args...) -> CompletedProcess (text)."""
    exe = os.environ.get("SACO_CLI")
    if not exe:
        pytest.skip("SACO_CLI is not set (ctest sets it when the saco CLI is built)")

    def run(*args, check=True):
        p = subprocess.run([exe, *map(str, args)], capture_output=True, text=True, timeout=60)
        if check and p.returncode not in (0, 2):
            raise AssertionError(f"saco {' '.join(map(str, args))}: exit {p.returncode}: "
                                 f"{p.stderr}")
        return p

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    """cli_json(args...) -> the JSON document the CLI prints on stdout."""
    def run(*args):
        return json.loads(cli(*args).stdout)
    return run


def cli_error(cli, *args):
    """The message of the CLI's one 'error: ...' line for a command that fails."""
    p = cli(*args, check=False)
    assert p.returncode == 1, p
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), p.stderr
    return lines[0][len("error: "):]


def connected_pair(m):
    """A start and a goal far apart in one free region of Map m (A* connects them)."""
    import numpy as np
    free = np.argwhere(m.grid == 0)
    start = (int(free[0][1]), int(free[0][0]))
    for y, x in free[::-1]:
        if m.plan(start, (int(x), int(y)), planner="astar").status == "solved":
            return start, (int(x), int(y))
    raise AssertionError("no connected pair")


def without_timings(doc):
    """A result document without what varies from run to run (times), nor the size of the
    per-map tables a Map's first plan builds (a Map is warm; `saco plan` is not)."""
    doc = json.loads(json.dumps(doc))
    for key in list(doc.get("stats", {})):
        if key.endswith("_ms") or key == "precompute_bytes":
            del doc["stats"][key]
    return doc
