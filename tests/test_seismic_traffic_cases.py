"""Cases: added mass built a second way, determinism, energy balance, quick study end to end."""
import math

import numpy as np
import pytest

import vbi_exudyn as vx
from vbi_exudyn.seismic_traffic import cases as C
from vbi_exudyn.seismic_traffic import comparison

CFG = C.CaseConfig(elements_per_span=4, duration=3.0, dt=1e-3, max_per_lane=2)


@pytest.fixture(scope="module")
def rec():
    return C.record_suite("quick")[0][1]


def test_added_mass_equals_stiff_sprung_masses(rec):
    """The same lumped masses as very stiff (60 Hz) bilateral sprung masses at the same nodes."""
    sc = C.build_case("added_mass", record=rec, cfg=CFG)
    assert len(sc.point_masses) >= 8
    w = 2 * math.pi * 60.0
    veh = tuple(vx.VehiclePlacement(vehicle=vx.sprung_mass(name=pm.name, mass=pm.mass, k=pm.mass * w * w,
                                                          k_longitudinal=pm.mass * w * w), position=pm.x)
                for pm in sc.point_masses)
    sc2 = sc.replace(point_masses=(), vehicles=veh, contact="bilateral", name="sprung")
    a, b = vx.simulate(sc), vx.simulate(sc2)
    for ch in ("pier/P1/top/ux_rel", "pier/P2/top/ux_rel", "bearing/A1/ux_rel"):
        pa, pb = np.max(np.abs(a[ch])), np.max(np.abs(b[ch]))
        assert abs(pb / pa - 1) < 0.01, (ch, pa, pb)
    # total added mass: the vehicles' total mass
    st = C.traffic_for("parked", CFG)
    assert sum(pm.mass for pm in sc.point_masses) == pytest.approx(sum(t.placement.vehicle.total_mass for t in st),
                                                                  rel=1e-9)


def test_running_a_case_twice_gives_identical_numbers(rec):
    cfg = C.CaseConfig(elements_per_span=4, duration=1.0, dt=2e-3, max_per_lane=2)
    a = vx.simulate(C.build_case("moving", record=rec, cfg=cfg))
    b = vx.simulate(C.build_case("moving", record=rec, cfg=cfg))
    assert a.channels.keys() == b.channels.keys()
    for k in a.channels:
        np.testing.assert_array_equal(a[k], b[k])
    assert comparison.metrics(a) == comparison.metrics(b)


def test_energy_balance_bridge_on_elastomeric_bearings(rec):
    """Stiff single-span deck on two elastomeric bearings (SDOF in x): input = kinetic + strain +
    bearing damping within 2 % of the input energy over the whole record."""
    kx, cx, Lsp, m = 2.0e7, 4.0e5, 30.0, 12000.0
    deck = vx.DeckSpec(spans=(Lsp,), EI=2e13, EA=1e14, mass_per_length=m, elements_per_span=2, damping_ratio=0.0,
                       supports=(vx.elastomeric_bearing(kx=kx, cx=cx, name="A1"),
                                 vx.elastomeric_bearing(kx=kx, cx=cx, name="A2")))
    gm = C.prepare_record(rec, 4.0)
    sc = vx.Scenario(deck=deck, duration=4.0, dt=1e-3, excitation=vx.Excitation.uniform(longitudinal=gm),
                     outputs=vx.OutputSpec(deck_points=(15.0,)))
    r = vx.simulate(sc)
    t = r.time
    u = r["bearing/A1/ux_rel"]
    v = np.gradient(u, t)
    Mtot = m * Lsp
    ag = gm.at(t).acc
    E_in = -np.concatenate([[0.0], np.cumsum(0.5 * (Mtot * ag[1:] * v[1:] + Mtot * ag[:-1] * v[:-1]) * np.diff(t))])
    E_k = 0.5 * Mtot * v ** 2
    E_s = 0.5 * 2 * kx * (u - u[0]) ** 2
    E_d = np.concatenate([[0.0], np.cumsum(0.5 * 2 * cx * (v[1:] ** 2 + v[:-1] ** 2) * np.diff(t))])
    resid = E_in - (E_k + E_s + E_d)
    assert np.max(np.abs(resid)) < 0.02 * np.max(np.abs(E_in)), np.max(np.abs(resid)) / np.max(np.abs(E_in))


def test_quick_study_writes_report(tmp_path):
    from vbi_exudyn.seismic_traffic import load_model
    import importlib.util
    from vbi_exudyn.seismic_traffic import MODELS_DIR

    spec = importlib.util.spec_from_file_location("tvba", MODELS_DIR / "studies" / "traffic_vs_bridge_alone.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    df = mod.run_study(tmp_path, quick=True)
    assert set(df["case"]) == set(C.CASES) and len(df) == 4
    txt = (tmp_path / "report.md").read_text()
    assert "Ratios to the bridge-alone case" in txt and "in-phase" in txt or "out-of-phase" in txt
    for png in ("pier_top_ux_jra_L2_short.png", "hinge_hysteresis_jra_L2_short.png", "bearing_ux_jra_L2_short.png",
                "spectra_with_modal_periods.png", "ratios_to_bridge_alone.png"):
        assert (tmp_path / png).stat().st_size > 1000
    with pytest.raises(vx.SpecError, match="case='nope'"):
        mod.run_study(tmp_path / "bad", quick=True, cases="bridge_alone,nope")
    assert not (tmp_path / "bad" / "runs").exists()  # nothing ran
