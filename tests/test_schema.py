"""The one result schema (vbi_exudyn.schema, issue 12 item 3) on a planar and a spatial run, and the
post-processing (bridge_metrics, vehicle_safety, comfort, run_grid) on a spatial run, every value
checked against the channels it comes from."""
import importlib.util
import math
import os
import warnings

import numpy as np
import pytest

import vbi_exudyn as vx
from vbi_exudyn import schema
from vbi_exudyn.engine.model import Modes
from vbi_exudyn.records import GroundMotion

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TT_PATH = os.path.join(ROOT, "models", "studies", "transverse_traffic.py")
HINGE_KEYS = {"rotation_ductility", "ductility", "residual_rotation", "yield_rotation", "dissipated_energy"}


def _load(path, name):
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


#: the spatial deck alone on axis supports with torsion forks (pinned at x = 0, rollers elsewhere)
CORE_SUPPORTS = (vx.pinned(), vx.roller(), vx.roller(), vx.roller())


def _tt():
    return _load(TT_PATH, "_schema_tt")


def _quick_3d(case="moving", duration=1.0):
    tt = _tt()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # vehicles entering after a short run's end
        return tt.build(**{**tt.PARAMETERS, **tt.QUICK, "case": case, "duration": duration})


@pytest.fixture(scope="module")
def run_3d():
    """The 3D reference viaduct (quick mesh) with 4 vehicles under the 3-component record, 1 s at 2 ms."""
    sc = _quick_3d()
    return sc, vx.simulate(sc)


@pytest.fixture(scope="module")
def run_2d():
    from vbi_exudyn.defaults import SEISMIC_PARAMETERS, SEISMIC_QUICK, seismic_scenario

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sc = seismic_scenario(**{**SEISMIC_PARAMETERS, **SEISMIC_QUICK, "duration": 0.3})
    return vx.simulate(sc)


def _check_names(res, dim):
    other = schema.SPATIAL if dim == schema.PLANAR else schema.PLANAR
    seen = set()
    for n in res.channels:
        if n.startswith("energy/"):
            continue
        p = schema.pattern_of(n)
        assert p is not None, f"{dim} channel {n} is not in vbi_exudyn.schema.CHANNELS"
        unit, dims, _ = schema.CHANNELS[p]
        assert res.units[n] == unit, (n, res.units[n], unit)
        assert dims != other, f"{n} is recorded by a {dim} run but the schema says {dims} only"
        seen.add(p)
    return seen


def test_planar_channels_and_meta_follow_the_schema(run_2d):
    """Every channel of the seismic default run (2D) is a schema pattern with the schema's unit;
    meta["hinges"] has the 2D keys."""
    seen = _check_names(run_2d, schema.PLANAR)
    assert {"pier/<p>/hinge/rotation", "bearing/<b>/shear_force", "vehicle/<v>/<w>/contact_force"} <= seen
    for d in run_2d.meta["hinges"].values():
        assert HINGE_KEYS <= set(d) and "transverse" not in d


def test_spatial_channels_and_meta_follow_the_schema(run_3d):
    """Every channel of the 3D run is a schema pattern with the schema's unit; the longitudinal-plane
    hinge carries the 2D names (channels and the top-level meta keys), the transverse one the
    spatial names; the hinge meta equals its channels; bearings meta in the 2D shape."""
    sc, res = run_3d
    seen = _check_names(res, schema.SPATIAL)
    for p in ("pier/<p>/hinge/rotation", "pier/<p>/hinge_transverse/moment", "bearing/<b>/shear_force",
              "bearing/<b>/shear_force_z", "deck/x=<x>/uy_rel", "vehicle/<v>/body/uz_rel",
              "vehicle/<v>/body/pitch_acc", "vehicle/<v>/<w>/wheel_uy"):
        assert p in seen, p
    assert not res.names("pier/*/hinge_x/*") and not res.names("pier/*/hinge_z/*")
    for line in sc.deck.supports:
        if line.pier is None:
            continue
        h = res.meta["hinges"][line.pier.name]
        assert HINGE_KEYS <= set(h) and HINGE_KEYS <= set(h["transverse"])
        for key, d, law in (("hinge", h, line.pier.hinge), ("hinge_transverse", h["transverse"], line.pier.hinge_transverse)):
            th = res[f"pier/{line.pier.name}/{key}/rotation"]
            # rotation ductility = max |theta| / theta_y of the law, from the recorded channel (every step)
            assert d["ductility"] == pytest.approx(np.abs(th).max() / law.theta_y, rel=1e-9)
            assert d["residual_rotation"] == res[f"pier/{line.pier.name}/{key}/plastic_rotation"][-1]
            assert d["dissipated_energy"] == pytest.approx(res[f"pier/{line.pier.name}/{key}/dissipated_energy"][-1], rel=1e-12)
    for b, d in res.meta["bearings"].items():
        assert d["displacement_max"] == pytest.approx(np.abs(res[f"bearing/{b}/ux_rel"]).max(), rel=1e-12)
        assert d["displacement_max_z"] == pytest.approx(np.abs(res[f"bearing/{b}/uz_rel"]).max(), rel=1e-12)
        assert d["unseated"] is False and d["time_unseated"] is None


def test_spatial_deck_relative_channels_are_relative_to_the_first_support_ground(run_3d):
    """deck/x=<x>/u*_rel = u* - ground/<first group>/u* (as 2D); exact (linear recorder rows)."""
    sc, res = run_3d
    g = sc.ground_groups[0]
    for n in res.names("deck/*/uy_rel"):
        base = n[: -len("/uy_rel")]
        for c in "xyz":
            np.testing.assert_allclose(res[f"{base}/u{c}_rel"], res[f"{base}/u{c}"] - res[f"ground/{g}/u{c}"],
                                       rtol=0, atol=1e-12)


def test_spatial_body_uz_is_absolute():
    """A truck still on the approach road (it enters the deck after the run) under transverse ground
    motion: the road under its wheels is the ground, so the absolute body uz minus uz_rel equals
    ground/<first>/uz (to 1e-9 of its peak; measured 0 to round-off), while uz itself follows the
    shaking (its peak over 10 % of the ground's)."""
    lib = _load(os.path.join(ROOT, "models", "vehicle_library_3d.py"), "_schema_lib3d")
    rv3 = _load(os.path.join(ROOT, "models", "reference_viaduct_3d.py"), "_schema_rv3")
    t = np.arange(0.0, 2.0, 0.005)
    acc = 2.0 * np.sin(2 * np.pi * 1.5 * t)
    rec = GroundMotion(acc=acc, dt=0.005, name="sine_z")
    veh = vx.VehiclePlacement(vehicle=lib.make_vehicle_3d("two_axle_truck", "t"), lane="L1", entry_time=5.0,
                                speed=vx.SpeedProfile.constant(10.0))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sc = vx.Scenario(deck=rv3.deck(elements_per_span=4, supports=CORE_SUPPORTS), vehicles=(veh,), duration=0.6,
                         dt=2e-3, excitation=vx.Excitation.uniform(transverse=rec))
    res = vx.simulate(sc)
    gz = res[f"ground/{sc.ground_groups[0]}/uz"]
    uz, uz_rel = res["vehicle/t/body/uz"], res["vehicle/t/body/uz_rel"]
    assert np.abs(gz).max() > 1e-3
    np.testing.assert_allclose(uz - uz_rel, gz, rtol=0, atol=1e-9 * np.abs(gz).max())
    assert np.abs(uz).max() > 0.1 * np.abs(gz).max()


def test_spatial_modes_are_the_planar_modes_dataclass():
    rv3 = _load(os.path.join(ROOT, "models", "reference_viaduct_3d.py"), "_schema_rv3m")
    m = vx.compile_scenario(vx.Scenario(deck=rv3.deck(elements_per_span=4, supports=CORE_SUPPORTS), duration=0.01,
                                        dt=0.005)).modes(4)
    assert isinstance(m, Modes) and len(m.frequencies) == 4 and len(m.kinds) == 4
    assert m.vectors.shape[1] == 4 and np.all(np.diff(m.frequencies) >= 0)
    assert m.of_kind(m.kinds[0])[0] == m.frequencies[0]


# ------------------------------------------------------------------ post-processing on a spatial run
def test_bridge_metrics_on_a_spatial_run(run_3d):
    """bridge_metrics (which raised KeyError on 3D results) gives every value from the channels."""
    from vbi_exudyn.study.metrics import bridge_metrics

    sc, res = run_3d
    H = 10.0
    m = bridge_metrics(res, pier_height=H)
    amax = lambda pat: max(float(np.abs(res[n]).max()) for n in res.names(pat))  # noqa: E731
    mus = []
    for p in ("P1", "P2"):
        h = res.meta["hinges"][p]
        assert m[f"ductility_{p}"] == h["ductility"] and m[f"ductility_transverse_{p}"] == h["transverse"]["ductility"]
        mus += [h["ductility"], h["transverse"]["ductility"]]
    assert m["max_ductility"] == max(mus)
    assert m["max_drift"] == pytest.approx(amax("pier/*/top/ux_rel") / H, rel=1e-12)
    assert m["max_drift_z"] == pytest.approx(amax("pier/*/top/uz_rel") / H, rel=1e-12)
    assert m["max_bearing_disp"] == pytest.approx(amax("bearing/*/ux_rel"), rel=1e-12)
    assert m["max_bearing_disp_z"] == pytest.approx(amax("bearing/*/uz_rel"), rel=1e-12)
    assert m["max_deck_uy"] == pytest.approx(amax("deck/*/uy_rel"), rel=1e-12)
    assert m["max_deck_uy_abs"] == pytest.approx(amax("deck/*/uy"), rel=1e-12)
    assert m["max_deck_torsion"] == pytest.approx(amax("deck/*/torsion"), rel=1e-12)
    cf = res.names("vehicle/*/axle*/contact_force")
    assert len(cf) == 16  # 4 vehicles x 2 axles x 2 wheels
    # an axle's contact force is L + R (the planar axle); the single wheel's minimum is spatial-only
    axle = [res[n] + res[n[:-len("L/contact_force")] + "R/contact_force"] for n in cf if n.endswith("L/contact_force")]
    assert m["min_contact_force"] == min(float(a.min()) for a in axle)
    assert m["min_wheel_contact_force"] == min(float(res[n].min()) for n in cf)
    assert m["unseated"] == 0.0 and all(math.isfinite(v) for v in m.values())


def test_vehicle_safety_and_comfort_on_a_spatial_run(run_3d):
    """vehicle_safety: roll, lateral displacement (uz_rel) and unloading ratios from the channels and
    the static wheel loads; comfort: all three body axes, the weighted r.m.s. of the transverse
    axis against an FFT weighting written here (ISO 2631-1 Annex A response on a zero-padded grid
    of its own; measured +9.5e-8, tolerance 1e-5; with only n zeros of padding it was -0.9 %)."""
    from vbi_exudyn.comfort import comfort, weighting_response
    from vbi_exudyn.vehicle_safety import vehicle_safety

    sc, res = run_3d
    s = vehicle_safety(res)
    swl = res.meta["static_wheel_loads"]
    assert set(s) == set(swl)
    for v, vs in s.items():
        assert vs.dimension == 3 and vs.max_roll == pytest.approx(np.abs(res[f"vehicle/{v}/body/roll"]).max(), rel=1e-12)
        assert vs.max_roll == pytest.approx(res.meta["vehicle_safety"][v]["max_abs_roll"], rel=1e-12)
        uz = res[f"vehicle/{v}/body/uz_rel"]
        assert vs.max_lateral_displacement == pytest.approx(np.abs(uz - uz[0]).max(), rel=1e-12)
        ratio = max(float(((swl[v][w] - res[f"vehicle/{v}/{w}/contact_force"]) / swl[v][w]).max()) for w in swl[v])
        assert vs.max_unloading_ratio == pytest.approx(ratio, rel=1e-12)
    c = comfort(res, vehicle="truck_L1")
    assert [a.axis for a in c.axes] == ["x", "y", "z"]
    az = next(a for a in c.axes if a.axis == "z")
    assert az.channel == "vehicle/truck_L1/body/az" and az.weighting == "Wd"
    a = res["vehicle/truck_L1/body/az"]
    dt = float(res.time[1] - res.time[0])
    n = len(a)
    nf = 2 ** int(np.ceil(np.log2(n + 30.0 / dt)))  # 30 s of zeros: the weighting's response has decayed
    f = np.fft.rfftfreq(nf, dt)
    aw = np.fft.irfft(np.fft.rfft(a, nf) * weighting_response(f, "Wd"), nf)[:n]
    rms = math.sqrt(np.trapezoid(aw**2, dx=dt) / (dt * (n - 1)))
    print(f"comfort rms_z {az.rms:.6e} vs {rms:.6e} ({az.rms / rms - 1:+.2e})")
    assert az.rms == pytest.approx(rms, rel=1e-5)


def build_run(params):
    """run_grid build for the test below (loaded by path in the worker): the study's build without
    the summary-only ``pier_height``."""
    p = dict(params)
    p.pop("pier_height")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return _tt().build(**p)


def test_run_grid_on_spatial_runs(tmp_path):
    """Two spatial runs through run_grid (local processes) with the default summary (bridge_metrics):
    the table equals bridge_metrics of the same scenario run here (bit-identical: deterministic),
    and the 2D-named default channels (pier/*/hinge/*) are stored for 3D runs too."""
    from vbi_exudyn.study import Run, run_grid
    from vbi_exudyn.study.core import ScriptFunction
    from vbi_exudyn.study.metrics import bridge_metrics
    from vbi_exudyn.study.store import StudyStore

    tt = _tt()
    base = {**tt.PARAMETERS, **tt.QUICK, "duration": 0.3, "pier_height": 10.0}
    runs = [Run(key=f"s{s}", params={**base, "case": "bridge_alone", "pga_scale": s}) for s in (0.5, 1.0)]
    table = run_grid(runs, ScriptFunction(os.path.abspath(__file__), "build_run", "_schema_test_build"),
                     vx.study.metrics.default_summarize, tmp_path, workers=2, progress=False)
    assert list(table["status"]) == ["ok", "ok"]
    res = vx.simulate(build_run(runs[1].params))
    direct = bridge_metrics(res, runs[1].params)
    row = table.set_index("key").loc["s1.0"]
    for k, v in direct.items():
        assert row[k] == pytest.approx(v, rel=1e-12, nan_ok=True), k
    assert table.set_index("key").loc["s0.5", "max_drift"] < row["max_drift"]
    rec = StudyStore(tmp_path).read_records()["s1.0"]
    assert rec["metrics"]["ductility_transverse_P1"] == direct["ductility_transverse_P1"]


def test_bridge_metrics_reads_each_hinge_direction_of_the_schema():
    """Hand-made meta in the schema's three hinge shapes: planar (top level only), spatial with both
    hinges, spatial pier with only a transverse law; max_ductility is the largest of all (exact)."""
    from vbi_exudyn.results import Results
    from vbi_exudyn.study.metrics import bridge_metrics

    t = np.linspace(0.0, 1.0, 11)
    meta = {"hinges": {"P1": {"ductility": 1.5},
                       "P2": {"ductility": 0.5, "transverse": {"ductility": 2.5}},
                       "P3": {"transverse": {"ductility": 0.7}, "resultant_ductility": 0.9}}}
    m = bridge_metrics(Results(time=t, channels={"pier/P1/top/ux_rel": 0.1 * t}, meta=meta), pier_height=10.0)
    assert m["ductility_P1"] == 1.5 and "ductility_transverse_P1" not in m
    assert m["ductility_P2"] == 0.5 and m["ductility_transverse_P2"] == 2.5
    assert "ductility_P3" not in m and m["ductility_transverse_P3"] == 0.7 and m["ductility_resultant_P3"] == 0.9
    assert m["max_ductility"] == 2.5 and m["max_drift"] == pytest.approx(0.01, rel=1e-12)
    assert "max_drift_z" not in m  # no spatial channels: no spatial metrics
