"""A Monte Carlo tolerance analysis spread over a Dask cluster, merged
into the very result of one process.

With no argument it starts a LocalCluster on this machine; give a
scheduler address (tcp://host:8786) to use any Dask cluster whose workers
have hpopt installed and see the same files (paths are absolute here).

Run from the repository root:
    python examples/python/dask_tolerance.py [SCHEDULER] [SAMPLES] [SHARDS]
"""

import os
import sys
import time

from dask.distributed import Client, LocalCluster

import hpopt

def main():
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    geometry = os.path.join(root, "configs", "five_link.toml")
    tolerances = os.path.join(root, "configs", "tolerances.toml")
    scheduler = sys.argv[1] if len(sys.argv) > 1 and sys.argv[1] != "local" else None
    samples = int(sys.argv[2]) if len(sys.argv) > 2 else 2000
    shards = int(sys.argv[3]) if len(sys.argv) > 3 else 4

    cluster = None if scheduler else LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None)
    client = Client(scheduler or cluster)
    try:
        t0 = time.perf_counter()
        # One task per shard; each worker runs its shard's samples on one thread.
        futures = [
            client.submit(hpopt.tolerance, geometry, tolerances, samples=samples, threads=1, shard=(k, shards), pure=False)
            for k in range(shards)
        ]
        parts = client.gather(futures)
        merged = hpopt.merge_tolerance(geometry, tolerances, parts, samples=samples)
        print(f"{samples} samples in {shards} shards over Dask: {time.perf_counter() - t0:.2f} s")
    finally:
        client.close()
        if cluster is not None:
            cluster.close()

    whole = hpopt.tolerance(geometry, tolerances, samples=samples)
    assert merged.to_dict() == whole.to_dict(), "the merged shards differ from one process"
    for spec in merged.summary["specs"]:
        mc = spec["monte_carlo"]
        print(f"  {spec['metric']}: linear sigma {spec['linear_sigma']:.4g}, Monte Carlo sigma {mc['sigma']:.4g}, pass rate {spec['pass_rate']:.1%}")
    print("identical to one process: yes")


# Dask starts its workers as new processes that import this file: the
# cluster must be started only by the main one.
if __name__ == "__main__":
    main()
