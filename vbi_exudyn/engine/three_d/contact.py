"""Moving tyre contacts on the 3D deck (the 2D "moving marker" pattern, per wheel).

Every wheel has one ``MarkerBodyPosition`` per deck element it can reach (and the ground node of
each approach road) with its tyre connectors, inactive. PreStep moves the marker of the element
under the wheel to the contact point at the step's end time -- at the wheel's lateral position
``z_ref + slip_z`` on the (eccentric) deck cross-section -- and switches its connectors on.
A wheel with unsprung mass has two built-in spring-dampers: vertical (deck point - wheel node)
and horizontal (deck point - body point at road level under the wheel, x longitudinal, z
lateral); a wheel without unsprung mass has one with all three directions.

PostNewton works on the converged step: unilateral active set (lift-off when the contact force
becomes tensile, landing on penetration; the step is repeated). The combined tyre friction limit
|(F_x, F_z)| <= mu N is a return mapping of the elastic horizontal force: the excess moves the
contact point (the spring offset / marker position). With ``iterate_slip`` (default) it is applied
in PostNewton and the step repeated, as in 2D; without, the slip is committed once per converged
step in PostStep and the tyre force may exceed mu N within that step (measured: 3D benchmark
1.7x faster; gross sliding onset +0.56 % instead of +0.42 % of mu g; body acceleration peaks
while sliding 2.6 % higher).

Connector convention: f = k (p1 - p0 - offset) + d (v1 - v0) acts as -f on the vehicle
(marker 1); the contact force is compression positive, N = -f_y.
"""
from __future__ import annotations

from typing import List

import numpy as np

from .._exu import eii, exu
from ..hooks import DISCONTINUOUS_REPEAT
from ..plasticity import radial_scale
from .deck import BuiltDeck3D, Ground3D
from .vehicles import BuiltVehicle3D, axle_offsets

TENSION_TOL = 1.0e-9
PENETRATION_TOL = 1.0e-9
#: relative overshoot of the friction limit accepted on a converged step
FRICTION_TOL = 1.0e-4
ROAD, ROAD_EXIT = -1, -3
MARGIN = 1.0  # [m] of deck around each wheel's travel that gets connectors

_FORCE = exu.OutputVariableType.Force
_POS = exu.OutputVariableType.Position


class ContactSet3D:
    def __init__(self, mbs, *, deck: BuiltDeck3D, approach: Ground3D, exit_: Ground3D, vehicles: List[BuiltVehicle3D],
                 deck_length: float, duration: float, dt: float, unilateral: bool, iterate_slip: bool = True):
        self.deck = deck
        self._roads = {ROAD: approach, ROAD_EXIT: exit_}  # (energy read-out: the road points)
        self._road_ltg = None
        self.iterate_slip = iterate_slip
        self.L = float(deck_length)
        self.unilateral = unilateral
        self.dt = dt
        self.vehicles = vehicles
        n_out = int(round(duration / dt)) + 3
        t_grid = np.arange(n_out) * dt
        rows = []
        for iv, bv in enumerate(vehicles):
            p = bv.placement
            offs = axle_offsets(p)
            xf, vf = p.front_axle_x(t_grid, self.L)
            for w in bv.wheels:
                rows.append(dict(iv=iv, w=w, off=offs[w.axle], x=xf + offs[w.axle], v=vf))
        self.n = n = len(rows)
        self.x_table = np.array([r["x"] for r in rows]).T.copy() if rows else np.zeros((n_out, 0))
        self.v_table = np.array([r["v"] for r in rows]).T.copy() if rows else np.zeros((n_out, 0))
        self.offset = np.array([r["off"] for r in rows])
        self.wheels = [r["w"] for r in rows]
        self.vehicle_index = np.array([r["iv"] for r in rows], dtype=int)
        self.names = [f"vehicle/{vehicles[r['iv']].name}/{r['w'].label}" for r in rows]
        self.k = np.array([w.k for w in self.wheels]).reshape(n, 3)
        self.mu = np.array([w.mu for w in self.wheels])
        self.h = np.array([w.contact_height for w in self.wheels])
        self.z_ref = np.array([w.z_ref for w in self.wheels])
        self.split = np.array([not w.on_body for w in self.wheels], dtype=bool)
        # a longitudinal tyre damper sees the travel speed (the contact point moves over material
        # points): explicit load pairs c_x v cancel that, as in 2D
        self.cx = np.array([w.c[0] for w in self.wheels]) if n else np.zeros(0)
        self.has_cx = bool(np.any(self.cx > 0))
        self.vehicle_load = [int(mbs.AddLoad(eii.LoadForceVector(markerNumber=w.horizontal_marker, loadVector=[0.0, 0.0, 0.0])))
                             if self.has_cx else -1 for w in self.wheels]
        self.slip = np.zeros((n, 2))  # committed tyre slip (x, z) [m]
        self.conn = []
        ne = len(deck.elements)
        for r in rows:
            w = r["w"]
            table = {}
            lo, hi = r["x"].min() - MARGIN, r["x"].max() + MARGIN
            if hi >= 0.0 and lo <= self.L:
                e_lo, _ = deck.locate(np.array([max(lo, 0.0)]))
                e_hi, _ = deck.locate(np.array([min(hi, self.L)]))
                for e in range(int(e_lo[0]), min(int(e_hi[0]), ne - 1) + 1):
                    m = int(mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=deck.elements[e], localPosition=[0.0, 0.0, w.z_ref])))
                    table[e] = (m,) + self._connectors(mbs, m, w) + (self._load(mbs, m),)
            for code, gr, used in ((ROAD, approach, r["x"].min() < 0.0), (ROAD_EXIT, exit_, r["x"].max() > self.L)):
                if used:
                    # a moving marker on the ground body, like on the deck (a fixed marker with a moving
                    # spring offset made Newton stagnate for wheels with unsprung mass, measured)
                    m = int(mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=gr.body, localPosition=[0.0, 0.0, w.z_ref])))
                    table[code] = (m,) + self._connectors(mbs, m, w) + (self._load(mbs, m),)
            self.conn.append(table)
        self.location = np.full(n, -2, dtype=int)
        self.active = [None] * n
        self.in_contact = np.ones(n, dtype=bool)
        self.flips = np.zeros(n, dtype=int)
        self.x = np.zeros(n)
        self.v = np.zeros(n)
        self.switches = 0
        self.lift_events = 0
        self.slide_events = 0

    def _load(self, mbs, m0) -> int:
        return int(mbs.AddLoad(eii.LoadForceVector(markerNumber=m0, loadVector=[0.0, 0.0, 0.0]))) if self.has_cx else -1

    @staticmethod
    def _connectors(mbs, m0, w):
        """(vertical connector, horizontal connector); the same one for a wheel without unsprung mass."""
        def add(marker, k, c):
            return int(mbs.AddObject(eii.ObjectConnectorCartesianSpringDamper(
                markerNumbers=[m0, marker], stiffness=list(map(float, k)), damping=list(map(float, c)),
                offset=[0.0, 0.0, 0.0], activeConnector=False,
                visualization=eii.VObjectConnectorCartesianSpringDamper(show=False))))
        if w.on_body:
            c = add(w.contact_marker, w.k, w.c)
            return c, c
        mask_v, mask_h = np.array([0.0, 1.0, 0.0]), np.array([1.0, 0.0, 1.0])
        return add(w.contact_marker, w.k * mask_v, w.c * mask_v), add(w.horizontal_marker, w.k * mask_h, w.c * mask_h)

    def travel(self, t: float):
        """Contact x [m] and travel velocity [m/s] of every wheel at time t."""
        k = int(round(t / self.dt))
        if abs(k * self.dt - t) <= 1e-9 * self.dt and k < len(self.x_table):
            return self.x_table[k], self.v_table[k]
        x, v = np.empty(self.n), np.empty(self.n)
        for c in range(self.n):
            bv = self.vehicles[self.vehicle_index[c]]
            xf, vf = bv.placement.front_axle_x(np.array([t]), self.L)
            x[c], v[c] = xf[0] + self.offset[c], vf[0]
        return x, v

    def _switch(self, mbs, c, on: bool):
        _, cv, ch, ld = self.active[c]
        mbs.SetObjectParameter(cv, "activeConnector", on)
        if ch != cv:
            mbs.SetObjectParameter(ch, "activeConnector", on)
        if self.has_cx:
            f = float(self.cx[c] * self.v[c]) if on else 0.0
            mbs.SetLoadParameter(ld, "loadVector", [-f, 0.0, 0.0])
            mbs.SetLoadParameter(self.vehicle_load[c], "loadVector", [f, 0.0, 0.0])

    def place(self, mbs, t_next: float) -> None:
        x, self.v = self.travel(t_next)
        self.x = x
        self.flips[:] = 0
        on = (x >= 0.0) & (x <= self.L)
        e, xi = self.deck.locate(x)
        loc = np.where(on, e, np.where(x < 0.0, ROAD, ROAD_EXIT))
        for c in range(self.n):
            if loc[c] != self.location[c]:
                if loc[c] not in self.conn[c]:
                    raise RuntimeError(f"{self.names[c]}: no connector prepared at location {loc[c]} (x = {x[c]:.3f} m)")
                if self.active[c] is not None:
                    self._switch(mbs, c, False)
                self.active[c] = self.conn[c][loc[c]]
                self.location[c] = loc[c]
                if self.in_contact[c]:
                    self._switch(mbs, c, True)
            elif self.has_cx and self.in_contact[c]:
                self._switch(mbs, c, True)  # the travel speed may change
            self._set_position(mbs, c, xi[c] if loc[c] >= 0 else None)

    def _set_position(self, mbs, c, xi):
        """Move wheel c's road marker to the contact point (deck: local coordinate ``xi`` from the
        element start; road: ``xi`` None, the global x) and set the slip offsets."""
        m0, cv, ch, _ = self.active[c]
        sx, sz = self.slip[c]
        z = float(self.z_ref[c] + sz)
        if xi is not None:
            le = self.deck.element_length[self.location[c]]
            mbs.SetMarkerParameter(m0, "localPosition", [float(xi - 0.5 * le), 0.0, z])
        else:
            mbs.SetMarkerParameter(m0, "localPosition", [float(self.x[c]), 0.0, z])
        mbs.SetObjectParameter(cv, "offset", [float(sx), float(self.h[c]), 0.0])
        if ch != cv:
            mbs.SetObjectParameter(ch, "offset", [float(sx), 0.0, 0.0])

    # ------------------------------------------------------------------ forces
    def forces(self, mbs) -> np.ndarray:
        """Tyre forces f (n, 3) in the connector convention (0 for airborne wheels)."""
        f = np.zeros((self.n, 3))
        for c in range(self.n):
            if self.in_contact[c]:
                _, cv, ch, _ = self.active[c]
                fv = mbs.GetObjectOutput(cv, _FORCE)
                if ch == cv:
                    f[c] = fv
                else:
                    fh = mbs.GetObjectOutput(ch, _FORCE)
                    f[c] = (fh[0], fv[1], fh[2])
        return f

    def normal_forces(self, mbs) -> np.ndarray:
        N = np.zeros(self.n)
        for c in np.flatnonzero(self.in_contact):
            N[c] = -mbs.GetObjectOutput(self.active[c][1], _FORCE)[1]
        return N

    def penetration(self, mbs, c) -> float:
        m0 = self.active[c][0]
        p0 = mbs.GetMarkerOutput(m0, _POS)
        p1 = mbs.GetMarkerOutput(self.wheels[c].contact_marker, _POS)
        return float(self.h[c] - (p1[1] - p0[1]))

    def contact_z(self, mbs) -> np.ndarray:
        """Absolute z of each tyre's contact point on the vehicle side [m]."""
        return np.array([mbs.GetMarkerOutput(w.horizontal_marker, _POS)[2] for w in self.wheels])

    def deck_point_z(self, mbs) -> np.ndarray:
        """Lateral displacement of the road surface under each wheel [m]."""
        out = np.zeros(self.n)
        for c in range(self.n):
            p0 = mbs.GetMarkerOutput(self.active[c][0], _POS)
            out[c] = p0[2] - (self.z_ref[c] + self.slip[c, 1])
        return out

    def energy_sample(self, mbs) -> dict:
        """Tyre energy read-out of the current (converged) state for :mod:`vbi_exudyn.engine.energy`:
        ``stored`` spring energy [J], ``damping`` dissipation power [W], ``force`` F (n, 3) the tyre
        transmits to the road point [N], ``elastic_h`` elastic horizontal force (n, 2) x / z [N],
        ``slip`` (n, 2) [m], ``in_contact`` (n,) and ``snap`` (location, x) for :meth:`road_points`.

        Per connector of a wheel in contact: stretch s = p1 - p0 - offset (Exudyn's ``Displacement``),
        material relative velocity w (``Velocity``), damper force f_d = c w - c_x v e_x (the explicit
        load pair of a longitudinal damper belongs to it), F = k s + f_d. The contact point travels at
        v along the road tangent t = dp0/dx (deck: the element's position field at the marker's local
        point, road: e_x), so ds/dt = w - v t: the damper dissipates f_d (w - v t); the tyre hands
        F (v t) to the prescribed travel, integrated in energy.py as -F dA over the moves A of the road
        point (which also catches the step where a wheel leaves the deck for the road); slip moves the
        offset (x) or the marker (z) and dissipates F_el Delta slip (energy.py)."""
        U = Pd = 0.0
        F = np.zeros((self.n, 3))
        fh = np.zeros((self.n, 2))
        ex = np.array([1.0, 0.0, 0.0])
        for c in np.flatnonzero(self.in_contact):
            m0, cv, ch, _ = self.active[c]
            loc = int(self.location[c])
            t = ex
            if loc >= 0:
                lp = np.asarray(mbs.GetMarkerParameter(m0, "localPosition"), dtype=float)
                h = 0.25 * float(self.deck.element_length[loc])
                el = self.deck.elements[loc]
                pa, pb = (np.asarray(mbs.GetObjectOutputBody(el, _POS, localPosition=[float(lp[0] + sg * h), float(lp[1]),
                                                                                      float(lp[2])]))
                          for sg in (-1.0, 1.0))
                t = (pb - pa) / (2.0 * h)  # exact: the element interpolates linearly along x
            vt = self.v[c] * t
            for conn in ((cv,) if ch == cv else (cv, ch)):
                k = np.asarray(mbs.GetObjectParameter(conn, "stiffness"), dtype=float)
                cc = np.asarray(mbs.GetObjectParameter(conn, "damping"), dtype=float)
                s = np.asarray(mbs.GetObjectOutput(conn, exu.OutputVariableType.Displacement), dtype=float)  # p1 - p0 - offset
                w = np.asarray(mbs.GetObjectOutput(conn, exu.OutputVariableType.Velocity), dtype=float)
                fe, fd = k * s, cc * w
                if conn == ch and self.has_cx:
                    fd[0] -= self.cx[c] * self.v[c]
                U += 0.5 * float(fe @ s)
                Pd += float(fd @ (w - vt))
                F[c] += fe + fd
                if conn == ch:
                    fh[c] = fe[[0, 2]]
        if self._road_ltg is None:
            self._road_ltg = {code: (np.asarray(list(mbs.systemData.GetNodeLTGODE2(g.node)))[:3] if g.moving else None)
                              for code, g in self._roads.items()}
        return {"stored": U, "damping": Pd, "force": F, "elastic_h": fh, "slip": self.slip.copy(),
                "in_contact": self.in_contact.copy(), "snap": (self.location.copy(), self.x.copy())}

    def road_points(self, q, snap) -> np.ndarray:
        """Road points (n, 3) under the wheels at their reference lateral positions (without lateral
        slip) for the saved ``snap`` (location, x) of :meth:`energy_sample` and the extended coordinates
        ``q``: on the deck the linear interpolation of r + z r_z of the element's two nodes (the
        ``MarkerBodyPosition`` of the element), on the road the ground node plus (x, 0, z)."""
        loc, x = snap
        d = self.deck
        out = np.zeros((self.n, 3))
        for c in range(self.n):
            z = float(self.z_ref[c])
            if loc[c] >= 0:
                e = int(loc[c])
                xi = (x[c] - d.x_nodes[e]) / d.element_length[e]
                for j, wj in ((e, 1.0 - xi), (e + 1, xi)):
                    i = d.coord_index[j]
                    out[c] += wj * (np.array([d.x_nodes[j], 0.0, z]) + q[i:i + 3] + z * q[i + 6:i + 9])
            else:
                g = self._road_ltg[int(loc[c])]
                out[c] = np.array([x[c], 0.0, z]) + (q[g] if g is not None else 0.0)
        return out

    def post_newton(self, mbs) -> float:
        f = self.forces(mbs)
        N = -f[:, 1]
        changed = False
        if self.unilateral:
            lift = self.in_contact & (N < -TENSION_TOL * self.k[:, 1])
            land = np.zeros(self.n, dtype=bool)
            for c in np.flatnonzero(~self.in_contact):
                land[c] = self.penetration(mbs, c) > PENETRATION_TOL
            frozen = self.flips >= 2
            lift &= ~frozen
            land &= ~frozen
            for c in np.flatnonzero(lift | land):
                self.flips[c] += 1
                self.in_contact[c] = bool(land[c])
                self._switch(mbs, c, bool(land[c]))
            self.lift_events += int(lift.sum())
            self.switches += int(lift.sum() + land.sum())
            changed = bool(lift.any() or land.any())
        if self.iterate_slip and self._return_map(mbs, f, N):
            changed = True
        return DISCONTINUOUS_REPEAT if changed else 0.0

    def _return_map(self, mbs, f, N) -> int:
        """Combined tyre friction |(F_x, F_z)| <= mu N: return mapping of the elastic horizontal force
        (the damper part would make a repeated step overshoot again), :func:`~vbi_exudyn.engine.
        plasticity.radial_scale`; returns the number of tyres that slid (their contact points moved)."""
        lim = self.mu * np.maximum(N, 0.0)
        near = self.in_contact & (np.hypot(f[:, 0], f[:, 2]) > 0.9 * lim)
        cs = np.flatnonzero(near)
        if not cs.size:
            return 0
        fh = np.empty((cs.size, 2))
        for i, c in enumerate(cs):
            m0, _, ch, _ = self.active[c]
            p0 = np.asarray(mbs.GetMarkerOutput(m0, _POS))
            p1 = np.asarray(mbs.GetMarkerOutput(self.wheels[c].horizontal_marker, _POS))
            off = np.asarray(mbs.GetObjectParameter(ch, "offset"))
            fh[i] = (self.k[c] * (p1 - p0 - off))[[0, 2]]
        scale, over = radial_scale(fh, lim[cs], lim[cs] * (1.0 + FRICTION_TOL) + 1e-9 * self.k[cs, 0])
        slid = 0
        for i in np.flatnonzero(over):
            c = cs[i]
            m0 = self.active[c][0]
            self.slip[c] += fh[i] * (1.0 - scale[i]) / self.k[c, [0, 2]]
            xi = None
            if self.location[c] >= 0:
                xi = float(np.asarray(mbs.GetMarkerParameter(m0, "localPosition"))[0]) + 0.5 * self.deck.element_length[self.location[c]]
            self._set_position(mbs, c, xi)
            slid += 1
        self.slide_events += slid
        return slid

    def commit_slip(self, mbs) -> None:
        """PostStep: commit the tyre slip of the converged step (when steps are not iterated)."""
        if not self.iterate_slip:
            f = self.forces(mbs)
            self._return_map(mbs, f, -f[:, 1])
