"""Runs behave in a notebook: Ctrl-C stops them within a second with the partial result, they
release the GIL, two can run in two threads at once, and a progress callback follows them."""

from __future__ import annotations

import os
import signal
import threading
import time

import pytest

import trussplan

# Runs that take many seconds on this project's machines, so that a stop is the only way out; the
# time limit only keeps a broken stop from hanging the suite (it would fail the test).
LONG_PLAN = dict(cost="translation", method="astar", time_limit=20)


def long_structure() -> trussplan.Structure:
    return trussplan.Structure.hexagon(4)


def interrupt_after(seconds: float) -> dict:
    """Sends SIGINT to this process after `seconds`, as Ctrl-C in a terminal or a notebook's
    interrupt button does; records when."""
    sent = {}

    def send():
        sent["at"] = time.monotonic()
        os.kill(os.getpid(), signal.SIGINT)

    threading.Timer(seconds, send).start()
    return sent


def test_ctrl_c_stops_a_plan_within_a_second_with_the_partial_plan():
    structure = long_structure()
    sent = interrupt_after(1.0)
    with pytest.raises(KeyboardInterrupt) as raised:
        trussplan.plan(structure, **LONG_PLAN)
    latency = time.monotonic() - sent["at"]
    assert latency < 1.0, latency
    assert isinstance(raised.value, trussplan.Interrupted) and raised.value.exit_code == 22
    partial = raised.value.partial
    assert partial.status == "incomplete" and partial.data["lower_bound"] > 0
    print(f"interrupt latency {latency * 1000:.0f} ms")


def test_ctrl_c_stops_an_enumeration_with_the_layers_counted():
    sent = interrupt_after(0.5)
    with pytest.raises(trussplan.Interrupted) as raised:
        trussplan.enumerate(trussplan.Structure.parallelogram(6, 40), time_limit=20)
    assert time.monotonic() - sent["at"] < 1.0
    assert raised.value.partial.status == "interrupted"
    assert raised.value.partial.complete_sequences is None  # never a count it did not make


def test_runs_release_the_gil_and_report_progress(data):
    ticks = []
    running = threading.Event()

    def count():
        while running.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.001)

    seen = []
    running.set()
    counter = threading.Thread(target=count)
    counter.start()
    started = time.monotonic()
    try:
        # About 2 s on one thread: a run that must last over half a second on a fast machine too
        # (the 3x8 strip took 0.4 s on the project machine).
        trussplan.enumerate(trussplan.Structure.from_file(data / "nasa-102.json"), threads=1,
                            progress=lambda phase, done, total: seen.append((phase, done, total)))
    finally:
        elapsed = time.monotonic() - started
        running.clear()
        counter.join()
    # With the GIL held for the run the counter could not tick; released, it ticks about every
    # millisecond (the waiting thread takes the GIL back only to poll, ten or twenty times a
    # second).
    assert elapsed > 0.5 and len(ticks) > elapsed * 200, (elapsed, len(ticks))
    assert seen, "no progress reported"
    assert all(isinstance(phase, str) and phase for phase, _, _ in seen)
    assert all(0 <= done <= total or total == 0 for _, done, total in seen)
    assert len(seen) <= elapsed * 10 + 2  # throttled to ten a second


def test_two_plans_in_two_threads_at_once_are_the_sequential_plans(data):
    nasa = trussplan.Structure.from_file(data / "nasa-102.json")
    jobs = [dict(cost="rotation+2*translation"), dict(cost="1*rotation+1*translation")]
    sequential = [trussplan.plan(nasa, **job).to_json() for job in jobs]
    results = [None, None]
    spans = [None, None]

    def run(k):
        start = time.monotonic()
        results[k] = trussplan.plan(nasa, **jobs[k]).to_json()
        spans[k] = (start, time.monotonic())

    threads = [threading.Thread(target=run, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results == sequential
    (a0, a1), (b0, b1) = spans
    assert max(a0, b0) < min(a1, b1), "the two runs did not overlap"


def test_a_progress_callback_that_raises_stops_the_run():
    class Enough(Exception):
        pass

    def stop(phase, done, total):
        raise Enough(phase)

    started = time.monotonic()
    with pytest.raises(Enough):
        trussplan.enumerate(trussplan.Structure.parallelogram(6, 40), progress=stop, time_limit=20)
    assert time.monotonic() - started < 2.0
