"""Validity flags: states of a finished run that lie beyond the range of the model.

A run can end "complete" (the integrator reached the end) in a state where the model no longer
describes the structure: a deck past its seat, a pier drifted into collapse, a tyre compressed far
beyond its travel.  :func:`validity_entries` lists every such state, :func:`attach` stores them in
``Results.meta["validity"]`` and sets ``Results.meta["valid"]`` (``complete`` stays as it is), and
:func:`format_validity` gives the lines the CLI prints first.

Each entry is a dict ``{"kind", "where", "time", "value", "limit", "message"}`` (SI units;
``time`` is the first time [s] the limit was passed, None when only a peak is known).  Kinds:

* ``unseated`` -- a bearing's relative displacement passed its seat length (``bearing/<name>/
  unseated`` channel, ``meta["unseated_bearings"]``): the deck has lost its support there; the
  model goes on as if it were supported (issue 14 item 3).
* ``pier_beyond_ultimate`` -- ``meta["piers"][name]`` (written by the pier-capacity checks, when
  present): ``drift_max`` > ``drift_ultimate`` or a ``damage_state`` "beyond ultimate".  Beyond the
  ultimate drift the hinge law's strength is not reliable (Priestley, Calvi & Kowalsky 2007,
  "Displacement-Based Seismic Design of Structures", sec. 4.2 and 5.3; JRA 2017 Part V, 8.4).
* ``bearing_strain`` -- ``meta["bearings"][name]``: ``shear_strain_max`` > ``shear_strain_capacity``
  (e.g. 250 % for laminated rubber at Level 2, JRA 2017 Part V, 13.3).
* ``pier_drift_absurd`` -- pier-top drift ratio (top displacement relative to the base over the
  pier height) above :data:`ABSURD_DRIFT` = 10 %, with or without capacities.  Ultimate drifts of
  RC bridge columns are 3-5 % (Priestley et al. 2007, sec. 4.2; Berry & Eberhard 2003 PEER column
  database), and P-Delta collapse of a single column follows well before 10 %; a model that
  reports more has left any physical range (issue 15: PGA x100 gave 9.6 m on a 10 m pier).
* ``tyre_penetration`` -- a wheel whose contact (tyre-spring) compression exceeded
  :data:`TYRE_COMPRESSION_LIMIT` = 3 times its static deflection.  For the linear tyre spring the
  compression ratio is the contact-force ratio F / F_static (the damper share is counted in, which
  errs on the safe side).  Heavy-vehicle dynamic wheel loads stay within about 2 x static even on
  poor roads (dynamic load coefficients 0.05-0.4, Cebon 1999 "Handbook of Vehicle-Road
  Interaction", ch. 8-9); at 3 x the static deflection (typically 10-15 % of the section height,
  Wong 2008 "Theory of Ground Vehicles", ch. 1) a tyre is near bottoming on its rim, where the
  linear point-contact spring no longer holds.
* ``non_finite`` -- a channel holding NaN or inf.

Limits: the checks see the recorded channels and meta only (no spec objects), so they are as
fine as the output grid; drift is measured at the pier top relative to its own base.
"""
from __future__ import annotations

from typing import Dict, List, Optional

import numpy as np

#: pier drift ratio above which a result is outside any physical range (see the module docstring)
ABSURD_DRIFT = 0.10
#: tyre compression / static deflection above which the linear tyre spring is out of range
TYRE_COMPRESSION_LIMIT = 3.0
KINDS = ("unseated", "pier_beyond_ultimate", "bearing_strain", "pier_drift_absurd", "tyre_penetration", "non_finite")


def _entry(kind, where, time, value, limit, message) -> dict:
    return {"kind": kind, "where": where, "time": None if time is None else float(time),
            "value": None if value is None else float(value), "limit": None if limit is None else float(limit),
            "message": message}


def _first_time(t, mask) -> Optional[float]:
    idx = np.flatnonzero(mask)
    return float(t[idx[0]]) if idx.size and len(t) > idx[0] else None


def _num(d, key):
    v = d.get(key) if isinstance(d, dict) else None
    try:
        return None if v is None else float(v)
    except (TypeError, ValueError):
        return None


def _items(meta, key):
    d = meta.get(key)
    return list(d.items()) if isinstance(d, dict) else []


def validity_entries(time, channels: Dict[str, np.ndarray], meta: dict,
                     pier_heights: Optional[Dict[str, float]] = None,
                     seat_lengths: Optional[Dict[str, float]] = None) -> List[dict]:
    """Every state beyond the model's range (see the module docstring), in the order of
    :data:`KINDS`.  ``pier_heights`` / ``seat_lengths`` default to ``meta["model_limits"]``."""
    t = np.asarray(time, dtype=float)
    lim = meta.get("model_limits") or {}
    heights = pier_heights if pier_heights is not None else lim.get("pier_heights", {})
    seats = seat_lengths if seat_lengths is not None else lim.get("seat_lengths", {})
    out: List[dict] = []
    # (a) unseating
    for name in meta.get("unseated_bearings", []) or []:
        key = f"bearing/{name}"
        flag = channels.get(f"{key}/unseated")
        tt = _first_time(t, np.asarray(flag) > 0.5) if flag is not None else None
        u = [np.abs(channels[c]).max() for c in (f"{key}/ux_rel", f"{key}/uz_rel") if c in channels and len(channels[c])]
        umax = float(max(u)) if u else None
        seat = seats.get(name)
        out.append(_entry("unseated", key, tt, umax, seat,
                          f"bearing {name}: relative displacement {umax if umax is not None else float('nan'):.3g} m "
                          f"passed the seat length {seat if seat is not None else float('nan'):.3g} m"
                          + (f" at t = {tt:.3f} s" if tt is not None else "")
                          + ("; the deck lost its support there and the run was stopped"
                             if meta.get("stopped") == "unseated" else
                             "; the deck is unsupported there: the response after that time is not physical")))
    # (b) capacities written by the pier / bearing checks, when present
    for pier, entry in _items(meta, "piers"):
        if not isinstance(entry, dict):
            continue
        # the longitudinal plane (2D and 3D) and a spatial run's transverse plane (vbi_exudyn.schema)
        planes = [(pier, entry)] + ([(f"{pier}/transverse", entry["transverse"])]
                                    if isinstance(entry.get("transverse"), dict) else [])
        for name, d in planes:
            dm, du = _num(d, "drift_max"), _num(d, "drift_ultimate")
            state = str(d.get("damage_state", "")).lower()
            beyond = (dm is not None and du is not None and dm > du) or "beyond ultimate" in state or "beyond_ultimate" in state
            if beyond:
                tt = _num(d, "time_beyond_ultimate")
                out.append(_entry("pier_beyond_ultimate", f"pier/{name}", tt, dm, du,
                                  f"pier {name}: drift {100 * dm:.2f} % beyond its ultimate drift "
                                  f"{100 * du:.2f} %" if dm is not None and du is not None else
                                  f"pier {name}: damage state {d.get('damage_state')!r}"))
    for name, d in _items(meta, "bearings"):
        if not isinstance(d, dict):
            continue
        sm, sc = _num(d, "shear_strain_max"), _num(d, "shear_strain_capacity")
        if sm is not None and sc is not None and sm > sc:
            out.append(_entry("bearing_strain", f"bearing/{name}", _num(d, "time_capacity_exceeded"), sm, sc,
                              f"bearing {name}: rubber shear strain {100 * sm:.0f} % beyond its capacity {100 * sc:.0f} %"))
    # (c) absurd drift, with or without capacities
    for name, H in heights.items():
        if not H or H <= 0:
            continue
        comps = [np.asarray(channels[c]) for c in (f"pier/{name}/top/ux_rel", f"pier/{name}/top/uz_rel") if c in channels]
        if not comps:
            continue
        drift = np.sqrt(sum(c * c for c in comps)) / float(H)
        if not len(drift) or not np.any(np.isfinite(drift)):
            continue
        dmax = float(np.nanmax(drift))
        if dmax > ABSURD_DRIFT:
            tt = _first_time(t, drift > ABSURD_DRIFT)
            out.append(_entry("pier_drift_absurd", f"pier/{name}", tt, dmax, ABSURD_DRIFT,
                              f"pier {name}: drift {100 * dmax:.1f} % of its {H:g} m height ({dmax * H:.2f} m), beyond "
                              f"{100 * ABSURD_DRIFT:.0f} % from t = {tt:.3f} s (RC columns fail at 3-5 %): the result is "
                              "outside the model's range"))
    # (d) tyre penetration
    for name in sorted(channels):
        if not name.endswith("/contact_force") or not name.startswith("vehicle/"):
            continue
        f = np.asarray(channels[name], dtype=float)
        if len(f) == 0 or not np.isfinite(f[0]) or f[0] <= 0:
            continue
        ratio = f / f[0]
        rmax = float(np.nanmax(ratio)) if np.any(np.isfinite(ratio)) else None
        if rmax is not None and rmax > TYRE_COMPRESSION_LIMIT:
            where = name[: -len("/contact_force")]
            tt = _first_time(t, ratio > TYRE_COMPRESSION_LIMIT)
            out.append(_entry("tyre_penetration", where, tt, rmax, TYRE_COMPRESSION_LIMIT,
                              f"{where}: tyre compression {rmax:.2f} x its static deflection from t = {tt:.3f} s (contact force "
                              f"{f.max() / 1e3:.1f} kN vs {f[0] / 1e3:.1f} kN static), beyond {TYRE_COMPRESSION_LIMIT:g} x: "
                              "the linear tyre spring is out of range"))
    # (e) non-finite channels
    for name in sorted(channels):
        a = np.asarray(channels[name])
        if a.dtype.kind in "fc" and a.size and not np.all(np.isfinite(a)):
            tt = _first_time(t, ~np.isfinite(a))
            out.append(_entry("non_finite", name, tt, None, None,
                              f"channel {name} is not finite" + (f" from t = {tt:.4g} s" if tt is not None else "")))
    return out


def attach(results, pier_heights: Optional[Dict[str, float]] = None,
           seat_lengths: Optional[Dict[str, float]] = None) -> List[dict]:
    """Compute the entries of ``results`` and store them as ``meta["validity"]`` and
    ``meta["valid"]`` (True when there are none); ``results.complete`` is left as it is.
    The limits used are kept in ``meta["model_limits"]`` so a saved result can be re-checked."""
    meta = results.meta
    lim = dict(meta.get("model_limits") or {})
    if pier_heights is not None:
        lim["pier_heights"] = {k: float(v) for k, v in pier_heights.items()}
    if seat_lengths is not None:
        lim["seat_lengths"] = {k: (None if v is None else float(v)) for k, v in seat_lengths.items()}
    meta["model_limits"] = lim
    entries = validity_entries(results.time, results.channels, meta)
    meta["validity"] = entries
    meta["valid"] = not entries
    return entries


def format_validity(results) -> List[str]:
    """Lines for the CLI: one per validity entry, headed by a count (empty if the result is valid)."""
    entries = (getattr(results, "meta", None) or {}).get("validity") or []
    if not entries:
        return []
    lines = [f"INVALID RESULT: {len(entries)} state(s) beyond the model's range (Results.meta['validity']):"]
    lines += [f"  [{e['kind']}] {e['message']}" for e in entries]
    return lines
