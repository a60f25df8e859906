"""``Results.meta`` entries of the one result schema (:mod:`vbi_exudyn.schema`), shared by the planar
(engine/model.py) and the spatial (engine/three_d/model.py) runs: one implementation of the hinge,
pier and bearing summaries and of the bearings' dissipated energy.

Every function here works on recorded channels (named histories on the output grid) and plain
numbers, never on Exudyn items, so both engines call the same code with their own histories.
"""
from __future__ import annotations

from typing import Iterable, Mapping, Optional, Sequence, Tuple

import numpy as np

__all__ = ["hinge_summary", "pier_meta", "trapezoidal_work", "bearing_meta"]


def hinge_summary(rotation_ductility: float, residual_rotation: float, yield_rotation: Optional[float],
                  dissipated_energy: float) -> dict:
    """One ``meta["hinges"]`` entry (both dimensions; a spatial run nests the transverse hinge's as
    ``["transverse"]``): ``rotation_ductility`` = max |theta| / theta_y of the law (alias ``ductility``,
    *not* the pier-top displacement ductility), ``residual_rotation`` = the committed *plastic*
    rotation at the end (not the last total rotation), ``yield_rotation`` (None when the law has
    none), ``dissipated_energy`` [J] at the end."""
    mu = float(rotation_ductility)
    return {"rotation_ductility": mu, "ductility": mu, "residual_rotation": float(residual_rotation),
            "yield_rotation": yield_rotation, "dissipated_energy": float(dissipated_energy)}


def _assessment(t_arr, ch, name, height, capacity, top, hinge, h):
    from ..sections.assessment import pier_assessment

    key = f"pier/{name}/top/{top}"
    if key not in ch:
        return None
    rot = ch.get(f"pier/{name}/{hinge}/rotation")
    return pier_assessment(t_arr, ch[key], height, capacity, rotation=rot,
                           plastic_rotation_end=h.get("residual_rotation", 0.0) if h else 0.0,
                           rotation_yield=h["yield_rotation"] if h and h.get("yield_rotation") else None)


def pier_meta(t_arr, ch: Mapping[str, np.ndarray], piers: Iterable[Tuple[str, float, object]],
              hinge_meta: Mapping[str, dict]) -> dict:
    """``meta["piers"]``: drift, ductilities, residuals and damage state of the piers with a capacity
    (:func:`vbi_exudyn.sections.assessment.pier_assessment`, Priestley, Calvi & Kowalsky 2007 / JRA
    2017 Part V limits of the :class:`~vbi_exudyn.specs.pier.PierCapacity`).

    Parameters
    ----------
    t_arr : array
        Output times [s].
    ch : mapping
        Recorded channels: ``pier/<p>/top/ux_rel`` and ``pier/<p>/hinge/rotation`` (the
        longitudinal-plane hinge); a spatial run also ``pier/<p>/top/uz_rel`` and
        ``pier/<p>/hinge_transverse/rotation``.
    piers : iterable of (name, height [m], capacity or None)
    hinge_meta : mapping
        ``meta["hinges"]`` (:func:`hinge_summary` entries; spatial: the transverse one in
        ``["transverse"]``).

    Returns
    -------
    dict
        name -> the planar keys for the longitudinal plane (x-y); a spatial run adds
        ``["transverse"]`` with the same keys for the transverse plane (z-y, the same capacity: the
        capacities of a circular column are the same in every direction; a rectangular column's
        would differ, which the one capacity per pier does not represent). The transverse
        ``residual_drift`` is +theta_p: a positive rotation about x moves the top towards +z,
        while a positive (counter-clockwise) rotation about z moves it towards -x. A pier
        without the longitudinal top channel is left out.
    """
    out = {}
    for name, height, cap in piers:
        if cap is None:
            continue
        h = hinge_meta.get(name)
        d = _assessment(t_arr, ch, name, height, cap, "ux_rel", "hinge", h)
        if d is None:
            continue
        tr = _assessment(t_arr, ch, name, height, cap, "uz_rel", "hinge_transverse",
                         (h or {}).get("transverse"))
        if tr is not None:
            tr["residual_drift"] = tr["residual_plastic_rotation"]
            d["transverse"] = tr
        out[name] = d
    return out


def trapezoidal_work(u: np.ndarray, f: np.ndarray) -> np.ndarray:
    """Cumulative work int f du of force histories on displacement histories, (time, item) each,
    by the trapezoidal rule over the recorded samples (zero at the first sample)."""
    work = np.zeros_like(u)
    if len(u) > 1:
        work[1:] = np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(u, axis=0), axis=0)
    return work


def bearing_meta(t_arr, names: Sequence[str], u: np.ndarray, dissipated: np.ndarray, unseated_flags: np.ndarray,
                 unseated, time_unseated, gamma: Mapping[int, np.ndarray], capacity: Mapping[int, float],
                 extra: Optional[Mapping[str, dict]] = None) -> dict:
    """``meta["bearings"][name]`` (both dimensions): ``shear_strain_max`` and ``shear_strain_capacity``
    (JRA 2017 Part V: 250 % at Level 2) with ``time_capacity_exceeded`` (rubber bearings only, None
    otherwise), ``dissipated_energy`` [J] at the end, ``displacement_max`` = max |ux_rel| [m],
    ``unseated`` and ``time_unseated``.

    Parameters
    ----------
    u, dissipated, unseated_flags : array (time, bearing)
        ``bearing/<b>/ux_rel``, ``bearing/<b>/dissipated_energy`` and the latched seat flag.
    unseated, time_unseated : sequence (bearing,)
        Final latch and the first time past the seat (inf: never; then taken from the flags).
    gamma, capacity : mapping bearing index -> shear strain history / capacity (rubber bearings)
    extra : mapping name -> dict, optional
        Dimension-specific keys added to a bearing's entry (spatial: ``displacement_max_z``).
    """
    out = {}
    if len(t_arr) == 0:
        return out

    def first(mask):
        i = np.flatnonzero(mask)
        return float(t_arr[i[0]]) if i.size else None

    for k, nm in enumerate(names):
        g = gamma.get(k)
        cap = float(capacity[k]) if g is not None else None
        t_un = float(time_unseated[k]) if np.isfinite(time_unseated[k]) else first(unseated_flags[:, k])
        out[nm] = {"shear_strain_max": float(g.max()) if g is not None else None,
                   "shear_strain_capacity": cap,
                   "time_capacity_exceeded": first(g > cap) if g is not None else None,
                   "dissipated_energy": float(dissipated[-1, k]),
                   "displacement_max": float(np.abs(u[:, k]).max()),
                   "unseated": bool(unseated[k]),
                   "time_unseated": t_un}
        if extra and nm in extra:
            out[nm].update(extra[nm])
    return out
