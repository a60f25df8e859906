"""Validity flags (issue 14 item 4, issue 15 item 2): states beyond the model's range are listed in
``Results.meta["validity"]``; the run stays complete but ``meta["valid"]`` is False.

References: hand-built meta dicts and channels with known exceedances (each limit crossed at a
known sample), a real PGA x100 run of the quick reference viaduct (the issue's case: unseating and
a drift far beyond 10 % of the pier height) and a normal run (no entry).
"""
import importlib.util
from pathlib import Path

import numpy as np
import pytest

import vbi_exudyn as vx
from vbi_exudyn.errors import allow_implausible
from vbi_exudyn.results import Results
from vbi_exudyn.validity import ABSURD_DRIFT, TYRE_COMPRESSION_LIMIT, attach, format_validity, validity_entries

KEYS = {"kind", "where", "time", "value", "limit", "message"}
ROOT = Path(__file__).resolve().parents[1]


def _viaduct():
    spec = importlib.util.spec_from_file_location("reference_viaduct", ROOT / "models" / "reference_viaduct.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _res(channels, meta=None, n=11):
    t = np.linspace(0.0, 1.0, n)
    return Results(time=t, channels=channels, units={k: "" for k in channels}, meta=dict(meta or {}))


def test_capacities_from_meta_are_read_and_absence_is_tolerated():
    meta = {"piers": {"P1": {"drift_max": 0.061, "drift_ultimate": 0.045, "damage_state": "beyond ultimate",
                             "time_beyond_ultimate": 3.2},
                      "P2": {"drift_max": 0.01, "drift_ultimate": 0.045, "damage_state": "yielded"},
                      "P3": {"damage_state": "beyond_ultimate"}},
            "bearings": {"B1": {"shear_strain_max": 3.1, "shear_strain_capacity": 2.5, "time_capacity_exceeded": 4.0},
                         "B2": {"shear_strain_max": 1.0, "shear_strain_capacity": 2.5},
                         "B3": {"shear_strain_max": 1.0}}}  # no capacity: nothing to check
    e = validity_entries(np.linspace(0, 1, 3), {}, meta)
    assert all(set(x) == KEYS for x in e)
    got = {(x["kind"], x["where"]): x for x in e}
    assert set(got) == {("pier_beyond_ultimate", "pier/P1"), ("pier_beyond_ultimate", "pier/P3"),
                        ("bearing_strain", "bearing/B1")}
    p1 = got[("pier_beyond_ultimate", "pier/P1")]
    assert (p1["time"], p1["value"], p1["limit"]) == (3.2, 0.061, 0.045)
    b1 = got[("bearing_strain", "bearing/B1")]
    assert (b1["time"], b1["value"], b1["limit"]) == (4.0, 3.1, 2.5) and "310 %" in b1["message"]
    assert validity_entries(np.zeros(1), {}, {}) == []  # nothing known: nothing flagged
    assert validity_entries(np.zeros(1), {}, {"piers": {"P1": None}, "bearings": "x"}) == []


def test_unseating_absurd_drift_tyre_and_nonfinite_channels():
    t = np.linspace(0.0, 1.0, 11)
    ux = np.where(t >= 0.5, 0.7, 0.1)           # passes the 0.6 m seat at t = 0.5
    drift = np.where(t >= 0.3, 1.2, 0.2)        # 12 % of a 10 m pier from t = 0.3
    f = np.full(11, 50e3)
    f[7] = 50e3 * (TYRE_COMPRESSION_LIMIT + 0.5)  # 3.5 x static at t = 0.7
    g = np.full(11, 50e3)
    g[8] = 50e3 * (TYRE_COMPRESSION_LIMIT - 0.1)  # 2.9 x: within range
    bad = np.zeros(11)
    bad[9:] = np.nan
    ch = {"bearing/A1/ux_rel": ux, "bearing/A1/unseated": (ux > 0.6).astype(float), "pier/P1/top/ux_rel": drift,
          "pier/P2/top/ux_rel": 0.5 * drift, "vehicle/t/axle1/contact_force": f, "vehicle/t/axle2/contact_force": g,
          "deck/x=45/ay": bad}
    res = _res(ch, {"unseated_bearings": ["A1"]})
    e = attach(res, pier_heights={"P1": 10.0, "P2": 10.0}, seat_lengths={"A1": 0.6})
    got = {(x["kind"], x["where"]): x for x in e}
    assert set(got) == {("unseated", "bearing/A1"), ("pier_drift_absurd", "pier/P1"),
                        ("tyre_penetration", "vehicle/t/axle1"), ("non_finite", "deck/x=45/ay")}
    u = got[("unseated", "bearing/A1")]
    assert u["time"] == pytest.approx(0.5) and u["value"] == pytest.approx(0.7) and u["limit"] == 0.6
    d = got[("pier_drift_absurd", "pier/P1")]
    assert d["time"] == pytest.approx(0.3) and d["value"] == pytest.approx(0.12) and d["limit"] == ABSURD_DRIFT
    ty = got[("tyre_penetration", "vehicle/t/axle1")]
    assert ty["time"] == pytest.approx(0.7) and ty["value"] == pytest.approx(3.5)
    assert got[("non_finite", "deck/x=45/ay")]["time"] == pytest.approx(0.9)
    assert res.meta["valid"] is False and res.complete  # flagged, still complete
    lines = format_validity(res)
    assert lines[0].startswith("INVALID RESULT: 4") and len(lines) == 5
    # the limits travel with the result: a saved result can be re-checked from its meta alone
    assert validity_entries(res.time, res.channels, res.meta) == e


def test_pga_x100_on_the_quick_reference_viaduct_is_flagged():
    # issue 15: "PGA x100 finishes complete with 9.6 m of drift on a 10 m pier". Now the first
    # bearing that passes its seat stops the run (issue 14 item 3): partial results, flagged invalid.
    rv = _viaduct()
    p = dict(rv.PARAMETERS)
    p.update(rv.QUICK, duration=1.0, pga_scale=100.0)
    with allow_implausible():  # PGA 62 g: refused as implausible input unless asked for
        res = vx.simulate(rv.build(**p))
    assert not res.complete and res.meta["stopped"] == "unseated"
    assert res.meta["valid"] is False
    un = [e for e in res.meta["validity"] if e["kind"] == "unseated"]
    assert un, res.meta["validity"]
    first = min(un, key=lambda e: e["time"])
    name = first["where"].split("/", 1)[1]
    assert first["time"] == pytest.approx(res.time[np.argmax(res[f"bearing/{name}/unseated"] > 0.5)])
    assert first["time"] == pytest.approx(res.meta["stopped_time"], abs=2 * (res.time[1] - res.time[0]))
    assert abs(res[f"bearing/{name}/ux_rel"]).max() > first["limit"]
    assert "stopped" in first["message"]
    assert format_validity(res)[0].startswith("INVALID RESULT")


def test_absurd_drift_is_flagged_without_capacities():
    # the same shaking with seats far beyond reach: the piers drift into the collapse range
    # (> 10 % of their height) and the run is flagged, not reported as a plain result
    import dataclasses
    rv = _viaduct()
    p = dict(rv.PARAMETERS)
    p.update(rv.QUICK, duration=1.0, pga_scale=100.0)
    with allow_implausible():
        sc = rv.build(**p)
        sups = tuple(dataclasses.replace(s, seat_length=None) for s in sc.deck.supports)
        sc = dataclasses.replace(sc, deck=dataclasses.replace(sc.deck, supports=sups))
        res = vx.simulate(sc)
    assert res.meta["valid"] is False
    d = [e for e in res.meta["validity"] if e["kind"] == "pier_drift_absurd"]
    assert d, res.meta["validity"]
    e = d[0]
    pier = e["where"].split("/", 1)[1]
    H = next(s.pier.height for s in sc.deck.supports if s.pier is not None and s.pier.name == pier)
    drift = np.abs(res[f"pier/{pier}/top/ux_rel"]) / H
    assert e["value"] == pytest.approx(drift.max())  # the channel, as recorded
    assert e["time"] == pytest.approx(res.time[np.argmax(drift > ABSURD_DRIFT)])


def test_normal_runs_have_no_entries():
    rv = _viaduct()
    p = dict(rv.PARAMETERS)
    p.update(rv.QUICK)
    res = vx.simulate(rv.build(**p))
    assert res.meta["validity"] == [] and res.meta["valid"] is True
    assert format_validity(res) == []
    car = vx.sprung_mass(name="car", mass=5750.0, k=1.595e6)
    deck = vx.DeckSpec(spans=(25.0,), EI=8.32e9, EA=5.74e9, mass_per_length=2303.0, elements_per_span=10)
    res = vx.simulate(vx.Scenario(deck=deck, duration=0.9, dt=1e-3, vehicles=(
        vx.VehiclePlacement(vehicle=car, entry_time=0.0, speed=vx.SpeedProfile.constant(27.8)),)))
    assert res.meta["validity"] == [] and res.meta["valid"] is True


def test_3d_run_carries_validity():
    deck = vx.DeckSpec(space="spatial", spans=(20.0,), EI=1e10, EI_lateral=3e10, GJ=2e9, EA=1e10, mass_per_length=8000.0,
                         torsional_inertia=5e4, width=8.0, elements_per_span=4)
    res = vx.simulate(vx.Scenario(deck=deck, duration=0.02, dt=1e-3))
    assert res.meta["validity"] == [] and res.meta["valid"] is True
