"""Study: do the vehicles on an urban viaduct make its seismic response worse or better, and why?

This is the first study (legacy viaduct, one seed, recorded records). Its "moving" case is the
spring-held braked-car model, not moving traffic (issue 13). The study version 2 (issue 16:
designed viaduct, scaled suites, seeds, statistics, energy, mass sweep, IDA, claims table) is
``models/studies/seismic_traffic_v2.py``, where that case is only the sensitivity ``moving_held``.

Cases (``vbi_exudyn.seismic_traffic.cases``) under the same record: bridge alone, congested traffic
as added mass, the same traffic parked as dynamic systems, moving free-flow traffic (and
optionally crawling traffic), on the reference viaduct (``models/reference_viaduct.py``),
vehicles from ``models/vehicle_library.py``, traffic data from ``models/traffic.py``.

Run::

    vbi-exudyn study models/studies/traffic_vs_bridge_alone.py --out DIR [--quick]
    python models/studies/traffic_vs_bridge_alone.py --out DIR [--quick] [--suites shared,fema_far_field]
        [--limit N] [--workers N] [--resume] [--layout elastomeric] [--records DIR]

The real records of the 'shared' suite are read from ``--records DIR``, else from the directory in
the environment variable ``VBI_EXUDYN_RECORDS``, else ./shared/records or ../shared/records of the
current directory (``vbi_exudyn.records.locate.records_dir``).

Writes ``DIR/report.md`` with tables and PNG figures, ``DIR/table.csv``, ``DIR/modal.json`` and
one JSON + NPZ per run in ``DIR/runs/`` (``--resume`` skips runs already there).
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

import vbi_exudyn as vx
from vbi_exudyn.records.locate import use_records_dir
from vbi_exudyn.errors import SpecError
from vbi_exudyn.seismic_traffic import use_models_dir

# the reference models beside this script (models/), wherever the package is installed
use_models_dir(Path(__file__).resolve().parents[1])

from vbi_exudyn.seismic_traffic import cases as C  # noqa: E402
from vbi_exudyn.seismic_traffic import comparison, histories, modal, report  # noqa: E402

PARAMETERS = {"case": "moving", "suites": "shared", "limit": 0, "cases": ",".join(C.CASES), "duration": 20.0,
              "dt": 2.0e-3, "elements_per_span": 10, "layout": "fixed_movable", "traffic_seed": 1, "lanes": 2,
              "max_per_lane": 0, "record": ""}
QUICK = {"suites": "quick", "duration": 4.0, "dt": 2.0e-3, "elements_per_span": 4, "max_per_lane": 3}

HISTORY_CHANNELS = ("pier/*/top/ux_rel", "pier/*/hinge/rotation", "pier/*/hinge/moment", "bearing/*/ux_rel")


def config(p: dict) -> C.CaseConfig:
    return C.CaseConfig(layout=p["layout"], elements_per_span=int(p["elements_per_span"]), duration=float(p["duration"]),
                        dt=float(p["dt"]), traffic_seed=int(p["traffic_seed"]), lanes=int(p["lanes"]),
                        max_per_lane=int(p["max_per_lane"]) or None)


def records_of(p: dict):
    """[(name, GroundMotion)] of every suite in ``p['suites']`` (a missing suite/record is a SpecError)."""
    out = []
    names = [n for n in str(p.get("record", "")).split(",") if n] or None
    for s in [s for s in str(p["suites"]).split(",") if s]:
        out.extend(C.record_suite(s, names=names if s != "fema_far_field" or names else None,
                                  limit=int(p.get("limit", 0)) or None))
    return out


def build(**p):
    """Model-script interface (``vbi-exudyn run``): one case under the first record of the suites."""
    name, gm = records_of(p)[0]
    return C.build_case(p["case"], record=gm, cfg=config(p), name=f"{name}__{p['case']}")


def build_run(params: dict):
    """run_grid interface: params = PARAMETERS-like dict with 'case' and 'record' (one name)."""
    gm = dict(records_of(params))[params["record"]]
    return C.build_case(params["case"], record=gm, cfg=config(params), name=f"{params['record']}__{params['case']}")


def summarize_run(results, params: dict) -> dict:
    m = comparison.metrics(results)
    m.update(record=params["record"], case=params["case"], wall_time_s=float(results.meta.get("wall_time_s", np.nan)))
    return m


def _run_one(args):
    """Run one (record, case) and write runs/<record>__<case>.{json,npz}; returns the metrics."""
    params, out_dir = args
    run_dir = Path(out_dir) / "runs"
    stem = f"{params['record']}__{params['case']}"
    js = run_dir / f"{stem}.json"
    if params.get("_resume") and js.is_file():
        return json.loads(js.read_text())
    gm = params.pop("_gm")
    sc = C.build_case(params["case"], record=gm, cfg=config(params), name=stem)
    t0 = time.perf_counter()
    try:
        res = vx.simulate(sc)
        m = comparison.metrics(res)
        m["complete"] = bool(res.complete)  # False for a run stopped early (meta["stopped"])
    except vx.SolveError as e:
        res = e.partial_results
        m = comparison.metrics(res, failed=True) if res is not None else {"valid": False, "stopped": ""}
        m["complete"] = False
        m["error"] = str(e)
    m.update(record=params["record"], case=params["case"], wall_time_s=time.perf_counter() - t0)
    run_dir.mkdir(parents=True, exist_ok=True)
    if res is not None:
        histories.save(res, run_dir / f"{stem}.npz", HISTORY_CHANNELS, dt=sc.dt)
    js.write_text(json.dumps(m, default=float, indent=1))
    return m


def _load_history(out_dir, record, case):
    return histories.load(Path(out_dir) / "runs" / f"{record}__{case}.npz")


def run_study(out_dir, *, executor="local", workers=None, scheduler=None, resume=False, quick=False, **overrides):
    """Run every (record, case), then write report.md, table.csv, modal.json and the figures.

    Runs sequentially (or in a local process pool with ``workers > 1``) with ``vx.simulate``. Each
    run writes its metrics (JSON) and decimated histories (NPZ) under ``out_dir/runs`` for the
    report's figures. (``vbi_exudyn.study.run_grid`` — Dask, resumable stores — is the tool for
    larger parameter grids; this study keeps its own pool so the report can read the histories.)"""
    import pandas as pd

    p = dict(PARAMETERS)
    if quick:
        p.update(QUICK)
    for k, v in overrides.items():
        if k not in PARAMETERS:
            raise SpecError("study parameter", k, f"unknown; valid: {', '.join(PARAMETERS)}")
        p[k] = type(PARAMETERS[k])(v) if not isinstance(v, type(PARAMETERS[k])) else v
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    case_list = [c for c in str(p["cases"]).split(",") if c]
    for c in case_list:
        C.check_case(c)
    cfg = config(p)
    recs = records_of(p)  # all records and cases are checked before any simulation starts
    for c in case_list:
        C.traffic_for(c, cfg)
    jobs = []
    for name, gm in recs:
        for c in case_list:
            q = dict(p, record=name, case=c, _gm=gm, _resume=resume)
            jobs.append((q, str(out)))
    t0 = time.perf_counter()
    rows = []
    if workers and workers > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=workers) as ex:
            for m in ex.map(_run_one, jobs):
                rows.append(m)
                print(f"  {m['record']:<28} {m['case']:<13} {m['wall_time_s']:6.1f} s", flush=True)
    else:
        for j in jobs:
            m = _run_one(j)
            rows.append(m)
            print(f"  {m['record']:<28} {m['case']:<13} {m['wall_time_s']:6.1f} s", flush=True)
    df = comparison.with_ratios(pd.DataFrame(rows))
    df.to_csv(out / "table.csv", index=False)
    write_outputs(out, df, p, recs, wall=time.perf_counter() - t0)
    return df


def modal_info(p: dict, recs=()) -> dict:
    cfg = config(p)
    scs = {c: C.build_case(c, record=None, cfg=cfg).replace(duration=0.01, dt=0.002)
           for c in ("bridge_alone", "added_mass", "parked")}
    mi = modal.modal_comparison(scs["bridge_alone"], scs["parked"], n_bridge=6, n_coupled=200)
    mi["coupled_bridge_dominated"] = modal.bridge_dominated(mi["coupled"])
    mi.update(modal.explanation(mi, scs, {n: C.prepare_record(gm, float(p["duration"])) for n, gm in recs}))
    mi["coupled"] = [r for r in mi["coupled"] if r["mac"] >= 0.3][:40]
    return mi


def findings(df, mi, recs, duration: float = 20.0) -> list:
    from vbi_exudyn.records import response_spectrum

    notes = []
    sub = df[df["case"] != "bridge_alone"]
    for c in sub["case"].unique():
        s = sub[sub["case"] == c]
        parts = []
        for k, lab in (("pier_top_ux_rel_max", "pier-top displacement"), ("ductility_max", "hinge ductility"),
                       ("bearing_ux_rel_max", "bearing displacement"), ("pier_top_ax_max", "pier-top acceleration"),
                       ("deck_ax_max", "deck longitudinal acceleration")):
            col = f"{k}/alone"
            if col in s and s[col].notna().any():
                parts.append(f"{lab} ×{s[col].mean():.3f} (range {s[col].min():.3f}–{s[col].max():.3f})")
        notes.append(f"**{c}** vs bridge alone, mean over {len(s)} record(s): " + "; ".join(parts) + ".")
    b1 = next((r for r in mi["bridge"] if r["kind"] == "deck_axial"), None)
    c1 = next((r for r in mi["coupled_bridge_dominated"] if r["bridge_mode"] == (b1 or {}).get("mode")), None)
    if b1 and c1:
        notes.append(f"Fundamental longitudinal mode: T = {b1['T_s']:.3f} s bridge alone, {c1['T_s']:.3f} s with the "
                     f"parked traffic (coupled mode {c1['mode']}, MAC {c1['mac']:.2f}); the vehicles move "
                     f"{c1['longitudinal']} with the deck longitudinally (in-phase weight fraction "
                     f"{c1['longitudinal_in_phase_fraction']:.2f}).")
        ratios = []
        for name, gm in recs:
            rs = response_spectrum(C.prepare_record(gm, duration),
                                   [b1["T_s"], c1["T_s"]], 0.05)
            ratios.append(rs.psa[1] / rs.psa[0])
        sd = np.array(ratios) * (c1["T_s"] / b1["T_s"]) ** 2
        am = df[df["case"] == "added_mass"].set_index("record")
        col = "pier_top_ux_rel_max/alone"
        if col in am and len(am):
            y = np.array([am[col].get(n, np.nan) for n, _ in recs], dtype=float)
            ok = np.isfinite(y)
            if ok.sum() >= 3:
                r = float(np.corrcoef(sd[ok], y[ok])[0, 1])
                notes.append(f"Elastic spectral-displacement ratio Sd(T_coupled)/Sd(T_alone) = PSa ratio × "
                             f"(T_c/T_a)²: mean {np.mean(sd):.3f} (range {np.min(sd):.3f}–{np.max(sd):.3f}); "
                             f"its correlation with the added-mass pier-top displacement ratio over the records "
                             f"is {r:.2f}: the elastic period shift accounts for only part of the "
                             "record-to-record variation; the rest comes from the inelastic response (yielding "
                             "lengthens the effective period further, where the records' spectra differ).")
        notes.append("PSa(T_coupled)/PSa(T_alone) of the records: " + ", ".join(
            f"{n} {r:.3f}" for (n, _), r in zip(recs, ratios)) + " — the elastic-spectrum change the period shift "
            "alone would cause (the hinges yield, so the actual change also depends on the inelastic response).")
    notes.append("At the deck ends a wheel keeps its spatial position (its material coordinate shifts by the "
                 "joint's relative displacement), and the longitudinal tyre force is limited to the tyre friction "
                 "times the wheel load, so vehicle longitudinal accelerations stay below about mu g plus the "
                 "vertical coupling.")
    notes.append("Model limits: 2D (all lanes on one girder line); longitudinal tyre coupling is a spring-damper "
                 "per axle that slides at the tyre friction limit; ground motion longitudinal only; "
                 "dt = 2 ms (the README quotes up to a few % of PGA integrator noise in support accelerations at "
                 "dt > 1 ms, which affects pier-top/deck absolute accelerations of all cases alike).")
    return notes


def write_outputs(out: Path, df, p: dict, recs, wall: float = float("nan")):
    mi = modal_info(p, recs)
    (out / "modal.json").write_text(json.dumps(mi, indent=1, default=float))
    figs = []
    for name, _ in recs[:2]:
        hist = {c: h for c in df["case"].unique() if (h := _load_history(out, name, c)) is not None}
        if hist:
            figs += report.history_figures(hist, out, name)
    figs.append(report.spectra_figure({n: gm for n, gm in recs[:8]}, mi, out))
    figs += report.modal_figures({n: C.prepare_record(gm, float(p["duration"])) for n, gm in recs[:8]}, mi, out)
    if (df["case"] != "bridge_alone").any():
        figs.append(report.ratio_figure(df, out))
    settings = {k: p[k] for k in ("suites", "duration", "dt", "elements_per_span", "layout", "traffic_seed", "lanes",
                                  "max_per_lane")}
    settings["records run"] = int(df["record"].nunique())
    settings["runs"] = len(df)
    settings["wall time [s]"] = round(wall, 1)
    notes = findings(df, mi, recs, float(p["duration"]))
    incomplete = df[df.get("complete", True) == False] if "complete" in df else df.iloc[:0]  # noqa: E712
    if len(incomplete):
        notes.append("Incomplete runs (solver failed or run stopped, see Validity): " + ", ".join(f"{r.record}/{r.case}" for r in incomplete.itertuples()))
    return report.write_report(out, df=df, modal=mi, figures=figs, notes=notes, settings=settings)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--resume", action="store_true")
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--suites", default=None, help="comma list of quick, shared, fema_far_field")
    ap.add_argument("--limit", type=int, default=None, help="records per suite")
    ap.add_argument("--cases", default=None)
    ap.add_argument("--record", default=None, help="comma list of record names")
    ap.add_argument("--layout", default=None, help="bearing layout of models/reference_viaduct.py "
                                                   "(fixed_movable or elastomeric)")
    ap.add_argument("--records", default=None, help="directory of the real records of the 'shared' suite "
                                                    "(else $VBI_EXUDYN_RECORDS, ./shared/records, ../shared/records)")
    a = ap.parse_args(argv)
    ov = {k: v for k, v in (("suites", a.suites), ("limit", a.limit), ("cases", a.cases), ("record", a.record),
                            ("layout", a.layout)) if v is not None}
    try:
        with use_records_dir(a.records, field="--records"):
            run_study(a.out, workers=a.workers, resume=a.resume, quick=a.quick, **ov)
    except (SpecError, vx.RecordFormatError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        again = [a for a in (argv if argv is not None else sys.argv[1:]) if a != "--resume"]
        print(f"interrupted (Ctrl-C); finished runs are in {Path(a.out) / 'runs'}; continue with: python "
              f"{Path(__file__).name} {' '.join(again)} --resume", file=sys.stderr)
        return 130
    print(f"wrote {Path(a.out) / 'report.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
