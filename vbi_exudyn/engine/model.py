"""Compile a Scenario into a fresh Exudyn system with named handles, and run it."""
from __future__ import annotations

import time as _time
from dataclasses import dataclass, field
from typing import List, Optional

import numpy as np

from ._exu import eii, exu, new_system, simulation_settings
from .contact import CamberedRoad, ContactSet
from .deck import BuiltDeck, build_deck
from .substructure import BearingMonitor, BuiltSubstructure, build_substructure
from .hooks import StepHooks
from .moving_force import MovingForces
from .recorder import Recorder
from .result_meta import bearing_meta, hinge_summary, pier_meta, trapezoidal_work
from .vehicles import BuiltVehicle, build_vehicle
from ..errors import SolveError
from ..results import Results
from ..specs.scenario import Scenario


@dataclass(frozen=True)
class Modes:
    """Vibration modes: ``frequencies`` [Hz] (n,), ``kinds`` (n,), ``shares`` (dict per
    mode: fraction of the squared mode vector per coordinate group), ``vectors``
    (n_coordinates, n)."""

    frequencies: np.ndarray
    kinds: tuple
    shares: tuple
    vectors: np.ndarray

    def of_kind(self, kind: str) -> np.ndarray:
        return self.frequencies[[k == kind for k in self.kinds]]


def _fmt_x(x: float) -> str:
    return f"{x:g}"


@dataclass
class CompiledModel:
    """A built Exudyn system for one scenario; run it once with :meth:`run`.

    Public attributes are names and arrays only; Exudyn indices stay inside.
    """

    scenario: Scenario
    _sc: object = field(repr=False)
    _mbs: object = field(repr=False)
    _deck: BuiltDeck = field(repr=False)
    _sub: BuiltSubstructure = field(repr=False)
    _vehicles: List[BuiltVehicle] = field(repr=False)
    _contacts: Optional[ContactSet] = field(repr=False)
    _forces: Optional[MovingForces] = field(repr=False)
    _hooks: StepHooks = field(repr=False)
    _recorder: Recorder = field(repr=False)
    _settings: object = field(repr=False)
    n_coordinates: int = 0
    _monitor: object = field(default=None, repr=False)
    _ran: bool = False
    _keepalive: list = field(default_factory=list, repr=False)  # symbolic user functions of the system
    _static_q: np.ndarray = None
    _tolerances: dict = None
    _camber: dict = None
    _damping: object = field(default=None, repr=False)  # RayleighDampers of a DampingSpec
    _modal_damping: dict = field(default=None, repr=False)
    _rolling: object = field(default=None, repr=False)  # issue 13: engine/rolling.RollingSet (rolling tyres)

    @property
    def channel_names(self) -> List[str]:
        return list(self._recorder.names)

    def modes(self, n: int = 10) -> "Modes":
        """Lowest ``n`` undamped vibration modes about the static state.

        Wheels in contact are coupled to the deck through their tyre springs;
        constraints are handled by Exudyn's null-space projection. Zero
        frequencies (free rigid-body motions) are dropped. Each mode is
        classified by where its kinetic energy lives (mass-weighted shares
        v_I·(M v)_I of the deck and vehicle coordinate groups; piers are not a
        group): ``'deck_vertical'``, ``'deck_axial'``, ``'vehicle_vertical'`` or
        ``'vehicle_longitudinal'``.
        """
        from .energy import system_mass_matrix

        vals, vecs = self._mbs.ComputeODE2Eigenvalues(computeComplexEigenvalues=False, useAbsoluteValues=True,
                                                      convert2Frequencies=True)
        vals = np.asarray(vals, dtype=float)
        vecs = np.asarray(vecs, dtype=float)
        if vecs.shape[0] != self.n_coordinates:
            vecs = vecs.T
        order = np.argsort(vals)
        keep = [i for i in order if vals[i] > 1e-6][:n]
        groups = self._coordinate_groups()
        M = system_mass_matrix(self._mbs)
        kinds, shares = [], []
        for i in keep:
            v = vecs[:, i] * (M @ vecs[:, i])
            tot = {k: float(v[idx].sum()) for k, idx in groups.items()}
            s = sum(tot.values()) or 1.0
            share = {k: val / s for k, val in tot.items()}
            kinds.append(max(share, key=share.get))
            shares.append(share)
        return Modes(frequencies=vals[keep], kinds=tuple(kinds), shares=tuple(shares), vectors=vecs[:, keep])

    def mode_shapes(self, n: int = 10) -> dict:
        """Named components of the lowest ``n`` mode shapes.

        Returns a dict with ``frequencies`` (n,) [Hz], ``kinds`` (n,), ``deck_x_nodes`` (k,) [m],
        ``deck/ux`` and ``deck/uy`` (k, n) at the deck nodes, ``pier/<name>/top/ux`` (n,), and for
        every vehicle ``vehicle/<name>/body/{ux,uy}`` (n,) (and ``pitch`` for a rigid body),
        ``vehicle/<name>/axle<i>/x`` (n,) (contact position) and ``.../deck_uy`` (n,) (the deck
        under the axle), and ``shares`` (per mode: fraction of the modal kinetic energy in the deck,
        vehicle vertical and longitudinal coordinates). Each mode is scaled to a unit largest component.
        """
        m = self.modes(n)
        V = m.vectors / np.maximum(np.abs(m.vectors).max(axis=0), 1e-300)
        base = self._deck.coord_index
        out = {"frequencies": m.frequencies, "kinds": m.kinds, "shares": m.shares, "deck_x_nodes": self._deck.x_nodes.copy(),
               "deck/ux": V[base + 0], "deck/uy": V[base + 1]}
        ltg = self._mbs.systemData.GetNodeLTGODE2
        for p in self._sub.piers:
            out[f"pier/{p.name}/top/ux"] = V[ltg(p.top_node)[0]]
        Vx = np.vstack([V, np.zeros((1, V.shape[1]))])
        cs = self._contacts
        for bv in self._vehicles:
            g = ltg(bv.body_node)
            out[f"vehicle/{bv.name}/body/ux"] = V[g[0]]
            out[f"vehicle/{bv.name}/body/uy"] = V[g[1]]
            if bv.rigid:
                out[f"vehicle/{bv.name}/body/pitch"] = V[g[2]]
        if cs is not None:
            for c, nm in enumerate(cs.names):
                out[f"{nm}/x"] = float(cs.x[c])
                out[f"{nm}/deck_uy"] = cs.S[c] @ Vx[cs.idx_y[c]]
        return out

    def modal_damping(self, n: int = 6) -> dict:
        """Frequencies [Hz] and damping ratios of the lowest ``n`` modes of the linearised damped
        system about the static state (complex eigenvalues λ: f = |λ|/2π, ζ = -Re λ/|λ|; Exudyn's
        M, K, D projected on the constraints' null space). Includes every damper of the model
        (Rayleigh or member damping, bearings, tyres and suspensions); overdamped modes are left out."""
        from .damping import complex_modal_damping

        return complex_modal_damping(self._mbs, n)

    def modal_properties(self, n: int = 10, damping: bool = True) -> dict:
        """Participation factors, effective modal masses (longitudinal x, vertical y) and damping
        ratios (unless ``damping=False``) of the lowest ``n`` undamped modes of :meth:`modes`
        (:func:`vbi_exudyn.engine.participation.modal_properties`)."""
        from .participation import modal_properties

        return modal_properties(self, n, damping=damping)

    def eigenfrequencies(self, n: int = 10) -> np.ndarray:
        """Lowest ``n`` natural frequencies [Hz] (see :meth:`modes`)."""
        return self.modes(n).frequencies

    def _coordinate_groups(self):
        base = self._deck.coord_index
        ltg = self._mbs.systemData.GetNodeLTGODE2
        vy, vx = [], []
        for bv in self._vehicles:
            nodes = [bv.body_node] + [a.wheel_node for a in bv.axles if a.wheel_node >= 0]
            for nd in nodes:
                g = ltg(nd)
                vx.append(g[0])
                vy.append(g[1])
                if bv.rigid and nd == bv.body_node:
                    vy.append(g[2])  # pitch counts as vertical vehicle motion
        return {"deck_vertical": np.concatenate([base + 1, base + 3]), "deck_axial": np.concatenate([base + 0, base + 2]),
                "vehicle_vertical": np.array(vy, dtype=int), "vehicle_longitudinal": np.array(vx, dtype=int)}

    def run(self, *, progress=None) -> Results:
        """Integrate the scenario; returns :class:`Results` (raises SolveError on failure).

        ``progress``: optional callable ``progress(t)``, called with the time [s] after every
        converged step (the CLI's progress bar)."""
        if self._ran:
            raise RuntimeError("a CompiledModel runs once; compile the scenario again for a new run")
        self._ran = True
        return _run(self, progress=progress)


def compile_scenario(scenario: Scenario) -> CompiledModel:
    """Build a fresh Exudyn system for ``scenario`` and solve the static gravity stage.

    One entry point for both dimensions: a spatial scenario (``scenario.space == 'spatial'``,
    the deck's ``space``) is built by :mod:`vbi_exudyn.engine.three_d.model` (its compiled model
    has the same ``run``, ``modes`` and ``channel_names``)."""
    if getattr(scenario, "space", "planar") == "spatial":
        from .three_d.model import compile_spatial

        return compile_spatial(scenario)
    sc, mbs = new_system()
    moving = scenario.ground_displacement is not None or scenario.excitation is not None
    hooks = StepHooks()
    deck = build_deck(mbs, scenario.deck, gravity=scenario.gravity, self_weight=scenario.deck_self_weight)
    sub = build_substructure(mbs, scenario.deck, deck, hooks, moving=moving, excitation=scenario.excitation,
                             gravity=scenario.gravity)
    rayleigh = None
    if scenario.damping is not None:
        from .damping import add_rayleigh_dampers

        rayleigh = add_rayleigh_dampers(mbs, scenario.deck, deck, sub)
    L = scenario.deck.length
    vehicles = []
    for p in scenario.vehicles:
        xf, vf = p.front_axle_x(np.array([0.0]), L)
        vehicles.append(build_vehicle(mbs, p, x_front0=float(xf[0]), vx0=float(vf[0]), gravity=scenario.gravity))
    from . import rolling as _rolling  # issue 13 wiring: rolling tyres (tread nodes, brakes, loads)
    rolling = _rolling.build_all(mbs, scenario, vehicles)
    contacts = None
    camber = None
    if vehicles:
        road = scenario.roughness
        if _cambered(scenario):
            w, sl = dead_load_shape(scenario)
            road = CamberedRoad(scenario.roughness, deck, w, sl, L)
            camber = {"kind": "dead_load", "max_m": float(np.max(-w)), "min_m": float(np.min(-w))}
        contacts = ContactSet(mbs, deck=deck, approach_ground=sub.support_ground[0], exit_ground=sub.support_ground[-1],
                              vehicles=vehicles, deck_length=L,
                              duration=scenario.duration, dt=scenario.dt,
                              unilateral=scenario.contact == "unilateral", roughness=road, rolling=rolling)
    for pm in scenario.point_masses:
        k = int(np.argmin(np.abs(deck.x_nodes - pm.x)))
        mbs.AddObject(eii.ObjectMassPoint2D(nodeNumber=deck.nodes[k], mass=pm.mass,
                                            visualization=eii.VObjectMassPoint2D(show=False)))
        if scenario.gravity > 0:
            mk = mbs.AddMarker(eii.MarkerNodePosition(nodeNumber=deck.nodes[k]))
            mbs.AddLoad(eii.LoadForceVector(markerNumber=mk, loadVector=[0.0, -pm.mass * scenario.gravity, 0.0]))
    forces = None
    if scenario.moving_forces:
        forces = MovingForces(mbs, deck=deck, forces=scenario.moving_forces, deck_length=L,
                              duration=scenario.duration, dt=scenario.dt)
    mbs.Assemble()
    n = mbs.systemData.ODE2Size()
    deck.coord_index = np.array([mbs.systemData.GetNodeLTGODE2(nd)[0] for nd in deck.nodes], dtype=int)
    if contacts is not None:
        contacts.finalize(mbs, n)
    rolling_set = _rolling.make_set(mbs, rolling, contacts, scenario, sub, n)  # issue 13 wiring
    sv = scenario.solver
    tol = newton_tolerances(scenario)
    settings = simulation_settings(end_time=scenario.duration, n_steps=scenario.n_steps,
                                   spectral_radius=sv.spectral_radius, rel_tol=sv.newton_rel_tol,
                                   abs_tol=tol["abs_tol"],
                                   max_discontinuous_iterations=sv.max_discontinuous_iterations)
    settings.staticSolver.newton.absoluteTolerance = tol["abs_tol"]
    monitor = BearingMonitor(mbs, sub)
    monitor.bind(mbs, n, mbs.systemData.AEsize())
    rec = _make_recorder(mbs, scenario, deck, sub, monitor, vehicles, contacts, n)
    _rolling.add_channels(rec, rolling_set, mbs)  # issue 13 wiring
    model = CompiledModel(scenario=scenario, _sc=sc, _mbs=mbs, _deck=deck, _sub=sub, _vehicles=vehicles,
                          _contacts=contacts, _forces=forces, _hooks=hooks, _recorder=rec, _settings=settings,
                          n_coordinates=n, _monitor=monitor)
    model._rolling = rolling_set  # issue 13 wiring
    model._tolerances = tol
    # without vehicles the camber changes nothing: it is not computed (no "max_m")
    model._camber = camber or {"kind": "dead_load" if _cambered(scenario) else "none"}
    _static_stage(model)
    if rayleigh is not None:
        _rayleigh_damping(model, rayleigh)
    return model


def _bridge_alone(scenario: Scenario) -> Scenario:
    """The scenario's bridge without traffic or excitation (the damping is calibrated on it)."""
    from ..specs.scenario import OutputSpec

    return scenario.replace(vehicles=(), point_masses=(), moving_forces=(), roughness=None, excitation=None,
                            ground_displacement=None, outputs=OutputSpec(), name=f"{scenario.name}_bridge_alone")


_CALIBRATIONS: dict = {}


def _rayleigh_damping(model: CompiledModel, rd) -> None:
    """Calibrate and set the Rayleigh damping of a DampingSpec (after the static stage).

    With traffic (vehicles, point masses, moving forces) α and β and the reported modal damping
    are those of the bridge alone (compiled once per process and deck), so the bridge's dampers
    are the same with and without traffic; :meth:`CompiledModel.modal_damping` gives the coupled
    system's."""
    from .damping import apply, calibrate

    sc = model.scenario
    rd.bind(model._mbs, model.n_coordinates)
    spec = sc.damping
    if not (sc.vehicles or sc.point_masses or sc.moving_forces):
        info = calibrate(model, spec, rd)
        apply(model._mbs, rd, info["alpha"], info["beta"])
        info["modal_damping"] = model.modal_damping(6)  # achieved ratios of the bridge's first modes
    else:  # on the bridge alone: the same damping coefficients with and without traffic
        try:
            key = (sc.deck, spec, sc.gravity, sc.deck_self_weight, sc.solver)
            hash(key)
        except TypeError:
            key = None
        info = _CALIBRATIONS.get(key) if key is not None else None
        if info is None:
            bm = compile_scenario(_bridge_alone(sc))
            info = dict(bm._damping.info, modal_damping=bm._modal_damping)
            if key is not None:
                _CALIBRATIONS[key] = info
    apply(model._mbs, rd, info["alpha"], info["beta"])
    rd.info = {k: v for k, v in info.items() if k != "modal_damping"}
    model._damping = rd
    model._modal_damping = info["modal_damping"]


def _ext(vec):
    return np.append(vec, 0.0)


def _cambered(scenario) -> bool:
    """True if the deck is built with a dead-load camber that acts (self weight and gravity on)."""
    return scenario.deck.camber == "dead_load" and scenario.deck_self_weight and scenario.gravity > 0


def dead_load_shape(scenario):
    """Dead-load deflection of the bridge alone: (uy [m], slope dy/dx [-]) at every deck node.

    The same deck, bearings and piers under their self weight only (no vehicles, moving forces,
    point masses or ground motion), from the static stage of a bridge-only system.
    """
    bridge = scenario.replace(vehicles=(), moving_forces=(), point_masses=(), excitation=None, ground_displacement=None,
                              roughness=None, duration=scenario.dt, name=f"{scenario.name}_dead_load")
    m = compile_scenario(bridge)
    base = m._deck.coord_index
    q = m._static_q
    return q[base + 1].copy(), q[base + 3].copy()


#: Newton's absolute residual tolerance per newton of the model's force scale (see newton_tolerances)
ABS_TOL_PER_FORCE = 1.0e-13
from .output_grid import STEP_TOL, OutputGrid, SolverWarning, solver_meta  # noqa: E402,F401  (re-exported)


def force_scale(scenario) -> dict:
    """Force scales of a 2D scenario [N]: total weight and largest axial stiffness EA.

    ``weight`` is the weight of every mass of the model (deck, piers, caps, vehicles, point
    masses, taken with g = 9.81 m/s^2 when gravity is off) plus the moving forces; ``stiffness``
    is the largest EA of the deck and the piers, i.e. a stiffness times a length.
    """
    g = scenario.gravity if scenario.gravity > 0 else 9.81
    d = scenario.deck
    m = d.mass_per_length * d.length
    ea = [d.EA]
    for s in d.supports:
        p = s.pier
        if p is not None:
            m += p.mass_per_length * p.height + p.cap_mass
            ea.append(getattr(p, "EA", 0.0) or 0.0)
    m += sum(pl.vehicle.total_mass for pl in scenario.vehicles) + sum(pm.mass for pm in scenario.point_masses)
    w = m * g + sum(f.force for f in scenario.moving_forces)
    return {"weight": float(w), "stiffness": float(max(ea))}


def newton_tolerances(scenario) -> dict:
    """Newton tolerances scaled to the model's forces.

    Exudyn's Newton stops when the residual norm (forces [N] and generalized forces of the ANCF
    slope coordinates) falls below ``relTol`` times the step's initial residual *or* below
    ``absTol`` (``CSolverBase::Newton``, Exudyn 1.13).  A fixed ``absTol = 1e-10 N`` is below the
    round-off of the elastic forces, about eps * EA per element (2.2e-16 * 5.7e9 N ~ 1e-6 N, and
    ~1e-4 N with EA ~ 1e11 N, measured at the unloaded state): when a step starts almost in
    equilibrium (unloaded deck, a vehicle still on the approach road) neither test can be met,
    Newton fails and the adaptive stepping halves the step down to ~1e-7 s.  Here

        absTol = max(solver.newton_abs_tol, ABS_TOL_PER_FORCE * F),  F = max(total weight, max EA),

    i.e. 1e-13 of the force scale, 30-500 times the round-off floor (eps * EA * sqrt(elements),
    the usual floating-point bound of a sum, Higham 2002 "Accuracy and Stability of Numerical
    Algorithms", sec. 4.2) and 1e-13 of a residual that matters.  In loaded steps the relative test
    ends Newton first (their initial residuals exceed absTol / relTol = 1e-7 F), so their results
    do not change.  Returns ``{"abs_tol", "rel_tol", "force_scale", "weight", "stiffness"}``.
    """
    fs = force_scale(scenario)
    F = max(fs["weight"], fs["stiffness"])
    sv = scenario.solver
    return {"abs_tol": float(max(sv.newton_abs_tol, ABS_TOL_PER_FORCE * F)), "rel_tol": float(sv.newton_rel_tol),
            "force_scale": float(F), **fs}


def _static_stage(model: CompiledModel) -> None:
    """Gravity equilibrium of bridge and vehicles at their t = 0 positions."""
    mbs = model._mbs
    n = model.n_coordinates
    if model._contacts is not None:
        model._contacts.place(mbs, 0.0, np.zeros(n + 1))
    if model._forces is not None:
        model._forces.place(mbs, 0.0)
    sc = model.scenario
    forces_on = model._forces is not None and bool(np.any((model._forces.x >= 0.0) & (model._forces.x <= sc.deck.length)))
    loaded = forces_on or (sc.gravity > 0 and (sc.deck_self_weight or sc.vehicles or sc.point_masses
                                               or any(s.pier is not None for s in sc.deck.supports)))
    if not loaded:  # nothing to equilibrate: the reference configuration is the static state
        model._static_q = np.zeros(n)
        return
    model._monitor.update_limits(mbs, stick_all=True)  # friction bearings hold during the gravity stage
    try:
        ok = exu.SolveStatic(mbs, model._settings)
    except Exception as e:  # Exudyn raises SolverError when Newton fails
        ok, why = False, str(e).splitlines()[0]
    else:
        why = ""
    if ok is False:
        tol = model._tolerances or {}
        raise SolveError(f"scenario {sc.name!r}: static gravity stage did not converge ({why}; Newton tolerances "
                         f"rel {tol.get('rel_tol', float('nan')):.3g}, abs {tol.get('abs_tol', float('nan')):.3g} N); "
                         "check for a mechanism (a support line free in x everywhere, a vehicle without a "
                         "longitudinal restraint) or extreme stiffness ratios", 0.0)
    q = np.array(mbs.systemData.GetODE2Coordinates())
    if not np.all(np.isfinite(q)):
        raise SolveError("static gravity stage gave non-finite coordinates", 0.0)
    if model._contacts is not None:
        fn, _ = model._contacts.forces(_ext(q), np.zeros(n + 1))
        bad = np.flatnonzero(fn <= 0)
        if len(bad):
            c = bad[0]
            raise SolveError(f"{model._contacts.names[c]} carries no load in the static stage "
                             f"(contact force {fn[c]:.3g} N)", 0.0)
    # friction limits mu N are set by the first PreStep (the static multipliers have the opposite sign)
    mbs.systemData.SetODE2Coordinates(q.tolist(), configuration=exu.ConfigurationType.Initial)
    v0 = np.zeros(n)
    ltg = mbs.systemData.GetNodeLTGODE2
    for bv in model._vehicles:
        _, vf = bv.placement.front_axle_x(np.array([0.0]), model.scenario.deck.length)
        nodes = [bv.body_node] + [a.wheel_node for a in bv.axles if a.wheel_node >= 0]
        for nd in nodes:
            v0[ltg(nd)[0]] = vf[0]
    mbs.systemData.SetODE2Coordinates_t(v0.tolist(), configuration=exu.ConfigurationType.Initial)
    ae = mbs.systemData.GetAECoordinates()
    mbs.systemData.SetAECoordinates(ae, configuration=exu.ConfigurationType.Initial)
    model._static_q = q


def _ground_drivers(scenario, sub: BuiltSubstructure, mbs):
    """Drive every moving ground node; returns the drivers (each with ``pre_step(mbs, t)`` and
    ``post_step(mbs, t)``) and the peak start-up correction [m/s²] per ground channel (``ground/<key>/a<x|y>``).

    A record excitation becomes a table of the displacement whose generalized-α acceleration is
    the record at every step (:func:`vbi_exudyn.engine.ground_motion.consistent_history`), set
    by one PreStep call for all ground nodes. A user-given ``ground_displacement``
    callable stays a Python PreStep driver of u(t).
    """
    from .ground_motion import DriveComponent, ground_driver, ground_nodes
    from .substructure import ground_keys

    drivers, corrections = [], {}
    if scenario.ground_displacement is not None:
        fx, fy = scenario.ground_displacement

        def u(t, fx=fx, fy=fy):
            tt = np.array([t])
            return (float(np.asarray(fx(tt))[0]) if fx is not None else 0.0,
                    float(np.asarray(fy(tt))[0]) if fy is not None else 0.0)

        class _Callable:
            def pre_step(self, mbs_, t):
                # Exudyn calls PreStep with the step's end time: prescribe the ground there
                for g in sub.grounds.values():
                    ux, uy = u(t)
                    mbs_.SetObjectParameter(g.drive_x, "offset", ux)
                    mbs_.SetObjectParameter(g.drive_y, "offset", uy)

            def post_step(self, mbs_, t):
                pass

        drivers.append(_Callable())
    elif scenario.excitation is not None:
        ex = scenario.excitation
        comps = []
        for k, grp, shift in ground_nodes(ground_keys(scenario.deck, ex), [s.ground for s in scenario.deck.supports],
                                          scenario.deck.support_positions, ex):
            g = sub.grounds[k]
            comps += [DriveComponent(g.drive_x, f"ground/{k}/ax", ((1.0, grp.longitudinal),), shift),
                      DriveComponent(g.drive_y, f"ground/{k}/ay", ((1.0, grp.vertical),), shift)]
        drv, corrections = ground_driver(comps, h=scenario.dt, n_steps=scenario.n_steps, t_hold=scenario.duration,
                                         spectral_radius=scenario.solver.spectral_radius)
        if drv is not None:
            drivers.append(drv)
    return drivers, corrections


def _bearing_channels(rec: Recorder, sub: BuiltSubstructure, mon) -> None:
    """Normal and shear force, unseating flag, dissipated energy (and rubber shear strain) of every bearing.

    Linear in the state and multipliers except for stoppers, friction, the hysteretic (LRB / HDR)
    laws and the unseating latch: those are derived from the recorded histories after the run,
    friction from the committed slip and the slip limit of each step, the LRB / HDR bearings from
    their committed force and work (the only per-step Python values).

    ``bearing/<name>/dissipated_energy`` [J] is the work of the bearing's own force (stoppers
    excluded: they are elastic) minus what it stores: 1/2 k u^2 for a spring, V^2 / (2 k_stick)
    for friction, F^2 / (2 K_1) for a hysteretic law (whose work is its committed trapezoidal
    sum); the others integrate F du over the recorded samples (trapezoidal rule).
    ``bearing/<name>/shear_strain`` = |u| / t_r for bearings with a rubber thickness.
    """
    fr = {k: j for j, k in enumerate(mon.friction)}
    hy = {k: j for j, k in enumerate(mon.hysteretic)}
    names = [b.name for b in sub.bearings]
    for k, b in enumerate(sub.bearings):
        key = f"bearing/{b.name}"
        iy, ix = [mon.iy_d[k], mon.iy_s[k]], [mon.ix_d[k], mon.ix_s[k]]
        if mon.v_con[k]:
            rec.linear(f"{key}/normal_force", "N", "ae", [mon.v_ae[k]], [-1.0])
        else:
            rec.linear_terms(f"{key}/normal_force", "N", [("q", iy, [-mon.ky[k], mon.ky[k]]),
                                                          ("v", iy, [-mon.cy[k], mon.cy[k]])])
        if mon.h_con[k]:
            rec.linear(f"_{key}/shear_linear", "N", "ae", [mon.h_ae[k]], [1.0])
        elif k not in fr and k not in hy:
            rec.linear_terms(f"_{key}/shear_linear", "N", [("q", ix, [mon.kx[k], -mon.kx[k]]),
                                                           ("v", ix, [mon.cx[k], -mon.cx[k]])])
    if mon.friction:
        rec.computed([f"_bearing/{sub.bearings[k].name}/slip" for k in mon.friction]
                     + [f"_bearing/{sub.bearings[k].name}/limit" for k in mon.friction], ["m"] * len(fr) + ["N"] * len(fr),
                     lambda q, v, a: mon.slip + mon.limit)
    if mon.hysteretic:
        rec.computed([f"_bearing/{names[k]}/law_force" for k in mon.hysteretic]
                     + [f"_bearing/{names[k]}/law_work" for k in mon.hysteretic], ["N"] * len(hy) + ["J"] * len(hy),
                     lambda q, v, a: mon.hysteretic_state().ravel())
    rubber = [k for k, b in enumerate(sub.bearings) if b.spec.rubber_thickness is not None]

    def derived(ch):
        u = np.stack([ch[f"bearing/{nm}/ux_rel"] for nm in names], axis=1)  # (time, bearing)
        f_lin = np.stack([ch[f"_bearing/{nm}/law_force"] if k in hy else
                          (ch[f"_bearing/{nm}/shear_linear"] if k not in fr else np.zeros(len(u)))
                          for k, nm in enumerate(names)], axis=1)
        slip = np.stack([ch[f"_bearing/{names[k]}/slip"] for k in mon.friction], axis=1) if fr else None
        lim = np.stack([ch[f"_bearing/{names[k]}/limit"] for k in mon.friction], axis=1) if fr else None
        shear = mon.shear_from(u, f_lin, slip, lim)
        flag = np.maximum.accumulate(np.abs(u) > mon.seat, axis=0) if len(u) else np.zeros_like(u, dtype=bool)
        if len(u):
            mon.unseated[:] |= flag[-1]
        # dissipated energy: own force (without the elastic stopper) work minus stored energy
        own = shear - np.sign(u) * mon.k_stop * np.maximum(np.abs(u) - mon.gap, 0.0)
        work = trapezoidal_work(u, own)
        stored = 0.5 * mon.kx * u**2
        for k, j in fr.items():
            stored[:, k] = own[:, k] ** 2 / (2.0 * mon.k_stick[j])
        for k, j in hy.items():
            law = sub.bearings[k].spec.law
            k_u = float(law.unloading_stiffness({"theta": np.zeros(1)})[0])
            work[:, k] = ch[f"_bearing/{names[k]}/law_work"]
            stored[:, k] = own[:, k] ** 2 / (2.0 * k_u)
        diss = work - stored
        gamma = {k: np.abs(u[:, k]) / sub.bearings[k].spec.rubber_thickness for k in rubber}
        mon.histories = {"u": u, "dissipated": diss, "unseated": flag, "gamma": gamma}
        return (list(shear.T) + list(flag.T.astype(float)) + list(diss.T) + [gamma[k] for k in rubber])

    rec.derived([f"bearing/{nm}/shear_force" for nm in names] + [f"bearing/{nm}/unseated" for nm in names]
                + [f"bearing/{nm}/dissipated_energy" for nm in names]
                + [f"bearing/{names[k]}/shear_strain" for k in rubber],
                ["N"] * len(names) + ["1"] * len(names) + ["J"] * len(names) + ["1"] * len(rubber), derived)


def _bearing_meta(sub: BuiltSubstructure, mon, t_arr) -> dict:
    """``Results.meta["bearings"][name]`` (:func:`.result_meta.bearing_meta`, shared with 3D)."""
    h = getattr(mon, "histories", None)
    if h is None:
        return {}
    return bearing_meta(t_arr, [b.name for b in sub.bearings], h["u"], h["dissipated"], h["unseated"], mon.unseated,
                        mon.time_unseated, h["gamma"], {k: b.spec.shear_strain_capacity for k, b in enumerate(sub.bearings)})


def _make_recorder(mbs, scenario, deck: BuiltDeck, sub: BuiltSubstructure, monitor, vehicles, contacts, n) -> Recorder:
    rec = Recorder(n + 1, mbs.systemData.AEsize() + 1)
    ltg = mbs.systemData.GetNodeLTGODE2

    def gidx(node, c):
        g = list(ltg(node))
        return g[c] if g else n  # n: the appended zero of a fixed ground node

    for b in sub.bearings:
        key = f"bearing/{b.name}"
        rec.linear(f"{key}/ux_rel", "m", "q", [gidx(b.deck_node, 0), gidx(b.support_node, 0)], [1.0, -1.0])
        rec.linear(f"{key}/uy_rel", "m", "q", [gidx(b.deck_node, 1), gidx(b.support_node, 1)], [1.0, -1.0])
    if sub.bearings:
        _bearing_channels(rec, sub, monitor)
    for p in sub.piers:
        key = f"pier/{p.name}/top"
        gx = gidx(p.ground.node, 0)
        tx = gidx(p.top_node, 0)
        rec.linear(f"{key}/ux", "m", "q", [tx], [1.0])
        rec.linear(f"{key}/ux_rel", "m", "q", [tx, gx], [1.0, -1.0])
        rec.linear(f"{key}/ax", "m/s2", "a", [tx], [1.0])
        rec.linear(f"{key}/uy", "m", "q", [gidx(p.top_node, 1)], [1.0])
    for k, g in sub.grounds.items():
        if g.drive_x >= 0:
            rec.linear(f"ground/{k}/ux", "m", "q", [gidx(g.node, 0)], [1.0])
            rec.linear(f"ground/{k}/uy", "m", "q", [gidx(g.node, 1)], [1.0])
            rec.linear(f"ground/{k}/ax", "m/s2", "a", [gidx(g.node, 0)], [1.0])
            rec.linear(f"ground/{k}/ay", "m/s2", "a", [gidx(g.node, 1)], [1.0])
    pts = scenario.outputs.deck_points
    if pts is None:
        xs = scenario.deck.support_positions
        pts = tuple(0.5 * (xs[i] + xs[i + 1]) for i in range(len(xs) - 1))
    base = deck.coord_index
    g0 = sub.support_ground[0]
    g0x, g0y = (list(mbs.systemData.GetNodeLTGODE2(g0.node))[:2] if g0.drive_x >= 0 else (None, None))
    for x in pts:
        e, xi = deck.locate(np.array([x]))
        S, _ = deck.hermite(e, xi)
        b0, b1 = base[e[0]], base[e[0] + 1]
        iy = (b0 + 1, b0 + 3, b1 + 1, b1 + 3)
        ix = (b0 + 0, b0 + 2, b1 + 0, b1 + 2)
        key = f"deck/x={_fmt_x(x)}"
        rec.linear(f"{key}/ux", "m", "q", ix, S[0])
        rec.linear(f"{key}/uy", "m", "q", iy, S[0])
        rec.linear(f"{key}/ay", "m/s2", "a", iy, S[0])
        rec.linear(f"{key}/ax", "m/s2", "a", ix, S[0])
        if g0x is not None:  # relative to the ground under the first support
            rec.linear(f"{key}/ux_rel", "m", "q", list(ix) + [g0x], list(S[0]) + [-1.0])
            rec.linear(f"{key}/uy_rel", "m", "q", list(iy) + [g0y], list(S[0]) + [-1.0])
    ltg = mbs.systemData.GetNodeLTGODE2
    for bv in vehicles:
        g = ltg(bv.body_node)
        key = f"vehicle/{bv.name}/body"
        rec.linear(f"{key}/uy", "m", "q", [g[1]], [1.0])
        rec.linear(f"{key}/ay", "m/s2", "a", [g[1]], [1.0])
        rec.linear(f"{key}/ax", "m/s2", "a", [g[0]], [1.0])
        x0 = mbs.GetNodeParameter(bv.body_node, "referenceCoordinates")[0]
        rec.linear(f"{key}/x", "m", "q", [g[0]], [1.0], constant=float(x0))
        if bv.rigid:
            rec.linear(f"{key}/pitch", "rad", "q", [g[2]], [1.0])
            rec.linear(f"{key}/pitch_acc", "rad/s2", "a", [g[2]], [1.0])
        for ia, ba in enumerate(bv.axles):
            if ba.wheel_node >= 0:
                gw = ltg(ba.wheel_node)
                rec.linear(f"vehicle/{bv.name}/axle{ia + 1}/wheel_uy", "m", "q", [gw[1]], [1.0])
                rec.linear(f"vehicle/{bv.name}/axle{ia + 1}/wheel_ay", "m/s2", "a", [gw[1]], [1.0])
    if contacts is not None:
        cs = contacts

        def contact_channels(q, v, a):
            fn = cs._fn_last  # computed by PostNewton on this converged state
            if fn is None:
                fn, _ = cs.forces(q, _ext(mbs.systemData.GetODE2Coordinates_t()))
            fn = np.where(cs.in_contact, np.maximum(fn, 0.0), 0.0)  # unilateral: the active set leaves at most
            # a tension of TENSION_TOL * k in contact; the reported force is the compressive part
            return np.concatenate([fn, (~cs.in_contact).astype(float), cs.x])

        names = ([f"{nm}/contact_force" for nm in cs.names] + [f"{nm}/lift_off" for nm in cs.names]
                 + [f"{nm}/x" for nm in cs.names])
        units = ["N"] * cs.n + ["1"] * cs.n + ["m"] * cs.n
        rec.computed(names, units, contact_channels)
    return rec


def _run(model: CompiledModel, progress=None) -> Results:
    sc = model.scenario
    mbs = model._mbs
    n = model.n_coordinates
    rec = model._recorder
    hooks = model._hooks
    every = sc.outputs.every
    rec.start(sc.n_steps // every + 2)
    solver = exu.MainSolverImplicitSecondOrder()
    cs = model._contacts
    state = {"step": 0, "nonfinite": None}
    sdata = mbs.systemData
    drivers, ground_corrections = _ground_drivers(sc, model._sub, mbs)
    for d in drivers:
        hooks.pre_step.append(d.pre_step)
        hooks.post_step.append(d.post_step)
    mon = model._monitor
    if mon.friction:
        # slip limit mu N(t) from the last converged normal force; commit the slip once per step
        hooks.pre_step.append(lambda mbs_, t: mon.update_limits(mbs_))
        hooks.post_step.append(lambda mbs_, t: mon.commit(hooks.q_ext(mbs_)))
    if np.isfinite(mon.seat).any():
        hooks.post_step.append(mon.seat_check(hooks))  # stops the run when a bearing leaves its seat
    if model._forces is not None:
        hooks.pre_step.append(lambda mbs_, t: model._forces.place(mbs_, t))
    if model._rolling is not None:  # issue 13 wiring: drivers and brakes before the contact placement
        from .rolling import install as _install_rolling
        _install_rolling(model._rolling, hooks, sdata)
    if cs is not None:
        def place(mbs_, t):
            cs.place(mbs_, t, hooks.q_ext(mbs_))  # t = end of the step

        hooks.pre_step.append(place)
        if cs.unilateral or np.any(np.isfinite(cs.mu_x)):
            def active_set(mbs_, t):
                return cs.post_newton(mbs_, hooks.q_ext(mbs_), _ext(sdata.GetODE2Coordinates_t()))

            hooks.post_newton.append(active_set)
            hooks.post_step.append(lambda mbs_, t: cs.commit(t))

    need_v, need_a, need_ae = rec.needs("v"), rec.needs("a"), rec.needs("ae")
    has_computed = bool(rec._funcs)

    # output grid: every `every`-th step of the requested uniform steps (Exudyn's step is duration / n_steps);
    # after a step reduction the grid times are interpolated (see engine/output_grid.py)
    h_grid = sc.duration / sc.n_steps
    grid = OutputGrid(h_grid, every)

    def gather(mbs_):
        st = {"q": hooks.q(mbs_)}  # the gather never reads the appended zero
        if need_v:
            st["v"] = sdata.GetODE2Coordinates_t()
        if need_a:
            st["a"] = sdata.GetODE2Coordinates_tt()
        if need_ae:
            st["ae"] = sdata.GetAECoordinates()
        return st

    def record(mbs_, t):
        state["step"] += 1

        def emit(t_rec, states):  # computed channels: this step's state
            rec.record_states(t_rec, states, hooks.q_ext(mbs_) if has_computed else None, None, None)

        # the last step before a stop is always recorded
        grid.step(t, lambda: gather(mbs_), emit, stopping=hooks.stop_reason is not None)

    energy = None
    if sc.outputs.energy:  # opt-in energy balance, after every committing hook
        from .energy import EnergyAccount
        energy = EnergyAccount(model)
        hooks.post_step.append(energy.post_step)
    hooks.post_step.append(record)
    if callable(progress):
        hooks.post_step.append(lambda mbs_, t: progress(t))
    hooks.install(mbs)
    t0 = _time.perf_counter()
    err = None
    try:
        ok = solver.SolveSystem(mbs, model._settings)
    except Exception as e:  # Exudyn raises on Newton failure below the minimum step size
        ok, err = False, e
    wall = _time.perf_counter() - t0
    bad = rec.first_nonfinite()
    if bad is not None:
        state["nonfinite"] = float(rec.time[bad])
    t_arr, ch, units = rec.channels()
    hinge_meta = _hinge_channels(model, t_arr, ch, units)
    meta = {"scenario": sc.name, "wall_time_s": wall, "dt": sc.dt, "n_coordinates": n,
            "newton_iterations": int(solver.it.newtonStepsCount), "jacobian_updates": int(solver.it.newtonJacobiCount),
            "steps": int(state["step"]) - 1,
            "python_callback_s": float(hooks.seconds), "python_callbacks": int(hooks.calls), "contact_switches": int(cs.switches) if cs else 0,
            "tyre_slide_events": int(cs.slide_events) if cs else 0,
            "step_repeats": dict(cs.repeats) if cs else {},
            "hinges": hinge_meta, "piers": _pier_meta(model, t_arr, ch, hinge_meta),
            **({"damping": dict(model._damping.info), "modal_damping": dict(model._modal_damping)}
               if model._damping is not None else {}),
            "ground_start_correction": ground_corrections,
            "unseated_bearings": [b.name for b, u in zip(model._sub.bearings, model._monitor.unseated) if u],
            "bearings": _bearing_meta(model._sub, model._monitor, t_arr)}
    meta["solver"] = _solver_meta(model, grid, h_grid)
    meta["camber"] = dict(model._camber or {})
    if model._rolling is not None:  # issue 13 wiring
        from .rolling import meta as _rolling_meta
        meta["rolling"] = _rolling_meta(model._rolling)
    if energy is not None:
        energy.add_channels(t_arr, ch, units, meta, sc.dt)
    t_end = float(t_arr[-1]) if len(t_arr) else 0.0
    finished = ok is not False and err is None and t_end >= sc.duration - 0.5 * sc.dt and state["nonfinite"] is None
    stopped = hooks.stop_reason is not None and err is None and state["nonfinite"] is None
    if stopped:
        # the model left its range (a bearing off its seat): partial results, flagged, no exception
        meta["stopped"], meta["stopped_time"] = hooks.stop_reason, hooks.stop_time
        finished = False
    res = Results(time=t_arr, channels=ch, units=units, meta=meta, complete=finished)
    from ..validity import attach as _attach_validity

    _attach_validity(res, pier_heights={p.name: float(p.spec.height) for p in model._sub.piers},
                     seat_lengths={b.name: b.spec.seat_length for b in model._sub.bearings})
    if not finished and not stopped:
        # why: Exudyn's solver state after the failed step, mapped to the model's named items
        from .failure import diagnose

        fail = diagnose(solver, _row_labels(model), time_reached=t_end, duration=sc.duration, error=err,
                        nonfinite_time=state["nonfinite"], nonfinite_inputs=_nonfinite_inputs(model),
                        abs_tol=float(model._settings.timeIntegration.newton.absoluteTolerance))
        meta["solver"]["failure"] = fail
        # the partial results travel with the exception (SolveError.partial_results, complete=False)
        raise SolveError(f"scenario {sc.name!r}: the solver stopped at t = {t_end:.6g} s of {sc.duration:g} s: "
                         f"{fail['message']}", t_end, partial_results=res)
    return res


def _row_labels(model: CompiledModel) -> list:
    """Name of the model item of every row of Exudyn's system (see :func:`.failure.row_labels`)."""
    from .failure import row_labels

    mbs = model._mbs
    nodes, coords, objects = {}, {}, {}
    for k, nd in enumerate(model._deck.nodes):
        nodes[nd] = f"deck node at x = {_fmt_x(float(model._deck.x_nodes[k]))} m"
    for bv in model._vehicles:
        nodes[bv.body_node] = f"vehicle {bv.name} body"
        if bv.rigid:
            coords[bv.body_node] = ("x", "y", "pitch")
        for ia, a in enumerate(bv.axles):
            if a.wheel_node >= 0:
                nodes[a.wheel_node] = f"vehicle {bv.name} axle{ia + 1} wheel"
    sub = model._sub
    for key, g in list(sub.grounds.items()) + [("fixed", sub.fixed)]:
        nodes.setdefault(g.node, f"ground {key}")
        for o, c in ((g.drive_x, "x"), (g.drive_y, "y")):
            if o >= 0:
                objects[o] = f"ground {key} driver {c}"
    for p in sub.piers:
        for nd in list(p.nodes) + [p.base_node]:
            nodes.setdefault(nd, f"pier {p.name}")
        nodes[p.top_node] = f"pier {p.name} top"
    for b in sub.bearings:
        for o, role in ((b.vertical, "vertical"), (b.horizontal, "horizontal"), (b.stopper, "stopper")):
            if o is not None and o >= 0:
                objects[int(o)] = f"bearing {b.name} {role}"
    return row_labels(mbs, nodes, objects, coords)


def _nonfinite_inputs(model: CompiledModel) -> list:
    """Labels of prescribed inputs (ground drivers) whose current value is not finite."""
    out = []
    sub = model._sub
    for key, g in sub.grounds.items():
        for o, c in ((g.drive_x, "x"), (g.drive_y, "y")):
            if o < 0:
                continue
            try:
                v = float(model._mbs.GetObjectParameter(o, "offset"))
            except Exception:  # noqa: BLE001 - a table-driven driver has no scalar offset
                continue
            if not np.isfinite(v):
                out.append(f"ground {key} driver {c} (prescribed ground displacement {v})")
    return out


def _solver_meta(model, grid: OutputGrid, h_grid: float) -> dict:
    """Newton tolerances and step reductions of the run; warns (SolverWarning) on any reduction."""
    return solver_meta(grid, model.scenario.name, model._tolerances, stacklevel=3)


def _hinge_channels(model, t_arr, ch, units) -> dict:
    """Hinge histories (committed once per converged step) on the recorder's time grid."""
    hs = model._sub.hinges
    if hs is None or len(t_arr) == 0:
        return {}
    th = np.asarray(hs.time)
    idx = np.clip(np.searchsorted(th, t_arr - 1e-9 * model.scenario.dt), 0, len(th) - 1)
    meta = {}
    for p in model._sub.piers:
        if p.name not in hs.names:
            continue
        sg = p.rotation_sign
        key = f"pier/{p.name}/hinge"
        for q, unit, f in (("rotation", "rad", hs.rotation), ("moment", "N m", hs.moment),
                           ("plastic_rotation", "rad", hs.plastic_rotation)):
            ch[f"{key}/{q}"] = sg * np.asarray(f(p.name))[idx]
            units[f"{key}/{q}"] = unit
        ch[f"{key}/dissipated_energy"] = np.asarray(hs.dissipated_energy(p.name))[idx]
        units[f"{key}/dissipated_energy"] = "J"
        # rotation ductility = max |theta| / theta_y of the law ("ductility" is its old alias);
        # residual_rotation = committed plastic rotation at the end (not the last total rotation)
        meta[p.name] = hinge_summary(hs.rotation_ductility(p.name), sg * hs.residual_rotation(p.name),
                                     float(p.spec.hinge.theta_y) if hasattr(p.spec.hinge, "theta_y") else None,
                                     np.asarray(hs.dissipated_energy(p.name))[-1])
    return meta


def _pier_meta(model, t_arr, ch, hinge_meta) -> dict:
    """``meta["piers"]`` (:func:`.result_meta.pier_meta`, shared with 3D)."""
    return pier_meta(t_arr, ch, [(p.name, p.spec.height, getattr(p.spec, "capacity", None)) for p in model._sub.piers],
                     hinge_meta)


def simulate(scenario: Scenario) -> Results:
    """Compile ``scenario`` into a fresh system and run it (planar or spatial)."""
    return compile_scenario(scenario).run()
