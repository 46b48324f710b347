"""Ctrl-C and exceptions from the progress callback stop a run between conditions, with the
cache consistent: every entry whole, and a re-run gives the same report."""

from __future__ import annotations

import os
import signal
import threading
import time

import pytest

import axlelife
from conftest import mask_json_timing


def cache_entries(d):
    names = sorted(p.name for p in d.iterdir())
    for n in names:
        assert n.endswith(".json"), f"stray file {n} in the cache"
        assert (d / n).read_bytes().startswith(b"axlelife-condition v1 sha256=")
    return names


def test_exception_in_the_callback_stops_the_run(tmp_path, small_route, py_report):
    report, _ = py_report
    cache = tmp_path / "cache"
    calls = []

    def stop(done, total, fraction):
        calls.append((done, total, fraction))
        if fraction > 0:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        axlelife.run(small_route, cache_dir=cache, threads=1, progress=stop)
    total = calls[0][1]
    kept = cache_entries(cache)
    assert len(kept) < total, "the run should have stopped before the last condition"
    again = axlelife.run(small_route, cache_dir=cache, threads=1, progress=False)
    assert again.headline["from_cache"] == len(kept)
    assert mask_json_timing(again.json_text()) == mask_json_timing(report.json_text())


def test_sigint_raises_keyboard_interrupt(tmp_path, small_route, py_report):
    report, _ = py_report
    cache = tmp_path / "cache"
    sent = []

    def ctrl_c(done, total, fraction):
        # Ctrl-C as the terminal sends it, once the run is under way (the handler runs later,
        # when the native call checks for signals).
        if not sent:
            sent.append(total)
            os.kill(os.getpid(), signal.SIGINT)

    # Python's Ctrl-C handler, whatever this process inherited: a shell starts background jobs
    # with SIGINT ignored, and Python then installs no handler, so the signal would be lost.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        with pytest.raises(KeyboardInterrupt):
            axlelife.run(small_route, cache_dir=cache, threads=1, progress=ctrl_c)
    finally:
        signal.signal(signal.SIGINT, previous)
    kept = cache_entries(cache)
    assert len(kept) < sent[0], "the run should have stopped before the last condition"
    again = axlelife.run(small_route, cache_dir=cache, progress=False)
    assert again.headline["from_cache"] == len(kept)
    assert mask_json_timing(again.json_text()) == mask_json_timing(report.json_text())


def test_the_gil_is_released_during_a_run(tmp_path, small_route):
    ticks = 0
    done = threading.Event()

    def count():
        nonlocal ticks
        while not done.is_set():
            ticks += 1
            time.sleep(0.01)

    t = threading.Thread(target=count)
    t.start()
    start = time.monotonic()
    try:
        axlelife.run(small_route, cache_dir=tmp_path / "cache", threads=1, progress=False)
    finally:
        done.set()
        t.join()
    elapsed = time.monotonic() - start
    # A thread holding the GIL for the whole run would leave the counter near 0.
    assert ticks > 0.3 * elapsed / 0.01, (ticks, elapsed)
