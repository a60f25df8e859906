"""The law of one spatial bearing, from its support line's :class:`~vbi_exudyn.specs.deck.SupportSpec`
(engine-internal: the 3D substructure builder reads it).

Planar features carried over (issue 12 item 4), each by the planar law, never a copy:

* gap + stopper (shear key / movement limit): free within +-gap, then the stopper spring
  ``k_stopper`` per horizontal axis (the planar ``SupportSpec.gap`` convention; penalty impact
  spring after Maison & Kasai 1992, EESD 21, DesRoches & Muthukumar 2002, J. Struct. Eng. 128(7)).
  x always; z where the bearing is not a guide, see :func:`bearing_law`.
* lead-rubber / high-damping-rubber bearings with a bilinear law: in plan the coupled circular
  bilinear law :class:`vbi_exudyn.hysteresis.biaxial.CircularBilinear` (kinematic hardening with a
  circular yield surface, the isotropic 2D generalisation of the planar bilinear law: exactly it
  along a fixed direction; the bidirectional plasticity model of LRBs of Huang, Fenves, Whittaker &
  Constantinou 2000 / OpenSees ``elastomericBearingPlasticity`` in 3D). Its values come from the
  planar factories (JRA 2017 Part V; EN 15129:2009 §8.2 for the bilinear idealisation).
  The Bouc-Wen law is not carried over to plan yet (its bidirectional form, Park, Wen & Ang 1986,
  EESD 14; Nagarajaiah, Reinhorn & Constantinou 1991, J. Struct. Eng. 117(7), is not in
  :mod:`vbi_exudyn.hysteresis.biaxial`): a spatial model refuses it.
* uplift: none. Bearings are bilateral in both dimensions (the planar vertical support is a
  constraint or a linear spring-damper, engine/substructure.py): a tension in the bearing reads as
  a negative normal force, never as a lift-off.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Tuple

import numpy as np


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
    gap_x: Optional[float] = None   # [m] clearance of the stopper in x (None: no stopper)
    gap_z: Optional[float] = None   # [m] clearance of the stopper in z
    k_stopper: float = 0.0          # [N/m] stopper stiffness once a gap is closed (per bearing)
    plan_law: Optional[object] = None  # 'hysteretic': the bearing's CircularBilinear in x-z

    @property
    def has_stopper(self) -> bool:
        return self.gap_x is not None or self.gap_z is not None

    @property
    def vertical_rigid(self) -> bool:
        return self.ky <= 0.0

    def horizontal_constrained(self) -> Tuple[bool, bool]:
        """Whether x and z are tied by a constraint."""
        return self.x_tied, self.z_tied


def stopper_force(u, gap, k):
    """Force of a stopper with clearance ``gap`` [m] and stiffness ``k`` [N/m] at displacement ``u``:
    0 within +-gap, k (|u| - gap) beyond, with the sign of u (the planar stopper law,
    engine/substructure.py ``BearingMonitor.shear_from``; scalars or arrays)."""
    return np.sign(u) * k * np.maximum(np.abs(u) - gap, 0.0)


def plan_law(law, n: int = 1):
    """The bidirectional law of one of ``n`` rubber bearings of a line whose (planar, 1D) law is ``law``:
    a :class:`~vbi_exudyn.hysteresis.Bilinear` (k0, My, b) -> :class:`~vbi_exudyn.hysteresis.biaxial.
    CircularBilinear` (k0 / n, My / n, b). Other laws raise SpecError (no bidirectional form yet)."""
    from ...errors import SpecError
    from ...hysteresis import Bilinear
    from ...hysteresis.biaxial import CircularBilinear

    if type(law) is not Bilinear:
        raise SpecError("support.law", type(law).__name__,
                        "a spatial rubber bearing needs the bilinear law (law='bilinear'); the bidirectional "
                        "Bouc-Wen law (Park, Wen & Ang 1986) is not built yet")
    return CircularBilinear(k0=law.k0 / n, My=law.My / n, b=law.b)


def bearing_law(s, n: int = 1, *, dead_load: float = 0.0, k_stopper: float = 0.0) -> BearingLaw:
    """The law of each of the ``n`` bearings of support line ``s`` (a SupportSpec); ``dead_load`` [N]:
    the deck weight tributary to the line, for a friction bearing given by its ``stick_displacement``
    (k_stick = mu N_dead / delta, as in the planar model); ``k_stopper`` [N/m]: the line's stopper
    stiffness when the spec leaves it ``None`` (the planar default EA / deck length).

    ``gap`` acts in x as in planar (a fixed bearing is then free within +-gap: modelled by its key; a
    movable one has its movement limit). In z it acts where the bearing is not a guide: on a fixed
    (pinned) bearing whose z is keyed (``transverse='fixed'``: the key's clearance all round), and on
    a bearing free or elastic in z (``'free'`` / ``'spring'``: its transverse movement limit); a
    movable bearing guided in z (``transverse='fixed'``) stays tied. The two axes stop independently
    (a rectangular stop, not a circular one). Stiffness, strength and stopper stiffness are split
    equally between the ``n`` bearings."""
    hyst = s.kind in ("lead_rubber", "high_damping_rubber")
    # a rubber bearing's law acts in every direction of the plan unless a key ties z explicitly
    tr = (s.transverse or "spring") if hyst else s.transverse_kind
    kz, cz = (0.0, 0.0) if hyst else s.transverse_spring
    common = dict(ky=s.ky / n, cy=s.cy / n, seat_length=s.seat_length, seat_width=s.seat_width,
                  rubber_thickness=s.rubber_thickness, shear_strain_capacity=s.shear_strain_capacity)
    gx = s.gap
    gz = s.gap if s.gap is not None and (tr != "fixed" or s.kind == "pinned") else None
    if s.gap is not None:
        ks = float(s.k_stopper) if s.k_stopper is not None else float(k_stopper)
        common.update(gap_x=gx, gap_z=gz, k_stopper=ks / n)
    z_tied = tr == "fixed" and gz is None
    if hyst:
        return BearingLaw(kind="hysteretic", x_tied=False, z_tied=z_tied, plan_law=plan_law(s.law, n), **common)
    if s.kind == "friction":
        k = s.k_stick if s.k_stick > 0 else s.mu * dead_load / s.stick_displacement
        return BearingLaw(kind="friction", x_tied=False, z_tied=z_tied, mu=s.mu, k_stick=k / n, **common)
    x_spring = s.kind in ("elastomeric", "spring") and s.kx > 0
    x_tied = s.kind == "pinned" and gx is None
    if x_spring or tr == "spring":
        return BearingLaw(kind="elastomeric", x_tied=x_tied, z_tied=z_tied,
                          kx=s.kx / n if x_spring else 0.0, cx=s.cx / n if x_spring else 0.0,
                          kz=kz / n, cz=cz / n, **common)
    return BearingLaw(kind="fixed" if x_tied and z_tied else "movable", x_tied=x_tied, z_tied=z_tied, **common)
