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
  With the Bouc-Wen law (n = 2): the bidirectional Bouc-Wen model of Park, Wen & Ang 1986 (EESD
  14(4)), the LRB model of Nagarajaiah, Reinhorn & Constantinou 1991 (J. Struct. Eng. 117(7)),
  :class:`BidirectionalBoucWen` (the planar :class:`~vbi_exudyn.hysteresis.BoucWen` along a fixed
  direction).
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


@dataclass(frozen=True)
class BidirectionalBoucWen:
    """Bidirectional Bouc-Wen law in plan (Park, Wen & Ang 1986, EESD 14(4), n = 2; Nagarajaiah,
    Reinhorn & Constantinou 1991, J. Struct. Eng. 117(7), eq. 3)::

        F   = alpha k0 u + (1 - alpha) Fy z                  (u, z, F: 2-vectors in x-z)
        u_y dz = [I - Omega] du,  u_y = Fy / k0,
        Omega = [[z_x^2 c_x, z_x z_z c_z], [z_x z_z c_x, z_z^2 c_z]],  c_i = beta sgn(du_i z_i) + gamma

    (A = 1; beta, gamma named as the planar law, where beta multiplies the sign term). Along a fixed
    direction it is the planar :class:`~vbi_exudyn.hysteresis.BoucWen` with n = 2; with beta + gamma
    = 1, |z| saturates at 1 in every direction (the circular yield of the bidirectional models).

    Integration of a trial increment (committed u_c, z_c -> u): the straight path u_c -> u in
    ``m = ceil(|du| / (substep u_y))`` equal sub-steps of classical RK4 (sgn terms from the sub-step's
    direction and state); a deterministic function of the committed state and u, as the planar law.
    Limits: n = 2 only (Park, Wen & Ang's form; OpenSees ``elastomericBearingBoucWen`` in 3D
    generalises the exponent); no strength degradation, no coupling with the axial load.
    """

    k0: float
    Fy: float
    alpha: float
    beta: float = 0.5
    gamma: float = 0.5
    substep: float = 0.05

    @property
    def u_y(self) -> float:
        return self.Fy / self.k0

    def trial(self, rows):
        """Scalar trial from the committed ``rows`` = [u_x, u_z, z_x, z_z]: (u_x, u_z) -> (F_x, F_z, z_x, z_z)."""
        uy, b, g, h = self.u_y, self.beta, self.gamma, self.substep * self.u_y
        ka, kh = self.alpha * self.k0, (1.0 - self.alpha) * self.Fy

        def rate(zx, zz, dx, dz):
            cx = b * (1.0 if dx * zx > 0 else -1.0 if dx * zx < 0 else 0.0) + g
            cz = b * (1.0 if dz * zz > 0 else -1.0 if dz * zz < 0 else 0.0) + g
            return ((dx - zx * zx * cx * dx - zx * zz * cz * dz) / uy,
                    (dz - zx * zz * cx * dx - zz * zz * cz * dz) / uy)

        def trial(ux, uz):
            zx, zz = rows[2], rows[3]
            dx, dz = ux - rows[0], uz - rows[1]
            du = (dx * dx + dz * dz) ** 0.5
            if du > 0.0:
                m = int(du / h - 1e-7) + 1
                dx, dz = dx / m, dz / m
                for _ in range(m):
                    k1 = rate(zx, zz, dx, dz)
                    k2 = rate(zx + 0.5 * k1[0], zz + 0.5 * k1[1], dx, dz)
                    k3 = rate(zx + 0.5 * k2[0], zz + 0.5 * k2[1], dx, dz)
                    k4 = rate(zx + k3[0], zz + k3[1], dx, dz)
                    zx += (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]) / 6.0
                    zz += (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]) / 6.0
            return ka * ux + kh * zx, ka * uz + kh * zz, zx, zz

        return trial


def plan_law(law, n: int = 1):
    """The bidirectional law of one of ``n`` rubber bearings of a line whose (planar, 1D) law is ``law``:
    a :class:`~vbi_exudyn.hysteresis.Bilinear` (k0, My, b) -> :class:`~vbi_exudyn.hysteresis.biaxial.
    CircularBilinear` (k0 / n, My / n, b); a :class:`~vbi_exudyn.hysteresis.BoucWen` with n = 2 ->
    :class:`BidirectionalBoucWen` (k0 / n, My / n, alpha, beta, gamma). Other laws raise SpecError."""
    from ...errors import SpecError
    from ...hysteresis import Bilinear, BoucWen
    from ...hysteresis.biaxial import CircularBilinear

    if type(law) is Bilinear:
        return CircularBilinear(k0=law.k0 / n, My=law.My / n, b=law.b)
    if type(law) is BoucWen and law.n == 2.0:
        return BidirectionalBoucWen(k0=law.k0 / n, Fy=law.My / n, alpha=law.alpha, beta=law.beta, gamma=law.gamma,
                                    substep=min(float(getattr(law, "substep", 0.05)), 0.05))
    raise SpecError("support.law", law, "a spatial rubber bearing needs a bilinear law or a Bouc-Wen law with n = 2 "
                    "(the bidirectional form of Park, Wen & Ang 1986)")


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
