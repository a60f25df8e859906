"""Moving tyre contacts on the 3D deck (the 2D "moving marker" pattern, per wheel).

Every wheel has one ``MarkerBodyPosition`` + ``CartesianSpringDamper`` per deck element it can
reach (and one on each approach road's ground node). PreStep moves the marker of the element
under the wheel to the contact point at the step's end time -- at the wheel's lateral position
``z_ref + slip_z`` on the (eccentric) deck cross-section -- and switches that connector on.
The tyre is the built-in spring-damper: x longitudinal, y vertical (radial), z lateral.

PostNewton works on the converged step: unilateral active set (lift-off when the contact force
becomes tensile, landing on penetration) and the combined tyre friction limit
|(F_x, F_z)| <= mu N (return mapping: the excess moves the contact point, i.e. the spring
offset / marker position, and the step is repeated). Forces are read from the connectors.

Connector convention: f = k (p1 - p0 - offset) + d (v1 - v0) acts as -f on the vehicle
(marker 1); the contact force is compression positive, N = -f_y.
"""
from __future__ import annotations

from typing import List

import numpy as np

from .._exu import eii, exu
from ..hooks import DISCONTINUOUS_REPEAT
from .deck import BuiltDeck3D, Ground3D
from .vehicles import BuiltVehicle3D, axle_offsets

TENSION_TOL = 1.0e-9
PENETRATION_TOL = 1.0e-9
ROAD, ROAD_EXIT = -1, -3
MARGIN = 1.0  # [m] of deck around each wheel's travel that gets connectors

_FORCE = exu.OutputVariableType.Force
_POS = exu.OutputVariableType.Position


class ContactSet3D:
    def __init__(self, mbs, *, deck: BuiltDeck3D, approach: Ground3D, exit_: Ground3D, vehicles: List[BuiltVehicle3D],
                 deck_length: float, duration: float, dt: float, unilateral: bool):
        self.deck = deck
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
                rows.append(dict(iv=iv, w=w, off=offs[w.axle], x=xf + offs[w.axle]))
        self.n = n = len(rows)
        self.x_table = np.array([r["x"] for r in rows]).T.copy() if rows else np.zeros((n_out, 0))
        self.offset = np.array([r["off"] for r in rows])
        self.wheels = [r["w"] for r in rows]
        self.vehicle_index = np.array([r["iv"] for r in rows], dtype=int)
        self.names = [f"vehicle/{vehicles[r['iv']].name}/{r['w'].label}" for r in rows]
        self.k = np.array([w.k for w in self.wheels]).reshape(n, 3)
        self.mu = np.array([w.mu for w in self.wheels])
        self.h = np.array([w.contact_height for w in self.wheels])
        self.z_ref = np.array([w.z_ref for w in self.wheels])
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
                    table[e] = (m, self._connector(mbs, m, w, [0.0, w.contact_height, 0.0]))
            if r["x"].min() < 0.0:
                table[ROAD] = (approach.position_marker, self._connector(mbs, approach.position_marker, w, [0.0, w.contact_height, w.z_ref]))
            if r["x"].max() > self.L:
                table[ROAD_EXIT] = (exit_.position_marker, self._connector(mbs, exit_.position_marker, w, [0.0, w.contact_height, w.z_ref]))
            self.conn.append(table)
        self.location = np.full(n, -2, dtype=int)
        self.active = [None] * n
        self.in_contact = np.ones(n, dtype=bool)
        self.flips = np.zeros(n, dtype=int)
        self.x = np.zeros(n)
        self.switches = 0
        self.lift_events = 0
        self.slide_events = 0

    @staticmethod
    def _connector(mbs, m0, w, offset):
        return int(mbs.AddObject(eii.ObjectConnectorCartesianSpringDamper(
            markerNumbers=[m0, w.contact_marker], stiffness=w.k.tolist(), damping=w.c.tolist(), offset=offset,
            activeConnector=False, visualization=eii.VObjectConnectorCartesianSpringDamper(show=False))))

    def travel(self, t: float) -> np.ndarray:
        k = int(round(t / self.dt))
        if abs(k * self.dt - t) <= 1e-9 * self.dt and k < len(self.x_table):
            return self.x_table[k]
        x = np.empty(self.n)
        for c in range(self.n):
            bv = self.vehicles[self.vehicle_index[c]]
            xf, _ = bv.placement.front_axle_x(np.array([t]), self.L)
            x[c] = xf[0] + self.offset[c]
        return x

    def place(self, mbs, t_next: float) -> None:
        x = self.travel(t_next)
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
                    mbs.SetObjectParameter(self.active[c][1], "activeConnector", False)
                self.active[c] = self.conn[c][loc[c]]
                self.location[c] = loc[c]
                if self.in_contact[c]:
                    mbs.SetObjectParameter(self.active[c][1], "activeConnector", True)
            self._set_position(mbs, c, xi[c] if loc[c] >= 0 else None)

    def _set_position(self, mbs, c, xi):
        m0, conn = self.active[c]
        sx, sz = self.slip[c]
        if xi is None:  # road: the ground node is the origin of the contact point
            mbs.SetObjectParameter(conn, "offset", [float(self.x[c] + sx), float(self.h[c]), float(self.z_ref[c] + sz)])
        else:
            le = self.deck.element_length[self.location[c]]
            mbs.SetMarkerParameter(m0, "localPosition", [float(xi - 0.5 * le), 0.0, float(self.z_ref[c] + sz)])
            mbs.SetObjectParameter(conn, "offset", [float(sx), float(self.h[c]), 0.0])

    # ------------------------------------------------------------------ forces
    def forces(self, mbs) -> np.ndarray:
        """Connector forces f (n, 3) in the connector convention (0 for airborne wheels)."""
        f = np.zeros((self.n, 3))
        for c in range(self.n):
            if self.in_contact[c]:
                f[c] = mbs.GetObjectOutput(self.active[c][1], _FORCE)
        return f

    def normal_forces(self, mbs) -> np.ndarray:
        return -self.forces(mbs)[:, 1]

    def penetration(self, mbs, c) -> float:
        m0, conn = self.active[c]
        p0 = np.asarray(mbs.GetMarkerOutput(m0, _POS))
        p1 = np.asarray(mbs.GetMarkerOutput(self.wheels[c].contact_marker, _POS))
        return float(self.h[c] - (p1[1] - p0[1]))

    def contact_z(self, mbs) -> np.ndarray:
        return np.array([mbs.GetMarkerOutput(w.contact_marker, _POS)[2] for w in self.wheels])

    def deck_point_z(self, mbs) -> np.ndarray:
        """Lateral displacement of the road surface under each wheel [m]."""
        out = np.zeros(self.n)
        for c in range(self.n):
            m0, _ = self.active[c]
            p0 = mbs.GetMarkerOutput(m0, _POS)
            out[c] = p0[2] - (self.z_ref[c] + self.slip[c, 1]) if self.location[c] >= 0 else p0[2]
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
                mbs.SetObjectParameter(self.active[c][1], "activeConnector", bool(land[c]))
            self.lift_events += int(lift.sum())
            self.switches += int(lift.sum() + land.sum())
            changed = bool(lift.any() or land.any())
        # combined tyre friction on the wheels that stay in contact
        fh = f[:, [0, 2]]
        mag = np.hypot(fh[:, 0], fh[:, 1])
        lim = self.mu * np.maximum(N, 0.0)
        over = self.in_contact & (mag > lim * (1.0 + 1e-6) + 1e-9 * self.k[:, 0])
        for c in np.flatnonzero(over):
            scale = lim[c] / mag[c]
            self.slip[c] += fh[c] * (1.0 - scale) / self.k[c, [0, 2]]
            le_xi = None
            if self.location[c] >= 0:
                m0, _ = self.active[c]
                le_xi = np.asarray(mbs.GetMarkerParameter(m0, "localPosition"))[0] + 0.5 * self.deck.element_length[self.location[c]]
            self._set_position(mbs, c, le_xi)
        if over.any():
            self.slide_events += int(over.sum())
            changed = True
        return DISCONTINUOUS_REPEAT if changed else 0.0
