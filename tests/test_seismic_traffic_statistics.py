"""Statistics of the traffic study's paired ratios (vbi_exudyn.seismic_traffic.statistics) against
numpy by hand and scipy.stats, the per-component metrics against the channels of a hand-built
Results, and the report's statistics section and wall times. No simulation: all fast."""
from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from scipy import stats

import vbi_exudyn as vx
from vbi_exudyn.results import Results
from vbi_exudyn.seismic_traffic import comparison, report
from vbi_exudyn.seismic_traffic import statistics as S

# a small hand table: 4 records, one seed; case/alone ratios 1.10, 1.20, 0.90, 1.05
HAND = [
    {"record": "r1", "case": "bridge_alone", "m": 2.0}, {"record": "r1", "case": "parked", "m": 2.2},
    {"record": "r2", "case": "bridge_alone", "m": 0.5}, {"record": "r2", "case": "parked", "m": 0.6},
    {"record": "r3", "case": "bridge_alone", "m": 1.0}, {"record": "r3", "case": "parked", "m": 0.9},
    {"record": "r4", "case": "bridge_alone", "m": 4.0}, {"record": "r4", "case": "parked", "m": 4.2},
]


def lognormal_table(n_rec=30, n_seed=3, mu=0.05, beta_rec=0.15, beta_seed=0.04, seed=20261218):
    """Seeded lognormal ratios: ln r_ij = mu + e_i + f_ij (record effect e_i, seed effect f_ij); the
    bridge-alone value a_i is lognormal too (it must cancel in the ratio)."""
    rng = np.random.default_rng(seed)
    rows, logs = [], np.empty((n_rec, n_seed))
    for i in range(n_rec):
        a = float(np.exp(rng.normal(-3.0, 0.5)))
        rows.append({"record": f"rec{i}", "case": "bridge_alone", "m": a})
        e = rng.normal(0.0, beta_rec)
        for j in range(n_seed):
            logs[i, j] = mu + e + rng.normal(0.0, beta_seed)
            rows.append({"record": f"rec{i}", "case": "moving", "traffic_seed": j, "m": a * math.exp(logs[i, j])})
    return rows, logs


def one(table, **kw):
    out = S.ratio_statistics(table, metrics=["m"], as_frame=False, **kw)
    assert len(out) == 1
    return out[0]


def test_hand_table_geometric_mean_and_log_std():
    r = np.array([1.10, 1.20, 0.90, 1.05])
    s = one(HAND)
    assert s["case"] == "parked" and s["n_records"] == 4 and s["n_seeds"] == 1 and s["n_excluded"] == 0
    assert s["geometric_mean"] == pytest.approx(np.prod(r) ** 0.25, rel=1e-14)
    assert s["log_std"] == pytest.approx(np.sqrt(np.sum((np.log(r) - np.log(r).mean()) ** 2) / 3), rel=1e-13)
    assert math.isnan(s["log_std_seed"])  # one seed: no within-record dispersion
    # 4 records: no bootstrap interval and a 5 % two-sided Wilcoxon test cannot be significant (2/2^4)
    assert math.isnan(s["ci_low"]) and not s["significant"] and "cannot be significant" in s["statement"]
    # the Wilcoxon statistic by hand: ranks of |ln r| = 2 (1.10), 4 (1.20), 3 (0.90), 1 (1.05); R- = 3
    assert s["wilcoxon_statistic"] == 3.0
    assert s["p_value"] == pytest.approx(stats.wilcoxon(np.log(r)).pvalue, rel=1e-14)


def test_lognormal_sample_gm_dispersions_vs_numpy():
    rows, logs = lognormal_table()
    s = one(rows)
    y = logs.mean(axis=1)
    assert s["n_records"] == 30 and s["n_seeds"] == 3 and s["n_pairs"] == 90
    assert s["geometric_mean"] == pytest.approx(np.exp(y.mean()), rel=1e-13)
    # balanced seeds: the GM over records of the seeds' GMs is the GM of all 90 ratios
    assert s["geometric_mean"] == pytest.approx(np.exp(logs.mean()), rel=1e-13)
    assert s["log_std"] == pytest.approx(np.std(y, ddof=1), rel=1e-12)
    pooled = np.sqrt(np.sum((logs - logs.mean(axis=1, keepdims=True)) ** 2) / (30 * 2))
    assert s["log_std_seed"] == pytest.approx(pooled, rel=1e-12)
    # the sample recovers the generating parameters within sampling error (beta_seed 0.04, beta_rec 0.15)
    assert s["log_std_seed"] == pytest.approx(0.04, rel=0.25)


@pytest.mark.parametrize("method", ["BCa", "percentile"])
def test_bootstrap_ci_vs_scipy_same_resampler(method):
    """The CI is scipy.stats.bootstrap of the record values (seed-mean log ratios) with the same seed
    and method, mapped by exp: identical to rounding (measured 0; tolerance rel 1e-12)."""
    rows, logs = lognormal_table()
    s = one(rows, method=method, bootstrap_seed=7)
    y = logs.mean(axis=1)
    ref = stats.bootstrap((y,), np.mean, method=method, n_resamples=9999, confidence_level=0.95,
                          rng=np.random.default_rng(7)).confidence_interval
    assert s["ci_method"] == method
    assert s["ci_low"] == pytest.approx(np.exp(ref.low), rel=1e-12)
    assert s["ci_high"] == pytest.approx(np.exp(ref.high), rel=1e-12)
    assert s["ci_low"] < s["geometric_mean"] < s["ci_high"]


def test_bootstrap_ci_vs_normal_theory():
    """Independent of scipy's resampler: for normal log ratios the bootstrap CI of the mean tends to
    mean ± z_0.975 s_0 / sqrt(n) (s_0 the plug-in std, ddof=0). n = 200 records, B = 9999: measured
    end-point differences with bootstrap seed 0: BCa 1.2 % / 0.01 %, percentile 0.1 % / 1.2 % of the
    half-width (over bootstrap seeds 0-3 at most 3.1 %: Monte-Carlo error of the 2.5/97.5 % bootstrap
    quantiles plus BCa's small skewness correction); tolerance 4 % of the half-width. A wrong
    resampling unit (the 3 seeds as independent) would shrink the half-width by 20 % here (measured
    ratio 0.804)."""
    rows, logs = lognormal_table(n_rec=200, n_seed=3, beta_seed=0.2)
    y = logs.mean(axis=1)
    half = stats.norm.ppf(0.975) * np.std(y) / np.sqrt(y.size)
    for method in ("BCa", "percentile"):
        s = one(rows, method=method)
        lo, hi = np.log(s["ci_low"]), np.log(s["ci_high"])
        assert abs(lo - (y.mean() - half)) < 0.04 * half, (method, (lo - y.mean() + half) / half)
        assert abs(hi - (y.mean() + half)) < 0.04 * half, (method, (hi - y.mean() - half) / half)
    naive = stats.norm.ppf(0.975) * np.std(logs) / np.sqrt(logs.size)
    assert naive < 0.85 * half


def test_seeds_nested_in_records_do_not_shrink_the_ci():
    """Copying each record's single ratio into 3 identical 'seeds' is pseudo-replication: the CI, p and
    GM must stay what they are with one seed (records are the resampling unit)."""
    rows, _ = lognormal_table(n_rec=25, n_seed=1)
    tripled = []
    for r in rows:
        if r["case"] == "bridge_alone":
            tripled.append(r)
        else:
            tripled += [dict(r, traffic_seed=k) for k in range(3)]
    a, b = one(rows), one(tripled)
    assert b["n_seeds"] == 3 and b["n_pairs"] == 75 and a["n_pairs"] == 25
    for k in ("geometric_mean", "ci_low", "ci_high", "p_value", "log_std"):
        assert b[k] == pytest.approx(a[k], rel=1e-12), k
    assert abs(b["log_std_seed"]) < 1e-15  # identical seeds: no within-record dispersion (rounding only)


def _exact_wilcoxon_p(d):
    """Two-sided exact p by enumerating all 2^n sign assignments of the ranks (no ties)."""
    ranks = stats.rankdata(np.abs(d))
    r_plus = ranks[d > 0].sum()
    all_r = np.array([sum(rk for rk, s in zip(ranks, signs) if s) for signs in itertools.product((0, 1),
                                                                                                repeat=d.size)])
    return min(1.0, 2 * min(np.mean(all_r <= r_plus), np.mean(all_r >= r_plus)))


def test_wilcoxon_vs_scipy_and_by_hand():
    # exact (n = 10 records, no ties): scipy and enumeration of the 2^10 sign patterns
    rows, logs = lognormal_table(n_rec=10, n_seed=2, mu=0.08, seed=3)
    s = one(rows)
    y = logs.mean(axis=1)
    assert s["p_value"] == pytest.approx(stats.wilcoxon(y).pvalue, rel=1e-14)
    assert s["p_value"] == pytest.approx(_exact_wilcoxon_p(y), rel=1e-12)
    assert s["wilcoxon_statistic"] == stats.wilcoxon(y).statistic
    # n = 60 > 50: scipy's normal approximation (no continuity correction), and the formula by hand
    rows, logs = lognormal_table(n_rec=60, n_seed=1, mu=0.02, seed=4)
    s = one(rows)
    y = logs[:, 0]
    n = y.size
    r_plus = stats.rankdata(np.abs(y))[y > 0].sum()
    z = (r_plus - n * (n + 1) / 4) / np.sqrt(n * (n + 1) * (2 * n + 1) / 24)
    assert s["p_value"] == pytest.approx(stats.wilcoxon(y).pvalue, rel=1e-12)
    assert s["p_value"] == pytest.approx(2 * stats.norm.sf(abs(z)), rel=1e-10)


def test_significance_wording():
    # clearly significant: +20 % in every record, scatter 3 %
    rows, _ = lognormal_table(n_rec=20, n_seed=2, mu=math.log(1.2), beta_rec=0.03, beta_seed=0.01)
    s = one(rows)
    assert s["significant"] and s["p_value"] < 1e-4
    assert s["statement"].startswith("increase of 20.") and "significant at 5 %" in s["statement"]
    assert "not significant" not in s["statement"] and "20 records × 2 seeds" in s["statement"]
    assert "95 % CI +1" in s["statement"]
    # a clear decrease
    rows, _ = lognormal_table(n_rec=20, n_seed=1, mu=math.log(0.8), beta_rec=0.03)
    s = one(rows)
    assert s["significant"] and s["statement"].startswith("decrease of 19.") and "95 % CI -2" in s["statement"]
    # clearly null: ln r = ±0.1 alternating, mean exactly 0
    null = []
    for i in range(20):
        null += [{"record": i, "case": "bridge_alone", "m": 1.0},
                 {"record": i, "case": "moving", "m": math.exp(0.1 * (i % 2 * 2 - 1) * (1 + 0.01 * i))}]
    s = one(null)
    assert not s["significant"] and s["p_value"] > 0.5 and "not significant at 5 %" in s["statement"]
    assert s["ci_low"] < 1.0 < s["ci_high"]
    # no change at all in any record
    same = [dict(r, m=1.0) for r in null]
    s = one(same)
    assert s["statement"].startswith("no change") and s["p_value"] == 1.0 and s["ci_low"] == s["ci_high"] == 1.0


def test_excluded_pairs_are_counted_and_named():
    rows = [dict(r) for r in HAND] + [{"record": "r5", "case": "bridge_alone", "m": 0.0},
                                      {"record": "r5", "case": "parked", "m": 1.0},
                                      {"record": "r6", "case": "bridge_alone", "m": 1.0, "valid": True},
                                      {"record": "r6", "case": "parked", "m": 1.3, "valid": False}]
    s = one(rows)
    assert s["n_records"] == 4 and s["n_excluded"] == 2 and "2 pair(s) left out" in s["statement"]
    assert one(rows, valid=None)["n_records"] == 5  # validity ignored: r6 counts


def test_bad_input_names_field():
    with pytest.raises(vx.SpecError, match="metric='nope'"):
        S.ratio_statistics(HAND, metrics=["nope"])
    with pytest.raises(vx.SpecError, match="case='moving'"):
        S.ratio_statistics(HAND, metrics=["m"], cases=["moving"])
    with pytest.raises(vx.SpecError, match="method='bca'"):
        S.ratio_statistics(HAND, metrics=["m"], method="bca")
    with pytest.raises(vx.SpecError, match="n_resamples=10"):
        S.ratio_statistics(HAND, metrics=["m"], n_resamples=10)
    with pytest.raises(vx.SpecError, match="confidence=95"):
        S.ratio_statistics(HAND, metrics=["m"], confidence=95)
    with pytest.raises(vx.SpecError, match="table"):
        S.ratio_statistics([], metrics=["m"])


def test_frame_and_markdown():
    pd = pytest.importorskip("pandas")
    rows, _ = lognormal_table(n_rec=8, n_seed=2)
    df = S.ratio_statistics(pd.DataFrame(rows), metrics=["m"])
    assert isinstance(df, pd.DataFrame) and list(df.columns) == list(S.STAT_COLUMNS)
    assert df.iloc[0].to_dict()["geometric_mean"] == one(rows)["geometric_mean"]
    md = S.statistics_markdown(df)
    assert md.startswith("**m**") and "| moving | 8 | 2 |" in md and "95 % CI (BCa)" in md
    zero = [dict(r, e=0.0) for r in rows]
    md = S.statistics_markdown(S.ratio_statistics(zero, metrics=["m", "e"]))
    assert "**e**" not in md and "No usable pair" in md and "`e`" in md


def _hand_results():
    t = np.linspace(0.0, 2.0, 201)
    w = 2 * np.pi * 1.5
    ch = {"pier/P1/top/ux_rel": 0.03 * np.sin(w * t), "pier/P1/top/ax": 2.0 * np.sin(w * t),
          "pier/P2/top/ux_rel": -0.05 * np.sin(w * t), "pier/P2/top/ax": -3.5 * np.sin(w * t),
          "pier/P1/hinge/rotation": 0.004 * np.sin(w * t), "pier/P2/hinge/rotation": 0.006 * np.sin(w * t),
          "pier/P1/hinge/moment": 24e6 * np.sin(w * t), "pier/P2/hinge/moment": -30e6 * np.sin(w * t),
          "bearing/P1/ux_rel": 0.002 * np.sin(w * t), "bearing/P2/ux_rel": 0.04 * np.sin(w * t),
          "bearing/P1/shear_force": 5e6 * np.sin(w * t), "bearing/P2/shear_force": 0.3e6 * np.sign(np.sin(w * t)),
          "bearing/P1/dissipated_energy": np.linspace(0, 1e3, t.size),
          "bearing/P2/dissipated_energy": np.linspace(0, 8e4, t.size)}
    meta = {"model_limits": {"pier_heights": {"P1": 12.0, "P2": 10.0}},
            "piers": {"P1": {"drift_max": 0.03 / 12.0, "displacement_ductility": 1.25, "residual_drift": -0.001}},
            "hinges": {"P1": {"ductility": 1.3, "residual_rotation": 1e-3, "dissipated_energy": 1.0,
                              "yield_rotation": 3e-3},
                       "P2": {"ductility": 0.8, "residual_rotation": -1.3e-18, "dissipated_energy": 0.0,
                              "yield_rotation": 5e-3}}}  # P2: elastic, round-off residual
    return Results(time=t, channels=ch, meta=meta)


def test_component_metrics_from_channels():
    r = _hand_results()
    m = comparison.metrics(r)
    peak = {n: float(np.max(np.abs(v))) for n, v in r.channels.items()}
    assert m["pier_top_ax_P1"] == peak["pier/P1/top/ax"] and m["pier_top_ax_P2"] == peak["pier/P2/top/ax"]
    assert m["pier_top_ax_max"] == m["pier_top_ax_P2"] > m["pier_top_ax_P1"]  # the aggregate stays
    assert m["pier_top_ux_P1"] == peak["pier/P1/top/ux_rel"] and m["pier_top_ux_P2"] == peak["pier/P2/top/ux_rel"]
    # P1 has a capacity (meta["piers"]), P2 only its height
    assert m["drift_P1"] == 0.03 / 12.0 and m["displacement_ductility_P1"] == 1.25 and m["residual_drift_P1"] == 0.001
    assert m["drift_P2"] == pytest.approx(peak["pier/P2/top/ux_rel"] / 10.0, rel=1e-15)
    assert "displacement_ductility_P2" not in m and "residual_drift_P2" not in m
    assert m["ductility_P1"] == 1.3 and m["ductility_P2"] == 0.8
    assert m["residual_rotation_P1"] == 1e-3 and m["residual_rotation_P2"] == 0.0
    assert m["base_shear_P1"] == pytest.approx(peak["pier/P1/hinge/moment"] / 12.0, rel=1e-15)
    assert m["base_shear_P2"] == pytest.approx(peak["pier/P2/hinge/moment"] / 10.0, rel=1e-15)
    for b in ("P1", "P2"):
        assert m[f"bearing_ux_{b}"] == peak[f"bearing/{b}/ux_rel"]
        assert m[f"bearing_force_{b}"] == peak[f"bearing/{b}/shear_force"]
        assert m[f"bearing_energy_{b}"] == r[f"bearing/{b}/dissipated_energy"][-1]
    # an elastic bearing's round-off "energy" (1e-14 J against F u ~ 1e4 J) is 0, not a ratio of noise
    r.channels["bearing/P1/dissipated_energy"] = np.full(r.time.size, -3e-14)
    assert comparison.component_metrics(r)["bearing_energy_P1"] == 0.0
    # explicit heights override meta; without heights no drift/base shear for a pier without capacity
    assert comparison.component_metrics(r, pier_heights={"P2": 5.0})["drift_P2"] == pytest.approx(0.01)
    r.meta["model_limits"] = {}
    m2 = comparison.component_metrics(r)
    assert "drift_P2" not in m2 and "base_shear_P2" not in m2 and m2["drift_P1"] == m["drift_P1"]
    cols = comparison.ratio_metrics(m)
    assert cols[:2] == ["pier_top_ux_rel_max", "pier_top_ax_max"]
    assert {"pier_top_ax_P1", "bearing_energy_P2", "base_shear_P1", "drift_P2"} <= set(cols)
    assert "drift_max" in cols and "residual_drift_max" not in cols and "bearing_P1_ux_rel" not in cols
    assert {"ductility_P1", "residual_rotation_P2"} <= set(cols) and cols.count("ductility_max") == 1


def test_report_statistics_section_and_wall_times(tmp_path):
    pd = pytest.importorskip("pandas")
    rows, _ = lognormal_table(n_rec=12, n_seed=1, mu=math.log(1.3), beta_rec=0.05)
    for r in rows:
        r["pier_top_ux_rel_max"] = r.pop("m")
        r["wall_time_s"] = 2.5
    df = comparison.with_ratios(pd.DataFrame(rows))
    assert "pier_top_ux_rel_max/alone" in df
    settings = {"suites": "x", "runs": len(df), "wall time [s]": 0.0}  # every run resumed
    p = report.write_report(tmp_path, df=df, modal={"bridge": [], "coupled": []}, figures=[], notes=[],
                            settings=settings)
    txt = p.read_text()
    assert "## Statistics of the ratios to the bridge-alone case" in txt and "**pier_top_ux_rel_max**" in txt
    assert "| moving | 12 | 1 |" in txt and "increase of 3" in txt and "### Significant effects" in txt
    assert "moving — pier_top_ux_rel_max: increase of" in txt
    head = txt.split("## Peak responses")[0]
    assert "wall time of this invocation [s] | sum of run wall times [s]" in head and "| 0 | 60 |" in head
    s = report.settings_with_wall_times({"wall time [s]": 12.3}, df)
    assert s == {"wall time of this invocation [s]": 12.3, "sum of run wall times [s]": 60.0}


def test_with_ratios_pairs_seeds():
    pd = pytest.importorskip("pandas")
    rows, logs = lognormal_table(n_rec=3, n_seed=2)
    for r in rows:
        r["drift_max"] = r.pop("m")
    df = comparison.with_ratios(pd.DataFrame(rows))  # one bridge-alone run per record
    got = df[df["case"] == "moving"]["drift_max/alone"].to_numpy()
    assert got == pytest.approx(np.exp(logs.ravel()), rel=1e-13)
    # one bridge-alone run per record and seed: paired by (record, seed)
    per_seed = [dict(r, traffic_seed=k, drift_max=r["drift_max"] * (1 + k)) for r in rows
                if r["case"] == "bridge_alone" for k in range(2)] + [r for r in rows if r["case"] != "bridge_alone"]
    df = comparison.with_ratios(pd.DataFrame(per_seed))
    got = df[df["case"] == "moving"]["drift_max/alone"].to_numpy()
    assert got == pytest.approx(np.exp(logs.ravel()) / np.tile([1.0, 2.0], 3), rel=1e-13)
    s = one([dict(r, m=r["drift_max"]) for r in per_seed])
    assert s["geometric_mean"] == pytest.approx(np.exp(np.mean(np.log(got))), rel=1e-13)
    with pytest.raises(vx.SpecError, match="several bridge_alone runs"):
        comparison.with_ratios(pd.DataFrame([r for r in per_seed]).drop(columns="traffic_seed"))


@pytest.mark.slow
def test_two_record_quick_study_statistics(tmp_path):
    """The quick study on two FEMA P695 far-field records (4 cases, 4 s, ~40 s): per-pier metrics come
    through from the real channels, the aggregated maximum is the larger pier's, and the report's
    statistics agree with numpy/scipy on the study's own table; a resumed rerun keeps the sum of
    the runs' wall times (the "wall time 0" bug)."""
    pd = pytest.importorskip("pandas")
    import importlib.util

    from vbi_exudyn.seismic_traffic import MODELS_DIR

    spec = importlib.util.spec_from_file_location("tvba_stats", MODELS_DIR / "studies" / "traffic_vs_bridge_alone.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    df = mod.run_study(tmp_path, quick=True, suites="fema_far_field", limit=2)
    assert len(df) == 8 and df["record"].nunique() == 2
    piers = sorted(c[len("pier_top_ax_"):] for c in df.columns if c.startswith("pier_top_ax_") and c != "pier_top_ax_max"
                   and not c.endswith("/alone"))
    assert piers == ["P1", "P2"]
    for r in df.to_dict("records"):
        assert r["pier_top_ax_max"] == max(r["pier_top_ax_P1"], r["pier_top_ax_P2"])
        assert r["pier_top_ux_rel_max"] == max(r["pier_top_ux_P1"], r["pier_top_ux_P2"])
        assert r["pier_top_ux_P1"] == r["P1_top_ux_rel"] and r["bearing_ux_P1"] == r["bearing_P1_ux_rel"]
        assert r["base_shear_P1"] > 0 and np.isfinite(r["drift_P1"]) and r["bearing_force_P1"] > 0
    st = S.ratio_statistics(df, as_frame=False)
    row = next(s for s in st if s["metric"] == "pier_top_ax_P1" and s["case"] == "parked")
    a = df[df["case"] == "bridge_alone"].set_index("record")["pier_top_ax_P1"]
    b = df[df["case"] == "parked"].set_index("record")["pier_top_ax_P1"]
    y = np.log(b / a.reindex(b.index)).to_numpy()
    assert row["geometric_mean"] == pytest.approx(np.exp(y.mean()), rel=1e-13)
    assert row["p_value"] == pytest.approx(stats.wilcoxon(y).pvalue, rel=1e-14)
    assert "cannot be significant at 5 % with 2 records" in row["statement"]
    txt = (tmp_path / "report.md").read_text()
    assert "**pier_top_ax_P1**" in txt and "## Statistics of the ratios" in txt
    mod.run_study(tmp_path, quick=True, suites="fema_far_field", limit=2, resume=True)
    settings = (tmp_path / "report.md").read_text().split("## Settings")[1].split("\n## ")[0]
    # the settings table: header, |---|, one data row (other sections, e.g. Validity, may follow it)
    table = [ln for ln in settings.splitlines() if ln.startswith("|")]
    assert table[0].split("|")[-2].strip() == "sum of run wall times [s]"
    row = table[2].split("|")
    assert float(row[-2]) == pytest.approx(round(df["wall_time_s"].sum(), 1), abs=0.051) and float(row[-2]) > 1.0
    assert float(row[-3]) < 0.5 * float(row[-2])  # this invocation only read the runs back
