"""report.md and PNG figures of the traffic-vs-bridge-alone study."""
from __future__ import annotations

from pathlib import Path

import numpy as np

CASE_COLORS = {"bridge_alone": "k", "added_mass": "tab:blue", "parked": "tab:orange", "moving": "tab:green",
               "crawling": "tab:red"}


def _plt():
    from ..plots import NoPyplot  # no matplotlib.use / pyplot: the user's backend stays as it is

    return NoPyplot


def history_figures(histories: dict, out: Path, record: str) -> list:
    """histories: case -> dict of arrays (time, pier/<P>/top/ux_rel, hinge rotation/moment, bearing ux_rel)."""
    plt = _plt()
    files = []
    piers = sorted({k.split("/")[1] for h in histories.values() for k in h if k.endswith("/top/ux_rel")})
    fig, axes = plt.subplots(len(piers), 1, figsize=(9, 2.6 * len(piers)), squeeze=False, sharex=True)
    for ax, p in zip(axes[:, 0], piers):
        for c, h in histories.items():
            ax.plot(h["time"], 1e3 * h[f"pier/{p}/top/ux_rel"], lw=0.8, color=CASE_COLORS.get(c), label=c)
        ax.set_ylabel(f"{p} top ux_rel [mm]")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8, ncol=len(histories))
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle(f"pier-top longitudinal displacement, record {record}")
    fig.tight_layout()
    files.append(_save(fig, out / f"pier_top_ux_{record}.png"))
    fig, axes = plt.subplots(1, len(piers), figsize=(4.8 * len(piers), 3.8), squeeze=False)
    for ax, p in zip(axes[0], piers):
        for c, h in histories.items():
            ax.plot(1e3 * h[f"pier/{p}/hinge/rotation"], 1e-6 * h[f"pier/{p}/hinge/moment"], lw=0.7,
                    color=CASE_COLORS.get(c), label=c)
        ax.set_xlabel("hinge rotation [mrad]")
        ax.set_ylabel("moment [MN m]")
        ax.set_title(f"{p} base hinge")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    files.append(_save(fig, out / f"hinge_hysteresis_{record}.png"))
    bearings = sorted({k.split("/")[1] for h in histories.values() for k in h if k.startswith("bearing/")})
    fig, axes = plt.subplots(len(bearings), 1, figsize=(9, 2.0 * len(bearings)), squeeze=False, sharex=True)
    for ax, b in zip(axes[:, 0], bearings):
        for c, h in histories.items():
            ax.plot(h["time"], 1e3 * h[f"bearing/{b}/ux_rel"], lw=0.8, color=CASE_COLORS.get(c), label=c)
        ax.set_ylabel(f"{b} [mm]")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8, ncol=len(histories))
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle(f"bearing relative displacement, record {record}")
    fig.tight_layout()
    files.append(_save(fig, out / f"bearing_ux_{record}.png"))
    return files


def spectra_figure(records: dict, modal: dict, out: Path) -> Path:
    """Pseudo-acceleration spectra (5 %) with bridge-alone and coupled (bridge-dominated) periods."""
    from vbi_exudyn.records import response_spectrum

    plt = _plt()
    T = np.logspace(np.log10(0.05), np.log10(4.0), 120)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for name, gm in records.items():
        rs = response_spectrum(gm, T, 0.05)
        ax.plot(T, rs.psa / 9.80665, lw=1.0, label=name)
    for r in modal["bridge"]:
        ax.axvline(r["T_s"], color="k", ls="--", lw=0.8)
    for r in modal.get("coupled_bridge_dominated", []):
        ax.axvline(r["T_s"], color="tab:red", ls=":", lw=1.0)
    ax.set_xscale("log")
    ax.set_xlabel("period [s]  (black dashed: bridge alone; red dotted: coupled, parked traffic)")
    ax.set_ylabel("PSa [g]")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    fig.tight_layout()
    return _save(fig, out / "spectra_with_modal_periods.png")


def ratio_figure(df, out: Path) -> Path:
    plt = _plt()
    from .comparison import BRIDGE_METRICS

    cols = [f"{k}/alone" for k in BRIDGE_METRICS if f"{k}/alone" in df.columns]  # aggregated ones only
    cases = [c for c in df["case"].unique() if c != "bridge_alone"]
    fig, ax = plt.subplots(figsize=(10, 4.5))
    w = 0.8 / max(len(cases), 1)
    x = np.arange(len(cols))
    for i, c in enumerate(cases):
        sub = df[df["case"] == c][cols]
        mean = sub.mean().values
        lo, hi = sub.min().values, sub.max().values
        ax.bar(x + i * w, mean, w, color=CASE_COLORS.get(c), label=c,
               yerr=np.vstack([mean - lo, hi - mean]), capsize=2)
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_xticks(x + 0.4 - w / 2)
    ax.set_xticklabels([c.replace("/alone", "") for c in cols], rotation=30, ha="right", fontsize=8)
    ax.set_ylabel("ratio to bridge alone (mean, min-max over records)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    return _save(fig, out / "ratios_to_bridge_alone.png")


def _save(fig, path: Path) -> Path:
    from ..plots import _save as save_png  # the package's atomic PNG writer (dpi 110)

    return save_png(fig, path)


def _fmt(v):
    if isinstance(v, (float, np.floating)):
        if not np.isfinite(v):
            return "–"
        return f"{v:.4g}"
    return str(v)


def md_table(rows, cols, headers=None) -> str:
    headers = headers or cols
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(cols)]
    for r in rows:
        lines.append("| " + " | ".join(_fmt(r.get(c, "")) for c in cols) + " |")
    return "\n".join(lines)


def settings_with_wall_times(settings: dict, df) -> dict:
    """The settings row with both wall times: ``wall time of this invocation [s]`` (what the study
    script measured around its run loop: near 0 when every run was resumed from ``runs/``, which
    is how the fixed/movable report came to say "wall time 0") and ``sum of run wall times [s]``
    (the ``wall_time_s`` of every run, kept in its JSON, so resumed runs count)."""
    s = dict(settings)
    if "wall time [s]" in s:
        s["wall time of this invocation [s]"] = s.pop("wall time [s]")
    if "wall_time_s" in getattr(df, "columns", ()):
        w = df["wall_time_s"].astype(float)
        s["sum of run wall times [s]"] = round(float(w[np.isfinite(w)].sum()), 1)
    return s


def statistics_section(df, stats=None) -> list:
    """Lines of the report's statistics section: one table per metric (rows: cases) from
    :func:`vbi_exudyn.seismic_traffic.statistics.ratio_statistics`, then the significant effects in words."""
    from . import statistics as S

    if stats is None:
        stats = S.ratio_statistics(df)
    rows = S._rows(stats)
    if not rows:
        return []
    n_tests = sum(1 for r in rows if np.isfinite(r["p_value"]))
    sig = S.significant_effects(rows)
    txt = ["## Statistics of the ratios to the bridge-alone case", "",
           "Per metric and case, over the records (traffic seeds of one record averaged in log first; "
           "records are the resampling unit, see `vbi_exudyn.seismic_traffic.statistics`): geometric mean (GM) of "
           f"the ratio, its bootstrap 95 % confidence interval ({rows[0]['ci_method']}, seeded), the "
           "record-to-record log standard deviation β (ddof = 1) and the pooled within-record β over the "
           "seeds, and the two-sided paired Wilcoxon signed-rank test of ln(case) against ln(bridge alone). "
           f"{n_tests} tests at 5 %: about {0.05 * n_tests:.1f} 'significant' results are expected by chance "
           "alone (no multiplicity correction).", "",
           S.statistics_markdown(rows), "",
           "### Significant effects (Wilcoxon p < 0.05)", ""]
    txt += [f"* {s}" for s in sig] if sig else ["* none"]
    return txt + [""]


def _valid_cell(v) -> str:
    """``valid`` column of the report: 'yes', '**INVALID**', or '–' when unknown (a failed run
    without partial results, or a run stored before the column existed)."""
    if v is None or (isinstance(v, float) and not np.isfinite(v)):
        return "–"
    return "yes" if bool(v) else "**INVALID**"


def validity_section(df) -> list:
    """Lines of the report's "Validity" section: the runs whose results hold states beyond the
    model's range (``valid`` False: ``meta["validity"]`` entries, a run stopped early or a failed
    solve), with their kinds; their peaks and ratios are not physical results."""
    lines = ["## Validity", ""]
    if "valid" not in df.columns:
        return lines + ["(no validity columns: runs stored before they existed)", ""]
    bad = df[df["valid"].map(lambda v: v is not None and not (isinstance(v, float) and np.isnan(v)) and not bool(v))]
    if not len(bad):
        return lines + [f"All {len(df)} runs are valid: no state beyond the model's range "
                        "(`Results.meta['validity']`).", ""]
    lines.append(f"**{len(bad)} of {len(df)} runs are INVALID**: their results hold states beyond the model's "
                 "range, so their peaks and ratios below are not physical results (marked **INVALID** in the "
                 "tables; a ratio is questionable when its bridge-alone run is invalid too).")
    lines.append("")
    for r in bad.to_dict("records"):
        why = [str(r.get("validity_kinds") or "").replace(";", ", ")]
        if r.get("stopped"):
            why.append(f"run stopped: {r['stopped']}")
        if not bool(r.get("complete", True)) and not r.get("stopped"):
            why.append("solver failed")
        lines.append(f"* {r.get('record', '')}/{r.get('case', '')}: " + "; ".join(w for w in why if w))
    return lines + [""]


_PROP_COLS = ["gamma_x", "meff_x_ratio", "gamma_y", "meff_y_ratio", "zeta"]
_PROP_HEAD = ["Γ_x", "M*_x/M", "Γ_y", "M*_y/M", "ζ"]


def modal_section(modal: dict) -> list:
    """Lines of the report's "Modal explanation" section from ``modal.json``
    (:func:`vbi_exudyn.seismic_traffic.modal.modal_comparison` + :func:`~vbi_exudyn.seismic_traffic.modal.explanation`);
    parts whose keys are missing (an older modal.json) are left out."""
    has = bool(modal.get("bridge")) and "zeta" in modal["bridge"][0]
    pc = _PROP_COLS if has else []
    ph = _PROP_HEAD if has else []
    txt = ["## Modal explanation", "",
           "Linear modes about the static state. Γ_n = φ_nᵀ M r / φ_nᵀ M φ_n (φ_n scaled to a unit largest "
           "component; its sign is arbitrary), M*_n = (φ_nᵀ M r)² / φ_nᵀ M φ_n over the total mass M = rᵀ M r, "
           "r the rigid ground translation, longitudinal (x) or vertical (y) (Chopra, Dynamics of Structures, "
           "§13.2; EN 1998-1 §4.3.3.3.1); ζ the damping ratio of the mode's complex mode in Exudyn's linearised "
           "damped system (every damper of the model: members, bearings, tyres, suspensions). Yielding "
           "hinges and sliding bearings lengthen the periods and add damping during a record: these are "
           "the elastic starting point.", "",
           "Bridge alone:", "",
           md_table(modal["bridge"], ["mode", "f_hz", "T_s", "kind"] + pc, ["mode", "f_hz", "T_s", "kind"] + ph), ""]
    mp = modal.get("mass_participation")
    if mp:
        b, c = mp["bridge"], mp["coupled"]
        txt += [f"Mass participation: the {b['n_modes']} bridge-alone modes capture {100 * b['captured_x_ratio']:.1f} % "
                f"(longitudinal) and {100 * b['captured_y_ratio']:.1f} % (vertical) of M = {b['mass_x_kg'] / 1e3:.0f} t; "
                f"the {c['n_modes']} coupled modes {100 * c['captured_x_ratio']:.1f} % and {100 * c['captured_y_ratio']:.1f} % "
                f"of M = {c['mass_x_kg'] / 1e3:.0f} t (all modes: {100 * c['complete_x_ratio']:.1f} % and "
                f"{100 * c['complete_y_ratio']:.1f} %, the rest is element mass held by the supports).", ""]
    gpc = modal.get("governing_per_case")
    if gpc:
        for comp, lab in (("x", "longitudinal"), ("y", "vertical")):
            rows = gpc.get(comp) or []
            if rows:
                txt += [f"Governing {lab} mode (largest M*_{comp}) per case: period shift T/T_alone − 1 and damping "
                        "change ζ − ζ_alone:", "",
                        md_table(rows, ["case", "mode", "f_hz", "T_s", "T_shift", "zeta", "zeta_change",
                                        f"gamma_{comp}", f"meff_{comp}_ratio"],
                                 ["case", "mode", "f_hz", "T_s", "T shift", "ζ", "ζ change", f"Γ_{comp}",
                                  f"M*_{comp}/M"]), ""]
    parts = modal.get("partners")
    if parts:
        prow = []
        for comp, p in parts.items():
            for role in ("in-phase", "out-of-phase"):
                r = p.get(role)
                if r:
                    prow.append(dict(r, component=p["component"], role=role,
                                     phase_fraction=r.get(f"{p['component']}_in_phase_fraction")))
        txt += ["In-phase and out-of-phase partner modes of the coupled system (parked traffic): the governing "
                "mode of each component and the mode of the opposite vehicle-vs-deck phase matched to the same "
                "bridge mode (MAC ≥ 0.8) with the largest deck kinetic-energy share; "
                "`in-phase fraction`: mass- and amplitude-weighted share of vehicles moving with the deck "
                "under them:", "",
                md_table(prow, ["component", "role", "mode", "f_hz", "T_s", "kind", "bridge_mode", "mac",
                                "deck_share", "phase_fraction"] + pc,
                         ["component", "role", "mode", "f_hz", "T_s", "kind", "bridge mode", "MAC", "deck share",
                          "in-phase fraction"] + ph), ""]
    dem = modal.get("spectral_demand")
    if dem:
        labels = list(dict.fromkeys(r["mode"] for r in dem))
        recs = list(dict.fromkeys(r["record"] for r in dem))
        tab = []
        for rec in recs:
            row = {"record": rec}
            for lab in labels:
                d = next(x for x in dem if x["record"] == rec and x["mode"] == lab)
                row[f"{lab} PSa"] = d["psa_g"]
                row[f"{lab} M*PSa"] = d["psa_meff_g"]
            tab.append(row)
        heads = [f"{lab}: T = {next(x for x in dem if x['mode'] == lab)['T_s']:.3g} s, "
                 f"ζ = {100 * next(x for x in dem if x['mode'] == lab)['zeta']:.2g} %" for lab in labels]
        cols = ["record"] + [c for lab in labels for c in (f"{lab} PSa", f"{lab} M*PSa")]
        txt += ["Spectral demand of each record (as run) at each mode's own period and damping ratio: PSa(T_n, ζ_n) "
                "[g] and M*_n/M × PSa [g] (the mode's base shear over the total weight). " + "; ".join(
                    f"{lab} at {h.split(': ', 1)[1]}" for lab, h in zip(labels, heads)) + ":", "",
                md_table(tab, cols, ["record"] + [h for lab in labels for h in (f"{lab}: PSa", f"{lab}: M*/M·PSa")]), ""]
        if len(labels) > 1:
            a = np.array([[next(x for x in dem if x["record"] == r and x["mode"] == lab)["psa_meff_g"] for lab in labels]
                          for r in recs])
            with np.errstate(divide="ignore", invalid="ignore"):
                q = a[:, 1:] / a[:, :1]
            txt += ["Modal base-shear demand relative to the bridge-alone governing mode, geometric mean over the "
                    "records: " + ", ".join(f"{lab} ×{np.exp(np.mean(np.log(q[:, i]))):.3f}"
                                           for i, lab in enumerate(labels[1:]) if np.all(q[:, i] > 0)) + ".", ""]
    txt += ["Coupled system with the parked (congested) traffic: modes whose deck shape matches a bridge "
            "mode (MAC ≥ 0.8), with the phase of the vehicles against the deck under them "
            "(mass- and amplitude-weighted vote over vehicles):", "",
            md_table(modal.get("coupled_bridge_dominated", []),
                     ["mode", "f_hz", "T_s", "kind", "bridge_mode", "bridge_f_hz", "mac", "vertical",
                      "vertical_in_phase_fraction", "longitudinal", "longitudinal_in_phase_fraction"] + pc,
                     ["mode", "f_hz", "T_s", "kind", "bridge_mode", "bridge_f_hz", "mac", "vertical",
                      "vertical_in_phase_fraction", "longitudinal", "longitudinal_in_phase_fraction"] + ph), "",
            "All coupled modes (first 40):", "",
            md_table(modal["coupled"], ["mode", "f_hz", "kind", "bridge_mode", "mac", "vertical",
                                        "vertical_in_phase_fraction", "longitudinal",
                                        "longitudinal_in_phase_fraction"] + pc,
                     ["mode", "f_hz", "kind", "bridge_mode", "mac", "vertical", "vertical_in_phase_fraction",
                      "longitudinal", "longitudinal_in_phase_fraction"] + ph), ""]
    return txt


def modal_figures(records: dict, modal: dict, out: Path) -> list:
    """The partner modes' shapes (deck vs vehicle bodies, longitudinal and vertical) and the
    records' spectra at each demand mode's own damping with the mode's period marked; [] when
    ``modal`` has no partners (an older modal.json)."""
    from vbi_exudyn.records import response_spectrum

    plt = _plt()
    files = []
    parts, shapes = modal.get("partners"), modal.get("partner_shapes") or {}
    if parts and shapes:
        fig, axes = plt.subplots(2, 2, figsize=(11, 6), squeeze=False)
        for i, (comp, key, lab) in enumerate((("x", "ux", "longitudinal"), ("y", "uy", "vertical"))):
            for k, role in enumerate(("in-phase", "out-of-phase")):
                ax = axes[i, k]
                r = parts.get(comp, {}).get(role)
                sh = shapes.get(str(r["mode"])) if r else None
                if sh is None:
                    ax.set_axis_off()
                    continue
                d = np.asarray(sh[f"deck_{key}"], dtype=float)
                sc = float(np.abs(d).max()) or 1.0  # deck's largest |component| = 1
                ax.plot(sh["deck_x"], d / sc, color="k", lw=1.2, label=f"deck {key}")
                if sh["vehicles"]:
                    ax.plot([v["x"] for v in sh["vehicles"]], [v[key] / sc for v in sh["vehicles"]], "o",
                            color="tab:orange", ms=4, label=f"vehicle body {key}")
                ax.axhline(0.0, color="0.6", lw=0.6)
                ax.set_title(f"{lab} {role}: mode {r['mode']}, f = {r['f_hz']:.3g} Hz, ζ = {100 * r['zeta']:.2g} %",
                             fontsize=9)
                ax.set_xlabel("x [m]")
                ax.set_ylabel("mode shape (deck max = 1)")
                ax.grid(alpha=0.3)
                ax.legend(fontsize=7)
        fig.tight_layout()
        files.append(_save(fig, out / "partner_modes.png"))
    dem = modal.get("spectral_demand") or []
    labels = list(dict.fromkeys(r["mode"] for r in dem))
    if labels and records:
        T = np.logspace(np.log10(0.05), np.log10(4.0), 100)
        fig, axes = plt.subplots(1, len(labels), figsize=(4.2 * len(labels), 3.8), squeeze=False, sharey=True)
        for ax, lab in zip(axes[0], labels):
            d0 = next(x for x in dem if x["mode"] == lab)
            for name, gm in records.items():
                ax.plot(T, response_spectrum(gm, T, d0["zeta"]).psa / 9.80665, lw=0.8, label=name)
            ax.axvline(d0["T_s"], color="k", ls="--", lw=0.8)
            ax.set_xscale("log")
            ax.set_title(f"{lab}\nT = {d0['T_s']:.3g} s, ζ = {100 * d0['zeta']:.2g} %", fontsize=8)
            ax.set_xlabel("period [s]")
            ax.grid(alpha=0.3, which="both")
        axes[0, 0].set_ylabel("PSa [g] at the mode's own damping")
        axes[0, 0].legend(fontsize=6)
        fig.tight_layout()
        files.append(_save(fig, out / "spectra_at_own_damping.png"))
    return files


def write_report(out: Path, *, df, modal: dict, figures: list, notes: list, settings: dict, stats=None) -> Path:
    """Write ``out/report.md``. ``stats``: a :func:`~vbi_exudyn.seismic_traffic.statistics.ratio_statistics`
    table (default: computed from ``df``)."""
    from .comparison import BRIDGE_METRICS

    out = Path(out)
    settings = settings_with_wall_times(settings, df)
    rows = [dict(r, valid=_valid_cell(r.get("valid"))) for r in df.to_dict("records")]
    main_cols = ["record", "case", "valid", "validity_kinds", "stopped", "n_vehicles", "P1_top_ux_rel", "P2_top_ux_rel", "pier_top_ax_max",
                 "hinge_rotation_max", "ductility_max", "residual_rotation_max", "bearing_ux_rel_max",
                 "deck_ax_max", "vehicle_ay_max", "vehicle_ax_max", "min_wheel_load_ratio", "lift_off_time_max",
                 "safety_max_line_liftoff", "comfort_a_v_max", "unseated"]
    # the acceleration of each pier top next to the maximum over the piers (which an uncoupled pier can set)
    i = main_cols.index("pier_top_ax_max") + 1
    main_cols[i:i] = sorted(c for c in df.columns if isinstance(c, str) and c.startswith("pier_top_ax_")
                            and c != "pier_top_ax_max" and not c.endswith("/alone"))
    main_cols = [c for c in main_cols if c in df.columns]
    ratio_cols = ["record", "case", "valid"] + [f"{k}/alone" for k in BRIDGE_METRICS if f"{k}/alone" in df.columns]
    mean = df[df["case"] != "bridge_alone"].groupby("case")[ratio_cols[3:]].mean().reset_index()
    txt = ["# Seismic vehicle–bridge study: traffic vs bridge alone", "",
           "Generated by `models/studies/traffic_vs_bridge_alone.py`. Units: m, m/s², rad; "
           "`min_wheel_load_ratio` = minimum contact force / static contact force over all axles; "
           "`lift_off_time_max` = longest total lift-off time of one axle [s]; `safety_max_line_liftoff` = "
           "longest interval with all wheels of a vehicle airborne [s]; `comfort_a_v_max` = ISO 2631-1 "
           "weighted point vibration total value of the body centre [m/s²].", "",
           "## Settings", "", md_table([settings], list(settings)), "",
           *validity_section(df),
           "## Peak responses per record and case", "", md_table(rows, main_cols), "",
           "## Ratios to the bridge-alone case", "", md_table(rows, ratio_cols,
                                                                [c.replace("/alone", " ratio") for c in ratio_cols]), "",
           "### Mean ratio over the records", "", md_table(mean.to_dict("records"), list(mean.columns),
                                                           [c.replace("/alone", " ratio") for c in mean.columns]), "",
           *(statistics_section(df, stats) if (df["case"] != "bridge_alone").any() else []),
           *modal_section(modal),
           "## Figures", ""]
    txt += [f"![{Path(f).stem}]({Path(f).name})" for f in figures]
    txt += ["", "## Findings and notes", ""] + [f"* {n}" for n in notes] + [""]
    p = out / "report.md"
    p.write_text("\n".join(txt), encoding="utf-8")
    return p
