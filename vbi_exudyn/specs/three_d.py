"""3D model description: deck with torsion and lanes, 3D vehicles, 3-component ground motion (SI units).

Axes: x along the deck from the first support, y up, z transverse (right-handed: +z is to the
right looking along +x); the deck centreline is z = 0. Rotations follow the right-hand rule:
roll about x, yaw about y, pitch about z. A vehicle's left/right are the driver's: travelling
towards +x its right wheels are at larger z.

The 2D specs are reused where they fit: :class:`~vbi_exudyn.specs.vehicles.VehicleSpec` (axles,
suspension, tyres), :class:`~vbi_exudyn.specs.travel.SpeedProfile` (travel law),
:class:`~vbi_exudyn.specs.deck.SupportSpec` (longitudinal/vertical bearing behaviour of a support
line), :class:`~vbi_exudyn.specs.scenario.SolverSpec` and ground motions of
:mod:`vbi_exudyn.records`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping, Optional, Tuple

import numpy as np

from ..errors import SpecError, check_nonnegative, check_positive
from .deck import SupportSpec, check_support_names, pinned, roller
from .excitation import _check_motion
from .scenario import CONTACT_MODES, STEPS_PER_CONTACT_PERIOD, SolverSpec, contact_time_step
from .travel import SpeedProfile, VehiclePlacement
from .vehicles import VehicleSpec

TRANSVERSE_KINDS = ("fixed", "free", "spring")


@dataclass(frozen=True)
class Lane:
    """A traffic lane on the deck.

    Parameters
    ----------
    name : str
        Unique name (referenced by :class:`VehiclePlacement3D`).
    offset_z : float
        Lane centreline z [m] from the deck centreline (+ to the right looking along +x).
    width : float
        Lane width [m].
    """

    name: str
    offset_z: float
    width: float = 3.5

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name or "/" in self.name:
            raise SpecError("lane.name", self.name, "must be a non-empty string without '/'")
        try:
            z = float(self.offset_z)
        except (TypeError, ValueError):
            raise SpecError(f"lane[{self.name}].offset_z", self.offset_z, "must be a number") from None
        if not math.isfinite(z):
            raise SpecError(f"lane[{self.name}].offset_z", self.offset_z, "must be finite")
        check_positive(f"lane[{self.name}].width", self.width)


@dataclass(frozen=True)
class Transverse3D:
    """Transverse (z) behaviour of one support line.

    ``kind='fixed'`` (shear key / guided bearing: z tied), ``'free'`` (needs another line to
    restrain the deck) or ``'spring'`` (linear spring-damper ``kz`` [N/m], ``cz`` [N s/m]).
    """

    kind: str = "fixed"
    kz: float = 0.0
    cz: float = 0.0

    def __post_init__(self):
        if self.kind not in TRANSVERSE_KINDS:
            raise SpecError("transverse.kind", self.kind, f"must be one of {TRANSVERSE_KINDS}")
        check_nonnegative("transverse.kz", self.kz)
        check_nonnegative("transverse.cz", self.cz)
        if self.kind == "spring" and self.kz <= 0:
            raise SpecError("transverse.kz", self.kz, "a transverse spring needs kz > 0")


@dataclass(frozen=True)
class Deck3DSpec:
    """Continuous multi-span 3D girder with torsion (ANCF beam elements).

    Parameters
    ----------
    spans : tuple of float
        Span lengths [m].
    EI_vertical, EI_lateral : float
        Bending stiffness for vertical (about z) and lateral (about y) bending [N m^2].
    GJ : float
        St Venant torsional stiffness [N m^2].
    EA : float
        Axial stiffness [N].
    mass_per_length : float
        [kg/m] including superimposed dead load.
    torsional_inertia : float
        Mass moment of inertia about the deck axis per length [kg m].
    width : float
        Deck (carriageway) width [m]; lanes must lie within +-width/2.
    lanes : tuple of Lane
    GA : float, optional
        Shear stiffness (vertical and lateral) [N]; ``None``: shear-rigid (Euler-Bernoulli).
    damping_ratio : float
        Strain-rate (stiffness-proportional) damping ratio at ``damping_frequency``.
    damping_frequency : float, optional
        [Hz]; default: first vertical bending frequency of the longest span as simply supported.
    elements_per_span : int
        ANCF beam elements per span (their interpolation is linear: 20 per span give the
        first frequencies within 0.4 %, 10 within 1.3 %).
    supports : tuple of SupportSpec, optional
        Longitudinal/vertical behaviour of each support line (2D :class:`SupportSpec`;
        default pinned at x = 0, rollers elsewhere). Piers are not built by the core
        (see ``vbi_exudyn.engine.three_d``); every support line restrains torsion (fork).
    transverse : tuple of Transverse3D, optional
        Transverse behaviour per support line; default: tied (``'fixed'``) everywhere, except
        elastomeric bearings, which get their shear spring ``kx``, ``cx`` transversely too.
    """

    spans: Tuple[float, ...]
    EI_vertical: float
    EI_lateral: float
    GJ: float
    EA: float
    mass_per_length: float
    torsional_inertia: float
    width: float
    lanes: Tuple[Lane, ...] = ()
    GA: Optional[float] = None
    damping_ratio: float = 0.0
    damping_frequency: Optional[float] = None
    elements_per_span: int = 20
    supports: Optional[Tuple[SupportSpec, ...]] = None
    transverse: Optional[Tuple[Transverse3D, ...]] = None
    name: str = "deck3d"

    def __post_init__(self):
        spans = tuple(self.spans) if not isinstance(self.spans, (int, float)) else (self.spans,)
        if not spans:
            raise SpecError("deck3d.spans", self.spans, "needs at least one span")
        for i, s in enumerate(spans):
            check_positive(f"deck3d.spans[{i}]", s)
        object.__setattr__(self, "spans", tuple(float(s) for s in spans))
        for f in ("EI_vertical", "EI_lateral", "GJ", "EA", "mass_per_length", "torsional_inertia", "width"):
            check_positive(f"deck3d.{f}", getattr(self, f))
        if self.GA is not None:
            check_positive("deck3d.GA", self.GA)
        check_nonnegative("deck3d.damping_ratio", self.damping_ratio)
        if self.damping_ratio >= 1.0:
            raise SpecError("deck3d.damping_ratio", self.damping_ratio, "must be < 1 (a ratio, not a percentage)")
        if self.damping_frequency is not None:
            check_positive("deck3d.damping_frequency", self.damping_frequency)
        if int(self.elements_per_span) != self.elements_per_span or self.elements_per_span < 1:
            raise SpecError("deck3d.elements_per_span", self.elements_per_span, "must be an integer >= 1")
        object.__setattr__(self, "elements_per_span", int(self.elements_per_span))
        lanes = tuple(self.lanes)
        object.__setattr__(self, "lanes", lanes)
        names = []
        for ln in lanes:
            if not isinstance(ln, Lane):
                raise SpecError("deck3d.lanes", ln, "must hold Lane items")
            if abs(ln.offset_z) + 0.5 * ln.width > 0.5 * self.width * (1 + 1e-12):
                raise SpecError(f"lane[{ln.name}].offset_z", ln.offset_z,
                                f"lane [{ln.offset_z - ln.width / 2:g}, {ln.offset_z + ln.width / 2:g}] m lies outside "
                                f"the deck width [-{self.width / 2:g}, {self.width / 2:g}] m")
            if ln.name in names:
                raise SpecError("lane.name", ln.name, "lane names must be unique")
            names.append(ln.name)
        n_lines = len(spans) + 1
        sup = (pinned(),) + tuple(roller() for _ in spans) if self.supports is None else tuple(self.supports)
        if len(sup) != n_lines:
            raise SpecError("deck3d.supports", len(sup), f"needs {n_lines} supports for {len(spans)} spans")
        for i, s in enumerate(sup):
            if not isinstance(s, SupportSpec):
                raise SpecError(f"deck3d.supports[{i}]", s, "must be a SupportSpec")
            if s.kind in ("friction", "lead_rubber", "high_damping_rubber") or s.gap is not None:
                raise SpecError(f"deck3d.supports[{i}].kind", s.kind if s.gap is None else f"gap={s.gap}",
                                "friction bearings (also LRB / HDR) and stoppers in 3D are built by the 3D substructure "
                                "(vbi_exudyn.engine.three_d.substructure), not by the core deck supports")
        object.__setattr__(self, "supports", sup)
        if self.transverse is None:
            tr = tuple(Transverse3D(kind="spring", kz=s.kx, cz=s.cx) if s.kind == "elastomeric" else Transverse3D()
                       for s in sup)
        else:
            tr = tuple(self.transverse)
        if len(tr) != n_lines:
            raise SpecError("deck3d.transverse", len(tr), f"needs {n_lines} entries, one per support line")
        for i, t in enumerate(tr):
            if not isinstance(t, Transverse3D):
                raise SpecError(f"deck3d.transverse[{i}]", t, "must be a Transverse3D")
        if all(t.kind == "free" for t in tr):
            raise SpecError("deck3d.transverse", [t.kind for t in tr], "nothing restrains the deck transversely")
        object.__setattr__(self, "transverse", tr)
        if not any(s.kind in ("pinned", "elastomeric") or (s.kind == "spring" and s.kx > 0) for s in sup):
            raise SpecError("deck3d.supports", [s.kind for s in sup], "nothing restrains the deck longitudinally")
        check_support_names("deck3d.supports.name", sup)

    @property
    def support_names(self) -> Tuple[str, ...]:
        return check_support_names("deck3d.supports.name", self.supports)

    @property
    def length(self) -> float:
        return float(sum(self.spans))

    @property
    def support_positions(self) -> Tuple[float, ...]:
        return tuple(float(x) for x in np.concatenate(([0.0], np.cumsum(self.spans))))

    @property
    def shear_stiffness(self) -> float:
        """GA used by the elements [N]: the given one, or nearly shear-rigid (EI k1^2 / GA = 1e-3 for the
        first mode of the shortest span: a stiffer penalty makes the linear elements lock laterally,
        measured +0.3 % at 1e-3, +0.4 % at 1e-5 of the first lateral frequency)."""
        if self.GA is not None:
            return float(self.GA)
        return 1.0e3 * max(self.EI_vertical, self.EI_lateral) * (math.pi / min(self.spans)) ** 2

    @property
    def reference_frequency(self) -> float:
        if self.damping_frequency is not None:
            return float(self.damping_frequency)
        L = max(self.spans)
        return (math.pi / L) ** 2 * math.sqrt(self.EI_vertical / self.mass_per_length) / (2.0 * math.pi)

    @property
    def stiffness_damping_coefficient(self) -> float:
        return 2.0 * self.damping_ratio / (2.0 * math.pi * self.reference_frequency)

    def lane(self, name: str) -> Lane:
        for ln in self.lanes:
            if ln.name == name:
                return ln
        raise SpecError("lane", name, f"no such lane on deck {self.name!r}; lanes: {[ln.name for ln in self.lanes]}")


@dataclass(frozen=True)
class Vehicle3DSpec:
    """A 3D rigid vehicle built from a 2D :class:`VehicleSpec`.

    Each 2D axle becomes a left and a right wheel carrying half of the axle's suspension,
    unsprung mass, tyre and longitudinal tyre values. The body has six rigid-body degrees of
    freedom (bounce, pitch, roll, yaw and the two horizontal translations).

    Parameters
    ----------
    base : VehicleSpec
        Masses, pitch inertia, axles (the name is the vehicle name).
    track_width : float
        Distance between left and right tyre contact points [m] (b).
    cog_height : float
        Height of the sprung body's centre of mass above the tyre contact [m].
    roll_inertia, yaw_inertia : float
        Body moments of inertia about its centre of mass [kg m^2] (x and y axes).
    k_lateral, c_lateral : float
        Lateral tyre stiffness [N/m] and damping [N s/m] per wheel.
    tyre_friction : float, optional
        Tyre-road friction coefficient of the combined (longitudinal + lateral) tyre force per
        wheel; default: the axle's ``tyre_friction``; ``None`` everywhere means no limit.
    width : float, optional
        Overall body width [m]; default ``track_width + 0.3``; must fit in the lane.
    wheel_radius : float
        Height of the wheel centres (unsprung masses) above the road [m].
    horizontal_force_height : float
        Height above the road [m] at which the horizontal (longitudinal + lateral) tyre forces
        enter the body: 0 (default) is the road surface (physical: lateral forces overturn the
        vehicle, braking pitches it); ``cog_height`` reproduces the 2D model, whose longitudinal
        tyre forces act at the centre of mass (no pitch moment, and no roll moment either).
    source : str
    """

    base: VehicleSpec
    track_width: float
    cog_height: float
    roll_inertia: float
    yaw_inertia: float
    k_lateral: float = 2.0e5
    c_lateral: float = 0.0
    tyre_friction: Optional[float] = None
    width: Optional[float] = None
    wheel_radius: float = 0.5
    horizontal_force_height: float = 0.0
    source: str = ""

    def __post_init__(self):
        if not isinstance(self.base, VehicleSpec):
            raise SpecError("vehicle3d.base", self.base, "must be a VehicleSpec")
        nm = self.base.name
        for f in ("track_width", "cog_height", "roll_inertia", "yaw_inertia", "k_lateral", "wheel_radius"):
            check_positive(f"vehicle3d[{nm}].{f}", getattr(self, f))
        check_nonnegative(f"vehicle3d[{nm}].c_lateral", self.c_lateral)
        if self.tyre_friction is not None:
            check_positive(f"vehicle3d[{nm}].tyre_friction", self.tyre_friction)
        if self.width is None:
            object.__setattr__(self, "width", float(self.track_width) + 0.3)
        check_positive(f"vehicle3d[{nm}].width", self.width)
        if self.width < self.track_width:
            raise SpecError(f"vehicle3d[{nm}].width", self.width, f"is narrower than the track width {self.track_width} m")
        check_nonnegative(f"vehicle3d[{nm}].horizontal_force_height", self.horizontal_force_height)
        if self.cog_height <= self.wheel_radius * 0.5:
            raise SpecError(f"vehicle3d[{nm}].cog_height", self.cog_height,
                            f"must be well above the wheel centres ({self.wheel_radius} m)")

    @property
    def name(self) -> str:
        return self.base.name

    @property
    def total_mass(self) -> float:
        return self.base.total_mass

    @property
    def total_cog_height(self) -> float:
        """Centre-of-mass height of the whole vehicle (body + unsprung masses) above the road [m]."""
        mu = sum(a.unsprung_mass for a in self.base.axles)
        return float((self.base.body_mass * self.cog_height + mu * self.wheel_radius) / self.total_mass)

    @property
    def rollover_threshold(self) -> float:
        """Static rollover threshold of the rigid vehicle, lateral acceleration / g = b / (2 h)."""
        return float(self.track_width / (2.0 * self.total_cog_height))

    def friction(self, axle_index: int) -> float:
        """Tyre friction coefficient of an axle's wheels (inf: no limit)."""
        if self.tyre_friction is not None:
            return float(self.tyre_friction)
        mu = self.base.axles[axle_index].tyre_friction
        return float(mu) if mu is not None else math.inf


@dataclass(frozen=True)
class VehiclePlacement3D:
    """A 3D vehicle in a lane, where it starts and how it travels.

    The travel law is the 2D :class:`VehiclePlacement`'s (``position`` xor ``entry_time``,
    ``direction``, ``speed``); the vehicle's centreline runs on the lane centreline plus
    ``lateral_offset`` [m].
    """

    vehicle: Vehicle3DSpec
    lane: str
    position: Optional[float] = None
    entry_time: Optional[float] = None
    direction: int = 1
    speed: SpeedProfile = SpeedProfile.constant(0.0)
    lateral_offset: float = 0.0

    def __post_init__(self):
        if not isinstance(self.vehicle, Vehicle3DSpec):
            raise SpecError("placement3d.vehicle", self.vehicle, "must be a Vehicle3DSpec")
        if not isinstance(self.lane, str):
            raise SpecError(f"vehicle[{self.vehicle.name}].lane", self.lane, "must be a lane name")
        # the 2D placement validates the travel law
        object.__setattr__(self, "_travel", VehiclePlacement(vehicle=self.vehicle.base, position=self.position,
                                                             entry_time=self.entry_time, direction=self.direction,
                                                             speed=self.speed))
        object.__setattr__(self, "speed", self._travel.speed)
        try:
            float(self.lateral_offset)
        except (TypeError, ValueError):
            raise SpecError(f"vehicle[{self.vehicle.name}].lateral_offset", self.lateral_offset, "must be a number") from None

    @property
    def travel(self) -> VehiclePlacement:
        return self._travel

    def front_axle_x(self, t, deck_length):
        return self._travel.front_axle_x(t, deck_length)


@dataclass(frozen=True)
class GroundMotion3D:
    """Three-component ground motion of one support group.

    ``longitudinal`` and ``transverse`` are the record's two horizontal components (H1, H2);
    they act along the bridge axes x and z at ``incidence_deg = 0``. For an incidence angle
    theta (measured in plan from +x towards +z) H1 acts along (cos theta, 0, sin theta) and
    H2 along (-sin theta, 0, cos theta):
    u_x = H1 cos theta - H2 sin theta, u_z = H1 sin theta + H2 cos theta.

    Parameters
    ----------
    longitudinal, transverse, vertical : GroundMotion, optional
        Accelerations [m/s^2].
    incidence_deg : float
        Angle in [0, 360] degrees.
    delay : float
        [s] the group starts moving this much later.
    """

    longitudinal: Optional[object] = None
    transverse: Optional[object] = None
    vertical: Optional[object] = None
    incidence_deg: float = 0.0
    delay: float = 0.0

    def __post_init__(self):
        for c in ("longitudinal", "transverse", "vertical"):
            _check_motion(f"excitation3d.{c}", getattr(self, c))
        if self.longitudinal is None and self.transverse is None and self.vertical is None:
            raise SpecError("excitation3d", None, "give at least one ground-motion component")
        try:
            th = float(self.incidence_deg)
        except (TypeError, ValueError):
            raise SpecError("excitation3d.incidence_deg", self.incidence_deg, "must be a number") from None
        if not (0.0 <= th <= 360.0):
            raise SpecError("excitation3d.incidence_deg", self.incidence_deg, "must be within 0-360 degrees")
        check_nonnegative("excitation3d.delay", self.delay)

    def _components(self, t, what):
        tt = np.asarray(t, dtype=float) - self.delay
        out = []
        for gm in (self.longitudinal, self.transverse, self.vertical):
            out.append(getattr(gm.at(tt), what) if gm is not None else np.zeros_like(tt))
        h1, h2, v = out
        th = math.radians(float(self.incidence_deg))
        c, s = math.cos(th), math.sin(th)
        return c * h1 - s * h2, v, s * h1 + c * h2

    def displacement(self, t):
        """Ground displacement (u_x, u_y, u_z) [m] in bridge axes at times t [s]."""
        return self._components(t, "disp")

    def acceleration(self, t):
        """Ground acceleration (a_x, a_y, a_z) [m/s^2] in bridge axes."""
        return self._components(t, "acc")

    def end_time(self) -> float:
        return min(gm.duration for gm in (self.longitudinal, self.transverse, self.vertical) if gm is not None) + self.delay


@dataclass(frozen=True)
class Excitation3D:
    """Ground motion of every support group (``groups``: support ``ground`` name -> :class:`GroundMotion3D`)."""

    groups: Mapping[str, GroundMotion3D] = field(default_factory=dict)

    def __post_init__(self):
        if not self.groups:
            raise SpecError("excitation3d.groups", self.groups, "needs at least one group")
        for k, g in self.groups.items():
            if not isinstance(g, GroundMotion3D):
                raise SpecError(f"excitation3d.groups[{k}]", g, "must be a GroundMotion3D")

    @classmethod
    def uniform(cls, *, longitudinal=None, transverse=None, vertical=None, incidence_deg: float = 0.0) -> "Excitation3D":
        return cls(groups={"default": GroundMotion3D(longitudinal=longitudinal, transverse=transverse,
                                                     vertical=vertical, incidence_deg=incidence_deg)})


@dataclass(frozen=True)
class Bearing3D:
    """One bearing of a support line: ``name`` (channels ``bearing/<name>/...``), its
    :class:`~vbi_exudyn.specs.three_d_substructure.Support3DSpec` and its transverse position ``z`` [m]."""

    name: str
    support: object
    z: float = 0.0

    def __post_init__(self):
        from .three_d_substructure import Support3DSpec

        if not isinstance(self.name, str) or not self.name or "/" in self.name:
            raise SpecError("bearing.name", self.name, "must be a non-empty string without '/'")
        if not isinstance(self.support, Support3DSpec):
            raise SpecError(f"bearing[{self.name}].support", self.support, "must be a Support3DSpec")
        try:
            float(self.z)
        except (TypeError, ValueError):
            raise SpecError(f"bearing[{self.name}].z", self.z, "must be a number") from None


@dataclass(frozen=True)
class SupportLine3D:
    """The bearings of one support line and what carries them.

    Parameters
    ----------
    bearings : tuple of Bearing3D
    pier : Pier3DSpec, optional
        The pier under the line (at its x, z = 0); ``None``: an abutment on the ground.
    name : str
        Pier name (channels ``pier/<name>/...``) when there is a pier.
    ground : str
        Ground-motion group of the line (abutment seats or pier base).
    """

    bearings: Tuple[Bearing3D, ...]
    pier: Optional[object] = None
    name: str = ""
    ground: str = "default"

    def __post_init__(self):
        from .three_d_substructure import Pier3DSpec

        b = tuple(self.bearings)
        if not b:
            raise SpecError("support_line.bearings", self.bearings, "needs at least one bearing")
        for x in b:
            if not isinstance(x, Bearing3D):
                raise SpecError("support_line.bearings", x, "must hold Bearing3D items")
        object.__setattr__(self, "bearings", b)
        if self.pier is not None:
            if not isinstance(self.pier, Pier3DSpec):
                raise SpecError("support_line.pier", self.pier, "must be a Pier3DSpec")
            if not self.name or "/" in self.name:
                raise SpecError("support_line.name", self.name, "a pier needs a name without '/'")


@dataclass(frozen=True)
class Substructure3D:
    """Piers and 3D bearings, one :class:`SupportLine3D` per support line of the deck (built by
    ``vbi_exudyn.engine.three_d.substructure``); the deck's own ``supports`` are then not used."""

    lines: Tuple[SupportLine3D, ...]

    def __post_init__(self):
        ln = tuple(self.lines)
        for x in ln:
            if not isinstance(x, SupportLine3D):
                raise SpecError("substructure.lines", x, "must hold SupportLine3D items")
        object.__setattr__(self, "lines", ln)
        names = [b.name for x in ln for b in x.bearings] + [x.name for x in ln if x.pier is not None]
        for n in names:
            if names.count(n) > 1:
                raise SpecError("substructure.name", n, "bearing and pier names must be unique")
        zs = [{round(float(b.z), 9) for b in x.bearings} for x in ln]
        if not any(len(z) >= 2 for z in zs):
            raise SpecError("substructure.lines", [sorted(z) for z in zs],
                            "no support line has two bearings at different z: nothing restrains the deck's torsion")

    @property
    def grounds(self) -> Tuple[str, ...]:
        return tuple(x.ground for x in self.lines)


@dataclass(frozen=True)
class Output3DSpec:
    """``deck_points``: x [m] of recorded deck points (default: every midspan); ``every``: record every n-th step."""

    deck_points: Optional[Tuple[float, ...]] = None
    every: int = 1

    def __post_init__(self):
        if self.deck_points is not None:
            object.__setattr__(self, "deck_points", tuple(float(x) for x in self.deck_points))
        if int(self.every) < 1:
            raise SpecError("outputs.every", self.every, "must be an integer >= 1")


@dataclass(frozen=True)
class Scenario3D:
    """Everything one 3D simulation needs.

    Parameters
    ----------
    deck : Deck3DSpec
    vehicles : tuple of VehiclePlacement3D
    duration, dt : float
        [s].
    contact : {'unilateral', 'bilateral'}
    gravity : float
        [m/s^2] acting in -y.
    deck_self_weight : bool
    excitation : Excitation3D, optional
    solver : SolverSpec
    outputs : Output3DSpec
    roughness : RoughnessProfile or (RoughnessProfile, RoughnessProfile), optional
        Road profile r(x) [m] along the deck and the approach roads, as the 2D
        ``Scenario.roughness``: one profile for both wheel tracks (left and right identical), or a
        pair (left, right) -- the tracks of the wheels on the driver's left and right -- e.g. two
        profiles generated coherently or simply two given ones.
    iterate_tyre_slip : bool
        True (default): the step is repeated after a tyre slid, as in 2D; False: the slip is
        committed once per converged step (PostStep), so the tyre force may exceed mu N for one
        step: about 1.7x faster while vehicles slide (3D benchmark), but body acceleration peaks
        during sliding came out 2.6 % higher than with iterated steps (measured).
    substructure : Substructure3D, optional
        Piers and 3D bearings per support line; ``None``: the deck sits on the core's supports
        of ``deck.supports`` (on the deck axis, with a torsion fork).
    name : str
    """

    deck: Deck3DSpec
    vehicles: Tuple[VehiclePlacement3D, ...] = ()
    duration: float = 1.0
    dt: float = 1.0e-3
    contact: str = "unilateral"
    gravity: float = 9.81
    deck_self_weight: bool = True
    excitation: Optional[Excitation3D] = None
    solver: SolverSpec = field(default_factory=SolverSpec)
    outputs: Output3DSpec = field(default_factory=Output3DSpec)
    substructure: Optional[Substructure3D] = None
    iterate_tyre_slip: bool = True
    roughness: object = None
    name: str = "scenario3d"
    allow_implausible: bool = False

    def __post_init__(self):
        if not isinstance(self.deck, Deck3DSpec):
            raise SpecError("scenario3d.deck", self.deck, "must be a Deck3DSpec")
        veh = tuple(self.vehicles)
        object.__setattr__(self, "vehicles", veh)
        check_positive("scenario3d.duration", self.duration)
        check_positive("scenario3d.dt", self.dt)
        check_nonnegative("scenario3d.gravity", self.gravity)
        if self.dt > self.duration:
            raise SpecError("scenario3d.dt", self.dt, f"is longer than the duration {self.duration} s")
        if self.contact not in CONTACT_MODES:
            raise SpecError("scenario3d.contact", self.contact, f"must be one of {CONTACT_MODES}")
        L = self.deck.length
        names = []
        for p in veh:
            if not isinstance(p, VehiclePlacement3D):
                raise SpecError("scenario3d.vehicles", p, "must hold VehiclePlacement3D items")
            v = p.vehicle
            lane = self.deck.lane(p.lane)
            if v.width > lane.width:
                raise SpecError(f"vehicle[{v.name}].width", v.width, f"is wider than its lane {lane.name!r} ({lane.width:g} m)")
            if abs(p.lateral_offset) + 0.5 * v.width > 0.5 * lane.width * (1 + 1e-12):
                raise SpecError(f"vehicle[{v.name}].lateral_offset", p.lateral_offset,
                                f"puts the vehicle ({v.width:g} m wide) outside lane {lane.name!r} ({lane.width:g} m)")
            if v.name in names:
                raise SpecError("vehicle.name", v.name, "vehicle names must be unique")
            names.append(v.name)
            if p.position is not None:
                for i, a in enumerate(v.base.axles):
                    x = float(p.position) - p.direction * (v.base.axles[0].x - a.x)
                    if not (0.0 <= x <= L):
                        raise SpecError(f"vehicle[{v.name}].position", p.position,
                                        f"puts axle {i + 1} at x = {x:.3f} m, off the deck [0, {L:g}] m")
        if self.roughness is not None:
            def _profile(r):
                return hasattr(r, "elevation") and hasattr(r, "slope")

            rough = self.roughness
            if not _profile(rough):
                pair = tuple(rough) if isinstance(rough, (tuple, list)) else ()
                if len(pair) != 2 or not all(_profile(r) for r in pair):
                    raise SpecError("scenario3d.roughness", rough,
                                    "must be a RoughnessProfile (both wheel tracks) or a pair (left, right) of RoughnessProfile")
                object.__setattr__(self, "roughness", pair)
        if self.outputs.deck_points is not None:
            for x in self.outputs.deck_points:
                if not (0.0 <= x <= L):
                    raise SpecError("outputs.deck_points", x, f"is off the deck [0, {L:g}] m")
        if self.substructure is not None:
            if not isinstance(self.substructure, Substructure3D):
                raise SpecError("scenario3d.substructure", self.substructure, "must be a Substructure3D")
            n_lines = len(self.deck.spans) + 1
            if len(self.substructure.lines) != n_lines:
                raise SpecError("substructure.lines", len(self.substructure.lines), f"needs {n_lines} support lines")
            for line in self.substructure.lines:
                for b in line.bearings:
                    if abs(b.z) > 0.5 * self.deck.width:
                        raise SpecError(f"bearing[{b.name}].z", b.z, f"is outside the deck width +-{self.deck.width / 2:g} m")
        if self.excitation is not None:
            if not isinstance(self.excitation, Excitation3D):
                raise SpecError("scenario3d.excitation", self.excitation, "must be an Excitation3D")
            for i, g in enumerate(self.ground_groups):
                if g not in self.excitation.groups:
                    raise SpecError(f"support_line[{i}].ground", g,
                                    f"has no ground motion; groups: {sorted(self.excitation.groups)}")
            for k, g in self.excitation.groups.items():
                if g.end_time() < self.duration:
                    raise SpecError(f"excitation3d.groups[{k}]", g.end_time(),
                                    f"the record ends at {g.end_time():.3f} s, before the requested duration {self.duration:g} s")
        # plausibility (as the 2D Scenario): records, speeds, vehicles that never reach the deck
        from .travel import check_travel_plausibility

        if not isinstance(self.allow_implausible, bool):
            raise SpecError("scenario3d.allow_implausible", self.allow_implausible, "must be True or False")
        allow = self.allow_implausible or None
        if self.excitation is not None:
            for k, g in self.excitation.groups.items():
                for comp in ("longitudinal", "transverse", "vertical"):
                    gm = getattr(g, comp, None)
                    if gm is not None and hasattr(gm, "check_plausible"):
                        gm.check_plausible(allow_implausible=allow, where=f"excitation3d.groups[{k}].{comp}")
        check_travel_plausibility([(f"vehicle[{p.vehicle.base.name}]", p.travel) for p in veh],
                                  duration=self.duration, deck_length=self.deck.length, allow_implausible=allow)
        dt_max = self.max_contact_time_step()
        if self.dt > dt_max:
            raise SpecError("scenario3d.dt", self.dt,
                            f"is too large for the tyre contact: the stiffest wheel mode needs dt <= {dt_max:.3g} s "
                            f"({STEPS_PER_CONTACT_PERIOD} steps per period)")

    @property
    def ground_groups(self) -> Tuple[str, ...]:
        """Ground-motion group of every support line."""
        if self.substructure is not None:
            return self.substructure.grounds
        return tuple(s.ground for s in self.deck.supports)

    def max_contact_time_step(self) -> float:
        """Largest dt [s] resolving the stiffest wheel/contact mode (as the 2D Scenario)."""
        return contact_time_step(p.vehicle.base for p in self.vehicles)

    @property
    def n_steps(self) -> int:
        return int(round(self.duration / self.dt))

    def replace(self, **changes) -> "Scenario3D":
        import dataclasses

        return dataclasses.replace(self, **changes)
