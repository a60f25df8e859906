"""Rolling tyres and drivers of the planar vehicles (issue 13; model in :mod:`vbi_exudyn.specs.drivers`).

Coordinates.  Every axle of a rolling vehicle gets a *tread* node tau (``NodePoint2D``; its x is
the absolute position of the tread point under the wheel, tau = x_b - R phi with phi the spin
angle; its y is an unused coordinate held by a decoupled stiff spring).  The spin kinetic energy
1/2 I phi'^2 = 1/2 m_w (x_b' - tau')^2, m_w = I / R^2, is one ``ObjectGenericODE2`` with a
constant mass matrix on (body, tau): no user function, no constraint.  With this choice every
tyre element is a two-point element of Exudyn:

* the tyre's longitudinal carcass spring k_x = C_kappa / sigma_kappa is a
  ``CartesianSpringDamper`` (x only) between the deck point under the wheel (the moving marker of
  :mod:`vbi_exudyn.engine.contact`) and tau; its offset carries the marker's travel (the
  "anchor", so the tread point does not move when the marker moves on), the relaxation creep and
  the sliding (return mapping of :mod:`vbi_exudyn.engine.plasticity` in the contact kernels);
* the brake is a stiff ``CoordinateSpringDamper`` k_b = BRAKE_STIFFNESS k_x between x_b and tau
  (a locked wheel: tau moves with the body) whose force is limited to the brake force T_b / R
  by the same return mapping; it is switched off while the driver does not brake;
* drive torque and rolling resistance are coordinate loads +-T/R on (x_b, tau), set once per
  step (explicit: the cruise time constant is >> dt).

Creep of the relaxation (offset += (1 - exp(-|V_x| h / sigma)) u) is explicit once per step: its
rate |V_x| h / sigma is <= 0.2 per step for V <= 30 m/s, h = 1 ms and sigma >= 0.15 m.

Limits: the wheel centre's x is the body's (pitch terms of the spin kinematics neglected); the
tyre force acts at the contact height like the held tyre (no brake pitch moment in 2D, as in the
held model); an axle lumps its two wheels; expansion-joint gaps are not carried by the rolling
tyre's offset (the tread point keeps its absolute position across a joint).
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from typing import List

import numpy as np

from ._exu import eii
from .hooks import DISCONTINUOUS_REPEAT

#: brake (lock) spring stiffness per tyre carcass stiffness k_x: the locked wheel's tyre is k_x
#: in series with k_b, 0.1 % softer than k_x
BRAKE_STIFFNESS = 1.0e3
#: stiffness per spin mass [1/s^2] of the decoupled spring holding the unused tread y coordinate
TREAD_Y_RATE = (2.0 * math.pi * 50.0) ** 2
#: relative band of the brake / tyre limit (see contact.SLIP_TOL, SLIP_REPEAT_TOL)
BRAKE_TOL = 1.0e-3
BRAKE_REPEAT_TOL = 1.0e-2
#: brake states (channel ``vehicle/<v>/brake_state``)
BRAKE_OFF, BRAKE_ON, BRAKE_LOCKED = 0, 1, 2


def static_axle_loads(vehicle, g: float) -> np.ndarray:
    """Static axle loads [N] of a rigid body on its axles (series suspension and tyre springs;
    lever rule for two axles, stiffness-weighted for more), unsprung weights included."""
    ax = vehicle.axles
    W = vehicle.body_mass * g
    if len(ax) == 1:
        F = np.array([W])
    else:
        k = np.array([1.0 / (1.0 / a.k_suspension + (1.0 / a.k_tyre if a.unsprung_mass > 0 else 0.0)) for a in ax])
        x = np.array([a.x for a in ax])
        A = np.array([[k.sum(), (k * x).sum()], [(k * x).sum(), (k * x * x).sum()]])
        w0, th = np.linalg.solve(A, [W, 0.0])
        F = k * (w0 + th * x)
    return F + np.array([a.unsprung_mass * g for a in ax])


@dataclass
class RollingAxle:
    tread_node: int
    tread_marker: int
    brake: int            # CoordinateSpringDamper body x - tread x
    load_body: int        # LoadCoordinate on body x
    load_tread: int       # LoadCoordinate on tread x
    m_spin: float         # I / R^2 [kg]
    radius: float
    k_x: float            # carcass stiffness C_kappa / sigma_kappa [N/m]
    C_kappa: float
    sigma: float
    mu: float
    f_r: float
    v_rr: float
    share: float          # static load share of the axle in the vehicle
    static_load: float


@dataclass
class RollingVehicle:
    placement: object
    body_node: int
    axles: List[RollingAxle] = field(default_factory=list)


def build_rolling(mbs, bv, *, x_contacts0, gravity: float) -> RollingVehicle:
    """Add tread nodes, spin inertia, brake springs and torque loads of one rolling vehicle
    (after :func:`vbi_exudyn.engine.vehicles.build_vehicle`). ``x_contacts0``: the axles'
    contact x [m] at t = 0."""
    p = bv.placement
    v = p.vehicle
    tyre = p.tyre
    drv = p.driver
    g = gravity if gravity > 0 else 9.81
    loads = static_axle_loads(v, g)
    share = loads / loads.sum()
    extra_inertia = getattr(drv, "reflected_inertia", 0.0)
    body = bv.body_node
    nb = 3 if bv.rigid else 2
    body_x = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=body, coordinate=0))
    rv = RollingVehicle(placement=p, body_node=int(body))
    for ia, a in enumerate(v.axles):
        I = tyre.spin_inertia + extra_inertia * share[ia]
        R = tyre.radius
        m_w = I / R ** 2
        C = tyre.slip_stiffness(loads[ia])
        k_x = C / tyre.sigma_kappa
        mu = tyre.mu if tyre.mu is not None else (a.tyre_friction if a.tyre_friction is not None else 0.7)
        tau = mbs.AddNode(eii.NodePoint2D(referenceCoordinates=[float(x_contacts0[ia]), 0.0],
                                          initialVelocities=[0.0, 0.0], visualization=eii.VNodePoint2D(show=False)))
        M = np.zeros((nb + 2, nb + 2))
        M[0, 0] = m_w
        M[0, nb] = M[nb, 0] = -m_w
        M[nb, nb] = m_w
        M[nb + 1, nb + 1] = m_w
        K = np.zeros_like(M)
        K[nb + 1, nb + 1] = m_w * TREAD_Y_RATE
        mbs.AddObject(eii.ObjectGenericODE2(nodeNumbers=[body, tau], massMatrix=M, stiffnessMatrix=K,
                                            dampingMatrix=np.zeros_like(M),
                                            visualization=eii.VObjectGenericODE2(show=False)))
        t_pos = mbs.AddMarker(eii.MarkerNodePosition(nodeNumber=tau))
        t_x = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=tau, coordinate=0))
        # brake / lock spring, active in the static stage (a free-rolling vehicle has no static x restraint)
        brake = mbs.AddObject(eii.ObjectConnectorCoordinateSpringDamper(
            markerNumbers=[body_x, t_x], stiffness=BRAKE_STIFFNESS * k_x, damping=0.0, offset=0.0,
            activeConnector=True, visualization=eii.VObjectConnectorCoordinateSpringDamper(show=False)))
        lb = mbs.AddLoad(eii.LoadCoordinate(markerNumber=body_x, load=0.0))
        lt = mbs.AddLoad(eii.LoadCoordinate(markerNumber=t_x, load=0.0))
        rv.axles.append(RollingAxle(tread_node=int(tau), tread_marker=int(t_pos), brake=int(brake), load_body=int(lb),
                                    load_tread=int(lt), m_spin=m_w, radius=R, k_x=k_x, C_kappa=C,
                                    sigma=tyre.sigma_kappa, mu=float(mu), f_r=tyre.rolling_resistance,
                                    v_rr=tyre.v_rr, share=float(share[ia]), static_load=float(loads[ia])))
    return rv


class RollingSet:
    """Drivers, brakes and spin states of all rolling vehicles of one system (runtime)."""

    def __init__(self, rolling: List[RollingVehicle], contacts, duration: float, dt: float):
        self.vehicles = rolling
        self.cs = contacts
        self.duration = duration
        self.dt = dt
        rows = [(iv, ia, ax) for iv, rv in enumerate(rolling) for ia, ax in enumerate(rv.axles)]
        self.rows = rows
        self.n = len(rows)
        self.iv = np.array([r[0] for r in rows], dtype=int)
        self.brake = [r[2].brake for r in rows]
        self.k_b = np.array([BRAKE_STIFFNESS * r[2].k_x for r in rows])
        self.R = np.array([r[2].radius for r in rows])
        self.off_b = np.zeros(self.n)
        self.off_b_c = np.zeros(self.n)
        self.rate_b = np.zeros(self.n)
        self.limit_b = np.full(self.n, np.inf)   # brake force limit T_b / R [N] (inf: locked, parked)
        self.active_b = np.ones(self.n, dtype=bool)
        self.state = np.zeros(len(rolling), dtype=int)
        self.onset = [None] * len(rolling)
        self.loads_sent = np.full((self.n, 2), np.nan)
        self.t_c = 0.0
        self.started = False
        self.travelled = np.zeros(len(rolling))
        self.x0 = None
        self.repeats = 0
        self.brake_work = 0.0

    def finalize(self, mbs, n_ode2: int, ground_x_index: int) -> None:
        ltg = mbs.systemData.GetNodeLTGODE2
        self.ib = np.array([ltg(self.vehicles[iv].body_node)[0] for iv, _, _ in self.rows], dtype=int)
        self.it = np.array([ltg(ax.tread_node)[0] for _, _, ax in self.rows], dtype=int)
        self.ground_ax = ground_x_index  # index of the approach ground's x (n_ode2: a fixed ground)
        # contact rows of the ContactSet belonging to the rolling axles
        cs = self.cs
        self.crow = np.array([cs.rolling_row[(iv, ia)] for iv, ia, _ in self.rows], dtype=int)

    # -------------------------------------------------------------- kinematics
    def spin_speed(self, v) -> np.ndarray:
        """R Omega = x_b' - tau' [m/s] per axle."""
        return v[self.ib] - v[self.it]

    def vehicle_speed(self, v) -> np.ndarray:
        """Speedometer speed along the travel direction [m/s] per vehicle (mean R Omega)."""
        s = self.spin_speed(v)
        out = np.zeros(len(self.vehicles))
        for k, rv in enumerate(self.vehicles):
            rows = self.iv == k
            out[k] = rv.placement.direction * float(np.mean(s[rows]))
        return out

    # -------------------------------------------------------------- per step
    def pre_step(self, mbs, t: float, q, v, a_ground: float, fn) -> None:
        """Driver torques, brake onset/limits, loads (t = end of the step)."""
        h = max(t - self.t_c, 0.0)
        if not self.started:
            self._start(mbs)
        spd = self.vehicle_speed(v)
        self.travelled += np.abs(spd) * h
        sp = self.spin_speed(v)
        for k, rv in enumerate(self.vehicles):
            p = rv.placement
            d = p.driver
            rows = np.flatnonzero(self.iv == k)
            M = p.vehicle.total_mass
            T_drive = 0.0
            if d.kind == "brake" and self.onset[k] is None:
                if d.trigger == "time":
                    if t >= d.time + d.reaction_time - 1e-12:
                        self.onset[k] = d.time + d.reaction_time
                elif abs(a_ground) > d.threshold:
                    self.onset[k] = t + d.reaction_time
            braking = d.kind == "brake" and self.onset[k] is not None and t >= self.onset[k] - 1e-12
            if d.kind in ("cruise", "in_gear") or (d.kind == "brake" and not braking):
                tc = d.time_constant if d.kind != "brake" else d.cruise_time_constant
                lim = getattr(d, "torque_limit", None)
                R0 = rv.axles[0].radius
                if lim is None:
                    lim = 0.3 * M * 9.81 * R0
                vt = p.target_speed(t, self.travelled[k])
                rr = sum(ax.f_r * ax.static_load * ax.radius for ax in rv.axles)
                T_drive = float(np.clip(R0 * M * (vt - spd[k]) / tc + rr, -lim, lim))
            if braking:
                ramp = 1.0 if d.ramp_time <= 0 else min(1.0, (t - self.onset[k]) / d.ramp_time)
                for c in rows:
                    ax = self.rows[c][2]
                    F = ramp * d.deceleration * M * ax.share
                    if d.abs and fn is not None:
                        F = min(F, ax.mu * max(float(fn[self.crow[c]]), 0.0))
                    self.limit_b[c] = F
                    if not self.active_b[c]:
                        self._activate(mbs, c, q)
                self.state[k] = BRAKE_ON
            # loads: drive torque shared by static load, rolling resistance against the spin
            for c in rows:
                ax = self.rows[c][2]
                N = float(fn[self.crow[c]]) if fn is not None else ax.static_load
                rr = ax.f_r * max(N, 0.0) * float(np.clip(sp[c] / ax.v_rr, -1.0, 1.0))
                Fw = p.direction * T_drive * ax.share / ax.radius - rr
                self._send_load(mbs, c, Fw)
        if np.any(self.active_b & (self.rate_b != 0.0)):
            self.off_b = self.off_b_c + self.rate_b * h
            for c in np.flatnonzero(self.active_b & (self.rate_b != 0.0)).tolist():
                mbs.SetObjectParameter(self.brake[c], "offset", float(self.off_b[c]))

    def _send_load(self, mbs, c, Fw) -> None:
        if Fw != self.loads_sent[c, 0]:
            mbs.SetLoadParameter(self.rows[c][2].load_body, "load", float(Fw))
            mbs.SetLoadParameter(self.rows[c][2].load_tread, "load", float(-Fw))
            self.loads_sent[c, 0] = Fw

    def _start(self, mbs) -> None:
        """First step: release the static lock of every wheel that is not parked."""
        self.started = True
        for c, (iv, ia, ax) in enumerate(self.rows):
            if self.vehicles[iv].placement.driver.kind != "parked":
                mbs.SetObjectParameter(self.brake[c], "activeConnector", False)
                self.active_b[c] = False

    def _activate(self, mbs, c, q) -> None:
        """Apply the brake of row c without a force jump: its offset is the current x_b - tau."""
        o = float(q[self.it[c]] - q[self.ib[c]])
        self.off_b[c] = self.off_b_c[c] = o
        self.rate_b[c] = 0.0
        mbs.SetObjectParameter(self.brake[c], "offset", o)
        mbs.SetObjectParameter(self.brake[c], "activeConnector", True)
        self.active_b[c] = True

    def brake_force(self, q) -> np.ndarray:
        """Brake spring force k_b (tau - x_b - offset) [N] (connector convention)."""
        return np.where(self.active_b, self.k_b * (q[self.it] - q[self.ib] - self.off_b), 0.0)

    def post_newton(self, mbs, q) -> float:
        """Return mapping of the brake force |f_b| <= T_b / R (the contact kernels' tyre return
        mapping with the brake limit as 'mu N')."""
        if not self.active_b.any() or not np.isfinite(self.limit_b[self.active_b]).any():
            return 0.0
        from . import contact_kernels as ck

        f = self.brake_force(q)
        par = np.zeros((self.n, 10))
        par[:, ck.KX] = self.k_b
        par[:, ck.MU] = np.where(np.isfinite(self.limit_b), 1.0, np.inf)
        lim = np.where(np.isfinite(self.limit_b), self.limit_b, 0.0)
        new, moved, _, repeat = ck.tyre_return_mapping(f, lim, par, self.off_b, self.off_b_c, self.active_b,
                                                       BRAKE_TOL, BRAKE_REPEAT_TOL)
        if not moved.any():
            return 0.0
        self.off_b[moved] = new[moved]
        for c in np.flatnonzero(moved).tolist():
            mbs.SetObjectParameter(self.brake[c], "offset", float(self.off_b[c]))
        if repeat:
            self.repeats += 1
            return DISCONTINUOUS_REPEAT
        return 0.0

    def commit(self, t: float, q) -> None:
        h = t - self.t_c
        if h > 0:
            f = self.brake_force(q)
            slid = self.active_b & (self.off_b != self.off_b_c)
            self.brake_work += float(np.sum(np.abs(f[slid] * (self.off_b[slid] - self.off_b_c[slid]))))
            self.rate_b = np.where(slid, (self.off_b - self.off_b_c) / h, 0.0)
        self.off_b_c = self.off_b.copy()
        self.t_c = float(t)
        for k in range(len(self.vehicles)):
            rows = self.iv == k
            if self.state[k] != BRAKE_OFF:
                self.state[k] = BRAKE_LOCKED if np.all(self.rate_b[rows] == 0.0) and np.all(self.active_b[rows]) else BRAKE_ON

    def warn_unfired(self) -> None:
        for k, rv in enumerate(self.vehicles):
            d = rv.placement.driver
            if d.kind == "brake" and self.onset[k] is None:
                what = (f"t = {d.time + d.reaction_time:g} s" if d.trigger == "time"
                        else f"ground acceleration > {d.threshold:g} m/s^2")
                warnings.warn(f"vehicle {rv.placement.vehicle.name!r}: the brake trigger ({what}) did not fire "
                              f"within the run ({self.duration:g} s)", UserWarning, stacklevel=3)


# ------------------------------------------------------------------ wiring (called from engine/model.py)
def build_all(mbs, scenario, vehicles) -> list:
    """RollingVehicle (or None for a held vehicle) of every built vehicle."""
    from .vehicles import axle_offsets

    out = []
    for bv in vehicles:
        p = bv.placement
        if not p.rolling:
            out.append(None)
            continue
        xf, _ = p.front_axle_x(np.array([0.0]), scenario.deck.length)
        out.append(build_rolling(mbs, bv, x_contacts0=float(xf[0]) + axle_offsets(p), gravity=scenario.gravity))
    return out


def make_set(mbs, rolling, contacts, scenario, sub, n_ode2: int):
    """The RollingSet of a compiled system (after Assemble), or None without rolling vehicles."""
    if not any(r is not None for r in rolling):
        return None
    rs = RollingSet([r for r in rolling if r is not None], contacts, scenario.duration, scenario.dt)
    g0 = sub.support_ground[0]
    gx = list(mbs.systemData.GetNodeLTGODE2(g0.node))[0] if g0.drive_x >= 0 else n_ode2
    rs.finalize(mbs, n_ode2, gx)
    return rs


def install(rs, hooks, sdata) -> None:
    """Register the driver / brake hooks (before the contact placement of the same step)."""

    def pre(mbs_, t):
        q = hooks.q_ext(mbs_)
        v = np.append(sdata.GetODE2Coordinates_t(), 0.0)
        a = np.append(sdata.GetODE2Coordinates_tt(), 0.0)
        rs.pre_step(mbs_, t, q, v, float(a[rs.ground_ax]), rs.cs._fn_last)

    hooks.pre_step.append(pre)
    hooks.post_newton.append(lambda mbs_, t: rs.post_newton(mbs_, hooks.q_ext(mbs_)))
    hooks.post_step.append(lambda mbs_, t: rs.commit(t, hooks.q_ext(mbs_)))


def add_channels(rec, rs, mbs) -> None:
    """Per rolling axle ``slip``, ``spin_rate``, ``longitudinal_force``, ``sliding``; per rolling
    vehicle ``x`` (front contact), ``speed``, ``brake_state``."""
    if rs is None:
        return
    cs = rs.cs
    crow = rs.crow
    sdata = mbs.systemData
    front = [int(np.flatnonzero(rs.iv == k)[0]) for k in range(len(rs.vehicles))]
    dirs = np.array([rv.placement.direction for rv in rs.vehicles], dtype=float)

    def channels(q, v_, a_):
        v = np.append(sdata.GetODE2Coordinates_t(), 0.0)
        _, _, f = cs._kinematics(q, v)
        f = f[crow]
        on = cs.in_contact[crow]
        F = np.where(on, -f, 0.0)                        # tyre force on the vehicle along +x [N]
        fn = cs._fn_last if cs._fn_last is not None else cs.forces(q, v)[0]
        lim = cs.mu_x[crow] * np.maximum(fn[crow], 0.0)
        sliding = (on & (np.abs(F) >= lim * (1.0 - 10 * BRAKE_TOL))).astype(float)
        spin = rs.spin_speed(v)                           # R Omega [m/s]
        vx = cs.vx[crow]
        slip = (spin - vx) / np.maximum(np.abs(vx), [ax.v_rr for _, _, ax in rs.rows])
        speed = dirs * v[rs.ib[front]]
        return np.concatenate([slip, spin / rs.R, F, sliding, cs.x[crow][front], speed, rs.state.astype(float)])

    names_w = [cs.names[c] for c in crow]
    vnames = [f"vehicle/{rv.placement.vehicle.name}" for rv in rs.vehicles]
    names = ([f"{w}/slip" for w in names_w] + [f"{w}/spin_rate" for w in names_w]
             + [f"{w}/longitudinal_force" for w in names_w] + [f"{w}/sliding" for w in names_w]
             + [f"{v}/x" for v in vnames] + [f"{v}/speed" for v in vnames] + [f"{v}/brake_state" for v in vnames])
    units = ["1"] * rs.n + ["rad/s"] * rs.n + ["N"] * rs.n + ["1"] * rs.n + ["m"] * len(vnames) + ["m/s"] * len(vnames) + ["1"] * len(vnames)
    rec.computed(names, units, channels)


def meta(rs) -> dict:
    """``meta["rolling"]``: brake onsets, brake step repeats, dissipated brake / creep work."""
    rs.warn_unfired()
    return {"brake_onset": {rv.placement.vehicle.name: rs.onset[k] for k, rv in enumerate(rs.vehicles)},
            "brake_repeats": int(rs.repeats), "brake_work_J": float(rs.brake_work),
            "creep_work_J": float(rs.cs.creep_work)}
