"""3D piers with biaxial base hinges and 3D bearings.

A rigid pier is a ``NodeRigidBodyRxyz`` at its base with an ``ObjectRigidBody``
(column plus cap; ``inertia`` is about the node, i.e. the base). The base
translations are tied to the 3-coordinate moving ground node, the yaw sits on
a GJ/H spring (or is fixed), and the two base rotations (Tait-Bryan angles
about x and z, which for small rotations are the rotations about the global
axes) carry the hinges. A flexible pier is an ``ObjectANCFBeam`` column whose
base cross-section slope components r_y,Y = -phi_z and r_z,Y = -phi_x carry
the hinges (see :func:`_build_flexible_pier`). Hinges:

* uncoupled laws: one ``CoordinateSpringDamper`` per direction through the 2D
  :func:`vbi_exudyn.engine.hinge.add_hinges` (trial moment from the committed
  state, vectorised commit once per converged step);
* a coupled :class:`~vbi_exudyn.hysteresis.biaxial.CircularBilinear` hinge: one
  ``ObjectGenericODE2`` on the pier node whose force user function returns both
  moments (so the numerical Jacobian sees the coupling), committed in PostStep.

A bearing connects a *support point* (a point of the pier body at the bearing's
plan position and the cap level, or a seat node tied to the ground node for an
abutment) to the deck marker: an ``ObjectJointSpherical`` on the constrained
axes, and an ``ObjectConnectorCartesianSpringDamper`` for elastic directions
and for friction (a Python force user function: elastic-plastic return mapping
on the circle |V| <= mu N, with mu N from the last converged step and the slip
committed once per converged step). Rubber bearings (LRB / HDR) are the same
connector with the plan law of :mod:`.bearing` in its user function (coupled
circular bilinear, or bidirectional Bouc-Wen; trial from the committed state,
committed once per converged step); a gap adds the stopper force
(:func:`.bearing.stopper_force`) of each free axis with a clearance to the
connector's force (linear, friction or rubber). A bearing past its seat
(``seat_length`` in x, ``seat_width`` in z) stops the run after the step
(:meth:`StepHooks.request_stop`, as the planar seat check). No uplift: the
vertical direction is a constraint or a linear spring (bilateral).

Channel and meta names follow the one result schema (:mod:`vbi_exudyn.schema`):
the longitudinal-plane hinge (moment about z, the 2D hinge) is ``pier/<p>/hinge/*``,
the transverse one (moment about x) ``pier/<p>/hinge_transverse/*``. Sign
conventions of the bearing channels: ``*_rel`` = deck minus support point;
``shear_force``/``shear_force_z`` = the connector force in x/z, positive when it
pulls the deck back towards -x/-z (the force on the deck is minus the shear, as
the 2D ``shear_force``); ``normal_force`` is compression positive.

Use from a model compiler: :func:`build_substructure_3d` before ``Assemble``;
after it, :meth:`BuiltSubstructure3D.bind`; after a static gravity stage,
:meth:`BuiltSubstructure3D.after_static`; install the step hooks only after the
static stage (``SolveStatic`` calls PreStep/PostStep too, which would commit
hinge and friction states at the static load steps); record with
``channels_at_step``/``channel_vector`` from a PostStep hook appended after the
builder's (tests/reference/rig_3d.py does exactly this for small test systems). The model's recorder
(engine/record.py) splits them as the planar one: :meth:`~BuiltSubstructure3D.linear_channels` (flexible
pier tops) are rows of the recorder's state maps, :meth:`~BuiltSubstructure3D.hinge_channels` come from
the histories committed once per converged step after the run, and only
:meth:`~BuiltSubstructure3D.step_channel_vector` (bearings, rigid pier tops) is evaluated per step.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from .._exu import eii, exu
from ..hinge import HingeSet, add_hinges
from ..hooks import StepHooks
from ...errors import SpecError
from ...hysteresis import biaxial as hbx
from ..plasticity import yield_circle
from ..result_meta import hinge_summary
from ...specs.pier import PierSpec
from .bearing import BearingLaw, stopper_force

_OV = exu.OutputVariableType

#: channel keys of the base hinges (:mod:`vbi_exudyn.schema`): moment about z (longitudinal bending, the 2D
#: hinge; PierSpec field ``hinge``) and about x (transverse bending; ``hinge_transverse``)
HINGE_KEYS = ("hinge", "hinge_transverse")

__all__ = ["BearingSite", "build_substructure_3d", "BuiltSubstructure3D", "HINGE_KEYS"]


@dataclass(frozen=True)
class BearingSite:
    """One bearing the deck builder asks for.

    Parameters
    ----------
    name : str
        Unique bearing name (channels ``bearing/<name>/...``).
    support : BearingLaw
    x, z : float
        Plan position [m].
    deck_marker : int
        Exudyn position marker on the deck at the bearing point; its reference
        position must be (x, deck_level, z).
    pier : str, optional
        Pier the bearing sits on; ``None``: an abutment on the ground.
    """

    name: str
    support: BearingLaw
    x: float
    z: float
    deck_marker: int
    pier: Optional[str] = None


def _add(mbs, cls, **kw):
    vcls = getattr(eii, "V" + cls.__name__, None)
    if vcls is not None:
        kw.setdefault("visualization", vcls(show=False))
    return int(mbs.AddObject(cls(**kw)))


def _node(mbs, cls, **kw):
    vcls = getattr(eii, "V" + cls.__name__, None)
    if vcls is not None:
        kw.setdefault("visualization", vcls(show=False))
    return int(mbs.AddNode(cls(**kw)))


def _cm(mbs, node, c):
    return int(mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=node, coordinate=c)))


@dataclass
class _Pier:
    name: str
    spec: PierSpec
    x: float
    node: int                   # base node (rigid: the body's node)
    body: int                   # rigid body, or the top ANCF element (flexible)
    ground_node: int
    top_local: Tuple[float, float, float]  # top point in the body's local frame (rigid)
    hinge_names: Dict[str, str] = field(default_factory=dict)  # channel key 'hinge' | 'hinge_transverse' -> HingeSet name
    biaxial: Optional["_BiaxialHinge"] = None
    # hinge rotation = sign * base coordinate: rigid +1 (Tait-Bryan angles), flexible -1 (slope components)
    hinge_sign: float = 1.0
    top_node: int = -1          # flexible: the column's top node (its coordinates 0..2 are the cap position)
    yaw_spring: int = -1        # rigid: the GJ/H torsion spring (energy.py)
    ltg: np.ndarray = None      # global ODE2 indices of the base node's coordinates
    top_ltg: np.ndarray = None
    ground_ltg: np.ndarray = None


@dataclass
class _Bearing:
    site: BearingSite
    support_marker: int
    joint: int = -1             # ObjectJointSpherical (-1: none)
    axes: Tuple[int, int, int] = (0, 0, 0)
    spring: int = -1            # CartesianSpringDamper (always present: relative motion read-out)
    friction_index: int = -1
    hyst_index: int = -1        # index among the rubber (LRB / HDR) bearings
    ae: np.ndarray = None


def _circular_trial(law: hbx.CircularBilinear, rows):
    """Scalar trial of the coupled circular bilinear law from the committed ``rows`` = [a_x, a_z, r_x, r_z]
    (committed deformation and plastic-part force), read at every call: (a_x, a_z) -> (M_x, M_z).
    The kernel of :func:`vbi_exudyn.hysteresis.biaxial.biaxial_trial` for the user functions (radial
    return :func:`..plasticity.yield_circle`); shared by the coupled pier hinges and the rubber bearings."""
    ke, kb, R = (1.0 - law.b) * law.k0, law.b * law.k0, (1.0 - law.b) * law.My

    def trial(ax, az):
        rx, rz, _ = yield_circle(rows[2] + ke * (ax - rows[0]), rows[3] + ke * (az - rows[1]), R)
        return kb * ax + rx, kb * az + rz, rx, rz

    return trial


def _plan_trial(law, rows):
    """Trial (u_x, u_z) -> (F_x, F_z, s_x, s_z) of a rubber bearing's plan law from its committed rows
    [u_x, u_z, s_x, s_z] (s: the plastic-part force of the circular bilinear law, z of Bouc-Wen)."""
    if isinstance(law, hbx.CircularBilinear):
        return _circular_trial(law, rows)
    return law.trial(rows)


class _BiaxialHinge:
    """Coupled circular-yield hinge on the two base rotations of one pier.

    One ``ObjectGenericODE2`` on the base node; ``coords`` are the node coordinates of (theta_x, theta_z)
    and ``sign`` maps them to the rotations (rigid: Tait-Bryan angles, +1; flexible: slopes, -1).
    """

    def __init__(self, mbs, law: hbx.CircularBilinear, node: int, n_coords: int = 6, coords=(3, 5), sign: float = 1.0):
        self.law = law
        self.coords, self.sign = tuple(coords), float(sign)
        ix, iz = self.coords
        self.state = hbx.biaxial_initial(law, 1)
        self._rows = [0.0] * 4  # committed theta_x, theta_z, r_x, r_z, read by the force function
        trial = _circular_trial(law, self._rows)
        sg = self.sign

        def force(mbs_, t, itemNumber, q, q_t):
            mx, mz, _, _ = trial(sg * q[ix], sg * q[iz])
            # generalized forces are on the right-hand side: the hinge moment acts against theta
            f = [0.0] * n_coords
            f[ix], f[iz] = -sg * mx, -sg * mz
            return f

        # no jacobianUserFunction: the modified Newton rarely updates the Jacobian (measured: once in a
        # 2500-step run through yield), so a Python consistent tangent does not pay off
        self._uf = force
        self.obj = _add(mbs, eii.ObjectGenericODE2, nodeNumbers=[node],
                        massMatrix=exu.MatrixContainer(np.zeros((n_coords, n_coords))), forceUserFunction=force)
        self._t: List[float] = []
        self._rec: List[np.ndarray] = []
        self._record(0.0)

    def commit(self, theta_xz: np.ndarray, t: float):
        self.state = hbx.biaxial_commit(self.state, theta_xz.reshape(1, 2))
        self._rows[0], self._rows[1] = (float(v) for v in self.state.theta[0])
        self._rows[2], self._rows[3] = (float(v) for v in self.state.r[0])
        self._record(t)

    def _record(self, t):
        s = self.state
        r = np.array([s.theta[0], s.moment[0], hbx.biaxial_plastic_rotation(s)[0],
                      hbx.biaxial_dissipated_energy(s)[0]])  # (4, 2): rows quantities, columns x, z
        if self._t and float(t) == self._t[-1]:
            self._t.pop()
            self._rec.pop()
        self._t.append(float(t))
        self._rec.append(r)

    def history(self) -> np.ndarray:
        return np.asarray(self._rec)  # (nt, 4, 2)


class BuiltSubstructure3D:
    """Handles of the built 3D piers and bearings (engine-internal indices stay here).

    Call :meth:`bind` once after ``mbs.Assemble()`` (the first hook call does it
    otherwise), optionally :meth:`after_static` after a static gravity stage,
    then record with :meth:`channels_at_step` from a PostStep hook registered
    *after* :func:`build_substructure_3d` (so hinge and friction states are
    already committed for the step).
    """

    def __init__(self, mbs, piers: List[_Pier], bearings: List[_Bearing], hinges: Optional[HingeSet],
                 hooks: Optional[StepHooks] = None, hyst_rows: Optional[list] = None):
        self._mbs = mbs
        self._hooks = hooks
        # rubber bearings: committed CircularBilinear states (one per bearing) and the rows their user
        # functions read ([u_x, u_z, r_x, r_z] committed)
        self._hyst = [b for b in bearings if b.site.support.kind == "hysteretic"]
        self._hyst_rows = hyst_rows if hyst_rows is not None else [[0.0] * 4 for _ in self._hyst]
        self._hyst_trial = [_plan_trial(b.site.support.plan_law, r) for b, r in zip(self._hyst, self._hyst_rows)]
        self._hyst_bi = np.array([bearings.index(b) for b in self._hyst], dtype=int)
        self.piers = piers
        self.bearings = bearings
        self.hinges = hinges
        self._bound = False
        self._d_cache = None  # (coordinates, connector displacements) of the last read state, see _rel
        # bearings whose force reads the relative velocity (:meth:`_forces`): an elastomeric shear damper
        # or a vertical spring-damper; the connector Velocity output is read for these only
        self._v_rows = [i for i, b in enumerate(bearings)
                        if b.site.support.kind == "elastomeric" or not b.axes[1]]
        fr = [b for b in bearings if b.site.support.kind == "friction"]
        self._friction = fr
        self._fr_rows = np.array([bearings.index(b) for b in fr], dtype=int)
        self.friction_state = hbx.friction_initial(len(fr))
        self._mu = np.array([b.site.support.mu for b in fr])
        self._k = np.array([b.site.support.k_stick for b in fr])
        # read by the friction user functions: committed slip (x, z) and slip limit mu N, per bearing
        self._slip = [[0.0, 0.0] for _ in fr]
        self._limit = [1e300] * len(fr)  # stick until a converged dynamic normal force is known
        self._steps = 0  # converged dynamic steps (the PostStep call at the initial time does not count)
        self._t_last = None
        n = len(bearings)
        self.unseated = np.zeros(n, dtype=bool)
        self._t_unseated = np.full(n, np.inf)  # first time past the seat [s]
        self._max_slip = np.zeros(len(fr))
        self._names = None
        self._step_names = None
        self._static_forces = None  # (shear, normal) of the static stage, see after_static
        self._seat = np.array([[b.site.support.seat_length or np.inf, b.site.support.seat_width or np.inf]
                               for b in bearings]).reshape(-1, 2)

    # ------------------------------------------------------------------ names
    @property
    def pier_names(self) -> List[str]:
        return [p.name for p in self.piers]

    @property
    def bearing_names(self) -> List[str]:
        return [b.site.name for b in self.bearings]

    def channel_units(self) -> Dict[str, str]:
        """Unit of every channel :meth:`channels_at_step` returns."""
        u = {}
        for p in self.piers:
            k = f"pier/{p.name}/top"
            for q in ("ux", "uz", "ux_rel", "uz_rel", "uy"):
                u[f"{k}/{q}"] = "m"
            u[f"{k}/ax"] = u[f"{k}/az"] = "m/s2"
            for d in self._hinge_dirs(p):
                hk = f"pier/{p.name}/{d}"
                u.update({f"{hk}/rotation": "rad", f"{hk}/moment": "N m", f"{hk}/plastic_rotation": "rad",
                          f"{hk}/dissipated_energy": "J"})
        for b in self.bearings:
            k = f"bearing/{b.site.name}"
            u.update({f"{k}/ux_rel": "m", f"{k}/uz_rel": "m", f"{k}/uy_rel": "m", f"{k}/normal_force": "N",
                      f"{k}/shear_force": "N", f"{k}/shear_force_z": "N", f"{k}/unseated": "1"})
        return u

    def bearing_springs(self) -> List[Tuple[float, float, Optional[float], Optional[float], Optional[float]]]:
        """Per bearing (kx, kz, k_stick or None, rubber thickness or None, shear-strain capacity): the
        elastic shear stiffnesses that store energy (elastomeric; ties and free directions store
        none), the stick stiffness of a friction bearing, and the rubber data of the planar
        ``SupportSpec`` fields (``rubber_thickness``, ``shear_strain_capacity``) for the shear strain."""
        out = []
        for b in self.bearings:
            s = b.site.support
            el = s.kind == "elastomeric"
            # a rubber bearing's recoverable energy |F|^2 / (2 K_1) (the planar F^2 / (2 K_1) of its law,
            # engine/model.py), in the friction slot |V|^2 / (2 k)
            k_el = float(s.k_stick) if s.kind == "friction" else float(s.plan_law.k0) if s.kind == "hysteretic" else None
            out.append((float(s.kx) if el else 0.0, float(s.kz) if el else 0.0, k_el,
                        getattr(s, "rubber_thickness", None), getattr(s, "shear_strain_capacity", None)))
        return out

    def channel_names(self) -> List[str]:
        """Channel names in the order of :meth:`channel_vector`."""
        return list(self.channel_units())

    def channel_vector(self, q=None, v=None, a=None) -> np.ndarray:
        """:meth:`channels_at_step` as an array ordered as :meth:`channel_names` (for a computed recorder row)."""
        d = self.channels_at_step(q, v, a)
        if self._names is None:
            self._names = self.channel_names()
        return np.array([d[k] for k in self._names])

    # ---------------------------------------------- recorder split (issue 12: the planar recorder's cost)
    def hinge_channel_names(self) -> List[str]:
        """The hinge channels (``pier/<p>/hinge*/...``), derived after the run from the histories committed
        once per converged step (:meth:`hinge_channels`), as the planar ones (engine/planar.py)."""
        return [k for k in self.channel_units() if "/hinge" in k]

    def linear_channels(self, n_ext: int) -> list:
        """(name, unit, source, indices, weights) of the channels linear in the state: the top of a
        flexible pier (the column's top node coordinates 0..2, minus its ground node's for ``*_rel``;
        ``n_ext - 1`` indexes the appended zero of a fixed ground). Needs an assembled system."""
        self._ensure_bound(self._mbs)
        out = []
        for p in self.piers:
            if p.top_node < 0:
                continue
            k, t = f"pier/{p.name}/top", [int(i) for i in p.top_ltg]
            g = [int(i) for i in p.ground_ltg[:3]] if p.ground_ltg is not None else [n_ext - 1] * 3
            out += [(f"{k}/ux", "m", "q", [t[0]], [1.0]), (f"{k}/uy", "m", "q", [t[1]], [1.0]),
                    (f"{k}/uz", "m", "q", [t[2]], [1.0]),
                    (f"{k}/ux_rel", "m", "q", [t[0], g[0]], [1.0, -1.0]),
                    (f"{k}/uz_rel", "m", "q", [t[2], g[2]], [1.0, -1.0]),
                    (f"{k}/ax", "m/s2", "a", [t[0]], [1.0]), (f"{k}/az", "m/s2", "a", [t[2]], [1.0])]
        return out

    def step_channel_names(self) -> List[str]:
        """The channels that need the Python state of each step (:meth:`step_channel_vector`): the
        bearings and the tops of rigid piers (a point of a rotating body: nonlinear in the state)."""
        skip = set(self.hinge_channel_names()) | {c[0] for c in self.linear_channels(0)}
        return [k for k in self.channel_units() if k not in skip]

    def step_channel_vector(self, q=None, v=None, a=None) -> np.ndarray:
        """The values of :meth:`step_channel_names` at the current (converged) state (a computed
        recorder row): the subset of :meth:`channels_at_step` without the hinge and linear channels."""
        if self._step_names is None:
            self._step_names = self.step_channel_names()
        d = self.channels_at_step(q, v, a, hinges=False, flexible_tops=False)
        return np.array([d[k] for k in self._step_names])

    def hinge_channels(self, t, tol: float = 0.0) -> List[np.ndarray]:
        """The :meth:`hinge_channel_names` histories on the time grid ``t`` from the committed
        histories (one sample per converged step; the sample at or after ``t - tol``, as the planar
        ``_hinge_channels``): the values :meth:`channels_at_step` gives after each step's commit."""
        t = np.asarray(t, dtype=float)
        hs = self.hinges
        hist = hs._history() if hs is not None and hs._t else None
        at = {}
        for p in self.piers:
            if p.biaxial is not None:
                b = p.biaxial
                idx = np.clip(np.searchsorted(np.asarray(b._t), t - tol), 0, len(b._t) - 1)
                h = b.history()[idx]  # (nt, 4, 2): columns about x, about z
                for c, d in ((1, "hinge"), (0, "hinge_transverse")):
                    at[(p.name, d)] = h[:, :, c]
                continue
            if hist is None:
                continue
            idx = np.clip(np.searchsorted(hs.time, t - tol), 0, len(hs._t) - 1)
            sg = np.array([p.hinge_sign, p.hinge_sign, p.hinge_sign, 1.0])  # energy has no sign
            for d, hn in p.hinge_names.items():
                at[(p.name, d)] = hist[idx][:, :, hs.index(hn)] * sg
        out = []
        qty = {"rotation": 0, "moment": 1, "plastic_rotation": 2, "dissipated_energy": 3}
        for k in self.hinge_channel_names():
            _, pn, d, q = k.split("/")
            out.append(np.ascontiguousarray(at[(pn, d)][:, qty[q]]))
        return out

    @staticmethod
    def _hinge_dirs(p: _Pier) -> List[str]:
        if p.biaxial is not None:
            return list(HINGE_KEYS)
        return [d for d in HINGE_KEYS if d in p.hinge_names]

    # ------------------------------------------------------------------ binding
    def bind(self, mbs=None) -> None:
        """Global coordinate and multiplier indices (needs an assembled system)."""
        mbs = mbs or self._mbs
        sd = mbs.systemData
        for p in self.piers:
            p.ltg = np.asarray(list(sd.GetNodeLTGODE2(p.node)), dtype=int)
            if p.top_node >= 0:
                p.top_ltg = np.asarray(list(sd.GetNodeLTGODE2(p.top_node)), dtype=int)[:3]
            g = list(sd.GetNodeLTGODE2(p.ground_node))
            p.ground_ltg = np.asarray(g, dtype=int) if g else None
        for b in self.bearings:
            b.ae = np.asarray(list(sd.GetObjectLTGAE(b.joint)), dtype=int) if b.joint >= 0 else None
            # the deck marker must sit on the support point, or the joint would pull it there
            ps = np.asarray(mbs.GetMarkerOutput(b.support_marker, _OV.Position, exu.ConfigurationType.Reference))
            pd = np.asarray(mbs.GetMarkerOutput(b.site.deck_marker, _OV.Position, exu.ConfigurationType.Reference))
            if np.max(np.abs(ps - pd)) > 1e-6:
                raise SpecError(f"bearing[{b.site.name}].deck_marker", pd.tolist(),
                                f"reference position differs from the bearing point {ps.tolist()}")
        self._bound = True

    def _ensure_bound(self, mbs):
        if not self._bound:
            self.bind(mbs)

    # ------------------------------------------------------------------ forces
    def _rel(self, mbs, velocity: bool = True):
        """Relative displacement and velocity (deck minus support point), (n, 3) each."""
        q = np.asarray(mbs.systemData.GetODE2Coordinates())
        c = self._d_cache
        if c is not None and np.array_equal(c[0], q):
            d = c[1]  # the connector displacements depend on the positions only: read once per state
        else:
            d = np.array([mbs.GetObjectOutput(b.spring, _OV.Displacement) for b in self.bearings], dtype=float)
            d.setflags(write=False)  # shared by the callers of this state
            self._d_cache = (q, d)
        if not velocity:
            return d.reshape(-1, 3), None
        # only the velocities :meth:`_forces` reads (elastomeric shear, vertical spring); the others stay 0
        v = np.zeros((len(self.bearings), 3))
        for i in self._v_rows:
            v[i] = mbs.GetObjectOutput(self.bearings[i].spring, _OV.Velocity)
        return d.reshape(-1, 3), v

    def _forces(self, mbs, rel=None, static=False):
        """(shear (n, 2) x/z, normal (n,)) in the channel conventions, from the current state.

        ``static``: the multipliers come from the static solver, whose sign is opposite to the dynamic one."""
        if self._steps == 0 and self._static_forces is not None and not static:
            # before the first dynamic step the state is the static stage's (its multipliers may be stale)
            return self._static_forces
        d, v = rel if rel is not None else self._rel(mbs)
        ae = np.asarray(mbs.systemData.GetAECoordinates()) * (-1.0 if static else 1.0)
        n = len(self.bearings)
        shear = np.zeros((n, 2))
        normal = np.zeros(n)
        # the friction bearings' rows of d (bearing order), not their friction indices
        Vf = (hbx.friction_force(self.friction_state, d[self._fr_rows][:, [0, 2]], self._k, np.array(self._limit))
              if self._friction else None)
        for i, b in enumerate(self.bearings):
            s = b.site.support
            lam = ae[b.ae] if b.ae is not None else np.zeros(3)
            # dynamic multipliers equal minus the force on the deck (measured; static ones have the other sign)
            normal[i] = -lam[1] if b.axes[1] else -(s.ky * d[i, 1] + s.cy * v[i, 1])
            for c, (kk, cc) in zip((0, 1), ((s.kx, s.cx), (s.kz, s.cz))):
                ax = 2 * c
                if b.axes[ax]:
                    shear[i, c] = lam[ax]
                elif s.kind == "elastomeric":
                    shear[i, c] = kk * d[i, ax] + cc * v[i, ax]
            if b.friction_index >= 0:
                shear[i] = Vf[b.friction_index]
            if b.hyst_index >= 0:
                f = self._hyst_trial[b.hyst_index](float(d[i, 0]), float(d[i, 2]))
                for c, ax in ((0, 0), (1, 2)):  # a keyed (tied) direction keeps its multiplier
                    if not b.axes[ax]:
                        shear[i, c] = f[c]
            if s.gap_x is not None and not b.axes[0]:
                shear[i, 0] += stopper_force(d[i, 0], s.gap_x, s.k_stopper)
            if s.gap_z is not None and not b.axes[2]:
                shear[i, 1] += stopper_force(d[i, 2], s.gap_z, s.k_stopper)
        return shear, normal

    def normal_forces(self, mbs=None) -> np.ndarray:
        """Compression-positive normal force [N] of every bearing (current state)."""
        mbs = mbs or self._mbs
        self._ensure_bound(mbs)
        return self._forces(mbs)[1]

    # ------------------------------------------------------------------ hooks
    def after_static(self, mbs=None) -> None:
        """Call once after a converged static gravity stage (before the dynamic run).

        Stores the static bearing forces (Exudyn's static multipliers have the opposite sign of the
        dynamic ones; they are reported until the first dynamic step) and sets the friction limits
        mu N from them. Without it friction bearings stick during the first step."""
        mbs = mbs or self._mbs
        self._ensure_bound(mbs)
        self._static_forces = self._forces(mbs, static=True)
        if self._friction:
            self._set_limits(self._static_forces[1])

    def _set_limits(self, N):
        self._limit[:] = list(self._mu * np.maximum(np.asarray(N)[self._fr_rows], 0.0))

    def _pre_step(self, mbs, t):
        self._ensure_bound(mbs)
        # before the first converged dynamic step the multipliers are the static ones (or none)
        if self._friction and self._steps > 0:
            self._set_limits(self._forces(mbs)[1])

    def _post_step(self, mbs, t):
        self._ensure_bound(mbs)
        if self._t_last is not None and t > self._t_last:
            self._steps += 1
        self._t_last = t
        d, _ = self._rel(mbs, velocity=False)
        if self._friction:
            self.friction_state = hbx.friction_commit(self.friction_state, d[self._fr_rows][:, [0, 2]], self._k,
                                                      np.array(self._limit))
            for j, s in enumerate(self.friction_state.slip):
                self._slip[j][0], self._slip[j][1] = float(s[0]), float(s[1])
            self._max_slip = np.maximum(self._max_slip, np.hypot(*self.friction_state.slip.T))
        for j, b in enumerate(self._hyst):
            i = self._hyst_bi[j]
            ux, uz = float(d[i, 0]), float(d[i, 2])
            _, _, sx, sz = self._hyst_trial[j](ux, uz)  # commit: the accepted trial becomes the state
            row = self._hyst_rows[j]
            row[0], row[1], row[2], row[3] = ux, uz, sx, sz
        if self.piers:
            q = np.asarray(mbs.systemData.GetODE2Coordinates())
            for p in self.piers:
                if p.biaxial is not None:
                    b = p.biaxial
                    b.commit(b.sign * q[p.ltg[list(b.coords)]], t)
        hr = np.abs(d[:, [0, 2]])
        now = np.any(hr > self._seat, axis=1)
        new = now & ~self.unseated
        self._t_unseated[new] = t
        self.unseated |= now
        if new.any() and self._hooks is not None and self._steps > 0:
            # as the planar bearings (engine/substructure.py seat_check): the deck has lost its support
            # there, the run stops after this (recorded) step, meta["stopped"] = "unseated"
            self._hooks.request_stop("unseated", t)

    def energy_items(self) -> list:
        """Energy items of the piers and bearings (:mod:`vbi_exudyn.engine.energy`): base hinges
        (committed M dtheta; coupled hinges from their committed state), bearings (connector work
        F du: elastomeric / spring directions, rubber (LRB / HDR) bearings after their commit,
        stoppers, the vertical spring of a friction bearing; a friction bearing's stoppers sit in
        its friction term), friction
        (the x-z work of the friction connectors after the slip commit) and the rigid piers' GJ/H
        torsion springs (``strain_piers``). Flexible columns are ANCF elements (energy.py)."""
        from ..energy import connector_work, hinge_work, work

        mbs = self._mbs
        items = [hinge_work(self.hinges)] if self.hinges is not None else []
        bi = [p.biaxial for p in self.piers if p.biaxial is not None]
        if bi:
            items.append(work("hinges_coupled", "hinges", lambda c: (np.concatenate([b.state.theta[0] for b in bi]),
                                                                     np.concatenate([b.state.moment[0] for b in bi])),
                              [b.obj for b in bi]))
        fr = [b.spring for b in self._friction]
        other = [b.spring for b in self.bearings if b.site.support.kind != "friction"]
        if other:
            items.append(connector_work(mbs, "bearings", "bearings", other))
        if fr:
            items += [connector_work(mbs, "friction", "friction", fr, comps=(0, 2)),
                      connector_work(mbs, "friction_vertical", "bearings", fr, comps=(1,))]
        yaw = [p.yaw_spring for p in self.piers if p.yaw_spring >= 0]
        if yaw:
            items.append(connector_work(mbs, "pier_torsion", "strain_piers", yaw))
        return items

    # ------------------------------------------------------------------ channels
    def channels_at_step(self, q=None, v=None, a=None, hinges: bool = True, flexible_tops: bool = True) -> Dict[str, float]:
        """All pier, hinge and bearing channels of the current (converged) state.

        ``q, v, a`` are accepted for the recorder interface; the values are read
        from the system's current state, which is the one they describe. ``hinges=False`` /
        ``flexible_tops=False`` leave out the hinge channels / the tops of flexible piers (the
        recorder derives them after the run / records them as linear channels).
        """
        mbs = self._mbs
        self._ensure_bound(mbs)
        out: Dict[str, float] = {}
        tops = [p for p in self.piers if flexible_tops or p.top_node < 0]
        qs = np.asarray(mbs.systemData.GetODE2Coordinates()) if tops else None
        acs = None
        latest = self.hinges.latest() if hinges and self.hinges is not None and self.piers else None  # once per step
        for p in tops:
            k = f"pier/{p.name}/top"
            if p.top_node >= 0:
                if acs is None:
                    acs = np.asarray(mbs.systemData.GetODE2Coordinates_tt())
                u, acc = qs[p.top_ltg], acs[p.top_ltg]
            else:
                u = mbs.GetObjectOutputBody(p.body, _OV.Displacement, localPosition=list(p.top_local))
                acc = mbs.GetObjectOutputBody(p.body, _OV.Acceleration, localPosition=list(p.top_local))
            ug = qs[p.ground_ltg] if p.ground_ltg is not None else np.zeros(3)
            out[f"{k}/ux"], out[f"{k}/uy"], out[f"{k}/uz"] = float(u[0]), float(u[1]), float(u[2])
            out[f"{k}/ux_rel"], out[f"{k}/uz_rel"] = float(u[0] - ug[0]), float(u[2] - ug[2])
            out[f"{k}/ax"], out[f"{k}/az"] = float(acc[0]), float(acc[2])
        for p in (self.piers if hinges else ()):
            for d, (th, m, tp, e) in self._hinge_now(p, latest).items():
                hk = f"pier/{p.name}/{d}"
                out[f"{hk}/rotation"], out[f"{hk}/moment"] = th, m
                out[f"{hk}/plastic_rotation"], out[f"{hk}/dissipated_energy"] = tp, e
        if self.bearings:
            rel = self._rel(mbs)
            shear, normal = self._forces(mbs, rel)
            d = rel[0]
            for i, b in enumerate(self.bearings):
                k = f"bearing/{b.site.name}"
                out[f"{k}/ux_rel"], out[f"{k}/uy_rel"], out[f"{k}/uz_rel"] = float(d[i, 0]), float(d[i, 1]), float(d[i, 2])
                out[f"{k}/normal_force"] = float(normal[i])
                out[f"{k}/shear_force"], out[f"{k}/shear_force_z"] = float(shear[i, 0]), float(shear[i, 1])
                out[f"{k}/unseated"] = float(self.unseated[i])
        return out

    def _hinge_now(self, p: _Pier, latest=None) -> Dict[str, Tuple[float, float, float, float]]:
        res = {}
        if p.biaxial is not None:
            r = p.biaxial._rec[-1]  # (4, 2); history() would copy all samples
            for c, d in ((1, "hinge"), (0, "hinge_transverse")):  # history columns: about x, about z
                res[d] = tuple(float(r[k, c]) for k in range(4))
            return res
        hs = self.hinges
        sg = np.array([p.hinge_sign, p.hinge_sign, p.hinge_sign, 1.0])  # energy has no sign
        for d, hn in p.hinge_names.items():
            r = (hs.latest() if latest is None else latest)[:, hs.index(hn)] * sg
            res[d] = tuple(float(x) for x in r)
        return res

    # ------------------------------------------------------------------ summary
    def meta(self) -> dict:
        """Summary in the 2D shapes (:mod:`vbi_exudyn.schema`).

        ``hinges[pier]`` holds the 2D keys of the longitudinal-plane hinge (moment about z):
        ``rotation_ductility`` (max |theta| / theta_y; alias ``ductility``), ``residual_rotation`` (the
        committed plastic rotation at the end, as in 2D), ``yield_rotation``, ``dissipated_energy``; the
        transverse hinge (moment about x) has the same keys in ``hinges[pier]["transverse"]``; a coupled
        hinge adds ``resultant_ductility`` and ``total_dissipated_energy``. ``unseated_bearings``;
        ``friction`` (max and residual slip, committed dissipated work). ``meta["bearings"]`` is the
        model's, from the recorded channels (engine/three_d/model.py, the planar shape)."""
        hinges = {}
        for p in self.piers:
            per = {}
            if p.biaxial is not None:
                h = p.biaxial.history()
                ty = p.biaxial.law.theta_y
                for c, d in ((1, "hinge"), (0, "hinge_transverse")):  # history columns: about x, about z
                    per[d] = hinge_summary(np.max(np.abs(h[:, 0, c])) / ty, h[-1, 2, c], ty, h[-1, 3, c])
            else:
                hs = self.hinges
                for d, hn in p.hinge_names.items():
                    law = hs.laws[hs.index(hn)]
                    # residual rotation as in 2D: the committed plastic rotation at the end
                    per[d] = hinge_summary(hs.rotation_ductility(hn), p.hinge_sign * hs.residual_rotation(hn),
                                           float(law.theta_y), hs.dissipated_energy(hn)[-1])
            dd = dict(per.get("hinge", {}))
            if "hinge_transverse" in per:
                dd["transverse"] = per["hinge_transverse"]
            if p.biaxial is not None:
                dd["resultant_ductility"] = float(np.max(np.hypot(h[:, 0, 0], h[:, 0, 1])) / ty)
                dd["total_dissipated_energy"] = float(h[-1, 3].sum())
            hinges[p.name] = dd
        fr = {}
        for j, b in enumerate(self._friction):
            fr[b.site.name] = {"max_slip": float(self._max_slip[j]), "residual_slip": self.friction_state.slip[j].tolist(),
                               "dissipated_energy": float(self.friction_state.work[j])}
        return {"hinges": hinges,
                "unseated_bearings": [b.site.name for b, u in zip(self.bearings, self.unseated) if u],
                "friction": fr}


# ---------------------------------------------------------------------------- builders
def _build_rigid_pier(mbs, name: str, p: PierSpec, x: float, ground_node: int, fixed_marker: int,
                      deck_level: float, gravity: float) -> Tuple[_Pier, list]:
    H = p.height
    node = _node(mbs, eii.NodeRigidBodyRxyz, referenceCoordinates=[float(x), float(deck_level - H), 0.0, 0.0, 0.0, 0.0])
    m = p.mass
    y_com = (p.column_mass * H / 2.0 + p.cap_mass * H) / m
    jx, jy, jz = p.base_inertia()
    # inertia about the node (the base point), as ObjectRigidBody expects; keep yaw regular when it is 0
    jy = max(jy, 1e-6 * (jx + jz))
    body = _add(mbs, eii.ObjectRigidBody, nodeNumber=node, mass=m, inertia=[jx, jy, jz, 0.0, 0.0, 0.0],
                centerOfMass=[0.0, y_com, 0.0])
    if gravity > 0:
        mm = mbs.AddMarker(eii.MarkerBodyMass(bodyNumber=body))
        mbs.AddLoad(eii.LoadMassProportional(markerNumber=mm, loadVector=[0.0, -gravity, 0.0]))
    nm = [_cm(mbs, node, c) for c in range(6)]
    for c in range(3):  # the base moves with its ground node
        _add(mbs, eii.ObjectConnectorCoordinate, markerNumbers=[_cm(mbs, ground_node, c), nm[c]])
    yaw = -1
    if p.GJ is not None:  # torsion of the column as a linear yaw spring
        yaw = _add(mbs, eii.CoordinateSpringDamper, markerNumbers=[fixed_marker, nm[4]], stiffness=p.GJ / H, damping=0.0)
    else:
        _add(mbs, eii.ObjectConnectorCoordinate, markerNumbers=[fixed_marker, nm[4]])  # no yaw
    pier = _Pier(name=name, spec=p, x=float(x), node=node, body=body, ground_node=ground_node,
                 top_local=(0.0, float(H), 0.0), yaw_spring=yaw)
    hinge_rows = []
    if p.biaxial_hinge is not None:
        pier.biaxial = _BiaxialHinge(mbs, p.biaxial_hinge, node)
    else:
        for d, law, c in (("hinge_transverse", p.hinge_transverse, 3), ("hinge", p.hinge, 5)):
            if law is None:
                _add(mbs, eii.ObjectConnectorCoordinate, markerNumbers=[fixed_marker, nm[c]])
            else:
                hn = f"{name}/{d}"
                pier.hinge_names[d] = hn
                hinge_rows.append((law, (fixed_marker, nm[c]), hn))
    return pier, hinge_rows


def _column_section(p: PierSpec) -> "exu.BeamSection":
    sec = exu.BeamSection()
    GA = p.shear_stiffness
    # ANCFBeam order (EA, GA_y, GA_z, GJ, EI_y, EI_z); local y = -x, local z = z: EI_y bends in the y-z plane
    K = np.diag([p.EA, GA, GA, p.GJ, p.EI_transverse, p.EI])
    sec.stiffnessMatrix = K
    sec.dampingMatrix = p.stiffness_damping_coefficient * K
    # inertia[0, 0] would act as rotary inertia of both bending planes; the torsional inertia is split
    tj = p.torsional_inertia_per_length
    sec.inertia = np.diag([0.0, 0.5 * tj, 0.5 * tj])
    sec.massPerLength = p.mass_per_length
    return sec


def _build_flexible_pier(mbs, name: str, p: PierSpec, x: float, ground_node: int, fixed_marker: int,
                         deck_level: float, gravity: float) -> Tuple[_Pier, list]:
    """ANCF beam column (NodePointSlope23: r, r_y, r_z with r_y = -e_x, r_z = e_z, axis e_y).

    A rotation phi_z about z turns r_y into -(cos, sin, 0), so the base slope component r_y,Y = -phi_z;
    a rotation phi_x about x gives r_z,Y = -phi_x. The hinges act on these two coordinates (sign -1);
    the other four base slope components (second order in the rotations) and the base position are tied."""
    H, n = p.height, int(p.elements)
    sec = _column_section(p)
    ys = deck_level - H + np.linspace(0.0, H, n + 1)
    nodes = [_node(mbs, eii.NodePointSlope23, referenceCoordinates=[float(x), float(y), 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 1.0])
             for y in ys]
    els = [_add(mbs, eii.ObjectANCFBeam, nodeNumbers=[nodes[k], nodes[k + 1]], length=H / n, sectionData=sec)
           for k in range(n)]
    if gravity > 0:
        # the consistent load of the linear elements: half an element's weight on each of its nodes
        # (LoadMassProportional on an ANCFBeam's MarkerBodyMass was measured to misplace the load along the beam)
        w = p.mass_per_length * H / n * gravity
        for k, nd in enumerate(nodes):
            share = 0.5 if k in (0, n) else 1.0
            mbs.AddLoad(eii.LoadForceVector(markerNumber=int(mbs.AddMarker(eii.MarkerNodePosition(nodeNumber=nd))),
                                            loadVector=[0.0, -share * w, 0.0]))
    base, top = nodes[0], nodes[-1]
    for c in range(3):
        _add(mbs, eii.ObjectConnectorCoordinate, markerNumbers=[_cm(mbs, ground_node, c), _cm(mbs, base, c)])
    for c in (3, 5, 6, 8):
        _add(mbs, eii.ObjectConnectorCoordinate, markerNumbers=[fixed_marker, _cm(mbs, base, c)])
    # cap: kinetic energy m |r'|^2 / 2 + J_z |r_y'|^2 / 2 + J_x |r_z'|^2 / 2 (so its yaw inertia is J_x + J_z)
    jx, _, jz = p.cap_inertia
    if p.cap_mass > 0 or jx > 0 or jz > 0:
        Mc = np.diag([p.cap_mass] * 3 + [jz] * 3 + [jx] * 3)
        _add(mbs, eii.ObjectGenericODE2, nodeNumbers=[top], massMatrix=exu.MatrixContainer(Mc))
        if gravity > 0 and p.cap_mass > 0:
            mt = mbs.AddMarker(eii.MarkerNodePosition(nodeNumber=top))
            mbs.AddLoad(eii.LoadForceVector(markerNumber=mt, loadVector=[0.0, -p.cap_mass * gravity, 0.0]))
    pier = _Pier(name=name, spec=p, x=float(x), node=base, body=els[-1], ground_node=ground_node,
                 top_local=(0.5 * H / n, 0.0, 0.0), hinge_sign=-1.0, top_node=top)
    hinge_rows = []
    if p.biaxial_hinge is not None:
        pier.biaxial = _BiaxialHinge(mbs, p.biaxial_hinge, base, n_coords=9, coords=(7, 4), sign=-1.0)
    else:
        for d, law, c in (("hinge_transverse", p.hinge_transverse, 7), ("hinge", p.hinge, 4)):
            if law is None:
                _add(mbs, eii.ObjectConnectorCoordinate, markerNumbers=[fixed_marker, _cm(mbs, base, c)])
            else:
                hn = f"{name}/{d}"
                pier.hinge_names[d] = hn
                hinge_rows.append((law, (fixed_marker, _cm(mbs, base, c)), hn))
    return pier, hinge_rows


def _seat_node(mbs, ground_node: int, pos) -> int:
    """A point tied to the ground node's displacement at the bearing position (abutment seat)."""
    n = _node(mbs, eii.NodePoint, referenceCoordinates=[float(c) for c in pos])
    # the mass only keeps the node's mass matrix regular; the node follows the ground
    _add(mbs, eii.ObjectMassPoint, nodeNumber=n, mass=1.0)
    for c in range(3):
        _add(mbs, eii.ObjectConnectorCoordinate, markerNumbers=[_cm(mbs, ground_node, c), _cm(mbs, n, c)])
    return int(mbs.AddMarker(eii.MarkerNodePosition(nodeNumber=n)))


def _build_bearing(mbs, site: BearingSite, support_marker: int, friction_index: int, sub_ref,
                   hyst_index: int = -1, hyst_rows=None) -> _Bearing:
    s = site.support
    cx, cz = s.horizontal_constrained()
    axes = (int(cx), int(s.vertical_rigid), int(cz))
    b = _Bearing(site=site, support_marker=support_marker, axes=axes, friction_index=friction_index,
                 hyst_index=hyst_index)
    mk = [support_marker, int(site.deck_marker)]
    if any(axes):
        b.joint = _add(mbs, eii.ObjectJointSpherical, markerNumbers=mk, constrainedAxes=list(axes))
    ky = 0.0 if s.vertical_rigid else s.ky
    cy = 0.0 if s.vertical_rigid else s.cy
    if s.kind == "elastomeric":
        k, c = [s.kx, ky, s.kz], [s.cx, cy, s.cz]
    else:
        k, c = [0.0, ky, 0.0], [0.0, cy, 0.0]
    if s.kind == "friction":
        k = [s.k_stick, ky, s.k_stick]
        c = [0.0, cy, 0.0]
    if s.kind == "hysteretic":  # nominal (the user function gives the force); K_1 in plan
        k, c = [s.plan_law.k0, ky, s.plan_law.k0], [0.0, cy, 0.0]
    b.spring = _add(mbs, eii.ObjectConnectorCartesianSpringDamper, markerNumbers=mk, stiffness=k, damping=c)
    stops = _stops(s, axes)
    if s.kind == "friction":
        mbs.SetObjectParameter(b.spring, "springForceUserFunction", _friction_uf(sub_ref, friction_index, s, ky, cy, stops))
    elif s.kind == "hysteretic":
        mbs.SetObjectParameter(b.spring, "springForceUserFunction", _rubber_uf(s, hyst_rows[hyst_index], ky, cy, stops))
    elif stops is not None:
        mbs.SetObjectParameter(b.spring, "springForceUserFunction", _linear_stopper_uf(k, c, stops))
    return b


def _stops(s: BearingLaw, axes):
    """(x, z) -> stopper forces of the bearing's free horizontal axes with a gap (None: no stopper)."""
    gx = s.gap_x if (s.gap_x is not None and not axes[0]) else None
    gz = s.gap_z if (s.gap_z is not None and not axes[2]) else None
    if gx is None and gz is None:
        return None
    ks = float(s.k_stopper)

    def stops(ux, uz):
        return (float(stopper_force(ux, gx, ks)) if gx is not None else 0.0,
                float(stopper_force(uz, gz, ks)) if gz is not None else 0.0)

    return stops


def _linear_stopper_uf(k, c, stops):
    """Linear spring-damper plus the stoppers (elastomeric, fixed with a keyed gap, movable with a limit)."""
    kx, ky, kz = (float(v) for v in k)
    cx, cy, cz = (float(v) for v in c)

    def force(mbs, t, itemNumber, u, v, stiffness, damping, offset):
        sx, sz = stops(u[0], u[2])
        return [kx * u[0] + cx * v[0] + sx, ky * u[1] + cy * v[1], kz * u[2] + cz * v[2] + sz]

    return force


def _rubber_uf(s: BearingLaw, rows, ky: float, cy: float, stops):
    """LRB / HDR in plan: the trial of the bearing's plan law (coupled circular bilinear or
    bidirectional Bouc-Wen) from the committed state (+ stoppers)."""
    trial = _plan_trial(s.plan_law, rows)

    def force(mbs, t, itemNumber, u, v, stiffness, damping, offset):
        fx, fz, _, _ = trial(u[0], u[2])
        if stops is not None:
            sx, sz = stops(u[0], u[2])
            fx, fz = fx + sx, fz + sz
        return [fx, ky * u[1] + cy * v[1], fz]

    return force


def _friction_uf(sub_ref, j: int, s: BearingLaw, ky: float, cy: float, stops=None):
    k = float(s.k_stick)

    def friction_force(mbs, t, itemNumber, u, v, stiffness, damping, offset):
        sub = sub_ref[0]
        sl = sub._slip[j]
        # trial force from the committed slip only, radial return onto |(fx, fz)| <= mu N
        fx, fz, _ = yield_circle(k * (u[0] - sl[0]), k * (u[2] - sl[1]), sub._limit[j])
        if stops is not None:
            sx, sz = stops(u[0], u[2])
            fx, fz = fx + sx, fz + sz
        return [fx, ky * u[1] + cy * v[1], fz]

    return friction_force


def build_substructure_3d(mbs, *, sites: Sequence[BearingSite], piers: Mapping[str, Tuple[PierSpec, float]],
                          ground_node_of: Callable[[str], int], deck_level: float, hooks: StepHooks,
                          gravity: float, hinge_user_function: str = "python") -> BuiltSubstructure3D:
    """Build piers, pier caps, base hinges and bearing connectors in ``mbs`` (not yet assembled).

    Parameters
    ----------
    mbs : exudyn MainSystem
    sites : sequence of BearingSite
        Bearings with their deck markers (built by the deck builder).
    piers : mapping name -> (PierSpec, x)
        Piers at plan position (x, z = 0); the cap is at ``deck_level``.
    ground_node_of : callable
        Site or pier name -> node index of its 3-coordinate ground node
        (``NodePoint`` prescribed by the ground driver, or a ground node).
    deck_level : float
        y of the bearing points [m].
    hooks : StepHooks
        Hinge/friction commits and the friction limit update are appended here.
    gravity : float
        [m/s^2]; piers carry their own weight, the deck's weight is the deck builder's.
    hinge_user_function : {'python', 'symbolic', 'auto'}
        Flavour of the uncoupled hinges' spring user functions, see
        :func:`vbi_exudyn.engine.hinge.add_hinges` (symbolic: Elastic and Bilinear only).

    Returns
    -------
    BuiltSubstructure3D
    """
    names = [s.name for s in sites]
    for i, s in enumerate(sites):
        if not isinstance(s, BearingSite):
            raise SpecError(f"sites[{i}]", s, "must be a BearingSite")
        if not isinstance(s.support, BearingLaw):
            raise SpecError(f"sites[{i}].support", s.support, "must be a BearingLaw")
        if names.count(s.name) > 1 or "/" in s.name or not s.name:
            raise SpecError(f"sites[{i}].name", s.name, "bearing names must be unique, non-empty and contain no '/'")
        if s.pier is not None and s.pier not in piers:
            raise SpecError(f"sites[{i}].pier", s.pier, f"no such pier; piers: {sorted(piers)}")
    for pn, val in piers.items():
        if "/" in pn or not pn:
            raise SpecError("piers", pn, "pier names must be non-empty and contain no '/'")
        if not (isinstance(val, tuple) and len(val) == 2 and isinstance(val[0], PierSpec)):
            raise SpecError(f"piers[{pn}]", val, "must be a (PierSpec, x) pair")
    fixed = _node(mbs, eii.NodePointGround, referenceCoordinates=[0.0, 0.0, 0.0])
    fixed_marker = _cm(mbs, fixed, 0)
    built: Dict[str, _Pier] = {}
    hinge_rows = []
    for pn, (spec, x) in piers.items():
        build = _build_rigid_pier if spec.kind == "rigid" else _build_flexible_pier
        p, rows = build(mbs, pn, spec, float(x), int(ground_node_of(pn)), fixed_marker, deck_level, gravity)
        built[pn] = p
        hinge_rows += rows
    hinges = None
    if hinge_rows:
        laws, pairs, hnames = zip(*hinge_rows)
        hinges = add_hinges(mbs, hooks, laws, pairs, hnames, user_function=hinge_user_function)
    sub_ref = [None]  # the friction user functions read the state of the finished object
    bearings = []
    nf = 0
    hyst_rows = []
    for s in sites:
        if s.pier is not None:
            p = built[s.pier]
            if p.top_node >= 0:  # top ANCF element: local x along the column (+L/2 at the top), local y = -x
                le = p.spec.height / p.spec.elements
                local = [0.5 * le, -float(s.x - p.x), float(s.z)]
            else:
                local = [float(s.x - p.x), p.spec.height, float(s.z)]
            sm = int(mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=p.body, localPosition=local)))
        else:
            sm = _seat_node(mbs, int(ground_node_of(s.name)), (s.x, deck_level, s.z))
        fi = -1
        if s.support.kind == "friction":
            fi, nf = nf, nf + 1
        hi = -1
        if s.support.kind == "hysteretic":
            hi = len(hyst_rows)
            hyst_rows.append([0.0] * 4)
        bearings.append(_build_bearing(mbs, s, sm, fi, sub_ref, hi, hyst_rows))
    sub = BuiltSubstructure3D(mbs, list(built.values()), bearings, hinges, hooks=hooks, hyst_rows=hyst_rows)
    sub_ref[0] = sub
    hooks.pre_step.append(sub._pre_step)
    hooks.post_step.append(sub._post_step)
    return sub
