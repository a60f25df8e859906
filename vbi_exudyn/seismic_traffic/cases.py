"""The study's cases under one record, and the record suites.

Cases (all on the same viaduct and record):

* ``bridge_alone``;
* ``added_mass``: the congested standstill traffic as point masses at the axle positions
  (static axle loads / g, unsprung masses included), snapped to deck nodes;
* ``parked``: the same vehicles as dynamic multibody systems at rest;
* ``moving``: random free-flow streams (60-80 km/h) entering and leaving during the record,
  their axles tied longitudinally by the braked-tyre spring (the physics of a braked car, issue 13):
  the study v2 (:mod:`.families`) runs it only as the named sensitivity case ``moving_held``;
* ``crawling`` (extra): congested traffic crawling at 5-10 km/h.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Optional, Sequence, Tuple

import numpy as np

import vbi_exudyn as vx
from ..errors import SpecError
from . import load_model
from . import traffic as tr

CASES = ("bridge_alone", "added_mass", "parked", "moving")
EXTRA_CASES = ("crawling",)
ALL_CASES = CASES + EXTRA_CASES

#: the shared real records (found through :func:`vbi_exudyn.records.locate.records_dir`: ``--records
#: DIR``, the environment variable ``VBI_EXUDYN_RECORDS``, or ./shared/records, ../shared/records): name -> (file, reader keyword arguments)
SHARED_RECORDS = {
    "kobe_jma_ns": ("kobe1995_JMA_NS-EW_cms2_dt0.005.txt", dict(dt=0.005, units="cm/s2", column=0)),
    "kobe_takatori_ew": ("kobe1995_Takatori_EW_RSN1120_TAK090.AT2", {}),
    "elcentro_ns": ("elcentro1940_NS_IELC180_PEERold.AT2", {}),
    "northridge_rinaldi": ("northridge1994_Rinaldi_228.AT2", {}),
    "northridge_sylmar": ("northridge1994_SylmarConverterSta_142_RSN1084_SCS142.AT2", {}),
}
SUITES = ("quick", "shared", "fema_far_field")


def check_case(case: str) -> str:
    if case not in ALL_CASES:
        raise SpecError("case", case, f"is not a case of the study; valid: {', '.join(ALL_CASES)}")
    return case


def record_suite(suite: str, *, names: Optional[Sequence[str]] = None, records_dir=None, limit: Optional[int] = None):
    """[(name, GroundMotion)] of a suite ('quick', 'shared', 'fema_far_field'), optionally only ``names``.

    SpecError for an unknown suite, a name not in it or a missing file."""
    from vbi_exudyn.records import default_record, fema_p695_set, read_record

    if suite not in SUITES:
        raise SpecError("records.suite", suite, f"must be one of {SUITES}")
    if suite == "quick":
        avail = {"jra_L2_short": None}
    elif suite == "shared":
        avail = dict(SHARED_RECORDS)
    else:
        avail = None
    if names is not None and avail is not None:
        for n in names:
            if n not in avail:
                raise SpecError("records.name", n, f"is not in suite {suite!r}; available: {', '.join(avail)}")
    if suite == "quick":
        # 4 s window of the built-in JRA L2 record around its strong part
        return [("jra_L2_short", default_record("horizontal").trimmed(3.0, 7.0))]
    if suite == "shared":
        from vbi_exudyn.records.locate import records_dir as locate_records

        d = Path(records_dir) if records_dir is not None else locate_records(required=True)
        out = []
        for n in (names or list(avail)):
            f, kw = avail[n]
            p = d / f
            if not p.is_file():
                raise SpecError("records.file", str(p), f"record {n!r} of suite 'shared' is missing")
            out.append((n, read_record(p, name=n, **kw) if kw else read_record(p, name=n)))
        return out[:limit] if limit else out
    gms = fema_p695_set("far_field")
    out = []
    for i, gm in enumerate(gms):
        rid = gm.source.split("record ")[1].split(" ")[0] if "record " in gm.source else str(i)
        out.append((f"fema_ff_{i + 1:02d}_rec{rid}_{gm.component}".replace("/", "_").replace(" ", ""), gm))
    if names is not None:
        known = [n for n, _ in out]
        for n in names:
            if n not in known:
                raise SpecError("records.name", n, "is not in suite 'fema_far_field'")
        out = [o for o in out if o[0] in names]
    return out[:limit] if limit else out


def prepare_record(gm, duration: float, *, lead: float = 1.0):
    """A ``duration`` [s] window of ``gm``: from 1 s before its 5 % Arias time (if the record is
    longer than ``duration``), padded with zeros when shorter."""
    start = record_window(gm, duration, lead=lead)
    return window(gm, start, duration)


def record_window(gm, duration: float, *, lead: float = 1.0) -> float:
    """Start time [s] of the window of :func:`prepare_record`: 0 for a record no longer than
    ``duration``, else ``lead`` before its 5 % Arias time (on the record's time grid)."""
    from vbi_exudyn.records.intensity import _husid

    if gm.duration <= duration:
        return 0.0
    h = _husid(gm)
    t5 = float(np.interp(0.05, h / h[-1], gm.time)) if h[-1] > 0 else 0.0
    start = max(0.0, min(t5 - lead, gm.duration - duration))
    return round(start / gm.dt) * gm.dt


def window(gm, start: float, duration: float):
    """``gm`` from ``start`` for ``duration`` [s], padded with zeros when shorter (the same window
    cut from every component of one station keeps them aligned)."""
    if start > 0.0 or gm.duration > duration:
        gm = gm.trimmed(start, min(start + duration, gm.duration))
    if gm.duration < duration + 2 * gm.dt:
        gm = gm.padded(after=duration + 2 * gm.dt - gm.duration)
    return gm


@dataclass(frozen=True)
class CaseConfig:
    """Settings shared by all cases of one study."""

    layout: str = "fixed_movable"
    elements_per_span: int = 10
    duration: float = 20.0
    dt: float = 2.0e-3
    traffic_seed: int = 1
    lanes: int = 2
    max_per_lane: Optional[int] = None
    moving_state: str = "free_flow"

    def __post_init__(self):
        if self.lanes not in (2, 4):
            raise SpecError("config.lanes", self.lanes, "must be 2 or 4")
        if self.moving_state not in ("free_flow", "crawling"):
            raise SpecError("config.moving_state", self.moving_state, "must be 'free_flow' or 'crawling'")


def deck(cfg: CaseConfig):
    return load_model("reference_viaduct").viaduct(cfg.layout, elements_per_span=cfg.elements_per_span)


def lanes(cfg: CaseConfig):
    tm = load_model("traffic")
    return tr.lanes_from_data(tm.LANES if cfg.lanes == 2 else tm.LANES_4)


def traffic_for(case: str, cfg: CaseConfig) -> Tuple[tr.TrafficVehicle, ...]:
    """The traffic of a case (empty for the bridge alone), checked for fit and overlap."""
    check_case(case)
    L = deck(cfg).length
    if case == "bridge_alone":
        return ()
    if case in ("added_mass", "parked"):
        st = tr.standstill(lanes(cfg), L, seed=cfg.traffic_seed, max_per_lane=cfg.max_per_lane)
    elif case == "crawling" or (case == "moving" and cfg.moving_state == "crawling"):
        st = tr.crawling(lanes(cfg), L, cfg.duration, seed=cfg.traffic_seed, max_per_lane=cfg.max_per_lane)
    else:
        st = tr.free_flow(lanes(cfg), L, cfg.duration, seed=cfg.traffic_seed, max_per_lane=cfg.max_per_lane)
    tr.check_stream(st, L, cfg.duration)
    return st


def static_axle_loads(vehicle, g: float = 9.81) -> np.ndarray:
    """Static axle loads [N] on a rigid road: rigid body on the series suspension-tyre springs,
    plus each axle's unsprung weight (statically indeterminate for three axles)."""
    k = np.array([a.k_suspension if a.unsprung_mass == 0 else 1.0 / (1.0 / a.k_suspension + 1.0 / a.k_tyre)
                  for a in vehicle.axles])
    x = np.array([a.x for a in vehicle.axles])
    W = vehicle.body_mass * g
    if len(k) == 1:
        body = np.array([W])
    else:
        A = np.array([[k.sum(), (k * x).sum()], [(k * x).sum(), (k * x * x).sum()]])
        w, th = np.linalg.solve(A, [W, 0.0])
        body = k * (w + th * x)
    return body + np.array([a.unsprung_mass for a in vehicle.axles]) * g


def axle_positions(pl: vx.VehiclePlacement) -> np.ndarray:
    v = pl.vehicle
    return np.array([float(pl.position) - pl.direction * (v.axles[0].x - a.x) for a in v.axles])


def added_masses(stream, deck_spec, g: float = 9.81) -> Tuple[vx.PointMass, ...]:
    """Point masses (axle load / g) at the axle positions of parked vehicles, snapped to deck nodes."""
    xs = [0.0]
    for s in deck_spec.spans:
        xs.extend(xs[-1] + s * np.arange(1, deck_spec.elements_per_span + 1) / deck_spec.elements_per_span)
    nodes = np.array(xs)
    out = []
    for tv in stream:
        pl = tv.placement
        if pl.position is None:
            raise SpecError(f"vehicle[{tv.name}].position", None, "added mass needs vehicles at fixed positions")
        for i, (x, F) in enumerate(zip(axle_positions(pl), static_axle_loads(pl.vehicle, g))):
            xn = float(nodes[np.argmin(np.abs(nodes - x))])
            out.append(vx.PointMass(name=f"{tv.name}_ax{i + 1}", x=xn, mass=float(F / g)))
    return tuple(out)


def build_case(case: str, *, record, cfg: Optional[CaseConfig] = None, name: Optional[str] = None,
               **overrides) -> vx.Scenario:
    """The scenario of ``case`` under ``record`` (a GroundMotion, longitudinal; ``None``: no earthquake)."""
    check_case(case)
    cfg = cfg or CaseConfig()
    if overrides:
        import dataclasses

        keymap = {k: v for k, v in overrides.items()}
        bad = [k for k in keymap if k not in {f.name for f in dataclasses.fields(CaseConfig)}]
        if bad:
            raise SpecError("build_case", bad[0], f"unknown setting; valid: {[f.name for f in dataclasses.fields(CaseConfig)]}")
        cfg = dataclasses.replace(cfg, **keymap)
    d = deck(cfg)
    stream = traffic_for(case, cfg)
    kw = {}
    if case == "added_mass":
        kw["point_masses"] = added_masses(stream, d)
    elif stream:
        kw["vehicles"] = tuple(tv.placement for tv in stream)
    if record is not None:
        kw["excitation"] = vx.Excitation.uniform(longitudinal=prepare_record(record, cfg.duration))
    xs = d.support_positions
    pts = tuple(0.5 * (xs[i] + xs[i + 1]) for i in range(len(xs) - 1))
    return vx.Scenario(deck=d, duration=cfg.duration, dt=cfg.dt, outputs=vx.OutputSpec(deck_points=pts),
                       name=name or case, **kw)
