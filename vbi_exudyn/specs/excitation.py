"""Support excitation by ground motion (absolute formulation: the supports move with the ground)."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping, Optional

import numpy as np

from ..errors import SpecError, check_nonnegative, check_positive

#: spatial-only fields of a GroundExcitation
GROUND_SPATIAL_FIELDS = ("transverse", "incidence_deg")


def _check_motion(field_name, gm):
    if gm is None:
        return
    if not (hasattr(gm, "at") and hasattr(gm, "duration")):
        raise SpecError(field_name, gm, "must be a GroundMotion (vbi_exudyn.records)")


@dataclass(frozen=True)
class GroundExcitation:
    """Ground motion of one support group.

    Parameters
    ----------
    longitudinal, vertical : GroundMotion, optional
        Accelerations in m/s^2 (x along the deck, y up).
    delay : float
        [s] the group starts moving this much later (wave passage).
    transverse : GroundMotion, optional
        Spatial only: the record's second horizontal component. ``longitudinal`` and
        ``transverse`` are the two horizontal components (H1, H2); they act along the bridge
        axes x and z at ``incidence_deg = 0``.
    incidence_deg : float, optional
        Spatial only: angle theta in [0, 360] degrees measured in plan from +x towards +z; H1
        acts along (cos theta, 0, sin theta) and H2 along (-sin theta, 0, cos theta):
        u_x = H1 cos theta - H2 sin theta, u_z = H1 sin theta + H2 cos theta (default 0).
    """

    longitudinal: Optional[object] = None
    vertical: Optional[object] = None
    delay: float = 0.0
    transverse: Optional[object] = None
    incidence_deg: Optional[float] = None

    def __post_init__(self):
        _check_motion("excitation.longitudinal", self.longitudinal)
        _check_motion("excitation.vertical", self.vertical)
        _check_motion("excitation.transverse", self.transverse)
        check_nonnegative("excitation.delay", self.delay)
        if self.longitudinal is None and self.vertical is None and self.transverse is None:
            raise SpecError("excitation", None, "give a longitudinal and/or vertical ground motion")
        if self.incidence_deg is not None:
            try:
                th = float(self.incidence_deg)
            except (TypeError, ValueError):
                raise SpecError("excitation.incidence_deg", self.incidence_deg, "must be a number") from None
            if not (0.0 <= th <= 360.0):
                raise SpecError("excitation.incidence_deg", self.incidence_deg, "must be within 0-360 degrees")

    @property
    def components(self):
        """(name, GroundMotion) of the given components."""
        return tuple((c, gm) for c, gm in (("longitudinal", self.longitudinal), ("vertical", self.vertical),
                                           ("transverse", self.transverse)) if gm is not None)

    def displacement(self, t: np.ndarray):
        """Ground displacement (u_x, u_y) [m] at times t [s]."""
        tt = np.asarray(t, dtype=float) - self.delay
        ux = self.longitudinal.at(tt).disp if self.longitudinal is not None else np.zeros_like(tt)
        uy = self.vertical.at(tt).disp if self.vertical is not None else np.zeros_like(tt)
        return ux, uy

    def acceleration(self, t: np.ndarray):
        tt = np.asarray(t, dtype=float) - self.delay
        ax = self.longitudinal.at(tt).acc if self.longitudinal is not None else np.zeros_like(tt)
        ay = self.vertical.at(tt).acc if self.vertical is not None else np.zeros_like(tt)
        return ax, ay

    def end_time(self) -> float:
        ends = [gm.duration + self.delay for gm in (self.longitudinal, self.vertical, self.transverse) if gm is not None]
        return min(ends)

    def _spatial(self, t, what):
        tt = np.asarray(t, dtype=float) - self.delay
        out = []
        for gm in (self.longitudinal, self.transverse, self.vertical):
            out.append(getattr(gm.at(tt), what) if gm is not None else np.zeros_like(tt))
        h1, h2, v = out
        th = math.radians(float(self.incidence_deg or 0.0))
        c, s = math.cos(th), math.sin(th)
        return c * h1 - s * h2, v, s * h1 + c * h2

    def spatial_displacement(self, t):
        """Spatial: ground displacement (u_x, u_y, u_z) [m] in bridge axes at times t [s]."""
        return self._spatial(t, "disp")

    def spatial_acceleration(self, t):
        """Spatial: ground acceleration (a_x, a_y, a_z) [m/s^2] in bridge axes."""
        return self._spatial(t, "acc")


@dataclass(frozen=True)
class Excitation:
    """Ground motion of every support group.

    ``groups`` maps a support's ``ground`` name to its :class:`GroundExcitation`;
    :meth:`uniform` puts every support in one group and :meth:`wave_passage`
    delays each support line by x / apparent wave speed.
    """

    groups: Mapping[str, GroundExcitation] = field(default_factory=dict)
    wave_speed: Optional[float] = None

    def __post_init__(self):
        if not self.groups:
            raise SpecError("excitation.groups", self.groups, "needs at least one group")
        for k, g in self.groups.items():
            if not isinstance(g, GroundExcitation):
                raise SpecError(f"excitation.groups[{k}]", g, "must be a GroundExcitation")
        if self.wave_speed is not None:
            check_positive("excitation.wave_speed", self.wave_speed)
            if len(self.groups) != 1:
                raise SpecError("excitation.wave_speed", self.wave_speed, "wave passage needs exactly one group")

    @classmethod
    def uniform(cls, *, longitudinal=None, vertical=None, transverse=None, incidence_deg=None) -> "Excitation":
        """Every support in one group ``'default'`` (``transverse``, ``incidence_deg``: spatial only)."""
        return cls(groups={"default": GroundExcitation(longitudinal=longitudinal, vertical=vertical, transverse=transverse,
                                                       incidence_deg=incidence_deg)})

    @classmethod
    def wave_passage(cls, *, speed: float, longitudinal=None, vertical=None, transverse=None,
                     incidence_deg=None) -> "Excitation":
        """Every support line gets the same record, delayed by x / ``speed`` [m/s]."""
        return cls(groups={"default": GroundExcitation(longitudinal=longitudinal, vertical=vertical, transverse=transverse,
                                                       incidence_deg=incidence_deg)}, wave_speed=speed)
