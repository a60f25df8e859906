"""Records and intensity of the seismic traffic study v2 (issue 16, item 2).

Record suites (:func:`suite`), every one scaled for the designed viaduct:

``p695_far_field``
    The 22 FEMA P695 far-field records, both horizontal components (44 motions, each one a
    "record" of the 2D study), PGV-normalised and scaled as a set so that the lognormal median
    Sa(T1, 5 %) equals the JRA 2017 Level 2 Type II spectrum (ground II) at T1 (FEMA P695
    §A.8 and §6.2 via :func:`vbi_exudyn.records.scaling.p695_scaled_set`).
``jra_L2_I`` / ``jra_L2_II``
    The same 44 motions, each record amplitude-scaled by least squares to the JRA 2017 Level 2
    Type I / Type II spectrum (ground II) over 0.2–2 T1
    (:func:`vbi_exudyn.records.scaling.jra_scaled_set`; the Type I coefficients are pinned and
    flagged unverified there, issue 14).
``quick``
    The built-in JRA L2 Type II synthetic record (4 s strong window): tests and benchmarks only.

Verticals: a real vertical is added where one exists, i.e. for FEMA far-field #9 (Kocaeli,
Duzce) and #20 (Chi-Chi, TCU045), whose recorded verticals are in the shared records directory
(:data:`vbi_exudyn.records.vertical.P695_RECORDED_VERTICALS`). For those two, both horizontal
and vertical are taken from the station's own files (one processing, one time base), the
horizontal chosen as the station component whose PGA is nearest the package component's, and
scaled by the record's factor. Every other motion is horizontal only (no vertical is
synthesised: a V/H model is not a recorded vertical). Without the records directory the suites
are horizontal only and say so (``vertical_source``).

Spatial suites (``suite(..., space='spatial')``, issue 16 item 7): one motion per *record*, not
per component: component a is the first horizontal (along the deck at incidence 0), component b
the second (``transverse``), both scaled by the record's one factor (the set is scaled on both
components in the planar study too, so the scaling is unchanged), and the recorded vertical
where there is one (#9, #20: all three from the station's files, the station horizontal nearest
in PGA to component a taken as the first). A suite with only one horizontal per record (``quick``:
the built-in synthetic) keeps ``transverse=None``: no second horizontal is synthesised (a delayed
copy is not a record); the one component then acts along the incidence angle (its projections on
x and z), so the study's ``incidence_deg`` is what gives it transverse shaking. The motions are
named ``ffNN`` (the planar ``ffNNa`` is the same record's component a, i.e. the planar run of the
spatial motion's longitudinal component).

T1 (:func:`viaduct_T1`): the sliding period of ``'jra_fixed_movable'``, 0.546 s (the fixed pier
P1 carrying the deck with the movable bearings sliding; the Rayleigh damping is calibrated
there, :data:`vbi_exudyn.reference_bridge.FIXED_MOVABLE_DAMPING_FREQUENCIES`).

IDA (:func:`ida_levels`, :func:`damage_rank`, :func:`fragilities`): each scaled record times a
level factor (default 0.25 … 2.0); the intensity measure is Sa(T1, 5 %) of the motion as run
[g]; the damage state of each pier is ``meta["piers"][p]["damage_state"]`` (elastic / yielded /
beyond allowable / beyond ultimate, JRA 2017 Part V allowable ductility); the fragility of each
state per case is the censored lognormal MLE of :func:`vbi_exudyn.study.fragility.fit_censored`
(Baker 2015) on the IDA capacities. Limit: a record's capacity is the first *analysed* level at
which the state is reached, an upper bound of the true crossing at the resolution of the level
grid (refine ``--levels`` near the medians); records that never reach a state are right-censored
at their largest level.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Optional, Tuple

import numpy as np

from ..errors import SpecError

SUITES = ("quick", "p695_far_field", "jra_L2_I", "jra_L2_II")
#: damage states in increasing order (``meta["piers"][p]["damage_state"]``)
DAMAGE_STATES = ("elastic", "yielded", "beyond_allowable", "beyond_ultimate")
#: default IDA level factors (times the suite's scaling): elastic -> yielding -> beyond allowable
IDA_LEVELS = (0.25, 0.5, 1.0, 1.5, 2.0)
G = 9.80665


@dataclass(frozen=True)
class StudyRecord:
    """One motion of a suite: ``horizontal`` (longitudinal) and ``vertical`` (None: no real vertical),
    the amplitude ``factor`` applied to the as-recorded motion, Sa(T1, 5 %) [g] of the horizontal as
    scaled, and where the vertical comes from."""

    name: str
    horizontal: object
    vertical: Optional[object]
    factor: float
    sa_t1_g: float
    suite: str
    vertical_source: str = "none"
    transverse: Optional[object] = None

    def scaled(self, level: float) -> "StudyRecord":
        """The motion times ``level`` (an IDA stripe)."""
        return StudyRecord(f"{self.name}", self.horizontal.scaled(level),
                           None if self.vertical is None else self.vertical.scaled(level), self.factor * level,
                           self.sa_t1_g * level, self.suite, self.vertical_source,
                           None if self.transverse is None else self.transverse.scaled(level))

    @property
    def planar_name(self) -> str:
        """Name of the planar motion of this record's first horizontal (``ffNNa`` for ``ffNN``)."""
        return self.name + "a" if self.transverse is not None and self.name.startswith("ff") else self.name


def viaduct_T1(layout: str = "jra_fixed_movable") -> float:
    """T1 [s] at which the suites are scaled: the sliding T1 of ``'jra_fixed_movable'``
    (1 / FIXED_MOVABLE_DAMPING_FREQUENCIES[0]); other layouts: the governing longitudinal mode
    (largest effective mass) of the bridge alone about its static state."""
    from .. import reference_bridge as RB

    if RB._resolve(layout) == "jra_fixed_movable":
        return 1.0 / RB.FIXED_MOVABLE_DAMPING_FREQUENCIES[0]
    import vbi_exudyn as vx

    from .modal import _properties, governing_mode

    m = vx.compile_scenario(vx.Scenario(deck=RB.viaduct(layout, elements_per_span=4), duration=0.01, dt=0.005))
    rows, tot = _properties(m, 12, damping=False)
    i = rows.index(governing_mode(rows, "x"))
    return 1.0 / float(tot["frequencies"][i])


def _sa_g(gm, T1):
    from vbi_exudyn.records import response_spectrum

    return float(response_spectrum(gm, [T1], 0.05).psa[0]) / G


def _station_vertical(subset: str, rid, horizontal, factor: float):
    """(horizontal, vertical, source) from the station files for a P695 record with a recorded
    vertical, or (horizontal, None, reason) when there is none / the directory is absent."""
    from vbi_exudyn.records.locate import records_dir
    from vbi_exudyn.records.vertical import P695_RECORDED_VERTICALS, three_component_set

    st = P695_RECORDED_VERTICALS.get((subset, rid))
    if st is None:
        return horizontal, None, "none recorded in the set"
    d = records_dir(required=False)
    if d is None:
        return horizontal, None, f"{st} vertical exists, records directory absent"
    tc = three_component_set(st, d)
    pga = horizontal.pga / factor
    h = min((tc.h1, tc.h2), key=lambda c: abs(math.log(c.pga / pga)))
    return h.scaled(factor), tc.v.scaled(factor), f"recorded ({st}, horizontal from the same station)"


@functools.lru_cache(maxsize=8)
def _scaled_set(name: str, T1: float):
    """The scaled set of a suite (cached per process: the set median needs every record's spectrum)."""
    from vbi_exudyn.records.scaling import jra_scaled_set, p695_scaled_set
    from vbi_exudyn.records.spectra import jra2017_level2

    if name == "p695_far_field":
        return tuple(p695_scaled_set("far_field", T1=T1, target=jra2017_level2(eq_type="II", ground="II"),
                                     component="both"))
    return tuple(jra_scaled_set("far_field", T1=T1, eq_type=name[-2:].strip("_"), ground="II"))


def _station_three(subset: str, rid, a, b, factor: float):
    """(first horizontal, second, vertical or None, source) for a spatial motion: from the station
    files when the record has a recorded vertical and the directory is present (the station
    horizontal nearest in PGA to component ``a`` first), else the set's two components."""
    from vbi_exudyn.records.locate import records_dir
    from vbi_exudyn.records.vertical import P695_RECORDED_VERTICALS, three_component_set

    st = P695_RECORDED_VERTICALS.get((subset, rid))
    if st is None:
        return a, b, None, "none recorded in the set"
    d = records_dir(required=False)
    if d is None:
        return a, b, None, f"{st} vertical exists, records directory absent"
    tc = three_component_set(st, d)
    pga = a.pga / factor
    h1, h2 = sorted((tc.h1, tc.h2), key=lambda c: abs(math.log(c.pga / pga)))
    return h1.scaled(factor), h2.scaled(factor), tc.v.scaled(factor), f"recorded ({st}, all three from the station)"


def suite(name: str, *, T1: Optional[float] = None, limit: Optional[int] = None, vertical: bool = True,
          layout: str = "jra_fixed_movable", space: str = "planar") -> Tuple[StudyRecord, ...]:
    """The motions of suite ``name`` (:data:`SUITES`), scaled at ``T1`` (default :func:`viaduct_T1`).
    ``limit``: the first n motions (records in set order, component a before b). ``space='spatial'``:
    one motion per record with both horizontals (module docstring "Spatial suites")."""
    if name not in SUITES:
        raise SpecError("records.suite", name, f"must be one of {SUITES}")
    if space not in ("planar", "spatial"):
        raise SpecError("records.space", space, "must be 'planar' or 'spatial'")
    if limit is not None and (isinstance(limit, bool) or int(limit) < 1):
        raise SpecError("records.limit", limit, "must be a positive integer")
    T1 = viaduct_T1(layout) if T1 is None else float(T1)
    if name == "quick":
        from vbi_exudyn.records import default_record

        gm = default_record("horizontal").trimmed(3.0, 7.0)
        return (StudyRecord("jra_L2_short", gm, None, 1.0, _sa_g(gm, T1), name,
                            "none (the built-in vertical is synthetic)"),)[:limit]
    sets = _scaled_set(name, T1)
    out = []
    if space == "spatial":
        for sr in sets[:limit]:
            a, b = sr.components
            h, t, v, src = _station_three("far_field", sr.record_id, a, b, sr.factor)
            if not vertical:
                v, src = None, "not asked (vertical=False)"
            out.append(StudyRecord(f"ff{int(sr.record_id):02d}", h, v, float(sr.factor), _sa_g(h, T1), name, src, t))
        return tuple(out)
    for sr in sets:
        for comp, gm in zip("ab", sr.components):
            if limit is not None and len(out) >= int(limit):
                return tuple(out)
            h, v, src = gm, None, "none recorded in the set"
            if vertical and comp == "a":
                h, v, src = _station_vertical("far_field", sr.record_id, gm, sr.factor)
            elif vertical:
                _, _, src = _station_vertical("far_field", sr.record_id, gm, sr.factor)
                src = "vertical used with component a only" if src.startswith("recorded") else src
            label = f"ff{int(sr.record_id):02d}{comp}"
            out.append(StudyRecord(label, h, v, float(sr.factor), _sa_g(h, T1), name, src))
    return tuple(out)


def damage_rank(state: str) -> int:
    """0 elastic, 1 yielded, 2 beyond allowable, 3 beyond ultimate (SpecError otherwise)."""
    s = str(state).replace(" ", "_")
    if s not in DAMAGE_STATES:
        raise SpecError("damage_state", state, f"must be one of {DAMAGE_STATES}")
    return DAMAGE_STATES.index(s)


def ida_capacities(rows, case: str, pier: str, state: str, *, im: str = "sa_t1_g"):
    """(capacity IM per record, censored flags) of ``state`` for ``pier`` in ``case``: per record
    (the ``motion`` column, else ``record``),
    the lowest IM of the IDA at which the pier's damage rank reaches the state; records that never
    reach it are censored at their largest IM (the input of
    :func:`vbi_exudyn.study.fragility.fit_censored`)."""
    k = damage_rank(state)
    by_rec = {}
    for r in rows:
        if r.get("family") != case:
            continue
        ds = r.get(f"damage_state_{pier}")
        if ds is None or (isinstance(ds, float) and math.isnan(ds)):
            continue
        # one IDA curve per motion (the study's "record" column also names the level: "ff01a@x0.5")
        by_rec.setdefault(r.get("motion", r["record"]), []).append((float(r[im]), damage_rank(ds)))
    cap, cen = [], []
    for rec, pts in by_rec.items():
        pts.sort()
        hit = [x for x, d in pts if d >= k]
        cap.append(hit[0] if hit else pts[-1][0])
        cen.append(not hit)
    return np.array(cap), np.array(cen, dtype=bool)


def fragilities(rows, cases, piers, states=DAMAGE_STATES[1:]) -> list:
    """Fitted fragility per (case, pier, state): rows {case, pier, state, median_g, beta, n,
    n_censored, note} from :func:`vbi_exudyn.study.fragility.fit_censored`."""
    from ..study.fragility import fit_censored

    out = []
    for c in cases:
        for p in piers:
            for s in states:
                cap, cen = ida_capacities(rows, c, p, s)
                if cap.size == 0:
                    continue
                f = fit_censored(cap, cen)
                out.append({"case": c, "pier": p, "state": s, "median_g": f.median, "beta": f.beta, "n": int(cap.size),
                            "n_censored": int(cen.sum()), "note": f.note})
    return out
