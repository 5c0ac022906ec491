"""threads does not change results; the GIL is released while a planner runs; Ctrl-C works."""

import os
import signal
import sys
import threading
import time

import pytest

import saco
from conftest import MAPS, connected_pair

# A colony run that would take minutes: stopped by its time budget (or by the test).
LONG = {"iterations": 10000000, "stagnation": 0}


@pytest.fixture(scope="module")
def room():
    return saco.load_map(MAPS / "movingai" / "room-32-32-4.map")


def far_pair(m):
    return connected_pair(m)


@pytest.mark.parametrize("planner", ["saco", "aco", "iaco", "saco-paper"])
def test_two_threads_equal_one(room, planner):
    m = room if planner == "saco" else saco.load_map(MAPS / "paper" / "paper30_recon.txt")
    start, goal = far_pair(m)
    one = m.plan(start, goal, planner=planner, seed=11, threads=1)
    two = m.plan(start, goal, planner=planner, seed=11, threads=2)
    assert two.status == one.status
    assert one.status == "solved" or planner != "saco"
    assert len(one.trace) > 1  # the colonies ran: the traces compare every iteration
    assert two.path.tolist() == one.path.tolist()
    assert two.metrics == one.metrics and two.trace == one.trace
    assert two.threads == 2


def test_gil_is_released_while_planning(room):
    start, goal = far_pair(room)
    counter = [0]
    started = threading.Event()
    stop = threading.Event()

    def count():
        started.set()
        while not stop.is_set():
            counter[0] += 1
            time.sleep(0)  # releases the GIL: lets the main thread take it back

    old = sys.getswitchinterval()
    # The main thread never hands the GIL over on its own: the counter can only move while the
    # planner runs if the planner released it.
    sys.setswitchinterval(1000.0)
    helper = threading.Thread(target=count)
    try:
        helper.start()
        started.wait()
        before = counter[0]
        r = room.plan(start, goal, planner="saco", params=LONG, time_budget=0.3)
        after = counter[0]
    finally:
        stop.set()
        sys.setswitchinterval(old)
        helper.join()
    assert r.stop_reason == "time_budget"
    assert after > before


def test_two_python_threads_plan_on_one_map_at_once(room):
    start, goal = far_pair(room)
    expected = room.plan(start, goal, planner="aco", seed=5).path.tolist()
    results = [None, None]

    def work(i):
        results[i] = room.plan(start, goal, planner="aco", seed=5).path.tolist()

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results == [expected, expected]


@pytest.mark.skipif(threading.current_thread() is not threading.main_thread(),
                    reason="signals reach the main thread only")
def test_ctrl_c_interrupts_a_plan(room):
    start, goal = far_pair(room)
    timer = threading.Timer(0.2, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            # The budget only guards the test: the interrupt comes long before it.
            room.plan(start, goal, planner="saco", params=LONG, time_budget=20.0)
    finally:
        timer.cancel()
    # The planner object went back to the map's pool and still works.
    assert room.plan(start, goal, planner="astar").status == "solved"
