"""hpopt: suspension hard-point optimisation from Python.

The same engine as the ``hpopt`` command line (a Rust library, bound with
PyO3), so every number is the CLI's: exact kinematics of five-link,
double-wishbone, MacPherson and trailing-arm corners, the ISO 8855 metric
catalogue, exact sensitivities, optimisation and tolerance analysis.

Conventions (hpopt's, everywhere): mm, N, degrees; travel positive in
bump; camber positive top-out; toe positive toe-in; frames ``iso8855`` (x
forward, y left, z up) and ``adams`` (x rearward, y right, z up); every
value in the geometry's own frame.

>>> import hpopt
>>> geo = hpopt.load("configs/five_link.toml")
>>> curves = geo.sweep()
>>> float(curves["camber_deg"][100])  # at travel 0           # doctest: +SKIP
-1.4307...
"""

from __future__ import annotations

import os
from typing import Iterable, Optional, Sequence, Tuple, Union

from . import results
from ._hpopt import Geometry, HpoptError, InputError, SolveError, Study, version
from .results import Curves, KcResult, RunResult, Sensitivity, ToleranceResult, ToleranceShard
from . import _hpopt

__all__ = [
    "Geometry",
    "Study",
    "HpoptError",
    "InputError",
    "SolveError",
    "Curves",
    "Sensitivity",
    "RunResult",
    "ToleranceResult",
    "ToleranceShard",
    "KcResult",
    "load",
    "kc",
    "run",
    "tolerance",
    "merge_tolerance",
    "version",
]

PathLike = Union[str, "os.PathLike[str]"]


def load(path: PathLike) -> Geometry:
    """Reads a geometry from any file hpopt reads: an hpopt geometry or
    study TOML (a study gives its geometry), Adams/Car ``.sub``/``.tpl``,
    Chrono JSON or CSV hard points. Raises ``InputError`` naming the file,
    key and value when it is not valid."""
    return Geometry.load(os.fspath(path))


def run(study: Union[PathLike, Study]) -> RunResult:
    """Runs a study's optimisation (``hpopt run``): a study file's path or
    a ``Study`` built in code. ``to_dict()`` of the result is the CLI's
    ``summary.json``. Ctrl-C interrupts it."""
    d = _hpopt.run(study if isinstance(study, Study) else os.fspath(study))
    return RunResult(
        summary=results._summary(d["summary"]),
        exit_code=d["exit_code"],
        label=d["label"],
        baseline=d["baseline"],
        candidate=d["candidate"],
        variables=list(d["variables"]),
        x0=d["x0"],
        x=d["x"],
        baseline_curves=d["baseline_curves"],
        candidate_curves=d["candidate_curves"],
    )


def tolerance(
    geometry: PathLike,
    tolerances: PathLike,
    samples: Optional[int] = None,
    threads: int = 0,
    shard: Optional[Tuple[int, int]] = None,
) -> Union[ToleranceResult, ToleranceShard]:
    """Linear and Monte Carlo tolerance analysis (``hpopt tolerance``).

    ``samples`` replaces the file's sample count; ``threads`` = 0 uses every
    core. With ``shard=(k, n)`` (k from 0) only that shard's samples run and
    a ``ToleranceShard`` is returned: run the n shards anywhere (a Dask
    cluster, Slurm) and ``merge_tolerance`` them into the very result of
    one process."""
    g, t = os.fspath(geometry), os.fspath(tolerances)
    if shard is None:
        text, envelopes = _hpopt.tolerance(g, t, samples, threads)
        return ToleranceResult(results._summary(text), results._envelopes(envelopes))
    k, n = shard
    parts = _hpopt.tolerance_shard(g, t, int(k), int(n), samples, threads)
    return ToleranceShard(*parts)


def kc(path: PathLike) -> KcResult:
    """Kinematics and compliance of a K&C file (``hpopt kc``): the corner on
    its bushings, spring and tyre under the rig's loads, both rig
    conditions (wheel free, patch held), the compliances at the loaded
    design and their exact derivatives. Raises ``InputError`` naming the
    file, key and value for bad input, ``SolveError`` for a load the
    corner cannot stand."""
    text, tests = _hpopt.kc(os.fspath(path))
    return KcResult(results._summary(text), {k: Curves(v) for k, v in tests.items()})


def merge_tolerance(
    geometry: PathLike,
    tolerances: PathLike,
    shards: Iterable[ToleranceShard],
    samples: Optional[int] = None,
) -> ToleranceResult:
    """Merges tolerance shards into the result of one process, checked as
    ``hpopt merge`` checks shard folders: the same input files (as they are
    now), every sample once and in its own shard, every value finite."""
    parts = [s._parts() for s in shards]
    text, envelopes = _hpopt.merge_tolerance(os.fspath(geometry), os.fspath(tolerances), parts, samples)
    return ToleranceResult(results._summary(text), results._envelopes(envelopes))
