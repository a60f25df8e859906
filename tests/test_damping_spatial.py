"""Rayleigh damping of a spatial bridge (DampingSpec in a spatial Scenario; engine/damping.py
``add_rayleigh_dampers_spatial``, the one ``calibrate``).

Independent references: the logarithmic decrement of a free decay (time domain, the planar test's
helper) against the target and the complex eigenvalues of the linearised spatial system; a
rigid-body ground motion against the steady force an absolute-velocity mass term would produce;
the planar model of the same bridge with the same (classical) coefficients.
"""
import dataclasses
import importlib.util
import math
import os

import numpy as np
import pytest

import vbi_exudyn as vx
from test_damping import _log_decrement_ratio, _pulse

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _load(name):
    spec = importlib.util.spec_from_file_location(f"_tds_{name}", os.path.join(ROOT, "models", f"{name}.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


rv, rv3 = _load("reference_viaduct"), _load("reference_viaduct_3d")


def _spatial(deck2, **kw):
    """The one place that turns a planar test deck into its spatial twin (issue 12: one description)."""
    extra = dict(space="spatial", EI_lateral=5 * deck2.EI, GJ=8e10, torsional_inertia=1.2e5, width=12.0,
                 lanes=(vx.Lane(name="C", offset_z=0.0),))
    extra.update(kw)
    return dataclasses.replace(deck2, **extra)


def _viaducts():
    """The elastic reference viaduct, planar and spatial (6 deck elements per span, 4 per pier,
    no cap rotary inertia: the planar model has none)."""
    return (rv.viaduct("fixed_movable", elements_per_span=6, My=1e13),
            rv3.deck(elements_per_span=6, pier_elements=4, My=1e13, cap_rotary_inertia=False))


def _first(md, f, rel=0.03):
    """Index of the complex mode nearest to f [Hz] (within rel)."""
    fr = np.asarray(md["frequencies"])
    k = int(np.argmin(np.abs(fr - f)))
    assert abs(fr[k] / f - 1) < rel, (fr, f)
    return k


def test_spatial_free_decay_of_T1_gives_the_target_ratio():
    """Spatial reference viaduct (elastic), 5 % target, calibrated on the first mode (longitudinal,
    T1 = 1.22 s) and the first deck-vertical mode: their complex-eigenvalue ratios are 5 %
    (measured 5.00005 % and 5.00000 %; tolerance 0.2 % of the target), and the free decay of the
    pier-top displacement after a one-cycle longitudinal ground pulse gives the same ratio
    (measured 4.9996 % at 0.821 Hz; tolerance 5 % of the target, as planar)."""
    _, d3 = _viaducts()
    T1 = 1.2166
    t_free = 5.0
    gm = _pulse(T1, 0.5, T1 + t_free + 0.1)
    model = vx.compile_scenario(vx.Scenario(deck=d3, duration=T1 + t_free, dt=4e-3, damping=vx.DampingSpec(ratio=0.05),
                                            excitation=vx.Excitation.uniform(longitudinal=gm)))
    md = model.modal_damping(30)
    res = model.run()
    info = res.meta["damping"]
    assert info["calibration"] == "modal" and info["target_modes"] == ["first mode", "first deck-vertical mode"]
    f1, fv = info["target_frequencies_hz"]
    print("ratios", md["ratios"][_first(md, f1, 1e-3)], md["ratios"][_first(md, fv, 1e-3)])
    assert md["ratios"][_first(md, f1, 1e-3)] == pytest.approx(0.05, rel=2e-3)
    assert md["ratios"][_first(md, fv, 1e-3)] == pytest.approx(0.05, rel=2e-3)
    assert res.meta["modal_damping"]["ratios"][0] == pytest.approx(0.05, rel=2e-3)
    zeta, f, npk = _log_decrement_ratio(res.time, res["pier/P1/top/ux_rel"], T1 + 0.3)
    print("free decay", zeta, f, npk)
    assert npk >= 4
    assert f == pytest.approx(f1, rel=0.01)
    assert zeta == pytest.approx(0.05, rel=0.05)


def test_spatial_rigid_body_ground_motion_is_not_damped():
    """Spatial twin of the planar test: a deck on elastomeric bearings (x and z springs) carried at
    a constant ground velocity V = 0.5 m/s in x and z. The mass term is relative to the ground, so
    the bearings stay unstretched and nothing is dissipated; an absolute-velocity term alpha M
    would stretch them by alpha M V / K (5.1 mm here) and dissipate alpha M V^2 per direction.
    The Rayleigh dashpots are an energy item (balance error below 1e-3). Measured: 0.025 mm of
    5.6 mm, 0.002 W of 2.2e4 W, balance error 4e-8."""
    kx, m, L = 4.0e6, 5000.0, 20.0
    deck = _spatial(vx.DeckSpec(spans=(L,), EI=1e11, EA=1e11, mass_per_length=m, elements_per_span=4,
                                supports=(vx.elastomeric_bearing(kx=kx, name="A1"), vx.elastomeric_bearing(kx=kx, name="A2"))),
                    GJ=1e11, torsional_inertia=1e3)
    Tp, V = 3.0, 0.5
    gm = _pulse(2 * Tp, V * math.pi / (2 * Tp), 12.0, dt=0.002, half=True)  # half sine: velocity 0 -> V
    sc = vx.Scenario(deck=deck, duration=11.0, dt=4e-3, damping=vx.DampingSpec(ratio=0.05),
                     excitation=vx.Excitation.uniform(longitudinal=gm, transverse=gm), outputs=vx.OutputSpec(energy=True))
    res = vx.simulate(sc)
    t = res.time
    alpha = res.meta["damping"]["alpha"]
    M, K = m * L, 2 * kx
    u_abs = alpha * M * V / K
    late = t > 9.0
    dx = np.abs(res["bearing/A1/ux_rel"][late]).max()
    E = res["energy/damping"]
    P_abs = alpha * M * V**2
    dE = E[-1] - E[np.flatnonzero(late)[0]]
    print("rigid", u_abs, dx, dE / (t[-1] - 9.0), P_abs, res.meta["energy"]["max_error_over_max_input"])
    assert np.abs(res["ground/default/ax"][late]).max() < 1e-6  # constant ground velocity
    assert dx < 0.02 * u_abs
    assert dE < 1e-3 * P_abs * (t[-1] - 9.0)
    assert res.meta["energy"]["max_error_over_max_input"] < 1e-3  # the dashpots are in the balance


@pytest.mark.slow
def test_spatial_and_planar_ratios_of_the_same_viaduct_agree():
    """The elastic reference viaduct, planar and spatial, with the same classical Rayleigh
    coefficients (DampingSpec(frequencies=(0.82, 7.3)): alpha, beta identical): the complex-
    eigenvalue ratios of the first longitudinal mode and the first deck-vertical mode agree.
    Planar 10 deck elements per span, spatial 20 and 8 per pier (as test_3d_reference_viaduct).
    Measured: first longitudinal 4.8997 % vs 4.8899 % (-0.20 %, f 0.8174 / 0.8183 Hz), first
    deck-vertical 4.9530 % vs 4.9667 % (+0.28 %, f 7.214 / 7.235 Hz); tolerance 1 % of the ratio
    and 1 % in frequency (21 s: slow)."""
    spec = vx.DampingSpec(ratio=0.05, frequencies=(0.82, 7.3))
    d2 = rv.viaduct("fixed_movable", elements_per_span=10, My=1e13)
    d3 = rv3.deck(elements_per_span=20, pier_elements=8, My=1e13, cap_rotary_inertia=False)
    out = {}
    for d in (d2, d3):
        model = vx.compile_scenario(vx.Scenario(deck=d, duration=0.1, dt=4e-3, damping=spec))
        md = model.modal_damping(30)
        modes = model.modes(30)
        out[d.space] = (md, modes, model._damping.info)
    (md2, m2, i2), (md3, m3, i3) = out["planar"], out["spatial"]
    assert i2["alpha"] == i3["alpha"] and i2["beta"] == i3["beta"]
    rows = []
    for kind, count in (("deck_axial", 1), ("deck_vertical", 1)):
        f2 = [f for f, k in zip(m2.frequencies, m2.kinds) if k == kind][:count]
        for a in f2:  # the spatial mode nearest in frequency
            k3 = _first(md3, a, 0.01)
            b = md3["frequencies"][k3]
            z2, z3 = md2["ratios"][_first(md2, a, 1e-3)], md3["ratios"][k3]
            rows.append((kind, a, b, z2, z3, z3 / z2 - 1))
    print(rows)
    assert len(rows) == 2
    for kind, a, b, z2, z3, dev in rows:
        assert abs(b / a - 1) < 0.01, (kind, a, b)
        assert abs(dev) < 0.01, (kind, z2, z3)


def test_spatial_traffic_keeps_the_bridge_alone_coefficients():
    """With traffic (here a point mass) alpha and beta are those of the bridge alone (as planar),
    and the loaded model's first-mode ratio moves off the target (the mass is not in the calibration)."""
    _, d3 = _viaducts()
    spec = vx.DampingSpec(ratio=0.03)
    alone = vx.compile_scenario(vx.Scenario(deck=d3, duration=0.01, dt=2e-3, damping=spec))
    loaded = vx.compile_scenario(vx.Scenario(deck=d3, duration=0.01, dt=2e-3, damping=spec,
                                             point_masses=(vx.PointMass(name="m1", x=45.0, mass=2e5),)))
    assert loaded._damping.alpha == alone._damping.alpha and loaded._damping.beta == alone._damping.beta
    assert alone.modal_damping(1)["ratios"][0] == pytest.approx(0.03, rel=2e-3)
    assert loaded.modal_damping(1)["ratios"][0] != pytest.approx(0.03, rel=2e-3)


def test_spatial_energy_balance_with_rayleigh_damping():
    """Spatial reference viaduct (yielding hinges as designed) under JRA L2 horizontal x 1.5 in x and
    z plus the vertical record, 3 s at 4 ms, 5 % Rayleigh: the balance closes with the dashpots
    (item ``damping_rayleigh``) and beta K in the ANCFBeam section damping (the beams' damping
    items). Measured: balance error 9.3e-5 of the input, damping 45 % of the input; tolerance 5e-4."""
    from vbi_exudyn.records import default_record

    gh, gv = default_record("horizontal").scaled(1.5), default_record("vertical")
    r = vx.simulate(vx.Scenario(deck=rv3.deck(elements_per_span=6, pier_elements=4), duration=3.0, dt=4e-3,
                                damping=vx.DampingSpec(ratio=0.05), outputs=vx.OutputSpec(energy=True),
                                excitation=vx.Excitation.uniform(longitudinal=gh, transverse=gh, vertical=gv)))
    assert r.meta["energy"]["max_error_over_max_input"] < 5e-4
    assert r["energy/damping"][-1] > 0.3 * r["energy/input"][-1]
