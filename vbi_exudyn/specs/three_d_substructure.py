"""3D pier and bearing specifications (SI units: m, kg, N, rad).

Axes follow the shared 3D convention: x longitudinal, y vertical up, z
transverse. A pier stands at a plan position (x, z = 0) from its base at
``deck_level - height`` up to its cap at ``deck_level``. Hinge laws name the
axis of the moment: ``hinge_x`` is the moment about x (transverse bending, the
cap moves in z), ``hinge_z`` the moment about z (longitudinal bending, the cap
moves in x). Rotations are right-handed: a positive rotation about z moves the
cap towards -x, a positive rotation about x moves it towards +z.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Tuple

from ..errors import SpecError, check_nonnegative, check_positive
from ..hysteresis.base import HysteresisLaw
from .deck import JRA_SHEAR_STRAIN_CAPACITY

PIER3D_KINDS = ("rigid", "flexible")
SUPPORT3D_KINDS = ("fixed", "movable", "elastomeric", "friction")
FREE_DIRECTIONS = ("x", "z", "xz")


def _check_law(field: str, law) -> None:
    if law is not None and not isinstance(law, HysteresisLaw):
        raise SpecError(field, law, "must be a vbi_exudyn.hysteresis law (Elastic, Bilinear, Takeda, BoucWen)")


@dataclass(frozen=True)
class Pier3DSpec:
    """A single-column pier with a biaxial base hinge under a 3D deck.

    Parameters
    ----------
    height : float
        Base to cap (bearing level) [m].
    mass_per_length : float
        Column mass [kg/m].
    cap_mass : float
        Pier cap mass [kg], lumped at the top.
    cap_inertia : tuple of 3 float
        Rotary inertia of the cap about its own centre [kg m^2], about (x, y, z).
        A flexible pier's cap (a mass matrix on the top node's cross-section
        vectors) uses J_x and J_z; its yaw inertia is then J_x + J_z.
    torsional_inertia_per_length : float
        Mass moment of inertia of the column section about the column axis per
        length [kg m] (only the yaw inertia; the rigid pier has its yaw fixed).
    hinge_x, hinge_z : hysteresis law, optional
        Base hinge laws for the moment about x (transverse) and about z
        (longitudinal) from :mod:`vbi_exudyn.hysteresis`; ``None`` fixes that
        base rotation. Uncoupled: each direction has its own state.
    biaxial_hinge : CircularBilinear, optional
        Coupled base hinge (:class:`vbi_exudyn.hysteresis.biaxial.CircularBilinear`,
        circular yield surface) acting on both base rotations; excludes
        ``hinge_x`` and ``hinge_z``.
    kind : {'rigid', 'flexible'}
        ``rigid``: one rigid body rotating about its base hinges (yaw on a GJ / height
        spring, or fixed). ``flexible``: an ANCF beam column (``elements`` linear
        shear-deformable elements) with the hinges on its base cross-section slopes.
    EI_longitudinal, EI_transverse : float, optional
        Column bending stiffness [N m^2] for bending in the x-y plane (about z)
        and in the y-z plane (about x); needed by flexible piers, and used for
        reference frequencies.
    GA : float, optional
        Shear stiffness [N] of a flexible column; default nearly shear-rigid,
        EI (1.875 / height)^2 / GA = 1e-3 (stiffer values make linear elements lock).
    EA, GJ : float, optional
        Axial [N] and torsional [N m^2] stiffness (flexible piers). A rigid pier
        with ``GJ`` gets a linear yaw spring GJ / height at its base; without it
        the yaw is fixed.
    elements : int
        Column elements (flexible piers): the ANCF beam interpolates linearly,
        16 give the cantilever frequencies within 0.05 %.
    damping_ratio : float
        Stiffness-proportional damping ratio of a flexible column at its lowest
        fixed-base cantilever frequency; a rigid pier has no viscous damping
        (its hinges dissipate hysteretically), so it must be 0 there.
    capacity : PierCapacity, optional
        Deformation capacities (the planar ``PierSpec.capacity``, e.g. from
        :func:`vbi_exudyn.sections.design_pier`): ``Results.meta["piers"]`` assesses the pier in
        the longitudinal plane and, in ``["transverse"]``, in the transverse plane with the same
        capacity (a circular column).
    """

    height: float
    mass_per_length: float
    cap_mass: float = 0.0
    cap_inertia: Tuple[float, float, float] = (0.0, 0.0, 0.0)
    torsional_inertia_per_length: float = 0.0
    hinge_x: Optional[object] = None
    hinge_z: Optional[object] = None
    biaxial_hinge: Optional[object] = None
    kind: str = "rigid"
    EI_longitudinal: Optional[float] = None
    EI_transverse: Optional[float] = None
    EA: Optional[float] = None
    GJ: Optional[float] = None
    GA: Optional[float] = None
    elements: int = 16
    damping_ratio: float = 0.0
    capacity: Optional[object] = None

    def __post_init__(self):
        check_positive("pier.height", self.height)
        check_positive("pier.mass_per_length", self.mass_per_length)
        check_nonnegative("pier.cap_mass", self.cap_mass)
        check_nonnegative("pier.torsional_inertia_per_length", self.torsional_inertia_per_length)
        ci = tuple(self.cap_inertia) if not isinstance(self.cap_inertia, (int, float)) else (self.cap_inertia,)
        if len(ci) != 3:
            raise SpecError("pier.cap_inertia", self.cap_inertia, "needs 3 values (about x, y, z) [kg m^2]")
        for k, c in zip("xyz", ci):
            check_nonnegative(f"pier.cap_inertia[{k}]", c)
        object.__setattr__(self, "cap_inertia", tuple(float(c) for c in ci))
        if self.kind not in PIER3D_KINDS:
            raise SpecError("pier.kind", self.kind, f"must be one of {PIER3D_KINDS}")
        _check_law("pier.hinge_x", self.hinge_x)
        _check_law("pier.hinge_z", self.hinge_z)
        if self.biaxial_hinge is not None:
            if not hasattr(self.biaxial_hinge, "radial_return"):
                raise SpecError("pier.biaxial_hinge", self.biaxial_hinge,
                                "must be a vbi_exudyn.hysteresis.biaxial.CircularBilinear")
            if self.hinge_x is not None or self.hinge_z is not None:
                raise SpecError("pier.biaxial_hinge", self.biaxial_hinge, "excludes hinge_x and hinge_z")
        for f in ("EI_longitudinal", "EI_transverse", "EA", "GJ", "GA"):
            if getattr(self, f) is not None:
                check_positive(f"pier.{f}", getattr(self, f))
        if int(self.elements) != self.elements or self.elements < 1:
            raise SpecError("pier.elements", self.elements, "must be an integer >= 1")
        check_nonnegative("pier.damping_ratio", self.damping_ratio)
        from .pier import PierCapacity

        if self.capacity is not None and not isinstance(self.capacity, PierCapacity):
            raise SpecError("pier.capacity", self.capacity, "must be a vbi_exudyn.PierCapacity")
        if self.damping_ratio >= 1:
            raise SpecError("pier.damping_ratio", self.damping_ratio, "must be < 1 (a ratio)")
        if self.kind == "rigid" and self.damping_ratio > 0:
            raise SpecError("pier.damping_ratio", self.damping_ratio, "a rigid pier has no viscous damping; use 0")
        if self.kind == "flexible":
            for f in ("EI_longitudinal", "EI_transverse", "EA", "GJ"):
                if getattr(self, f) is None:
                    raise SpecError(f"pier.{f}", None, "a flexible pier needs it")

    @property
    def shear_stiffness(self) -> float:
        """GA [N] of a flexible column (given, or nearly shear-rigid)."""
        if self.GA is not None:
            return float(self.GA)
        return 1.0e3 * max(self.EI_longitudinal, self.EI_transverse) * (1.875 / self.height) ** 2

    def cantilever_frequencies(self) -> Tuple[float, float]:
        """Fixed-base cantilever frequencies [Hz] with the cap mass (Rayleigh), (longitudinal, transverse)."""
        m_eff = self.cap_mass + 0.2357 * self.mass_per_length * self.height
        return tuple(math.sqrt(3.0 * EI / self.height**3 / m_eff) / (2.0 * math.pi)
                     for EI in (self.EI_longitudinal, self.EI_transverse))

    @property
    def stiffness_damping_coefficient(self) -> float:
        """beta [s] of the column damping C = beta K (flexible piers)."""
        if self.damping_ratio == 0.0:
            return 0.0
        return 2.0 * self.damping_ratio / (2.0 * math.pi * min(self.cantilever_frequencies()))

    @property
    def column_mass(self) -> float:
        return self.mass_per_length * self.height

    @property
    def mass(self) -> float:
        """Column plus cap mass [kg]."""
        return self.column_mass + self.cap_mass

    @property
    def has_hinge(self) -> bool:
        return self.hinge_x is not None or self.hinge_z is not None or self.biaxial_hinge is not None

    def base_inertia(self) -> Tuple[float, float, float]:
        """Rigid pier rotary inertia about the base point [kg m^2], about (x, y, z)."""
        H, mc, cap = self.height, self.column_mass, self.cap_mass
        jx, jy, jz = self.cap_inertia
        bend = mc * H**2 / 3.0 + cap * H**2
        return (bend + jx, self.torsional_inertia_per_length * H + jy, bend + jz)

    def rigid_frequencies(self, top_mass: float = 0.0) -> Tuple[float, float]:
        """Linear frequencies [Hz] of the rigid pier on its elastic hinges (longitudinal, transverse).

        ``top_mass`` is a mass [kg] carried at the cap (e.g. a deck on a fixed
        bearing). Uses the hinges' initial stiffness; ``nan`` for a fixed direction.
        """
        jx, _, jz = self.base_inertia()
        H = self.height

        def f(law, j):
            if law is None:
                return math.nan
            k = getattr(law, "k0", None) or getattr(law, "k", None)
            return math.sqrt(k / (j + top_mass * H**2)) / (2.0 * math.pi)

        hx = self.biaxial_hinge if self.biaxial_hinge is not None else self.hinge_x
        hz = self.biaxial_hinge if self.biaxial_hinge is not None else self.hinge_z
        return f(hz, jz), f(hx, jx)


@dataclass(frozen=True)
class Support3DSpec:
    """A 3D bearing between the deck and a pier cap (or the ground at an abutment).

    Parameters
    ----------
    kind : {'fixed', 'movable', 'elastomeric', 'friction'}
        ``fixed``: x, y, z tied (rotations free). ``movable``: y tied, free in
        the horizontal direction(s) named by ``free``. ``elastomeric``: shear
        spring-dampers ``kx``/``cx`` and ``kz``/``cz``. ``friction``: a
        circular Coulomb surface |V| <= mu N with a combined sliding direction,
        elastic up to sliding with ``k_stick`` in every horizontal direction.
    free : {'x', 'z', 'xz'}
        Free horizontal direction(s) of a movable bearing.
    kx, kz : float
        Shear stiffness [N/m] in x and z (elastomeric).
    cx, cz : float
        Shear damping [N s/m] in x and z (elastomeric).
    ky, cy : float
        Vertical stiffness [N/m] and damping [N s/m]; ``ky = 0`` is a rigid
        vertical support (a constraint). Bearings are bilateral: they hold in
        tension (the normal force then reads negative; a friction bearing then
        has no slip resistance) and never lift off.
    mu : float
        Friction coefficient (friction).
    k_stick : float
        Elastic stiffness [N/m] before sliding (friction).
    seat_length, seat_width : float, optional
        Longitudinal (x) and transverse (z) seat: a relative displacement beyond
        it is flagged as unseating.
    rubber_thickness : float, optional
        Total rubber thickness t_r [m] (the planar ``SupportSpec`` field): the channel
        ``bearing/<b>/shear_strain`` = |(u_x, u_z)| / t_r and its peak against
        ``shear_strain_capacity`` in ``Results.meta["bearings"]``.
    shear_strain_capacity : float
        Allowable rubber shear strain (default 2.5 = 250 %, JRA Level 2).
    """

    kind: str = "fixed"
    free: str = "x"
    kx: float = 0.0
    kz: float = 0.0
    cx: float = 0.0
    cz: float = 0.0
    ky: float = 0.0
    cy: float = 0.0
    mu: float = 0.0
    k_stick: float = 0.0
    seat_length: Optional[float] = None
    seat_width: Optional[float] = None
    rubber_thickness: Optional[float] = None
    shear_strain_capacity: float = JRA_SHEAR_STRAIN_CAPACITY

    def __post_init__(self):
        if self.kind not in SUPPORT3D_KINDS:
            raise SpecError("support.kind", self.kind, f"must be one of {SUPPORT3D_KINDS}")
        if self.free not in FREE_DIRECTIONS:
            raise SpecError("support.free", self.free, f"must be one of {FREE_DIRECTIONS}")
        for f in ("kx", "kz", "cx", "cz", "ky", "cy", "mu", "k_stick"):
            check_nonnegative(f"support.{f}", getattr(self, f))
        if self.kind == "elastomeric":
            if self.kx <= 0:
                raise SpecError("support.kx", self.kx, "an elastomeric bearing needs a shear stiffness > 0")
            if self.kz <= 0:
                raise SpecError("support.kz", self.kz, "an elastomeric bearing needs a shear stiffness > 0")
        if self.kind == "friction":
            if self.mu <= 0:
                raise SpecError("support.mu", self.mu, "a friction bearing needs mu > 0")
            if self.k_stick <= 0:
                raise SpecError("support.k_stick", self.k_stick, "a friction bearing needs k_stick > 0")
        if self.cy > 0 and self.ky <= 0:
            raise SpecError("support.cy", self.cy, "vertical damping needs a vertical stiffness ky > 0")
        for f in ("seat_length", "seat_width"):
            if getattr(self, f) is not None:
                check_positive(f"support.{f}", getattr(self, f))
        if self.rubber_thickness is not None:
            check_positive("support.rubber_thickness", self.rubber_thickness)
        check_positive("support.shear_strain_capacity", self.shear_strain_capacity)

    @property
    def vertical_rigid(self) -> bool:
        return self.ky <= 0.0

    def horizontal_constrained(self) -> Tuple[bool, bool]:
        """Whether x and z are tied by a constraint."""
        if self.kind == "fixed":
            return True, True
        if self.kind == "movable":
            return "x" not in self.free, "z" not in self.free
        return False, False


def fixed_bearing_3d(**kw) -> Support3DSpec:
    """Fixed bearing: x, y and z tied, rotations free."""
    return Support3DSpec(kind="fixed", **kw)


def movable_bearing_3d(*, free: str = "x", **kw) -> Support3DSpec:
    """Movable bearing: y tied, free in ``free`` ('x', 'z' or 'xz'), tied in the other horizontal direction."""
    return Support3DSpec(kind="movable", free=free, **kw)


def elastomeric_bearing_3d(*, kx: float, kz: float, cx: float = 0.0, cz: float = 0.0, **kw) -> Support3DSpec:
    """Elastomeric bearing: linear shear spring-dampers in x and z."""
    return Support3DSpec(kind="elastomeric", kx=kx, kz=kz, cx=cx, cz=cz, **kw)


def friction_bearing_3d(*, mu: float, k_stick: float, **kw) -> Support3DSpec:
    """Sliding bearing on a circular Coulomb surface |V| <= mu N(t)."""
    return Support3DSpec(kind="friction", mu=mu, k_stick=k_stick, **kw)
