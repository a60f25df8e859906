"""report.md and figures of the seismic traffic study v2 (``models/studies/seismic_traffic_v2.py``).

Sections: size label and settings (with the wall times that the "wall time 0" bug hid), case
families and the design live load, records, validity, the claims table, per-component results
with statistics, energy partition, mass sweep, IDA and fragilities, modal explanation, figures,
limits.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from . import claims as CL
from . import energy as E
from . import families as F
from . import intensity as I
from . import statistics as S
from .report import _plt, _save, md_table, modal_figures, modal_section, validity_section

#: per-component metrics of the statistics section and the claims (each pier, each bearing, deck)
KEY_METRICS = ("pier_top_ux_P1", "pier_top_ux_P2", "drift_P1", "drift_P2", "displacement_ductility_P1",
               "displacement_ductility_P2", "base_shear_P1", "base_shear_P2", "residual_drift_P1",
               "pier_top_ax_P1", "pier_top_ax_P2", "bearing_ux_P2", "bearing_ux_A1", "bearing_force_P1",
               "bearing_force_P2", "bearing_energy_P2", "deck_ax_max", "deck_ay_max", "energy_hinges",
               "energy_friction", "energy_damping", "energy_hinges_dissipated")
COMPONENT_COLS = ("pier_top_ux_P1", "pier_top_ux_P2", "drift_P1", "drift_P2", "displacement_ductility_P1",
                  "displacement_ductility_P2", "base_shear_P1", "base_shear_P2", "residual_drift_P1",
                  "residual_drift_P2", "pier_top_ax_P1", "pier_top_ax_P2", "bearing_ux_A1", "bearing_ux_P1",
                  "bearing_ux_P2", "bearing_ux_A2", "bearing_force_A1", "bearing_force_P1", "bearing_force_P2",
                  "bearing_force_A2", "bearing_energy_A1", "bearing_energy_P2", "bearing_energy_A2", "deck_ax_max",
                  "deck_ay_max")
COLORS = {"bridge_alone": "k", "added_mass": "tab:blue", "parked": "tab:orange", "moving_held": "tab:green"}


def _rows(df):
    return df.to_dict("records")


#: the linearisation state of the modal explanation
MODAL_STATE = "movable bearings sliding (mu = 0)"


def modal_info(cfg, recs, n_coupled: int = 120) -> dict:
    """Modal comparison of the bridge alone and the parked traffic (seed 1) plus the explanation
    (partners, governing mode per case, spectral demand at each mode's own damping).

    The modes are those of the **sliding** state (movable bearings with μ = 0, :data:`MODAL_STATE`):
    during strong shaking the movable bearings slide and the fixed pier P1 carries the deck
    (T1 = 0.546 s, the period the suites are scaled at); with the bearings stuck (the initial
    stiffness) T1 would be 0.19 s, a state the records leave in their first strong cycle."""
    from ..reference_bridge import viaduct
    from . import modal

    d = viaduct(cfg.layout, elements_per_span=cfg.elements_per_span, mu=0.0)
    scs = {c: F.build(c, record=None, cfg=cfg).replace(duration=0.01, dt=0.002, deck=d)
           for c in ("bridge_alone", "added_mass", "parked")}
    mi = modal.modal_comparison(scs["bridge_alone"], scs["parked"], n_bridge=6, n_coupled=n_coupled)
    mi["coupled_bridge_dominated"] = modal.bridge_dominated(mi["coupled"])
    mi.update(modal.explanation(mi, scs, {sr.name: F.prepare_pair(sr.horizontal, None, cfg.duration)[0] for sr in recs}))
    mi["coupled"] = [r for r in mi["coupled"] if r["mac"] >= 0.3][:40]
    return mi


def _main(df):
    lv = sorted(df["level"].unique())
    main = 1.0 if 1.0 in lv else lv[0]
    return df[df["level"] == main], main


def statistics_rows(df, metrics=KEY_METRICS) -> list:
    sub, _ = _main(df)
    ms = [m for m in metrics if m in sub.columns]
    return S.ratio_statistics(sub, ms, as_frame=False)


def sweep_section(df, out, stats) -> tuple:
    sub, _ = _main(df)
    sw = sub[sub["case"].str.startswith("sweep_")]
    if not len(sw):
        return [], []
    rows = []
    for c in sorted(sw["case"].unique(), key=lambda c: (c.split("_")[1], F.family_of(c)[1])):
        fam, frac = F.family_of(c)
        s = sw[sw["case"] == c]
        r = {"case": c, "family": fam.name, "target_percent": 100 * frac,
             "traffic_t": float(s["traffic_mass_t"].mean())}
        for m in ("pier_top_ux_P1", "drift_P1", "pier_top_ax_P1", "bearing_ux_P2"):
            st = next((x for x in stats if x["metric"] == m and x["case"] == c), None)
            r[m] = CL.fmt_ratio(st) if st else "–"
        rows.append(r)
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 4))
    for fam, mk in (("sweep_parked", "o-"), ("sweep_added_mass", "s--")):
        pts = []
        for c in sw["case"].unique():
            f, frac = F.family_of(c)
            if f.name != fam:
                continue
            st = next((x for x in stats if x["metric"] == "pier_top_ux_P1" and x["case"] == c), None)
            if st and math.isfinite(st["geometric_mean"]):
                pts.append((100 * frac, st["geometric_mean"], st["ci_low"], st["ci_high"]))
        pts.sort()
        if pts:
            a = np.array(pts, dtype=float)
            ax.plot(a[:, 0], a[:, 1], mk, label=fam)
            ok = np.isfinite(a[:, 2])
            if ok.any():
                ax.fill_between(a[ok, 0], a[ok, 2], a[ok, 3], alpha=0.2)
    ax.axhline(1.0, color="k", lw=0.7)
    ax.set_xlabel("traffic mass [% of deck mass]  (JRA B live load ≈ 28 %)")
    ax.set_ylabel("P1 pier-top displacement / bridge alone (GM)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    f = _save(fig, Path(out) / "mass_sweep.png")
    return rows, [f]


def ida_section(df, out) -> tuple:
    levels = sorted(df["level"].unique())
    if len(levels) < 2:
        return ["Only one intensity level was run (`--levels`): no IDA in this run.", ""], []
    fams = [c for c in df[df["level"] != _main(df)[1]]["case"].unique() if c != "bridge_alone"]
    txt = ["Effect of traffic against intensity: GM ratio to the bridge alone per level (the same motions "
           "scaled by the level factor), with the damage states reached by P1.", ""]
    rows = []
    for lvl in levels:
        s = df[df["level"] == lvl]
        for c in fams:
            if c not in set(s["case"]):
                continue
            st = S.ratio_statistics(s, ["drift_P1", "pier_top_ax_P1", "bearing_ux_P2"], [c], as_frame=False)
            ds = s[s["case"] == c]["damage_state_P1"].value_counts().to_dict() if "damage_state_P1" in s else {}
            dsa = (s[s["case"] == "bridge_alone"]["damage_state_P1"].value_counts().to_dict()
                   if "damage_state_P1" in s else {})
            rows.append({"level": lvl, "Sa(T1) median [g]": float(np.exp(np.log(s["sa_t1_g"]).mean())), "case": c,
                         **{r["metric"]: CL.fmt_ratio(r) for r in st},
                         "P1 states alone": ", ".join(f"{k} {v}" for k, v in sorted(dsa.items())),
                         f"P1 states {c}": ", ".join(f"{k} {v}" for k, v in sorted(ds.items()))})
    cols = list(dict.fromkeys(k for r in rows for k in r))
    txt += [md_table(rows, cols), ""]
    fr = I.fragilities(_rows(df), ["bridge_alone"] + fams, ["P1", "P2"])
    txt += ["Fragility of each damage state (censored lognormal MLE on the IDA capacities, Baker 2015; IM = "
            "Sa(T1, 5 %) [g] of the motion as run; NaN where no or every record reached the state):", "",
            md_table(fr, ["case", "pier", "state", "median_g", "beta", "n", "n_censored", "note"]), ""]
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 4))
    x = np.linspace(0.01, 1.3 * max(float(df["sa_t1_g"].max()), 0.1), 200)
    for r in fr:
        if r["pier"] == "P1" and math.isfinite(r["median_g"]) and math.isfinite(r["beta"]) and r["beta"] > 0:
            from scipy import stats as ss

            ax.plot(x, ss.norm.cdf(np.log(x / r["median_g"]) / r["beta"]),
                    ls="-" if r["case"] == "bridge_alone" else "--", color=COLORS.get(r["case"], "tab:red"),
                    label=f"{r['case']}: {r['state']}")
    ax.set_xlabel("Sa(T1, 5 %) [g]")
    ax.set_ylabel("P(damage state reached), pier P1")
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7)
    fig.tight_layout()
    return txt, [_save(fig, Path(out) / "fragility_P1.png")]


def component_figure(df, out) -> Path:
    sub, _ = _main(df)
    cols = [c for c in ("pier_top_ux_P1", "drift_P1", "pier_top_ax_P1", "pier_top_ax_P2", "base_shear_P1",
                        "bearing_ux_P2", "bearing_force_P2", "deck_ax_max") if f"{c}/alone" in sub]
    cases = [c for c in ("added_mass", "parked", "moving_held") if c in set(sub["case"])]
    plt = _plt()
    fig, ax = plt.subplots(figsize=(10, 4.2))
    w = 0.8 / max(len(cases), 1)
    for i, c in enumerate(cases):
        y = sub[sub["case"] == c][[f"{k}/alone" for k in cols]].astype(float)
        gm = np.exp(np.log(y).mean()).values
        ax.bar(np.arange(len(cols)) + i * w, gm, w, color=COLORS.get(c), label=c + (" (sensitivity)" if c == "moving_held" else ""))
    ax.axhline(1.0, color="k", lw=0.7)
    ax.set_xticks(np.arange(len(cols)) + 0.4 - w / 2)
    ax.set_xticklabels(cols, rotation=30, ha="right", fontsize=8)
    ax.set_ylabel("GM ratio to the bridge alone")
    ax.grid(alpha=0.3, axis="y")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return _save(fig, Path(out) / "component_ratios.png")


def energy_figure(rows, out) -> Path:
    plt = _plt()
    fig, ax = plt.subplots(figsize=(9, 4))
    terms = [t for t in E.TERMS if t != "balance_error"]
    bottom = np.zeros(len(rows))
    for t in terms:
        v = np.array([r[t] for r in rows], dtype=float)
        ax.bar(range(len(rows)), v, bottom=bottom, label=E.TERMS[t])
        bottom += v
    ax.set_xticks(range(len(rows)))
    ax.set_xticklabels([r["case"] for r in rows], rotation=30, ha="right", fontsize=8)
    ax.set_ylabel("share of the input energy at the end")
    ax.legend(fontsize=7, loc="lower right")
    ax.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    return _save(fig, Path(out) / "energy_partition.png")


def history_figures(df, out, recs) -> list:
    from .report import history_figures as hf

    files = []
    for sr in recs[:2]:
        hist = {}
        for c in ("bridge_alone", "added_mass", "parked", "moving_held"):
            p = Path(out) / "runs" / f"{sr.name}@x1__{c}__s1.npz"
            if p.is_file():
                z = np.load(p)
                hist[c] = {k.replace("|", "/"): z[k] for k in z.files}
        if hist:
            files += hf(hist, Path(out), sr.name)
    return files


LIMITS = [
    "**Moving traffic is not modelled yet.** Every claim about moving vehicles waits for the rolling tyre model "
    "(issue 13). `moving_held` is a sensitivity: its axles are held by the braked-tyre spring and slide at μN, which "
    "is a braked car. Its ratios measure the mass of the stream on the deck, not the effect of motion.",
    "The density-matched cases `congested`, `free_flow` and `braking` are defined: the same vehicles, positions and "
    "density as `parked`, their speeds, and the brake time = 5 % Arias time + 1.5 s. Building them raises "
    "`PendingModelError`; there is no silent fallback.",
    "2D: all lanes on one girder line. No transverse shaking, no lane eccentricity, no lateral tyre damping "
    "(issue 16 item 7, spatial).",
    "Parked vehicles: locked wheels. Each axle is held by its longitudinal tyre spring and slides at μN. This is the "
    "locked-wheel limit, not a calibrated tyre. With the library's representative k_longitudinal = 1e6 N/m per truck "
    "axle, a held truck's longitudinal mode is at about 1.9 Hz, next to the sliding T1 of 1.83 Hz. Parked (and "
    "`moving_held`) trucks therefore act as tuned mass dampers plus friction sliders, and their ratios depend on that "
    "one unvalidated stiffness (`families.held_longitudinal_frequencies`).",
    "Verticals: only FEMA far-field #9 and #20 have a recorded vertical, and only when the shared records directory "
    "is present. Every other motion is horizontal only; no V/H model is substituted.",
    "Bridge: the designed `jra_fixed_movable` viaduct (issue 14). Girder unseating is not modelled: a run that "
    "unseats stops and is marked invalid. The JRA Type I spectrum coefficients are not verified against the code "
    "table (issue 14).",
    "Statistics: records are the resampling unit, with the seeds nested. With fewer than 6 records a two-sided 5 % "
    "Wilcoxon test cannot reach significance. There is no multiplicity correction.",
    "Energy: absolute formulation. The input includes the rigid-body work of the ground. The partition is taken at the "
    "last sample, so elastic energy still stored in the hinges and bearings sits in their terms.",
]


def write(out, *, df, params, recs, cases, bench, cfg, modal=None) -> Path:
    out = Path(out)
    stats = statistics_rows(df)
    # statistics.csv: every ratio to the bridge alone (all aggregated and per-component metrics and
    # the energy terms); the report shows KEY_METRICS
    from .comparison import ratio_metrics

    every = list(dict.fromkeys(ratio_metrics(df.columns) + [m for m in KEY_METRICS if m in df.columns]
                               + [c for c in df.columns if c.startswith("energy_") and not c.endswith(("_share", "closure"))]))
    import pandas as pd

    pd.DataFrame(statistics_rows(df, every)).to_csv(out / "statistics.csv", index=False)
    key = json.dumps({"config": repr(cfg), "records": [sr.name for sr in recs], "suite": params["suite"],
                      "state": MODAL_STATE})
    mi = modal
    if mi is None and params.get("_resume") and (out / "modal.json").is_file():  # same model and records: reuse
        old = json.loads((out / "modal.json").read_text())
        mi = old if old.get("_key") == key else None
    if mi is None:
        mi = dict(modal_info(cfg, recs), _key=key)
    (out / "modal.json").write_text(json.dumps(mi, indent=1, default=float))
    sub, main_level = _main(df)
    n_rec = int(sub["motion"].nunique())
    n_seeds = int(df["traffic_seed"].max())
    label = (f"**Run size: {n_rec} record(s) × {len(cases)} case(s) × up to {n_seeds} seed(s), "
             f"{len(df)} runs, {params['duration']:g} s windows, {cfg.elements_per_span} elements per span, "
             f"suite `{params['suite']}`.** ")
    full = n_rec >= 40 and n_seeds >= 3
    label += ("" if full else "This is a **small run**, not the full study: its numbers show what the study "
              "produces and are not the study's result.")
    settings = {k: params[k] for k in ("suite", "duration", "dt", "elements_per_span", "layout", "lanes",
                                       "max_per_lane", "seeds", "levels", "fractions")}
    settings.update({"records": n_rec, "runs": len(df), "workers": bench["workers"],
                     "wall time of this invocation [s]": round(bench["wall_time_s"], 1),
                     "sum of run wall times [s]": round(bench["sum_run_time_s"], 1),
                     "runs per minute": round(bench["runs_per_minute"], 2)})
    dl = F.design_live_load(F.deck(cfg).length)
    dm = F.deck_mass(F.deck(cfg))
    er = E.partition_table(sub, [c for c in dict.fromkeys(sub["case"])])
    figs = [component_figure(df, out)] + ([energy_figure(er, out)] if er else [])
    sw_rows, sw_figs = sweep_section(df, out, stats)
    ida_txt, ida_figs = ida_section(df, out)
    figs += sw_figs + ida_figs
    figs += history_figures(df, out, recs)
    figs += modal_figures({sr.name: F.prepare_pair(sr.horizontal, None, cfg.duration)[0] for sr in recs[:8]}, mi, out)
    fl = F.held_longitudinal_frequencies(F.sweep_traffic(0.3, cfg) + F.case_traffic("parked", cfg))
    cl = CL.claims_table(stats, modal=mi, energy_rows=er, held_frequencies=fl, T1=I.viaduct_T1(cfg.layout))
    comp_mean = []
    for c in dict.fromkeys(sub["case"]):
        s = sub[sub["case"] == c]
        comp_mean.append({"case": c, **{k: float(s[k].astype(float).mean()) for k in COMPONENT_COLS if k in s}})
    ccols = ["case"] + [k for k in COMPONENT_COLS if k in sub]
    txt = ["# Seismic traffic study v2: traffic against the bridge alone (issue 16)", "",
           label, "",
           f"Regenerate with `{params.get('_command', 'python models/studies/seismic_traffic_v2.py --out ' + out.as_posix())}` "
           "(add `--records DIR` for the recorded verticals; `--resume` reuses the runs in `runs/`). Units: m, N, J, "
           "m/s²; drift is dimensionless.", "",
           "## Settings and benchmark", "", md_table([settings], list(settings)), "",
           f"Benchmark: {bench['runs']} runs in {bench['wall_time_s']:.1f} s with {bench['workers']} local worker(s), "
           f"{bench['runs_per_minute']:.2f} runs/min (from {bench.get('throughput_from', 'the wall time')}). Mean run time {bench['mean_run_time_s']:.1f} s. At that mean, the full "
           f"study (40 records × 6 cases × 3 seeds = {bench['full_runs']} runs, the bridge alone once per record) "
           f"would take about **{bench['full_estimate_h']:.1f} h** on {bench['workers']} worker(s). That is a linear "
           "extrapolation from this run's windows and cases (a run's cost scales with duration / dt and with the "
           "number of vehicles). Mean run time per case [s]: "
           + ", ".join(f"{k} {v:.1f}" for k, v in bench["per_case_s"].items()) + "."
           + (f" Machine load average (1 min) at the end of the runs: {bench['load_average_1min']:.1f} on "
              f"{bench.get('cpu_count', '?')} cores (a shared machine: a quiet one runs faster)."
              if math.isfinite(bench.get("load_average_1min", float("nan"))) else ""), "",
           "## Case families", "",
           md_table(F.describe(cfg), ["family", "description", "status", "traffic_t", "percent_of_deck_mass"],
                    ["family", "what", "status", "traffic [t] (seed 1)", "% of deck mass"]), "",
           f"Deck mass {dm / 1e3:.0f} t. Design live load of this deck as mass "
           "(`families.design_live_load`, 9 m carriageway): "
           f"JRA 2017 B live load {dl['jra_b'] / 1e3:.0f} t ({100 * dl['jra_b'] / dm:.1f} %); EN 1991-2 LM1 UDL "
           f"{dl['en1991_lm1_udl'] / 1e3:.0f} t ({100 * dl['en1991_lm1_udl'] / dm:.1f} %), with its tandems "
           f"{dl['en1991_lm1'] / 1e3:.0f} t ({100 * dl['en1991_lm1'] / dm:.1f} %); the EN 1998-2 seismic traffic mass "
           f"ψ2,1 = 0.2 × UDL is {dl['en1998_2_seismic'] / 1e3:.0f} t ({100 * dl['en1998_2_seismic'] / dm:.1f} %). "
           "The sweep therefore runs up to 30 %, about the JRA B live load. Congested parked traffic of the "
           "study's mix is about 10 %.", "",
           "Traffic seeds: "
           + f"{params['seeds']} per record for every traffic case; the cases without traffic run once. Why 3: the seed "
           "rearranges the mix and gaps of the queue, and a record's mean log ratio carries the seed noise "
           "β_seed² / n_seeds on top of the record-to-record β². In the 4-record × 3-seed pilot "
           "(`docs/studies/traffic_v2_seeds_pilot`) β_seed / β was 0.24 (P1 drift), 0.13 (P2 bearing), 0.53 (P1 "
           "acceleration) and 1.4 (parked hinge energy). With 3 seeds the seed term is ≤ 9 % of β² for the displacement "
           "and acceleration metrics (28 % with one seed). For the parked hinge energy it stays about 40 %, so that "
           "ratio needs more seeds. This run's β and β_seed are in the statistics below.", "",
           "## Records", "",
           md_table([{"record": sr.name, "factor": sr.factor, "Sa(T1) [g]": sr.sa_t1_g, "PGA [g]": sr.horizontal.pga / I.G,
                      "vertical": sr.vertical_source} for sr in recs], ["record", "factor", "Sa(T1) [g]", "PGA [g]", "vertical"]),
           "", f"T1 = {I.viaduct_T1(cfg.layout):.3f} s (the sliding T1 of the fixed/movable layout).", "",
           *validity_section(df),
           "## Claims of the published ABAQUS+MATLAB study against our results", "",
           md_table(cl, ["claim", "published", "ours", "why"], ["#", "published claim", "our result (GM ratio, CI, p)", "why"]), "",
           "## Per-component results (main intensity level)", "",
           "Mean over the runs of each case. Each pier separately, each bearing, and the deck. `drift` = pier-top "
           "displacement / H; `displacement_ductility` = drift / yield drift; `base_shear` = M_base / H (an estimate, see "
           "`comparison.component_metrics`); `residual_drift` = the drift left by the committed plastic rotation; "
           "`bearing_energy` = dissipated energy [J]. The acceleration is given per pier: P2 sits on a sliding bearing and "
           "is nearly uncoupled from the deck, so it must not stand for the pier that carries the deck.", "",
           md_table(comp_mean, ccols), "",
           "## Statistics of the ratios to the bridge alone", "",
           "The geometric mean (GM) of each ratio over the records (the seeds of one record are averaged in log first), "
           "its BCa bootstrap 95 % CI, the record-to-record log standard deviation β, the within-record β over the seeds, "
           "and the two-sided paired Wilcoxon signed-rank p (`vbi_exudyn.seismic_traffic.statistics`).", "",
           S.statistics_markdown(stats), "",
           "Significant effects (Wilcoxon p < 0.05): " + ("; ".join(S.significant_effects(stats)) or "none") + ".", "",
           "## Energy partition", "",
           "Share of the input energy at the end of the run, mean over the runs of each case (`seismic_traffic.energy`). "
           "`closure_max` = max |balance error| / max |input| over the run; the check is ≤ 2 %.", "",
           md_table(er, ["case", "runs", "input_MJ"] + list(E.TERMS) + ["closure_max"]), "",
           "## Traffic-mass sweep", "",
           (md_table(sw_rows, list(dict.fromkeys(k for r in sw_rows for k in r))) if sw_rows else "(not run)"), "",
           "## IDA and fragility", "", *ida_txt,
           f"The modes below are linearised with the {MODAL_STATE}: during strong shaking the movable bearings "
           "slide and the fixed pier P1 carries the deck (T1 = 0.546 s, where the suites are scaled). With the "
           "bearings stuck (the initial stiffness) T1 would be 0.19 s.", "",
           *modal_section(mi),
           "## Figures", ""]
    txt += [f"![{Path(f).stem}]({Path(f).name})" for f in figs]
    txt += ["", "## Limits", ""] + [f"* {s}" for s in LIMITS] + [""]
    p = out / "report.md"
    p.write_text("\n".join(txt), encoding="utf-8")
    return p
