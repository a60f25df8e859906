"""Statistics of the paired ratios "case / bridge alone" of the traffic study (issue 16, item 3).

For every metric and case the ratio ``r = metric(case) / metric(bridge alone)`` is formed per
record and traffic seed (the same record's bridge-alone run is the denominator of all its
seeds). Everything is computed on ``y = ln r``:

* the **record value** ``y_i`` = mean of ``ln r`` over the seeds of record ``i`` (the geometric
  mean over the seeds);
* the **geometric mean** ``GM = exp(mean_i y_i)`` (each record weighs the same; with the same
  number of seeds per record it equals the geometric mean over all record × seed ratios);
* the **dispersion** ``beta = std(y_i, ddof=1)`` (record-to-record log standard deviation, the
  dispersion of FEMA P695 / fragility practice) and ``beta_seed`` = the pooled within-record
  standard deviation of ``ln r`` over the seeds (ddof=1 per record; NaN with one seed);
* a **bootstrap 95 % confidence interval** of GM: BCa (bias-corrected and accelerated, Efron
  1987; DiCiccio & Efron 1996, "Bootstrap confidence intervals", Statist. Sci. 11) of the mean of
  ``y_i`` by :func:`scipy.stats.bootstrap` (9999 resamples, seeded), mapped back with ``exp``;
* a **paired Wilcoxon signed-rank test** (Wilcoxon 1945) of ``y_i`` against 0, i.e. of
  ``ln metric(case)`` against ``ln metric(bridge alone)`` record by record, two-sided, by
  :func:`scipy.stats.wilcoxon` (``method='auto'``: the exact null distribution for n <= 50 without
  ties or zeros, a permutation test for ties with n <= 13, else the normal approximation without
  continuity correction; zero differences dropped, ``zero_method='wilcox'``).

Why records are the resampling unit, with the seeds nested: the records are the random sample
of the seismic hazard whose mean effect is inferred; the traffic seeds of one record share the
record and its bridge-alone denominator, so their ratios are correlated. Treating record × seed
as independent observations (pseudo-replication) would shrink the confidence interval and
inflate the test's significance by up to sqrt(n_seeds). For such two-level data Davison &
Hinkley (1997, "Bootstrap Methods and their Application", sect. 3.8) recommend resampling the
top-level units (the records) and keeping each record's seeds together: the within-record
(seed) variance then enters through the record values ``y_i``. Likewise the Wilcoxon test gets
one paired difference per record.

Limits: the CI and the test are about the suite of records used (a different suite or scaling
answers a different question); BCa needs at least :data:`MIN_RECORDS_CI` records to be meaningful
and a two-sided 5 % Wilcoxon test cannot reach significance with fewer than 6 records (smallest
exact p = 2 / 2**n); with many metrics × cases a few "significant" results at 5 % are expected by
chance alone (no multiplicity correction is applied). Ratios that are not finite and positive
(e.g. a bearing energy of 0 in the bridge-alone run) cannot be logged: they are left out and
counted in ``n_excluded``.
"""
from __future__ import annotations

import inspect
import math
from typing import Iterable, List, Optional, Sequence

import numpy as np

from ..errors import SpecError

#: fewer records than this: no bootstrap interval (BCa on 2–4 values is not a confidence interval)
MIN_RECORDS_CI = 5
CI_METHOD = "BCa"
N_RESAMPLES = 9999
STAT_COLUMNS = ("metric", "case", "n_records", "n_seeds", "n_pairs", "n_excluded", "geometric_mean", "log_std",
                "log_std_seed", "ci_low", "ci_high", "ci_method", "wilcoxon_statistic", "p_value", "significant",
                "statement")


def _rows(table) -> List[dict]:
    if hasattr(table, "to_dict"):
        return table.to_dict("records")
    return [dict(r) for r in table]


def _finite_positive(v) -> bool:
    try:
        v = float(v)
    except (TypeError, ValueError):
        return False
    return math.isfinite(v) and v > 0.0


def paired_log_ratios(table, metric: str, case: str, *, reference: str = "bridge_alone", record: str = "record",
                      seed: str = "traffic_seed", valid: Optional[str] = "valid"):
    """ln(metric(case) / metric(reference)) per record and seed.

    Parameters
    ----------
    table : DataFrame or iterable of dict
        One row per run with the columns ``case``, ``record``, ``metric`` and optionally ``seed``.
    metric, case, reference : str
        Metric column, the case and the reference case (the denominator).
    record, seed : str
        Column names of the record and the traffic seed (a missing seed column: one seed per run).
        The reference row of a record is the one with the same seed if there is one, else the
        record's only reference row.
    valid : str or None
        Column that marks a run valid (True) or not; rows with ``False`` there (case or reference)
        are left out and counted as excluded. None or a missing column: all rows used.

    Returns
    -------
    dict
        ``{record: [ln r of each seed]}`` (records in first-seen order) and the number of pairs
        excluded, as ``(groups, n_excluded)``.
    """
    rows = _rows(table)
    if not rows:
        raise SpecError("table", "empty", "needs one row per run with 'case', 'record' and the metrics")
    for col in ("case", record):
        if col not in rows[0]:
            raise SpecError("table", f"no column {col!r}", f"columns: {', '.join(map(str, rows[0]))}")
    if not any(metric in r for r in rows):
        raise SpecError("metric", metric, f"is not a column of the table; columns: {', '.join(map(str, rows[0]))}")
    cases = {r["case"] for r in rows}
    for c, field in ((case, "case"), (reference, "reference")):
        if c not in cases:
            raise SpecError(field, c, f"no run of this case in the table; cases: {', '.join(map(str, sorted(cases)))}")

    def ok(r):
        v = r.get(valid) if valid is not None else None
        if v is None or (isinstance(v, (float, np.floating)) and math.isnan(v)):
            return True  # no validity information: used
        return bool(v)

    refs = {}
    for r in rows:
        if r["case"] == reference:
            refs.setdefault(r[record], {})[r.get(seed)] = r
    groups, n_excl = {}, 0
    for r in rows:
        if r["case"] != case:
            continue
        cand = refs.get(r[record], {})
        ref = cand.get(r.get(seed)) or (next(iter(cand.values())) if len(cand) == 1 else None)
        if ref is None or not ok(r) or not ok(ref):
            n_excl += 1
            continue
        a, b = r.get(metric), ref.get(metric)
        if not (_finite_positive(a) and _finite_positive(b)):
            n_excl += 1
            continue
        groups.setdefault(r[record], []).append(math.log(float(a) / float(b)))
    return groups, n_excl


def bootstrap_ci(y: Sequence[float], *, confidence: float = 0.95, method: str = CI_METHOD,
                 n_resamples: int = N_RESAMPLES, seed: int = 0):
    """Bootstrap CI of ``mean(y)`` (resampling the entries of ``y``) by :func:`scipy.stats.bootstrap`.

    Returns ``(low, high)``; NaN, NaN with fewer than :data:`MIN_RECORDS_CI` values. All values equal:
    the interval is that value (scipy would return NaN for the degenerate BCa)."""
    from scipy import stats

    y = np.asarray(y, dtype=float)
    if y.size < MIN_RECORDS_CI:
        return math.nan, math.nan
    if np.ptp(y) == 0.0:
        return float(y[0]), float(y[0])
    gen = np.random.default_rng(seed)
    kw = {"rng": gen} if "rng" in inspect.signature(stats.bootstrap).parameters else {"random_state": gen}
    res = stats.bootstrap((y,), np.mean, confidence_level=confidence, method=method, n_resamples=n_resamples,
                          vectorized=True, **kw)
    return float(res.confidence_interval.low), float(res.confidence_interval.high)


def wilcoxon_test(y: Sequence[float]):
    """Two-sided Wilcoxon signed-rank test of ``y`` (paired log differences) against 0.

    Returns ``(statistic, p_value)``; ``(nan, nan)`` with fewer than 2 values; ``(0, 1)`` when every
    difference is exactly 0 (no change in any record)."""
    from scipy import stats

    y = np.asarray(y, dtype=float)
    if y.size < 2:
        return math.nan, math.nan
    if np.all(y == 0.0):
        return 0.0, 1.0
    r = stats.wilcoxon(y, alternative="two-sided", method="auto", zero_method="wilcox")
    return float(r.statistic), float(r.pvalue)


def _pct(g):
    return 100.0 * (g - 1.0)


def _fpct(x: float, signed: bool = True) -> str:
    """Percent with one decimal, two significant digits below 0.05 % (never "-0.0")."""
    f = "+" if signed else ""
    return f"{x:{f}.2g}" if 0 < abs(x) < 0.05 else f"{x:{f}.1f}"


def statement(gm: float, ci: tuple, p: float, n_records: int, n_seeds: int, alpha: float = 0.05,
              confidence: float = 0.95) -> str:
    """Plain words: "increase of 3.8 % (95 % CI +1.2 to +6.5 %), significant at 5 % (Wilcoxon p = 0.004,
    40 records × 3 seeds)", "... not significant at 5 % ...", or why no test was possible.
    Significance is the Wilcoxon test's (p < alpha); a bootstrap CI that disagrees is named."""
    a = f"{100 * alpha:g} %"
    sample = f"{n_records} record{'s' if n_records != 1 else ''}" + (f" × {n_seeds} seeds" if n_seeds > 1 else "")
    if not math.isfinite(gm):
        return f"no usable pair ({sample})"
    ch = _pct(gm)
    word = "increase" if ch > 0 else "decrease" if ch < 0 else "no change"
    eff = f"{word} of {_fpct(abs(ch), False)} %" if ch != 0 else word
    if all(math.isfinite(c) for c in ci):
        eff += f" ({100 * confidence:g} % CI {_fpct(_pct(ci[0]))} to {_fpct(_pct(ci[1]))} %)"
    if n_records < 2 or not math.isfinite(p):
        return f"{eff}; too few records for a test ({sample})"
    if 2.0 / 2 ** n_records > alpha and p >= alpha:
        return (f"{eff}; cannot be significant at {a} with {sample} (smallest two-sided Wilcoxon p = "
                f"{2.0 / 2 ** n_records:.3g}; p = {p:.3g})")
    sig = p < alpha
    out = f"{eff}, {'significant' if sig else 'not significant'} at {a} (Wilcoxon p = {p:.3g}, {sample})"
    if all(math.isfinite(c) for c in ci):
        excl = ci[0] > 1.0 or ci[1] < 1.0
        if excl != sig:
            out += "; borderline: the bootstrap CI " + ("excludes" if excl else "includes") + " no change"
    return out


def ratio_statistics(table, metrics: Optional[Iterable[str]] = None, cases: Optional[Iterable[str]] = None, *,
                     reference: str = "bridge_alone", record: str = "record", seed: str = "traffic_seed",
                     valid: Optional[str] = "valid", confidence: float = 0.95, method: str = CI_METHOD,
                     n_resamples: int = N_RESAMPLES, bootstrap_seed: int = 0, alpha: float = 0.05,
                     as_frame: Optional[bool] = None):
    """Tidy table of the paired-ratio statistics, one row per (metric, case).

    Parameters
    ----------
    table : DataFrame or iterable of dict
        Study table, one row per run (``case``, ``record``, metrics, optionally ``traffic_seed``
        and ``valid``); see :func:`paired_log_ratios`.
    metrics : iterable of str, optional
        Default: :func:`vbi_exudyn.seismic_traffic.comparison.ratio_metrics` of the table.
    cases : iterable of str, optional
        Default: every case of the table except ``reference``, in first-seen order.
    confidence, method, n_resamples, bootstrap_seed : see :func:`bootstrap_ci`.
    alpha : float
        Significance level of the statement.
    as_frame : bool, optional
        True: a pandas DataFrame; False: a list of dicts; None (default): a DataFrame if pandas
        is installed (the ``study`` extra), else a list of dicts.

    Returns
    -------
    DataFrame or list of dict
        Columns :data:`STAT_COLUMNS`: ``geometric_mean``, ``ci_low``/``ci_high`` (of the
        geometric mean, ratios), ``log_std`` (record-to-record, ddof=1), ``log_std_seed`` (pooled
        within-record), ``p_value`` (Wilcoxon, two-sided), ``significant`` (p < alpha) and
        ``statement`` (plain words, :func:`statement`).
    """
    if not (0.0 < confidence < 1.0):
        raise SpecError("confidence", confidence, "must be in (0, 1), e.g. 0.95")
    if not (0.0 < alpha < 1.0):
        raise SpecError("alpha", alpha, "must be in (0, 1), e.g. 0.05")
    if isinstance(n_resamples, bool) or not isinstance(n_resamples, (int, np.integer)) or n_resamples < 100:
        raise SpecError("n_resamples", n_resamples, "an integer >= 100 (default 9999)")
    if method not in ("BCa", "percentile", "basic"):
        raise SpecError("method", method, "one of 'BCa', 'percentile', 'basic' (scipy.stats.bootstrap)")
    rows = _rows(table)
    if not rows:
        raise SpecError("table", "empty", "needs one row per run with 'case', 'record' and the metrics")
    if metrics is None:
        from .comparison import ratio_metrics

        metrics = ratio_metrics(rows[0].keys() if rows else ())
    if cases is None:
        cases = list(dict.fromkeys(r["case"] for r in rows if r.get("case") != reference))
    out = []
    for m in metrics:
        for c in cases:
            groups, n_excl = paired_log_ratios(rows, m, c, reference=reference, record=record, seed=seed, valid=valid)
            y = np.array([np.mean(v) for v in groups.values()])
            n_seeds = max((len(v) for v in groups.values()), default=0)
            within = [(len(v) - 1, np.var(v, ddof=1)) for v in groups.values() if len(v) > 1]
            dof = sum(d for d, _ in within)
            beta_seed = math.sqrt(sum(d * s for d, s in within) / dof) if dof else math.nan
            gm = math.exp(float(np.mean(y))) if y.size else math.nan
            beta = float(np.std(y, ddof=1)) if y.size > 1 else math.nan
            lo, hi = bootstrap_ci(y, confidence=confidence, method=method, n_resamples=n_resamples,
                                  seed=bootstrap_seed)
            ci = (math.exp(lo), math.exp(hi)) if math.isfinite(lo) else (math.nan, math.nan)
            w, p = wilcoxon_test(y)
            out.append({"metric": m, "case": c, "n_records": int(y.size), "n_seeds": int(n_seeds),
                        "n_pairs": int(sum(len(v) for v in groups.values())), "n_excluded": int(n_excl),
                        "geometric_mean": gm, "log_std": beta, "log_std_seed": beta_seed,
                        "ci_low": ci[0], "ci_high": ci[1], "ci_method": method, "wilcoxon_statistic": w,
                        "p_value": p, "significant": bool(math.isfinite(p) and p < alpha),
                        "statement": statement(gm, ci, p, int(y.size), int(n_seeds), alpha, confidence)
                        + (f"; {n_excl} pair(s) left out (not valid, or ratio not finite and positive)"
                           if n_excl else "")})
    if as_frame is None or as_frame:
        try:
            import pandas as pd
        except ImportError:
            if as_frame:
                raise SpecError("as_frame", True, "pandas is not installed (pip install 'vbi_exudyn[study]')") from None
            return out
        return pd.DataFrame(out, columns=list(STAT_COLUMNS))
    return out


def statistics_markdown(stats, *, metrics: Optional[Iterable[str]] = None) -> str:
    """Markdown of :func:`ratio_statistics`: one table per metric (rows: cases); the metrics without
    any usable pair are named in one line at the end.

    Numbers: geometric mean and CI as ratios (4 digits), dispersions (3), p (3 significant)."""
    from .report import md_table

    rows = _rows(stats)
    order = list(dict.fromkeys(metrics if metrics is not None else (r["metric"] for r in rows)))
    cols = ["case", "n_records", "n_seeds", "geometric_mean", "ci", "log_std", "log_std_seed", "p_value",
            "statement"]
    heads = ["case", "records", "seeds", "GM ratio", f"95 % CI ({rows[0]['ci_method'] if rows else CI_METHOD})",
             "β (log std)", "β seeds", "Wilcoxon p", "in words"]
    parts, empty = [], []
    for m in order:
        sub = [r for r in rows if r["metric"] == m]
        if not sub:
            continue
        if all(r["n_records"] == 0 for r in sub):
            empty.append(m)
            continue
        view = []
        for r in sub:
            ci = (f"{r['ci_low']:.4g}–{r['ci_high']:.4g}" if math.isfinite(r["ci_low"]) else "–")
            view.append({**r, "ci": ci, "geometric_mean": _r(r["geometric_mean"], 4), "log_std": _r(r["log_std"], 3),
                         "log_std_seed": _r(r["log_std_seed"], 3), "p_value": _r(r["p_value"], 3)})
        parts += [f"**{m}**", "", md_table(view, cols, heads), ""]
    if empty:
        parts += ["No usable pair (the metric is 0, not finite or not valid in the runs, e.g. the energy of an "
                  "elastic bearing): " + ", ".join(f"`{m}`" for m in empty) + ".", ""]
    return "\n".join(parts)


def _r(v, d):
    v = float(v)
    return float(f"{v:.{d}g}") if math.isfinite(v) else v


def significant_effects(stats) -> List[str]:
    """One line per significant (metric, case): the plain-words statements, for the report's notes."""
    return [f"{r['case']} — {r['metric']}: {r['statement']}" for r in _rows(stats) if r["significant"]]
