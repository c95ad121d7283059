"""A long computation from Python can be interrupted (Ctrl-C): the
KeyboardInterrupt arrives within a fraction of a second, the Monte Carlo
samples stop at the next block, and the interpreter goes on working."""

import os
import signal
import threading
import time

import pytest

import hpopt
from conftest import ROOT

G = str(ROOT / "configs" / "five_link.toml")
T = str(ROOT / "configs" / "tolerances.toml")


def sigint_after(seconds):
    t = threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT))
    t.start()
    return t


def test_ctrl_c_interrupts_a_tolerance_run():
    # 10^6 samples take minutes; the interrupt comes after 0.3 s and must
    # be raised within 1.5 s of it (50 ms polls, one block of 8192 samples).
    sigint_after(0.3)
    t0 = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        hpopt.tolerance(G, T, samples=1_000_000, threads=1)
    assert time.perf_counter() - t0 < 1.8
    # The interpreter and the library work on.
    r = hpopt.tolerance(G, T, samples=50, threads=1)
    assert r.samples == 50


def test_ctrl_c_interrupts_a_shard():
    sigint_after(0.3)
    t0 = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        hpopt.tolerance(G, T, samples=1_000_000, threads=1, shard=(0, 2))
    assert time.perf_counter() - t0 < 1.8
