"""Study: the 3D reference viaduct under 3-component ground motion, bridge alone vs moving traffic.

Bridge: ``models/reference_viaduct_3d.py``; vehicles: ``models/vehicle_library_3d.py`` (a car
and a truck per lane, both directions, 60 km/h). Record: the built-in JRA 2017 L2 Type II
horizontal synthetic as H1, the same record delayed 2.5 s and scaled 0.8 as a stand-in H2 (no
second built-in component exists), its vertical companion; incidence ``incidence_deg``.

The cases run through the study runner ``vbi_exudyn.study.run_grid`` (store in ``DIR/runs_grid``,
``--resume``, local processes or Dask). For each case the table holds the standard
``bridge_metrics`` columns and the study's own: pier drifts (x, z), base-hinge ductilities in both
planes, bearing displacements, midspan torsion and, for traffic, the vehicle safety peaks (roll,
lateral slip, wheel lift-off count, minimum wheel load / static wheel load).

Run::

    vbi-exudyn study models/studies/transverse_traffic.py --out DIR [--quick]
    python models/studies/transverse_traffic.py --out DIR [--quick]
"""
from __future__ import annotations

import argparse
import csv
import importlib.util
import json
import os
from pathlib import Path

import numpy as np

import vbi_exudyn as vx
from vbi_exudyn.records import default_record

HERE = os.path.dirname(os.path.abspath(__file__))
CASES = ("bridge_alone", "moving")
PARAMETERS = {"case": "moving", "duration": 10.0, "dt": 1.0e-3, "elements_per_span": 20, "pier_elements": 8,
              "incidence_deg": 30.0, "pga_scale": 1.0, "speed_kmh": 60.0, "record": "jra"}
#: ``record``: 'jra' = the built-in synthetic (H2 a delayed, scaled stand-in, plus its vertical companion);
#: 'kobe_jma' = the real two horizontal components N-S / E-W of JMA Kobe 1995 from the records directory
#: (``--records DIR`` / ``VBI_EXUDYN_RECORDS`` / ./shared/records, ../shared/records)
#: (no vertical component in that file), starting 1 s before its strong part
RECORDS = ("jra", "kobe_jma")
QUICK = {"duration": 1.0, "dt": 2.0e-3, "elements_per_span": 6, "pier_elements": 4}
FLEET = (("car_L1", "passenger_car", "L1", 0.1), ("truck_L1", "two_axle_truck", "L1", 0.6),
         ("car_L2", "passenger_car", "L2", 0.2), ("truck_L2", "two_axle_truck", "L2", 0.7))


def _load(name):
    path = os.path.join(os.path.dirname(HERE), f"{name}.py")
    spec = importlib.util.spec_from_file_location(f"_study3d_{name}", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def excitation(incidence_deg: float, pga_scale: float, record: str = "jra") -> vx.Excitation:
    pga_scale = vx.errors.check_positive("pga_scale", pga_scale)
    if record not in RECORDS:
        raise vx.SpecError("record", record, f"must be one of {RECORDS}")
    if record == "kobe_jma":
        from vbi_exudyn.records import read_record
        from vbi_exudyn.records.intensity import _husid
        from vbi_exudyn.records.locate import records_dir
        from vbi_exudyn.seismic_traffic.cases import SHARED_RECORDS

        f, kw = SHARED_RECORDS["kobe_jma_ns"]
        path = records_dir(required=True) / f
        if not path.is_file():
            raise vx.SpecError("records.file", str(path), "the shared Kobe JMA record is missing")
        ns = read_record(path, name="kobe_jma_ns", **kw).scaled(pga_scale)
        ew = read_record(path, name="kobe_jma_ew", **{**kw, "column": 1}).scaled(pga_scale)
        # one window for both components (they must stay synchronous): from 1 s before the N-S 5 % Arias time
        h = _husid(ns)
        t0 = max(0.0, round((float(np.interp(0.05, h / h[-1], ns.time)) - 1.0) / ns.dt) * ns.dt)
        ns, ew = ns.trimmed(t0, ns.duration), ew.trimmed(t0, ew.duration)
        return vx.Excitation.uniform(longitudinal=ns, transverse=ew, incidence_deg=incidence_deg)
    h1 = default_record("horizontal").scaled(pga_scale)
    h2 = h1.delayed(2.5).trimmed(0.0, h1.duration).scaled(0.8)
    return vx.Excitation.uniform(longitudinal=h1, transverse=h2, vertical=default_record("vertical").scaled(pga_scale),
                                   incidence_deg=incidence_deg)


def build(*, case, duration, dt, elements_per_span, pier_elements, incidence_deg, pga_scale, speed_kmh, record="jra"):
    """One case as a spatial :class:`vbi_exudyn.Scenario`."""
    if case not in CASES:
        raise vx.SpecError("case", case, f"must be one of {CASES}")
    rv3, lib = _load("reference_viaduct_3d"), _load("vehicle_library_3d")
    veh = ()
    if case == "moving":
        sp = vx.SpeedProfile.constant(speed_kmh / 3.6)
        veh = tuple(vx.VehiclePlacement(vehicle=lib.make_vehicle_3d(kind, name), lane=lane, entry_time=t0,
                                          direction=1 if lane == "L1" else -1, speed=sp)
                    for name, kind, lane, t0 in FLEET)
    return vx.Scenario(deck=rv3.deck(elements_per_span=elements_per_span, pier_elements=pier_elements), vehicles=veh,
                       duration=duration, dt=dt, excitation=excitation(incidence_deg, pga_scale, record),
                       name=f"transverse_{case}")


def metrics(res: vx.Results) -> dict:
    """The study's own columns; channel and meta names of the one result schema (vbi_exudyn.schema):
    ``hinge`` = the longitudinal-plane hinge (moment about z), ``transverse`` = the one about x."""
    pk = lambda k: float(np.abs(res[k]).max())  # noqa: E731
    m = {}
    for p in ("P1", "P2"):
        m[f"{p}_drift_x"] = pk(f"pier/{p}/top/ux_rel")
        m[f"{p}_drift_z"] = pk(f"pier/{p}/top/uz_rel")
        h = res.meta["hinges"][p]
        m[f"{p}_hinge_ductility"] = float(h["ductility"])
        m[f"{p}_hinge_transverse_ductility"] = float(h["transverse"]["ductility"])
    for b in ("A1L", "P2L", "A2R"):
        m[f"bearing_{b}_ux_rel"] = pk(f"bearing/{b}/ux_rel")
    m["torsion_midspan2"] = pk("deck/x=45/torsion")
    m["deck_az_midspan2"] = pk("deck/x=45/az")
    names = sorted({n.split("/")[1] for n in res.names("vehicle/*/body/roll")})
    if names:
        m["vehicle_max_roll"] = max(pk(f"vehicle/{v}/body/roll") for v in names)
        m["vehicle_max_lateral_slip"] = max(pk(n) for n in res.names("vehicle/*/lateral_slip"))
        m["wheel_lift_offs"] = int(sum(np.count_nonzero(np.diff(res[n]) > 0.5) for n in res.names("vehicle/*/lift_off")))
        swl = res.meta["static_wheel_loads"]
        m["min_wheel_load_ratio"] = min(float(res[f"vehicle/{v}/{w}/contact_force"].min() / swl[v][w])
                                        for v in swl for w in swl[v])
    m["wall_time_s"] = float(res.meta["wall_time_s"])
    return m


def summarize(res: vx.Results, params: dict) -> dict:
    """run_grid summary: the standard :func:`vbi_exudyn.study.metrics.bridge_metrics` (drifts over the
    reference pier height) and the study's own :func:`metrics`."""
    from vbi_exudyn.study.metrics import bridge_metrics

    return {**bridge_metrics(res, pier_height=_load("reference_viaduct_3d").PIER["H"]), **metrics(res)}


def run_cases(*, out_dir, executor="local", workers=None, scheduler=None, resume=False, quick=False,
              **overrides) -> list:
    """Both cases through :func:`vbi_exudyn.study.run_grid` (store, resume, local or Dask); rows
    ``{"case": ..., **metrics}`` from the stored run records (a metric a case has no part for, e.g.
    the vehicle columns of the bridge alone, is absent, not NaN)."""
    from vbi_exudyn.study import Run, run_grid
    from vbi_exudyn.study.core import ScriptFunction
    from vbi_exudyn.study.script import KwargsCall
    from vbi_exudyn.study.store import StudyStore

    p = {**PARAMETERS, **(QUICK if quick else {}), **overrides}
    here = os.path.abspath(__file__)
    table = run_grid([Run(key=case, params={**p, "case": case}) for case in CASES],
                     KwargsCall(ScriptFunction(here, "build", __name__)), ScriptFunction(here, "summarize", __name__),
                     Path(out_dir) / "runs_grid", executor=executor, workers=workers, scheduler=scheduler,
                     resume=resume, progress=False)
    failed = table[table["status"] != "ok"]
    if len(failed):
        r = failed.iloc[0]
        raise vx.SolveError(f"case {r['key']!r} failed: {r['error']}", float("nan"))
    records = StudyStore(Path(out_dir) / "runs_grid").read_records()
    return [{"case": case, **records[case]["metrics"]} for case in CASES]


def run_study(out_dir, *, executor="local", workers=None, scheduler=None, resume=False, quick=False, **overrides):
    """Runs both cases through ``run_grid`` (its store in ``out_dir/runs_grid``) and writes table.csv
    and summary.json (the ratios moving / bridge alone)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rows = run_cases(out_dir=out, executor=executor, workers=workers, scheduler=scheduler, resume=resume, quick=quick,
                     **overrides)
    keys = sorted({k for r in rows for k in r}, key=lambda k: (k != "case", k))
    tmp = out / "table.csv.tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, out / "table.csv")
    base = rows[0]
    ratios = {k: (r[k] / base[k] if isinstance(base.get(k), float) and base[k] else None)
              for r in rows[1:] for k in r if k in base and k != "case"}
    tmp = out / "summary.json.tmp"
    tmp.write_text(json.dumps({"rows": rows, "moving_over_bridge_alone": ratios}, indent=2))
    os.replace(tmp, out / "summary.json")
    return rows


def main(argv=None) -> int:
    import sys

    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--record", default="jra", choices=RECORDS)
    ap.add_argument("--duration", type=float, default=None)
    ap.add_argument("--records", default=None, help="directory of the real records (else $VBI_EXUDYN_RECORDS, "
                                                    "./shared/records or ../shared/records)")
    a = ap.parse_args(argv)
    try:
        from vbi_exudyn.records.locate import use_records_dir

        ov = {"record": a.record, **({"duration": a.duration} if a.duration else {})}
        with use_records_dir(a.records or None, field="--records"):
            for r in run_study(a.out, quick=a.quick, **ov):
                print(r)
    except (vx.SpecError, vx.RecordFormatError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except vx.SolveError as e:
        print(f"error: the solver stopped: {e}", file=sys.stderr)
        return 3
    except KeyboardInterrupt:
        print("interrupted (Ctrl-C); nothing of the unfinished case was written", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
