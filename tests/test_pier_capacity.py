"""Pier capacities from a section, the fitted/degrading hinge law, JRA design and the pier outputs.

References: formulas written out by hand here (Priestley, Calvi & Kowalsky 2007 hinge length and
drifts; JRA Part V allowable ductility, cs, khc0); the numpy reference of the wrapped hinge laws for the
degrading law; hand-computed moments of a bilinear degrading history; the numpy law driven by the
rotations the engine recorded for the residual plastic rotation.
"""
import math

import numpy as np
import pytest

import vbi_exudyn as vx
from vbi_exudyn.errors import SpecError
from vbi_exudyn.hysteresis import Bilinear, BoucWen, Degrading, Takeda, initial_state, response_details, trial
from vbi_exudyn.hysteresis import base as hb
from vbi_exudyn.records import default_record
from vbi_exudyn.sections import (CircularRCSection, analyse_pier, design_pier, fit_hinge, hinge_from_section,
                                 jra_khc0, pier_from_section, plastic_hinge_length, plastic_hinge_length_jra,
                                 response_modification, strain_penetration_length)
from vbi_exudyn.sections.assessment import pier_assessment

D, H = 2.2, 10.0
AG = math.pi * D ** 2 / 4.0
FC, FY = 30e6, 345e6
#: dead load at the base of a reference-viaduct pier: 30 m of 12 t/m deck, 100 t cap, the column
N_DEAD = (12000.0 * 30 + 1.0e5 + 2500.0 * AG * H) * 9.80665


def circ(rho=0.02, **kw):
    return CircularRCSection(**{**dict(diameter=D, cover=0.1, fc=FC, fy=FY, rho_long=rho, rho_trans=0.008,
                                       axial_load=0.1 * FC * AG), **kw})


def test_plastic_hinge_length_by_hand():
    """Priestley et al. (2007) eq. 4.30 and JRA V Lp, evaluated by hand (exact)."""
    s = circ()
    lsp = 0.022 * 345 * 0.032  # f_ye [MPa] d_bl [m]
    assert strain_penetration_length(s) == pytest.approx(0.24288, rel=1e-12) == lsp
    assert plastic_hinge_length(s, 10.0) == pytest.approx(0.07 * 10.0 + lsp, rel=1e-12)  # k = 0.2 * 0.35
    assert plastic_hinge_length(s, 2.0) == pytest.approx(2 * lsp, rel=1e-12)  # 0.14 + 0.243 < 2 L_sp
    assert plastic_hinge_length(circ(fu=1.5 * FY), 10.0) == pytest.approx(0.08 * 10.0 + lsp, rel=1e-12)  # k cap
    assert plastic_hinge_length_jra(s, 10.0) == pytest.approx(0.5 * D)  # 2.0 - 0.22 > 0.5 D
    assert plastic_hinge_length_jra(s, 5.0) == pytest.approx(1.0 - 0.22)
    assert plastic_hinge_length_jra(s, 1.5) == pytest.approx(0.1 * D)


def test_pier_drifts_and_allowable_ductility_by_hand():
    """D = 2.2 m, 2 % steel, H = 10 m.  Delta_y = phi_y (H + L_sp)^2 / 3, Delta_u = Delta_y + L_p (phi_u - phi_y) H,
    mu_a = 1 + (Delta_u - Delta_y)/(alpha Delta_y) by hand.  The yield drift (measured 0.657 %) is +6.4 % from
    Priestley's simplified 2.25 eps_y (H + L_sp)^2 / (3 H D) = 0.617 % (the issue's "about 0.6 %");
    required within 10 % and in 0.5-0.75 %."""
    s = circ()
    pa = analyse_pier(s, H, eq_type="II", bridge_class="B")
    mc = pa.mc
    lsp, lp = 0.24288, 0.94288
    dy = mc.phi_yield * (H + lsp) ** 2 / 3.0
    du = dy + lp * (mc.phi_ultimate - mc.phi_yield) * H
    assert pa.displacement_yield == pytest.approx(dy, rel=1e-12)
    assert pa.displacement_ultimate == pytest.approx(du, rel=1e-12)
    assert pa.allowable_ductility == pytest.approx(1 + (du - dy) / (1.5 * dy), rel=1e-12)
    theta_priestley = 2.25 * (FY / 2e11) * (H + lsp) ** 2 / (3 * H * D)
    print(f"yield drift {pa.drift_yield:.5f} vs Priestley {theta_priestley:.5f}; ultimate {pa.drift_ultimate:.4f}, "
          f"mu_u {pa.ductility_capacity:.3f}, mu_a {pa.allowable_ductility:.3f}")
    assert pa.drift_yield == pytest.approx(theta_priestley, rel=0.10) and 0.005 < pa.drift_yield < 0.0075
    assert pa.lateral_capacity == pytest.approx(mc.M_nominal / H, rel=1e-12)
    # alpha: JRA V Table 10.2.1 (class A: 2.4 Type I, 1.2 Type II; class B: 3.0 / 1.5)
    for (cls, et), a in {("A", "I"): 2.4, ("A", "II"): 1.2, ("B", "I"): 3.0, ("B", "II"): 1.5}.items():
        p2 = analyse_pier(s, H, eq_type=et, bridge_class=cls, mc=mc)
        assert p2.allowable_ductility == pytest.approx(1 + (du - dy) / (a * dy), rel=1e-12)
    with pytest.raises(SpecError, match="bridge_class='C'"):
        analyse_pier(s, H, bridge_class="C", mc=mc)


@pytest.mark.parametrize("kind", ["flexible", "rigid"])
def test_fitted_hinge_reproduces_the_pier_backbone(kind):
    """The pier as modelled (elastic column EI_eff = M_N/phi_y plus the base hinge; a rigid column: the hinge
    alone) has Priestley's backbone: top displacement Delta_y at M_N and Delta_u at M_u.  The hinge moment is
    taken from the numpy law driven monotonically; the displacement M H^2/(3 EI) + theta H is written here.
    Exact to rounding (1e-9 required)."""
    s = circ()
    pa = analyse_pier(s, H)
    law = hinge_from_section(s, H, "bilinear", pier_kind=kind, degrade=False)
    f = fit_hinge(pa, kind)
    th = np.array([0.5 * law.theta_y, law.theta_y, 0.5 * (law.theta_y + f.theta_u), f.theta_u])
    m = response_details(law, th).moment[:, 0]  # monotonic push through these rotations
    col = 0.0 if kind == "rigid" else H ** 2 / (3.0 * pa.EI_effective)
    delta = m * col + th * H
    assert law.My == pa.mc.M_nominal and m[1] == pytest.approx(pa.mc.M_nominal, rel=1e-12)
    assert delta[1] == pytest.approx(pa.displacement_yield, rel=1e-9)
    assert m[3] == pytest.approx(pa.mc.M_ultimate, rel=1e-9)
    assert delta[3] == pytest.approx(pa.displacement_ultimate, rel=1e-9)
    # the degrading version starts to lose strength exactly at the ultimate rotation
    dg = hinge_from_section(s, H, "bilinear", pier_kind=kind)
    assert dg.theta_u == f.theta_u and dg.law == law
    md = response_details(dg, np.append(th, 1.1 * f.theta_u)).moment[:, 0]
    np.testing.assert_allclose(md[:4], m, rtol=1e-12)
    assert md[4] < md[3]
    # Haselton et al. (2016) post-capping rotation: 0.76 (0.031)^nu (0.02 + 40 rho_sh)^1.02 <= 0.10
    nu = s.axial_ratio
    assert dg.theta_pc == pytest.approx(min(0.10, 0.76 * 0.031 ** nu * (0.02 + 40 * 0.004) ** 1.02), rel=1e-12)


def _history(points, n=400):
    return np.concatenate([np.linspace(a, b, n, endpoint=False) for a, b in zip(points[:-1], points[1:])] + [[points[-1]]])


def test_degrading_bilinear_vs_hand_calculation():
    """Bilinear k0 = 1e9, My = 1e7, b = 0.02 (theta_y = 0.01) degrading from theta_u = 0.03 over theta_pc = 0.05,
    residual 0.05; history 0 -> 0.05 -> -0.02 -> 0.01 -> 0.09.  Hand values (kinematic bounds b k0 theta
    +- (1 - b) My scaled by s = 1 - (peak - 0.03)/0.05): M(0.02) = 10.2e6; M(0.04) = 0.8 * 10.6e6;
    M(0.05) = 0.6 * 10.8e6; back at -0.02 on the lower bound 0.6 * (-0.4e6 - 9.8e6); at 0.01 on the upper bound
    0.6 * 10.0e6; at 0.09 the floor 0.05 * (1.8e6 + 9.8e6).  Exact to rounding (1e-9)."""
    law = Degrading(law=Bilinear(k0=1e9, My=1e7, b=0.02), theta_u=0.03, theta_pc=0.05, residual=0.05)
    th = _history([0.0, 0.05, -0.02, 0.01, 0.09])
    r = response_details(law, th)
    M = r.moment[:, 0]
    at = {0.02: 10.2e6, 0.04: 0.8 * 10.6e6}
    for x, v in at.items():
        assert float(np.interp(x, th[:401], M[:401])) == pytest.approx(v, rel=1e-9)
    i = [400, 800, 1200, 1600]  # the reversal points and the end
    np.testing.assert_allclose(M[i], [0.6 * 10.8e6, 0.6 * (-10.2e6), 0.6 * 10.0e6, 0.05 * 11.6e6], rtol=1e-9)
    # elastic unloading from the peak with the degraded stiffness s k0
    assert (M[401] - M[400]) / (th[401] - th[400]) == pytest.approx(0.6 * 1e9, rel=1e-9)
    # plastic rotation = that of the wrapped law (theta - M_base/k0): on the upper bound at 0.01 it is 0
    assert r.plastic_rotation[1200, 0] == pytest.approx(0.0, abs=1e-15)


@pytest.mark.parametrize("base", [Bilinear(k0=1e9, My=1e7, b=0.02), Takeda(k0=1e9, My=1e7, b=0.02, alpha=0.4),
                                  BoucWen(k0=1e9, My=1e7, alpha=0.02, n=2.0, substep=0.05)])
def test_degrading_law_is_the_scaled_base_law(base):
    """M = s(peak |theta|) M_base on a cyclic history for every base law (1e-12); the scalar kernel used in
    the Exudyn user function equals the numpy trial (1e-12 of My); the tangent equals the finite difference
    of the trial (1e-5; Bouc-Wen: the chain rule on its own tangent)."""
    law = Degrading(law=base, theta_u=0.03, theta_pc=0.05, residual=0.05)
    th = _history([0.0, 0.02, -0.035, 0.045, -0.01, 0.06, 0.0], n=40 if isinstance(base, BoucWen) else 150)
    mb = response_details(base, th).moment[:, 0]
    pk = np.maximum.accumulate(np.abs(th))
    s = np.where(pk <= 0.03, 1.0, np.maximum(0.05, 1 - (pk - 0.03) / 0.05))
    np.testing.assert_allclose(response_details(law, th).moment[:, 0], s * mb, rtol=1e-12, atol=1e-12 * base.My)
    f = law.scalar_trial()
    st = initial_state(law, 1)
    for x in th:
        m, kt = trial(st, [x + 1e-4])
        assert f(st.rows()[0], x + 1e-4) == pytest.approx(m[0], abs=1e-12 * base.My)
        h = 1e-9
        num = (trial(st, [x + 1e-4 + h])[0][0] - trial(st, [x + 1e-4 - h])[0][0]) / (2 * h)
        if isinstance(base, BoucWen):
            # the Bouc-Wen tangent is the ODE's dM/dtheta at the trial point, not the algorithmic one:
            # check the chain rule s k_base + ds/dpeak sign(theta) M_base instead
            bs = law._base_state(st.data)
            mb1, kb1 = base._trial(bs, np.array([x + 1e-4]))
            sf, ds = law.strength_factor(max(st["theta_peak"][0], abs(x + 1e-4)))
            grow = abs(x + 1e-4) > st["theta_peak"][0]
            assert kt[0] == pytest.approx(sf * kb1[0] + (ds * np.sign(x + 1e-4) * mb1[0] if grow else 0.0), rel=1e-12)
        else:
            assert kt[0] == pytest.approx(num, rel=1e-5, abs=1e-6 * base.k0)
        st = hb.commit(st, [x])


def test_degrading_bad_input():
    b = Bilinear(k0=1e9, My=1e7)
    with pytest.raises(SpecError, match="theta_u=0.005"):
        Degrading(law=b, theta_u=0.005, theta_pc=0.05)
    with pytest.raises(SpecError, match="theta_pc=0"):
        Degrading(law=b, theta_u=0.03, theta_pc=0)
    with pytest.raises(SpecError, match="residual=0.0"):
        Degrading(law=b, theta_u=0.03, theta_pc=0.05, residual=0.0)
    with pytest.raises(SpecError, match="law="):
        Degrading(law=Degrading(law=b, theta_u=0.03, theta_pc=0.05), theta_u=0.04, theta_pc=0.05)


def test_residual_plastic_rotation_sign_mid_swing():
    """A cyclic history ending mid-swing: yield to +1.5 theta_y, then swing back elastically to -0.3 theta_y.
    The total rotation at the end is negative, the permanent (plastic) rotation is +0.5 theta_y (b = 0),
    the rotation left after unloading to M = 0."""
    law = Bilinear(k0=1e9, My=1e7, b=0.0)
    ty = law.theta_y
    th = _history([0.0, 1.5 * ty, -0.3 * ty], n=50)
    r = response_details(law, th)
    assert th[-1] < 0 and r.residual_rotation[0] == pytest.approx(0.5 * ty, rel=1e-12)
    assert r.moment[-1, 0] == pytest.approx(-0.8 * law.My, rel=1e-12)


def test_jra_coefficients_by_hand():
    assert response_modification(4.0) == pytest.approx(1 / math.sqrt(7.0), rel=1e-12)
    assert response_modification(1.0) == 1.0
    assert jra_khc0(0.8, eq_type="II", ground="II") == pytest.approx(1.75, rel=1e-12)
    assert jra_khc0(0.2, eq_type="II", ground="II") == pytest.approx(3.224 * 0.2 ** (2 / 3), rel=1e-12)
    with pytest.raises(SpecError):
        response_modification(0.9)


@pytest.fixture(scope="module")
def designed():
    """Reference-viaduct pier designed for its tributary 30 m of deck (360 t) plus the 100 t cap, JRA L2 Type II,
    ground II, class B."""
    s = circ(0.01, axial_load=N_DEAD)
    return design_pier(s, height=H, superstructure_mass=12000.0 * 30, cap_mass=1.0e5, eq_type="II", ground="II",
                       bridge_class="B")


def test_design_pier_meets_the_jra_demand_with_the_least_steel(designed):
    """Measured: rho_long = 2.82 %, M_N = 35.25 MN m, T = 0.614 s (plateau, khc0 = 1.75), mu_a = 3.58,
    cs = 0.403, khc = 0.705, W = 4.98 MN, P_a = 3.53 >= khc W = 3.51 MN; 0.2 % less steel fails."""
    d = designed
    pa = d.analysis
    print(f"rho {d.section.rho_long:.4f}, MN {pa.mc.M_nominal / 1e6:.2f} MN m, T {d.period:.3f} s, mu_a "
          f"{pa.allowable_ductility:.3f}, cs {d.cs:.3f}, khc {d.khc:.3f}, W {d.equivalent_weight / 1e6:.3f} MN, "
          f"Pa {d.lateral_capacity / 1e6:.3f} vs {d.demand / 1e6:.3f} MN")
    W = 9.80665 * (360e3 + 1e5) + 0.5 * 9.80665 * 2500 * AG * H
    assert d.equivalent_weight == pytest.approx(W, rel=1e-12)
    assert d.period == pytest.approx(2 * math.pi * math.sqrt(W / 9.80665 * pa.displacement_yield / pa.lateral_capacity),
                                     rel=1e-12)
    assert d.cs == pytest.approx(1 / math.sqrt(2 * pa.allowable_ductility - 1), rel=1e-12)
    assert d.khc == pytest.approx(max(d.cs * jra_khc0(d.period), 0.4), rel=1e-12)
    assert d.lateral_capacity >= d.demand
    assert 0.005 < d.section.rho_long < 0.06 and d.section.rho_long == pytest.approx(0.0282, abs=1e-3)
    from dataclasses import replace
    from vbi_exudyn.sections.pier import _evaluate
    less = replace(d.section, rho_long=d.section.rho_long - 0.002)
    pa2, W2, _, _, _, khc2 = _evaluate(less, H, 9.80665 * 460e3, 9.80665 * 2500 * AG * H, "II", "II", 1.0, "B", None, 0.5)
    assert pa2.lateral_capacity < khc2 * W2
    spec = d.pier_spec("P1", cap_mass=1e5)
    assert spec.capacity == d.capacity and spec.hinge == d.law and spec.EI == pytest.approx(pa.EI_effective)
    assert d.capacity.allowable_ductility == pytest.approx(pa.allowable_ductility)


def test_design_pier_too_small_a_column():
    """The whole 1080 t deck on one fixed D = 2.2 m pier cannot be designed (measured: 3.2 MN short at 6 %)."""
    with pytest.raises(SpecError, match=r"section.diameter=2.2: too small"):
        design_pier(circ(0.01, axial_load=N_DEAD), height=H, superstructure_mass=12000.0 * 90, cap_mass=1e5)


def _run(spec, scale, duration=8.0):
    sup = (vx.movable_bearing(name="A1", seat_length=0.6), vx.fixed_bearing(name="P1", pier=spec),
           vx.movable_bearing(name="A2", seat_length=0.6))
    deck = vx.DeckSpec(spans=(15.0, 15.0), EI=2.05e11, EA=1.025e11, mass_per_length=12000.0, damping_ratio=0.02,
                       elements_per_span=4, supports=sup)
    gm = default_record("horizontal").scaled(scale)
    return vx.simulate(vx.Scenario(deck=deck, duration=duration, dt=2e-3, excitation=vx.Excitation.uniform(longitudinal=gm)))


@pytest.mark.parametrize("scale, state", [(1.0, "yielded"), (3.0, "beyond_ultimate")])
def test_damage_state_of_a_designed_pier_under_the_builtin_record(designed, scale, state):
    """The designed pier (30 m of deck on it, fixed bearing) under the built-in JRA L2 Type II record, 8 s.
    Measured: x1: drift 1.50 %, displacement ductility 2.26 < mu_a 3.58 -> yielded at 3.54 s; x3: drift 4.65 %
    (mu 7.0) -> beyond allowable at 2.49 s and beyond ultimate (3.23 %) at 4.17 s.  Checked here: the
    classification and first times from the recorded channels by hand, the residual plastic rotation against
    the numpy law driven by the recorded hinge rotations, the residual drift's sign against the displacement
    left at the end, and the rotation ductility."""
    spec = designed.pier_spec("P1", cap_mass=1e5, damping_ratio=0.03)
    r = _run(spec, scale)
    p, h = r.meta["piers"]["P1"], r.meta["hinges"]["P1"]
    print({k: p[k] for k in ("drift_max", "displacement_ductility", "damage_state", "time_yield",
                             "time_beyond_allowable", "time_beyond_ultimate", "residual_drift")})
    assert p["damage_state"] == state
    drift = np.abs(r["pier/P1/top/ux_rel"]) / H
    cap = spec.capacity
    assert p["drift_max"] == pytest.approx(drift.max(), rel=1e-12)
    assert p["displacement_ductility"] == pytest.approx(drift.max() / cap.drift_yield, rel=1e-12)
    for key, level in (("time_yield", cap.drift_yield), ("time_beyond_allowable", cap.drift_allowable),
                       ("time_beyond_ultimate", cap.drift_ultimate)):
        hit = np.nonzero(drift >= level)[0]
        assert p[key] == (float(r.time[hit[0]]) if hit.size else None)
    # residual = committed plastic rotation of the law, from the recorded rotation history (engine sign -1:
    # the law sees the base slope, the channel the counter-clockwise rotation)
    th = r["pier/P1/hinge/rotation"]
    ref = response_details(spec.hinge, -th).plastic_rotation[-1, 0] * -1.0
    assert h["residual_rotation"] == pytest.approx(ref, rel=1e-6, abs=1e-9)
    assert h["residual_rotation"] == pytest.approx(r["pier/P1/hinge/plastic_rotation"][-1], rel=1e-9)
    assert h["residual_rotation"] != th[-1]
    assert p["residual_plastic_rotation"] == h["residual_rotation"] and p["residual_drift"] == -h["residual_rotation"]
    # the top ends displaced to the side the plastic rotation says (the pier still swings about it)
    tail = np.mean(r["pier/P1/top/ux_rel"][r.time > r.time[-1] - 1.0]) / H
    assert np.sign(tail) == np.sign(p["residual_drift"]) and abs(p["residual_drift"]) > 1e-3
    assert h["rotation_ductility"] == h["ductility"] == p["rotation_ductility"]
    assert h["rotation_ductility"] == pytest.approx(np.max(np.abs(th)) / spec.hinge.theta_y, rel=1e-12)
    # the study metrics pick them up
    from vbi_exudyn.study.metrics import bridge_metrics
    from vbi_exudyn.seismic_traffic.comparison import metrics
    m = bridge_metrics(r)
    assert m["max_displacement_ductility"] == p["displacement_ductility"] and m["max_drift"] == p["drift_max"]
    assert m["damage_level"] == {"yielded": 1.0, "beyond_ultimate": 3.0}[state]
    assert m["residual_plastic_drift"] == abs(p["residual_drift"])
    c = metrics(r)
    assert c["residual_rotation_max"] == abs(h["residual_rotation"]) and c["displacement_ductility_max"] == p["displacement_ductility"]


def test_pier_assessment_thresholds():
    cap = vx.PierCapacity(drift_yield=0.005, drift_ultimate=0.03, allowable_ductility=3.0, rotation_yield=1e-3)
    t = np.linspace(0, 1, 11)
    u = np.array([0, 0.02, 0.049, 0.05, 0.1, 0.149, 0.151, 0.2, 0.31, 0.0, -0.1]) * 1.0  # H = 10 m
    a = pier_assessment(t, u, 10.0, cap, rotation=np.full(11, 2e-3), plastic_rotation_end=-0.004)
    assert a["damage_state"] == "beyond_ultimate" and a["time_yield"] == pytest.approx(0.3)
    assert a["time_beyond_allowable"] == pytest.approx(0.6) and a["time_beyond_ultimate"] == pytest.approx(0.8)
    assert a["rotation_ductility"] == pytest.approx(2.0) and a["residual_drift"] == 0.004
    a = pier_assessment(t, 0.4 * u / 0.31 * 0.1, 10.0, cap)
    assert a["damage_state"] in ("elastic", "yielded")


def test_capacity_bad_input():
    with pytest.raises(SpecError, match="capacity.drift_ultimate=0.004"):
        vx.PierCapacity(drift_yield=0.005, drift_ultimate=0.004, allowable_ductility=1.0, rotation_yield=1e-3)
    with pytest.raises(SpecError, match="capacity.allowable_ductility=0.5"):
        vx.PierCapacity(drift_yield=0.005, drift_ultimate=0.03, allowable_ductility=0.5, rotation_yield=1e-3)
    with pytest.raises(SpecError, match="capacity.allowable_ductility=7"):
        vx.PierCapacity(drift_yield=0.005, drift_ultimate=0.03, allowable_ductility=7, rotation_yield=1e-3)
    with pytest.raises(SpecError, match="pier.capacity"):
        vx.PierSpec(height=10, EI=1e10, EA=1e11, mass_per_length=1e4, capacity={"drift_yield": 0.005})
    with pytest.raises(SpecError, match="law='elastic'"):
        hinge_from_section(circ(), H, "elastic")


def test_pier_from_section_spec():
    s = circ(0.02)
    p = pier_from_section(s, H, cap_mass=1e5, name="P", law="takeda", damping_ratio=0.03)
    pa = analyse_pier(s, H)
    assert p.EI == pytest.approx(pa.EI_effective) and p.EA == pytest.approx(s.Ec * AG)
    assert p.mass_per_length == pytest.approx(2500 * AG) and isinstance(p.hinge.law, Takeda)
    assert p.capacity.drift_yield == pytest.approx(pa.drift_yield) and p.capacity.rotation_yield == p.hinge.theta_y
