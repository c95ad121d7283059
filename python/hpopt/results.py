"""Typed results of hpopt's analyses: numpy fields, ``to_dict()`` giving
the same JSON as the command line's ``summary.json``.

Units are hpopt's everywhere: mm, N, degrees; travel positive in bump,
camber positive top-out, toe positive toe-in; every value in the
geometry's own frame (``iso8855`` or ``adams``).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional

import numpy as np

__all__ = [
    "Curves",
    "Sensitivity",
    "RunResult",
    "ToleranceResult",
    "ToleranceShard",
    "KcResult",
]


class Curves(dict):
    """Curves over a sweep: catalogue name (``travel_mm``, ``camber_deg``,
    ...) -> 1-D ``numpy.ndarray``, one value per step (NaN where a value is
    undefined by definition, e.g. an instant centre at infinity)."""

    def to_pandas(self):
        """The curves as a ``pandas.DataFrame`` (needs pandas)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Curves.to_pandas needs pandas: pip install pandas") from e
        return pd.DataFrame({k: np.asarray(v) for k, v in self.items()})

    def __repr__(self) -> str:
        n = len(next(iter(self.values()))) if self else 0
        return f"Curves({len(self)} curves x {n} steps: {', '.join(list(self)[:6])}{', ...' if len(self) > 6 else ''})"


@dataclass(frozen=True)
class Sensitivity:
    """Exact derivatives of metrics over a bump sweep with respect to
    hard-point coordinates: ``values[j, i, k]`` is d(metric i)/d(coordinate
    k) at step j, in the metric's unit per mm."""

    values: np.ndarray
    travel: np.ndarray
    metrics: List[str]
    coordinates: List[str]

    def of(self, metric: str, coordinate: str) -> np.ndarray:
        """The derivative curve of one metric (catalogue name) to one
        coordinate (``NAME.axis``), one value per step."""
        try:
            i = self.metrics.index(metric)
        except ValueError:
            raise KeyError(f"metric {metric!r} not computed; computed: {', '.join(self.metrics)}") from None
        try:
            k = self.coordinates.index(coordinate)
        except ValueError:
            raise KeyError(
                f"coordinate {coordinate!r} not computed; computed: {', '.join(self.coordinates)}"
            ) from None
        return self.values[:, i, k]

    def to_dict(self) -> Dict[str, Any]:
        return {
            "travel_mm": self.travel.tolist(),
            "metrics": list(self.metrics),
            "coordinates": list(self.coordinates),
            "values": self.values.tolist(),
        }


@dataclass(frozen=True)
class RunResult:
    """An optimisation (or relocation) run of a study, as ``hpopt run``
    writes it: ``summary`` is its ``summary.json``."""

    summary: Dict[str, Any]
    exit_code: int
    label: str
    baseline: Any
    candidate: Any
    variables: List[str]
    x0: np.ndarray
    x: np.ndarray
    baseline_curves: Curves
    candidate_curves: Curves

    @property
    def objective(self) -> Dict[str, Any]:
        """The objective's baseline and optimum values (from the summary)."""
        return self.summary["objective"]

    def to_dict(self) -> Dict[str, Any]:
        """The same JSON as the CLI's ``summary.json``."""
        return self.summary


@dataclass(frozen=True)
class ToleranceResult:
    """A tolerance analysis (linear and Monte Carlo), as ``hpopt
    tolerance`` writes it: ``summary`` is its ``summary.json``;
    ``envelopes`` holds, for each Monte Carlo curve by catalogue name
    (``camber_deg``, …), the columns of its ``tolerance.csv`` as arrays
    over the sweep's steps: ``travel_mm``, ``nominal``, ``linear_sigma``,
    ``mc_mean``, ``mc_sigma``, ``mc_q0.135``, ``mc_q99.865`` (the same
    numbers unrounded; NaN where a step has no value)."""

    summary: Dict[str, Any]
    envelopes: Dict[str, Curves] = field(default_factory=dict, repr=False)

    @property
    def pass_rate(self) -> float:
        return self.summary["pass_rate"]

    @property
    def samples(self) -> int:
        return self.summary["samples"]

    def to_dict(self) -> Dict[str, Any]:
        """The same JSON as the CLI's ``summary.json``."""
        return self.summary


@dataclass(frozen=True)
class ToleranceShard:
    """One shard's Monte Carlo samples (``hpopt tolerance --shard K/N``, K
    from 0): plain data, so it pickles to and from any worker (Dask,
    multiprocessing). ``hpopt.merge_tolerance`` checks and merges shards."""

    shard: int
    shards: int
    fingerprint: str
    samples: int
    seed: int
    record_len: int
    indices: np.ndarray
    records: np.ndarray = field(repr=False)

    def _parts(self):
        return (
            self.shard,
            self.shards,
            self.fingerprint,
            self.samples,
            self.seed,
            self.record_len,
            [int(i) for i in self.indices],
            [list(map(float, r)) for r in self.records],
        )


def _envelopes(raw) -> Dict[str, Curves]:
    return {name: Curves(cols) for name, cols in raw.items()}


def _summary(text: str) -> Dict[str, Any]:
    return json.loads(text)


def _plain(v):
    """JSON for numpy scalars and arrays given as study tables."""
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, np.generic):
        return v.item()
    raise TypeError(f"{v!r} ({type(v).__name__}) is not a number, string, list or dict")


def _non_finite(v, key):
    """The key path of the first non-finite number in `v`, if any."""
    if isinstance(v, (float, np.floating)) and not np.isfinite(v):
        return key
    if isinstance(v, dict):
        for k, x in v.items():
            found = _non_finite(x, f"{key}.{k}" if key else str(k))
            if found:
                return found
    if isinstance(v, (list, tuple, np.ndarray)):
        for i, x in enumerate(v):
            found = _non_finite(x, f"{key}[{i}]")
            if found:
                return found
    return None


def _json(tables) -> str:
    """The study tables as JSON for the extension (numbers as Python
    writes them: the shortest form that reads back as the same f64)."""
    bad = _non_finite(tables, "")
    if bad:
        from ._hpopt import InputError

        raise InputError(f"Study: {bad}: not a finite number; expected a finite value")
    return json.dumps(tables, default=_plain, allow_nan=False)


@dataclass(frozen=True)
class KcResult:
    """A K&C sequence (``hpopt kc``), as the command writes it: ``summary``
    is its ``summary.json``; ``tests`` holds each test by ``"test/rig"``
    (``"vertical/wheel_free"``, ``"lateral/patch_held"``, …) as the
    columns of its ``kc.csv`` rows, unrounded: the input (``travel_mm``,
    ``lateral_force_n``, ``braking_force_n``, ``traction_force_n``,
    ``aligning_torque_nm``, ``rack_mm``), ``toe_deg``, ``camber_deg``,
    ``wheel_centre_x_mm`` … ``_z_mm``, ``spring_force_n``,
    ``stop_force_n``, ``vertical_force_n``, ``kinematic_toe_deg`` and
    ``kinematic_camber_deg`` (NaN but in the vertical and steer tests).
    Signs ISO 8855: toe + toe-in, camber + top outboard."""

    summary: Dict[str, Any]
    tests: Dict[str, Curves] = field(default_factory=dict, repr=False)

    @property
    def compliances(self) -> Dict[str, Dict[str, Any]]:
        """The K&C outputs at the loaded design by rig (``wheel_free``,
        ``patch_held``): ``lateral_toe`` (deg/kN), ``wheel_rate`` (N/mm), …
        as ``summary.json`` has them; ``None`` where the rig or rigid joints
        hold the motion."""
        return {c["rig"]: c for c in self.summary["compliances"]}

    def to_dict(self) -> Dict[str, Any]:
        """The same JSON as the CLI's ``summary.json``."""
        return self.summary
