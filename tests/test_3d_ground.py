"""Three-component ground motion in 3D: incidence rotation, transverse support excitation of the
deck vs modal superposition, bad incidence angles."""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import vbi_exudyn as vx
from vbi_exudyn.records import GroundMotion

L = 30.0
DECK = dict(EI=1.0e11, EI_lateral=3.0e11, GJ=2.0e10, EA=1.0e11, mass_per_length=12000.0,
            torsional_inertia=1.0e5, width=10.0)


def _burst(f, amp, T=3.0, dt=0.005, name="burst"):
    t = np.arange(0.0, T + 1.0, dt)
    env = np.clip(t / 0.5, 0, 1) * np.clip((T - t) / 0.5, 0, 1)
    return GroundMotion(acc=amp * env * np.sin(2 * np.pi * f * t), dt=dt, name=name)


def test_incidence_rotates_the_horizontal_components():
    """u_x = H1 cos(th) - H2 sin(th), u_z = H1 sin(th) + H2 cos(th) on the ground node; the vertical
    component goes to y. The ground driver (engine/ground_motion.py, as planar) prescribes the
    displacement whose generalized-alpha acceleration is the record: the accelerations are the
    rotated record up to the driver's start-up correction (measured 4.5e-4 m/s^2 =
    1.5e-4 of PGA, at t < 0.2 s; tolerance 2e-3 m/s^2), the displacements within O(dt^2) of its exact integral
    (measured 7.5e-6 m at dt = 5 ms; before, the exact integral to 1e-12 m, with accelerations that
    zig-zagged about the record)."""
    h1, h2, vert = _burst(2.0, 3.0, name="h1"), _burst(1.3, 2.0, name="h2"), _burst(4.0, 1.0, name="v")
    th = 30.0
    d = vx.DeckSpec(space="spatial", spans=(L,), elements_per_span=4, **DECK)
    ex = vx.Excitation.uniform(longitudinal=h1, transverse=h2, vertical=vert, incidence_deg=th)
    res = vx.simulate(vx.Scenario(deck=d, duration=1.0, dt=5e-3, excitation=ex, deck_self_weight=False))
    t = res.time
    u1, u2, uv = h1.at(t).disp, h2.at(t).disp, vert.at(t).disp
    c, s = math.cos(math.radians(th)), math.sin(math.radians(th))
    assert np.abs(res["ground/default/ux"] - (c * u1 - s * u2)).max() < 3e-5
    assert np.abs(res["ground/default/uz"] - (s * u1 + c * u2)).max() < 3e-5
    assert np.abs(res["ground/default/uy"] - uv).max() < 3e-5
    a1, a2, av = h1.at(t).acc, h2.at(t).acc, vert.at(t).acc
    assert np.abs(res["ground/default/ax"] - (c * a1 - s * a2)).max() < 2e-3
    assert np.abs(res["ground/default/az"] - (s * a1 + c * a2)).max() < 2e-3
    assert np.abs(res["ground/default/ay"] - av).max() < 2e-3


def test_incidence_90_equals_transverse_component():
    """H1 at 90 degrees drives the bridge exactly like the same record given as the transverse
    component at 0 degrees (deck midspan uz, 1e-9 relative)."""
    gm = _burst(3.0, 2.0)
    d = vx.DeckSpec(space="spatial", spans=(L,), elements_per_span=6, damping_ratio=0.02, **DECK)
    r90 = vx.simulate(vx.Scenario(deck=d, duration=1.0, dt=5e-3, deck_self_weight=False,
                                       excitation=vx.Excitation.uniform(longitudinal=gm, incidence_deg=90.0)))
    r0 = vx.simulate(vx.Scenario(deck=d, duration=1.0, dt=5e-3, deck_self_weight=False,
                                      excitation=vx.Excitation.uniform(transverse=gm)))
    a, b = r90["deck/x=15/uz"], r0["deck/x=15/uz"]
    assert np.abs(a - b).max() <= 1e-9 * np.abs(b).max() + 1e-15
    assert np.abs(r90["deck/x=15/ux"] - r0["deck/x=15/ux"]).max() < 1e-12  # axial shortening of the bent deck only


def _modal_relative_midspan(t_out, ag, f_n):
    """Relative lateral midspan displacement of a simply supported beam under transverse support
    acceleration: sum over odd modes of phi_n(L/2) Gamma_n q_n, Gamma_n = 4/(n pi),
    q'' + 2 zeta w q' + w^2 q = -a_g (scipy solve_ivp, rtol 1e-10)."""
    out = np.zeros_like(t_out)
    for n, (f, z) in f_n.items():
        w = 2 * np.pi * f
        sol = solve_ivp(lambda t, y, z=z, w=w: [y[1], -ag(t) - 2 * z * w * y[1] - w * w * y[0]], (0, t_out[-1]), [0.0, 0.0],
                        t_eval=t_out, rtol=1e-10, atol=1e-14, max_step=2e-3)
        out += math.sin(n * math.pi / 2) * 4 / (n * math.pi) * sol.y[0]
    return out


def test_transverse_excitation_vs_modal_superposition():
    """Deck on transversely fixed forks under a 6 Hz transverse burst (first lateral mode 8.7 Hz):
    the peak relative lateral midspan displacement agrees with modal superposition of modes 1, 3, 5
    (closed-form frequencies, strain-rate damping zeta_n = beta w_n / 2) within 2 % (measured
    -0.8 %: the elements' lateral frequencies are +0.3 % high)."""
    gm = _burst(6.0, 2.0)
    d = vx.DeckSpec(space="spatial", spans=(L,), elements_per_span=20, damping_ratio=0.02, **DECK)
    res = vx.simulate(vx.Scenario(deck=d, duration=3.0, dt=2e-3, deck_self_weight=False,
                                       excitation=vx.Excitation.uniform(transverse=gm)))
    rel = res["deck/x=15/uz"] - res["ground/default/uz"]
    beta = d.stiffness_damping_coefficient
    EI, GA, m = DECK["EI_lateral"], d.shear_stiffness, DECK["mass_per_length"]
    fn = {}
    for n in (1, 3, 5):
        k = n * math.pi / L
        f = k**2 * math.sqrt(EI / m / (1 + EI * k**2 / GA)) / (2 * math.pi)
        fn[n] = (f, beta * 2 * math.pi * f / 2)
    ref = _modal_relative_midspan(res.time, lambda t: np.interp(t, gm.time, gm.acc), fn)
    dev = np.abs(rel).max() / np.abs(ref).max() - 1
    assert abs(dev) < 0.02, f"peak {np.abs(rel).max():.5e} vs modal {np.abs(ref).max():.5e} ({dev:+.2%})"


@pytest.mark.parametrize("angle", [-1.0, 360.5, "east"])
def test_bad_incidence_angle(angle):
    with pytest.raises(vx.SpecError, match="incidence_deg"):
        vx.GroundExcitation(longitudinal=_burst(1.0, 1.0), incidence_deg=angle)
