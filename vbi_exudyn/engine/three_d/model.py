"""Compile a spatial Scenario (``DeckSpec(space='spatial')``) into a fresh Exudyn system and run it
(reached through :func:`vbi_exudyn.engine.model.compile_scenario`, which dispatches on ``scenario.space``)."""
from __future__ import annotations

import time as _time
from dataclasses import dataclass, field
from typing import Dict, List, Optional

import numpy as np

from .._exu import eii, exu, new_system, simulation_settings
from ..hooks import StepHooks
from ..output_grid import OutputGrid, solver_meta
from ..recorder import Recorder
from ..result_meta import bearing_meta, pier_meta, trapezoidal_work
from ...errors import SolveError, SpecError
from ...results import Results
from ...specs.scenario import Scenario
from ..model import Modes
from . import modal
from .contact import ContactSet3D
from .deck import (RYZ, RZY, BuiltDeck3D, CoreSupports, Ground3D, build_core_supports, build_deck_3d, build_grounds_3d,
                   ground_keys_3d)
from .vehicles import BuiltVehicle3D, build_vehicle_3d

_FORCE = exu.OutputVariableType.Force


#: [N] Newton absolute tolerance floor: the stiff wheel links (k ~ 1e7-1e8 N/m) evaluated at
#: positions of 10-100 m carry ~1e-7 N of round-off, so 1e-10 N stagnated the first steps of a
#: vehicle on the approach road (measured: 25 iterations at relative error 3e-3, step halvings)
MIN_ABS_TOL = 1.0e-6


def newton_abs_tol_3d(scenario: Scenario) -> float:
    """Newton's absolute tolerance [N] of a 3D run, scaled to the model's forces as in 2D
    (:func:`vbi_exudyn.engine.model.newton_tolerances`): ``max(solver.newton_abs_tol, MIN_ABS_TOL,
    ABS_TOL_PER_FORCE * F)`` with F = max(deck EA, weight of deck and vehicles, g = 9.81 m/s^2 when
    gravity is off).  A fixed 1e-6 N lies below the round-off of the axial forces of an unloaded
    deck (eps * EA ~ 2e-5 N with EA = 1e11 N): Newton stagnated and the adaptive stepping halved
    the steps (measured: 21 reductions in 200 steps on a deck without self weight under a
    three-component burst, none with this tolerance)."""
    from ..model import ABS_TOL_PER_FORCE

    d = scenario.deck
    g = scenario.gravity if scenario.gravity > 0 else 9.81
    weight = (d.mass_per_length * d.length + sum(p.vehicle.total_mass for p in scenario.vehicles)) * g
    F = max(float(d.EA), float(weight))
    return float(max(scenario.solver.newton_abs_tol, MIN_ABS_TOL, ABS_TOL_PER_FORCE * F))


def _fmt_x(x: float) -> str:
    return f"{x:g}"


@dataclass
class CompiledSpatialModel:
    """A built 3D Exudyn system for one scenario; run it once with :meth:`run`."""

    scenario: Scenario
    _sc: object = field(repr=False)
    _mbs: object = field(repr=False)
    _deck: BuiltDeck3D = field(repr=False)
    _grounds: Dict[str, Ground3D] = field(repr=False)
    _supports: Optional[CoreSupports] = field(repr=False)
    _sub: object = field(repr=False)
    _vehicles: List[BuiltVehicle3D] = field(repr=False)
    _contacts: Optional[ContactSet3D] = field(repr=False)
    _hooks: StepHooks = field(repr=False)
    _recorder: Recorder = field(repr=False)
    _settings: object = field(repr=False)
    n_coordinates: int = 0
    static_wheel_loads: dict = field(default_factory=dict)
    _static_q: np.ndarray = None
    _ran: bool = False
    _bearing_histories: Optional[dict] = field(default=None, repr=False)

    @property
    def channel_names(self) -> List[str]:
        return list(self._recorder.names)

    def modes(self, n: int = 10) -> Modes:
        """Lowest ``n`` modes about the static state, as the 2D :class:`~vbi_exudyn.engine.model.Modes`:
        ``frequencies`` [Hz], ``kinds`` (the largest share), ``shares`` (fractions of the squared mode
        vector in deck vertical / lateral / torsion / axial coordinates and in the vehicles, one dict
        per mode) and ``vectors`` (n_coordinates, n)."""
        f, V = modal.modes(self._mbs, self._settings, n)
        base = self._deck.coord_index
        groups = {"deck_vertical": base + 1, "deck_lateral": base + 2, "deck_axial": base + 0,
                  "deck_torsion": np.concatenate([base + RYZ, base + RZY])}
        ltg = self._mbs.systemData.GetNodeLTGODE2
        veh = [i for bv in self._vehicles for nd in [bv.body_node] + bv.wheel_nodes for i in ltg(nd)]
        groups["vehicle"] = np.array(veh, dtype=int)
        kinds, shares = [], []
        for i in range(len(f)):
            v = V[:, i] ** 2
            tot = {k: float(v[idx].sum()) if len(idx) else 0.0 for k, idx in groups.items()}
            s = sum(tot.values()) or 1.0
            sh = {k: val / s for k, val in tot.items()}
            kinds.append(max(sh, key=sh.get))
            shares.append(sh)
        return Modes(frequencies=np.asarray(f, dtype=float), kinds=tuple(kinds), shares=tuple(shares),
                     vectors=np.asarray(V, dtype=float))

    def run(self, *, progress=None) -> Results:
        """Integrate; ``progress``: optional callable ``progress(t)`` after every converged step."""
        if self._ran:
            raise RuntimeError("a CompiledSpatialModel runs once; compile the scenario again for a new run")
        self._ran = True
        return _run(self, progress=progress)


#: Scenario features the spatial model does not build yet: (field, is it given?)
_PLANAR_ONLY = (("moving_forces", lambda sc: bool(sc.moving_forces)), ("point_masses", lambda sc: bool(sc.point_masses)),
                ("ground_displacement", lambda sc: sc.ground_displacement is not None),
                ("damping", lambda sc: sc.damping is not None))


def compile_spatial(scenario: Scenario) -> CompiledSpatialModel:
    """Build a fresh Exudyn system for the spatial ``scenario`` and solve the static gravity stage."""
    if not isinstance(scenario, Scenario) or scenario.space != "spatial":
        raise SpecError("scenario", scenario, "must be a Scenario with a spatial deck")
    for f, given in _PLANAR_ONLY:
        if given(scenario):
            value = scenario
            for part in f.split("."):
                value = getattr(value, part)
            raise SpecError(f"scenario.{f}", value, "is not built in a spatial model yet (planar only)")
    sc, mbs = new_system()
    hooks = StepHooks()
    d = scenario.deck
    fixed = int(mbs.AddNode(eii.NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0], visualization=eii.VNodePointGround(show=False))))
    deck = build_deck_3d(mbs, d, gravity=scenario.gravity, self_weight=scenario.deck_self_weight)
    keys = ground_keys_3d(scenario)  # ground node of every support line (one per line under wave passage)
    grounds = build_grounds_3d(mbs, scenario, fixed_node=fixed)
    sub = None
    supports = None
    if d.has_substructure:
        from .integration import build_substructure_for
        sub = build_substructure_for(mbs, scenario, deck, grounds, hooks)
    else:
        supports = build_core_supports(mbs, d, deck, grounds, fixed, keys)
    L = d.length
    vehicles = []
    for p in scenario.vehicles:
        xf, vf = p.front_axle_x(np.array([0.0]), L)
        vehicles.append(build_vehicle_3d(mbs, p, z_lane=d.lane(p.lane).offset_z, x_front0=float(xf[0]), vx0=float(vf[0]),
                                         gravity=scenario.gravity))
    contacts = None
    if vehicles:
        first, last = keys[0], keys[-1]
        contacts = ContactSet3D(mbs, deck=deck, approach=grounds[first], exit_=grounds[last], vehicles=vehicles,
                                deck_length=L, duration=scenario.duration, dt=scenario.dt,
                                unilateral=scenario.contact == "unilateral", iterate_slip=scenario.iterate_tyre_slip,
                                roughness=scenario.roughness)
    mbs.Assemble()
    n = mbs.systemData.ODE2Size()
    if contacts is not None:
        contacts.finalize(mbs, n)
    deck.coord_index = np.array([mbs.systemData.GetNodeLTGODE2(nd)[0] for nd in deck.nodes], dtype=int)
    if sub is not None:
        sub.bind(mbs)
    sv = scenario.solver
    settings = simulation_settings(end_time=scenario.duration, n_steps=scenario.n_steps,
                                   spectral_radius=sv.spectral_radius, rel_tol=sv.newton_rel_tol,
                                   abs_tol=newton_abs_tol_3d(scenario), max_discontinuous_iterations=sv.max_discontinuous_iterations)
    # the run starts from the static equilibrium (zero accelerations); computing them would need the
    # singular mass matrix of the massless cross-section coordinates (Exudyn warns and uses zero)
    settings.timeIntegration.generalizedAlpha.computeInitialAccelerations = False
    model = CompiledSpatialModel(scenario=scenario, _sc=sc, _mbs=mbs, _deck=deck, _grounds=grounds, _supports=supports,
                            _sub=sub, _vehicles=vehicles, _contacts=contacts, _hooks=hooks, _recorder=None,
                            _settings=settings, n_coordinates=n)
    _static_stage(model)
    model._recorder = _make_recorder(model)
    return model


def _static_stage(model: CompiledSpatialModel) -> None:
    mbs = model._mbs
    n = model.n_coordinates
    sc = model.scenario
    cs = model._contacts
    if cs is not None:
        cs.place(mbs, 0.0)
    if sc.gravity > 0 and (sc.deck_self_weight or sc.vehicles or model._sub is not None):
        try:
            ok = exu.SolveStatic(mbs, model._settings)
            why = ""
        except Exception as e:  # Exudyn raises SolverError when Newton fails
            ok, why = False, str(e).splitlines()[0]
        if ok is False:
            raise SolveError(f"scenario {sc.name!r}: static gravity stage did not converge ({why})", 0.0)
    q = np.array(mbs.systemData.GetODE2Coordinates())
    if not np.all(np.isfinite(q)):
        raise SolveError("static gravity stage gave non-finite coordinates", 0.0)
    if model._sub is not None:
        model._sub.after_static(mbs)
    if cs is not None:
        N = cs.normal_forces(mbs)
        for c in np.flatnonzero(N <= 0):
            raise SolveError(f"{cs.names[c]} carries no load in the static stage (contact force {N[c]:.3g} N)", 0.0)
        for c, nm in enumerate(cs.names):
            _, veh, wheel = nm.split("/")
            model.static_wheel_loads.setdefault(veh, {})[wheel] = float(N[c])
    mbs.systemData.SetODE2Coordinates(q.tolist(), configuration=exu.ConfigurationType.Initial)
    v0 = np.zeros(n)
    ltg = mbs.systemData.GetNodeLTGODE2
    for bv in model._vehicles:
        _, vf = bv.placement.front_axle_x(np.array([0.0]), sc.deck.length)
        for nd in [bv.body_node] + bv.wheel_nodes:
            v0[ltg(nd)[0]] = vf[0]
    mbs.systemData.SetODE2Coordinates_t(v0.tolist(), configuration=exu.ConfigurationType.Initial)
    ae = mbs.systemData.GetAECoordinates()
    mbs.systemData.SetAECoordinates(ae, configuration=exu.ConfigurationType.Initial)
    model._static_q = q


def _ground_drivers(model: CompiledSpatialModel):
    """The ground driver of the moving ground nodes (the planar engine's
    :class:`~vbi_exudyn.engine.ground_motion.GroundDriver`, 3 components per node) and the peak
    start-up correction [m/s²] per ground channel (``ground/<key>/a<x|y|z>``).

    Every component is the record combination of :class:`~vbi_exudyn.specs.excitation.GroundExcitation`
    (incidence θ: u_x = H1 cos θ - H2 sin θ, u_y = V, u_z = H1 sin θ + H2 cos θ), driven so that its
    generalized-α acceleration is the record at every step; each line starts at its group delay
    plus x / ``wave_speed`` under wave passage (as planar).
    """
    import math

    from ..ground_motion import DriveComponent, ground_driver, ground_nodes

    sc = model.scenario
    ex = sc.excitation
    if ex is None:
        return None, {}
    comps = []
    for k, grp, shift in ground_nodes(ground_keys_3d(sc), sc.ground_groups, sc.deck.support_positions, ex):
        th = math.radians(float(grp.incidence_deg or 0.0))
        c, s = math.cos(th), math.sin(th)
        h1, h2 = grp.longitudinal, grp.transverse
        dx, dy, dz = model._grounds[k].drives
        comps += [DriveComponent(dx, f"ground/{k}/ax", ((c, h1), (-s, h2)), shift),
                  DriveComponent(dy, f"ground/{k}/ay", ((1.0, grp.vertical),), shift),
                  DriveComponent(dz, f"ground/{k}/az", ((s, h1), (c, h2)), shift)]
    return ground_driver(comps, h=sc.dt, n_steps=sc.n_steps, t_hold=sc.duration, spectral_radius=sc.solver.spectral_radius)


def _make_recorder(model: CompiledSpatialModel) -> Recorder:
    mbs = model._mbs
    sc = model.scenario
    n = model.n_coordinates
    rec = Recorder(n + 1)
    ltg = mbs.systemData.GetNodeLTGODE2
    bd = model._deck
    xs = sc.outputs.deck_points
    if xs is None:
        pos = sc.deck.support_positions
        xs = tuple(0.5 * (pos[i] + pos[i + 1]) for i in range(len(pos) - 1))
    nodes, wts = bd.weights(np.array(xs))
    g_first = model._grounds.get(ground_keys_3d(sc)[0]) if sc.ground_groups else None
    g0 = list(ltg(g_first.node)) if g_first is not None and g_first.moving else None
    for x, nd, w in zip(xs, nodes, wts):
        key = f"deck/x={_fmt_x(x)}"
        base = bd.coord_index[nd]
        for c, comp in enumerate("xyz"):
            rec.linear(f"{key}/u{comp}", "m", "q", base + c, w)
            rec.linear(f"{key}/a{comp}", "m/s2", "a", base + c, w)
        if g0 is not None:  # relative to the ground under the first support (as 2D)
            for c, comp in enumerate("xyz"):
                rec.linear(f"{key}/u{comp}_rel", "m", "q", np.append(base + c, g0[c]), np.append(w, -1.0))
        # rotation about x from the two cross-section vectors (small rotations)
        rec.linear(f"{key}/torsion", "rad", "q", np.concatenate([base + RYZ, base + RZY]), np.concatenate([0.5 * w, -0.5 * w]))
    for name, g in model._grounds.items():
        if not g.moving:
            continue
        gi = list(ltg(g.node))
        for c, comp in enumerate("xyz"):
            rec.linear(f"ground/{name}/u{comp}", "m", "q", [gi[c]], [1.0])
            rec.linear(f"ground/{name}/a{comp}", "m/s2", "a", [gi[c]], [1.0])
    if model._supports is not None:
        sup = model._supports
        for i, nm in enumerate(sup.names):
            dn = bd.coord_index[bd.support_nodes[i]]
            g = sup.ground_of_line[i]
            gi = list(ltg(g.node)) if g.moving else [n, n, n]
            for c, comp in enumerate("xyz"):
                rec.linear(f"bearing/{nm}/u{comp}_rel", "m", "q", [dn + c, gi[c]], [1.0, -1.0])
        rows = [(sup.connectors[nm].get(d, -1), sup.constraint[nm].get(d, False)) for nm in sup.names for d in "xyz"]

        def read():
            return np.array([mbs.GetObjectOutput(c, _FORCE) if c >= 0 else 0.0 for c, _ in rows], dtype=float)

        # the recorder is built right after the static stage: keep its forces for the t = 0 record,
        # where the dynamic solver's multipliers are still 0; static multipliers have the opposite
        # sign of the dynamic ones (measured)
        static = np.where([k for _, k in rows], -read(), read())
        first = {"static": True}

        def support_forces(q, v, a):
            # connector force in the bearing convention: the force on the deck is -f
            f = static if first["static"] else read()
            first["static"] = False
            f = f.reshape(-1, 3)
            return np.concatenate([-f[:, 1], f[:, 0], f[:, 2]])

        rec.computed([f"bearing/{nm}/normal_force" for nm in sup.names] + [f"bearing/{nm}/shear_force" for nm in sup.names]
                     + [f"bearing/{nm}/shear_force_z" for nm in sup.names], ["N"] * (3 * len(sup.names)), support_forces)
        _bearing_energy_channels(model, rec, sup.names, _core_bearing_springs(sc.deck))
        seats = np.array([s.seat_length if s.seat_length is not None else np.inf for s in sc.deck.supports])

        def unseated(ch):
            # as the planar bearings: 1 from the first time |ux_rel| passed the seat length (latched)
            u = np.stack([ch[f"bearing/{nm}/ux_rel"] for nm in sup.names], axis=1)
            return list(np.maximum.accumulate(np.abs(u) > seats, axis=0).astype(float).T)

        rec.derived([f"bearing/{nm}/unseated" for nm in sup.names], ["1"] * len(sup.names), unseated)
    if model._sub is not None:
        cu = model._sub.channel_units()
        names = model._sub.channel_names()
        rec.computed(names, [cu[k] for k in names], model._sub.channel_vector)
        if model._sub.bearings:
            _bearing_energy_channels(model, rec, model._sub.bearing_names, model._sub.bearing_springs())
    cs = model._contacts
    for bv in model._vehicles:
        g = list(ltg(bv.body_node))
        key = f"vehicle/{bv.name}/body"
        x_ref = float(mbs.GetNodeParameter(bv.body_node, "referenceCoordinates")[0])
        rec.linear(f"{key}/x", "m", "q", [g[0]], [1.0], constant=x_ref)
        rec.linear(f"{key}/uy", "m", "q", [g[1]], [1.0])
        for c, comp in enumerate("xyz"):
            rec.linear(f"{key}/a{comp}", "m/s2", "a", [g[c]], [1.0])
        rec.linear(f"{key}/roll", "rad", "q", [g[3]], [1.0])
        rec.linear(f"{key}/yaw", "rad", "q", [g[4]], [1.0])
        rec.linear(f"{key}/pitch", "rad", "q", [g[5]], [1.0])
        rec.linear(f"{key}/roll_acc", "rad/s2", "a", [g[3]], [1.0])
        rec.linear(f"{key}/pitch_acc", "rad/s2", "a", [g[5]], [1.0])
        rec.linear(f"{key}/uz", "m", "q", [g[2]], [1.0])  # absolute, as every other displacement channel
        for w in bv.wheels:  # unsprung masses (2D: axle<i>/wheel_uy, wheel_ay)
            if w.contact_node != bv.body_node:
                gw = list(ltg(w.contact_node))
                rec.linear(f"vehicle/{bv.name}/{w.label}/wheel_uy", "m", "q", [gw[1]], [1.0])
                rec.linear(f"vehicle/{bv.name}/{w.label}/wheel_ay", "m/s2", "a", [gw[1]], [1.0])
    if cs is not None:
        veh_rows = [np.flatnonzero(cs.vehicle_index == iv) for iv in range(len(model._vehicles))]
        body_z = [list(ltg(bv.body_node))[2] for bv in model._vehicles]

        def contact_channels(q, v, a):
            N = np.where(cs.in_contact, cs.normal_forces(mbs), 0.0)
            dz = cs.deck_point_z(mbs)
            # body uz relative to the mean lateral displacement of the road under its wheels
            uz_rel = np.array([q[bz] - dz[rows].mean() for bz, rows in zip(body_z, veh_rows)])
            return np.concatenate([N, (~cs.in_contact).astype(float), cs.slip[:, 1], cs.x, cs.contact_z(mbs), uz_rel])

        names = ([f"{nm}/contact_force" for nm in cs.names] + [f"{nm}/lift_off" for nm in cs.names]
                 + [f"{nm}/lateral_slip" for nm in cs.names] + [f"{nm}/x" for nm in cs.names]
                 + [f"{nm}/z" for nm in cs.names] + [f"vehicle/{bv.name}/body/uz_rel" for bv in model._vehicles])
        units = ["N"] * cs.n + ["1"] * cs.n + ["m"] * (3 * cs.n) + ["m"] * len(model._vehicles)
        rec.computed(names, units, contact_channels)
    return rec


def _core_bearing_springs(deck) -> list:
    """(kx, kz, k_stick, rubber thickness, shear-strain capacity) of the deck-axis bearings of each
    support line (no substructure): elastic x of an elastomeric / spring support, elastic z of a
    transverse spring; ties and free directions store nothing."""
    out = []
    for s in deck.supports:
        kx = float(s.kx) if s.kind in ("elastomeric", "spring") else 0.0
        kz = s.transverse_spring[0]
        out.append((kx, kz, None, s.rubber_thickness, s.shear_strain_capacity))
    return out


def _bearing_energy_channels(model: CompiledSpatialModel, rec: Recorder, names, springs) -> None:
    """``bearing/<b>/dissipated_energy`` of every bearing and ``bearing/<b>/shear_strain`` of rubber
    bearings, derived after the run from the recorded histories (the planar definitions,
    engine/model.py ``_bearing_channels``, in both horizontal directions):

    * dissipated energy = int (V_x du_x + V_z du_z) (trapezoidal rule over the recorded samples,
      :func:`..result_meta.trapezoidal_work`) minus the stored energy: k_x u_x^2 / 2 + k_z u_z^2 / 2
      of an elastic bearing, |V|^2 / (2 k_stick) of a friction bearing (its elastic stick spring);
    * shear strain = |(u_x, u_z)| / t_r, the resultant horizontal shear strain of EN 1337-3:2005
      §5.3.3.3 (epsilon_q = v_xy / T_q; in-plane in a planar run, |u_x| / t_r).

    The histories are kept on the model for ``meta["bearings"]`` (:func:`_bearings_meta`)."""
    kx = np.array([s[0] for s in springs], dtype=float)
    kz = np.array([s[1] for s in springs], dtype=float)
    fr = [(k, s[2]) for k, s in enumerate(springs) if s[2] is not None]
    rubber = [k for k, s in enumerate(springs) if s[3] is not None]
    names = list(names)

    def derived(ch):
        stack = lambda q: np.stack([ch[f"bearing/{nm}/{q}"] for nm in names], axis=1)  # noqa: E731
        ux, uz, fx, fz = stack("ux_rel"), stack("uz_rel"), stack("shear_force"), stack("shear_force_z")
        work = trapezoidal_work(ux, fx) + trapezoidal_work(uz, fz)
        stored = 0.5 * kx * ux**2 + 0.5 * kz * uz**2
        for k, k_stick in fr:
            stored[:, k] = (fx[:, k] ** 2 + fz[:, k] ** 2) / (2.0 * k_stick)
        diss = work - stored
        gamma = {k: np.hypot(ux[:, k], uz[:, k]) / springs[k][3] for k in rubber}
        model._bearing_histories = {"names": names, "ux": ux, "uz": uz, "dissipated": diss, "gamma": gamma,
                                    "capacity": {k: springs[k][4] for k in rubber}}
        return list(diss.T) + [gamma[k] for k in rubber]

    rec.derived([f"bearing/{nm}/dissipated_energy" for nm in names] + [f"bearing/{names[k]}/shear_strain" for k in rubber],
                ["J"] * len(names) + ["1"] * len(rubber), derived)


def _bearings_meta(model: CompiledSpatialModel, t_arr, ch) -> dict:
    """``meta["bearings"]`` in the planar shape (:func:`..result_meta.bearing_meta`) plus the spatial
    ``displacement_max_z`` = max |uz_rel|."""
    h = getattr(model, "_bearing_histories", None)
    if h is None or len(t_arr) == 0:
        return {}
    names = h["names"]
    n = len(names)
    sub = model._sub
    if sub is not None:
        flags = np.stack([ch[f"bearing/{nm}/unseated"] for nm in names], axis=1) > 0.5
        unseated, t_un = sub.unseated, sub._t_unseated
    else:  # deck-axis supports: the latched seat flags (first times from them)
        flags = np.stack([ch[f"bearing/{nm}/unseated"] for nm in names], axis=1) > 0.5
        unseated, t_un = flags[-1], np.full(n, np.inf)
    extra = {nm: {"displacement_max_z": float(np.abs(h["uz"][:, k]).max())} for k, nm in enumerate(names)}
    return bearing_meta(t_arr, names, h["ux"], h["dissipated"], flags, unseated, t_un, h["gamma"], h["capacity"],
                        extra=extra)


def _run(model: CompiledSpatialModel, progress=None) -> Results:
    sc = model.scenario
    mbs = model._mbs
    n = model.n_coordinates
    rec = model._recorder
    hooks = model._hooks
    every = sc.outputs.every
    rec.start(sc.n_steps // every + 2)
    solver = exu.MainSolverImplicitSecondOrder()
    cs = model._contacts
    sdata = mbs.systemData
    driver, ground_corrections = _ground_drivers(model)
    if driver is not None:  # PreStep gets the step's end time: the driver prescribes the ground there
        hooks.pre_step.append(driver.pre_step)
        hooks.post_step.append(driver.post_step)
    if cs is not None:
        hooks.pre_step.append(lambda mbs_, t: cs.place(mbs_, t))
        if cs.unilateral or (cs.iterate_slip and np.any(np.isfinite(cs.mu))):
            hooks.post_newton.append(lambda mbs_, t: cs.post_newton(mbs_))
        if not cs.iterate_slip and np.any(np.isfinite(cs.mu)):
            hooks.post_step.append(lambda mbs_, t: cs.commit_slip(mbs_))
    state = {"step": 0, "nonfinite": None}
    # the uniform output grid of the 2D engine: after a step reduction of Exudyn's adaptive stepping
    # the grid times are interpolated between converged states (engine/output_grid.py)
    grid = OutputGrid(sc.duration / sc.n_steps, every)

    def gather():
        q = np.zeros(n + 1)  # extended vectors (a zero appended for fixed-ground indices), fresh per step
        v = np.zeros(n + 1)
        a = np.zeros(n + 1)
        q[:n] = sdata.GetODE2Coordinates()
        v[:n] = sdata.GetODE2Coordinates_t()
        a[:n] = sdata.GetODE2Coordinates_tt()
        return {"q": q, "v": v, "a": a}

    def record(mbs_, t):
        state["step"] += 1
        cur = {}

        def gather_now():
            cur.update(gather())
            return cur

        def emit(t_rec, st):
            if state["nonfinite"] is None and not np.isfinite(st["q"].sum()):
                state["nonfinite"] = t
            # recorded channels from the (interpolated) state; computed channels: this step's
            rec.record_states(t_rec, st, cur.get("q", st["q"]), cur.get("v", st["v"]), cur.get("a", st["a"]))

        grid.step(t, gather_now, emit)

    hooks.post_step.append(record)
    energy = None
    if sc.outputs.energy:  # opt-in energy balance (engine/energy.py), after every committing hook
        from ..energy import EnergyAccount, spatial_layout
        energy = EnergyAccount(model, spatial_layout)
        hooks.post_step.append(energy.post_step)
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
    t_arr, ch, units = rec.channels()
    meta = {"scenario": sc.name, "wall_time_s": wall, "dt": sc.dt, "n_coordinates": n,
            "newton_iterations": int(solver.it.newtonStepsCount), "jacobian_updates": int(solver.it.newtonJacobiCount),
            "steps": int(state["step"]) - 1, "python_callback_s": float(hooks.seconds),
            "python_callbacks": int(hooks.calls), "contact_switches": int(cs.switches) if cs else 0,
            "tyre_slide_events": int(cs.slide_events) if cs else 0,
            "static_wheel_loads": model.static_wheel_loads, "ground_start_correction": ground_corrections}
    if model._sub is not None:
        meta.update(model._sub.meta())
    # the planar meta shapes (vbi_exudyn.schema; engine/result_meta.py, one implementation for both)
    meta["bearings"] = _bearings_meta(model, t_arr, ch)
    if model._sub is None:
        meta["unseated_bearings"] = [nm for nm, d in meta["bearings"].items() if d["unseated"]]
    meta["piers"] = pier_meta(t_arr, ch, [(p.name, float(p.spec.height), getattr(p.spec, "capacity", None))
                                          for p in model._sub.piers] if model._sub is not None else [],
                              meta.get("hinges") or {})
    if energy is not None:
        energy.add_channels(t_arr, ch, units, meta, sc.dt)
    meta["vehicle_safety"] = _vehicle_safety(model, t_arr, ch)
    meta["vehicles"] = {bv.name: {"track_width": float(bv.placement.vehicle.track_width),
                                  "cog_height": float(bv.placement.vehicle.total_cog_height)} for bv in model._vehicles}
    meta["solver"] = solver_meta(grid, sc.name, {"abs_tol": float(model._settings.timeIntegration.newton.absoluteTolerance),
                                                  "rel_tol": float(model._settings.timeIntegration.newton.relativeTolerance)},
                                 stacklevel=2)
    t_end = float(t_arr[-1]) if len(t_arr) else 0.0
    finished = ok is not False and err is None and t_end >= sc.duration - 0.5 * sc.dt and state["nonfinite"] is None
    stopped = hooks.stop_reason is not None and err is None and state["nonfinite"] is None
    if stopped:  # as planar (engine/model.py): a bearing left its seat, partial results, flagged, no exception
        meta["stopped"], meta["stopped_time"] = hooks.stop_reason, hooks.stop_time
        finished = False
    res = Results(time=t_arr, channels=ch, units=units, meta=meta, complete=finished)
    from ...validity import attach as _attach_validity

    sub = model._sub
    _attach_validity(res, pier_heights={p.name: float(p.spec.height) for p in sub.piers} if sub is not None else {},
                     seat_lengths={b.site.name: b.site.support.seat_length for b in sub.bearings} if sub is not None else
                     {nm: s.seat_length for nm, s in zip(model._supports.names, sc.deck.supports)} if model._supports is not None else {})
    if not finished and not stopped:
        # why: Exudyn's solver state after the failed step, named after the model's items
        from ..failure import diagnose

        fail = diagnose(solver, _row_labels(model), time_reached=t_end, duration=sc.duration, error=err,
                        nonfinite_time=state["nonfinite"],
                        abs_tol=float(model._settings.timeIntegration.newton.absoluteTolerance))
        meta["solver"]["failure"] = fail
        # the partial results travel with the exception (SolveError.partial_results, complete=False)
        raise SolveError(f"scenario {sc.name!r}: the solver stopped at t = {t_end:.6g} s of {sc.duration:g} s: "
                         f"{fail['message']}", t_end, partial_results=res)
    return res


def _row_labels(model: CompiledSpatialModel) -> list:
    """Name of the model item of every row of Exudyn's system (deck nodes, vehicles, grounds;
    piers and bearings of a substructure by the nodes they connect)."""
    from ..failure import row_labels

    nodes = {}
    bd = model._deck
    for k, nd in enumerate(bd.nodes):
        nodes[nd] = f"deck node at x = {_fmt_x(float(bd.x_nodes[k]))} m"
    for bv in model._vehicles:
        nodes[bv.body_node] = f"vehicle {bv.name} body"
        for i, nd in enumerate(bv.wheel_nodes):
            nodes[nd] = f"vehicle {bv.name} wheel {i + 1}"
    for name, g in model._grounds.items():
        nodes.setdefault(g.node, f"ground {name}")
    objects = {}
    for name, g in model._grounds.items():
        for c, o in zip("xyz", getattr(g, "drives", None) or ()):
            if o is not None and o >= 0:
                objects[int(o)] = f"ground {name} driver {c}"
    sup = model._supports
    if sup is not None:
        for nm in sup.names:
            for d, o in sup.connectors.get(nm, {}).items():
                if o is not None and o >= 0:
                    objects[int(o)] = f"support {nm} {d}"
    return row_labels(model._mbs, nodes, objects)


def _vehicle_safety(model: CompiledSpatialModel, t, ch) -> dict:
    """Per vehicle: peak |roll|, the static overturning angle atan(b / 2h) (the centre of mass over
    the outer contact line), whether it was passed, the first lift-off time and the peak lateral slip."""
    out = {}
    for bv in model._vehicles:
        v3 = bv.placement.vehicle
        roll = ch.get(f"vehicle/{bv.name}/body/roll")
        if roll is None or len(roll) == 0:
            continue
        key = f"vehicle/{bv.name}/"
        lifts = [ch[f"{key}{w.label}/lift_off"] for w in bv.wheels]
        lifted = np.any(np.array(lifts) > 0.5, axis=0)
        ang = float(np.arctan(v3.track_width / (2.0 * v3.total_cog_height)))
        out[bv.name] = {"max_abs_roll": float(np.abs(roll).max()), "overturn_angle": ang,
                        "overturned": bool(np.abs(roll).max() > ang),
                        "first_lift_off_time": float(t[np.argmax(lifted)]) if lifted.any() else None,
                        "max_lateral_slip": float(max(np.abs(ch[f"{key}{w.label}/lateral_slip"]).max() for w in bv.wheels))}
    return out

