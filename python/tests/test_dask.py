"""A Monte Carlo tolerance analysis spread over a Dask cluster
(``dask.distributed.LocalCluster`` here; the same code on any cluster)
merges into the very result of one process, and the merge refuses shards
that were tampered with, mixed up or are missing."""

import dataclasses
import json

import numpy as np
import pytest
from dask.distributed import Client, LocalCluster

import hpopt
from conftest import ROOT

G = str(ROOT / "configs" / "five_link.toml")
T = str(ROOT / "configs" / "tolerances.toml")
N = 240  # samples: enough for every statistic, small enough for a 2-core CI machine


def test_shards_over_dask_merge_into_one_process(cli):
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, Client(cluster) as client:
        futures = [
            client.submit(hpopt.tolerance, G, T, samples=N, threads=1, shard=(k, 3), pure=False)
            for k in range(3)
        ]
        shards = client.gather(futures)
    assert [s.shard for s in shards] == [0, 1, 2]
    assert sorted(int(i) for s in shards for i in s.indices) == list(range(N))
    merged = hpopt.merge_tolerance(G, T, shards, samples=N)
    whole = hpopt.tolerance(G, T, samples=N)
    assert merged.to_dict() == whole.to_dict()
    # The envelopes too, the same f64s (NaN where a step has none).
    assert merged.envelopes.keys() == whole.envelopes.keys() and merged.envelopes
    for name, env in whole.envelopes.items():
        for col, v in env.items():
            np.testing.assert_array_equal(merged.envelopes[name][col], v, err_msg=f"{name} {col}")
    # ... and the CLI's summary of the same run.
    code, err, out = cli("tolerance", G, "--tolerances", T, "--samples", N)
    assert code == 0, err
    assert merged.to_dict() == json.loads((out / "summary.json").read_text())


@pytest.fixture(scope="module")
def shards():
    return [hpopt.tolerance(G, T, samples=N, threads=1, shard=(k, 3)) for k in range(3)]


def test_merge_in_any_order(shards):
    a = hpopt.merge_tolerance(G, T, shards, samples=N)
    b = hpopt.merge_tolerance(G, T, shards[::-1], samples=N)
    assert a.to_dict() == b.to_dict()


def tampered(s, **change):
    return dataclasses.replace(s, **change)


@pytest.mark.parametrize(
    "edit, words",
    [
        (lambda s: [s[0], s[1]], ["missing"]),
        (lambda s: [s[0], s[1], s[1], s[2]], ["shard 1"]),
        (
            lambda s: [tampered(s[0], records=np.where(np.arange(s[0].records.size).reshape(s[0].records.shape) == 0, 1e308, s[0].records)), s[1], s[2]],
            ["1e308", "run the shard again"],
        ),
        (lambda s: [tampered(s[0], indices=s[0].indices + 1), s[1], s[2]], ["belongs to shard"]),
        (lambda s: [tampered(s[0], fingerprint="0" * 16), s[1], s[2]], ["another run"]),
        (lambda s: [tampered(s[0], samples=N + 1), s[1], s[2]], ["another run"]),
        (lambda s: [], ["give the shard"]),
    ],
)
def test_merge_refuses_bad_shards(shards, edit, words):
    with pytest.raises(hpopt.InputError) as e:
        hpopt.merge_tolerance(G, T, edit(shards), samples=N)
    for w in words:
        assert w in str(e.value), (w, str(e.value))


def test_shard_arguments_are_checked():
    with pytest.raises(hpopt.InputError, match="shard 3 of 3"):
        hpopt.tolerance(G, T, samples=N, shard=(3, 3))
    with pytest.raises(hpopt.InputError, match="samples"):
        hpopt.tolerance(G, T, samples=1)
