"""Vehicle specifications: rigid multibody vehicles with suspension and tyres (SI units).

Geometry convention: ``x`` of an axle is measured from the body's centre of
mass, positive towards the front of the vehicle; axle 1 is the front axle.
Longitudinal tyre forces act at the centre-of-mass height (no brake pitch
moment in 2D).

In a spatial model (``DeckSpec(space='spatial')``) the same vehicle has six rigid-body degrees
of freedom (bounce, pitch, roll, yaw and the two horizontal translations) and each axle becomes a
left and a right wheel carrying half of the axle's suspension, unsprung mass, tyre and
longitudinal tyre values; the spatial-only fields (``track_width`` ...) give the rest.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Tuple

from ..errors import SpecError, check_nonnegative, check_positive
from ._space import SPATIAL_ONLY, spatial_given

#: spatial-only fields of a VehicleSpec (the first four are required in a spatial model)
VEHICLE_SPATIAL_FIELDS = ("track_width", "cog_height", "roll_inertia", "yaw_inertia", "k_lateral", "c_lateral",
                          "tyre_friction", "width", "wheel_radius", "horizontal_force_height")
#: defaults of the optional spatial-only vehicle fields (set when the vehicle is spatial)
VEHICLE_SPATIAL_DEFAULTS = {"k_lateral": 2.0e5, "c_lateral": 0.0, "wheel_radius": 0.5, "horizontal_force_height": 0.0}


@dataclass(frozen=True)
class AxleSpec:
    """One axle: suspension, optional unsprung mass and tyre.

    Parameters
    ----------
    x : float
        Axle position relative to the body's centre of mass [m], + forward.
    k_suspension, c_suspension : float
        Suspension spring [N/m] and damper [N s/m] between body and axle.
    unsprung_mass : float
        Axle (wheel) mass [kg]; 0 means no unsprung mass: the suspension then
        acts directly on the contact point (the classic sprung-mass model).
    k_tyre, c_tyre : float, optional
        Tyre vertical spring [N/m] and damper [N s/m]; required when
        ``unsprung_mass > 0``.
    k_longitudinal, c_longitudinal : float
        Longitudinal tyre spring [N/m] and damper [N s/m] that make the
        vehicle follow the deck's longitudinal motion.
    tyre_friction : float, optional
        Tyre-road friction coefficient: the longitudinal tyre force never
        exceeds ``tyre_friction`` times the wheel load (the tyre slides);
        ``None`` for no limit. 0.7 is a typical dry-asphalt value.
    """

    x: float = 0.0
    k_suspension: float = 1.0e6
    c_suspension: float = 0.0
    unsprung_mass: float = 0.0
    k_tyre: Optional[float] = None
    c_tyre: float = 0.0
    k_longitudinal: float = 1.0e6
    c_longitudinal: float = 0.0
    tyre_friction: Optional[float] = 0.7

    def __post_init__(self):
        try:
            float(self.x)
        except (TypeError, ValueError):
            raise SpecError("axle.x", self.x, "must be a number") from None
        check_positive("axle.k_suspension", self.k_suspension)
        check_nonnegative("axle.c_suspension", self.c_suspension)
        check_nonnegative("axle.unsprung_mass", self.unsprung_mass)
        check_nonnegative("axle.c_tyre", self.c_tyre)
        check_positive("axle.k_longitudinal", self.k_longitudinal)
        check_nonnegative("axle.c_longitudinal", self.c_longitudinal)
        if self.tyre_friction is not None:
            check_positive("axle.tyre_friction", self.tyre_friction)
        if self.unsprung_mass > 0:
            if self.k_tyre is None:
                raise SpecError("axle.k_tyre", None, "an axle with unsprung mass needs a tyre stiffness")
            check_positive("axle.k_tyre", self.k_tyre)
        elif self.k_tyre is not None:
            raise SpecError("axle.k_tyre", self.k_tyre, "a tyre spring needs unsprung_mass > 0 (it would be in series with the suspension)")

    @property
    def contact_stiffness(self) -> float:
        """Vertical stiffness of the element touching the road [N/m]."""
        return float(self.k_tyre) if self.unsprung_mass > 0 else float(self.k_suspension)

    @property
    def contact_damping(self) -> float:
        return float(self.c_tyre) if self.unsprung_mass > 0 else float(self.c_suspension)


@dataclass(frozen=True)
class VehicleSpec:
    """A rigid vehicle body on one or more axles.

    Parameters
    ----------
    name : str
        Unique name; used in result channel names ``vehicle/<name>/...``.
    body_mass : float
        Sprung mass [kg].
    axles : tuple of AxleSpec
        Front axle first.
    pitch_inertia : float, optional
        Body pitch moment of inertia about its centre of mass [kg m^2];
        required for two or more axles (the body then pitches).
    source : str
        Where the numbers come from.

    Spatial-only (an error in a planar model; giving any of them makes the vehicle spatial, and
    then ``track_width``, ``cog_height``, ``roll_inertia`` and ``yaw_inertia`` are required):

    track_width : float
        Distance between left and right tyre contact points [m] (b).
    cog_height : float
        Height of the sprung body's centre of mass above the tyre contact [m].
    roll_inertia, yaw_inertia : float
        Body moments of inertia about its centre of mass [kg m^2] (x and y axes).
    k_lateral, c_lateral : float
        Lateral tyre stiffness [N/m] (default 2e5) and damping [N s/m] (default 0) per wheel.
    tyre_friction : float, optional
        Tyre-road friction coefficient of the combined (longitudinal + lateral) tyre force per
        wheel; default: the axle's ``tyre_friction``; ``None`` everywhere means no limit.
    width : float, optional
        Overall body width [m]; default ``track_width + 0.3``; must fit in the lane.
    wheel_radius : float
        Height of the wheel centres (unsprung masses) above the road [m] (default 0.5).
    horizontal_force_height : float
        Height above the road [m] at which the horizontal (longitudinal + lateral) tyre forces
        enter the body: 0 (default) is the road surface (physical: lateral forces overturn the
        vehicle, braking pitches it); ``cog_height`` reproduces the planar model, whose
        longitudinal tyre forces act at the centre of mass (no pitch moment, and no roll moment
        either).
    """

    name: str
    body_mass: float
    axles: Tuple[AxleSpec, ...]
    pitch_inertia: Optional[float] = None
    source: str = ""
    track_width: Optional[float] = None
    cog_height: Optional[float] = None
    roll_inertia: Optional[float] = None
    yaw_inertia: Optional[float] = None
    k_lateral: Optional[float] = None
    c_lateral: Optional[float] = None
    tyre_friction: Optional[float] = None
    width: Optional[float] = None
    wheel_radius: Optional[float] = None
    horizontal_force_height: Optional[float] = None

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name or "/" in self.name:
            raise SpecError("vehicle.name", self.name, "must be a non-empty string without '/'")
        check_positive(f"vehicle[{self.name}].body_mass", self.body_mass)
        axles = tuple(self.axles)
        if not axles:
            raise SpecError(f"vehicle[{self.name}].axles", self.axles, "needs at least one axle")
        object.__setattr__(self, "axles", axles)
        xs = [a.x for a in axles]
        if any(xs[i] <= xs[i + 1] for i in range(len(xs) - 1)):
            raise SpecError(f"vehicle[{self.name}].axles.x", xs, "axles must be listed front to rear with strictly decreasing x")
        if len(axles) >= 2:
            if self.pitch_inertia is None:
                raise SpecError(f"vehicle[{self.name}].pitch_inertia", None, "needed for a vehicle with two or more axles")
            check_positive(f"vehicle[{self.name}].pitch_inertia", self.pitch_inertia)
            if not (xs[0] > 0 > xs[-1]):
                raise SpecError(f"vehicle[{self.name}].axles.x", xs, "the centre of mass must lie between the front and rear axle")
        elif xs[0] != 0.0:
            raise SpecError(f"vehicle[{self.name}].axles[0].x", xs[0], "a single-axle vehicle has its axle under the centre of mass (x = 0)")
        if spatial_given(self, VEHICLE_SPATIAL_FIELDS):
            self._check_spatial()

    def _check_spatial(self):
        nm = self.name
        if self.track_width is None:  # e.g. a planar user giving the combined tyre_friction
            f = spatial_given(self, VEHICLE_SPATIAL_FIELDS)[0]
            raise SpecError(f"vehicle[{nm}].{f}", getattr(self, f),
                            f"{SPATIAL_ONLY} (a spatial vehicle also needs track_width, cog_height, roll_inertia and "
                            "yaw_inertia)")
        for f in ("track_width", "cog_height", "roll_inertia", "yaw_inertia"):
            if getattr(self, f) is None:
                raise SpecError(f"vehicle[{nm}].{f}", None,
                                "a spatial vehicle needs track_width, cog_height, roll_inertia and yaw_inertia")
        for f, v in VEHICLE_SPATIAL_DEFAULTS.items():
            if getattr(self, f) is None:
                object.__setattr__(self, f, v)
        for f in ("track_width", "cog_height", "roll_inertia", "yaw_inertia", "k_lateral", "wheel_radius"):
            check_positive(f"vehicle[{nm}].{f}", getattr(self, f))
        check_nonnegative(f"vehicle[{nm}].c_lateral", self.c_lateral)
        if self.tyre_friction is not None:
            check_positive(f"vehicle[{nm}].tyre_friction", self.tyre_friction)
        if self.width is None:
            object.__setattr__(self, "width", float(self.track_width) + 0.3)
        check_positive(f"vehicle[{nm}].width", self.width)
        if self.width < self.track_width:
            raise SpecError(f"vehicle[{nm}].width", self.width, f"is narrower than the track width {self.track_width} m")
        check_nonnegative(f"vehicle[{nm}].horizontal_force_height", self.horizontal_force_height)
        if self.cog_height <= self.wheel_radius * 0.5:
            raise SpecError(f"vehicle[{nm}].cog_height", self.cog_height,
                            f"must be well above the wheel centres ({self.wheel_radius} m)")

    def replace(self, **changes) -> "VehicleSpec":
        """A new vehicle with some fields changed (e.g. the spatial-only ones added to a library vehicle)."""
        import dataclasses

        return dataclasses.replace(self, **changes)

    @property
    def is_spatial(self) -> bool:
        """Whether the spatial-only fields are given (a vehicle for a spatial model)."""
        return self.track_width is not None

    @property
    def total_cog_height(self) -> float:
        """Spatial: centre-of-mass height of the whole vehicle (body + unsprung masses) above the road [m]."""
        mu = sum(a.unsprung_mass for a in self.axles)
        return float((self.body_mass * self.cog_height + mu * self.wheel_radius) / self.total_mass)

    @property
    def rollover_threshold(self) -> float:
        """Spatial: static rollover threshold of the rigid vehicle, lateral acceleration / g = b / (2 h)."""
        return float(self.track_width / (2.0 * self.total_cog_height))

    def friction(self, axle_index: int) -> float:
        """Spatial: tyre friction coefficient of an axle's wheels (inf: no limit)."""
        if self.tyre_friction is not None:
            return float(self.tyre_friction)
        mu = self.axles[axle_index].tyre_friction
        return float(mu) if mu is not None else math.inf

    @property
    def total_mass(self) -> float:
        return float(self.body_mass + sum(a.unsprung_mass for a in self.axles))

    @property
    def wheelbase(self) -> float:
        """Distance between the front and the rearmost axle [m]."""
        return float(self.axles[0].x - self.axles[-1].x)


def sprung_mass(*, name: str, mass: float, k: float, c: float = 0.0, k_longitudinal: float = 1.0e6,
                source: str = "") -> VehicleSpec:
    """Single sprung mass on a spring-damper touching the road (Yang & Yau 1997)."""
    return VehicleSpec(name=name, body_mass=mass, source=source,
                       axles=(AxleSpec(x=0.0, k_suspension=k, c_suspension=c, k_longitudinal=k_longitudinal),))


def quarter_car(*, name: str, body_mass: float, k_suspension: float, c_suspension: float,
                unsprung_mass: float, k_tyre: float, c_tyre: float = 0.0,
                k_longitudinal: float = 1.0e6, source: str = "") -> VehicleSpec:
    """Quarter car: sprung mass, suspension, unsprung mass, tyre."""
    return VehicleSpec(name=name, body_mass=body_mass, source=source,
                       axles=(AxleSpec(x=0.0, k_suspension=k_suspension, c_suspension=c_suspension,
                                       unsprung_mass=unsprung_mass, k_tyre=k_tyre, c_tyre=c_tyre,
                                       k_longitudinal=k_longitudinal),))


def half_car(*, name: str, body_mass: float, pitch_inertia: float, a_front: float, a_rear: float,
             k_suspension: Tuple[float, float], c_suspension: Tuple[float, float],
             unsprung_mass: Tuple[float, float], k_tyre: Tuple[float, float],
             c_tyre: Tuple[float, float] = (0.0, 0.0), k_longitudinal: float = 1.0e6,
             c_longitudinal: float = 0.0, tyre_friction: Optional[float] = 0.7,
             source: str = "") -> VehicleSpec:
    """Two-axle half car (bounce + pitch); ``a_front``/``a_rear`` are distances from the COM [m]."""
    check_positive(f"vehicle[{name}].a_front", a_front)
    check_positive(f"vehicle[{name}].a_rear", a_rear)
    axles = tuple(
        AxleSpec(x=x, k_suspension=k_suspension[i], c_suspension=c_suspension[i],
                 unsprung_mass=unsprung_mass[i], k_tyre=k_tyre[i] if unsprung_mass[i] > 0 else None,
                 c_tyre=c_tyre[i], k_longitudinal=k_longitudinal, c_longitudinal=c_longitudinal,
                 tyre_friction=tyre_friction)
        for i, x in enumerate((float(a_front), -float(a_rear))))
    return VehicleSpec(name=name, body_mass=body_mass, pitch_inertia=pitch_inertia, axles=axles, source=source)


def three_axle_truck(*, name: str, body_mass: float, pitch_inertia: float,
                     axle_x: Tuple[float, float, float],
                     k_suspension: Tuple[float, float, float], c_suspension: Tuple[float, float, float],
                     unsprung_mass: Tuple[float, float, float], k_tyre: Tuple[float, float, float],
                     c_tyre: Tuple[float, float, float] = (0.0, 0.0, 0.0),
                     k_longitudinal: float = 1.0e6, source: str = "") -> VehicleSpec:
    """Three-axle truck: steering axle and a tandem rear; ``axle_x`` from the COM, front first [m]."""
    axles = tuple(
        AxleSpec(x=float(axle_x[i]), k_suspension=k_suspension[i], c_suspension=c_suspension[i],
                 unsprung_mass=unsprung_mass[i], k_tyre=k_tyre[i] if unsprung_mass[i] > 0 else None,
                 c_tyre=c_tyre[i], k_longitudinal=k_longitudinal)
        for i in range(3))
    return VehicleSpec(name=name, body_mass=body_mass, pitch_inertia=pitch_inertia, axles=axles, source=source)
