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



def idle_within(seconds):
    """Whether this process goes idle (a 0.25 s window with under 0.05 s
    of CPU on all its threads) within `seconds`."""
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        c0 = time.process_time()
        time.sleep(0.25)
        if time.process_time() - c0 < 0.05:
            return True
    return False


def long_study(method="lbfgs"):
    # Twelve coordinates over a 2001-step sweep to a KKT tolerance of
    # 1e-12: about 12 s to the end on this machine.
    geo = hpopt.load(G)
    variables = [{"point": f"{p}.{a}", "bounds": [-10.0, 10.0]} for p in ("A1", "B1", "A5", "B5") for a in "xyz"]
    solver = {"method": method, "kkt_tolerance": 1e-12, "max_iterations": 100000}
    if method == "lbfgs":
        solver["max_outer_iterations"] = 100
    return hpopt.Study(geo, name="long", sweep={"travel": [-100.0, 100.0], "steps": 2001},
                       objective={"metric": "camber", "measure": "rms"}, variables=variables, solver=solver)


@pytest.mark.parametrize("method", ["lbfgs", "qp"])
def test_ctrl_c_stops_an_optimisation_and_nothing_runs_on(method):
    study = long_study(method)
    # The earlier tests' last blocks of samples end first.
    assert idle_within(5.0), "the process is busy before the test"
    sigint_after(0.3)
    t0 = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        hpopt.run(study)
    assert time.perf_counter() - t0 < 1.8
    # The solver's thread ends at its next iteration (one evaluation of
    # 2001 steps takes tens of ms), so the process goes idle at once; a
    # solve running on would keep a core busy for about 12 s.
    assert idle_within(1.5), "the optimisation runs on after the interrupt"
    # The interpreter and the library work on.
    assert hpopt.run(str(ROOT / "configs" / "a5_b5_relocation.toml")).to_dict()["status"] == "converged"
