"""Case families of the traffic study v2 (vbi_exudyn.seismic_traffic.families): the 0 % sweep level is
the bridge alone bit for bit, the sweep reaches its mass targets, the design live load against a
hand calculation, the pending moving cases raise naming the rolling tyre model, the density-
matched definitions reuse the parked vehicles, the energy partition against the engine's own
balance. Fast (< 20 s)."""
from __future__ import annotations

import math

import numpy as np
import pytest

import vbi_exudyn as vx
from vbi_exudyn.records import default_record
from vbi_exudyn.seismic_traffic import cases as C
from vbi_exudyn.seismic_traffic import energy as E
from vbi_exudyn.seismic_traffic import families as F

G = 9.80665


def cfg(**kw):
    """The one place the test scenarios are configured (migrates with the one spec, issue 12)."""
    base = dict(elements_per_span=4, duration=1.0, dt=2.0e-3, max_per_lane=2)
    base.update(kw)
    return F.StudyConfig(**base)


@pytest.fixture(scope="module")
def rec():
    return default_record("horizontal").trimmed(3.0, 5.0)


def test_sweep_zero_percent_is_the_bridge_alone_exactly(rec):
    c = cfg(duration=0.4)
    ra = vx.simulate(F.build("bridge_alone", record=rec, cfg=c))
    for case in ("sweep_parked_00pct", "sweep_added_mass_00pct"):
        sc = F.build(case, record=rec, cfg=c)
        assert not sc.vehicles and not sc.point_masses
        r0 = vx.simulate(sc)
        assert sorted(r0.names("*")) == sorted(ra.names("*"))
        for n in ra.names("*"):
            assert np.array_equal(r0[n], ra[n]), n  # bit for bit, not within a tolerance
        assert r0.meta["piers"] == ra.meta["piers"]


def test_sweep_levels_reach_their_mass_targets():
    c = F.StudyConfig(elements_per_span=4)
    dm = F.deck_mass(F.deck(c))
    assert dm == pytest.approx(12000.0 * 90.0, rel=1e-12)  # 12 t/m x 3 x 30 m (reference_bridge.JRA_DECK)
    prev = -1.0
    for f in F.SWEEP_FRACTIONS[1:]:
        st = F.sweep_traffic(f, c, seed=1)
        m = F.traffic_mass(st)
        biggest = max(tv.placement.vehicle.total_mass for tv in st)
        # greedy nearest subset: within half the heaviest vehicle of the target
        assert abs(m - f * dm) <= 0.5 * biggest, (f, m / dm)
        assert m > prev
        prev = m
        pm = C.added_masses(st, F.deck(c))
        # the added-mass variant carries the same total mass as the vehicles (static axle loads / g)
        assert sum(p.mass for p in pm) == pytest.approx(m, rel=1e-9)
    assert F.sweep_traffic(0.0, c) == ()
    with pytest.raises(vx.SpecError, match="sweep.fraction"):
        F.sweep_traffic(0.6, c)
    with pytest.raises(vx.SpecError, match="sweep.fraction"):
        F.sweep_traffic(-0.1, c)


def test_design_live_load_by_hand():
    d = F.design_live_load(90.0, 9.0, span=30.0)
    # JRA B: p2 = 3.5 kN/m2 over 5.5 m + half over 3.5 m, whole 90 m; p1 = 10 kN/m2 (same split) over 10 m
    jra = (3.5 * 5.5 + 1.75 * 3.5) * 90.0 + (10.0 * 5.5 + 5.0 * 3.5) * 10.0
    assert d["jra_b"] == pytest.approx(jra * 1e3 / G, rel=1e-12)
    # LM1: 3 notional lanes of 3 m: 9 x 3 + 2.5 x 3 + 2.5 x 3 kN/m; tandems 600 + 400 + 200 kN
    udl = (27.0 + 7.5 + 7.5) * 90.0
    assert d["en1991_lm1_udl"] == pytest.approx(udl * 1e3 / G, rel=1e-12)
    assert d["en1991_lm1"] == pytest.approx((udl + 1200.0) * 1e3 / G, rel=1e-12)
    assert d["en1998_2_seismic"] == pytest.approx(0.2 * udl * 1e3 / G, rel=1e-12)
    # the top of the sweep is about the JRA B live load of this deck (28.4 % of 1080 t)
    assert d["jra_b"] / 1.08e6 == pytest.approx(0.284, abs=0.001)
    with pytest.raises(vx.SpecError, match="carriageway_width"):
        F.design_live_load(90.0, 0.0)


@pytest.mark.parametrize("case", ["congested", "free_flow", "braking"])
def test_moving_cases_raise_naming_the_rolling_tyre_model(case, rec):
    with pytest.raises(F.PendingModelError, match="rolling tyre model of issue 13") as ei:
        F.build(case, record=rec, cfg=cfg())
    assert isinstance(ei.value, vx.SpecError) and isinstance(ei.value, NotImplementedError)
    assert f"case={case!r}" in str(ei.value) and "moving_held" in str(ei.value)
    # the definition is ready: the parked vehicles at the parked positions, a speed per lane in the band
    c = cfg()
    parked = F.case_traffic("parked", c, seed=2)
    veh, d = F.density_matched_traffic(case, c, seed=2, record=rec)
    assert [tv.name for tv in veh] == [tv.name for tv in parked]
    assert [tv.placement.position for tv in veh] == [tv.placement.position for tv in parked]
    lo, hi = F.SPEED_BANDS[case]
    assert set(d.speeds) == {tv.lane.name for tv in parked}
    assert all(lo / 3.6 <= v <= hi / 3.6 for v in d.speeds.values())
    if case == "braking":
        a2 = rec.acc ** 2  # 5 % Arias time by hand (trapezoid), + the 1.5 s reaction time
        h = np.concatenate([[0.0], np.cumsum(0.5 * (a2[1:] + a2[:-1]))])
        t5 = float(np.interp(0.05, h / h[-1], rec.time))
        assert d.brake_time == pytest.approx(t5 + 1.5, abs=rec.dt)
    else:
        assert d.brake_time is None


def test_family_names_and_bad_input():
    assert F.family_of("sweep_parked_20pct") == (F.FAMILIES["sweep_parked"], 0.2)
    assert F.family_of("moving_held")[0].sensitivity
    assert "moving" not in F.FAMILIES  # the held-spring case has only its sensitivity name
    for bad in ("moving", "sweep_parked", "sweep_parked_xpct", "nope"):
        with pytest.raises(vx.SpecError, match=f"case={bad!r}"):
            F.family_of(bad)
    with pytest.raises(vx.SpecError, match="config.layout"):
        F.StudyConfig(layout="jra_nope")
    with pytest.raises(vx.SpecError, match="config.lanes"):
        F.StudyConfig(lanes=3)
    assert set(F.RUNNABLE) == {"bridge_alone", "added_mass", "parked", "sweep_parked", "sweep_added_mass", "moving_held"}
    # the designed viaduct with its 2 % Rayleigh damping is the v2 default
    sc = F.build("bridge_alone", record=None, cfg=cfg())
    assert sc.deck.name == "viaduct_jra_fixed_movable" and sc.damping.ratio == 0.02 and sc.outputs.energy


def test_vertical_cut_to_the_horizontal_window(rec):
    v = default_record("vertical")
    h0 = default_record("horizontal")
    h, vv = F.prepare_pair(h0, v, 4.0)
    assert h.npts == vv.npts and h.dt == vv.dt
    start = C.record_window(h0, 4.0)
    i0 = int(round(start / h0.dt))
    n = vv.npts - 2  # the window ends with 2 dt of zero padding
    assert np.array_equal(vv.acc[:n], v.acc[i0:i0 + n])  # the same window, sample by sample
    assert np.array_equal(h.acc, C.prepare_record(h0, 4.0).acc[:h.npts])
    sc = F.build("bridge_alone", record=h0, vertical=v, cfg=cfg(duration=4.0))
    assert sc.excitation.groups["default"].vertical is not None
    sc = F.build("bridge_alone", record=h0, vertical=v, cfg=cfg(duration=4.0, vertical=False))
    assert sc.excitation.groups["default"].vertical is None


def test_energy_partition_against_the_engine_balance(rec):
    res = vx.simulate(F.build("parked", record=rec, cfg=cfg()))
    p = E.partition(res)
    e = res.meta["energy"]
    total = sum(p[f"energy_{k}"] for k in E.TERMS)
    assert total == pytest.approx(p["energy_input"], rel=1e-12)  # the partition is complete
    assert p["energy_input"] == pytest.approx(e["input"], rel=1e-12)
    assert p["energy_closure"] == pytest.approx(e["max_error_over_max_input"], rel=1e-9)
    assert p["energy_closure"] <= E.CLOSURE_TOL
    # hysteretic hinge dissipation <= the hinges' total work; tyre sliding <= the tyres' term
    assert 0.0 <= p["energy_hinges_dissipated"] <= p["energy_hinges"] * (1 + 1e-9)
    assert 0.0 <= p["energy_tyres_sliding"] <= p["energy_tyres"] * (1 + 1e-9) + 1e-6
    assert math.isclose(sum(p[f"energy_{k}_share"] for k in E.TERMS), 1.0, rel_tol=1e-12)
    res.meta.pop("energy")
    assert E.partition(res) == {}


def test_held_longitudinal_frequencies_by_hand():
    """The held trucks' longitudinal mode (1e6 N/m per axle, library data) sits at ~1.9 Hz, next to
    the sliding T1 = 0.546 s (1.83 Hz): the tuned-mass-damper effect the report names."""
    c = F.StudyConfig(elements_per_span=4)
    st = F.sweep_traffic(0.3, c)
    f = F.held_longitudinal_frequencies(st)
    assert f["two_axle_truck"] == pytest.approx(math.sqrt(2 * 1.0e6 / 13600.0) / (2 * math.pi), rel=1e-12)
    assert f["dump_truck"] == pytest.approx(math.sqrt(3 * 1.0e6 / 20000.0) / (2 * math.pi), rel=1e-12)
    assert f["passenger_car"] == pytest.approx(math.sqrt(2 * 5.0e5 / 1611.0) / (2 * math.pi), rel=1e-12)
    assert abs(f["dump_truck"] * 0.546 - 1.0) < 0.08  # within 8 % of the bridge's sliding frequency


def test_ida_capacities_and_fragility_by_hand():
    """IDA rows by hand: capacity = first level reaching the state, censored at the top level
    otherwise; without censoring the fitted fragility is Baker's (2015) eqs. 4-5 (mean and std of
    ln IM), computed here with numpy."""
    from vbi_exudyn.seismic_traffic import intensity as I

    states = {"r1": ["elastic", "yielded", "yielded", "beyond_allowable"],
              "r2": ["elastic", "elastic", "yielded", "yielded"],
              "r3": ["yielded", "yielded", "beyond_allowable", "beyond_ultimate"],
              "r4": ["elastic", "elastic", "elastic", "yielded"]}
    sa = {"r1": 0.8, "r2": 1.1, "r3": 0.6, "r4": 1.4}
    levels = (0.25, 0.5, 1.0, 2.0)
    rows = [{"family": "parked", "record": f"{r}@x{lv:g}", "motion": r, "sa_t1_g": sa[r] * lv, "damage_state_P1": ds}
            for r, dss in states.items() for lv, ds in zip(levels, dss)]
    cap, cen = I.ida_capacities(rows, "parked", "P1", "yielded")
    assert cap.tolist() == pytest.approx([0.8 * 0.5, 1.1 * 1.0, 0.6 * 0.25, 1.4 * 2.0]) and not cen.any()
    cap, cen = I.ida_capacities(rows, "parked", "P1", "beyond_allowable")
    assert cen.tolist() == [False, True, False, True]
    assert cap.tolist() == pytest.approx([0.8 * 2.0, 1.1 * 2.0, 0.6 * 1.0, 1.4 * 2.0])
    fr = {(r["state"]): r for r in I.fragilities(rows, ["parked"], ["P1"])}
    ln = np.log([0.4, 1.1, 0.15, 2.8])
    assert fr["yielded"]["median_g"] == pytest.approx(math.exp(ln.mean()), rel=1e-6)
    assert fr["yielded"]["beta"] == pytest.approx(ln.std(ddof=0), rel=1e-4)
    assert fr["beyond_allowable"]["n_censored"] == 2 and fr["beyond_ultimate"]["n_censored"] == 3
    with pytest.raises(vx.SpecError, match="damage_state"):
        I.damage_rank("collapsed")


def test_recorded_vertical_of_p695_far_field_9(shared_records, monkeypatch):
    """Extra check on ../shared/records: FEMA far-field #9 (Kocaeli, Duzce) gets the station's recorded
    vertical, horizontal and vertical from the same files and scaled by the record's one factor."""
    from vbi_exudyn.records.locate import ENV_VAR
    from vbi_exudyn.records.vertical import three_component_set
    from vbi_exudyn.seismic_traffic import intensity as I

    monkeypatch.setenv(ENV_VAR, str(shared_records))
    recs = {r.name: r for r in I.suite("p695_far_field", limit=18)}
    a, b = recs["ff09a"], recs["ff09b"]
    assert a.vertical is not None and a.vertical_source.startswith("recorded (kocaeli1999_Duzce")
    assert b.vertical is None and recs["ff01a"].vertical is None
    tc = three_component_set("kocaeli1999_Duzce", shared_records)
    assert np.array_equal(a.vertical.acc, tc.v.scaled(a.factor).acc)
    h = min((tc.h1, tc.h2), key=lambda c: abs(math.log(c.pga * a.factor / a.horizontal.pga)))
    assert np.array_equal(a.horizontal.acc, h.scaled(a.factor).acc)
    sc = F.build("bridge_alone", record=a.horizontal, vertical=a.vertical, cfg=cfg(duration=2.0))
    g = sc.excitation.groups["default"]
    assert g.vertical is not None and g.vertical.npts == g.longitudinal.npts
