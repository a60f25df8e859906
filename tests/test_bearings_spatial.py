"""Spatial bearings inherit the planar ones (issue 12 item 4): gap + stopper (a fixed bearing's key,
a movable bearing's movement limit, an elastomeric bearing's side stopper, a friction bearing's
limit) in x and z, lead-rubber / high-damping-rubber bearings with the bilinear law in plan (the
coupled circular bilinear :class:`vbi_exudyn.hysteresis.biaxial.CircularBilinear`), and the seat:
a bearing off its seat stops the run (``meta["stopped"] = "unseated"``) as in planar. Uplift: neither
dimension has it (bearings are bilateral, engine/three_d/bearing.py).

References (independent of the spatial code under test):
* the planar model (engine/substructure.py: Exudyn limit stops, the hinge machinery for LRB / HDR,
  the planar seat check) of the same rigid block under the same unidirectional record;
* for bidirectional shaking of an LRB block, a Newmark (average acceleration, Newton with the
  consistent tangent) integration of the 2-DOF block written here, with its own radial return of
  the circular bilinear law (kinematic hardening, circular yield surface: the bidirectional
  plasticity model of LRBs, Huang, Fenves, Whittaker & Constantinou 2000 / OpenSees
  ``elastomericBearingPlasticity`` in 3D).

The test block: a 20 m, 100 t deck (EI, EA, lateral EI rigid) on two support lines (two bearings at
z = +-2 m per line in the spatial model: the line's stiffness and strength split between them).
"""
import dataclasses

import numpy as np
import pytest

import vbi_exudyn as vx
from vbi_exudyn.errors import SpecError
from vbi_exudyn.records import default_record

L, M = 20.0, 5000.0  # block deck: 100 t
Z = (-2.0, 2.0)      # spatial bearing offsets of every line
A_R, T_R, G_R, A_P = 0.2, 0.1, 1.0e6, 0.004  # LRB of tests/test_bearing_hysteretic.py: K2 = 2 MN/m, Q_d = 40 kN
K_STOP = 5.0e8


def _scenario(space, supports, *, duration=4.0, dt=1e-3, energy=True, spatial=None, longitudinal=None, transverse=None):
    """The one place the test scenarios are built: the block deck on ``supports`` (planar SupportSpecs),
    in ``space``; spatial: every line gets the offsets ``Z`` plus its entry of ``spatial`` (extra
    spatial-only SupportSpec fields per line)."""
    deck = vx.DeckSpec(spans=(L,), EI=1e12, EA=1e12, mass_per_length=M, elements_per_span=4, supports=tuple(supports))
    if space == "spatial":
        extra = spatial or ({},) * len(supports)
        deck = dataclasses.replace(deck, space="spatial", EI_lateral=1e13, GJ=1e12, torsional_inertia=M * 25.0 / 12.0,
                                   width=5.0, supports=tuple(dataclasses.replace(s, bearing_offsets=Z, **kw)
                                                             for s, kw in zip(deck.supports, extra)))
    exc = vx.Excitation.uniform(longitudinal=longitudinal, **({"transverse": transverse} if transverse is not None else {}))
    return vx.Scenario(deck=deck, duration=duration, dt=dt, excitation=exc, outputs=vx.OutputSpec(energy=energy))


def _record(duration, offset=0.0, scale=1.0):
    return default_record("horizontal").trimmed(offset, offset + duration + 1.0).scaled(scale)


def _lrb(name, **kw):
    return vx.lead_rubber_bearing(rubber_area=A_R, rubber_thickness=T_R, G=G_R, lead_area=A_P, name=name, **kw)


def _line_sum(res, line, q):
    return sum(res[f"bearing/{line}{s}/{q}"] for s in "LR")


def _onset(t, u, gap):
    i = np.flatnonzero(np.abs(u) > gap)
    return float(t[i[0]]) if len(i) else None


# ----------------------------------------------------------------------- LRB / HDR vs planar
@pytest.mark.parametrize("kind", ["lrb", "hdr",
                                  # ~25 s: the planar Bouc-Wen commit is numpy, sub-stepped (3 ms per step)
                                  pytest.param("lrb_bouc_wen", marks=pytest.mark.slow)])
def test_rubber_bearing_matches_planar_under_longitudinal_shaking(kind):
    """The block on an LRB / HDR line (bilinear) and a frictionless roller line (free in z in the
    spatial model), 4 s of the built-in JRA L2 record. Measured LRB (peak 1.35 t_r, 50 u_y): relative
    displacement max deviation 5.2e-7 of the peak, line shear 1.3e-6 of its peak, dissipated energy
    1.4e-7, energy balance 9.4e-8 of the peak input (planar 7.4e-8); HDR alike; LRB Bouc-Wen (n = 2,
    the bidirectional law of Park, Wen & Ang along x, RK4 sub-steps vs the planar implicit
    trapezoidal ones; 3 s, peak 17 u_y): 1.0e-6 / 1.8e-6 / 3e-9, energy balance 2.4e-7.
    Tolerances: 1e-5 (displacement, shear, dissipated energy), energy balance 1e-6."""
    T = 3.0 if kind == "lrb_bouc_wen" else 4.0
    h = _record(T)
    if kind == "lrb_bouc_wen":
        b = _lrb("A1", law="bouc_wen")
    elif kind == "lrb":
        b = _lrb("A1")
    else:
        b = vx.high_damping_rubber_bearing(rubber_area=0.2, rubber_thickness=0.1, G=1.0e6, damping_ratio=0.15, name="A1")
    roller = vx.movable_bearing(mu=0.0, name="A2")
    r2 = vx.simulate(_scenario("planar", (b, roller), duration=T, longitudinal=h))
    r3 = vx.simulate(_scenario("spatial", (b, roller), duration=T, longitudinal=h, spatial=({}, {"transverse": "free"})))
    assert r2.complete and r3.complete
    u2, u3 = r2["bearing/A1/ux_rel"], r3["bearing/A1L/ux_rel"]
    peak = np.abs(u2).max()
    assert peak > 3 * b.law.theta_y  # well into the inelastic range
    assert np.abs(u3 - u2).max() < 1e-5 * peak
    assert np.abs(r3["bearing/A1R/ux_rel"] - u2).max() < 1e-5 * peak
    F2, F3 = r2["bearing/A1/shear_force"], _line_sum(r3, "A1", "shear_force")
    assert np.abs(F3 - F2).max() < 1e-5 * np.abs(F2).max()
    assert np.abs(_line_sum(r3, "A1", "shear_force_z")).max() < 1e-6 * np.abs(F2).max()
    m2, m3 = r2.meta["bearings"]["A1"], r3.meta["bearings"]
    D3 = m3["A1L"]["dissipated_energy"] + m3["A1R"]["dissipated_energy"]
    assert D3 == pytest.approx(m2["dissipated_energy"], rel=1e-5)
    assert m3["A1L"]["shear_strain_max"] == pytest.approx(m2["shear_strain_max"], rel=1e-5)
    assert r3["bearing/A1L/shear_strain"].max() == pytest.approx(m3["A1L"]["shear_strain_max"], rel=1e-12)
    assert r3.meta["energy"]["max_error_over_max_input"] < 1e-6


# ----------------------------------------------------------------------- bidirectional LRB
def _newmark_circular_block(m, k0, Fy, b, ag, dt):
    """Reference: block of mass ``m`` on a circular bilinear spring (k0, yield force Fy, ratio b) under
    the ground accelerations ``ag`` (n, 2), Newmark average acceleration with Newton on the
    consistent tangent; the law's own radial return (written independently of the package)."""
    ke, kb, R = (1 - b) * k0, b * k0, (1 - b) * Fy
    n = len(ag)
    u = np.zeros((n, 2))
    F = np.zeros((n, 2))
    v = np.zeros(2)
    a = -ag[0].copy()
    uc, rc = np.zeros(2), np.zeros(2)  # committed displacement and plastic-part force

    def law(x):
        rt = rc + ke * (x - uc)
        nr = np.hypot(*rt)
        if nr <= R:
            return kb * x + rt, rt, (kb + ke) * np.eye(2)
        nv = rt / nr
        r = R * nv
        return kb * x + r, r, kb * np.eye(2) + ke * (R / nr) * (np.eye(2) - np.outer(nv, nv))

    c1 = 4.0 * m / dt**2
    for i in range(1, n):
        x = u[i - 1].copy()
        for _ in range(30):
            acc = 4.0 / dt**2 * (x - u[i - 1]) - 4.0 / dt * v - a
            f, r, K = law(x)
            res = m * acc + f + m * ag[i]
            dx = np.linalg.solve(c1 * np.eye(2) + K, -res)
            x = x + dx
            if np.abs(dx).max() < 1e-13:
                break
        acc = 4.0 / dt**2 * (x - u[i - 1]) - 4.0 / dt * v - a
        v = v + 0.5 * dt * (a + acc)
        a = acc
        f, rc, _ = law(x)
        uc = x.copy()
        u[i], F[i] = x, f
    return u, F


@pytest.mark.slow  # 10-20 s on the shared 2-core machine (the Python reference integration is ~3 s of it)
def test_bidirectional_lrb_block_vs_newmark_reference():
    """The block on two LRB lines (four bearings) under a longitudinal and a transverse record (the
    built-in horizontal record and the same record 1.3 s later at 0.8, as tests/test_energy_spatial.py),
    against the 2-DOF Newmark reference (dt / 2) on the sum law CircularBilinear(2 K1, 2 F_y, b).
    Measured (4 s, dt 1 ms, peak resultant 1.26 t_r = 35 u_y): ux / uz max deviation 9.2e-4 / 9.2e-4
    of the resultant peak, shear x / z 1.2e-3 / 1.5e-3 of its peak (with the reference at dt/4; it
    moves 3.3e-4 from dt/2 to dt/4), the four bearings within 2.6e-5 of each other, energy balance 5.1e-8 of the
    peak input. Tolerances: 5e-3 of the peaks, 1e-3 between bearings, energy balance 1e-4 (issue-12
    guard 2 %). The coupling matters: two uncoupled 1D bilinear laws are 27 % of the peak off the
    reference (asserted > 5 %), so a decoupled plan law fails this test."""
    T, dt = 4.0, 1e-3
    hx, hz = _record(T), _record(T, offset=1.3, scale=0.8)
    lines = (_lrb("A1"), _lrb("A2"))
    res = vx.simulate(_scenario("spatial", lines, duration=T, dt=dt, longitudinal=hx, transverse=hz))
    assert res.complete
    law = lines[0].law
    m = L * M
    dr = dt / 2
    t_ref = np.arange(0.0, T + 0.5 * dr, dr)
    ag = np.stack([np.interp(t_ref, np.arange(len(h.acc)) * h.dt, h.acc) for h in (hx, hz)], axis=1)
    u_ref, F_ref = _newmark_circular_block(m, 2 * law.k0, 2 * law.My, law.b, ag, dr)
    t = res.time
    ux, uz = res["bearing/A1L/ux_rel"], res["bearing/A1L/uz_rel"]
    rx, rz = np.interp(t, t_ref, u_ref[:, 0]), np.interp(t, t_ref, u_ref[:, 1])
    peak = np.hypot(rx, rz).max()
    assert peak > 10 * law.theta_y
    assert np.abs(ux - rx).max() < 5e-3 * peak
    assert np.abs(uz - rz).max() < 5e-3 * peak
    for q in ("ux_rel", "uz_rel"):  # the four bearings move together (a rigid block, no yaw)
        for nm in ("A1R", "A2L", "A2R"):
            assert np.abs(res[f"bearing/{nm}/{q}"] - res[f"bearing/A1L/{q}"]).max() < 1e-3 * peak
    Fx = _line_sum(res, "A1", "shear_force") + _line_sum(res, "A2", "shear_force")
    Fz = _line_sum(res, "A1", "shear_force_z") + _line_sum(res, "A2", "shear_force_z")
    Fpk = np.hypot(F_ref[:, 0], F_ref[:, 1]).max()
    assert np.abs(Fx - np.interp(t, t_ref, F_ref[:, 0])).max() < 5e-3 * Fpk
    assert np.abs(Fz - np.interp(t, t_ref, F_ref[:, 1])).max() < 5e-3 * Fpk
    # every bearing's plastic part F - b k0 u stays on or inside its yield circle (1 - b) F_y (per bearing:
    # the line's law halved), and reaches it
    rmax = 0.0
    for nm in ("A1L", "A1R", "A2L", "A2R"):
        r = np.hypot(res[f"bearing/{nm}/shear_force"] - 0.5 * law.b * law.k0 * res[f"bearing/{nm}/ux_rel"],
                     res[f"bearing/{nm}/shear_force_z"] - 0.5 * law.b * law.k0 * res[f"bearing/{nm}/uz_rel"])
        rmax = max(rmax, r.max())
    assert rmax == pytest.approx(0.5 * (1 - law.b) * law.My, rel=1e-9)
    assert res.meta["energy"]["max_error_over_max_input"] < 1e-4
    assert res.meta["bearings"]["A1L"]["shear_strain_max"] == pytest.approx(np.hypot(ux, uz).max() / T_R, rel=1e-12)
    # an uncoupled pair of 1D laws is visibly different (the test can tell coupled from decoupled)
    a1 = ag[::2]  # at dt: enough to tell 27 % from 0.1 %
    ux1, _ = _newmark_circular_block(m, 2 * law.k0, 2 * law.My, law.b, np.stack([a1[:, 0], 0 * a1[:, 0]], 1), dt)
    uz1, _ = _newmark_circular_block(m, 2 * law.k0, 2 * law.My, law.b, np.stack([a1[:, 1], 0 * a1[:, 1]], 1), dt)
    dev = max(np.abs(ux1[:, 0] - u_ref[::2, 0]).max(), np.abs(uz1[:, 0] - u_ref[::2, 1]).max()) / peak
    assert dev > 0.05


def _pwa_block(m, k0, Fy, alpha, beta, gamma, hx, hz, T):
    """Reference: block of mass ``m`` on the bidirectional Bouc-Wen law of Park, Wen & Ang (1986), n = 2,
    written here from the paper's equations (not the package's), integrated by scipy (RK45,
    rtol 1e-9) under the records' accelerations (linear between samples)."""
    from scipy.integrate import solve_ivp

    uy = Fy / k0
    tx, tz = np.arange(len(hx.acc)) * hx.dt, np.arange(len(hz.acc)) * hz.dt

    def rhs(t, y):
        ux, uz, vx_, vz, zx, zz = y
        cx = beta * np.sign(vx_ * zx) + gamma
        cz = beta * np.sign(vz * zz) + gamma
        dzx = (vx_ - zx * zx * cx * vx_ - zx * zz * cz * vz) / uy
        dzz = (vz - zx * zz * cx * vx_ - zz * zz * cz * vz) / uy
        fx = alpha * k0 * ux + (1 - alpha) * Fy * zx
        fz = alpha * k0 * uz + (1 - alpha) * Fy * zz
        return [vx_, vz, -fx / m - np.interp(t, tx, hx.acc), -fz / m - np.interp(t, tz, hz.acc), dzx, dzz]

    sol = solve_ivp(rhs, (0.0, T), np.zeros(6), method="RK45", rtol=1e-9, atol=1e-12, max_step=2e-3, dense_output=True)
    return sol


@pytest.mark.slow  # ~20-30 s: Python Bouc-Wen sub-steps in four bearings' user functions
def test_bidirectional_bouc_wen_lrb_block_vs_park_wen_ang_reference():
    """The block on two LRB lines with the Bouc-Wen law (n = 2) under the two horizontal records of
    :func:`test_bidirectional_lrb_block_vs_newmark_reference`, 3 s, against a scipy integration of
    the block on the sum law (Park, Wen & Ang 1986 with k0 = 2 K1, Fy = 2 F_y). Measured (peak 1.1 t_r,
    30 u_y): ux / uz max deviation 3.4e-5 / 8.2e-5 of the resultant peak (tolerance 5e-4), shear x / z
    6.3e-5 / 2.5e-4 of its peak (1e-3), energy balance 7.4e-8 (1e-4). The resultant |z| reaches 1
    and stays within 1.00005 (the circle is not exactly invariant when the sgn terms differ)."""
    T, dt = 3.0, 1e-3
    hx, hz = _record(T), _record(T, offset=1.3, scale=0.8)
    lines = (_lrb("A1", law="bouc_wen"), _lrb("A2", law="bouc_wen"))
    res = vx.simulate(_scenario("spatial", lines, duration=T, dt=dt, energy=True, longitudinal=hx, transverse=hz))
    assert res.complete
    law = lines[0].law
    sol = _pwa_block(L * M, 2 * law.k0, 2 * law.My, law.alpha, law.beta, law.gamma, hx, hz, T)
    t = res.time
    y = sol.sol(t)
    ux, uz = res["bearing/A1L/ux_rel"], res["bearing/A1L/uz_rel"]
    peak = np.hypot(y[0], y[1]).max()
    assert peak > 10 * law.theta_y
    assert np.abs(ux - y[0]).max() < 5e-4 * peak
    assert np.abs(uz - y[1]).max() < 5e-4 * peak
    Fx = _line_sum(res, "A1", "shear_force") + _line_sum(res, "A2", "shear_force")
    Fz = _line_sum(res, "A1", "shear_force_z") + _line_sum(res, "A2", "shear_force_z")
    a, k0, Fy = law.alpha, 2 * law.k0, 2 * law.My
    Fx_ref, Fz_ref = a * k0 * y[0] + (1 - a) * Fy * y[4], a * k0 * y[1] + (1 - a) * Fy * y[5]
    Fpk = np.hypot(Fx_ref, Fz_ref).max()
    assert np.abs(Fx - Fx_ref).max() < 1e-3 * Fpk
    assert np.abs(Fz - Fz_ref).max() < 1e-3 * Fpk
    zr = np.hypot(Fx - a * k0 * ux, Fz - a * k0 * uz) / ((1 - a) * Fy)
    assert 0.99 < zr.max() < 1.001
    assert res.meta["energy"]["max_error_over_max_input"] < 1e-4


# ----------------------------------------------------------------------- gap + stopper vs planar
CASES = {
    # a fixed bearing modelled by its key: free within +-1 cm
    "fixed_key": (vx.fixed_bearing(gap=0.01, k_stopper=K_STOP, name="A1"), vx.movable_bearing(mu=0.0, name="A2")),
    # an elastomeric bearing with a side stopper at 3 cm
    "elastomeric_stopper": (vx.elastomeric_bearing(kx=2.0e6, gap=0.03, k_stopper=K_STOP, name="A1"),
                            vx.movable_bearing(mu=0.0, name="A2")),
    # a movable bearing's movement limit (the other line elastomeric)
    "movable_limit": (vx.elastomeric_bearing(kx=2.0e6, name="A1"),
                      vx.movable_bearing(mu=0.0, movement_limit=0.03, k_stopper=K_STOP, name="A2")),
    # a friction bearing with a movement limit
    "friction_limit": (vx.friction_bearing(mu=0.05, k_stick=2.0e8, gap=0.03, k_stopper=K_STOP, name="A1"),
                       vx.movable_bearing(mu=0.0, name="A2")),
}


TOL = {"friction_limit": (1.5e-2, 5e-2)}


@pytest.mark.parametrize("case", list(CASES))
def test_gap_and_stopper_match_planar_in_x(case):
    """The block under 4 s of the longitudinal record. Spatial vs planar: the first closing of the gap
    at the same output step, peak relative displacement, max deviation and line shear (stopper force
    included). Measured (displacement / shear deviation of the peak): fixed key 8.5e-4 / 2.0e-3,
    elastomeric stopper 4.7e-4 / 1.3e-3, movable limit 3.2e-4 / 8.6e-4, friction limit 4.4e-3 / 1.7e-2 (stick-slip
    between impacts); closing times equal. The planar stopper is Exudyn's limit stop
    (CoordinateSpringDamperExt), the spatial one a penalty in the connector's user function (the
    same law). Tolerances (TOL below): 5e-3 / 1e-2, friction 1.5e-2 / 5e-2; closing time within 2
    steps; energy balance 1e-4 (measured <= 3e-5)."""
    b1, b2 = CASES[case]
    h = _record(4.0)
    r2 = vx.simulate(_scenario("planar", (b1, b2), longitudinal=h))
    r3 = vx.simulate(_scenario("spatial", (b1, b2), longitudinal=h))
    assert r2.complete and r3.complete
    line = "A1" if b1.gap is not None else "A2"
    gap = (b1.gap if b1.gap is not None else b2.gap)
    u2, u3 = r2[f"bearing/{line}/ux_rel"], r3[f"bearing/{line}L/ux_rel"]
    peak = np.abs(u2).max()
    assert peak > 1.2 * gap  # the stopper engaged
    t_close = _onset(r2.time, u2, gap)
    assert _onset(r3.time, u3, gap) == pytest.approx(t_close, abs=2.5e-3)
    tol_u, tol_f = TOL.get(case, (5e-3, 1e-2))
    assert np.abs(u3 - u2).max() < tol_u * peak
    F2, F3 = r2[f"bearing/{line}/shear_force"], _line_sum(r3, line, "shear_force")
    assert np.abs(F3 - F2).max() < tol_f * np.abs(F2).max()
    # beyond the gap the line's stopper force is k_stopper (|u| - gap) (split between the two bearings)
    i = int(np.argmax(np.abs(u3)))
    own = 0.0 if case in ("fixed_key", "movable_limit") else None
    if own is not None:
        assert F3[i] == pytest.approx(np.sign(u3[i]) * K_STOP * (abs(u3[i]) - gap), rel=1e-6)
    assert r3.meta["energy"]["max_error_over_max_input"] < 1e-4


def test_transverse_side_stoppers_match_planar_longitudinal():
    """z: both lines on elastomeric bearings with side stoppers at 3 cm (gap in x and z), the spatial
    block under the record as its transverse component, against the planar block with the same
    stoppers in x under it as its longitudinal one (a rigid block: the same 1-DOF gap problem).
    2.5 s: later, repeated impacts on both lines make the block's yaw grow from round-off (measured:
    the A1 / A2 difference of uz is 2e-15 m at 1 s, 9e-7 m at 3 s, 7 cm at 4 s: impact oscillators
    are sensitive to initial conditions, not a modelling error). Measured: uz vs planar ux 1.4e-3 of
    the peak (tolerance 5e-3), A1 / A2 uz difference 6.7e-9 of it (1e-6), line shear 6.7e-3 (2e-2;
    impact force peaks: Exudyn's limit stop vs the penalty of the user function), the gap closes at
    the same step, energy balance 2.7e-5 of the peak input (1e-4)."""
    h = _record(2.5)
    lines = tuple(vx.elastomeric_bearing(kx=2.0e6, gap=0.03, k_stopper=K_STOP, name=n) for n in ("A1", "A2"))
    r2 = vx.simulate(_scenario("planar", lines, duration=2.5, longitudinal=h, energy=False))
    r3 = vx.simulate(_scenario("spatial", lines, duration=2.5, transverse=h, energy=True))
    u2, u3 = r2["bearing/A1/ux_rel"], r3["bearing/A1L/uz_rel"]
    peak = np.abs(u2).max()
    assert peak > 0.032
    assert np.abs(u3 - u2).max() < 5e-3 * peak
    assert np.abs(r3["bearing/A2R/uz_rel"] - u3).max() < 1e-6 * peak  # no yaw yet
    assert _onset(r3.time, u3, 0.03) == pytest.approx(_onset(r2.time, u2, 0.03), abs=2.5e-3)
    Fz = _line_sum(r3, "A1", "shear_force_z") + _line_sum(r3, "A2", "shear_force_z")
    F2 = r2["bearing/A1/shear_force"] + r2["bearing/A2/shear_force"]
    assert np.abs(Fz - F2).max() < 2e-2 * np.abs(F2).max()
    assert r3.meta["energy"]["max_error_over_max_input"] < 1e-4


def test_guided_movable_bearing_stays_tied_in_z_with_a_movement_limit():
    """A movable bearing guided in z (transverse 'fixed', the default) keeps its guide tight: its
    movement limit acts in x only (engine/three_d/bearing.py ``bearing_law``)."""
    from vbi_exudyn.engine.three_d.bearing import bearing_law

    mov = dataclasses.replace(vx.movable_bearing(mu=0.0, movement_limit=0.03), bearing_offsets=Z)
    law = bearing_law(mov, 2, k_stopper=1e9)
    assert (law.gap_x, law.gap_z, law.z_tied, law.x_tied, law.k_stopper) == (0.03, None, True, False, 5e8)
    key = bearing_law(dataclasses.replace(vx.fixed_bearing(gap=0.01), bearing_offsets=Z), 2, k_stopper=1e9)
    assert (key.gap_x, key.gap_z, key.z_tied, key.x_tied) == (0.01, 0.01, False, False)
    free = bearing_law(dataclasses.replace(vx.movable_bearing(mu=0.0, movement_limit=0.03, free="xz"), bearing_offsets=Z), 2)
    assert (free.gap_x, free.gap_z, free.z_tied) == (0.03, 0.03, False)


# ----------------------------------------------------------------------- seat
def test_unseating_stops_the_run_as_in_planar():
    """A roller line with a 8 cm seat next to a soft elastomeric line: the spatial run stops at the
    same step as the planar one, flagged ``meta["stopped"] = "unseated"``, partial results
    (``complete=False``), no exception. Measured: both stop at t = 2.522 s."""
    h = _record(4.0)
    lines = (vx.elastomeric_bearing(kx=2.0e6, name="A1"), vx.movable_bearing(mu=0.0, name="A2", seat_length=0.08))
    r2 = vx.simulate(_scenario("planar", lines, longitudinal=h, energy=False))
    r3 = vx.simulate(_scenario("spatial", lines, longitudinal=h, energy=False))
    assert r2.meta["stopped"] == r3.meta["stopped"] == "unseated"
    assert not r2.complete and not r3.complete
    assert r3.meta["stopped_time"] == pytest.approx(r2.meta["stopped_time"], abs=1.5e-3)
    assert r3.time[-1] < 4.0 - 0.1
    m = r3.meta["bearings"]["A2L"]
    assert m["unseated"] is True and m["time_unseated"] == pytest.approx(r3.meta["stopped_time"], abs=1e-12)
    assert set(r3.meta["unseated_bearings"]) == {"A2L", "A2R"}
    assert abs(r3["bearing/A2L/ux_rel"][-1]) > 0.08


def test_transverse_unseating_stops_the_run():
    """Spatial only: the transverse seat (``seat_width``) of an elastomeric line, under the record as
    the transverse component: the run stops at the first output step where |uz_rel| > seat_width,
    with ``meta["stopped"] = "unseated"``."""
    h = _record(4.0)
    lines = (vx.elastomeric_bearing(kx=2.0e6, name="A1"), vx.elastomeric_bearing(kx=2.0e6, name="A2"))
    res = vx.simulate(_scenario("spatial", lines, transverse=h, energy=False, spatial=({}, {"seat_width": 0.03})))
    assert res.meta["stopped"] == "unseated" and not res.complete
    uz = res["bearing/A2L/uz_rel"]
    first = int(np.argmax(np.abs(uz) > 0.03))
    assert first > 0 and res.meta["stopped_time"] == pytest.approx(res.time[first], abs=1e-12)
    assert res.time[-1] == pytest.approx(res.time[first], abs=1e-12)
    assert res.meta["bearings"]["A1L"]["unseated"] is False


# ----------------------------------------------------------------------- bad input
def test_spatial_rubber_bearing_bad_input_names_the_field():
    bw3 = _lrb("A1", law="bouc_wen", bouc_wen_n=3.0)  # Park, Wen & Ang's bidirectional form is n = 2
    with pytest.raises(SpecError) as e:
        _scenario("spatial", (bw3, vx.movable_bearing(mu=0.0, name="A2")))
    assert e.value.field == "deck.supports[0].law" and "n = 2" in str(e.value)
    with pytest.raises(SpecError) as e:
        _scenario("spatial", (_lrb("A1"), vx.movable_bearing(mu=0.0, name="A2")), spatial=({"transverse": "free"}, {}))
    assert e.value.field == "deck.supports[0].transverse"
