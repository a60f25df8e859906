"""Engineering demand metrics of one run and limit states on them."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping, Optional

import numpy as np

from ..errors import SpecError


@dataclass(frozen=True)
class LimitState:
    """``metric >= threshold`` in a study table means the limit state is exceeded.

    Parameters
    ----------
    name : str
        Label, e.g. ``'hinge yield'``.
    metric : str
        Column of the study table, e.g. ``'max_ductility'``, ``'unseated'``, ``'residual_drift'``.
    threshold : float
        Capacity in the metric's units (ductility 1.0; unseated 0.5 for a 0/1 flag; drift 0.01).
    """

    name: str
    metric: str
    threshold: float

    def __post_init__(self):
        if not isinstance(self.threshold, (int, float)) or not math.isfinite(self.threshold):
            raise SpecError(f"LimitState({self.name!r}).threshold", self.threshold, "must be a finite number")

    def exceeded(self, table):
        """Boolean Series: exceedance of each row (NaN metric -> False; filter failed runs first)."""
        if self.metric not in table.columns:
            raise SpecError(f"LimitState({self.name!r}).metric", self.metric,
                            f"is not a column of the study table; columns: {', '.join(map(str, table.columns))}")
        return table[self.metric].astype(float) >= self.threshold


#: columns every study run carries (see :func:`validity_columns`)
VALIDITY_COLUMNS = ("valid", "n_validity", "validity_kinds", "stopped")


def validity_columns(results, *, failed: bool = False) -> dict:
    """Validity of one run as table columns (issue 14 item 4).

    ``valid`` (bool): no state beyond the model's range (``Results.meta["validity"]``, see
    :mod:`vbi_exudyn.validity`), the run not stopped early and (``failed``) the solver did not
    fail; ``n_validity``: number of validity entries; ``validity_kinds``: their distinct kinds in
    order, joined by ``';'`` (``''`` when none); ``stopped``: ``meta["stopped"]`` (``'unseated'``) or
    ``''``. A result without ``meta["valid"]`` (an older result) is checked here.
    """
    meta = getattr(results, "meta", None) or {}
    entries = meta.get("validity")
    if entries is None and results is not None:
        from ..validity import validity_entries

        entries = validity_entries(results.time, results.channels, meta)
    entries = entries or []
    kinds = list(dict.fromkeys(str(e.get("kind", "")) for e in entries))
    stopped = str(meta.get("stopped") or "")
    return {"valid": bool(not entries and not stopped and not failed), "n_validity": len(entries),
            "validity_kinds": ";".join(kinds), "stopped": stopped}


def _tail_mean(t, v, tail):
    tail = min(tail, 0.5 * (t[-1] - t[0]))
    return float(np.mean(v[t >= t[-1] - tail])) if len(v) else math.nan


def bridge_metrics(results, params: Optional[Mapping] = None, *, pier_height: Optional[float] = None,
                   tail: float = 2.0) -> dict:
    """Standard seismic demands of a bridge run (NaN where the model has no such part).

    Parameters
    ----------
    results : Results
    params : dict, optional
        Run parameters; ``params['pier_height']`` is used when ``pier_height`` is not given.
    pier_height : float, optional
        [m] to turn pier-top displacements into drift ratios; without it the drift metrics are NaN
        and only ``residual_disp`` [m] is given.
    tail : float
        [s] residual displacement = mean of ``pier/*/top/ux_rel`` over the last ``tail`` seconds
        (at most half the run), which averages out the free vibration still going on at the end.

    Returns
    -------
    dict
        ``max_ductility``, ``ductility_<pier>`` (hinge *rotation* ductility), ``max_drift``,
        ``residual_disp``, ``residual_drift`` (tail mean), and for piers with a capacity
        (``meta["piers"]``) ``max_displacement_ductility``, ``displacement_ductility_<pier>``,
        ``residual_plastic_drift`` (from the committed plastic rotations), ``damage_level``
        (0 elastic, 1 yielded, 2 beyond allowable, 3 beyond ultimate; ``max_drift`` then comes
        from the piers' own heights),
        spatial runs add ``ductility_transverse_<pier>`` (and ``ductility_resultant_<pier>`` for a
        coupled hinge; ``max_ductility`` is the largest of all), ``max_drift_z``, ``residual_disp_z``,
        ``max_bearing_disp_z``, ``max_deck_az``, ``max_deck_torsion``;
        ``max_bearing_disp``, ``unseated`` (1.0/0.0), ``n_unseated``, ``max_deck_uy`` (deck deflection relative to the supports,
        ``deck/*/uy_rel``; ``uy`` where the ground does not move), ``max_deck_uy_abs`` (absolute ``uy``,
        ground motion included), ``max_deck_ay``,
        and for vehicles ``min_contact_force`` (of an axle: a spatial axle's left + right wheels),
        ``lift_off`` (1.0/0.0; any wheel); spatial runs add ``min_wheel_contact_force`` (one wheel)
        and, for piers with a capacity, ``displacement_ductility_transverse_<pier>`` and
        ``residual_plastic_drift_z`` (``max_displacement_ductility`` and ``damage_level`` then cover
        both planes; ``max_drift_z`` comes from the piers' own heights).
    """
    m = {}
    h = pier_height if pier_height is not None else (params or {}).get("pier_height")
    hinges = results.meta.get("hinges") or {}
    all_mu = []
    for p, d in hinges.items():
        # the longitudinal-plane hinge (the 2D hinge) at the top level; 3D adds "transverse" and, for a
        # coupled hinge, "resultant_ductility" (vbi_exudyn.schema)
        if "ductility" in d:
            m[f"ductility_{p}"] = float(d["ductility"])
            all_mu.append(m[f"ductility_{p}"])
        if isinstance(d.get("transverse"), dict):
            m[f"ductility_transverse_{p}"] = float(d["transverse"]["ductility"])
            all_mu.append(m[f"ductility_transverse_{p}"])
        if "resultant_ductility" in d:
            m[f"ductility_resultant_{p}"] = float(d["resultant_ductility"])
            all_mu.append(m[f"ductility_resultant_{p}"])
    m["max_ductility"] = max(all_mu, default=math.nan)
    tops = results.names("pier/*/top/ux_rel")
    peak = max((float(np.max(np.abs(results[n]))) for n in tops), default=math.nan)
    resid = max((abs(_tail_mean(results.time, results[n], tail)) for n in tops), default=math.nan)
    m["max_drift"] = peak / h if h else math.nan
    m["residual_disp"] = resid
    m["residual_drift"] = resid / h if h else math.nan
    tops_z = results.names("pier/*/top/uz_rel")  # spatial runs only
    if tops_z:
        peak_z = max(float(np.max(np.abs(results[n]))) for n in tops_z)
        m["max_drift_z"] = peak_z / h if h else math.nan
        m["residual_disp_z"] = max(abs(_tail_mean(results.time, results[n], tail)) for n in tops_z)
    # piers with capacities (PierSpec.capacity -> meta["piers"]): drift and ductility of the pier top,
    # the residual drift left by the hinges' committed plastic rotations, the worst damage state
    piers = results.meta.get("piers") or {}
    if piers:
        from ..sections.assessment import DAMAGE_STATES

        for p, d in piers.items():
            m[f"displacement_ductility_{p}"] = float(d["displacement_ductility"])
        m["max_displacement_ductility"] = max(float(d["displacement_ductility"]) for d in piers.values())
        m["max_drift"] = max(float(d["drift_max"]) for d in piers.values())
        m["residual_plastic_drift"] = max(abs(float(d["residual_drift"])) for d in piers.values())
        m["damage_level"] = float(max(DAMAGE_STATES.index(d["damage_state"]) for d in piers.values()))
        # spatial runs: the transverse plane with the same keys (vbi_exudyn.schema); the worst
        # ductility and damage level cover both planes, the drifts stay per plane
        tr = {p: d["transverse"] for p, d in piers.items() if isinstance(d.get("transverse"), dict)}
        if tr:
            for p, d in tr.items():
                m[f"displacement_ductility_transverse_{p}"] = float(d["displacement_ductility"])
            m["max_displacement_ductility"] = max(m["max_displacement_ductility"],
                                                  max(float(d["displacement_ductility"]) for d in tr.values()))
            m["max_drift_z"] = max(float(d["drift_max"]) for d in tr.values())
            m["residual_plastic_drift_z"] = max(abs(float(d["residual_drift"])) for d in tr.values())
            m["damage_level"] = max(m["damage_level"],
                                    float(max(DAMAGE_STATES.index(d["damage_state"]) for d in tr.values())))
    m["max_bearing_disp"] = max((float(np.max(np.abs(results[n]))) for n in results.names("bearing/*/ux_rel")),
                                default=math.nan)
    bz = results.names("bearing/*/uz_rel")  # spatial runs only
    if bz:
        m["max_bearing_disp_z"] = max(float(np.max(np.abs(results[n]))) for n in bz)
    unseated = list(results.meta.get("unseated_bearings") or [])
    m["unseated"] = 1.0 if unseated else 0.0
    m["n_unseated"] = len(unseated)
    # the deck's own deflection (relative to the supports): the absolute uy under an earthquake is
    # mostly the ground's vertical motion
    m["max_deck_uy"] = max((float(np.max(np.abs(results[n]))) for n in results.deck_deflection_names()),
                           default=math.nan)
    m["max_deck_uy_abs"] = max((float(np.max(np.abs(results[n]))) for n in results.names("deck/*/uy")),
                               default=math.nan)
    m["max_deck_ay"] = max((float(np.max(np.abs(results[n]))) for n in results.names("deck/*/ay")), default=math.nan)
    if results.names("deck/*/torsion"):  # spatial runs only
        m["max_deck_az"] = max(float(np.max(np.abs(results[n]))) for n in results.names("deck/*/az"))
        m["max_deck_torsion"] = max(float(np.max(np.abs(results[n]))) for n in results.names("deck/*/torsion"))
    cf = results.names("vehicle/*/axle*/contact_force")
    if cf:
        # the axle's contact force: a planar axle is one wheel line, a spatial axle the sum of its
        # left and right wheels (vbi_exudyn.schema); spatial runs add the single wheel's minimum
        axles = {}
        for n in cf:
            _, v, w, _ = n.split("/")
            axles.setdefault((v, w.rstrip("LR")), []).append(n)
        m["min_contact_force"] = min(float(np.min(results[ns[0]] if len(ns) == 1 else sum(results[n] for n in ns)))
                                     for ns in axles.values())
        if any(len(ns) > 1 for ns in axles.values()):
            m["min_wheel_contact_force"] = min(float(np.min(results[n])) for n in cf)
        m["lift_off"] = 1.0 if any(np.any(results[n] > 0) for n in results.names("vehicle/*/axle*/lift_off")) else 0.0
    return m


def default_summarize(results, params) -> dict:
    """:func:`bridge_metrics` with the run's ``pier_height`` parameter if it has one."""
    return bridge_metrics(results, params)
