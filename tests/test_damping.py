"""Rayleigh damping at a target modal ratio (specs/damping.py, engine/damping.py).

Independent references: the logarithmic decrement of a free decay (time domain, written here)
against the target and against the complex eigenvalues of the linearised system; a rigid-body
ground motion against the steady force α M v_g an absolute-velocity mass term would produce.
"""
import math

import numpy as np
import pytest

import vbi_exudyn as vx
from vbi_exudyn.records import GroundMotion
from vbi_exudyn.seismic_traffic import load_model

rv = load_model("reference_viaduct")


def _pulse(period, amplitude, total, dt=0.005, half=False):
    """One full (or half) sine cycle of ground acceleration, then rest."""
    t = np.arange(0.0, total + dt / 2, dt)
    T = period / 2 if half else period
    acc = np.where(t < T, amplitude * np.sin(2 * np.pi * t / period), 0.0)
    return GroundMotion(acc=acc, dt=dt, name="pulse")


def _log_decrement_ratio(t, u, t0):
    """Damping ratio from the positive peaks of u after t0 (parabolic peak refinement, least-squares
    fit of ln(peak) against time): zeta = delta / sqrt(4 pi^2 + delta^2)."""
    k = np.flatnonzero((u[1:-1] > u[:-2]) & (u[1:-1] >= u[2:]) & (u[1:-1] > 0) & (t[1:-1] > t0)) + 1
    y0, y1, y2 = u[k - 1], u[k], u[k + 1]
    d = 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2)
    peaks = y1 - 0.25 * (y0 - y2) * d
    tp = t[k] + d * (t[1] - t[0])
    slope = np.polyfit(tp, np.log(peaks), 1)[0]
    Td = float(np.mean(np.diff(tp)))
    delta = -slope * Td
    return delta / math.sqrt(4 * math.pi**2 + delta**2), 1.0 / Td, len(k)


def _free_decay(damping, *, t_free=8.0):
    deck = rv.viaduct("fixed_movable", elements_per_span=6, My=1e13)  # elastic hinges
    T1 = 1.2234
    gm = _pulse(T1, 0.5, T1 + t_free + 0.1)
    sc = vx.Scenario(deck=deck, duration=T1 + t_free, dt=2e-3, damping=damping,
                     excitation=vx.Excitation.uniform(longitudinal=gm))
    res = vx.simulate(sc)
    zeta, f, npk = _log_decrement_ratio(res.time, res["pier/P1/top/ux_rel"], T1 + 0.3)
    return zeta, f, npk, res


def test_free_decay_of_T1_gives_the_target_ratio():
    """Reference viaduct (elastic), 5 % target: the free decay of the pier-top displacement after a
    one-cycle ground pulse gives 5.00 % (measured 4.99993 %, -0.001 % of the target; tolerance 5 % of
    it; 2 % target: 1.99993 %), equal to the complex-eigenvalue ratio of T1 (5.00002 %) within 1 %."""
    spec = vx.DampingSpec(ratio=0.05)
    zeta, f, npk, res = _free_decay(spec)
    assert npk >= 6
    assert zeta == pytest.approx(0.05, rel=0.05)
    md = res.meta["modal_damping"]
    assert md["frequencies"][0] == pytest.approx(f, rel=0.01)  # T1 = 1.22 s
    assert md["ratios"][0] == pytest.approx(0.05, rel=2e-3)  # calibrated exactly on this mode
    assert zeta == pytest.approx(md["ratios"][0], rel=0.01)
    info = res.meta["damping"]
    assert info["calibration"] == "modal" and info["target_frequencies_hz"][0] == pytest.approx(f, rel=0.01)
    # the second target (first deck-vertical mode) gets the ratio too
    k = int(np.argmin(np.abs(np.array(md["frequencies"]) - info["target_frequencies_hz"][1])))
    assert md["ratios"][k] == pytest.approx(0.05, rel=2e-3)


def test_member_damping_of_the_legacy_viaduct_is_below_one_percent_at_T1():
    """Without a DampingSpec the members' stiffness-proportional damping (3 % at the pier's 3.0 Hz,
    2 % at the deck's 7.2 Hz) leaves 0.63 % at T1 (issue 14 measured 0.6-0.74 %): free decay
    (measured 0.6270 %) against the complex eigenvalue (0.6272 %), within 3 %."""
    zeta, f, npk, res = _free_decay(None)
    model = vx.compile_scenario(vx.Scenario(deck=rv.viaduct("fixed_movable", elements_per_span=6, My=1e13),
                                            duration=0.01, dt=2e-3))
    md = model.modal_damping(3)
    assert md["ratios"][0] < 0.01
    assert zeta == pytest.approx(md["ratios"][0], rel=0.03)


def test_classical_two_frequency_rayleigh():
    """frequencies=(f1, f2): alpha, beta by Chopra eq. 11.4.9; the achieved T1 ratio is lower than the
    target because the base hinges carry strain energy that beta K does not damp (measured 4.886 %)."""
    spec = vx.DampingSpec(ratio=0.05, frequencies=(0.8174, 7.214))
    a, b = spec.coefficients(0.8174, 7.214)
    w1, w2 = 2 * math.pi * 0.8174, 2 * math.pi * 7.214
    assert a / (2 * w1) + b * w1 / 2 == pytest.approx(0.05) and a / (2 * w2) + b * w2 / 2 == pytest.approx(0.05)
    model = vx.compile_scenario(vx.Scenario(deck=rv.viaduct("fixed_movable", elements_per_span=6, My=1e13),
                                            duration=0.01, dt=2e-3, damping=spec))
    md = model.modal_damping(3)
    assert 0.045 < md["ratios"][0] < 0.05


def test_rigid_body_ground_motion_is_not_damped():
    """A deck on elastomeric bearings carried at a constant ground velocity V = 0.5 m/s: the mass
    term is relative to the ground, so the bearings stay unstretched and nothing is dissipated.
    An absolute-velocity term alpha M would stretch them by alpha M V / K (5.1 mm here) and
    dissipate alpha M V^2 (2e4 W). Measured: 0.003 mm and 0.05 W."""
    kx, m, L = 4.0e6, 5000.0, 20.0
    deck = vx.DeckSpec(spans=(L,), EI=1e11, EA=1e11, mass_per_length=m, elements_per_span=4,
                       supports=(vx.elastomeric_bearing(kx=kx, name="A1"), vx.elastomeric_bearing(kx=kx, name="A2")))
    Tp, V = 3.0, 0.5
    gm = _pulse(2 * Tp, V * math.pi / (2 * Tp), 12.0, dt=0.002, half=True)  # half sine: velocity 0 -> V
    sc = vx.Scenario(deck=deck, duration=11.0, dt=2e-3, damping=vx.DampingSpec(ratio=0.05),
                     excitation=vx.Excitation.uniform(longitudinal=gm), outputs=vx.OutputSpec(energy=True))
    res = vx.simulate(sc)
    t = res.time
    alpha = res.meta["damping"]["alpha"]
    M, K = m * L, 2 * kx
    u_abs = alpha * M * V / K
    late = t > 9.0
    assert np.abs(res["ground/default/ax"][late]).max() < 1e-6  # constant ground velocity (Newton round-off)
    assert np.abs(res["bearing/A1/ux_rel"][late]).max() < 0.02 * u_abs
    E = res["energy/damping"]
    P_abs = alpha * M * V**2
    assert (E[-1] - E[np.flatnonzero(late)[0]]) < 1e-3 * P_abs * (t[-1] - 9.0)
    assert res.meta["energy"]["max_error_over_max_input"] < 1e-3  # the dashpots are in the balance


def test_traffic_keeps_the_bridge_alone_coefficients():
    """With vehicles (here point masses) alpha and beta are those of the bridge alone."""
    deck = rv.viaduct("fixed_movable", elements_per_span=4, My=1e13)
    spec = vx.DampingSpec(ratio=0.03)
    alone = vx.compile_scenario(vx.Scenario(deck=deck, duration=0.01, dt=2e-3, damping=spec))
    loaded = vx.compile_scenario(vx.Scenario(deck=deck, duration=0.01, dt=2e-3, damping=spec,
                                             point_masses=(vx.PointMass(name="m1", x=45.0, mass=2e4),)))
    assert loaded._damping.alpha == alone._damping.alpha and loaded._damping.beta == alone._damping.beta


@pytest.mark.parametrize("kw,field", [
    (dict(ratio=0.0), "damping.ratio=0"), (dict(ratio=-0.02), "damping.ratio=-0.02"),
    (dict(ratio=0.3), "damping.ratio=0.3"), (dict(ratio=5.0), "damping.ratio=5"),
    (dict(ratio="x"), "damping.ratio='x'"), (dict(ratio=0.05, frequencies=(3.0, 1.0)), "damping.frequencies"),
    (dict(ratio=0.05, frequencies=(1.0,)), "damping.frequencies"),
    (dict(ratio=0.05, frequencies=(0.0, 1.0)), r"damping.frequencies\[0\]=0"),
    (dict(ratio=0.05, kind="modal"), "damping.kind='modal'")])
def test_bad_damping_input(kw, field):
    with pytest.raises(vx.SpecError, match=field):
        vx.DampingSpec(**kw)


def test_bad_scenario_damping():
    with pytest.raises(vx.SpecError, match="scenario.damping"):
        vx.Scenario(deck=rv.viaduct("fixed_movable", elements_per_span=2), damping=0.05)


@pytest.mark.slow
def test_rayleigh_viaduct_matches_opensees():
    """The same Rayleigh damping (classical alpha, beta at 0.8 and 7.2 Hz, 5 %) in OpenSeesPy
    (tests/reference/opensees_bridge.py: ``region -rayleigh alphaM 0 betaKinit 0`` on the beams and
    cap masses; under UniformExcitation its velocities are relative, i.e. the same ground-relative
    mass term) on a 3-span viaduct with elastic base hinges and a fixed bearing on P1, under the
    built-in horizontal record: peak pier-top displacements within 2 % (measured P1 +0.001 %,
    P2 -0.25 %; the remaining difference: lumped (here) vs consistent (OpenSees) element mass in alpha M)."""
    pytest.importorskip("openseespy.opensees")
    from reference.opensees_bridge import three_span_bridge
    from vbi_exudyn.hysteresis import Bilinear
    from vbi_exudyn.records import default_record

    H, pEI, pEA, pm, cap, k0 = 10.0, 1.43e10, 9.5e10, 9500.0, 1.0e5, 1.3e10
    spans, dEI, dEA, dm = (30.0, 30.0, 30.0), 2.05e11, 1.0e11, 12000.0

    def pier(name):
        return vx.PierSpec(height=H, EI=pEI, EA=pEA, mass_per_length=pm, cap_mass=cap,
                           hinge=Bilinear(k0=k0, My=1e12, b=0.02), elements=4, name=name)

    deck = vx.DeckSpec(spans=spans, EI=dEI, EA=dEA, mass_per_length=dm, elements_per_span=10,
                       supports=(vx.movable_bearing(name="A1", mu=0.0), vx.fixed_bearing(pier=pier("P1"), name="P1"),
                                 vx.movable_bearing(pier=pier("P2"), name="P2", mu=0.0), vx.movable_bearing(name="A2", mu=0.0)))
    spec = vx.DampingSpec(ratio=0.05, frequencies=(0.8, 7.2))
    alpha, beta = spec.coefficients(0.8, 7.2)
    gm = default_record("horizontal").trimmed(0.0, 10.0)
    DT, DUR = 2e-3, 10.0
    res = vx.simulate(vx.Scenario(deck=deck, duration=DUR, dt=DT, damping=spec,
                                  excitation=vx.Excitation.uniform(longitudinal=gm)))
    assert res.meta["damping"]["alpha"] == pytest.approx(alpha) and res.meta["damping"]["beta"] == pytest.approx(beta)
    ops_pier = dict(H=H, EI=pEI, EA=pEA, m=pm, cap_mass=cap, n_el=4, beta=beta, hinge=dict(k0=k0, My=1e12, b=0.02))
    params = dict(spans=list(spans), deck_EI=dEI, deck_EA=dEA, deck_m=dm, deck_n_el_per_span=10, deck_beta=beta,
                  alpha_m=alpha, geom="PDelta",
                  bearings=[dict(kind="roller"), dict(kind="pinned"), dict(kind="roller"), dict(kind="roller")],
                  piers={1: dict(ops_pier), 2: dict(ops_pier)})
    ref = three_span_bridge(params, gm.acc, None, gm.dt, DT, DUR)
    for i, name in ((1, "P1"), (2, "P2")):
        ours, theirs = np.abs(res[f"pier/{name}/top/ux_rel"]).max(), np.abs(ref["pier_top_ux"][i]).max()
        assert ours == pytest.approx(theirs, rel=0.02), (name, ours, theirs)


def test_energy_balance_with_yielding_hinges_and_rayleigh_damping():
    """The dashpots' dissipation is in ``energy/damping``: the balance of the yielding reference
    viaduct under the built-in record closes within 1e-3 of the peak input (measured 3e-5 over
    20 s; here 8 s, where the dashpots take 82 % of the input; over 20 s 53 % against the hinges' 43 %:
    the mass-proportional term does not drop when the piers yield)."""
    from vbi_exudyn.records import default_record

    sc = vx.Scenario(deck=rv.viaduct("fixed_movable", elements_per_span=6), duration=8.0, dt=2e-3,
                     damping=vx.DampingSpec(ratio=0.05), outputs=vx.OutputSpec(energy=True),
                     excitation=vx.Excitation.uniform(longitudinal=default_record("horizontal")))
    res = vx.simulate(sc)
    e = res.meta["energy"]
    assert e["max_error_over_max_input"] < 1e-3
    assert e["damping"] > 0.5 * e["input"] and e["hinges"] > 0.0
