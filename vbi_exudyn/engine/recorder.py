"""Records named channels once per converged step from the state vectors (vectorised).

Per step only the state entries the channels need are copied (one gather per state vector);
linear channels are formed once after the run, vectorised over time, and *derived* channels
(nonlinear functions of other channels, e.g. a stopper force of a bearing displacement) are
evaluated on whole histories at the end as well.  Only channels that need Python state of the
step (contact flags, friction slips) are *computed* per step.
"""
from __future__ import annotations

from typing import Callable, List, Sequence, Tuple

import numpy as np

#: state vectors a linear channel can read: displacement, velocity, acceleration, multipliers
SOURCES = ("q", "v", "a", "ae")


class Recorder:
    """Linear channels are rows of sparse matrices acting on (q, q_t, q_tt, λ); nonlinear channels
    come from callables ``f(q_ext, v_ext, a_ext) -> array`` (per step) or from derived functions
    of recorded channels (after the run).  Channel names starting with ``_`` are helpers: they
    are available to derived functions and not returned."""

    def __init__(self, n_ext: int, n_ae_ext: int = 1):
        self.n_ext = n_ext
        self.n_ae_ext = n_ae_ext
        self.names: List[str] = []
        self.units: List[str] = []
        self._rows = {s: [] for s in SOURCES}  # (channel index, coord index, weight)
        self._const = []
        self._funcs = []  # (first channel index, count, callable)
        self._derived = []  # (names, units, callable)

    def _new(self, name, unit):
        if name in self.names:
            raise ValueError(f"duplicate channel {name!r}")
        self.names.append(name)
        self.units.append(unit)
        self._const.append(0.0)
        return len(self.names) - 1

    def linear(self, name: str, unit: str, source: str, indices, weights, constant: float = 0.0) -> None:
        """Channel = constant + sum(weights * state[indices]) with state in :data:`SOURCES`."""
        self.linear_terms(name, unit, [(source, indices, weights)], constant=constant)

    def linear_terms(self, name: str, unit: str, terms: Sequence[Tuple[str, Sequence[int], Sequence[float]]],
                     constant: float = 0.0) -> None:
        """Channel = constant + sum over (source, indices, weights) terms of weights * state[indices]."""
        k = self._new(name, unit)
        self._const[k] = constant
        for source, indices, weights in terms:
            if source not in SOURCES:
                raise ValueError(f"source {source!r} is not one of {SOURCES}")
            for i, w in zip(indices, weights):
                if w != 0.0:
                    self._rows[source].append((k, int(i), float(w)))

    def computed(self, names, units, func: Callable) -> None:
        """Channels from ``func(q_ext, v_ext, a_ext) -> array`` evaluated at every recorded step."""
        first = len(self.names)
        for n, u in zip(names, units):
            self._new(n, u)
        self._funcs.append((first, len(names), func))

    def derived(self, names, units, func: Callable) -> None:
        """Channels ``func(channels) -> sequence of arrays`` evaluated once on the recorded histories
        (``channels`` maps every earlier channel name, helpers included, to its array)."""
        self._derived.append((list(names), list(units), func))

    def start(self, n_records: int) -> None:
        self.tables = {}
        self.raw = {}
        dummy = {"q": self.n_ext - 1, "v": self.n_ext - 1, "a": self.n_ext - 1, "ae": self.n_ae_ext - 1}
        for src, rows in self._rows.items():
            if not rows:
                continue
            per = {}
            for k, i, w in rows:
                per.setdefault(k, []).append((i, w))
            # the appended zero of the extended vectors (fixed ground nodes) is never gathered
            used = np.unique([i for _, i, _ in rows if i != dummy[src]]).astype(int)
            pos = {int(i): j for j, i in enumerate(used)}
            width = max(len(v) for v in per.values())
            ch = np.array(sorted(per), dtype=int)
            idx = np.full((len(ch), width), len(used), dtype=int)  # pad / dummy: a zero column
            wts = np.zeros((len(ch), width))
            for r, k in enumerate(ch):
                for c, (i, w) in enumerate(per[k]):
                    if i != dummy[src]:
                        idx[r, c], wts[r, c] = pos[i], w
            self.tables[src] = (ch, idx, wts, used)
            self.raw[src] = np.empty((n_records, len(used)))
        self.const = np.array(self._const)
        self._comp_cols = {}
        col = 0
        for first, cnt, _ in self._funcs:
            self._comp_cols[first] = col
            col += cnt
        self.data = np.empty((n_records, col))
        self.time = np.empty(n_records)
        self.count = 0

    def needs(self, source: str) -> bool:
        """True if some channel reads ``source`` (the caller can skip fetching it otherwise)."""
        return source in self.tables

    def record(self, t: float, q_ext, v_ext, a_ext) -> None:
        """Store one step from the (extended) displacement, velocity and acceleration vectors."""
        self.record_states(t, {"q": q_ext, "v": v_ext, "a": a_ext}, q_ext, v_ext, a_ext)

    def record_states(self, t: float, states: dict, q_ext=None, v_ext=None, a_ext=None) -> None:
        """Store one step.  ``states`` maps the sources the channels read (:meth:`needs`) to the
        solver's vectors; the ``*_ext`` vectors are passed on to computed channels."""
        if self.count >= len(self.time):  # adaptive steps may add records
            self.data = np.concatenate([self.data, np.empty_like(self.data)])
            self.time = np.concatenate([self.time, np.empty_like(self.time)])
            for src in self.raw:
                self.raw[src] = np.concatenate([self.raw[src], np.empty_like(self.raw[src])])
        k = self.count
        for src, tab in self.tables.items():
            self.raw[src][k] = states[src][tab[3]]
        if self._funcs:
            row = self.data[k]
            cols = self._comp_cols
            for first, cnt, f in self._funcs:
                c0 = cols[first]
                row[c0:c0 + cnt] = f(q_ext, v_ext, a_ext)
        self.time[k] = t
        self.count += 1

    def first_nonfinite(self):
        """Index of the first recorded step with a non-finite gathered state entry, or None."""
        bad = np.zeros(self.count, dtype=bool)
        for raw in self.raw.values():
            bad |= ~np.isfinite(raw[:self.count]).all(axis=1)
        i = np.flatnonzero(bad)
        return int(i[0]) if i.size else None

    def channels(self):
        """(time, {name: array}, {name: unit}); builds each channel once and releases the buffers."""
        n = self.count
        out = {k: np.full(n, c) for k, c in enumerate(self.const) if k not in self._computed_set()}
        for src, (ch, idx, wts, used) in self.tables.items():
            raw = np.concatenate([self.raw[src][:n], np.zeros((n, 1))], axis=1)
            for r, k in enumerate(ch):
                out[k] += raw[:, idx[r]] @ wts[r]
            del raw
        for first, cnt, _ in self._funcs:
            c0 = self._comp_cols[first]
            for j in range(cnt):
                out[first + j] = self.data[:n, c0 + j].copy()
        t = self.time[:n].copy()
        self.raw, self.data = {}, np.empty((0, self.data.shape[1]))
        named = {name: out[k] for k, name in enumerate(self.names)}
        units = dict(zip(self.names, self.units))
        for names, us, f in self._derived:
            for name, unit, arr in zip(names, us, f(named)):
                if name in named:
                    raise ValueError(f"duplicate channel {name!r}")
                named[name] = np.asarray(arr, dtype=float)
                units[name] = unit
        hidden = [k for k in named if k.startswith("_")]
        for k in hidden:
            del named[k], units[k]
        return t, named, units

    def _computed_set(self):
        return {first + j for first, cnt, _ in self._funcs for j in range(cnt)}
