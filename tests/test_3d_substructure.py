"""3D piers with biaxial base hinges and 3D bearings, each against an independent reference.

Systems are built by ``tests/reference/rig_3d.py::run_test_rig`` (on the substructure builder's interface): one moving ground node
(prescribed displacement = exact integral of the record), rigid piers on it, and a lumped deck mass
on every bearing. References:

* hinge responses: OpenSeesPy SDOF (Steel01, Newmark average acceleration, tests/reference/opensees_sdof.py)
  of the rigid pier's equivalent SDOF in the cap displacement u = H theta (see ``_sdof``);
* friction: a Moreau-type fine-step integrator of the rigid-plastic 2D Coulomb block written here;
* frequencies: closed-form SDOF / 2-DOF eigenvalues;
* coupled hinge and friction laws: the 1D Bilinear law along a fixed direction, and direct algebra.
Measured deviations are quoted in each test docstring.
"""
import math

import numpy as np
import pytest

from vbi_exudyn.errors import SpecError
from vbi_exudyn.hysteresis import Bilinear, Elastic
from vbi_exudyn.hysteresis import base as hb
from vbi_exudyn.hysteresis import biaxial as hbx
from vbi_exudyn.specs import PierSpec, SupportSpec, elastomeric_bearing, fixed_bearing, friction_bearing, movable_bearing
from reference.rig_3d import run_test_rig

G = 9.80665
H, M_COL, CAP, MD = 10.0, 5000.0, 1.0e5, 2.0e5   # pier height, column mass per length, cap, deck mass
J_CAP = (2.0e5, 1.0e4, 4.0e5)                      # cap rotary inertia about (x, y, z) [kg m^2]
B, DT, DURATION = 0.02, 0.002, 20.0


def _j_base(axis):
    """Pier rotary inertia about the base, axis 'x' (transverse) or 'z' (longitudinal) [kg m^2]."""
    return M_COL * H * H**2 / 3.0 + CAP * H**2 + J_CAP[0 if axis == "x" else 2]


def _law(axis, T0, fy_ratio):
    """Bilinear hinge giving period T0 and yield moment fy_ratio * m_eq g H in that bending plane."""
    m_eq = _j_base(axis) / H**2 + MD
    k_lat = m_eq * (2 * np.pi / T0) ** 2
    return Bilinear(k0=k_lat * H**2, My=fy_ratio * m_eq * G * H, b=B)


LAW_X = _law("x", 0.7, 0.25)   # transverse bending (moment about x)
LAW_Z = _law("z", 0.8, 0.20)   # longitudinal bending (moment about z)


def _spatial_pier(**kw):
    """The spatial PierSpec of these tests: rigid unless ``kind`` says otherwise, 16 elements when
    flexible (the values the tests were measured with); EI and EA of a rigid pier only set reference
    values (a rigid pier has no elastic column)."""
    kw.setdefault("kind", "rigid")
    kw.setdefault("elements", 16)
    kw.setdefault("EI", 1.0e10)
    kw.setdefault("EA", 1.0e11)
    return PierSpec(**kw)


def _pier(**kw):
    if "biaxial_hinge" not in kw:
        kw.setdefault("hinge_transverse", LAW_X)
        kw.setdefault("hinge", LAW_Z)
    return _spatial_pier(height=H, mass_per_length=M_COL, cap_mass=CAP, cap_inertia=J_CAP, **kw)


def _sdof(axis, law, ag, dt_rec, duration):
    """OpenSees equivalent SDOF of the rigid pier + deck in the cap displacement u = H theta.

    m = J_base / H^2 + M_deck, load -L a_g with L = m_col / 2 + cap + M_deck, k = k0 / H^2, Fy = My / H."""
    from reference.opensees_sdof import sdof_steel01

    m_eq = _j_base(axis) / H**2 + MD
    L = M_COL * H / 2.0 + CAP + MD
    n = int(round(duration / dt_rec)) + 1
    return sdof_steel01(m_eq, law.k0 / H**2, law.My / H, law.b, 0.0, (L / m_eq) * ag[:n], dt_rec, DT)


def _el_centro(records):
    from reference.opensees_sdof import read_peer_at2

    dt_rec, acc = read_peer_at2(records / "elcentro1940_NS_IELC180_PEERold.AT2")
    return dt_rec, acc[: int(DURATION / dt_rec) + 1] * G


@pytest.fixture(scope="module")
def el_centro():
    """(dt_record, ground acceleration [m/s^2]) for the cross-checks, a record the package always has:
    FEMA P695 far-field #22, Friuli 1976, Tolmezzo, A-TMZ270 (as recorded, PGA 0.31 g at 3.9 s, dt 5 ms;
    the fema-p695 package), first 20 s: like El Centro 1940 NS (0.31 g at 2.2 s), on which these checks
    were first measured, it is strong from its first seconds.  El Centro itself is an extra check below."""
    pytest.importorskip("openseespy.opensees")
    from vbi_exudyn.records import fema_p695_set

    gm = next(g for g in fema_p695_set("far_field") if g.component.endswith("A-TMZ270"))
    return gm.dt, np.array(gm.acc[: int(round(DURATION / gm.dt)) + 1])


def _rig(ground_acc, dt_rec, pier=None, support=None, duration=DURATION, hinge_user_function="python"):
    return run_test_rig(piers={"P1": (pier or _pier(), 0.0)},
                        bearings=[("B1", support or fixed_bearing(), 0.0, 0.0, "P1", MD)],
                        ground_acc=ground_acc, dt_record=dt_rec, dt=DT, duration=duration,
                        hinge_user_function=hinge_user_function)


def _hmeta(r, hinge):
    """meta["hinges"]["P1"] of the longitudinal-plane hinge ('hinge', the 2D keys at the top level) or of the
    transverse one ('hinge_transverse': the nested "transverse" entry), vbi_exudyn.schema."""
    h = r.meta["hinges"]["P1"]
    return h if hinge == "hinge" else h["transverse"]


def _compare(u, t, t_ref, u_ref):
    """(peak rel. error, residual error / peak, max |du| / peak)."""
    ur = np.interp(t, t_ref, u_ref)
    pk = np.abs(u_ref).max()
    return np.abs(u).max() / pk - 1.0, (u[-1] - ur[-1]) / pk, np.abs(u - ur).max() / pk


@pytest.mark.parametrize("axis, uf", [("x", "python"), ("z", "python"), ("x", "symbolic")])
def test_rigid_pier_one_direction_vs_opensees_sdof(el_centro, axis, uf):
    """(1) The record (FEMA P695 #22 A-TMZ270) along x only (longitudinal hinge, moment about z) and along z
    only (transverse hinge, moment about x) vs the OpenSees SDOF, required within 1 % of the peak.
    Measured (dt = 2 ms, 20 s): x: peak +4.8e-5, residual +2.0e-5 of the peak, max |du| 1.4e-4 of the peak
    (ductility 2.48); z: peak +9.1e-5, residual +1.2e-4, max |du| 1.8e-4 (ductility 2.26). El Centro 1940 NS
    gave x: +9.7e-5 / -7.3e-5 / 1.6e-4 (ductility 2.33), z: -1.2e-4 / +2.3e-5 / 1.5e-4 (2.25).
    The other direction stays exactly at rest. The symbolic hinge user function gives the same result."""
    dt_rec, ag = el_centro
    r = _rig({axis: ag}, dt_rec, hinge_user_function=uf)
    c = r.channels
    hinge, law, other = ("hinge", LAW_Z, "z") if axis == "x" else ("hinge_transverse", LAW_X, "x")
    u = c[f"pier/P1/top/u{axis}_rel"]
    t_ref, u_ref = _sdof("z" if axis == "x" else "x", law, ag, dt_rec, DURATION)
    e_pk, e_res, e_max = _compare(u, r.time, t_ref, u_ref)
    print(f"[{axis}, {uf}] peak {np.abs(u).max():.6f} vs {np.abs(u_ref).max():.6f} m ({e_pk:+.2e}), residual {e_res:+.2e}, "
          f"max |du| {e_max:.2e} of the peak; ductility {_hmeta(r, hinge)['ductility']:.2f}")
    assert 1.5 < _hmeta(r, hinge)["ductility"] < 8.0  # the hinge really yields
    assert abs(e_pk) < 0.01 and abs(e_res) < 0.01 and e_max < 0.01
    assert np.abs(c[f"pier/P1/top/u{other}_rel"]).max() < 1e-12
    assert _hmeta(r, "hinge" if hinge == "hinge_transverse" else "hinge_transverse")["ductility"] == 0.0
    # geometry and signs: theta_z > 0 moves the cap to -x, theta_x > 0 moves it to +z
    th = c[f"pier/P1/{hinge}/rotation"]
    expected = -H * np.sin(th) if axis == "x" else H * np.sin(th)
    np.testing.assert_allclose(u, expected, atol=1e-9 * np.abs(u).max())
    # hinge channels follow the 1D law driven by the recorded rotations
    np.testing.assert_allclose(c[f"pier/P1/{hinge}/moment"], hb.response(law, th), rtol=0, atol=1e-9 * law.My)
    assert c[f"pier/P1/{hinge}/dissipated_energy"][-1] > 0
    meta = _hmeta(r, hinge)
    # residual = the committed plastic rotation at the end (issue 14), not the last total rotation
    assert meta["residual_rotation"] == c[f"pier/P1/{hinge}/plastic_rotation"][-1]
    assert meta["rotation_ductility"] == meta["ductility"]
    assert meta["dissipated_energy"] == c[f"pier/P1/{hinge}/dissipated_energy"][-1]
    assert np.abs(c[f"bearing/B1/u{axis}_rel"]).max() < 1e-12


def test_takeda_hinge_in_3d_follows_the_numpy_law(el_centro):
    """Any 2D hinge law works per direction: a modified-Takeda transverse hinge (moment about x) under El Centro
    along z; the recorded moment equals the numpy Takeda reference driven by the recorded rotations
    (the engine commits once per converged step), to 1e-9 My. Measured: bit-identical (ductility 2.26; 2.73 under El Centro)."""
    from vbi_exudyn.hysteresis import Takeda

    dt_rec, ag = el_centro
    law = Takeda(k0=LAW_X.k0, My=LAW_X.My, b=0.02)
    r = _rig({"z": ag}, dt_rec, pier=_pier(hinge_transverse=law), duration=8.0)
    th, m = r.channels["pier/P1/hinge_transverse/rotation"], r.channels["pier/P1/hinge_transverse/moment"]
    dev = np.abs(m - hb.response(law, th)).max() / law.My
    print(f"Takeda: ductility {_hmeta(r, 'hinge_transverse')['ductility']:.2f}, max |M - M_ref| {dev:.1e} My")
    assert _hmeta(r, "hinge_transverse")["ductility"] > 1.5
    assert dev < 1e-9


def test_rigid_pier_45_degrees_uncoupled_hinges_superpose(el_centro):
    """(2) The record at 45 deg (a cos45 in x, a sin45 in z) with two uncoupled bilinear hinges equals the two
    1D OpenSees SDOF responses to the components, within 1 % of the peak. Superposition holds only because
    the hinges are uncoupled, the rigid pier's principal axes are x and z (no inertia products; its two
    planes may differ, as here: other laws and cap inertias) and the rotations stay small: the Tait-Bryan
    kinematics and gyroscopic terms couple the directions at second order (u_x = -H sin theta_z,
    u_z = H cos theta_z sin theta_x); a coupled hinge law breaks it at first order.
    Measured: x peak +7.1e-5, max |du| 1.4e-4 of the peak; z peak -1.2e-4, max |du| 3.0e-4 (El Centro:
    x +3.1e-5 / 9.0e-5, z +1.6e-4 / 2.4e-4)."""
    dt_rec, ag = el_centro
    c45 = math.cos(math.pi / 4)
    r = _rig({"x": c45 * ag, "z": c45 * ag}, dt_rec)
    for axis, law, plane in (("x", LAW_Z, "z"), ("z", LAW_X, "x")):
        u = r.channels[f"pier/P1/top/u{axis}_rel"]
        t_ref, u_ref = _sdof(plane, law, c45 * ag, dt_rec, DURATION)
        e_pk, e_res, e_max = _compare(u, r.time, t_ref, u_ref)
        print(f"[45 deg, {axis}] peak {np.abs(u).max():.6f} vs {np.abs(u_ref).max():.6f} m ({e_pk:+.2e}), "
              f"residual {e_res:+.2e}, max |du| {e_max:.2e}")
        assert abs(e_pk) < 0.01 and abs(e_res) < 0.01 and e_max < 0.01


def test_coupled_circular_hinge_45_degrees_is_the_1d_law_along_the_diagonal(el_centro):
    """(2b) A coupled CircularBilinear hinge (isotropic k0, My, b) under the full record along the 45 deg
    diagonal moves on that diagonal, and its diagonal displacement equals the 1D OpenSees SDOF (Steel01 with
    the same k0, My, b) under the full record, within 1 % of the peak. Measured: peak +9.0e-5, residual
    +1.2e-4, max |du| 1.8e-4 of the peak (El Centro: -1.2e-4, +1.5e-5, 1.5e-4); the off-diagonal motion
    stays below 1e-3 of the peak (measured 2.9e-5; El Centro below 1e-5)."""
    dt_rec, ag = el_centro
    # an isotropic pier: equal cap inertia about x and z so both bending planes have the same SDOF
    pier = _spatial_pier(height=H, mass_per_length=M_COL, cap_mass=CAP, cap_inertia=(J_CAP[0], J_CAP[1], J_CAP[0]),
                      biaxial_hinge=hbx.CircularBilinear(k0=LAW_X.k0, My=LAW_X.My, b=B))
    c45 = math.cos(math.pi / 4)
    r = _rig({"x": c45 * ag, "z": c45 * ag}, dt_rec, pier=pier)
    ux, uz = r.channels["pier/P1/top/ux_rel"], r.channels["pier/P1/top/uz_rel"]
    diag = (ux + uz) / math.sqrt(2.0)  # relative displacement along the diagonal of the ground motion
    t_ref, u_ref = _sdof("x", LAW_X, ag, dt_rec, DURATION)
    e_pk, e_res, e_max = _compare(diag, r.time, t_ref, u_ref)
    print(f"[coupled 45 deg] peak {np.abs(diag).max():.6f} vs {np.abs(u_ref).max():.6f} m ({e_pk:+.2e}), "
          f"residual {e_res:+.2e}, max |du| {e_max:.2e}; off-diagonal {np.abs(ux - uz).max():.2e} m")
    assert abs(e_pk) < 0.01 and abs(e_res) < 0.01 and e_max < 0.01
    assert np.abs(ux - uz).max() < 1e-3 * np.abs(diag).max()
    h = r.meta["hinges"]["P1"]
    assert h["resultant_ductility"] > 1.5 and h["transverse"]["dissipated_energy"] > 0
    # a diagonal path splits the dissipated energy equally between the components
    assert h["transverse"]["dissipated_energy"] == pytest.approx(h["dissipated_energy"], rel=1e-3)
    assert h["total_dissipated_energy"] == pytest.approx(h["transverse"]["dissipated_energy"] + h["dissipated_energy"])


# ------------------------------------------------------------------------------------------------ friction
MU, M_BLOCK, STICK = 0.1, 5.0e4, 1e-6


def _rigid_plastic_block_2d(t, ag_x, ag_z, mu, g, h, ag_y=None):
    """Slip (x, z) of a rigid block on a circular Coulomb surface under ground acceleration.

    Moreau time stepping with step h: v_tr = v - a_g h; the friction impulse is bounded by mu (g + a_gy) h, so
    v = 0 if |v_tr| <= mu (g + a_gy) h, else v = v_tr (1 - mu (g + a_gy) h / |v_tr|); s += v h. First order
    in h, no elastic stick phase; independent of the engine's elastic-plastic return mapping."""
    tt = np.arange(0.0, t[-1] + 0.5 * h, h)
    ax, az = np.interp(tt, t, ag_x), np.interp(tt, t, ag_z)
    ay = np.interp(tt, t, ag_y) if ag_y is not None else np.zeros_like(tt)
    s = np.zeros((tt.size, 2))
    vx = vz = 0.0
    sx = sz = 0.0
    for i in range(1, tt.size):
        am_x, am_z = 0.5 * (ax[i - 1] + ax[i]), 0.5 * (az[i - 1] + az[i])
        lim = mu * (g + 0.5 * (ay[i - 1] + ay[i])) * h
        wx, wz = vx - am_x * h, vz - am_z * h
        nw = math.hypot(wx, wz)
        if nw <= lim:
            nx = nz = 0.0
        else:
            f = 1.0 - lim / nw
            nx, nz = wx * f, wz * f
        sx += 0.5 * (vx + nx) * h
        sz += 0.5 * (vz + nz) * h
        vx, vz = nx, nz
        s[i] = sx, sz
    return tt, s


def test_friction_block_bidirectional_vs_rigid_plastic_2d():
    """(3) A rigid block on a circular friction bearing (mu = 0.1, mu N / k_stick = 1e-6 m) under
    bidirectional ground motion (x: 2 mu g sin 2 pi t, z: 1.5 mu g sin(2 pi 0.7 t + 0.5)) vs the rigid-plastic
    2D Coulomb block (fine-step Moreau integrator, h = 2e-5 s): slip path within 2 % of its peak; while
    sliding |V| = mu N (0.5 %) and the force on the block (-shear) opposes the slip velocity (cos < -0.999).
    Measured (dt = 0.5 ms): path deviation 1.1e-3 of the 0.185 m peak; |V| / mu N = 1 to 1e-5;
    max cos(-V, v) = -0.9997."""
    dt_rec, T = 0.005, 4.0
    t = np.arange(0.0, T + 1.0, dt_rec)
    ramp = np.minimum(t / 0.5, 1.0)
    ax = 2.0 * MU * G * np.sin(2 * np.pi * t) * ramp
    az = 1.5 * MU * G * np.sin(2 * np.pi * 0.7 * t + 0.5) * ramp
    k_stick = MU * M_BLOCK * G / STICK
    r = run_test_rig(piers={}, bearings=[("F1", friction_bearing(mu=MU, k_stick=k_stick), 0.0, 0.0, None, M_BLOCK)],
                     ground_acc={"x": ax, "z": az}, dt_record=dt_rec, dt=5e-4, duration=T, gravity=G, newmark=False)
    c = r.channels
    s = np.column_stack([c["bearing/F1/ux_rel"], c["bearing/F1/uz_rel"]])
    tt, s_ref = _rigid_plastic_block_2d(t, ax, az, MU, G, 2e-5)
    ref = np.column_stack([np.interp(r.time, tt, s_ref[:, 0]), np.interp(r.time, tt, s_ref[:, 1])])
    peak = np.abs(np.hypot(*s_ref.T)).max()
    dev = np.hypot(*(s - ref).T).max() / peak
    assert peak > 0.05  # it really slides, in both directions
    assert np.abs(s_ref[:, 1]).max() > 0.02
    N = c["bearing/F1/normal_force"]
    np.testing.assert_allclose(N, M_BLOCK * G, rtol=1e-6)
    V = np.column_stack([c["bearing/F1/shear_force"], c["bearing/F1/shear_force_z"]])
    v = np.gradient(s, r.time, axis=0)
    speed = np.hypot(*v.T)
    # clearly sliding over 5 consecutive samples (excludes the stick-slip transitions)
    sliding = np.convolve(speed > 2e-2, np.ones(5), "same") == 5
    ratio = np.hypot(*V[sliding].T) / (MU * N[sliding])
    # the force on the block is -shear (shear is the connector force, + when the deck is displaced +x)
    cos = np.sum(-V[sliding] * v[sliding], axis=1) / (np.hypot(*V[sliding].T) * speed[sliding])
    print(f"path deviation {dev:.2e} of the peak {peak:.4f} m; |V|/muN in [{ratio.min():.5f}, {ratio.max():.5f}]; "
          f"max cos(-V, v) {cos.max():.6f}; {sliding.sum()} sliding samples")
    assert dev < 0.02
    assert sliding.sum() > 0.3 * sliding.size
    np.testing.assert_allclose(ratio, 1.0, atol=5e-3)
    assert cos.max() < -0.999  # the force on the block is opposite to its slip velocity
    meta = r.meta["friction"]["F1"]
    assert meta["max_slip"] == pytest.approx(np.hypot(*s.T).max(), rel=0.02)
    assert meta["dissipated_energy"] > 0


def test_friction_block_with_vertical_excitation_uses_mu_n_of_t():
    """(3b) The same block with a vertical ground acceleration 0.3 g sin(2 pi 1.7 t): the bearing's normal force
    is M (g + a_gy) and the slip limit follows mu N(t) (taken from the last converged step). Reference: the
    rigid-plastic block with mu (g + a_gy). Slip path within 2 % of its peak; while sliding |V| = mu N within 1 %,
    and exactly (1e-5) mu N of the previous converged step. Measured: path deviation 2.0e-3 of the peak;
    N / M (g + a_gy) - 1 below 1.8e-3; |V| / mu N in [0.995, 1.003] (the one-step lag of N at dt = 0.5 ms)."""
    dt_rec, T = 0.005, 4.0
    t = np.arange(0.0, T + 1.0, dt_rec)
    ramp = np.minimum(t / 0.5, 1.0)
    ax = 2.0 * MU * G * np.sin(2 * np.pi * t) * ramp
    az = 1.5 * MU * G * np.sin(2 * np.pi * 0.7 * t + 0.5) * ramp
    ay = 0.3 * G * np.sin(2 * np.pi * 1.7 * t) * ramp
    k_stick = MU * M_BLOCK * G / STICK
    r = run_test_rig(piers={}, bearings=[("F1", friction_bearing(mu=MU, k_stick=k_stick), 0.0, 0.0, None, M_BLOCK)],
                     ground_acc={"x": ax, "y": ay, "z": az}, dt_record=dt_rec, dt=5e-4, duration=T, gravity=G,
                     newmark=False)
    c = r.channels
    s = np.column_stack([c["bearing/F1/ux_rel"], c["bearing/F1/uz_rel"]])
    tt, s_ref = _rigid_plastic_block_2d(t, ax, az, MU, G, 2e-5, ag_y=ay)
    ref = np.column_stack([np.interp(r.time, tt, s_ref[:, 0]), np.interp(r.time, tt, s_ref[:, 1])])
    peak = np.abs(np.hypot(*s_ref.T)).max()
    dev = np.hypot(*(s - ref).T).max() / peak
    N = c["bearing/F1/normal_force"]
    N_ref = M_BLOCK * (G + np.interp(r.time, t, ay))
    V = np.column_stack([c["bearing/F1/shear_force"], c["bearing/F1/shear_force_z"]])
    speed = np.hypot(*np.gradient(s, r.time, axis=0).T)
    sliding = np.convolve(speed > 2e-2, np.ones(5), "same") == 5
    sliding[0] = False
    ratio = np.hypot(*V[sliding].T) / (MU * N[sliding])
    # the limit of a step is mu N of the previous converged step (one sample here)
    ratio_prev = np.hypot(*V[sliding].T) / (MU * np.roll(N, 1)[sliding])
    print(f"vertical: path deviation {dev:.2e} of the peak {peak:.4f} m; N/N_ref - 1 max {np.abs(N / N_ref - 1).max():.2e}; "
          f"|V|/muN in [{ratio.min():.5f}, {ratio.max():.5f}], vs the previous step's N "
          f"[{ratio_prev.min():.7f}, {ratio_prev.max():.7f}]")
    assert np.abs(N / N_ref - 1).max() < 0.01
    assert dev < 0.02
    np.testing.assert_allclose(ratio, 1.0, atol=1e-2)
    np.testing.assert_allclose(ratio_prev, 1.0, atol=1e-5)


def test_friction_law_reference_trial_commit():
    """The numpy friction law: trial never mutates, commit returns a new state; a radial return gives
    |V| = limit along the trial direction and the committed slip makes V = k (u - s) exactly."""
    st = hbx.friction_initial(2)
    u = np.array([[3e-6, 4e-6], [1e-7, 0.0]])
    V, over = hbx.friction_trial(st, u, 1e9, [1000.0, 1000.0])
    assert np.all(st.slip == 0) and over.tolist() == [True, False]
    np.testing.assert_allclose(V[0], [600.0, 800.0], rtol=1e-12)  # 1000 N along (3, 4)/5
    np.testing.assert_allclose(V[1], [100.0, 0.0], rtol=1e-12)
    st2 = hbx.friction_commit(st, u, 1e9, [1000.0, 1000.0])
    assert st2 is not st and np.all(st.slip == 0)
    np.testing.assert_allclose(1e9 * (u - st2.slip), V, rtol=1e-12)
    assert st2.work[0] == pytest.approx(1000.0 * 4e-6, rel=1e-12)  # |V| |ds|, ds = 5e-6 - 1e-6
    with pytest.raises(ValueError):
        st2.slip[0, 0] = 1.0  # committed states are read-only


def test_circular_bilinear_along_a_direction_is_the_1d_bilinear():
    """The coupled hinge driven along a fixed direction equals the 1D Bilinear (Steel01) law; a rotating
    path never leaves the yield circle shifted by the hardening term. Measured: 1e-16 relative."""
    law1 = Bilinear(k0=2e9, My=1e7, b=0.03)
    law2 = hbx.CircularBilinear(k0=2e9, My=1e7, b=0.03)
    th = 4 * law1.theta_y * np.sin(np.linspace(0, 6 * np.pi, 400)) * np.linspace(0.2, 1.0, 400)
    m1 = hb.response(law1, th)
    d = np.array([0.6, -0.8])
    st = hbx.biaxial_initial(law2)
    m2 = []
    for x in th:
        M, _ = hbx.biaxial_trial(st, (x * d)[None])
        st = hbx.biaxial_commit(st, (x * d)[None])
        np.testing.assert_array_equal(st.moment, M)
        m2.append(st.moment[0] @ d)
    np.testing.assert_allclose(m2, m1, rtol=0, atol=1e-9 * law1.My)
    assert hbx.biaxial_dissipated_energy(st)[0].sum() == pytest.approx(_energy_1d(law1, th), rel=1e-9)
    # circular path at 3 theta_y: the elastic-plastic part sits on its circle (1 - b) My
    st = hbx.biaxial_initial(law2)
    for a in np.linspace(0, 4 * np.pi, 300):
        st = hbx.biaxial_commit(st, 3 * law1.theta_y * np.array([[np.cos(a), np.sin(a)]]))
    assert np.hypot(*st.r[0]) == pytest.approx((1 - 0.03) * 1e7, rel=1e-12)


def _energy_1d(law, th):
    s = hb.initial_state(law)
    for x in th:
        s = hb.commit(s, [x])
    return hb.dissipated_energy(s)[0]


# ------------------------------------------------------------------------------------------------ frequencies
def test_rigid_pier_frequencies_vs_sdof_and_elastomeric_two_dof():
    """(4) Longitudinal and transverse frequencies of the rigid pier with the deck on a fixed bearing vs the
    SDOF sqrt(k / (J_base + M_deck H^2)) (different hinge stiffness and cap inertia per direction), and with the
    deck on an elastomeric bearing (kx != kz) vs the closed-form 2-DOF eigenvalues; within 1 %.
    With the column's GJ the yaw frequency is sqrt(GJ / H / J_y); deck masses on eccentric bearings add their
    rigid-body inertia about the base axes.
    Measured: agreement to 1e-12 relative (1.5442 / 1.9874 Hz; 0.9203 / 1.5732 / 2.9356 / 4.6351 Hz)."""
    kx, kz = 3.0e9, 5.0e9  # hinge stiffness about x (transverse), about z (longitudinal)
    pier = _pier(hinge_transverse=Elastic(k=kx), hinge=Elastic(k=kz))
    r = run_test_rig(piers={"P1": (pier, 0.0)}, bearings=[("B1", fixed_bearing(), 0.0, 0.0, "P1", MD)],
                     ground_acc={}, dt_record=0.01, dt=0.01, duration=0.02, frequencies=True)
    f_long = math.sqrt(kz / (_j_base("z") + MD * H**2)) / (2 * math.pi)
    f_tran = math.sqrt(kx / (_j_base("x") + MD * H**2)) / (2 * math.pi)
    print("fixed bearing:", r.frequencies[:2], f_tran, f_long)
    np.testing.assert_allclose(r.frequencies[:2], sorted([f_long, f_tran]), rtol=0.01)
    # the lower (transverse, softer hinge about x) mode moves the cap in z, the other in x
    assert abs(r.top_modes[0, 2]) > 1e3 * abs(r.top_modes[0, 0])
    assert abs(r.top_modes[1, 0]) > 1e3 * abs(r.top_modes[1, 2])
    # deck on an elastomeric bearing: 2 DOF (cap u = H theta, deck w) per direction
    kbx, kbz = 4.0e7, 9.0e6
    r = run_test_rig(piers={"P1": (pier, 0.0)},
                     bearings=[("B1", elastomeric_bearing(kx=kbx, kz=kbz), 0.0, 0.0, "P1", MD)],
                     ground_acc={}, dt_record=0.01, dt=0.01, duration=0.02, frequencies=True)
    expected = []
    for k_h, J, kb in ((kz, _j_base("z"), kbx), (kx, _j_base("x"), kbz)):
        Mm = np.diag([J / H**2, MD])
        K = np.array([[k_h / H**2 + kb, -kb], [-kb, kb]])
        w2 = np.linalg.eigvals(np.linalg.solve(Mm, K)).real
        expected += list(np.sqrt(w2) / (2 * math.pi))
    print("elastomeric:", r.frequencies[:4], sorted(expected))
    np.testing.assert_allclose(r.frequencies[:4], sorted(expected), rtol=0.01)
    # yaw on the column's torsional stiffness: sqrt((GJ / H) / J_y) with the deck point mass on the axis
    GJ, tipl = 2.0e9, 800.0
    pier = _pier(hinge_transverse=Elastic(k=kx), hinge=Elastic(k=kz), GJ=GJ, torsional_inertia_per_length=tipl)
    r = run_test_rig(piers={"P1": (pier, 0.0)}, bearings=[("B1", fixed_bearing(), 0.0, 0.0, "P1", MD)],
                     ground_acc={}, dt_record=0.01, dt=0.01, duration=0.02, frequencies=True)
    f_yaw = math.sqrt(GJ / H / (tipl * H + J_CAP[1])) / (2 * math.pi)
    print("yaw:", r.frequencies[:3], f_yaw)
    np.testing.assert_allclose(r.frequencies[:3], sorted([f_long, f_tran, f_yaw]), rtol=0.01)
    # two deck masses on eccentric fixed bearings at z = +-b on the cap: they rotate with the cap, adding
    # 2 M (H^2 + b^2) about x, 2 M H^2 about z and 2 M b^2 about the column axis
    b = 1.5
    r = run_test_rig(piers={"P1": (pier, 0.0)}, bearings=[("L", fixed_bearing(), 0.0, -b, "P1", MD / 2),
                                                          ("R", fixed_bearing(), 0.0, b, "P1", MD / 2)],
                     ground_acc={}, dt_record=0.01, dt=0.01, duration=0.02, frequencies=True)
    f_tran_e = math.sqrt(kx / (_j_base("x") + MD * (H**2 + b**2))) / (2 * math.pi)
    f_yaw_e = math.sqrt(GJ / H / (tipl * H + J_CAP[1] + MD * b**2)) / (2 * math.pi)
    print("eccentric:", r.frequencies[:3], f_tran_e, f_long, f_yaw_e)
    np.testing.assert_allclose(r.frequencies[:3], sorted([f_long, f_tran_e, f_yaw_e]), rtol=0.01)


def test_movable_bearing_free_direction_carries_nothing():
    """A movable bearing free in x: the deck mass stays at rest in x (no force can reach it: exact), follows
    the cap in z (uz_rel = 0), its shear_force is zero and shear_force_z = -M_deck a_z (Newton, within 1 % of the peak).
    Free in x and z: at rest in both. A relative displacement beyond the seat length flags unseating."""
    t = np.arange(0.0, 2.0, 0.01)
    a = 2.0 * np.sin(2 * np.pi * 1.3 * t)
    for free in ("x", "xz"):
        seat = 0.02
        r = run_test_rig(piers={"P1": (_pier(), 0.0)},
                         bearings=[("B1", movable_bearing(mu=0.0, free=free, seat_length=seat), 0.0, 0.0, "P1", MD)],
                         ground_acc={"x": a, "z": a}, dt_record=0.01, dt=0.005, duration=1.9)
        c = r.channels
        # unseating: flagged from the first sample whose longitudinal relative displacement passes the seat
        over = np.maximum.accumulate(np.abs(c["bearing/B1/ux_rel"]) > seat)
        assert over.any() and not over.all()
        np.testing.assert_array_equal(c["bearing/B1/unseated"], over.astype(float))
        assert r.meta["unseated_bearings"] == ["B1"]
        deck_ux = c["pier/P1/top/ux"] + c["bearing/B1/ux_rel"]  # absolute deck displacement
        assert np.abs(c["pier/P1/top/ux_rel"]).max() > 1e-3
        assert np.abs(deck_ux).max() < 1e-9 and np.abs(c["bearing/B1/shear_force"]).max() < 1e-6
        if free == "x":
            assert np.abs(c["bearing/B1/uz_rel"]).max() < 1e-12
            # the tied direction carries the deck: shear_force_z (force on the deck is -shear) = -M a_z
            Vz, a_z = c["bearing/B1/shear_force_z"], c["pier/P1/top/az"]
            assert np.abs(Vz).max() > 1e4
            assert np.abs(Vz + MD * a_z).max() < 0.01 * np.abs(Vz).max()
        else:
            deck_uz = c["pier/P1/top/uz"] + c["bearing/B1/uz_rel"]
            assert np.abs(deck_uz).max() < 1e-9 and np.abs(c["bearing/B1/shear_force_z"]).max() < 1e-6


# ------------------------------------------------------------------------------------------------ bad input
@pytest.mark.parametrize("make, field, value", [
    (lambda: friction_bearing(mu=-0.1, k_stick=1e9), "support.mu", -0.1),
    (lambda: friction_bearing(mu=0.0, k_stick=1e9), "support.mu", 0.0),
    (lambda: friction_bearing(mu=0.1, k_stick=0.0), "support.k_stick", 0.0),
    (lambda: elastomeric_bearing(kx=-1.0, kz=1e6), "support.kx", -1.0),
    (lambda: elastomeric_bearing(kx=1e6, kz=0.0), "support.kz", 0.0),
    (lambda: SupportSpec(kind="sliding"), "support.kind", "sliding"),
    (lambda: movable_bearing(mu=0.0, free="y"), "support.free", "y"),
    (lambda: SupportSpec(ky=-5.0), "support.ky", -5.0),
    (lambda: _spatial_pier(height=0.0, mass_per_length=1.0), "pier.height", 0.0),
    (lambda: _spatial_pier(height=5.0, mass_per_length=1.0, kind="hollow"), "pier.kind", "hollow"),
    (lambda: _spatial_pier(height=5.0, mass_per_length=1.0, hinge_transverse="bilinear"), "pier.hinge_transverse", "bilinear"),
    (lambda: _spatial_pier(height=5.0, mass_per_length=1.0, hinge=LAW_Z, cap_inertia=(1.0, -2.0, 1.0)),
     "pier.cap_inertia[y]", -2.0),
    (lambda: _spatial_pier(height=5.0, mass_per_length=1.0, hinge=LAW_Z, damping_ratio=0.05).check_spatial(),
     "pier.damping_ratio", 0.05),
    (lambda: _spatial_pier(height=5.0, mass_per_length=1.0, kind="flexible", EI=1e9, EI_transverse=1e9,
                           EA=1e10).check_spatial(), "pier.GJ", None),
    (lambda: Bilinear(k0=1e9, My=0.0), "My", 0.0),
    (lambda: Bilinear(k0=1e9, My=-1e6), "My", -1e6),
    (lambda: hbx.CircularBilinear(k0=1e9, My=0.0), "My", 0.0),
    (lambda: _spatial_pier(height=5.0, mass_per_length=1.0, hinge_transverse=LAW_X,
                        biaxial_hinge=hbx.CircularBilinear(k0=1e9, My=1e6)), "pier.biaxial_hinge", None),
])
def test_bad_input_names_field_and_value(make, field, value):
    """(5) Bad input raises SpecError naming the field and its value."""
    with pytest.raises(SpecError) as ei:
        make()
    assert ei.value.field == field
    if value is not None:
        assert ei.value.value == value
        assert repr(value) in str(ei.value)


# ------------------------------------------------------------------------------------------------ flexible pier
EI_L, EI_T, EA_C, GJ_C, M_C = 4.0e10, 9.0e10, 1.0e11, 3.0e10, 5000.0


def _cantilever_tip_mass_frequency(EI, m, L, M_tip):
    """First Euler-Bernoulli cantilever frequency [Hz] with a tip mass: the root of
    1 + cos(l) cosh(l) + (M / m L) l (cos(l) sinh(l) - sin(l) cosh(l)) = 0 (Blevins), f = l^2 / L^2 sqrt(EI/m) / 2 pi."""
    from scipy.optimize import brentq

    mu = M_tip / (m * L)

    def ch(lam):
        c, s, ch_, sh = math.cos(lam), math.sin(lam), math.cosh(lam), math.sinh(lam)
        return 1 + c * ch_ + mu * lam * (c * sh - s * ch_)

    lam = brentq(ch, 0.05, 1.875104)
    return lam**2 / L**2 * math.sqrt(EI / m) / (2 * math.pi)


def _fe_cantilever_spring_base(EI, m, L, M_tip, k_r, n=40):
    """First frequency [Hz] of an Euler-Bernoulli column with a rotational base spring k_r and a tip mass,
    by an independent numpy FE model (Hermite cubic elements, consistent mass)."""
    import scipy.linalg as sl

    le, N = L / n, 2 * (n + 1)
    ke = EI / le**3 * np.array([[12, 6 * le, -12, 6 * le], [6 * le, 4 * le**2, -6 * le, 2 * le**2],
                                [-12, -6 * le, 12, -6 * le], [6 * le, 2 * le**2, -6 * le, 4 * le**2]])
    me = m * le / 420 * np.array([[156, 22 * le, 54, -13 * le], [22 * le, 4 * le**2, 13 * le, -3 * le**2],
                                  [54, 13 * le, 156, -22 * le], [-13 * le, -3 * le**2, -22 * le, 4 * le**2]])
    K, M = np.zeros((N, N)), np.zeros((N, N))
    for i in range(n):
        K[2 * i:2 * i + 4, 2 * i:2 * i + 4] += ke
        M[2 * i:2 * i + 4, 2 * i:2 * i + 4] += me
    K[1, 1] += k_r
    M[-2, -2] += M_tip
    keep = np.arange(1, N)  # base deflection fixed
    w2 = sl.eigh(K[np.ix_(keep, keep)], M[np.ix_(keep, keep)], eigvals_only=True)
    return math.sqrt(w2[0]) / (2 * math.pi)


def _flexible(**kw):
    return _spatial_pier(height=H, mass_per_length=M_C, cap_mass=CAP, kind="flexible", EI=EI_L,
                      EI_transverse=EI_T, EA=EA_C, GJ=GJ_C, **kw)


def test_flexible_pier_cantilever_frequencies():
    """(4) Flexible (ANCF beam, 16 elements) pier with a cap mass: fixed-base longitudinal and transverse
    cantilever frequencies vs the closed-form tip-mass cantilever (EI for the mode moving the cap in
    x, EI_transverse for z), and with elastic base hinges (k about z, k about x) vs an independent Euler-Bernoulli
    FE model with a rotational base spring; within 1 %. Measured: fixed base +0.03 % / +0.00 %, hinged +0.02 % / +0.00 %."""
    cases = [(_flexible(), None, None), (_flexible(hinge_transverse=Elastic(k=5e10), hinge=Elastic(k=2e10)), 5e10, 2e10)]
    for pier, k_x, k_z in cases:
        r = run_test_rig(piers={"P1": (pier, 0.0)}, bearings=[], ground_acc={}, dt_record=0.01, dt=0.01,
                         duration=0.02, frequencies=True)
        if k_x is None:
            f_long = _cantilever_tip_mass_frequency(EI_L, M_C, H, CAP)
            f_tran = _cantilever_tip_mass_frequency(EI_T, M_C, H, CAP)
        else:
            f_long = _fe_cantilever_spring_base(EI_L, M_C, H, CAP, k_z)
            f_tran = _fe_cantilever_spring_base(EI_T, M_C, H, CAP, k_x)
        print("flexible", "fixed" if k_x is None else "hinged", r.frequencies[:2], f_long, f_tran)
        np.testing.assert_allclose(r.frequencies[:2], [f_long, f_tran], rtol=0.01)
        assert abs(r.top_modes[0, 0]) > 1e3 * abs(r.top_modes[0, 2])  # the longitudinal mode moves the cap in x
        assert abs(r.top_modes[1, 2]) > 1e3 * abs(r.top_modes[1, 0])


@pytest.mark.parametrize("axis", ["x", "z"])
def test_flexible_pier_with_bilinear_hinges_vs_opensees_cantilever(el_centro, axis):
    """Flexible pier (8 ANCF beam elements, cap mass, 2 % column damping, bilinear base hinges with different
    laws per direction) under El Centro along x only / z only vs the OpenSeesPy cantilever (dispBeamColumn
    elastic sections + zero-length Steel01 hinge, tests/reference/opensees_bridge.py::cantilever_pier) with
    that direction's EI and hinge; peak cap displacement and peak hinge rotation within 1 %.
    Measured (10 s, dt = 2 ms) under FEMA P695 #22 A-TMZ270: x: peak -0.32 %, hinge rotation -0.47 %
    (ductility 4.25); z: peak +0.36 %, hinge rotation +1.0 % (ductility 1.54); under El Centro 1940 NS
    (first measurement): x: -0.24 % / -0.02 % (ductility 3.3), z: +0.003 % / +0.7 % (ductility 1.07).
    The transverse hinge rotation (2 EI, stiffer column: the ANCF beam's shear flexibility and the
    higher modes weigh more) is therefore held to 2 %, everything else to 1 %."""
    from reference.opensees_bridge import cantilever_pier

    dt_rec, ag = el_centro
    dur, n_el = 10.0, 8
    ag = ag[: int(dur / dt_rec) + 1]
    EI, EA = 1.43e10, 9.5e10
    law_z, law_x = Bilinear(k0=1.3e10, My=8.0e6, b=0.02), Bilinear(k0=2.0e10, My=1.2e7, b=0.02)
    pier = _spatial_pier(height=H, mass_per_length=9500.0, cap_mass=CAP, kind="flexible", EI=EI,
                      EI_transverse=2 * EI, EA=EA, GJ=1e10, hinge=law_z, hinge_transverse=law_x, elements=n_el,
                      damping_ratio=0.02)
    r = run_test_rig(piers={"P1": (pier, 0.0)}, bearings=[], ground_acc={axis: ag}, dt_record=dt_rec, dt=DT,
                     duration=dur)
    EIk, law, hinge = (EI, law_z, "hinge") if axis == "x" else (2 * EI, law_x, "hinge_transverse")
    ref = cantilever_pier(H, EIk, EA, 9500.0, CAP, n_el, dict(k0=law.k0, My=law.My, b=law.b), ag, dt_rec, DT, dur,
                          damping_beta=pier.stiffness_damping_coefficient)
    u, u_ref = r.channels[f"pier/P1/top/u{axis}_rel"], ref["top_ux"]
    th, th_ref = r.channels[f"pier/P1/{hinge}/rotation"], ref["hinge_rotation"]
    e_u = np.abs(u).max() / np.abs(u_ref).max() - 1
    e_th = np.abs(th).max() / np.abs(th_ref).max() - 1
    print(f"[flexible {axis}] peak {np.abs(u).max():.6f} vs {np.abs(u_ref).max():.6f} m ({e_u:+.2e}); hinge rotation "
          f"{np.abs(th).max():.3e} vs {np.abs(th_ref).max():.3e} ({e_th:+.2e}); "
          f"ductility {_hmeta(r, hinge)['ductility']:.2f}")
    assert _hmeta(r, hinge)["ductility"] > 1.0  # the hinge yields
    assert abs(e_u) < 0.01 and abs(e_th) < (0.01 if axis == "x" else 0.02)
    # sign convention: theta_z > 0 moves the cap to -x (as the 2D counter-clockwise rotation), theta_x > 0 to +z
    k = np.argmax(np.abs(th))
    assert np.sign(th[k]) == (np.sign(th_ref[k]) if axis == "x" else -np.sign(th_ref[k]))
    assert np.sign(u[k]) == (-np.sign(th[k]) if axis == "x" else np.sign(th[k]))


def test_flexible_pier_gravity_shortening_closed_form():
    """Static gravity stage of a flexible pier carrying a deck mass on a fixed bearing: the cap settles by the
    axial shortening (W_top H + m g H^2 / 2) / EA (closed form, no bending); the bearing carries the deck weight.
    Measured: agreement to 1e-7 relative (consistent nodal loads of the linear elements are exact at the nodes)."""
    r = run_test_rig(piers={"P1": (_flexible(hinge_transverse=LAW_X, hinge=LAW_Z), 0.0)},
                     bearings=[("B1", fixed_bearing(), 0.0, 0.0, "P1", MD)], ground_acc={}, dt_record=0.01,
                     dt=0.005, duration=0.01, gravity=G, rel_tol=1e-8)  # 1e-10 stagnates on the prestressed column
    uy = r.channels["pier/P1/top/uy"][0]
    expected = -((CAP + MD) * G * H + M_C * G * H**2 / 2) / EA_C
    print(f"gravity shortening {uy:.6e} vs {expected:.6e} m")
    assert uy == pytest.approx(expected, rel=0.01)
    assert r.channels["bearing/B1/normal_force"][0] == pytest.approx(MD * G, rel=1e-9)
    assert abs(r.channels["pier/P1/top/ux"][0]) < 1e-9 and abs(r.channels["pier/P1/top/uz"][0]) < 1e-9


def test_flexible_pier_coupled_hinge_45_degrees_vs_opensees_cantilever(el_centro):
    """A flexible pier with equal EI in both planes and a coupled CircularBilinear base hinge under the full
    El Centro record along the 45 deg diagonal moves on the diagonal; its diagonal cap displacement and
    resultant hinge rotation equal the OpenSees cantilever (Steel01 hinge with the same k0, My, b) under the
    full record, within 1 %. Measured (6 s): peak -0.27 %, hinge rotation -0.43 % (resultant ductility 4.25),
    off-diagonal motion 4e-8 of the peak (El Centro: -0.24 %, -0.07 %, ductility 3.3)."""
    from reference.opensees_bridge import cantilever_pier

    dt_rec, ag = el_centro
    dur, n_el, EI, EA = 6.0, 8, 1.43e10, 9.5e10
    ag = ag[: int(dur / dt_rec) + 1]
    law = hbx.CircularBilinear(k0=1.3e10, My=8.0e6, b=0.02)
    pier = _spatial_pier(height=H, mass_per_length=9500.0, cap_mass=CAP, kind="flexible", EI=EI,
                      EI_transverse=EI, EA=EA, GJ=1e10, biaxial_hinge=law, elements=n_el, damping_ratio=0.02)
    c45 = math.cos(math.pi / 4)
    r = run_test_rig(piers={"P1": (pier, 0.0)}, bearings=[], ground_acc={"x": c45 * ag, "z": c45 * ag},
                     dt_record=dt_rec, dt=DT, duration=dur)
    ref = cantilever_pier(H, EI, EA, 9500.0, CAP, n_el, dict(k0=law.k0, My=law.My, b=law.b), ag, dt_rec, DT, dur,
                          damping_beta=pier.stiffness_damping_coefficient)
    c = r.channels
    ux, uz = c["pier/P1/top/ux_rel"], c["pier/P1/top/uz_rel"]
    diag = (ux + uz) / math.sqrt(2.0)
    th = np.hypot(c["pier/P1/hinge_transverse/rotation"], c["pier/P1/hinge/rotation"])
    e_u = np.abs(diag).max() / np.abs(ref["top_ux"]).max() - 1
    e_th = th.max() / np.abs(ref["hinge_rotation"]).max() - 1
    print(f"[flexible coupled 45 deg] peak {np.abs(diag).max():.6f} vs {np.abs(ref['top_ux']).max():.6f} m ({e_u:+.2e}); "
          f"hinge rotation ({e_th:+.2e}); off-diagonal {np.abs(ux - uz).max():.1e} m; "
          f"resultant ductility {r.meta['hinges']['P1']['resultant_ductility']:.2f}")
    assert r.meta["hinges"]["P1"]["resultant_ductility"] > 1.5
    assert abs(e_u) < 0.01 and abs(e_th) < 0.01
    assert np.abs(ux - uz).max() < 1e-3 * np.abs(diag).max()


def _opensees_pier_and_sliding_deck(m_p, L_p, k_pd, law, m_d, f_slip, k_stick, ag, dt_rec, dt, duration):
    """OpenSees 2-DOF chain: ground -(Steel01 hinge || elastic P-Delta spring)- cap (m_p) -(ElasticPP friction)- deck
    (m_d), relative coordinates, Newmark average acceleration. The cap's ground-motion load is -L_p a_g
    (UniformExcitation gives -m_p a_g; a plain pattern adds -(L_p - m_p) a_g)."""
    import openseespy.opensees as ops

    ops.wipe()
    ops.model("basic", "-ndm", 1, "-ndf", 1)
    for i in (1, 2, 3):
        ops.node(i, 0.0)
    ops.fix(1, 1)
    ops.mass(2, float(m_p))
    ops.mass(3, float(m_d))
    ops.uniaxialMaterial("Steel01", 1, law.My / H, law.k0 / H**2, law.b)
    ops.uniaxialMaterial("Elastic", 2, float(k_pd))
    ops.uniaxialMaterial("Parallel", 3, 1, 2)
    ops.uniaxialMaterial("ElasticPP", 4, float(k_stick), float(f_slip / k_stick))
    ops.element("zeroLength", 1, 1, 2, "-mat", 3, "-dir", 1)
    ops.element("zeroLength", 2, 2, 3, "-mat", 4, "-dir", 1)
    n = int(round(duration / dt_rec)) + 1
    ops.timeSeries("Path", 1, "-dt", float(dt_rec), "-values", *map(float, ag[:n]))
    ops.pattern("UniformExcitation", 1, 1, "-accel", 1)
    ops.timeSeries("Path", 2, "-dt", float(dt_rec), "-values", *map(float, -(L_p - m_p) * ag[:n]))
    ops.pattern("Plain", 2, 2)
    ops.load(2, 1.0)
    ops.constraints("Plain")
    ops.numberer("Plain")
    ops.system("FullGeneral")
    ops.test("NormDispIncr", 1e-12, 50)
    ops.algorithm("Newton")
    ops.integrator("Newmark", 0.5, 0.25)
    ops.analysis("Transient")
    steps = int(round(duration / dt))
    t, u2, u3 = np.zeros(steps + 1), np.zeros(steps + 1), np.zeros(steps + 1)
    for i in range(1, steps + 1):
        if ops.analyze(1, float(dt)) != 0:
            raise RuntimeError(f"OpenSees failed at step {i}")
        t[i], u2[i], u3[i] = ops.getTime(), ops.nodeDisp(2, 1), ops.nodeDisp(3, 1)
    ops.wipe()
    return t, u2, u3 - u2


def test_rigid_pier_with_friction_bearing_vs_opensees_two_dof(el_centro):
    """Pier-bearing interaction: the rigid pier (bilinear hinge about z) carrying the deck mass on a friction
    bearing (mu = 0.05, mu N / k_stick = 0.1 mm) with gravity, El Centro along x, vs an OpenSees 2-DOF chain
    (Steel01 hinge in parallel with the linearised P-Delta spring -(m_col/2 + cap + M_deck) g / H, ElasticPP
    friction spring with F = mu M_deck g). Cap displacement and bearing slip within 2 % of their peaks.
    The references differ by the pier's exact kinematics (sin theta) and N = M (g + a_y,cap) vs M g.
    Measured (12 s): cap peak +0.03 %, slip peak +0.07 % (0.153 m), max deviation 0.10 % (cap) / 0.09 % (slip)
    of the peaks; hinge ductility 1.41 (El Centro: +0.05 %, +0.13 % of 0.183 m, 0.08 % / 0.13 %, 1.55)."""
    dt_rec, ag = el_centro
    dur, mu = 12.0, 0.05
    k_stick = mu * MD * G / 1e-4
    r = run_test_rig(piers={"P1": (_pier(), 0.0)},
                     bearings=[("B1", friction_bearing(mu=mu, k_stick=k_stick), 0.0, 0.0, "P1", MD)],
                     ground_acc={"x": ag[: int(dur / dt_rec) + 1]}, dt_record=dt_rec, dt=DT, duration=dur, gravity=G)
    m_p = _j_base("z") / H**2
    L_p = M_COL * H / 2.0 + CAP
    k_pd = -(M_COL * H / 2.0 + CAP + MD) * G / H
    t_ref, u_cap, slip = _opensees_pier_and_sliding_deck(m_p, L_p, k_pd, LAW_Z, MD, mu * MD * G, k_stick, ag, dt_rec,
                                                          DT, dur)
    c = r.channels
    out = []
    for name, u, ref in (("cap", c["pier/P1/top/ux_rel"], u_cap), ("slip", c["bearing/B1/ux_rel"], slip)):
        e_pk, _, e_max = _compare(u, r.time, t_ref, ref)
        out.append(f"{name} peak {np.abs(u).max():.5f} vs {np.abs(ref).max():.5f} m ({e_pk:+.2e}), max dev {e_max:.2e}")
        assert abs(e_pk) < 0.02 and e_max < 0.02, out[-1]
    print("[pier + friction] " + "; ".join(out) + f"; hinge ductility {r.meta['hinges']['P1']['ductility']:.2f}")
    assert np.abs(slip).max() > 0.01  # the deck really slides on the pier
    assert r.meta["hinges"]["P1"]["ductility"] > 1.0


def test_rigid_pier_el_centro_vs_opensees_sdof_extra(shared_records):
    """Extra: check (1) along x under the real El Centro 1940 NS record of ../shared/records (measured:
    peak +9.7e-5, residual -7.3e-5, max |du| 1.6e-4 of the peak, ductility 2.33)."""
    pytest.importorskip("openseespy.opensees")
    dt_rec, ag = _el_centro(shared_records)
    r = _rig({"x": ag}, dt_rec)
    t_ref, u_ref = _sdof("z", LAW_Z, ag, dt_rec, DURATION)
    e_pk, e_res, e_max = _compare(r.channels["pier/P1/top/ux_rel"], r.time, t_ref, u_ref)
    assert 1.5 < r.meta["hinges"]["P1"]["ductility"] < 8.0
    assert abs(e_pk) < 0.01 and abs(e_res) < 0.01 and e_max < 0.01


# ------------------------------------------------------------------------------------------------ through vx.simulate
def _one_span_deck(L, mass, supports=None):
    """A short deck that moves as one block (stiff in every direction, no damping)."""
    import vbi_exudyn as vx

    return vx.DeckSpec(space="spatial", spans=(L,), EI=1e11, EI_lateral=1e12, GJ=1e11, EA=1e12,
                       mass_per_length=mass / L, torsional_inertia=mass / L, width=4.0, elements_per_span=4,
                       damping_ratio=0.0, lanes=(vx.Lane(name="C", offset_z=0.0),), supports=supports)


def test_friction_block_through_simulate():
    """(3) through the one engine: a 10 m, 50 t stiff deck on four circular friction bearings (two abutment
    lines, mu = 0.1, mu N / k_stick = 1e-6 m per bearing) under the bidirectional motion of the rig test is
    the rigid-plastic 2D Coulomb block: the deck's slip relative to the ground (deck/x=5/u{x,z}_rel) within
    2 % of the peak of the fine-step Moreau reference; the bearings carry the deck's weight (5e-9).
    Measured (dt = 0.5 ms): path deviation 1.21e-3 of the 0.185 m peak (the rig: 1.14e-3); |sum N / W - 1| <= 6.3e-10."""
    import vbi_exudyn as vx
    from vbi_exudyn.records import GroundMotion

    L, mass, dt_rec, T = 10.0, 5.0e4, 0.005, 4.0
    t = np.arange(0.0, T + 1.0, dt_rec)
    ramp = np.minimum(t / 0.5, 1.0)
    ax = 2.0 * MU * G * np.sin(2 * np.pi * t) * ramp
    az = 1.5 * MU * G * np.sin(2 * np.pi * 0.7 * t + 0.5) * ramp
    W = mass * G
    # a line of two bearings: the line's k_stick is split between them (MU W / 4 / STICK each)
    sup = tuple(friction_bearing(mu=MU, k_stick=2 * MU * W / 4 / STICK, name=n, bearing_offsets=(-1.5, 1.5))
                for n in ("A1", "A2"))
    ex = vx.Excitation.uniform(longitudinal=GroundMotion(acc=ax, dt=dt_rec, name="x"),
                               transverse=GroundMotion(acc=az, dt=dt_rec, name="z"))
    r = vx.simulate(vx.Scenario(deck=_one_span_deck(L, mass, sup), excitation=ex, duration=T, dt=5e-4, gravity=G))
    s = np.column_stack([r["deck/x=5/ux_rel"], r["deck/x=5/uz_rel"]])
    tt, s_ref = _rigid_plastic_block_2d(t, ax, az, MU, G, 2e-5)
    ref = np.column_stack([np.interp(r.time, tt, s_ref[:, 0]), np.interp(r.time, tt, s_ref[:, 1])])
    peak = np.abs(np.hypot(*s_ref.T)).max()
    dev = np.hypot(*(s - ref).T).max() / peak
    N = sum(r[f"bearing/{b}/normal_force"] for b in ("A1L", "A1R", "A2L", "A2R"))
    print(f"[spatial simulate friction block] path deviation {dev:.2e} of the peak {peak:.4f} m; "
          f"sum N / W - 1 in [{N.min() / W - 1:.1e}, {N.max() / W - 1:.1e}]")
    assert peak > 0.05 and dev < 0.02
    np.testing.assert_allclose(N, W, rtol=5e-9)
    assert r.meta["bearings"]["A1L"]["dissipated_energy"] > 0


def test_rigid_pier_carrying_a_deck_through_simulate_vs_opensees(el_centro):
    """(1) through the one engine: the rigid pier of the rig tests (bilinear hinges, cap inertia) carries a
    20 m, 200 t deck on two fixed bearings; the other end rests on guided bearings (free in x) on an
    abutment; gravity on the pier, none on the deck; the record along x. The cap displacement equals the
    OpenSees chain of the pier-friction test with the deck stuck to the cap (ElasticPP far above its load)
    and the pier's own P-Delta spring -(m_col / 2 + cap) g / H, within 1 % of the peak.
    Measured (20 s, dt = 2 ms, generalized-alpha 0.9): peak +3.1e-5, residual -4.7e-4, max |du| 6.5e-4 of
    the peak, hinge ductility 2.48 (the rig's SDOF check: +4.8e-5 / +2.0e-5 / 1.4e-4)."""
    import vbi_exudyn as vx
    from vbi_exudyn.records import GroundMotion

    dt_rec, ag = el_centro
    n = int(round(DURATION / dt_rec)) + 1
    sup = (fixed_bearing(name="P1", bearing_offsets=(-1.0, 1.0), pier=_pier(name="P1")),
           movable_bearing(mu=0.0, free="x", name="A1", bearing_offsets=(-1.0, 1.0)))
    sc = vx.Scenario(deck=_one_span_deck(20.0, MD, sup), duration=DURATION, dt=DT, gravity=G, deck_self_weight=False,
                     excitation=vx.Excitation.uniform(longitudinal=GroundMotion(acc=ag[:n], dt=dt_rec, name="x")))
    r = vx.simulate(sc)
    m_p = _j_base("z") / H**2
    L_p = M_COL * H / 2.0 + CAP
    k_pd = -(M_COL * H / 2.0 + CAP) * G / H
    t_ref, u_cap, slip = _opensees_pier_and_sliding_deck(m_p, L_p, k_pd, LAW_Z, MD, 100 * MD * G, 1e13, ag, dt_rec, DT,
                                                          DURATION)
    u = r["pier/P1/top/ux_rel"]
    e_pk, e_res, e_max = _compare(u, r.time, t_ref, u_cap)
    mu = r.meta["hinges"]["P1"]["ductility"]
    print(f"[spatial simulate pier + deck] peak {np.abs(u).max():.6f} vs {np.abs(u_cap).max():.6f} m ({e_pk:+.2e}), "
          f"residual {e_res:+.2e}, max |du| {e_max:.2e} of the peak; ductility {mu:.2f}")
    assert np.abs(slip).max() < 1e-6  # the reference deck really sticks to the cap
    assert mu > 1.5 and abs(e_pk) < 0.01 and abs(e_res) < 0.01 and e_max < 0.01
    assert np.abs(r["pier/P1/top/uz_rel"]).max() < 1e-9 * np.abs(u).max()
