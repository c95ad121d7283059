"""The Python package gives the command line's numbers: every shipped
config's sweep (and steering sweep and grid), sensitivities, optimisation
runs and tolerance analysis, compared with what ``hpopt`` itself writes.

CSV cells carry 9 decimals (``report::format``): a Python value matches
when it formats to the same characters (both sides round the exact binary
value correctly; negative zero is written as zero). summary.json numbers
are the shortest round-trip form, so they are compared as the same f64s.
"""

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

import hpopt
from conftest import ROOT

FSAE_FRONT = "configs/fsae_front.toml"

CONFIGS = sorted(p.relative_to(ROOT).as_posix() for p in (ROOT / "configs").glob("*.toml"))
FOREIGN = sorted(
    p.relative_to(ROOT).as_posix()
    for p in (ROOT / "configs" / "import").iterdir()
    if p.suffix in (".sub", ".json")
)


def fixed9(v: float) -> str:
    s = f"{v:.9f}"
    return "0.000000000" if s == "-0.000000000" else s


def same_cell(cell: str, v: float) -> bool:
    if cell == "":
        return math.isnan(v)
    if "e" in cell or "E" in cell:  # the link-length error: 3 significant decimals
        return float(cell) == float(f"{v:.3e}")
    return cell == fixed9(v)


def refused_alike(code: int, err: str, call) -> None:
    """What the CLI refused (exit 2), Python refuses with the same message."""
    assert code == 2, err
    with pytest.raises(hpopt.InputError) as e:
        call()
    assert err.strip() == f"error: {e.value}"


def compare_csv(path: Path, curves: dict):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    assert list(curves) == header, f"{path.name}: columns differ"
    for j, row in enumerate(body):
        for h, cell in zip(header, row):
            v = float(curves[h][j])
            assert same_cell(cell, v), f"{path.name} row {j} {h}: CLI {cell!r}, Python {v!r}"
    assert all(len(v) == len(body) for v in curves.values())


@pytest.mark.parametrize("config", CONFIGS + FOREIGN)
def test_sweep_matches_the_cli(cli, config):
    code, err, out = cli("sweep", config)
    if code != 0:
        return refused_alike(code, err, lambda: hpopt.load(config).sweep())
    geo = hpopt.load(config)
    compare_csv(out / "sweep.csv", geo.sweep())
    summary = json.loads((out / "summary.json").read_text())
    design = geo.sweep(travel=(-1.0, 1.0), steps=3)
    for d in summary["design"]:
        assert float(design[d["metric"]][1]) == d["value"], d["metric"]
    if (out / "steer.csv").exists():
        compare_csv(out / "steer.csv", geo.steer())
        compare_csv(out / "grid.csv", geo.grid())


ROLLED = ["configs/five_link.toml", "configs/double_wishbone.toml", "configs/macpherson.toml", "configs/fsae_front.toml"]


@pytest.mark.parametrize("config", ROLLED)
def test_roll_matches_the_cli(cli, config):
    code, err, out = cli("roll", config)
    assert code == 0, err
    compare_csv(out / "roll.csv", hpopt.load(config).roll())


@pytest.mark.parametrize("config", CONFIGS + FOREIGN)
def test_sensitivity_matches_the_cli(cli, config):
    code, err, out = cli("sensitivity", config)
    if code != 0:
        return refused_alike(code, err, lambda: hpopt.load(config).sensitivity())
    s = hpopt.load(config).sensitivity()
    with open(out / "sensitivity.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == s.values.size
    mi = {m: i for i, m in enumerate(s.metrics)}
    ki = {c: k for k, c in enumerate(s.coordinates)}
    travel = {f"{t:.6f}": j for j, t in enumerate(s.travel)}
    seen = 0
    cols = list(rows[0])
    for r in rows:
        t, m, c, v = (r[k] for k in cols)
        j = travel[t]
        x = float(s.values[j, mi[m], ki[c]])
        if v == "":
            assert math.isnan(x), (t, m, c)
        else:
            assert float(v) == float(f"{x:.9e}"), (t, m, c, v, x)
        seen += 1
    assert seen == s.values.size


STUDIES = [
    "configs/a5_b5_relocation.toml",
    "configs/min_camber.toml",
    "configs/dw_bump_steer.toml",
    "configs/macpherson_camber.toml",
    "configs/dw_min_camber.toml",
    "configs/packaging.toml",
    "configs/fsae_motion_ratio.toml",
    "configs/fsae_ackermann.toml",
    "configs/pareto.toml",
    "configs/robust_camber.toml",
]


@pytest.mark.parametrize("study", STUDIES)
def test_run_matches_the_cli(cli, study):
    code, err, out = cli("run", study)
    r = hpopt.run(study)
    assert r.exit_code == code, err
    assert r.to_dict() == json.loads((out / "summary.json").read_text())
    # The optimum's curves are the optimum geometry's sweep.
    again = r.candidate.sweep()
    for k in ("camber_deg", "toe_deg"):
        np.testing.assert_array_equal(again[k], r.candidate_curves[k])
    assert len(r.x) == len(r.variables) == len(r.x0)


def test_tolerance_matches_the_cli(cli):
    code, err, out = cli("tolerance", "configs/five_link.toml", "--tolerances", "configs/tolerances.toml", "--samples", "400")
    assert code == 0, err
    r = hpopt.tolerance("configs/five_link.toml", "configs/tolerances.toml", samples=400)
    assert r.to_dict() == json.loads((out / "summary.json").read_text())
    assert r.samples == 400
    # Every Monte Carlo curve's envelope is tolerance.csv's rows of it, cell for cell.
    with open(out / "tolerance.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert set(r.envelopes) == {"camber_deg", "toe_deg", "roll_centre_height_mm"}
    for name, env in r.envelopes.items():
        key = name.rsplit("_", 1)[0]
        mine = [row for row in rows if row["metric"] == key]
        finite = np.isfinite(env["nominal"])
        assert len(mine) == finite.sum() > 0, name
        for row, j in zip(mine, np.flatnonzero(finite)):
            assert row["travel_mm"] == f"{env['travel_mm'][j]:.6f}"
            for col in ("nominal", "linear_sigma", "mc_mean", "mc_sigma", "mc_q0.135", "mc_q99.865"):
                assert same_cell(row[col], env[col][j]), (name, col, j, row[col], env[col][j])
        assert env.to_pandas().shape == (len(env["travel_mm"]), 7)


@pytest.mark.parametrize("config", ["configs/hmmwv_kc.toml", "configs/fsae_kc.toml", "configs/macpherson_kc.toml",
                                    "configs/fsae_arb_kc.toml"])
def test_kc_matches_the_cli(cli, config):
    """``hpopt.kc`` is ``hpopt kc``: summary.json the same f64s, every test's
    columns kc.csv's rows cell for cell (9 decimals), the compliances by rig."""
    code, err, out = cli("kc", config)
    assert code == 0, err
    r = hpopt.kc(config)
    assert r.to_dict() == json.loads((out / "summary.json").read_text())
    with open(out / "kc.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    seen = 0
    for name, cols in r.tests.items():
        test, rig = name.split("/")
        mine = [row for row in rows if row["test"] == test and row["rig"] == rig]
        assert len(mine) == len(cols["toe_deg"]) > 0, name
        input_name = mine[0]["input"]
        for j, row in enumerate(mine):
            assert row["value"] == f"{cols[input_name][j]:.6f}", (name, j)
            for col in ("toe_deg", "camber_deg", "wheel_centre_x_mm", "wheel_centre_z_mm",
                        "kinematic_toe_deg", "kinematic_camber_deg"):
                assert same_cell(row[col], cols[col][j]), (name, col, j, row[col], cols[col][j])
            seen += 1
    assert seen == len(rows)
    c = r.compliances
    assert set(c) == {"wheel_free", "patch_held"}
    assert c["wheel_free"]["wheel_rate"] > 0 and c["patch_held"]["wheel_rate"] is None


def test_adjusted_is_the_cli_relocation(cli):
    """Geometry.adjusted re-places the corner as `hpopt relocate --adjust`
    writes it back: the same points, bit for bit, and the same design toe."""
    code, err, out = cli(
        "relocate", FSAE_FRONT, "--adjust", "pullrod=+2.0", "--adjust", "tie rod=-0.5"
    )
    assert code == 0, err
    written = hpopt.load(out / "relocated_geometry.toml")
    geo = hpopt.load(FSAE_FRONT).adjusted(lengths={"pullrod": 2.0, "tie rod": -0.5})
    assert geo.points == written.points
    s = json.loads((out / "summary.json").read_text())
    toe = next(m for m in s["metrics"] if m["name"] == "toe")["relocated"]
    assert abs(geo.sweep()["toe_deg"][30] - toe) < 1e-9
    # A shim of the upper arm's brackets, and refusals by name.
    shimmed = hpopt.load(FSAE_FRONT).adjusted(
        shims=[(["upper_front_chassis", "upper_rear_chassis"], (0, 1, 0), 1.5)]
    )
    assert shimmed.points["upper_front_chassis"][1] == 245.0 + 1.5
    with pytest.raises(hpopt.InputError, match="tie rdo"):
        geo.adjusted(lengths={"tie rdo": 1.0})
    with pytest.raises(hpopt.InputError, match="body"):
        geo.adjusted(shims=[(["upper_upright"], (0, 1, 0), 1.0)])
