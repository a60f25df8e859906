"""3D vehicles on the 3D deck: static wheel loads, deck torsion from an offset lane (parked and
crossing), static rollover threshold and lateral sliding under slowly increasing lateral ground
acceleration."""
import math

import numpy as np
import pytest

import vbi_exudyn as vx
from vbi_exudyn.records import GroundMotion

G = 9.81
L = 30.0
DECK = dict(EI=1.0e11, EI_lateral=3.0e11, GJ=2.0e10, EA=1.0e11, mass_per_length=12000.0,
            torsional_inertia=1.0e5, width=10.0)
E_LANE = 2.5


def _truck(name="t"):
    base = vx.half_car(name=name, body_mass=12000.0, pitch_inertia=4.0e4, a_front=2.2, a_rear=1.8,
                       k_suspension=(6.0e5, 9.0e5), c_suspension=(1.0e4, 1.5e4), unsprung_mass=(600.0, 1000.0),
                       k_tyre=(2.0e6, 3.5e6), c_tyre=(500.0, 800.0), k_longitudinal=1.0e6, c_longitudinal=1.0e4)
    return base.replace(track_width=2.0, cog_height=1.5, roll_inertia=1.2e4, yaw_inertia=4.5e4,
                            k_lateral=5.0e5, c_lateral=5.0e3)


def _deck(**kw):
    return vx.DeckSpec(space="spatial", spans=(L,), lanes=(vx.Lane(name="L", offset_z=-E_LANE), vx.Lane(name="R", offset_z=E_LANE)),
                         **{**DECK, **kw})


def _axle_loads(v, pitch_compliance=True):
    """Static axle loads [N]: lever rule of the body plus the unsprung weights.

    With ``pitch_compliance`` the body pitches on its (series suspension + tyre) springs about its
    road-level horizontal restraint, which moves the centre of mass by (h - r_w) psi towards the
    softer axle relative to the wheels (fixed point of the two-spring statics, numpy).
    """
    b = v
    a_f, a_r = b.axles[0].x, -b.axles[1].x
    W = b.body_mass * G
    k = [1.0 / (1.0 / ax.k_suspension + 1.0 / ax.k_tyre) for ax in b.axles]
    d = 0.0
    for _ in range(50 if pitch_compliance else 0):
        Ff, Fr = W * (a_r + d) / (a_f + a_r), W * (a_f - d) / (a_f + a_r)
        psi = (Ff / k[0] - Fr / k[1]) / (a_f + a_r)  # nose-down pitch
        d = (v.cog_height - v.wheel_radius) * psi
    return np.array([W * (a_r + d) / (a_f + a_r) + b.axles[0].unsprung_mass * G,
                     W * (a_f - d) / (a_f + a_r) + b.axles[1].unsprung_mass * G])


def _torsion_static(x, loads, xs, e):
    """Rotation about x of a fork-supported span under torques T_i = F_i e at x_i (St Venant)."""
    th = 0.0
    for F, a in zip(loads, xs):
        T = F * e
        th += T * (x * (L - a) if x <= a else a * (L - x)) / (DECK["GJ"] * L)
    return th


def test_static_wheel_loads_and_offset_lane_torsion():
    """Parked truck in the right lane (z = +2.5 m), deck weightless: wheel loads vs the statics of
    the body on its springs (lever rule + pitch compliance) within 0.1 % for left/right halves
    (measured 0.012 %; the plain lever rule differs by 0.31 %), midspan torsion vs the
    fork-supported torsion statics within 1 % (measured 0.004 %)."""
    v = _truck()
    pl = vx.VehiclePlacement(vehicle=v, lane="R", position=17.2)
    sc = vx.Scenario(deck=_deck(), vehicles=(pl,), duration=0.05, dt=1e-3, deck_self_weight=False,
                       outputs=vx.OutputSpec(deck_points=(15.0,)))
    res = vx.simulate(sc)
    ref = _axle_loads(v)
    wl = res.meta["static_wheel_loads"]["t"]
    for i in range(2):
        for s in "LR":
            assert abs(wl[f"axle{i + 1}{s}"] / (0.5 * ref[i]) - 1) < 1e-3, (i, s, wl, ref)
    th_ref = _torsion_static(15.0, ref, [17.2, 13.2], E_LANE)
    th = res["deck/x=15/torsion"][0]
    assert abs(th / th_ref - 1) < 0.01, f"torsion {th:.6e} vs statics {th_ref:.6e} ({th / th_ref - 1:+.3%})"
    # a right lane (z > 0) twists the deck positively (right-hand rule about +x) and lowers the right side
    assert th > 0
    # the truck's right wheels (driver's view, travelling +x) are at larger z
    z = {s: res[f"vehicle/t/axle1{s}/z"][0] for s in "LR"}
    assert z["R"] > z["L"] and abs(z["R"] - (E_LANE + 1.0)) < 1e-3, z


def test_reverse_direction_swaps_left_and_right():
    """A truck travelling towards -x has its right wheels at smaller z."""
    v = _truck()
    pl = vx.VehiclePlacement(vehicle=v, lane="L", position=12.8, direction=-1)
    res = vx.simulate(vx.Scenario(deck=_deck(), vehicles=(pl,), duration=0.01, dt=1e-3))
    assert res["vehicle/t/axle1R/z"][0] < res["vehicle/t/axle1L/z"][0]
    assert abs(res["vehicle/t/axle1R/z"][0] - (-E_LANE - 1.0)) < 1e-3


def test_crossing_offset_lane_torsion_matches_statics():
    """Truck crawling (2 m/s) over the span in the right lane: the peak midspan torsion equals the
    static influence-line peak within 1 % (measured -0.005 %), and the torsion history follows the
    influence line within 3 % of its peak throughout (measured 0.26 %). The longitudinal tyre
    damper does not brake the truck (travel-speed compensation): body x follows the travel law."""
    v = _truck()
    speed = 2.0
    pl = vx.VehiclePlacement(vehicle=v, lane="R", entry_time=0.25, speed=vx.SpeedProfile.constant(speed))
    T = (L + v.wheelbase) / speed + 0.5
    sc = vx.Scenario(deck=_deck(damping_ratio=0.02, elements_per_span=20), vehicles=(pl,), duration=T, dt=5e-3,
                       deck_self_weight=False, outputs=vx.OutputSpec(deck_points=(15.0,)))
    res = vx.simulate(sc)
    t = res.time
    loads = _axle_loads(v)
    x1 = res["vehicle/t/axle1R/x"]
    x2 = res["vehicle/t/axle2R/x"]
    on = lambda x: (x >= 0) & (x <= L)  # noqa: E731
    th_ref = np.array([_torsion_static(15.0, [loads[0] * on(a), loads[1] * on(b)], [a, b], E_LANE) for a, b in zip(x1, x2)])
    th = res["deck/x=15/torsion"]
    dev_peak = th.max() / th_ref.max() - 1
    assert abs(dev_peak) < 0.01, f"peak torsion {th.max():.5e} vs statics {th_ref.max():.5e} ({dev_peak:+.2%})"
    dev_hist = np.abs(th - th_ref).max() / th_ref.max()
    assert dev_hist < 0.03, f"history deviation {dev_hist:.2%} of the peak"
    assert t[-1] == pytest.approx(T)
    x_body = res["vehicle/t/body/x"]
    x_law = x1 - v.axles[0].x
    assert np.abs(x_body - x_law).max() < 0.01, np.abs(x_body - x_law).max()


def v_threshold():
    """b / (2h) of the ramp-test vehicle (track 2.0 m, centre of mass 1.6 m, no unsprung mass)."""
    return 2.0 / (2 * 1.6)


def _ramp_scenario(mu, j, a_stop):
    deck = vx.DeckSpec(space="spatial", spans=(12.0,), EI=1e11, EI_lateral=1e11, GJ=1e11, EA=1e12, mass_per_length=1.0e4,
                         torsional_inertia=1.0e5, width=8.0, lanes=(vx.Lane(name="C", offset_z=0.0, width=4.0),),
                         elements_per_span=4, damping_ratio=0.02)
    # stiff suspension / tyres: the closed form b / (2h) is that of a rigid vehicle
    base = vx.half_car(name="v", body_mass=1.0e4, pitch_inertia=3.0e4, a_front=2.0, a_rear=2.0,
                       k_suspension=(4e7, 4e7), c_suspension=(2e5, 2e5), unsprung_mass=(0.0, 0.0), k_tyre=(0, 0),
                       k_longitudinal=4e7, c_longitudinal=2e5, tyre_friction=mu)
    v = base.replace(track_width=2.0, cog_height=1.6, roll_inertia=1.0e4, yaw_inertia=3.5e4,
                         k_lateral=2e7, c_lateral=1e5)
    T = a_stop / j
    t = np.arange(0.0, T + 1.0, 0.01)
    ex = vx.Excitation.uniform(transverse=GroundMotion(acc=j * t, dt=0.01, name="lateral ramp"))
    sc = vx.Scenario(deck=deck, vehicles=(vx.VehiclePlacement(vehicle=v, lane="C", position=8.0),), duration=T,
                       dt=2e-3, excitation=ex)
    return v, sc


WHEELS = ("axle1L", "axle1R", "axle2L", "axle2R")


def test_rollover_threshold():
    """Lateral ground acceleration ramped at 1 m/s^3 towards +z: the inner (+z, right) wheels lift
    when a = g b / (2 h) within 3 % (measured -0.19 %), the outer wheels stay down, and no
    wheel slides gross (mu = 2)."""
    j = 1.0
    v, sc = _ramp_scenario(mu=2.0, j=j, a_stop=1.02 * G * v_threshold())
    res = vx.simulate(sc)
    a_ref = G * v.rollover_threshold
    assert abs(v.rollover_threshold - 0.625) < 1e-12
    lo = res["vehicle/v/axle1R/lift_off"]
    assert lo.max() == 1.0, "the inner wheels never lifted"
    a_lift = res["ground/default/az"][np.argmax(lo > 0.5)]
    assert abs(a_lift / a_ref - 1) < 0.03, f"lift-off at {a_lift / G:.4f} g vs b/(2h) = {a_ref / G:.4f} g"
    assert res["vehicle/v/axle2R/lift_off"].max() == 1.0
    for w in ("axle1L", "axle2L"):
        assert res[f"vehicle/v/{w}/lift_off"].max() == 0.0
        assert res[f"vehicle/v/{w}/contact_force"].min() > 0
    # the lifted wheels carry nothing; the roll is towards the outer side (negative about +x)
    assert res["vehicle/v/axle1R/contact_force"][-1] == 0.0
    assert res["vehicle/v/body/roll"].min() < 0
    saf = res.meta["vehicle_safety"]["v"]
    assert abs(saf["first_lift_off_time"] - a_lift / j) < 2 * sc.dt
    assert saf["overturn_angle"] == pytest.approx(math.atan(1.0 / 1.6)) and not saf["overturned"]


@pytest.mark.parametrize("iterate", [False, True])
def test_sliding_before_rollover_at_mu_g(iterate):
    """mu = 0.3 < b/(2h) = 0.625: all four tyres slide in the same step first when the lateral
    ground acceleration reaches mu g, within 3 % (measured +0.56 % with the slip committed per
    step, +0.42 % with iterated steps); no wheel lifts."""
    mu, j = 0.3, 1.0
    _, sc = _ramp_scenario(mu=mu, j=j, a_stop=1.1 * mu * G)
    sc = sc.replace(iterate_tyre_slip=iterate)
    res = vx.simulate(sc)
    slip = np.array([res[f"vehicle/v/{w}/lateral_slip"] for w in WHEELS])
    all_slide = np.all(np.abs(np.diff(slip, axis=1)) > 1e-12, axis=0)
    assert all_slide.any(), "the vehicle never slid"
    a_slide = res["ground/default/az"][np.argmax(all_slide) + 1]
    assert abs(a_slide / (mu * G) - 1) < 0.03, f"gross sliding at {a_slide / G:.4f} g vs mu = {mu}"
    for w in WHEELS:
        assert res[f"vehicle/v/{w}/lift_off"].max() == 0.0
    # the vehicle slides towards -z relative to the ground (it lags behind the accelerating deck)
    assert np.all(slip[:, -1] < 0)
    assert res.meta["tyre_slide_events"] > 0


def test_rigid_vehicle_modes_vs_numpy_rigid_body_on_springs():
    """Six rigid-body modes (bounce, pitch, roll, yaw, lateral, longitudinal coupled) of a vehicle
    without unsprung masses parked on a very stiff deck vs an independent numpy model: a rigid body
    (Tait-Bryan angles, scipy Rotation) on four linear Cartesian springs at road level under
    gravity, equilibrium by Newton and stiffness by finite differences of the exact potential
    energy (so the destabilising m g h roll/pitch terms are included). Within 0.5 %; measured
    < 0.01 % for all six."""
    from scipy.linalg import eigh
    from scipy.spatial.transform import Rotation

    base = vx.half_car(name="v", body_mass=12000.0, pitch_inertia=4.0e4, a_front=2.2, a_rear=1.8,
                       k_suspension=(6e5, 9e5), c_suspension=(0, 0), unsprung_mass=(0, 0), k_tyre=(0, 0),
                       k_longitudinal=1e6)
    v = base.replace(track_width=2.0, cog_height=1.5, roll_inertia=1.2e4, yaw_inertia=4.5e4, k_lateral=5e5)
    d = vx.DeckSpec(space="spatial", spans=(12.0,), EI=1e13, EI_lateral=1e13, GJ=1e13, EA=1e13, mass_per_length=1e4,
                      torsional_inertia=1e5, width=8.0, lanes=(vx.Lane(name="C", offset_z=0.0, width=4.0),),
                      elements_per_span=4)
    md = vx.compile_scenario(vx.Scenario(deck=d, vehicles=(vx.VehiclePlacement(vehicle=v, lane="C", position=8.2),),
                                              duration=0.01, dt=1e-3)).modes(8)
    f_model = np.sort([f for f, k in zip(md.frequencies, md.kinds) if k == "vehicle"])

    h, b = 1.5, 1.0
    pts = [np.array(p) for p in ((2.2, -h, -b), (2.2, -h, b), (-1.8, -h, -b), (-1.8, -h, b))]
    ks = [np.array([5e5, 3e5, 5e5])] * 2 + [np.array([5e5, 4.5e5, 5e5])] * 2
    I6 = np.eye(6)

    def V(q):
        R = Rotation.from_euler("xyz", q[3:]).as_matrix()
        e = sum(0.5 * s @ (k * s) for s, k in ((q[:3] + R @ r - np.array([r[0], 0.0, r[2]]), k) for r, k in zip(pts, ks)))
        return e + 12000.0 * G * q[1]

    def grad(q, s=1e-6):
        return np.array([(V(q + s * I6[i]) - V(q - s * I6[i])) / (2 * s) for i in range(6)])

    def hess(q, s=1e-5):
        H = np.array([(grad(q + s * I6[i]) - grad(q - s * I6[i])) / (2 * s) for i in range(6)])
        return 0.5 * (H + H.T)

    q = np.array([0.0, h, 0.0, 0.0, 0.0, 0.0])
    for _ in range(20):
        dq = np.linalg.solve(hess(q), -grad(q))
        q += dq
        if np.abs(dq).max() < 1e-12:
            break
    w2 = eigh(hess(q), np.diag([12000.0] * 3 + [1.2e4, 4.5e4, 4.0e4]), eigvals_only=True)
    f_ref = np.sort(np.sqrt(np.abs(w2)) / (2 * np.pi))
    assert len(f_model) == 6
    dev = np.abs(f_model / f_ref - 1)
    assert dev.max() < 0.005, list(zip(f_model, f_ref))


def test_overturning_flagged_beyond_threshold():
    """Ramped on to 1.4 b/(2h): the vehicle lifts at the threshold (3 %) and then rolls past the
    static overturning angle atan(b / 2h); ``meta['vehicle_safety']`` flags it."""
    v, sc = _ramp_scenario(mu=2.0, j=1.0, a_stop=1.4 * G * v_threshold())
    res = vx.simulate(sc)
    saf = res.meta["vehicle_safety"]["v"]
    assert saf["overturned"] and saf["max_abs_roll"] > saf["overturn_angle"]
    j = 1.0  # the ground acceleration is j t
    assert abs(saf["first_lift_off_time"] * j / (G * v.rollover_threshold) - 1) < 0.03
