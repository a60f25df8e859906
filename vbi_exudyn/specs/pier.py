"""Pier specification: a column from its base (on the ground) up to the bearing (SI units).

Spatial piers (``DeckSpec(space='spatial')``) follow the shared axes: x longitudinal, y vertical
up, z transverse. A pier stands at a plan position (x, z = 0) from its base at
``deck_level - height`` up to its cap at ``deck_level``. Hinge laws name the plane of bending:
``hinge`` is the longitudinal-plane hinge (moment about z, the cap moves in x: the planar hinge),
``hinge_transverse`` the transverse one (moment about x, the cap moves in z). Rotations are
right-handed: a positive rotation about z moves the cap towards -x, a positive rotation about x
moves it towards +z.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Tuple

from ..errors import SpecError, check_nonnegative, check_positive
from ._space import reject_spatial

PIER_KINDS = ("flexible", "rigid")
#: spatial-only fields of a PierSpec
PIER_SPATIAL_FIELDS = ("hinge_transverse", "biaxial_hinge", "cap_inertia", "torsional_inertia_per_length",
                       "EI_transverse", "GJ", "GA")


def _check_law(field: str, law) -> None:
    from ..hysteresis.base import HysteresisLaw

    if law is not None and not isinstance(law, HysteresisLaw):
        raise SpecError(field, law, "must be a vbi_exudyn.hysteresis law (Elastic, Bilinear, Takeda, BoucWen)")


@dataclass(frozen=True)
class PierCapacity:
    """Deformation capacities of a pier, used to classify its damage after a run.

    Filled by :func:`vbi_exudyn.sections.pier_from_section` / :func:`vbi_exudyn.sections.design_pier`
    (Priestley, Calvi & Kowalsky 2007; JRA Part V), or given by hand.

    Parameters
    ----------
    drift_yield : float
        Yield drift ratio Delta_y / H (pier top relative to its base), > 0.
    drift_ultimate : float
        Ultimate (damage-control) drift ratio Delta_u / H, > ``drift_yield``.
    allowable_ductility : float
        Allowable displacement ductility mu_a >= 1 (JRA V: mu_a = 1 + (mu_u - 1)/alpha).
    rotation_yield : float
        Yield rotation of the base hinge law [rad] (the denominator of the rotation ductility).
    rotation_ultimate : float, optional
        Hinge rotation at which strength degradation starts [rad].
    """

    drift_yield: float
    drift_ultimate: float
    allowable_ductility: float
    rotation_yield: float
    rotation_ultimate: Optional[float] = None

    def __post_init__(self):
        check_positive("capacity.drift_yield", self.drift_yield)
        check_positive("capacity.drift_ultimate", self.drift_ultimate)
        check_positive("capacity.rotation_yield", self.rotation_yield)
        if self.drift_ultimate <= self.drift_yield:
            raise SpecError("capacity.drift_ultimate", self.drift_ultimate,
                            f"must exceed drift_yield = {self.drift_yield:g}")
        mu_u = self.drift_ultimate / self.drift_yield
        a = check_positive("capacity.allowable_ductility", self.allowable_ductility)
        if not 1.0 <= a <= mu_u:
            raise SpecError("capacity.allowable_ductility", self.allowable_ductility,
                            f"must lie in [1, drift_ultimate/drift_yield = {mu_u:.4g}]")
        if self.rotation_ultimate is not None:
            check_positive("capacity.rotation_ultimate", self.rotation_ultimate)

    @property
    def drift_allowable(self) -> float:
        """Allowable drift ratio mu_a * drift_yield."""
        return self.allowable_ductility * self.drift_yield


@dataclass(frozen=True)
class PierSpec:
    """A single-column pier under a support line.

    Parameters
    ----------
    height : float
        Base to bearing [m]; the base is at y = -height below the deck axis.
    EI, EA : float
        Column bending [N m^2] and axial [N] stiffness (flexible piers; for a
        rigid pier EI only sets the reported reference frequency).
    mass_per_length : float
        Column mass [kg/m].
    cap_mass : float
        Pier cap (and bearing) mass [kg] lumped at the top.
    hinge : hysteresis law, optional
        Moment-rotation law of the base plastic hinge
        (:mod:`vbi_exudyn.hysteresis`: Elastic, Bilinear, Takeda, BoucWen);
        ``None`` is a fixed base.
    kind : {'flexible', 'rigid'}
        ``flexible``: ANCF Cable2D column elements; ``rigid``: a rigid body
        rotating about its base hinge (needs a hinge).
    elements : int
        Column elements (flexible piers).
    damping_ratio : float
        Stiffness-proportional damping ratio of the column at its first
        cantilever frequency (flexible piers); the base hinge is undamped.
        Ignored when ``Scenario.damping`` (:class:`DampingSpec`) is given.
    name : str, optional
    capacity : PierCapacity, optional
        Deformation capacities; when given, runs report ``Results.meta["piers"][name]`` (drift,
        displacement and rotation ductility, residual plastic rotation and drift, damage state).

    Spatial-only (an error under a planar deck). In a spatial model ``EI`` is the bending
    stiffness in the x-y plane (about z), ``hinge`` the longitudinal-plane base hinge, ``kind``
    ``'rigid'`` is one rigid body rotating about its base hinges (yaw on a GJ / height spring,
    or fixed; a missing hinge law fixes that base rotation, and it has no viscous damping:
    ``damping_ratio`` must be 0), ``'flexible'`` an ANCF beam column (``elements`` linear
    shear-deformable elements: 16 give the cantilever frequencies within 0.05 %) with the
    hinges on its base cross-section slopes.

    hinge_transverse : hysteresis law, optional
        Base hinge law for the moment about x (transverse bending); ``None`` fixes that
        rotation. Uncoupled from ``hinge``: each direction has its own state.
    biaxial_hinge : CircularBilinear, optional
        Coupled base hinge (:class:`vbi_exudyn.hysteresis.biaxial.CircularBilinear`,
        circular yield surface) acting on both base rotations; excludes ``hinge`` and
        ``hinge_transverse``.
    cap_inertia : tuple of 3 float
        Rotary inertia of the cap about its own centre [kg m^2], about (x, y, z). A flexible
        pier's cap (a mass matrix on the top node's cross-section vectors) uses J_x and J_z;
        its yaw inertia is then J_x + J_z.
    torsional_inertia_per_length : float
        Mass moment of inertia of the column section about the column axis per length
        [kg m] (only the yaw inertia; the rigid pier has its yaw fixed without ``GJ``).
    EI_transverse : float
        Column bending stiffness in the y-z plane (about x) [N m^2]; needed by flexible
        spatial piers, and used for reference frequencies.
    GJ : float, optional
        Torsional stiffness [N m^2] (flexible spatial piers need it). A rigid pier with
        ``GJ`` gets a linear yaw spring GJ / height at its base; without it the yaw is fixed.
    GA : float, optional
        Shear stiffness [N] of a flexible spatial column; default nearly shear-rigid,
        EI (1.875 / height)^2 / GA = 1e-3 (stiffer values make linear elements lock).
    """

    height: float
    EI: float
    EA: float
    mass_per_length: float
    cap_mass: float = 0.0
    hinge: Optional[object] = None
    kind: str = "flexible"
    elements: int = 4
    damping_ratio: float = 0.0
    name: Optional[str] = None
    capacity: Optional[PierCapacity] = None
    hinge_transverse: Optional[object] = None
    biaxial_hinge: Optional[object] = None
    cap_inertia: Tuple[float, float, float] = (0.0, 0.0, 0.0)
    torsional_inertia_per_length: float = 0.0
    EI_transverse: Optional[float] = None
    GJ: Optional[float] = None
    GA: Optional[float] = None

    def __post_init__(self):
        check_positive("pier.height", self.height)
        check_positive("pier.EI", self.EI)
        check_positive("pier.EA", self.EA)
        check_positive("pier.mass_per_length", self.mass_per_length)
        check_nonnegative("pier.cap_mass", self.cap_mass)
        check_nonnegative("pier.damping_ratio", self.damping_ratio)
        if self.damping_ratio >= 1:
            raise SpecError("pier.damping_ratio", self.damping_ratio, "must be < 1 (a ratio)")
        if self.kind not in PIER_KINDS:
            raise SpecError("pier.kind", self.kind, f"must be one of {PIER_KINDS}")
        if int(self.elements) != self.elements or self.elements < 1:
            raise SpecError("pier.elements", self.elements, "must be an integer >= 1")
        if self.kind == "rigid" and self.hinge is None and self.hinge_transverse is None and self.biaxial_hinge is None:
            raise SpecError("pier.hinge", None, "a rigid pier needs a base hinge law")
        if self.hinge is not None and not hasattr(self.hinge, "k0") and not hasattr(self.hinge, "k"):
            raise SpecError("pier.hinge", self.hinge, "must be a hysteresis law (vbi_exudyn.hysteresis)")
        if self.capacity is not None and not isinstance(self.capacity, PierCapacity):
            raise SpecError("pier.capacity", self.capacity, "must be a PierCapacity")
        # spatial-only fields: their values (whether they may be given is the deck's check)
        check_nonnegative("pier.torsional_inertia_per_length", self.torsional_inertia_per_length)
        ci = tuple(self.cap_inertia) if not isinstance(self.cap_inertia, (int, float)) else (self.cap_inertia,)
        if len(ci) != 3:
            raise SpecError("pier.cap_inertia", self.cap_inertia, "needs 3 values (about x, y, z) [kg m^2]")
        for k, c in zip("xyz", ci):
            check_nonnegative(f"pier.cap_inertia[{k}]", c)
        object.__setattr__(self, "cap_inertia", tuple(float(c) for c in ci))
        _check_law("pier.hinge_transverse", self.hinge_transverse)
        if self.biaxial_hinge is not None:
            if not hasattr(self.biaxial_hinge, "radial_return"):
                raise SpecError("pier.biaxial_hinge", self.biaxial_hinge,
                                "must be a vbi_exudyn.hysteresis.biaxial.CircularBilinear")
            if self.hinge is not None or self.hinge_transverse is not None:
                raise SpecError("pier.biaxial_hinge", self.biaxial_hinge, "excludes hinge and hinge_transverse")
        for f in ("EI_transverse", "GJ", "GA"):
            if getattr(self, f) is not None:
                check_positive(f"pier.{f}", getattr(self, f))

    def check_planar(self, where: str = "pier") -> None:
        """SpecError naming the first spatial-only field given (the pier stands under a planar deck)."""
        reject_spatial(where, self, PIER_SPATIAL_FIELDS)

    def check_spatial(self, where: str = "pier") -> None:
        """The checks of a pier under a spatial deck."""
        if self.kind == "rigid" and self.damping_ratio > 0:
            raise SpecError(f"{where}.damping_ratio", self.damping_ratio, "a rigid pier has no viscous damping; use 0")
        if self.kind == "flexible":
            for f in ("EI_transverse", "GJ"):
                if getattr(self, f) is None:
                    raise SpecError(f"{where}.{f}", None, "a flexible spatial pier needs it")

    @property
    def mass(self) -> float:
        return self.mass_per_length * self.height + self.cap_mass

    @property
    def cantilever_frequency(self) -> float:
        """First frequency [Hz] of the fixed-base cantilever with its cap mass (Rayleigh)."""
        k = 3.0 * self.EI / self.height**3
        m_eff = self.cap_mass + 0.2357 * self.mass_per_length * self.height
        return math.sqrt(k / m_eff) / (2.0 * math.pi)

    @property
    def stiffness_damping_coefficient(self) -> float:
        """beta [s] of the column damping C = beta K at the lowest cantilever frequency (spatial: of both planes)."""
        if self.EI_transverse is None:
            return 2.0 * self.damping_ratio / (2.0 * math.pi * self.cantilever_frequency)
        if self.damping_ratio == 0.0:
            return 0.0
        return 2.0 * self.damping_ratio / (2.0 * math.pi * min(self.cantilever_frequencies()))

    # ------------------------------------------------------------------ spatial
    @property
    def shear_stiffness(self) -> float:
        """GA [N] of a flexible spatial column (given, or nearly shear-rigid)."""
        if self.GA is not None:
            return float(self.GA)
        return 1.0e3 * max(self.EI, self.EI_transverse) * (1.875 / self.height) ** 2

    def cantilever_frequencies(self) -> Tuple[float, float]:
        """Fixed-base cantilever frequencies [Hz] with the cap mass (Rayleigh), (longitudinal, transverse)."""
        m_eff = self.cap_mass + 0.2357 * self.mass_per_length * self.height
        return tuple(math.sqrt(3.0 * EI / self.height**3 / m_eff) / (2.0 * math.pi)
                     for EI in (self.EI, self.EI_transverse))

    @property
    def column_mass(self) -> float:
        return self.mass_per_length * self.height

    @property
    def has_hinge(self) -> bool:
        return self.hinge is not None or self.hinge_transverse is not None or self.biaxial_hinge is not None

    def base_inertia(self) -> Tuple[float, float, float]:
        """Rigid spatial pier rotary inertia about the base point [kg m^2], about (x, y, z)."""
        H, mc, cap = self.height, self.column_mass, self.cap_mass
        jx, jy, jz = self.cap_inertia
        bend = mc * H**2 / 3.0 + cap * H**2
        return (bend + jx, self.torsional_inertia_per_length * H + jy, bend + jz)

    def rigid_frequencies(self, top_mass: float = 0.0) -> Tuple[float, float]:
        """Linear frequencies [Hz] of the rigid spatial pier on its elastic hinges (longitudinal, transverse).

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

        hx = self.biaxial_hinge if self.biaxial_hinge is not None else self.hinge_transverse
        hz = self.biaxial_hinge if self.biaxial_hinge is not None else self.hinge
        return f(hz, jz), f(hx, jx)
