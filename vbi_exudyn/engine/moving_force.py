"""Massless moving forces: one marker and load per deck element, switched in PreStep."""
from __future__ import annotations

import numpy as np

from ._exu import eii
from .deck import BuiltDeck


class MovingForces:
    def __init__(self, mbs, *, deck: BuiltDeck, forces, deck_length: float, duration: float, dt: float,
                 centred: bool = False):
        """``centred``: the elements' local axial coordinate runs from -le/2 to le/2 (spatial
        ObjectANCFBeam) instead of 0 to le (Cable2D)."""
        self.deck = deck
        self.centred = bool(centred)
        self.forces = tuple(forces)
        self.L = float(deck_length)
        t_grid = np.linspace(0.0, duration + 2.0 * dt, int(round(duration / dt)) + 3)
        self.table = []
        for f in self.forces:
            x, _ = f.front_axle_x(t_grid, self.L)
            on = (x >= 0.0) & (x <= self.L)
            tab = {}
            if np.any(on):
                e_lo, _ = deck.locate(np.array([x[on].min()]))
                e_hi, _ = deck.locate(np.array([x[on].max()]))
                for e in range(int(e_lo[0]), int(e_hi[0]) + 1):
                    m = mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=deck.elements[e], localPosition=[0.0, 0.0, 0.0]))
                    tab[e] = (m, mbs.AddLoad(eii.LoadForceVector(markerNumber=m, loadVector=[0.0, 0.0, 0.0])))
            self.table.append(tab)
        self.current = [None] * len(self.forces)
        self.x = np.zeros(len(self.forces))

    def place(self, mbs, t: float) -> None:
        tt = np.array([t])
        for i, f in enumerate(self.forces):
            x = float(f.front_axle_x(tt, self.L)[0][0])
            self.x[i] = x
            on = 0.0 <= x <= self.L
            e, xi = self.deck.locate(np.array([x]))
            new = self.table[i].get(int(e[0])) if on else None
            if self.current[i] is not None and self.current[i] is not new:
                mbs.SetLoadParameter(self.current[i][1], "loadVector", [0.0, 0.0, 0.0])
            if new is not None:
                xl = float(xi[0]) - (0.5 * float(self.deck.element_length[int(e[0])]) if self.centred else 0.0)
                mbs.SetMarkerParameter(new[0], "localPosition", [xl, 0.0, 0.0])
                if self.current[i] is not new:
                    mbs.SetLoadParameter(new[1], "loadVector", [0.0, -float(f.force), 0.0])
            self.current[i] = new
