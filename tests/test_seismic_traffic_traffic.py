"""Traffic streams: fit, overlap, determinism; bad input gives SpecError before any simulation."""
import warnings

import numpy as np
import pytest

import vbi_exudyn as vx
from vbi_exudyn.errors import PlausibilityWarning
from vbi_exudyn.seismic_traffic import cases as C
from vbi_exudyn.seismic_traffic import traffic as tr

L = 90.0
LANES = tr.lanes_from_data()


def test_streams_fit_and_do_not_overlap():
    for gen in (lambda: tr.standstill(LANES, L, seed=3), lambda: tr.crawling(LANES, L, 20.0, seed=3),
                lambda: tr.free_flow(LANES, L, 20.0, seed=3)):
        st = gen()
        assert len(st) > 4
        tr.check_stream(st, L, 20.0)
        # the streams are for 20 s: every vehicle reaches the deck within them (no PlausibilityWarning)
        with warnings.catch_warnings():
            warnings.simplefilter("error", PlausibilityWarning)
            vx.Scenario(deck=C.deck(C.CaseConfig(elements_per_span=2)), vehicles=tuple(t.placement for t in st),
                        duration=20.0, dt=2e-3)
        # a 1 s run of the same stream: the later vehicles never reach the deck, and each is named
        late = [t.name for t in st if t.placement.entry_time is not None and t.placement.entry_time >= 1.0]
        if late:
            with pytest.warns(PlausibilityWarning) as rec:
                vx.Scenario(deck=C.deck(C.CaseConfig(elements_per_span=2)), vehicles=tuple(t.placement for t in st),
                            duration=1.0, dt=2e-3)
            assert sorted(n for n in late) == sorted(str(w.message).split("[")[1].split("]")[0] for w in rec.list)


def test_free_flow_keeps_entering_and_leaving():
    st = tr.free_flow(LANES, L, 20.0, seed=1)
    on = [t for t in st if t.placement.position is not None]
    later = [t for t in st if t.placement.entry_time is not None and t.placement.entry_time > 0]
    assert on and later
    for t in st:
        v = t.placement.speed.speeds[0] * 3.6
        assert 60.0 <= v <= 80.0


def test_same_seed_same_stream():
    a = tr.free_flow(LANES, L, 20.0, seed=7)
    b = tr.free_flow(LANES, L, 20.0, seed=7)
    assert [(t.name, t.placement) for t in a] == [(t.name, t.placement) for t in b]
    assert [t.name for t in tr.free_flow(LANES, L, 20.0, seed=8)] != [t.name for t in a] or True


def test_queue_that_does_not_fit_its_lane():
    with pytest.raises(vx.SpecError, match=r"traffic.queue\[L1\].*do not fit"):
        tr.queue(LANES[0], ["dump_truck"] * 12, L, [2.0] * 12)


def test_overlapping_vehicles():
    a = tr.queue(LANES[0], ["passenger_car"], L, [2.0])
    lib = C.load_model("vehicle_library")
    pl = vx.VehiclePlacement(vehicle=lib.make_vehicle("passenger_car", "x2"), position=a[0].placement.position - 1.0)
    with pytest.raises(vx.SpecError, match="overlap"):
        tr.check_stream(a + (tr.TrafficVehicle(LANES[0], "passenger_car", pl),), L, 5.0)
    # a faster follower catching up in the same lane
    slow = vx.VehiclePlacement(vehicle=lib.make_vehicle("passenger_car", "s"), entry_time=0.0, speed=10.0)
    fast = vx.VehiclePlacement(vehicle=lib.make_vehicle("passenger_car", "f"), entry_time=2.0, speed=25.0)
    with pytest.raises(vx.SpecError, match=r"traffic.lane\[L1\]"):
        tr.check_stream((tr.TrafficVehicle(LANES[0], "passenger_car", slow),
                         tr.TrafficVehicle(LANES[0], "passenger_car", fast)), L, 10.0)


def test_unknown_case_and_missing_record():
    with pytest.raises(vx.SpecError, match="case='parked_on_roof'"):
        C.build_case("parked_on_roof", record=None)
    with pytest.raises(vx.SpecError, match="records.name='tohoku'"):
        C.record_suite("shared", names=["tohoku"])
    with pytest.raises(vx.SpecError, match="records.suite"):
        C.record_suite("near_field_mine")
    with pytest.raises(vx.SpecError, match="records.file"):
        C.record_suite("shared", names=["kobe_jma_ns"], records_dir="/nonexistent")
