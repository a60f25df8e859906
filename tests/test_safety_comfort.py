"""Vehicle safety outputs and ISO 2631-1 occupant comfort, each against an independent reference."""
import math

import numpy as np
import pytest
import scipy.signal as ssig

import vbi_exudyn as vx
from vbi_exudyn import Results, SpecError
from vbi_exudyn.comfort import (analog_sections, apply_weighting, comfort, comfort_table, crest_factor, mtvv,
                                running_rms, vdv, weighted_rms, weighting_response)
from vbi_exudyn.vehicle_safety import airborne_intervals, safety_summary, safety_table, vehicle_safety
from reference.ground import ramped_sine_displacement

L, EI, M, EA, G = 25.0, 2.87e9 * 2.9, 2303.0, 5.74e9, 9.81  # the deck of test_liftoff_and_road



SINE_FREQS = (0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 31.5, 63.0, 80.0)


def steady_amplitude_phase(y, dt, f, t_from, t_to):
    """Least-squares amplitude and phase of the f component of y over [t_from, t_to)."""
    t = np.arange(y.size) * dt
    m = (t >= t_from) & (t < t_to)
    A = np.column_stack([np.sin(2 * np.pi * f * t[m]), np.cos(2 * np.pi * f * t[m])])
    (s, c), *_ = np.linalg.lstsq(A, y[m], rcond=None)
    return math.hypot(s, c), math.atan2(c, s)


# (1) digital weighting vs the analytic Annex A response, long sines ---------------------------------
@pytest.mark.parametrize("weighting", ["Wk", "Wd", "Wb"])
@pytest.mark.parametrize("method,fs,fmax,tol", [("fft", 1000.0, 80.0, 1e-6),
                                                ("bilinear", 1000.0, 63.0, 1e-2),
                                                ("bilinear", 2000.0, 80.0, 1e-2)])
def test_digital_weighting_matches_annex_a_on_sines(weighting, method, fs, fmax, tol):
    """Sine of unit amplitude from rest, 10 s settling (12 time constants of the 0.4 Hz high pass),
    then the steady amplitude fitted over 10 s (whole periods) vs |H(j 2 pi f)| of Annex A.
    Measured: fft < 1e-8 (phase < 1e-4 rad); bilinear at 1 kHz 0.75 % at 63 Hz (1.4 % at 80 Hz,
    hence its band is 0.5-63 Hz at 1 kHz, 0.5-80 Hz at 2 kHz: 0.35 %)."""
    dt = 1.0 / fs
    t = np.arange(0.0, 20.0, dt)
    worst = 0.0
    for f in SINE_FREQS:
        if f > fmax:
            continue
        y = apply_weighting(np.sin(2 * np.pi * f * t), dt, weighting, method=method)
        amp, ph = steady_amplitude_phase(y, dt, f, 10.0, 20.0)
        H = complex(weighting_response(f, weighting))
        err = amp / abs(H) - 1.0
        worst = max(worst, abs(err))
        assert abs(err) < tol, f"{weighting} {method} fs={fs} f={f}: |H| digital {amp:.6f} vs {abs(H):.6f}"
        if method == "fft":
            dph = (ph - np.angle(H) + np.pi) % (2 * np.pi) - np.pi
            assert abs(dph) < 1e-3, f"{weighting} f={f}: phase error {dph:.2e} rad"
    print(f"{weighting} {method} fs={fs:g}: worst |H| deviation {worst:.2e}")


def test_sections_equal_annex_a_formula():
    """The s-domain cascade used by the bilinear filter is the Annex A product (1e-12 relative)."""
    f = np.geomspace(0.05, 400.0, 200)
    for w in ("Wk", "Wd", "Wb", "Wc", "We", "Wj", "Wf"):
        h = np.ones_like(f, dtype=complex)
        for b, a, _ in analog_sections(w):
            s = 2j * np.pi * f
            h *= np.polyval(b, s) / np.polyval(a, s)
        np.testing.assert_allclose(h, weighting_response(f, w), rtol=1e-12, err_msg=w)


# (2) analytic weighting vs ISO 2631-1 Tables 3 and 4 ----------------------------------------------
# ISO 2631-1:1997 Table 3 (Wk, Wd, Wf) and Table 4 (Wc, We, Wj): weighting factors x 1000 at the
# nominal third-octave centre frequencies. The standard itself is not available to us; the values
# are the transcription in a public `ISO2631Analyzer` script (found with the project's
# `find_string` tool, file id 25104960787, "Exact frequency weightings from ISO 2631-1 Tables 3 and
# 4"). Its Wk column agrees digit for digit with two other public transcriptions (a quarter-car EV
# study, `ISO_2631_WEIGHTS`, id 34140750077, and an ADXL343 vibration logger, `REF_WK`, id
# 70254740123). Values are kept as printed (strings) so that the tolerance is one unit of the last
# printed digit. Two entries are single-digit slips of that transcription and are checked to be
# off instead: Wd 10 Hz "212" (neighbours and the second transcription give 0.201-0.202) and Wj 4 Hz
# "528" (the curve rises 524 -> 628 -> 793; the formula gives 628.1).
TABLE_34 = {
    "Wk": "0.1 31.2 0.125 48.6 0.16 79.0 0.2 121 0.25 182 0.315 263 0.4 352 0.5 418 0.63 459 0.8 477 1 482 "
          "1.25 484 1.6 494 2 531 2.5 631 3.15 804 4 967 5 1039 6.3 1054 8 1036 10 988 12.5 902 16 768 20 636 "
          "25 513 31.5 405 40 314 50 246 63 186 80 132",
    "Wd": "0.1 62.4 0.125 97.3 0.16 158 0.2 243 0.25 365 0.315 530 0.4 713 0.5 853 0.63 944 0.8 992 1 1011 "
          "1.25 1008 1.6 968 2 890 2.5 776 3.15 642 4 512 5 409 6.3 323 8 253 10 212 12.5 161 16 125 20 100 "
          "25 80.0 31.5 63.2 40 49.4 50 38.8 63 29.5 80 21.1",
    "Wf": "0.02 24.2 0.025 37.7 0.0315 59.7 0.04 97.1 0.05 157 0.063 267 0.08 461 0.1 695 0.125 895 0.16 1006 "
          "0.2 992 0.25 854 0.315 619 0.4 384 0.5 224 0.63 116 0.8 53.0 1 23.5 1.25 9.98 1.6 3.77 2 1.55 "
          "2.5 0.64 3.15 0.25 4 0.097",
    "Wc": "0.1 62.4 0.125 97.2 0.16 158 0.2 243 0.25 364 0.315 527 0.4 708 0.5 843 0.63 929 0.8 972 1 991 "
          "1.25 1000 1.6 1007 2 1012 2.5 1017 3.15 1022 4 1024 5 1013 6.3 974 8 891 10 776 12.5 647 16 512 "
          "20 409 25 325 31.5 256 40 199 50 156 63 118 80 84.4",
    "We": "0.1 62.5 0.125 97.5 0.16 159 0.2 245 0.25 368 0.315 536 0.4 723 0.5 862 0.63 939 0.8 941 1 880 "
          "1.25 772 1.6 632 2 512 2.5 409 3.15 323 4 253 5 202 6.3 160 8 125 10 100 12.5 80.1 16 62.5 20 50.0 "
          "25 39.9 31.5 31.6 40 24.7 50 19.4 63 14.8 80 10.5",
    "Wj": "0.1 31.0 0.125 48.3 0.16 78.5 0.2 120 0.25 181 0.315 262 0.4 351 0.5 417 0.63 458 0.8 478 1 484 "
          "1.25 485 1.6 483 2 482 2.5 489 3.15 524 4 528 5 793 6.3 946 8 1017 10 1030 12.5 1026 16 1018 "
          "20 1012 25 1007 31.5 1001 40 991 50 972 63 931 80 843",
}
TRANSCRIPTION_SLIPS = {("Wd", 10.0), ("Wj", 4.0)}


@pytest.mark.parametrize("weighting", sorted(TABLE_34))
def test_annex_a_weighting_vs_iso2631_tables_3_and_4(weighting):
    """|H| of the Annex A formulas at the nominal frequencies vs the tabulated factors; tolerance
    one unit of the last printed digit. Measured worst (in those units): Wk 0.70 (16 Hz: 768.70 vs
    768), Wd 0.42, Wf 0.48, Wc 0.47, We 0.47, Wj 0.50."""
    items = TABLE_34[weighting].split()
    worst = 0.0
    for fs_, vs in zip(items[::2], items[1::2]):
        f, v = float(fs_), float(vs)
        unit = 10.0 ** -(len(vs.split(".")[1]) if "." in vs else 0)
        dev = abs(1000.0 * abs(complex(weighting_response(f, weighting))) - v) / unit
        if (weighting, f) in TRANSCRIPTION_SLIPS:
            assert dev > 10, f"{weighting} {f} Hz is expected to be a slip of the transcription"
            continue
        worst = max(worst, dev)
        assert dev <= 1.0, f"{weighting} {f} Hz: formula {1000 * abs(weighting_response(f, weighting)):.4f}, table {vs}"
    print(f"{weighting}: worst deviation {worst:.2f} units of the last digit")


# (3) r.m.s., running r.m.s. / MTVV, VDV, crest factor and a_v vs closed forms ---------------------
def test_rms_vdv_mtvv_crest_of_known_signals():
    """Sine over whole periods: rms = A/sqrt2, VDV = A (3T/8)^(1/4), crest sqrt2, MTVV = A/sqrt2
    (trapezoidal rule exact for trigonometric polynomials: 1e-12). Ramp a = c t on [0, T]:
    rms = cT/sqrt3, VDV = c T^(5/4) / 5^(1/4), last running rms = c sqrt((T^3-(T-1)^3)/3)
    (trapezoidal error O(dt^2): 1e-6). Sine burst of 3 s in 6 s: MTVV = A/sqrt2, rms = A/2."""
    dt, A, f, T = 1e-3, 2.0, 2.0, 4.0
    t = np.arange(0.0, T + 0.5 * dt, dt)
    a = A * np.sin(2 * np.pi * f * t)
    assert weighted_rms(a, dt) == pytest.approx(A / math.sqrt(2), rel=1e-12)
    assert vdv(a, dt) == pytest.approx(A * (3 * T / 8) ** 0.25, rel=1e-12)
    assert crest_factor(a, dt) == pytest.approx(math.sqrt(2), rel=1e-12)
    t0, r = running_rms(a, dt, window=1.0)
    assert t0[0] == pytest.approx(1.0) and t0[-1] == pytest.approx(T)
    np.testing.assert_allclose(r, A / math.sqrt(2), rtol=1e-12)
    c = 0.7
    ramp = c * t
    assert weighted_rms(ramp, dt) == pytest.approx(c * T / math.sqrt(3), rel=1e-6)
    assert vdv(ramp, dt) == pytest.approx(c * T ** 1.25 / 5 ** 0.25, rel=1e-6)
    assert running_rms(ramp, dt)[1][-1] == pytest.approx(c * math.sqrt((T ** 3 - (T - 1) ** 3) / 3), rel=1e-6)
    assert mtvv(ramp, dt) == pytest.approx(c * math.sqrt((T ** 3 - (T - 1) ** 3) / 3), rel=1e-6)
    tb = np.arange(0.0, 6.0 + 0.5 * dt, dt)
    burst = np.where((tb >= 1.0) & (tb <= 4.0), A * np.sin(2 * np.pi * f * (tb - 1.0)), 0.0)
    assert mtvv(burst, dt) == pytest.approx(A / math.sqrt(2), rel=1e-9)
    assert weighted_rms(burst, dt) == pytest.approx(A / 2, rel=1e-9)


def body_results(fx, fy, fz, amp=(0.3, 0.5, 0.2), duration=20.0, dt=2e-3, name="car"):
    t = np.arange(0.0, duration + 0.5 * dt, dt)
    ch = {f"vehicle/{name}/body/a{ax}": A * np.sin(2 * np.pi * f * t) for ax, f, A in zip("xyz", (fx, fy, fz), amp)}
    return Results(time=t, channels=ch)


def test_point_vibration_total_value_of_three_sines():
    """a_v = sqrt((1.4 |Wd(fx)| Ax)^2 + (|Wk(fy)| Ay)^2 + (1.4 |Wd(fz)| Az)^2) / sqrt2 over the
    steady part (after 10 s); measured deviation < 1e-5, tolerance 1e-4."""
    fx, fy, fz = 1.0, 5.0, 2.0
    Ax, Ay, Az = 0.3, 0.5, 0.2
    res = body_results(fx, fy, fz)
    rep = comfort(res, vehicle="car", t_start=10.0)
    ref = {"x": 1.4 * abs(weighting_response(fx, "Wd")) * Ax, "y": abs(weighting_response(fy, "Wk")) * Ay,
           "z": 1.4 * abs(weighting_response(fz, "Wd")) * Az}
    for ax in "xyz":
        c = rep.axis(ax)
        assert c.rms * c.k == pytest.approx(ref[ax] / math.sqrt(2), rel=1e-4), ax
        assert c.crest_factor == pytest.approx(math.sqrt(2), rel=1e-3), ax
    assert rep.a_v == pytest.approx(math.sqrt(sum(v ** 2 for v in ref.values()) / 2), rel=1e-4)
    assert rep.mtvv_ratio == pytest.approx(1.0, rel=1e-3)
    assert rep.vdv_ratio == pytest.approx((3 / 8) ** 0.25 * math.sqrt(2), rel=1e-3)  # sine: VDV/(aw T^1/4)
    table = comfort_table({"car": rep})
    assert table.loc[0, "a_v"] == rep.a_v and table.loc[0, "rms_y"] == rep.axis("y").rms


# (4) safety metrics on hand-made results ------------------------------------------------------------
DT = 0.01


def handmade_results():
    """A 3D vehicle v3 (axle1L/R, axle2L/R) and a 2D vehicle v2 (axle1, axle2), 0..10 s at 10 ms."""
    t = np.round(np.arange(0.0, 10.0 + 0.5 * DT, DT), 10)
    n = t.size
    ch = {}

    def wheel(base, lift_samples, force):
        lift = np.zeros(n)
        for i, j in lift_samples:
            lift[i:j + 1] = 1.0
        ch[f"{base}/lift_off"] = lift
        ch[f"{base}/contact_force"] = np.where(lift > 0, 0.0, force)

    P3 = 10e3
    wheel("vehicle/v3/axle1L", [(200, 300)], np.full(n, 9.5e3))  # first sample differs from meta: meta wins
    wheel("vehicle/v3/axle2L", [(250, 400), (900, 905)], np.full(n, P3))
    dip = P3 - 6e3 * np.exp(-((t - 5.0) / 0.1) ** 2)  # min 4 kN at t = 5 s: ratio 0.6
    wheel("vehicle/v3/axle1R", [], dip)
    wheel("vehicle/v3/axle2R", [], P3 + 2e3 * np.sin(2 * np.pi * t) ** 2)  # only loaded: ratio 0
    ch["vehicle/v3/axle1L/lateral_slip"] = np.clip(0.02 * (t - 2.0), 0.0, 0.12)
    ch["vehicle/v3/axle2R/lateral_slip"] = -0.05 * np.clip(t - 8.0, 0.0, None)  # -0.1 at the end
    ch["vehicle/v3/body/uz"] = 0.01 + 0.05 * np.sin(2 * np.pi * 0.25 * t)  # |uz - uz0| max 0.05
    ch["vehicle/v3/body/roll"] = 0.3 * np.sin(2 * np.pi * 0.125 * t)  # max 0.3 rad at t = 2 s
    wheel("vehicle/v2/axle1", [(100, 149)], np.full(n, 20e3))
    wheel("vehicle/v2/axle2", [(120, 180), (990, 1000)], np.full(n, 30e3))
    meta = {"static_wheel_loads": {"v3": {w: P3 for w in ("axle1L", "axle1R", "axle2L", "axle2R")}},
            "vehicles": {"v3": {"track_width": 2.0, "cog_height": 4.0}}}
    return Results(time=t, channels=ch, meta=meta)


def test_safety_metrics_of_handmade_results():
    """Each airborne sample owns DT (half to each neighbour, half at the record ends), so a run of
    m samples lasts m DT inside the record; expected values are written out by hand (1e-9 s)."""
    res = handmade_results()
    s = vehicle_safety(res)
    v3, v2 = s["v3"], s["v2"]
    assert v3.dimension == 3 and v3.wheels == ("axle1L", "axle1R", "axle2L", "axle2R")
    # "vehicle" (all wheels, the planar line; issue 12: same name for the same concept) and the side lines
    assert v3.lines == {"vehicle": ("axle1L", "axle1R", "axle2L", "axle2R"), "left": ("axle1L", "axle2L"),
                        "right": ("axle1R", "axle2R")}
    assert v3.static_load_source == "meta" and v3.static_load["axle1L"] == 10e3
    assert v3.liftoff_duration["axle1L"] == pytest.approx(101 * DT, abs=1e-9)
    assert v3.liftoff_duration["axle2L"] == pytest.approx((151 + 6) * DT, abs=1e-9)
    assert v3.liftoff_events == {"axle1L": 1, "axle1R": 0, "axle2L": 2, "axle2R": 0}
    assert v3.line_liftoff_duration == pytest.approx({"vehicle": 0.0, "left": 51 * DT, "right": 0.0}, abs=1e-9)
    assert v3.line_longest_liftoff["left"] == pytest.approx(0.51, abs=1e-9)
    assert v3.unloading_ratio["axle1L"] == 1.0 and v3.unloading_ratio["axle2L"] == 1.0
    assert v3.unloading_ratio["axle1R"] == pytest.approx(0.6, abs=1e-12)
    assert v3.unloading_ratio["axle2R"] == pytest.approx(0.0, abs=1e-12)
    assert v3.max_unloading_ratio == 1.0 and v3.max_unloading_wheel == "axle1L"
    assert v3.time_of_max_unloading == pytest.approx(2.0)
    assert v3.max_lateral_slip == pytest.approx(0.12, abs=1e-12)
    assert v3.max_lateral_displacement == pytest.approx(0.05, abs=1e-12)
    assert v3.max_roll == pytest.approx(0.3, abs=1e-12)
    assert v3.tip_over_angle == pytest.approx(math.atan(2.0 / 8.0))  # from meta['vehicles']
    assert v3.overturn_by_liftoff is True and v3.overturn_by_roll is True and v3.overturned is True
    # the 0.51 s left-line interval against thresholds on either side; the roll criterion against h
    s2 = vehicle_safety(res, vehicles=["v3"], liftoff_threshold=0.52, cog_height=1.5, criterion="all")["v3"]
    assert s2.tip_over_angle == pytest.approx(math.atan(2.0 / 3.0))
    assert s2.overturn_by_liftoff is False and s2.overturn_by_roll is False and s2.overturned is False
    s3 = vehicle_safety(res, vehicles="v3", cog_height={"v3": 1.5}, criterion="all")["v3"]
    assert s3.overturn_by_liftoff is True and s3.overturn_by_roll is False and s3.overturned is False
    assert vehicle_safety(res, vehicles="v3", cog_height=1.5)["v3"].overturned is True  # 'any'
    # 2D vehicle: per axle and whole vehicle; static loads from the first sample; no roll in 2D
    assert v2.dimension == 2 and v2.lines == {"vehicle": ("axle1", "axle2")}
    assert v2.static_load_source == "first_sample" and v2.static_load == {"axle1": 20e3, "axle2": 30e3}
    assert v2.liftoff_duration["axle1"] == pytest.approx(50 * DT, abs=1e-9)
    assert v2.liftoff_duration["axle2"] == pytest.approx(61 * DT + 10.5 * DT, abs=1e-9)  # last run ends the record
    assert v2.line_liftoff_duration["vehicle"] == pytest.approx(30 * DT, abs=1e-9)
    assert v2.max_roll is None and v2.overturned is None and v2.overturn_by_liftoff is None
    assert v2.max_lateral_slip is None and v2.max_lateral_displacement is None
    # evaluation window: only the second airborne run of v2/axle2 and of v3/axle2L remains
    w = vehicle_safety(res, t_start=8.0)
    assert w["v2"].liftoff_duration["axle2"] == pytest.approx(10.5 * DT, abs=1e-9)
    assert w["v3"].liftoff_duration["axle2L"] == pytest.approx(6 * DT, abs=1e-9)
    assert w["v3"].unloading_ratio["axle1R"] == pytest.approx(0.0, abs=1e-9)
    # tables and the study summary
    tab = safety_table(s)
    assert list(tab["vehicle"]) == ["v2", "v3"]
    assert tab.set_index("vehicle").loc["v3", "liftoff_left"] == pytest.approx(0.51)
    wheels = safety_table(s, per_wheel=True)
    assert len(wheels) == 6 and set(wheels.columns) >= {"wheel", "unloading_ratio", "liftoff_duration"}
    summ = safety_summary(s)
    assert summ["max_unloading_ratio"] == 1.0 and summ["overturned"] == 1.0 and summ["n_overturned"] == 1.0
    assert summ["max_line_liftoff"] == pytest.approx(0.51) and summ["max_roll"] == pytest.approx(0.3)


def test_airborne_intervals_equal_trapezoid_on_a_nonuniform_grid():
    """Mid-point ownership = trapezoidal integral of the 0/1 flag, also on an irregular grid (1e-12)."""
    rng = np.random.default_rng(3)
    t = np.cumsum(rng.uniform(0.5e-3, 2e-3, 2000))
    flag = (rng.uniform(size=t.size) < 0.3).astype(float)
    flag[:7] = 1.0
    flag[-4:] = 1.0
    iv = airborne_intervals(t, flag)
    assert iv[0][0] == t[0] and iv[-1][1] == t[-1]
    assert sum(b - a for a, b in iv) == pytest.approx(np.trapezoid(flag, t), abs=1e-12)


# (5) a real 2D simulation --------------------------------------------------------------------------
@pytest.fixture(scope="module")
def shaken_half_car():
    # light, stiffly sprung half car on a 25 m span under 0.4 g vertical shaking at 4 Hz: both axles
    # fly repeatedly (the 100 kg sprung mass of test_liftoff_and_road does at 0.3 g)
    car = vx.half_car(name="hc", body_mass=200.0, pitch_inertia=60.0, a_front=0.6, a_rear=0.6,
                      k_suspension=(1e5, 1e5), c_suspension=(300.0, 300.0), unsprung_mass=(15.0, 15.0),
                      k_tyre=(4e5, 4e5), c_tyre=(100.0, 100.0))
    deck = vx.DeckSpec(spans=(L,), EI=EI, EA=EA, mass_per_length=M, elements_per_span=20, damping_ratio=0.02)
    sc = vx.Scenario(deck=deck, vehicles=(vx.VehiclePlacement(vehicle=car, position=L / 2),), duration=2.0, dt=1e-3,
                     ground_displacement=(None, ramped_sine_displacement(0.4 * G, 4.0, 0.5)))
    return vx.simulate(sc)


def test_safety_of_a_simulated_liftoff(shaken_half_car):
    """Lift-off duration = trapezoidal integral of the engine's lift_off channel (1e-12 s) and
    = airborne samples x dt within one dt; the unloading ratio is exactly 1 (zero contact force)
    and is first reached at an airborne sample; the whole-vehicle line only counts simultaneous flight."""
    res = shaken_half_car
    t = res.time
    s = vehicle_safety(res)["hc"]
    assert s.dimension == 2 and s.static_load_source == "first_sample"
    both = np.ones(t.size, dtype=bool)
    for w in ("axle1", "axle2"):
        lift = res[f"vehicle/hc/{w}/lift_off"]
        both &= lift > 0.5
        assert s.static_load[w] == pytest.approx(res[f"vehicle/hc/{w}/contact_force"][0])
        assert s.liftoff_duration[w] > 0.3, "the half car must really fly"
        assert s.liftoff_duration[w] == pytest.approx(np.trapezoid(lift, t), abs=1e-12)
        assert abs(s.liftoff_duration[w] - np.count_nonzero(lift > 0.5) * 1e-3) <= 1e-3
        assert s.liftoff_events[w] >= 2
        assert s.unloading_ratio[w] == 1.0
    i = int(np.argmin(np.abs(t - s.time_of_max_unloading)))
    assert res[f"vehicle/hc/{s.max_unloading_wheel}/lift_off"][i] == 1.0
    assert s.line_liftoff_duration["vehicle"] == pytest.approx(np.trapezoid(both.astype(float), t), abs=1e-12)
    assert 0 < s.line_liftoff_duration["vehicle"] <= min(s.liftoff_duration.values())
    print(f"half car: lift-off {s.liftoff_duration}, both axles {s.line_liftoff_duration['vehicle']:.4f} s")


def test_comfort_of_a_simulated_vehicle_vs_lsim(shaken_half_car):
    """Weighted r.m.s. of the simulated body accelerations vs scipy.signal.lsim of the analogue
    weighting (exact for a piecewise-linear input, an independent discretisation); tolerance 1 %,
    measured < 0.1 % (the body response lies well below fs/14 = 70 Hz)."""
    res = shaken_half_car
    rep = comfort(res, vehicle="hc")
    assert [c.axis for c in rep.axes] == ["x", "y"]  # 2D: no transverse channel
    t = res.time - res.time[0]
    for c in rep.axes:
        b, a = np.array([1.0]), np.array([1.0])
        for bs, as_, _ in analog_sections(c.weighting):
            b, a = np.polymul(b, bs), np.polymul(a, as_)
        _, y, _ = ssig.lsim((b, a), res[c.channel], t, interp=True)
        ref = math.sqrt(np.trapezoid(y ** 2, t) / t[-1])
        assert c.rms == pytest.approx(ref, rel=1e-2), c.axis
        print(f"{c.axis}: a_w {c.rms:.4f} m/s2 vs lsim {ref:.4f} ({(c.rms / ref - 1) * 100:+.3f} %)")
    assert rep.a_v == pytest.approx(math.sqrt(sum((c.k * c.rms) ** 2 for c in rep.axes)))


# (6) bad input --------------------------------------------------------------------------------------
def _field(exc):
    return exc.value.field, exc.value.value


def test_bad_input_names_field_and_value():
    res = handmade_results()
    with pytest.raises(SpecError) as e:
        vehicle_safety(res, vehicles=["nope"])
    assert _field(e) == ("vehicles", "nope") and "v3" in str(e.value)
    with pytest.raises(SpecError) as e:
        comfort(body_results(1, 1, 1), vehicle="nope")
    assert _field(e) == ("vehicle", "nope")
    broken = Results(time=res.time, channels={k: v for k, v in res.channels.items() if k != "vehicle/v2/axle2/lift_off"})
    with pytest.raises(SpecError) as e:
        vehicle_safety(broken, vehicles="v2")
    assert _field(e) == ("channel", "vehicle/v2/axle2/lift_off")
    two_d = Results(time=np.arange(0, 5, 1e-3), channels={"vehicle/c/body/ax": np.zeros(5000),
                                                          "vehicle/c/body/ay": np.zeros(5000)})
    with pytest.raises(SpecError) as e:
        comfort(two_d, vehicle="c", axes=("y", "z"))
    assert _field(e) == ("channel", "vehicle/c/body/az")
    t = np.arange(0.0, 5.0, 1e-3)
    t[3000:] += 2e-4
    uneven = Results(time=t, channels=dict(two_d.channels))
    with pytest.raises(SpecError) as e:
        comfort(uneven, vehicle="c")
    assert e.value.field == "results.time" and "t = 2.999" in str(e.value)
    zero = Results(time=res.time, channels=dict(res.channels))
    zero.channels["vehicle/v2/axle1/contact_force"] = np.concatenate([[0.0], res["vehicle/v2/axle1/contact_force"][1:]])
    with pytest.raises(SpecError) as e:
        vehicle_safety(zero, vehicles="v2")
    assert _field(e) == ("vehicle/v2/axle1/contact_force[0]", 0.0)
    neg = Results(time=res.time, channels=res.channels,
                  meta={"static_wheel_loads": {"v3": {"axle1L": -1.0, "axle1R": 1.0, "axle2L": 1.0, "axle2R": 1.0}}})
    with pytest.raises(SpecError) as e:
        vehicle_safety(neg, vehicles="v3")
    assert _field(e) == ("meta.static_wheel_loads[v3][axle1L]", -1.0)
    with pytest.raises(SpecError) as e:
        vehicle_safety(res, vehicles="v3", track_width=-2.0)
    assert _field(e) == ("track_width", -2.0)
    with pytest.raises(SpecError) as e:
        vehicle_safety(res, criterion="either")
    assert _field(e) == ("criterion", "either")
    with pytest.raises(SpecError) as e:
        comfort(two_d, vehicle="c", k={"y": -1.0})
    assert _field(e) == ("k[y]", -1.0)
    with pytest.raises(SpecError) as e:
        comfort(two_d, vehicle="c", weightings={"x": "Wq"})
    assert _field(e) == ("weighting", "Wq")
    with pytest.raises(SpecError) as e:
        comfort(two_d, vehicle="c", t_start=4.5)
    assert e.value.field == "t_start/t_end"
    with pytest.raises(SpecError) as e:
        apply_weighting(np.zeros(100), 1e-3, "Wz")
    assert _field(e) == ("weighting", "Wz")
    with pytest.raises(SpecError) as e:
        apply_weighting(np.zeros(100), 1e-3, "Wk", method="iir")
    assert _field(e) == ("method", "iir")
    with pytest.raises(SpecError) as e:
        apply_weighting(np.zeros(100), 1 / 150.0, "Wk", method="bilinear")
    assert e.value.field == "dt" and "100 Hz" in str(e.value)
    with pytest.raises(SpecError) as e:
        running_rms(np.zeros(100), 1e-3, window=1.0)
    assert _field(e) == ("window", 1.0)
