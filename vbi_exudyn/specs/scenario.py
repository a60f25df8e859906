"""A scenario: deck, vehicles, excitation, duration and solver settings (SI units), planar or spatial
(the deck's ``space``)."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Optional, Tuple


from ..errors import SpecError, check_nonnegative, check_positive
from ._space import SPATIAL_ONLY, reject_spatial
from .deck import DeckSpec
from .travel import MovingForce, PointMass, VehiclePlacement, check_travel_plausibility
from .vehicles import VEHICLE_SPATIAL_FIELDS

CONTACT_MODES = ("unilateral", "bilateral")
#: time steps per period of the stiffest tyre/suspension contact mode
STEPS_PER_CONTACT_PERIOD = 10


@dataclass(frozen=True)
class SolverSpec:
    """Implicit generalized-alpha settings.

    Parameters
    ----------
    spectral_radius : float
        rho_inf in [0, 1]; < 1 damps spurious high-frequency modes.
    newton_rel_tol : float
        Newton relative tolerance (1e-8 stagnates on large ANCF models).
    newton_abs_tol : float
        Lower bound of Newton's absolute residual tolerance [N]. The tolerance used is
        ``max(newton_abs_tol, 1e-13 * F)`` with F the model's force scale (total weight or largest
        EA), see :func:`vbi_exudyn.engine.model.newton_tolerances`: a fixed 1e-10 N lies below the
        round-off of the elastic forces and stalls Newton on an unloaded deck.
    max_discontinuous_iterations : int
        Repetitions of one step allowed for contact switching.
    """

    spectral_radius: float = 0.9
    newton_rel_tol: float = 1.0e-6
    newton_abs_tol: float = 1.0e-10
    max_discontinuous_iterations: int = 8

    def __post_init__(self):
        if not (0.0 <= self.spectral_radius <= 1.0):
            raise SpecError("solver.spectral_radius", self.spectral_radius, "must be in [0, 1]")
        check_positive("solver.newton_rel_tol", self.newton_rel_tol)
        check_positive("solver.newton_abs_tol", self.newton_abs_tol)
        if int(self.max_discontinuous_iterations) < 1:
            raise SpecError("solver.max_discontinuous_iterations", self.max_discontinuous_iterations, "must be >= 1")


@dataclass(frozen=True)
class OutputSpec:
    """Which channels to record.

    Parameters
    ----------
    deck_points : tuple of float, optional
        x [m] of deck points recorded as ``deck/x=<x>/{ux,uy,ay}``; default:
        every midspan.
    every : int
        Record every n-th step.
    energy : bool
        Add the cumulative energy balance channels ``energy/<term>`` [J] and
        ``Results.meta["energy"]`` (see :mod:`vbi_exudyn.engine.energy` for the
        terms: ``input`` = ``input_ground`` + ``input_loads`` + ``input_travel`` =
        ``kinetic`` + ``gravity`` + ``strain_deck`` + ``strain_piers`` + ``hinges`` +
        ``bearings`` + ``friction`` + ``tyres`` + ``suspensions`` + ``damping`` +
        ``balance_error``, all zero at t = 0 after the static gravity stage).
        Off by default: the per-step accounting costs Python time.
    """

    deck_points: Optional[Tuple[float, ...]] = None
    every: int = 1
    energy: bool = False

    def __post_init__(self):
        if self.deck_points is not None:
            object.__setattr__(self, "deck_points", tuple(float(x) for x in self.deck_points))
        if int(self.every) < 1:
            raise SpecError("outputs.every", self.every, "must be an integer >= 1")
        if not isinstance(self.energy, bool):
            raise SpecError("outputs.energy", self.energy, "must be True or False")


@dataclass(frozen=True)
class Scenario:
    """Everything one simulation needs.

    Parameters
    ----------
    deck : DeckSpec
    vehicles : tuple of VehiclePlacement
    moving_forces : tuple of MovingForce
        Massless constant forces (moving-load benchmarks).
    point_masses : tuple of PointMass
        Masses fixed on the deck with their weight (e.g. vehicles as added mass).
    duration : float
        Simulated time [s] after the static stage.
    dt : float
        Time step [s].
    contact : {'unilateral', 'bilateral'}
        Unilateral tyres can lift off (contact force never tensile);
        bilateral keeps contact (benchmarks).
    roughness : RoughnessProfile or (RoughnessProfile, RoughnessProfile), optional
        Road profile r(x) [m] along the deck and the approach roads. Spatial models also take a
        pair (left, right): the tracks of the wheels on the driver's left and right (e.g. two
        profiles generated coherently, or simply two given ones); one profile serves both tracks.
    gravity : float
        [m/s^2] acting in -y.
    deck_self_weight : bool
        Include the deck's own weight in the static stage and the dynamics.
        With ``DeckSpec.camber='dead_load'`` (the default) the deck is cambered
        for it, so the vehicles ride a level road under the dead load;
        ``camber='none'`` makes them ride the dead-load sag.
    ground_displacement : (callable, callable), optional
        ``(u_x(t), u_y(t))`` ground displacement [m] of all supports and
        approach roads as vectorised functions of time [s] (absolute
        formulation: the supports move with the ground).
    excitation : Excitation, optional
        Ground motion records per support group (uniform, multi-support or
        wave passage); supports and pier bases move with their group.
    damping : DampingSpec, optional
        Rayleigh damping of the bridge at a target modal ratio (mass term
        relative to the ground); replaces the deck's and piers' own
        ``damping_ratio``. ``None`` keeps those.
    allow_implausible : bool
        Accept physically implausible input that is otherwise an error
        (:class:`~vbi_exudyn.errors.PlausibilityError`): a record with PGA
        outside 1e-4-3 g (an all-zero record is fine), longer than 600 s or
        with PGD > 10 m after baseline correction, a speed above 100 m/s.  Also
        switched on by :func:`vbi_exudyn.errors.allow_implausible` or the
        environment variable ``VBI_EXUDYN_ALLOW_IMPLAUSIBLE=1``.  A vehicle that
        never reaches the deck within the run is only a
        :class:`~vbi_exudyn.errors.PlausibilityWarning`.
    iterate_tyre_slip : bool
        Spatial: True (default) repeats the step after a tyre slid, as in planar; False commits
        the slip once per converged step (PostStep), so the tyre force may exceed mu N for one
        step: about 1.7x faster while vehicles slide (3D benchmark), but body acceleration peaks
        during sliding came out 2.6 % higher than with iterated steps (measured). Planar models
        always iterate (False is an error there).

    The dimension is the deck's (:attr:`space`). In a spatial model every placement needs a
    ``lane`` of the deck that the vehicle (spatial fields given) fits in; moving forces and point
    masses act on the deck axis; ``ground_displacement`` is planar only so far (the spatial
    compiler says so).
    """

    deck: DeckSpec
    vehicles: Tuple[VehiclePlacement, ...] = ()
    moving_forces: Tuple[MovingForce, ...] = ()
    point_masses: Tuple[PointMass, ...] = ()
    duration: float = 1.0
    dt: float = 1.0e-3
    contact: str = "unilateral"
    roughness: object = None
    gravity: float = 9.81
    deck_self_weight: bool = True
    ground_displacement: Optional[Tuple[Optional[Callable], Optional[Callable]]] = None
    excitation: Optional[object] = None
    damping: Optional[object] = None
    solver: SolverSpec = field(default_factory=SolverSpec)
    outputs: OutputSpec = field(default_factory=OutputSpec)
    name: str = "scenario"
    allow_implausible: bool = False
    iterate_tyre_slip: bool = True

    def __post_init__(self):
        if not isinstance(self.allow_implausible, bool):
            raise SpecError("scenario.allow_implausible", self.allow_implausible, "must be True or False")
        if not isinstance(self.solver, SolverSpec):
            raise SpecError("scenario.solver", self.solver, "must be a SolverSpec")
        if not isinstance(self.outputs, OutputSpec):
            raise SpecError("scenario.outputs", self.outputs, "must be an OutputSpec")
        if not isinstance(self.name, str) or not self.name:
            raise SpecError("scenario.name", self.name, "must be a non-empty string")
        if not isinstance(self.deck_self_weight, bool):
            raise SpecError("scenario.deck_self_weight", self.deck_self_weight, "must be True or False")
        if not isinstance(self.deck, DeckSpec):
            raise SpecError("scenario.deck", self.deck, "must be a DeckSpec")
        veh = tuple(self.vehicles)
        object.__setattr__(self, "vehicles", veh)
        check_positive("scenario.duration", self.duration)
        check_positive("scenario.dt", self.dt)
        check_nonnegative("scenario.gravity", self.gravity)
        if self.contact not in CONTACT_MODES:
            raise SpecError("scenario.contact", self.contact, f"must be one of {CONTACT_MODES}")
        if self.dt > self.duration:
            raise SpecError("scenario.dt", self.dt, f"is longer than the duration {self.duration} s")
        mf = tuple(self.moving_forces)
        object.__setattr__(self, "moving_forces", mf)
        for f in mf:
            if not isinstance(f, MovingForce):
                raise SpecError("scenario.moving_forces", f, "must hold MovingForce items")
        for p in veh:
            if not isinstance(p, VehiclePlacement):
                raise SpecError("scenario.vehicles", p, "must hold VehiclePlacement items")
        if not isinstance(self.iterate_tyre_slip, bool):
            raise SpecError("scenario.iterate_tyre_slip", self.iterate_tyre_slip, "must be True or False")
        if self.deck.space == "planar":
            for p in veh:
                reject_spatial(f"vehicle[{p.vehicle.name}]", p, ("lane", "lateral_offset"))
                reject_spatial(f"vehicle[{p.vehicle.name}]", p.vehicle, VEHICLE_SPATIAL_FIELDS)
            if not self.iterate_tyre_slip:
                raise SpecError("scenario.iterate_tyre_slip", self.iterate_tyre_slip, SPATIAL_ONLY)
        else:
            self._check_spatial_vehicles(veh)
        pm = tuple(self.point_masses)
        object.__setattr__(self, "point_masses", pm)
        for m in pm:
            if not isinstance(m, PointMass):
                raise SpecError("scenario.point_masses", m, "must hold PointMass items")
            if m.x > self.deck.length:
                raise SpecError(f"point_mass[{m.name}].x", m.x, f"is off the deck [0, {self.deck.length:g}] m")
        names = [p.vehicle.name for p in veh] + [f.name for f in mf] + [m.name for m in pm]
        for n in names:
            if names.count(n) > 1:
                raise SpecError("vehicle.name", n, "vehicle and moving-force names must be unique")
        L = self.deck.length
        for p in veh:
            if p.position is not None:
                xf = float(p.position)
                xs = [xf - p.direction * (p.vehicle.axles[0].x - a.x) for a in p.vehicle.axles]
                for i, x in enumerate(xs):
                    if not (0.0 <= x <= L):
                        raise SpecError(f"vehicle[{p.vehicle.name}].position", p.position,
                                        f"puts axle {i + 1} at x = {x:.3f} m, off the deck [0, {L:g}] m")
        if self.roughness is not None:
            def _profile(r):
                return hasattr(r, "elevation") and hasattr(r, "slope")

            rough = self.roughness
            if not _profile(rough):
                pair = tuple(rough) if isinstance(rough, (tuple, list)) else ()
                if len(pair) != 2 or not all(_profile(r) for r in pair):
                    raise SpecError("scenario.roughness", rough, "must be a RoughnessProfile" + (
                        "" if self.deck.space == "planar" else " (both wheel tracks) or a pair (left, right) of RoughnessProfile"))
                if self.deck.space == "planar":
                    raise SpecError("scenario.roughness", "(left, right)", "a pair of wheel tracks is " + SPATIAL_ONLY)
                object.__setattr__(self, "roughness", pair)
        if self.outputs.deck_points is not None:
            for x in self.outputs.deck_points:
                if not (0.0 <= x <= L):
                    raise SpecError("outputs.deck_points", x, f"is off the deck [0, {L:g}] m")
        if self.excitation is not None:
            from .excitation import Excitation

            if not isinstance(self.excitation, Excitation):
                raise SpecError("scenario.excitation", self.excitation, "must be an Excitation")
            if self.ground_displacement is not None:
                raise SpecError("scenario.ground_displacement", "given", "give either excitation or ground_displacement")
            for i, s in enumerate(self.deck.supports):
                if s.ground not in self.excitation.groups:
                    raise SpecError(f"deck.supports[{i}].ground", s.ground,
                                    f"has no ground motion; groups: {sorted(self.excitation.groups)}")
            if self.deck.space == "planar":
                from .excitation import GROUND_SPATIAL_FIELDS

                for k, g in self.excitation.groups.items():
                    reject_spatial(f"excitation.groups[{k}]", g, GROUND_SPATIAL_FIELDS)
            for k, g in self.excitation.groups.items():
                for comp, gm in g.components:
                    if gm is not None and hasattr(gm, "check_plausible"):
                        gm.check_plausible(allow_implausible=self.allow_implausible or None,
                                           where=f"excitation.groups[{k}].{comp}")
                    if gm is not None and gm.duration + g.delay < self.duration:
                        raise SpecError(f"excitation.groups[{k}].{comp}", getattr(gm, "name", gm),
                                        f"record lasts {gm.duration:.3f} s (+{g.delay:g} s delay), shorter than the "
                                        f"requested duration {self.duration:g} s")
        if self.damping is not None:
            from .damping import DampingSpec

            if not isinstance(self.damping, DampingSpec):
                raise SpecError("scenario.damping", self.damping, "must be a DampingSpec")
        check_travel_plausibility([(f"vehicle[{p.vehicle.name}]", p) for p in veh]
                                  + [(f"moving_force[{f.name}]", f) for f in mf],
                                  duration=self.duration, deck_length=L,
                                  allow_implausible=self.allow_implausible or None)
        dt_max = self.max_contact_time_step()
        if self.dt > dt_max:
            raise SpecError("scenario.dt", self.dt,
                            f"is too large for the tyre contact: the stiffest contact mode needs dt <= {dt_max:.3g} s "
                            f"({STEPS_PER_CONTACT_PERIOD} steps per period)")

    def _check_spatial_vehicles(self, veh) -> None:
        """Spatial: every placement in an existing lane, every vehicle spatial and inside its lane."""
        for p in veh:
            v = p.vehicle
            if p.lane is None:
                raise SpecError(f"vehicle[{v.name}].lane", None, "a vehicle on a spatial deck needs a lane")
            if not v.is_spatial:
                raise SpecError(f"vehicle[{v.name}].track_width", None,
                                "a spatial model needs the vehicle's track_width, cog_height, roll_inertia and "
                                "yaw_inertia")
            lane = self.deck.lane(p.lane)
            if v.width > lane.width:
                raise SpecError(f"vehicle[{v.name}].width", v.width, f"is wider than its lane {lane.name!r} ({lane.width:g} m)")
            if abs(p.lateral_offset) + 0.5 * v.width > 0.5 * lane.width * (1 + 1e-12):
                raise SpecError(f"vehicle[{v.name}].lateral_offset", p.lateral_offset,
                                f"puts the vehicle ({v.width:g} m wide) outside lane {lane.name!r} ({lane.width:g} m)")

    @property
    def space(self) -> str:
        """'planar' or 'spatial': the deck's :attr:`~vbi_exudyn.specs.deck.DeckSpec.space`."""
        return self.deck.space

    @property
    def ground_groups(self) -> Tuple[str, ...]:
        """Ground-motion group of every support line."""
        return tuple(s.ground for s in self.deck.supports)

    def max_contact_time_step(self) -> float:
        """Largest dt [s] resolving the stiffest wheel/contact mode with enough steps."""
        return contact_time_step(p.vehicle for p in self.vehicles)

    @property
    def n_steps(self) -> int:
        return int(round(self.duration / self.dt))

    def replace(self, **changes) -> "Scenario":
        """A new scenario with some fields changed."""
        import dataclasses

        return dataclasses.replace(self, **changes)


def contact_time_step(vehicles) -> float:
    """Largest dt [s] that resolves the stiffest wheel/contact mode of ``vehicles`` (VehicleSpec)
    with STEPS_PER_CONTACT_PERIOD steps per period (inf without vehicles)."""
    dt = math.inf
    for v in vehicles:
        for a in v.axles:
            if a.unsprung_mass > 0:
                w = math.sqrt((a.k_tyre + a.k_suspension) / a.unsprung_mass)
            else:
                w = math.sqrt(a.k_suspension / (v.body_mass / len(v.axles)))
            dt = min(dt, 2.0 * math.pi / w / STEPS_PER_CONTACT_PERIOD)
    return dt
