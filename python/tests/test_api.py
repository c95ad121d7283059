"""The Python API itself: geometries built and moved in code, derivatives
against finite differences, held-rack sweeps, pandas, and every refusal
naming the argument, the value and what would be valid."""

import csv
import math

import numpy as np
import pytest

import hpopt
from conftest import ROOT

FIVE = "configs/five_link.toml"
FSAE = "configs/fsae_front.toml"


def csv_points(path):
    """name -> (x, y, z) of a points CSV (its own unit column)."""
    rows = [r for r in csv.reader(open(ROOT / path)) if r and not r[0].startswith("#")]
    head = next(i for i, r in enumerate(rows) if r[:4] == ["name", "x", "y", "z"])
    return {r[0]: (float(r[1]), float(r[2]), float(r[3])) for r in rows[head + 1 :]}, rows[head + 1][4]


def test_from_points_is_the_importer(cli, tmp_path):
    # The same points through `hpopt import` (then loaded) and through
    # Geometry.from_points give the same geometry: the same sweep, bit for bit.
    src = "configs/import/double_wishbone.csv"
    out = tmp_path / "dw.toml"
    code, err, _ = cli("import", src, "--radius", "310", "--camber", "-0.5", "--toe", "0.1", out=out)
    assert code == 0, err
    pts, unit = csv_points(src)
    assert unit == "inch"
    geo = hpopt.Geometry.from_points(pts, frame="iso8855", unit="inch", radius=310, camber=-0.5, toe=0.1)
    assert geo.family == "double_wishbone" and geo.side == "left" and geo.frame == "iso8855"
    ref = hpopt.load(out)
    assert geo.points == ref.points
    a, b = geo.sweep(), ref.sweep()
    assert list(a) == list(b)
    for k in a:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)
    assert abs(a["camber_deg"][100] - (-0.5)) < 1e-9 and abs(a["toe_deg"][100] - 0.1) < 1e-9


def test_points_round_trip_and_with_points():
    geo = hpopt.load(FIVE)
    pts = geo.points
    assert pts["A5"] == (4313.0, -428.0, 1054.5)
    # Setting every point to where it is changes nothing.
    same = geo.with_points(pts)
    np.testing.assert_array_equal(same.sweep()["camber_deg"], geo.sweep()["camber_deg"])
    moved = geo.with_points({"A5.z": 1059.5, "B5": (4365.008, -715.386, 1060.326)})
    assert moved.points["A5"] == (4313.0, -428.0, 1059.5)
    assert moved.points["B5"] == (4365.008, -715.386, 1060.326)
    assert geo.points["A5"] == (4313.0, -428.0, 1054.5)  # a copy: the original is kept
    assert moved.points["A1"] == pts["A1"]
    c0, c1 = geo.sweep()["camber_deg"], moved.sweep()["camber_deg"]
    assert abs(c1[100] - c0[100]) < 1e-9  # static camber is kept
    assert np.max(np.abs(c1 - c0)) > 0.1  # the camber curve moved
    # A point may be a tuple, a list or an array, of floats or ints: the same geometry.
    b5 = (4365.008, -715.386, 1060.326)
    for given in (list(b5), np.array(b5), [4365.008, -715.386, 1060.326]):
        again = geo.with_points({"A5.z": 1059.5, "B5": given})
        np.testing.assert_array_equal(again.sweep()["camber_deg"], c1)
    ints = geo.with_points({"A5": [4313, -428, 1060]})
    assert ints.points["A5"] == (4313.0, -428.0, 1060.0)


@pytest.mark.parametrize("config", [FIVE, FSAE, "configs/macpherson.toml"])
def test_sensitivity_against_central_differences(config):
    # Every derivative of the chosen metrics, at every step, against
    # (m(c + h) - m(c - h)) / 2h of moved geometries. h = 1e-3 mm: the
    # truncation error is O(h^2 m''') and the rounding error O(eps m / h);
    # tolerance 2e-6 per mm (absolute) + 1e-5 relative.
    geo = hpopt.load(config)
    metrics = ["camber_deg", "toe_deg", "roll_centre_height_mm", "half_track_change_mm"]
    coords = geo.coordinates[::5]
    s = geo.sensitivity(metrics=metrics, coordinates=coords, travel=(-60, 60), steps=25)
    assert s.values.shape == (25, len(metrics), len(coords))
    np.testing.assert_array_equal(s.travel, np.linspace(-60, 60, 25))
    h = 1e-3
    for k, c in enumerate(coords):
        p, axis = c.rsplit(".", 1)
        v = geo.points[p]["xyz".index(axis)]
        up = geo.with_points({c: v + h}).sweep(travel=(-60, 60), steps=25, metrics=metrics)
        dn = geo.with_points({c: v - h}).sweep(travel=(-60, 60), steps=25, metrics=metrics)
        for i, m in enumerate(metrics):
            fd = (up[m] - dn[m]) / (2 * h)
            exact = s.of(m, c)
            np.testing.assert_allclose(exact, fd, rtol=1e-5, atol=2e-6, err_msg=f"{config} d{m}/d{c}")


def test_sensitivity_of_a5_b5_is_the_papers_lever():
    # camber RMS gradient w.r.t. A5.z and B5.z (the paper's relocation pair) is
    # non-zero and opposite in sign to a small move's effect on camber RMS.
    geo = hpopt.load(FIVE)
    s = geo.sensitivity(metrics=["camber_deg"], coordinates=["A5.z", "B5.z"])
    cam = geo.sweep(metrics=["camber_deg"])["camber_deg"]
    rms = lambda c: math.sqrt(float(np.mean(c**2)))
    grad = np.array([np.mean(cam * s.of("camber_deg", c)) / rms(cam) for c in ("A5.z", "B5.z")])
    assert np.all(np.abs(grad) > 1e-4)
    h = 1e-3
    for c, g in zip(("A5.z", "B5.z"), grad):
        p = c.split(".")[0]
        z = geo.points[p][2]
        f = lambda dz: rms(geo.with_points({c: z + dz}).sweep(metrics=["camber_deg"])["camber_deg"])
        assert abs((f(h) - f(-h)) / (2 * h) - g) < 1e-6 * max(1.0, abs(g))


def test_held_rack_sweep_is_the_grid_row():
    geo = hpopt.load(FSAE)
    g = geo.grid(rack=(-20, 20), rack_steps=5, travel=(-30, 30), steps=13)
    n = 13
    for i, r in enumerate([-20.0, -10.0, 0.0, 10.0, 20.0]):
        held = geo.sweep(travel=(-30, 30), steps=13, rack=r)
        row = slice(i * n, (i + 1) * n)
        np.testing.assert_array_equal(g["rack_mm"][row], r)
        for m in ("camber_deg", "toe_deg", "wheel_centre_z_mm"):
            # Two marches to the same pose: equal to the solver tolerance.
            np.testing.assert_allclose(held[m], g[m][row], rtol=0, atol=1e-9, err_msg=f"{m} at rack {r}")
    # Rack 0 is the plain bump sweep, exactly.
    np.testing.assert_array_equal(geo.sweep(rack=0.0)["toe_deg"], geo.sweep()["toe_deg"])


def test_to_pandas():
    pd = pytest.importorskip("pandas")
    df = hpopt.load(FIVE).sweep(metrics=["travel_mm", "camber_deg"]).to_pandas()
    assert list(df.columns) == ["travel_mm", "camber_deg"] and len(df) == 201
    assert df["travel_mm"].iloc[100] == 0.0


def test_metric_names_and_aliases():
    geo = hpopt.load(FIVE)
    assert "camber_deg" in geo.metrics and "travel_mm" in geo.metrics
    a = geo.sweep(metrics=["camber"])  # the key without its unit
    assert list(a) == ["camber_deg"]


@pytest.mark.parametrize(
    "call, words",
    [
        (lambda g: g.sweep(steps=1), ["sweep.steps", "1", "from 2 to"]),
        (lambda g: g.sweep(travel=(50, -50)), ["sweep.travel", "min < max"]),
        (lambda g: g.sweep(travel=(0, 1e308)), ["sweep.travel", "within"]),
        (lambda g: g.sweep(metrics=["nope"]), ["metrics", "nope", "valid:"]),
        (lambda g: g.sweep(metrics=[]), ["metrics", "empty"]),
        (lambda g: g.sweep(rack=5.0), ["rack", "has none"]),
        (lambda g: g.steer(), ["no [rack]"]),
        (lambda g: g.with_points({"Q9.z": 1.0}), ["with_points", "Q9"]),
        (lambda g: g.with_points({"A5": (1.0, 2.0)}), ["with_points", "A5", "(x, y, z)"]),
        (lambda g: g.with_points({"A5": [1.0, 2.0, float("inf")]}), ["with_points", "A5", "three finite numbers"]),
        (lambda g: g.with_points({"A5": "abc"}), ["with_points", "A5", "(x, y, z)"]),
        (lambda g: hpopt.Geometry.from_points({"XX": [0, 0, 0]}), ["cannot tell the layout", "give family: ", "five_link"]),
        (lambda g: hpopt.Geometry.from_points({"A1": [0, 0]}), ["from_points", "A1", "(x, y, z)"]),
        (lambda g: g.with_points({"A5.z": float("nan")}), ["with_points", "A5"]),
        (lambda g: g.with_points({"A5.z": 1e308}), ["with_points", "A5"]),
        (lambda g: g.sensitivity(coordinates=["A5.w"]), ["coordinates", "A5.w"]),
        (lambda g: g.roll(angle=(-30, 30)), ["angle", "±20"]),
        (lambda g: g.roll(steps=1), ["steps 1", "from 2"]),
    ],
)
def test_bad_arguments_are_refused_by_name(call, words):
    geo = hpopt.load(FIVE)
    with pytest.raises(hpopt.InputError) as e:
        call(geo)
    msg = str(e.value)
    for w in words:
        assert w in msg, (w, msg)


def test_unreachable_travel_is_a_solve_error():
    with pytest.raises(hpopt.SolveError) as e:
        hpopt.load(FIVE).sweep(travel=(-900, 900))
    assert "travel" in str(e.value)


def test_bad_files_are_refused_by_name(tmp_path):
    with pytest.raises(hpopt.InputError) as e:
        hpopt.load(tmp_path / "missing.toml")
    assert "missing.toml" in str(e.value)
    bad = tmp_path / "bad.toml"
    bad.write_text("[wheel]\nradius = -3\n")
    with pytest.raises(hpopt.InputError) as e:
        hpopt.load(bad)
    assert "bad.toml" in str(e.value)
    assert issubclass(hpopt.InputError, hpopt.HpoptError) and issubclass(hpopt.SolveError, hpopt.HpoptError)


def test_from_points_refusals():
    pts, _ = csv_points("configs/import/double_wishbone.csv")
    with pytest.raises(hpopt.InputError, match="radius"):
        hpopt.Geometry.from_points(pts, unit="inch")
    with pytest.raises(hpopt.InputError, match="frame"):
        hpopt.Geometry.from_points(pts, unit="inch", radius=310, frame="sae")
    with pytest.raises(hpopt.InputError, match="unit"):
        hpopt.Geometry.from_points(pts, unit="furlong", radius=310)
    bad = dict(pts, lca_outer=(float("inf"), 0.0, 0.0))
    with pytest.raises(hpopt.InputError, match="lca_outer"):
        hpopt.Geometry.from_points(bad, unit="inch", radius=310)
    twice = dict(pts, LCA_OUTER=pts["lca_outer"])
    with pytest.raises(hpopt.InputError, match="same point"):
        hpopt.Geometry.from_points(twice, unit="inch", radius=310)
    with pytest.raises(hpopt.InputError, match="cannot tell the layout"):
        hpopt.Geometry.from_points({"a": (0.0, 1.0, 2.0)}, radius=310)


@pytest.mark.parametrize("config", [FIVE, FSAE, "configs/macpherson.toml", "configs/semi_trailing.toml"])
def test_a_metric_is_the_same_whichever_others_are_asked(config):
    geo = hpopt.load(config)
    full = geo.sweep()
    for m in geo.metrics:
        np.testing.assert_array_equal(geo.sweep(metrics=[m])[m], full[m], err_msg=m)


def test_a_study_built_in_code_is_the_study_file():
    # configs/a5_b5_relocation.toml, table for table, in code.
    geo = hpopt.load(FIVE)
    study = hpopt.Study(
        geo,
        name="a5_b5_relocation",
        sweep={"travel": [-100.0, 100.0], "steps": 41},
        objective={"metric": "camber", "measure": "rms"},
        variables=[{"point": "A5.z", "bounds": [-5.0, 5.0]}, {"point": "B5.z", "bounds": np.array([-5.0, 5.0])}],
        solver={"method": "lbfgs"},
    )
    assert study.variables == ["A5.z", "B5.z"] and study.name == "a5_b5_relocation"
    np.testing.assert_array_equal(study.x0, [1054.5, 1065.326])
    assert study.geometry.travel == (-100.0, 100.0, 41)
    in_code = hpopt.run(study)
    from_file = hpopt.run("configs/a5_b5_relocation.toml")
    assert in_code.to_dict()["objective"] == from_file.to_dict()["objective"]
    assert in_code.to_dict()["variables"] == from_file.to_dict()["variables"]
    np.testing.assert_array_equal(in_code.x, from_file.x)
    loaded = hpopt.Study.load("configs/a5_b5_relocation.toml")
    assert loaded.variables == study.variables
    np.testing.assert_array_equal(hpopt.run(loaded).x, from_file.x)


@pytest.mark.parametrize(
    "tables, words",
    [
        (dict(objective={"metric": "camber", "measure": "rms"}, variables=[{"point": "Q9.z", "bounds": [-1, 1]}]), ["Q9"]),
        (dict(objective={"metric": "nope", "measure": "rms"}, variables=[{"point": "A5.z", "bounds": [-1, 1]}]), ["nope"]),
        (dict(objective={"metric": "camber", "measure": "rms", "extra": 1}, variables=[]), ["objective: unknown field `extra`"]),
        (dict(objective={"metric": "camber", "measure": "rms"}, variables=[{"point": "A5.z", "bounds": [-1, 1]}, {"pont": "B5.z", "bounds": [-1, 1]}]), ["variables[1]: unknown field `pont`"]),
        (dict(objective={"metric": "camber", "measure": "rms"}, variables=[{"point": "A5.z", "bounds": [1.0, float("nan")]}]), ["variables[0].bounds[1]", "finite"]),
        (dict(objective={"metric": "camber", "measure": "rms"}, variables=[{"point": "A5.z", "bounds": [5, -5]}]), ["bounds"]),
    ],
)
def test_a_bad_study_is_refused_by_name(tables, words):
    with pytest.raises(hpopt.InputError) as e:
        hpopt.Study(hpopt.load(FIVE), name="bad", **tables)
    for w in words:
        assert w in str(e.value), (w, str(e.value))


def test_run_refuses_what_is_not_a_study():
    with pytest.raises(hpopt.InputError, match="study file"):
        hpopt.run(FIVE)


GEOMETRIES = [c for c in sorted(p.relative_to(ROOT).as_posix() for p in (ROOT / "configs").glob("*.toml"))
              if c not in ("configs/bound_study.toml", "configs/hmmwv_kc.toml", "configs/hmmwv_kc_study.toml",
                           "configs/fsae_kc.toml", "configs/macpherson_kc.toml",
                           "configs/fsae_arb_kc.toml", "configs/hmmwv_lateral_toe.toml",
                           "configs/hmmwv_kc_bound_study.toml",
                           "configs/tolerances.toml")]


@pytest.mark.parametrize("config", GEOMETRIES)
def test_a_geometry_pickles_and_round_trips_its_file_bit_for_bit(config):
    import pickle

    geo = hpopt.load(config)
    back = pickle.loads(pickle.dumps(geo))
    text = hpopt.Geometry.from_toml(geo.to_toml())
    # A geometry with [axle] other pickles with its other corner; its TOML
    # is the one corner (as every file hpopt writes), whose axle is its
    # mirror image: the axle metrics differ.
    axle = "[axle]" in (ROOT / config).read_text()
    if axle:
        assert "[axle]" not in geo.to_toml()
        mirror = text.sweep()["roll_camber_deg_per_deg"]
        assert np.max(np.abs(mirror - geo.sweep()["roll_camber_deg_per_deg"])) > 1e-5
    for g in (back,) if axle else (back, text):
        assert g.points == geo.points and g.travel == geo.travel and g.family == geo.family
        a, b = geo.sweep(), g.sweep()
        assert list(a) == list(b)
        for k in a:
            np.testing.assert_array_equal(a[k], b[k], err_msg=f"{config} {k}")


def test_a_run_result_pickles():
    import pickle

    r = hpopt.run("configs/a5_b5_relocation.toml")
    back = pickle.loads(pickle.dumps(r))
    assert back.to_dict() == r.to_dict()
    np.testing.assert_array_equal(back.candidate.sweep()["camber_deg"], r.candidate.sweep()["camber_deg"])


def test_from_toml_refuses_bad_text():
    with pytest.raises(hpopt.InputError, match="mine.toml"):
        hpopt.Geometry.from_toml("[wheel]\nradius = 'x'\n", "mine.toml")


def test_kc_refuses_bad_input_by_name(tmp_path):
    # A geometry is not a K&C file; a K&C file whose corner load is negative.
    with pytest.raises(hpopt.InputError, match="not a K&C file"):
        hpopt.kc("configs/fsae_front.toml")
    bad = tmp_path / "bad_kc.toml"
    bad.write_text(f'geometry = "{ROOT / "configs" / "fsae_front.toml"}"\nname = "x"\n[kc]\ncorner_load = -5.0\n')
    with pytest.raises(hpopt.InputError, match=r"bad_kc\.toml.*kc\.corner_load|kc\.corner_load.*bad_kc\.toml"):
        hpopt.kc(bad)
