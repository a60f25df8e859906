"""Ground motion that the integrator turns back into the record's accelerations.

The supports move with ground nodes whose coordinates are prescribed through
``ObjectConnectorCoordinate`` offsets (absolute formulation).  With a position-level
constraint the node's acceleration is not prescribed: generalized-α (Arnold & Brüls 2007,
Algorithm 1, as implemented in Exudyn's ``CSolverImplicitSecondOrder``) recovers it from the
displacement sequence through its own Newmark relations

    (1 - α_m) a_{n+1} + α_m a_n = (1 - α_f) q̈_{n+1} + α_f q̈_n
    q_{n+1} = q_n + h q̇_n + h² ((½ - β) a_n + β a_{n+1})
    q̇_{n+1} = q̇_n + h ((1 - γ) a_n + γ a_{n+1})

with α_m = (2ρ∞ - 1)/(ρ∞ + 1), α_f = ρ∞/(ρ∞ + 1), γ = ½ + α_f - α_m, β = ¼ (γ + ½)².
Prescribing the *exact* displacement of the record therefore gives accelerations that zig-zag
about the record (measured at dt = 1 ms: 16 % of PGA on the El Centro PEER file, 8.6 % on
its NGA-West2 version, 25 % at t = 0 on the built-in vertical record, which starts at 25 % of
its PGA).

:func:`consistent_history` runs these relations forward with q̈_n = a_g(t_n), the record's
acceleration at every time step: the displacement it returns is the one whose recovered
acceleration *is* the record at every step (to round-off, ~1e-9 of PGA), so every support
and pier base feels the record, not a filtered copy of it.  The price is that the ground
displacement is the integrator's double integral of the sampled record, which differs from
the exact integral by O(h²): measured ≤ 2e-6 m at dt = 1 ms on the records of
``tests/test_support_accelerations.py`` (after the start-up correction below).

Start-up: the solver starts with q̈_0 = 0 (its initial-acceleration solve sees no time
derivative of the constraint), i.e. the ground at rest at t = 0⁻.  A record whose first
sample is not zero (a jump at t = 0, or at the delay of a support group) then loses
h·a(0)/2 of velocity in the first step, which would grow into a displacement drift
(1 cm after 20 s on the built-in vertical record).  A smooth correction over the first
``window`` seconds after the start (two Hann-shaped pulses, of a few 1e-3 of PGA) restores
the exact velocity and displacement at the end of the window; the accelerations then differ
from the record by that correction only (reported as ``peak_correction``).

:class:`GroundDriver` applies the same relations step by step from the ground's committed
state, so a step the solver shortens after a Newton failure still ends on the record (the
wanted acceleration is then the table's, linear between grid points).

One driver serves the planar and the spatial engine: :func:`ground_driver` takes the prescribed
coordinates of every moving ground node as :class:`DriveComponent` items, 2 per node in planar
models (x, y), 3 in spatial ones (x, y, z).  A component is a weighted sum of records
(``terms``): the spatial incidence rotation u_x = H1 cos θ - H2 sin θ, u_z = H1 sin θ + H2 cos θ
(:class:`~vbi_exudyn.specs.excitation.GroundExcitation`) is the same sum of the components' consistent
histories, since :func:`consistent_history` is linear in the record (the start-up correction
included: it is linear in the history's velocity and displacement errors).  Wave passage
(Der Kiureghian & Neuenhofer 1992; Eurocode 8-2 §3.3: the same motion, delayed by x / c at a
support x from the first) is one ground node per support line with ``shift = x / c + delay``.
Limits: rigid-ground kinematics per node (no loss of coherence, no site response), the motion
is held at its value at the scenario's end.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

__all__ = ["alpha_parameters", "consistent_history", "GroundHistory", "GroundDriver", "DriveComponent",
           "ground_driver", "ground_keys", "ground_nodes"]


def alpha_parameters(spectral_radius: float):
    """(α_m, α_f, γ, β) of Exudyn's generalized-α for ρ∞ = ``spectral_radius``."""
    rho = float(spectral_radius)
    am = (2.0 * rho - 1.0) / (rho + 1.0)
    af = rho / (rho + 1.0)
    gamma = 0.5 + af - am
    beta = 0.25 * (gamma + 0.5) ** 2
    return am, af, gamma, beta


def _integrate(qdd: np.ndarray, h: float, spectral_radius: float):
    """Generalized-α kinematics (q, q̇) of a coordinate whose q̈_n is given, from rest (q̈_0 = 0)."""
    from scipy.signal import lfilter

    am, af, gamma, beta = alpha_parameters(spectral_radius)
    q2 = np.array(qdd, dtype=float)
    q2[0] = 0.0
    # (1 - am) a_{n+1} + am a_n = (1 - af) q2_{n+1} + af q2_n, a_0 = q2_0 = 0
    a = lfilter([1.0 - af, af], [1.0 - am, am], q2)
    dv = h * ((1.0 - gamma) * a[:-1] + gamma * a[1:])
    v = np.concatenate(([0.0], np.cumsum(dv)))
    du = h * v[:-1] + h * h * ((0.5 - beta) * a[:-1] + beta * a[1:])
    u = np.concatenate(([0.0], np.cumsum(du)))
    return u, v


@dataclass(frozen=True)
class GroundHistory:
    """Prescribed ground kinematics on the time grid ``t_n = n h``.

    ``disp`` and ``vel`` are what the integrator will have at every step, ``acc`` the
    acceleration it recovers (record plus start-up correction), ``record`` the record's own
    acceleration at the grid points, ``peak_correction`` max|acc - record| [m/s²].
    """

    h: float
    disp: np.ndarray
    vel: np.ndarray
    acc: np.ndarray
    record: np.ndarray
    peak_correction: float


def consistent_history(motion, *, shift: float, h: float, n_steps: int, t_hold: float,
                       spectral_radius: float, window: float = 0.2) -> GroundHistory:
    """Ground displacement whose generalized-α acceleration is ``motion`` at every step.

    Parameters
    ----------
    motion : GroundMotion or None
        Acceleration record [m/s²]; ``None`` gives a ground at rest.
    shift : float
        [s] the record starts at t = shift (delay, wave passage); at rest before.
    h : float
        Time step [s] of the scenario.
    n_steps : int
        Number of steps; the table covers two steps more (the solver looks beyond the end).
    t_hold : float
        [s] the record is held at its value at t_hold after it (the scenario's end).
    spectral_radius : float
        ρ∞ of the scenario's generalized-α solver.
    window : float
        [s] length of the start-up correction (see the module docstring).
    """
    n = int(n_steps) + 3
    t = np.arange(n) * h
    if motion is None:
        z = np.zeros(n)
        return GroundHistory(h=h, disp=z, vel=z.copy(), acc=z.copy(), record=z.copy(), peak_correction=0.0)
    tau = np.minimum(t, t_hold) - shift
    tau = np.minimum(tau, motion.duration)
    kin = motion.at(tau)  # zero before the record starts
    rec = np.asarray(kin.acc, dtype=float)
    qdd = rec.copy()
    u, v = _integrate(qdd, h, spectral_radius)
    # start-up correction: match the exact velocity and displacement at the end of the window
    s = int(np.ceil(max(shift, 0.0) / h - 1e-9))
    m = max(int(round(window / h)), 4)
    e = min(s + m, n - 1)
    peak = 0.0
    if e - s >= 4 and t[e] <= t_hold:
        x = (t[s:e + 1] - t[s]) / (t[e] - t[s])
        w1 = np.zeros(n)
        w2 = np.zeros(n)
        w1[s:e + 1] = np.sin(np.pi * x) ** 2
        w2[s:e + 1] = np.sin(np.pi * x) ** 2 * (x - 0.5)
        u1, v1 = _integrate(w1, h, spectral_radius)
        u2, v2 = _integrate(w2, h, spectral_radius)
        A = np.array([[v1[e], v2[e]], [u1[e], u2[e]]])
        b = np.array([kin.vel[e] - v[e], kin.disp[e] - u[e]])
        c1, c2 = np.linalg.solve(A, b)
        corr = c1 * w1 + c2 * w2
        qdd = qdd + corr
        u, v = u + c1 * u1 + c2 * u2, v + c1 * v1 + c2 * v2
        peak = float(np.abs(corr).max())
    qdd[0] = 0.0
    return GroundHistory(h=h, disp=u, vel=v, acc=qdd, record=rec, peak_correction=peak)


class GroundDriver:
    """Closed-loop PreStep driver of the ground-driver connectors.

    Exudyn calls PreStep with the end time t of the step it is about to try (again with a
    shorter step after a Newton failure). From the ground's committed state (q, q̇, a, q̈ at the
    last converged step, tracked here with the integrator's own relations) the driver sets the
    offset to the displacement whose recovered acceleration is the wanted q̈(t): the table
    ``acc`` on the scenario's grid, linear in between. The trial state is committed in
    PostStep. So the supports follow the record at every step, including reduced steps.
    """

    def __init__(self, connectors: Sequence[int], histories: Sequence[GroundHistory], h: float,
                 spectral_radius: float):
        self.connectors = [int(c) for c in connectors]
        self.h = float(h)
        self.acc = [hh.acc.tolist() for hh in histories]  # Python floats: ~1 us per step and connector
        self.n = len(self.acc[0]) if self.acc else 0
        am, af, g, b = alpha_parameters(spectral_radius)
        # a_{n+1} = ca0 q2_n + ca1 a_n + ca2 q2_{n+1}
        self._ca = (af / (1.0 - am), -am / (1.0 - am), (1.0 - af) / (1.0 - am))
        self._cq = (0.5 - b, b, 1.0 - g, g)
        # committed state per connector: [q, v, a (algorithmic), q2 (acceleration)]; time
        self.state = [[0.0, 0.0, 0.0, 0.0] for _ in self.connectors]
        self.t = 0.0
        self._trial = None

    def wanted(self, t: float) -> List[float]:
        """Wanted ground accelerations [m/s²] at time t (table value on the grid, linear between)."""
        x = t / self.h
        i = int(x + 0.5)
        if abs(x - i) < 1e-7 and i < self.n:
            return [A[i] for A in self.acc]
        i = min(max(int(x), 0), self.n - 2)
        s = min(max(x - i, 0.0), 1.0)
        return [(1.0 - s) * A[i] + s * A[i + 1] for A in self.acc]

    def pre_step(self, mbs, t):
        ca0, ca1, ca2 = self._ca
        c0, c1, c2, c3 = self._cq
        h = t - self.t
        hh = h * h
        trial = []
        for c, st, q2n in zip(self.connectors, self.state, self.wanted(t)):
            q, v, a, q2 = st
            an = ca0 * q2 + ca1 * a + ca2 * q2n
            qn = q + h * v + hh * (c0 * a + c1 * an)
            trial.append([qn, v + h * (c2 * a + c3 * an), an, q2n])
            mbs.SetObjectParameter(c, "offset", qn)
        self._trial = (t, trial)

    def post_step(self, mbs, t):
        if self._trial is None or self._trial[0] != t:
            return  # the initial call at t = 0
        self.state = self._trial[1]
        self.t = t
        self._trial = None


def ground_keys(groups: Sequence[str], wave_speed: Optional[float]) -> List[str]:
    """Ground-node key of every support line from its group name: the group itself, or
    ``<group>@<line index>`` with wave passage (one ground node per line)."""
    if wave_speed is not None:
        return [f"{g}@{i}" for i, g in enumerate(groups)]
    return list(groups)


def ground_nodes(keys: Sequence[str], line_groups: Sequence[str], positions: Sequence[float], excitation):
    """(key, group motion, shift [s]) of every distinct ground node, in the order of the lines.

    ``keys`` from :func:`ground_keys`, ``line_groups`` the group name of every line, ``positions`` its
    x [m] (from the first line); shift = x / ``excitation.wave_speed`` (wave passage) + the group's delay.
    """
    seen = set()
    for i, k in enumerate(keys):
        if k in seen:
            continue
        seen.add(k)
        grp = excitation.groups[line_groups[i]]
        yield k, grp, (positions[i] / excitation.wave_speed if excitation.wave_speed else 0.0) + grp.delay


@dataclass(frozen=True)
class DriveComponent:
    """One prescribed coordinate of a moving ground node.

    ``connector``: the ``ObjectConnectorCoordinate`` whose offset is the ground displacement;
    ``label``: its channel (``ground/<key>/a<x|y|z>``, key of ``meta["ground_start_correction"]``);
    ``terms``: (weight, GroundMotion or None) pairs, the component is their weighted sum;
    ``shift`` [s]: the records start at t = shift (group delay plus wave passage).
    """

    connector: int
    label: str
    terms: Tuple[Tuple[float, object], ...]
    shift: float = 0.0


def ground_driver(components: Sequence[DriveComponent], *, h: float, n_steps: int, t_hold: float,
                  spectral_radius: float):
    """The :class:`GroundDriver` of ``components`` (``None`` if none moves) and the peak start-up
    correction [m/s²] per component label.

    Terms without a record or with zero weight are dropped; a component without terms keeps its
    constant zero offset.  A single record of weight 1 is driven by its own consistent history
    (bit for bit what the planar engine always did); a weighted sum by the same sum of the
    records' histories (each computed once per record and shift).
    """
    cache: Dict[tuple, GroundHistory] = {}

    def history(motion, shift):
        key = (id(motion), float(shift))
        if key not in cache:
            cache[key] = consistent_history(motion, shift=shift, h=h, n_steps=n_steps, t_hold=t_hold,
                                            spectral_radius=spectral_radius)
        return cache[key]

    conns, hist, corrections = [], [], {}
    for comp in components:
        terms = [(float(w), m) for w, m in comp.terms if m is not None and float(w) != 0.0]
        if not terms:
            continue  # the constant zero offset
        if len(terms) == 1 and terms[0][0] == 1.0:
            hh = history(terms[0][1], comp.shift)
        else:
            parts = [(w, history(m, comp.shift)) for w, m in terms]
            disp, vel, acc, rec = (sum(w * getattr(p, f) for w, p in parts) for f in ("disp", "vel", "acc", "record"))
            hh = GroundHistory(h=h, disp=disp, vel=vel, acc=acc, record=rec,
                               peak_correction=float(np.abs(acc - rec)[1:].max()) if len(acc) > 1 else 0.0)
        conns.append(comp.connector)
        hist.append(hh)
        corrections[comp.label] = hh.peak_correction
    driver = GroundDriver(conns, hist, h, spectral_radius) if conns else None
    return driver, corrections
