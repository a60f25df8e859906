"""Whole-body vibration of vehicle occupants after ISO 2631-1:1997 (pure numpy/scipy).

Frequency weightings
--------------------
Each weighting is the product of the transfer functions of ISO 2631-1:1997 Annex A (p = j 2 pi f):

* band-limiting high pass  ``Hh = 1 / (1 + sqrt(2) w1/p + (w1/p)^2)``
* band-limiting low pass   ``Hl = 1 / (1 + sqrt(2) p/w2 + (p/w2)^2)``
* a-v transition           ``Ht = (1 + p/w3) / (1 + p/(Q4 w4) + (p/w4)^2)``
* upward step              ``Hs = (1 + p/(Q5 w5) + (p/w5)^2) / (1 + p/(Q6 w6) + (p/w6)^2) * (w5/w6)^2``

times a gain K (1 except Wb). The constants (:data:`WEIGHTINGS`) are those of ISO 2631-1:1997 Table
A.2, as collected in ISO 8041:2005 Table 3 (reproduced in the Larson Davis HVM200 reference manual,
Table 3.1), with Q1 = Q2 = 1/sqrt(2) exactly; Wb is from ISO 2631-4:2001 Table A.1 (gain 1.024).
A frequency given as infinity removes that factor (Wd, Wc, We: no upward step; Wj: no a-v
transition).

Digital implementation
----------------------
``method="fft"`` (default): the record is zero padded (by 12 time constants of the slowest pole, so
the causal tail does not wrap around), transformed, multiplied by the exact analogue H(j 2 pi f) and
transformed back. Magnitude and phase are those of Annex A at every frequency below Nyquist, at any
sampling rate. It is an offline method: a sample of the output depends (very weakly, through the
band limitation at Nyquist) on later samples. ``method="bilinear"``: a causal cascade of
second-order sections, each mapped by the bilinear transform pre-warped at its own corner
frequency; the warping of the 100 Hz band limit leaves a magnitude error (measured on sines) below
1 % up to 63 Hz at fs = 1 kHz (1.4 % at 80 Hz), up to 80 Hz at fs = 2 kHz (0.35 %), but only up to
about 30 Hz at fs = 500 Hz. Both assume the signal starts from
rest (zero before the first sample) and is sampled uniformly. Content above Nyquist is missing
from the record and cannot be weighted: with outputs every 5 ms the weighting ends at 100 Hz.

Metrics (ISO 2631-1:1997 clause 6)
----------------------------------
weighted r.m.s. (eq. 1), running r.m.s. with linear integration over tau = 1 s and its maximum
MTVV (eqs. 2-3), VDV (eq. 5), crest factor (peak / r.m.s.), the point vibration total value
``a_v = sqrt(kx^2 awx^2 + ky^2 awy^2 + kz^2 awz^2)`` (eq. 9). Integrals use the trapezoidal rule.

Axes: ISO 2631 uses z vertical, x fore-aft and y lateral; this package has y vertical, x along the
deck and z transverse. So our ``y`` gets Wk (k = 1) and our ``x`` and ``z`` get Wd (k = 1.4), the
seated-person health values of clause 7.2.3. Accelerations are the vehicle body channels (the body
centre, absolute); a seat transfer function is not modelled.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Dict, Mapping, Optional, Sequence, Tuple

import numpy as np
import scipy.fft as sfft
import scipy.signal as ssig

from .errors import SpecError, check_nonnegative, check_positive

__all__ = [
    "WEIGHTINGS",
    "WeightingParameters",
    "weighting_response",
    "analog_sections",
    "apply_weighting",
    "weighted_rms",
    "running_rms",
    "mtvv",
    "vdv",
    "crest_factor",
    "AxisComfort",
    "ComfortReport",
    "comfort",
    "comfort_table",
]

_INF = math.inf


@dataclass(frozen=True)
class WeightingParameters:
    """Annex A constants of one frequency weighting (frequencies [Hz], Q factors and gain [-])."""

    f1: float
    f2: float
    f3: float
    f4: float
    Q4: float
    f5: float
    Q5: float
    f6: float
    Q6: float
    K: float = 1.0


#: ISO 2631-1:1997 Table A.2 / ISO 8041:2005 Table 3; Wb: ISO 2631-4:2001 Table A.1.
WEIGHTINGS: Dict[str, WeightingParameters] = {
    "Wk": WeightingParameters(0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91),
    "Wd": WeightingParameters(0.4, 100.0, 2.0, 2.0, 0.63, _INF, 1.0, _INF, 1.0),
    "Wb": WeightingParameters(0.4, 100.0, 16.0, 16.0, 0.55, 2.5, 0.9, 4.0, 0.95, K=1.024),
    "Wc": WeightingParameters(0.4, 100.0, 8.0, 8.0, 0.63, _INF, 1.0, _INF, 1.0),
    "We": WeightingParameters(0.4, 100.0, 1.0, 1.0, 0.63, _INF, 1.0, _INF, 1.0),
    "Wj": WeightingParameters(0.4, 100.0, _INF, _INF, 1.0, 3.75, 0.91, 5.32, 0.91),
    "Wf": WeightingParameters(0.08, 0.63, _INF, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80),
}

_Q12 = 1.0 / math.sqrt(2.0)


def _params(weighting) -> WeightingParameters:
    if isinstance(weighting, WeightingParameters):
        return weighting
    try:
        return WEIGHTINGS[weighting]
    except (KeyError, TypeError):
        raise SpecError("weighting", weighting, f"unknown weighting; one of {sorted(WEIGHTINGS)}") from None


def weighting_response(f, weighting="Wk") -> np.ndarray:
    """Complex H(j 2 pi f) of a weighting, written term by term from ISO 2631-1 Annex A.

    Parameters
    ----------
    f : array_like
        Frequencies [Hz] (f = 0 gives 0: the high pass removes the mean).
    weighting : str or WeightingParameters
        ``'Wk'``, ``'Wd'``, ``'Wb'``, ``'Wc'``, ``'We'``, ``'Wj'``, ``'Wf'`` or own constants.
    """
    w = _params(weighting)
    f = np.asarray(f, dtype=float)
    p = 2j * np.pi * f
    tp = 2.0 * np.pi
    w1, w2 = tp * w.f1, tp * w.f2
    pz = np.where(f == 0.0, 1.0, p)  # H(0) = 0 from the high pass; avoid 0/0
    hh = np.where(f == 0.0, 0.0, 1.0 / (1.0 + w1 / (_Q12 * pz) + (w1 / pz) ** 2))
    hl = 1.0 / (1.0 + p / (_Q12 * w2) + (p / w2) ** 2)
    h = hh * hl
    if math.isfinite(w.f4):
        w4 = tp * w.f4
        num = 1.0 + (p / (tp * w.f3) if math.isfinite(w.f3) else 0.0)
        h = h * num / (1.0 + p / (w.Q4 * w4) + (p / w4) ** 2)
    if math.isfinite(w.f5):
        w5, w6 = tp * w.f5, tp * w.f6
        h = h * (1.0 + p / (w.Q5 * w5) + (p / w5) ** 2) / (1.0 + p / (w.Q6 * w6) + (p / w6) ** 2) * (w5 / w6) ** 2
    return w.K * h


def analog_sections(weighting="Wk") -> list:
    """The weighting as a cascade of s-domain sections ``[(b, a, f_warp), ...]``.

    ``b``, ``a`` are polynomial coefficients in s (highest power first); ``f_warp`` [Hz] is the
    frequency at which the bilinear transform of that section is pre-warped (its corner).
    """
    w = _params(weighting)
    tp = 2.0 * np.pi
    w1, w2 = tp * w.f1, tp * w.f2
    secs = [([1.0, 0.0, 0.0], [1.0, w1 / _Q12, w1 ** 2], w.f1),
            ([w2 ** 2], [1.0, w2 / _Q12, w2 ** 2], w.f2)]
    if math.isfinite(w.f4):
        w4 = tp * w.f4
        b = [w4 ** 2 / (tp * w.f3), w4 ** 2] if math.isfinite(w.f3) else [w4 ** 2]
        secs.append((b, [1.0, w4 / w.Q4, w4 ** 2], w.f4))
    if math.isfinite(w.f5):
        w5, w6 = tp * w.f5, tp * w.f6
        # (w5/w6)^2 times the normalised step = ratio of the monic polynomials
        secs.append(([1.0, w5 / w.Q5, w5 ** 2], [1.0, w6 / w.Q6, w6 ** 2], math.sqrt(w.f5 * w.f6)))
    b0, a0, fw = secs[0]
    secs[0] = ([w.K * c for c in b0], a0, fw)
    return secs


def _slowest_time_constant(weighting) -> float:
    slow = _INF
    for _b, a, _ in analog_sections(weighting):
        r = np.roots(a)
        slow = min(slow, float(np.min(np.abs(r.real))))
    return 1.0 / slow


def _check_signal(acc, dt, field="acc") -> Tuple[np.ndarray, float]:
    dt = check_positive("dt", dt)
    a = np.asarray(acc, dtype=float)
    if a.ndim != 1 or a.size < 2:
        raise SpecError(field, f"shape {a.shape}", "must be a 1-D array of at least 2 samples")
    if not np.all(np.isfinite(a)):
        raise SpecError(field, f"sample {int(np.argmax(~np.isfinite(a)))}", "must be finite")
    return a, dt


def apply_weighting(acc, dt, weighting="Wk", *, method: str = "fft") -> np.ndarray:
    """Frequency-weighted acceleration a_w(t) of a uniformly sampled history.

    Parameters
    ----------
    acc : array_like, shape (n,)
        Acceleration [m/s2], assumed at rest before the first sample.
    dt : float
        Sampling interval [s].
    weighting : str or WeightingParameters
        See :data:`WEIGHTINGS`.
    method : {'fft', 'bilinear'}
        See the module notes: ``fft`` is exact below Nyquist, ``bilinear`` is causal and within
        1 % of Annex A up to 63 Hz at fs = 1 kHz.

    Returns
    -------
    ndarray, shape (n,)
        Weighted acceleration [m/s2].
    """
    a, dt = _check_signal(acc, dt)
    if method == "fft":
        n = a.size
        pad = int(math.ceil(12.0 * _slowest_time_constant(weighting) / dt))
        N = sfft.next_fast_len(n + pad, real=True)
        H = weighting_response(sfft.rfftfreq(N, dt), weighting)
        return sfft.irfft(sfft.rfft(a, N) * H, N)[:n]
    if method == "bilinear":
        fs = 1.0 / dt
        sos = []
        for b, aa, fw in analog_sections(weighting):
            if fw >= 0.5 * fs:
                raise SpecError("dt", dt, f"bilinear weighting needs a Nyquist frequency above the {fw:g} Hz "
                                          f"corner of {weighting}; use method='fft' or a finer output step")
            fs_w = math.pi * fw / math.tan(math.pi * fw / fs)  # s = w_p/tan(w_p T/2) (z-1)/(z+1)
            bz, az = ssig.bilinear(b, aa, fs_w)
            sos.append(ssig.tf2sos(bz, az))
        return ssig.sosfilt(np.vstack(sos), a)
    raise SpecError("method", method, "must be 'fft' or 'bilinear'")


def _integral(y, dt) -> float:
    return float(np.trapezoid(y, dx=dt))


def weighted_rms(aw, dt) -> float:
    """r.m.s. [m/s2] of a (weighted) acceleration over its whole duration (ISO 2631-1 eq. 1)."""
    a, dt = _check_signal(aw, dt, "aw")
    return math.sqrt(_integral(a * a, dt) / (dt * (a.size - 1)))


def running_rms(aw, dt, *, window: float = 1.0) -> Tuple[np.ndarray, np.ndarray]:
    """Running r.m.s. with linear integration over ``window`` (ISO 2631-1 eq. 2).

    Parameters
    ----------
    aw : array_like
        Weighted acceleration [m/s2], first sample at time 0.
    dt : float
        [s]
    window : float
        Integration time tau [s]; rounded to a whole number m of samples (tau = m dt).

    Returns
    -------
    t0, a_w(t0) : ndarray
        Observation times [s] (from tau on: only full windows) and the running r.m.s. [m/s2].
    """
    a, dt = _check_signal(aw, dt, "aw")
    window = check_positive("window", window)
    m = int(round(window / dt))
    if m < 1 or m > a.size - 1:
        raise SpecError("window", window, f"must lie between dt and the record duration {dt * (a.size - 1):g} s")
    sq = a * a
    c = np.concatenate([[0.0], np.cumsum(0.5 * (sq[1:] + sq[:-1]) * dt)])
    val = np.sqrt(np.maximum(c[m:] - c[:-m], 0.0) / (m * dt))
    return np.arange(m, a.size) * dt, val


def mtvv(aw, dt, *, window: float = 1.0) -> float:
    """Maximum transient vibration value [m/s2]: the maximum of :func:`running_rms` (ISO 2631-1 eq. 3)."""
    return float(np.max(running_rms(aw, dt, window=window)[1]))


def vdv(aw, dt) -> float:
    """Fourth-power vibration dose value [m/s^1.75] (ISO 2631-1 eq. 5)."""
    a, dt = _check_signal(aw, dt, "aw")
    return _integral(a ** 4, dt) ** 0.25


def crest_factor(aw, dt) -> float:
    """Peak over r.m.s. of a weighted acceleration [-] (ISO 2631-1 clause 6.2.1); NaN for a zero signal."""
    r = weighted_rms(aw, dt)
    return float(np.max(np.abs(aw)) / r) if r > 0 else math.nan


@dataclass(frozen=True)
class AxisComfort:
    """Weighted-acceleration metrics along one axis.

    Attributes
    ----------
    axis : str
        ``'x'`` (longitudinal), ``'y'`` (vertical) or ``'z'`` (transverse), package axes.
    channel : str
        The Results channel it was computed from.
    weighting : str
    k : float
        Multiplying factor of eq. 9 [-].
    rms : float
        Weighted r.m.s. a_w [m/s2].
    mtvv : float
        Maximum of the 1 s running r.m.s. [m/s2].
    vdv : float
        Vibration dose value [m/s^1.75].
    peak : float
        max |a_w| [m/s2].
    crest_factor : float
        peak / rms [-].
    """

    axis: str
    channel: str
    weighting: str
    k: float
    rms: float
    mtvv: float
    vdv: float
    peak: float
    crest_factor: float


@dataclass(frozen=True)
class ComfortReport:
    """ISO 2631-1 evaluation of one vehicle's body accelerations.

    Attributes
    ----------
    vehicle : str
    t_start, t_end : float
        Evaluated interval [s].
    axes : tuple of AxisComfort
    a_v : float
        Point vibration total value sqrt(sum k^2 a_w^2) over the axes present [m/s2].
    vdv_total : float
        (sum (k VDV)^4)^(1/4) [m/s^1.75] (ISO 2631-1 clause 6.3.2 summation of VDVs).
    mtvv_ratio : float
        max over axes of MTVV / a_w [-]; ISO 2631-1 eq. 10 asks for the additional methods above 1.5.
    vdv_ratio : float
        max over axes of VDV / (a_w T^(1/4)) [-]; eq. 11 threshold 1.75.
    method : str
        Digital weighting method used.
    """

    vehicle: str
    t_start: float
    t_end: float
    axes: Tuple[AxisComfort, ...]
    a_v: float
    vdv_total: float
    mtvv_ratio: float
    vdv_ratio: float
    method: str

    def axis(self, name: str) -> AxisComfort:
        """The :class:`AxisComfort` of axis ``name``."""
        for a in self.axes:
            if a.axis == name:
                return a
        raise SpecError("axis", name, f"not evaluated; have {[a.axis for a in self.axes]}")


_DEFAULT_WEIGHTING = {"x": "Wd", "y": "Wk", "z": "Wd"}
_DEFAULT_K = {"x": 1.4, "y": 1.0, "z": 1.4}
_CHANNEL = {"x": "ax", "y": "ay", "z": "az"}


def uniform_step(time, field: str = "results.time") -> float:
    """The sampling step of a uniformly sampled, increasing time vector [s]; SpecError otherwise."""
    t = np.asarray(time, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise SpecError(field, f"shape {t.shape}", "needs at least 2 samples")
    d = np.diff(t)
    dt = float(np.mean(d))
    if not dt > 0 or np.max(np.abs(d - dt)) > 1e-6 * dt:
        i = int(np.argmax(np.abs(d - dt)))
        raise SpecError(field, f"step {d[i]:.6g} s at t = {t[i]:.6g} s",
                        f"non-uniform sampling (mean step {dt:.6g} s); frequency weighting needs a uniform step")
    return dt


def comfort(results, *, vehicle: str, axes: Optional[Sequence[str]] = None,
            weightings: Optional[Mapping[str, str]] = None, k: Optional[Mapping[str, float]] = None,
            method: str = "fft", window: float = 1.0, t_start: Optional[float] = None,
            t_end: Optional[float] = None) -> ComfortReport:
    """ISO 2631-1 weighted accelerations of a vehicle body from a :class:`~vbi_exudyn.results.Results`.

    Parameters
    ----------
    results : Results
        Needs ``vehicle/<vehicle>/body/{ax,ay[,az]}`` on a uniform time grid.
    vehicle : str
        Vehicle name.
    axes : sequence of {'x', 'y', 'z'}, optional
        Axes to evaluate; default: every body acceleration channel present (2D: x and y).
        An axis asked for explicitly must exist.
    weightings : mapping axis -> weighting name, optional
        Default x, z: Wd; y (vertical): Wk.
    k : mapping axis -> float, optional
        Factors of eq. 9; default 1.4 (x, z) and 1.0 (y), seated person, health.
    method : {'fft', 'bilinear'}
        Digital weighting, see :func:`apply_weighting`.
    window : float
        Running r.m.s. integration time [s] (ISO: 1 s).
    t_start, t_end : float, optional
        Evaluate only this interval [s] (weighting is applied to the whole record first, so the
        filter transient at the start of the record stays out of a later interval).

    Returns
    -------
    ComfortReport
    """
    vehicles = sorted({n.split("/")[1] for n in results.names("vehicle/*/body/*")})
    if vehicle not in vehicles:
        raise SpecError("vehicle", vehicle, f"no body channels for this vehicle; have {vehicles}")
    dt = uniform_step(results.time)
    present = [a for a in ("x", "y", "z") if f"vehicle/{vehicle}/body/{_CHANNEL[a]}" in results]
    if axes is None:
        axes = present
    axes = tuple(axes)
    if not axes:
        raise SpecError("axes", axes, "no axis to evaluate")
    for a in axes:
        if a not in _CHANNEL:
            raise SpecError("axes", a, "axis must be 'x', 'y' or 'z'")
        if a not in present:
            raise SpecError("channel", f"vehicle/{vehicle}/body/{_CHANNEL[a]}", "missing from the results")
    wmap = dict(_DEFAULT_WEIGHTING, **(weightings or {}))
    kmap = dict(_DEFAULT_K, **(k or {}))
    t = np.asarray(results.time, dtype=float)
    t0 = float(t[0]) if t_start is None else float(t_start)
    t1 = float(t[-1]) if t_end is None else float(t_end)
    sel = (t >= t0 - 1e-9 * dt) & (t <= t1 + 1e-9 * dt)
    if np.count_nonzero(sel) < 2 or t1 - t0 < window - 0.5 * dt:
        raise SpecError("t_start/t_end", (t_start, t_end),
                        f"the interval must hold at least the {window:g} s running-r.m.s. window")
    out = []
    for a in axes:
        name = f"vehicle/{vehicle}/body/{_CHANNEL[a]}"
        kk = check_nonnegative(f"k[{a}]", kmap[a])
        aw = apply_weighting(results[name], dt, wmap[a], method=method)[sel]
        r = weighted_rms(aw, dt)
        pk = float(np.max(np.abs(aw)))
        out.append(AxisComfort(axis=a, channel=name, weighting=str(wmap[a]), k=kk, rms=r,
                               mtvv=mtvv(aw, dt, window=window), vdv=vdv(aw, dt), peak=pk,
                               crest_factor=pk / r if r > 0 else math.nan))
    T = dt * (np.count_nonzero(sel) - 1)
    a_v = math.sqrt(sum((c.k * c.rms) ** 2 for c in out))
    vdv_total = sum((c.k * c.vdv) ** 4 for c in out) ** 0.25
    ratios_m = [c.mtvv / c.rms for c in out if c.rms > 0]
    ratios_v = [c.vdv / (c.rms * T ** 0.25) for c in out if c.rms > 0]
    return ComfortReport(vehicle=vehicle, t_start=t0, t_end=t1, axes=tuple(out), a_v=a_v, vdv_total=vdv_total,
                         mtvv_ratio=float(max(ratios_m, default=math.nan)), vdv_ratio=float(max(ratios_v, default=math.nan)),
                         method=method)


def comfort_table(reports):
    """One row per vehicle: ``a_v``, ``vdv_total``, ratios and ``rms_<axis>``, ``mtvv_<axis>``,
    ``vdv_<axis>``, ``crest_<axis>`` (a :class:`pandas.DataFrame`; ``.to_dict('records')`` gives a
    list of dicts).

    Parameters
    ----------
    reports : ComfortReport, or iterable / mapping of them
    """
    import pandas as pd

    if isinstance(reports, ComfortReport):
        reports = [reports]
    elif isinstance(reports, Mapping):
        reports = list(reports.values())
    rows = []
    for r in reports:
        row = {"vehicle": r.vehicle, "t_start": r.t_start, "t_end": r.t_end, "a_v": r.a_v,
               "vdv_total": r.vdv_total, "mtvv_ratio": r.mtvv_ratio, "vdv_ratio": r.vdv_ratio}
        for c in r.axes:
            row.update({f"rms_{c.axis}": c.rms, f"mtvv_{c.axis}": c.mtvv, f"vdv_{c.axis}": c.vdv,
                        f"crest_{c.axis}": c.crest_factor})
        rows.append(row)
    return pd.DataFrame(rows)
