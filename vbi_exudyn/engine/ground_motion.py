"""Prescribed ground displacement as ``exudyn.symbolic`` offset functions (evaluated in C++).

The ground node's coordinates are driven by ``ObjectConnectorCoordinate`` offsets.  Setting the
offsets from a Python PreStep costs a Python call per step; instead each offset gets a symbolic
user function of time that Exudyn evaluates without entering Python.  It is the exact
displacement of the piecewise-linear acceleration record (the cubic of
:func:`vbi_exudyn.records.integration.evaluate` on every sample interval), selected by a balanced
tree of ``IfThenElse`` comparisons on t: Exudyn evaluates only the taken branch, so a call costs
about log2(samples) comparisons plus one cubic (measured ~0.3 us against ~16 us per step for the
Python PreStep it replaces).
"""
from __future__ import annotations

import numpy as np

from ._exu import exu

__all__ = ["add_symbolic_offset"]


def _cubic_tree(es, tau_of, t, c0, c1, c2, c3, starts, lo, hi):
    """Expression of the cubic of the interval containing t among [lo, hi)."""
    if hi - lo == 1:
        tau = tau_of(lo)
        return c0[lo] + tau * (c1[lo] + tau * (c2[lo] + tau * c3[lo]))
    mid = (lo + hi) // 2
    return es.IfThenElse(t < starts[mid], _cubic_tree(es, tau_of, t, c0, c1, c2, c3, starts, lo, mid),
                         _cubic_tree(es, tau_of, t, c0, c1, c2, c3, starts, mid, hi))


def displacement_expression(es, t, motion, shift: float, t_hold: float):
    """Symbolic u(min(t, t_hold) - shift) of a :class:`~vbi_exudyn.records.GroundMotion`.

    Zero before the record starts (the ground is at rest), the exact cubic between samples, and
    held at its value at ``t_hold`` afterwards (the solver looks one step beyond the scenario).
    """
    dt = float(motion.dt)
    acc = np.asarray(motion.acc, dtype=float)
    vel, disp = motion._vu
    n_seg = acc.size - 1
    # only the intervals the scenario can reach
    last = int(min(n_seg, max(1, np.ceil((t_hold - shift) / dt) + 1)))
    if t_hold - shift <= 0.0:
        return es.Real(0.0)
    i = np.arange(last)
    slope = (acc[i + 1] - acc[i]) / dt
    c0, c1 = disp[i].tolist(), vel[i].tolist()
    c2, c3 = (0.5 * acc[i]).tolist(), (slope / 6.0).tolist()
    starts = (i * dt).tolist()
    tt = es.min(t, float(t_hold)) - float(shift)

    def tau_of(k):
        return tt - starts[k]

    body = _cubic_tree(es, tau_of, tt, c0, c1, c2, c3, starts, 0, last)
    return es.IfThenElse(tt < 0.0, es.Real(0.0), body)


def add_symbolic_offset(mbs, connector: int, motion, *, shift: float, t_hold: float, keepalive: list) -> None:
    """Drive ``connector``'s offset by the record's displacement (see :func:`displacement_expression`).

    ``motion`` None leaves the constant zero offset.  The created user-function object is appended
    to ``keepalive``: its expression tree must outlive the system.
    """
    if motion is None:
        return
    from exudyn.advancedUtilities import CreateSymbolicUserFunction

    es = exu.symbolic

    # the converter needs the exact argument list of the Python user function
    def offsetUserFunction(mbs, t, itemNumber, lOffset):
        return displacement_expression(es, t, motion, shift, t_hold)

    uf = CreateSymbolicUserFunction(mbs, offsetUserFunction, "offsetUserFunction", exu.ObjectIndex(int(connector)))
    mbs.SetObjectParameter(connector, "offsetUserFunction", uf)
    keepalive.append(uf)
