"""Records named channels once per converged step from the state vectors (vectorised)."""
from __future__ import annotations

from typing import Callable, List

import numpy as np


class Recorder:
    """Linear channels are rows of sparse matrices acting on (q, q_t, q_tt);
    nonlinear channels come from callables ``f(q_ext, v_ext, a_ext) -> array``."""

    def __init__(self, n_ext: int):
        self.n_ext = n_ext
        self.names: List[str] = []
        self.units: List[str] = []
        self._rows = {"q": [], "v": [], "a": []}  # (channel index, coord index, weight, constant)
        self._const = []
        self._funcs = []  # (first channel index, count, callable)

    def _new(self, name, unit):
        if name in self.names:
            raise ValueError(f"duplicate channel {name!r}")
        self.names.append(name)
        self.units.append(unit)
        self._const.append(0.0)
        return len(self.names) - 1

    def linear(self, name: str, unit: str, source: str, indices, weights, constant: float = 0.0) -> None:
        """Channel = constant + sum(weights * state[indices]) with state in {'q', 'v', 'a'}."""
        k = self._new(name, unit)
        self._const[k] = constant
        for i, w in zip(indices, weights):
            self._rows[source].append((k, int(i), float(w)))

    def computed(self, names, units, func: Callable) -> None:
        first = len(self.names)
        for n, u in zip(names, units):
            self._new(n, u)
        self._funcs.append((first, len(names), func))

    def start(self, n_records: int) -> None:
        nc = len(self.names)
        # per step only the state entries the linear channels need are copied (one gather per
        # state); the channels themselves are formed once, vectorised over time, in channels()
        self.tables = {}
        self.raw = {}
        for src, rows in self._rows.items():
            if not rows:
                continue
            per = {}
            for k, i, w in rows:
                per.setdefault(k, []).append((i, w))
            used = np.unique([i for _, i, _ in rows])
            pos = {int(i): j for j, i in enumerate(used)}
            width = max(len(v) for v in per.values())
            ch = np.array(sorted(per), dtype=int)
            idx = np.full((len(ch), width), len(used), dtype=int)  # pad: a zero column appended later
            wts = np.zeros((len(ch), width))
            for r, k in enumerate(ch):
                for c, (i, w) in enumerate(per[k]):
                    idx[r, c], wts[r, c] = pos[i], w
            self.tables[src] = (ch, idx, wts, used)
            self.raw[src] = np.empty((n_records, len(used)))
        self.const = np.array(self._const)
        # computed (nonlinear) channels only; the linear ones are formed from self.raw at the end
        self._comp_cols = {}
        col = 0
        for first, cnt, _ in self._funcs:
            self._comp_cols[first] = col
            col += cnt
        self.data = np.empty((n_records, col))
        self.time = np.empty(n_records)
        self.count = 0

    def record(self, t: float, q_ext, v_ext, a_ext) -> None:
        if self.count >= len(self.time):  # adaptive steps may add records
            self.data = np.concatenate([self.data, np.empty_like(self.data)])
            self.time = np.concatenate([self.time, np.empty_like(self.time)])
            for src in self.raw:
                self.raw[src] = np.concatenate([self.raw[src], np.empty_like(self.raw[src])])
        k = self.count
        states = {"q": q_ext, "v": v_ext, "a": a_ext}
        for src, (_, _, _, used) in self.tables.items():
            self.raw[src][k] = states[src][used]
        if self._funcs:
            row = self.data[k]
            cols = self._comp_cols
            for first, cnt, f in self._funcs:
                c0 = cols[first]
                row[c0:c0 + cnt] = f(q_ext, v_ext, a_ext)
        self.time[k] = t
        self.count += 1

    def channels(self):
        """(time, {name: array}, {name: unit}); builds each channel once and releases the buffers."""
        n = self.count
        out = {}
        for src, (ch, idx, wts, used) in self.tables.items():
            raw = np.concatenate([self.raw[src][:n], np.zeros((n, 1))], axis=1)
            for r, k in enumerate(ch):
                out[k] = raw[:, idx[r]] @ wts[r] + self.const[k]
            del raw
        for first, cnt, _ in self._funcs:
            c0 = self._comp_cols[first]
            for j in range(cnt):
                out[first + j] = self.data[:n, c0 + j].copy()
        t = self.time[:n].copy()
        self.raw, self.data = {}, np.empty((0, self.data.shape[1]))
        return t, {name: out[k] for k, name in enumerate(self.names)}, dict(zip(self.names, self.units))
