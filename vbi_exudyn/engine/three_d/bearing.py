"""The law of one spatial bearing, from its support line's :class:`~vbi_exudyn.specs.deck.SupportSpec`
(engine-internal: the 3D substructure builder reads it)."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Tuple


@dataclass(frozen=True)
class BearingLaw:
    """What one spatial bearing does (engine-internal, from a support line's SupportSpec).

    ``kind``: 'fixed' / 'movable' (constraints only), 'elastomeric' (linear spring-dampers in x
    and z, ``kx`` / ``kz`` 0 where the direction is tied or free) or 'friction' (circular Coulomb
    surface, elastic with ``k_stick`` before sliding). ``x_tied`` / ``z_tied``: horizontal
    directions tied by a constraint; ``ky = 0``: vertically rigid.
    """

    kind: str
    x_tied: bool
    z_tied: bool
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
    rubber_thickness: Optional[float] = None  # [m] total rubber of a rubber bearing (shear strain)
    shear_strain_capacity: Optional[float] = None

    @property
    def vertical_rigid(self) -> bool:
        return self.ky <= 0.0

    def horizontal_constrained(self) -> Tuple[bool, bool]:
        """Whether x and z are tied by a constraint."""
        return self.x_tied, self.z_tied


def bearing_law(s, n: int = 1, *, dead_load: float = 0.0) -> BearingLaw:
    """The law of each of the ``n`` bearings of support line ``s`` (a SupportSpec); ``dead_load`` [N]:
    the deck weight tributary to the line, for a friction bearing given by its ``stick_displacement``
    (k_stick = mu N_dead / delta, as in the planar model)."""
    tr = s.transverse_kind
    kz, cz = s.transverse_spring
    common = dict(ky=s.ky / n, cy=s.cy / n, seat_length=s.seat_length, seat_width=s.seat_width,
                  rubber_thickness=s.rubber_thickness, shear_strain_capacity=s.shear_strain_capacity)
    if s.kind == "friction":
        k = s.k_stick if s.k_stick > 0 else s.mu * dead_load / s.stick_displacement
        return BearingLaw(kind="friction", x_tied=False, z_tied=tr == "fixed", mu=s.mu, k_stick=k / n, **common)
    x_spring = s.kind in ("elastomeric", "spring") and s.kx > 0
    if x_spring or tr == "spring":
        return BearingLaw(kind="elastomeric", x_tied=s.kind == "pinned", z_tied=tr == "fixed",
                          kx=s.kx / n if x_spring else 0.0, cx=s.cx / n if x_spring else 0.0,
                          kz=kz / n, cz=cz / n, **common)
    x_tied, z_tied = s.kind == "pinned", tr == "fixed"
    return BearingLaw(kind="fixed" if x_tied and z_tied else "movable", x_tied=x_tied, z_tied=z_tied, **common)
