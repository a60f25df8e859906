"""Test rig for the 3D substructure (moved here from ``vbi_exudyn.engine.three_d.substructure``, issue 12).

Small standalone systems for validating piers, base hinges and bearings of
``vbi_exudyn.engine.three_d.substructure`` without a deck: one moving ground node
(prescribed in displacement, the exact integral of the piecewise-linear record) carries
all piers and abutment seats; every bearing carries its own lumped deck mass at the
bearing point. It uses only the substructure builder's documented interface
(:func:`build_substructure_3d`, :meth:`BuiltSubstructure3D.bind`, ``after_static``,
``channels_at_step``, ``meta``), the engine's Exudyn adapter and the 3D modal solver;
channel and meta names are those of a spatial ``vx.simulate`` (vbi_exudyn.schema), plus
``ground/rig/{ux,uy,uz,ax,ay,az}``.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from vbi_exudyn.engine._exu import add_object as _obj, eii, exu, new_system, simulation_settings
from vbi_exudyn.engine.hooks import StepHooks
from vbi_exudyn.engine.three_d.modal import modes
from vbi_exudyn.engine.three_d.substructure import BearingSite, build_substructure_3d
from vbi_exudyn.engine.three_d.substructure import _cm, _node  # the engine's own add helpers
from vbi_exudyn.records.integration import evaluate, integrate
from vbi_exudyn.engine.three_d.bearing import bearing_law
from vbi_exudyn.specs.pier import PierSpec


@dataclass
class RigResult:
    """Channels of a :func:`run_test_rig` run: ``time`` (nt,), ``channels`` name -> (nt,), ``meta``;
    with ``frequencies=True`` also the lowest frequencies [Hz] and the first pier's cap motion per mode."""

    time: np.ndarray
    channels: Dict[str, np.ndarray]
    meta: dict
    frequencies: Optional[np.ndarray] = None
    top_modes: Optional[np.ndarray] = None  # (n_modes, 3) cap motion of the first pier per mode
    substructure: object = None  # the BuiltSubstructure3D after the run (its committed histories)


def _rig_system(piers, bearings, gravity, deck_level, hinge_user_function="python"):
    sc, mbs = new_system()
    fixed = _node(mbs, eii.NodePointGround, referenceCoordinates=[0.0, 0.0, 0.0])
    gnode = _node(mbs, eii.NodePoint, referenceCoordinates=[0.0, 0.0, 0.0])
    _obj(mbs, eii.ObjectMassPoint, nodeNumber=gnode, mass=1.0)
    drives = [_obj(mbs, eii.ObjectConnectorCoordinate, markerNumbers=[_cm(mbs, fixed, c), _cm(mbs, gnode, c)])
              for c in range(3)]
    sites = []
    for (name, support, x, z, pier, mass) in bearings:
        dn = _node(mbs, eii.NodePoint, referenceCoordinates=[float(x), float(deck_level), float(z)])
        _obj(mbs, eii.ObjectMassPoint, nodeNumber=dn, mass=float(mass))
        mk = int(mbs.AddMarker(eii.MarkerNodePosition(nodeNumber=dn)))
        if gravity > 0:
            mbs.AddLoad(eii.LoadForceVector(markerNumber=mk, loadVector=[0.0, -float(mass) * gravity, 0.0]))
        # a SupportSpec as one bearing of a spatial support line (its law as the one engine builds it)
        law = bearing_law(support, 1, dead_load=float(mass) * gravity)
        sites.append(BearingSite(name=name, support=law, x=float(x), z=float(z), deck_marker=mk, pier=pier))
    hooks = StepHooks()
    sub = build_substructure_3d(mbs, sites=sites, piers=piers, ground_node_of=lambda n: gnode,
                                deck_level=deck_level, hooks=hooks, gravity=gravity,
                                hinge_user_function=hinge_user_function)
    return sc, mbs, hooks, sub, gnode, drives


def run_test_rig(*, piers: Mapping[str, Tuple[PierSpec, float]], bearings: Sequence[tuple], ground_acc: Mapping,
                 dt_record: float, dt: float, duration: float, gravity: float = 0.0, deck_level: float = 0.0,
                 newmark: bool = True, spectral_radius: float = 0.9, rel_tol: float = 1e-10,
                 frequencies: bool = False, hinge_user_function: str = "python") -> RigResult:
    """Run one rig.

    Parameters
    ----------
    piers : mapping name -> (PierSpec, x)
    bearings : sequence of (name, SupportSpec, x, z, pier name or None, deck mass [kg])
    ground_acc : mapping 'x' / 'y' / 'z' -> acceleration samples [m/s^2] at ``dt_record``
    dt, duration : float
        Step and end time [s].
    gravity : float
        > 0 adds weights and a static gravity stage first.
    newmark : bool
        Newmark average acceleration (as the OpenSees references) instead of
        generalized-alpha with ``spectral_radius``.
    frequencies : bool
        Also return the lowest undamped frequencies [Hz] about the reference configuration.
    hinge_user_function : str
        Passed to :func:`build_substructure_3d`.
    """
    sc, mbs, hooks, sub, gnode, drives = _rig_system(piers, bearings, gravity, deck_level, hinge_user_function)
    n_steps = int(round(duration / dt))
    grid = np.arange(n_steps + 3) * dt
    exact = []  # the exact (cubic) integral of the piecewise-linear record, tabulated on the step grid
    for key in "xyz":
        acc = np.asarray(ground_acc.get(key, np.zeros(2)), dtype=float)
        vel, u = integrate(acc, dt_record)
        exact.append(np.asarray(evaluate(np.minimum(grid, (acc.size - 1) * dt_record), acc, vel, u, dt_record).disp))

    def drive(mbs_, t):
        k = min(int(round(t / dt)), grid.size - 1)
        for c in range(3):
            mbs_.SetObjectParameter(drives[c], "offset", float(exact[c][k]))

    hooks.pre_step.insert(0, drive)
    rec_t: List[float] = []
    rec: List[Dict[str, float]] = []
    sd = mbs.systemData

    def record(mbs_, t):
        ch = sub.channels_at_step()
        q, a = np.asarray(sd.GetODE2Coordinates()), np.asarray(sd.GetODE2Coordinates_tt())
        g = list(sd.GetNodeLTGODE2(gnode))
        for c, key in enumerate("xyz"):
            ch[f"ground/rig/u{key}"] = float(q[g[c]])
            ch[f"ground/rig/a{key}"] = float(a[g[c]])
        if rec_t and t == rec_t[-1]:
            rec_t.pop()
            rec.pop()
        rec_t.append(float(t))
        rec.append(ch)

    hooks.post_step.append(record)
    mbs.Assemble()
    sub.bind(mbs)
    s = simulation_settings(end_time=duration, n_steps=n_steps, spectral_radius=spectral_radius, rel_tol=rel_tol,
                            abs_tol=1e-10, max_discontinuous_iterations=5)
    flexible = any(p.top_node >= 0 for p in sub.piers)
    if flexible:  # massless ANCF cross-section coordinates: the initial accelerations are not computable
        s.timeIntegration.generalizedAlpha.computeInitialAccelerations = False
    freqs = top_modes = None
    if frequencies:
        # eig(M, K) with the constraints eliminated: copes with the singular ANCF mass matrix
        freqs, V = modes(mbs, s, 12)
        keep = freqs > 1e-3
        freqs, V = freqs[keep], V[:, keep]
        if sub.piers:
            p0 = sub.piers[0]
            # the first pier's cap motion per mode (x, y, z), from the top node or the rigid body point
            top_modes = V[p0.top_ltg].T if p0.top_node >= 0 else _rigid_top_modes(V, p0)
    if newmark:
        ga = s.timeIntegration.generalizedAlpha
        ga.useNewmark, ga.newmarkBeta, ga.newmarkGamma, ga.useIndex2Constraints = True, 0.25, 0.5, False
    if gravity > 0:
        exu.SolveStatic(mbs, s)
        q = sd.GetODE2Coordinates()
        sd.SetODE2Coordinates(q, configuration=exu.ConfigurationType.Initial)
        sub.after_static(mbs)
    hooks.install(mbs)  # after the static stage, which also calls the step hooks
    mbs.SolveDynamic(s)
    names = list(rec[0].keys())
    channels = {k: np.array([r[k] for r in rec]) for k in names}
    return RigResult(time=np.array(rec_t), channels=channels, meta=sub.meta(), frequencies=freqs, top_modes=top_modes,
                     substructure=sub)


def _rigid_top_modes(V, p) -> np.ndarray:
    """Linearised cap displacement (x, y, z) per mode of a rigid pier: base + theta x r_top."""
    r = np.array(p.top_local)
    u = V[p.ltg[:3]].T.copy()
    th = V[p.ltg[3:6]].T
    return u + np.cross(th, r)
