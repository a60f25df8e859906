"""One compiler and one run for both dimensions (issue 12, item 2): engine/model.py (one
CompiledModel), engine/run.py (one static stage, one run loop), engine/record.py (one recorder
assembly), engine/frame.py (what differs: coordinate layout, shape functions, torsion).

Checks: compile builds and does not solve (the static stage runs once, on first need); one class
for both dimensions; planar-only methods refuse a spatial model naming the field; the frames'
deck-point weights against the shape functions' closed forms (Hermite: unit weight on the node's u
at a node; linear ANCFBeam: 1/2-1/2 at mid-element, torsion = (r_y,z - r_z,y)/2); the Python time per
hook kind adds up to the total. The numbers of both dimensions are pinned by
tests/test_regression.py (planar and spatial fixtures).
"""
import dataclasses

import numpy as np
import pytest

import vbi_exudyn as vx
from vbi_exudyn.errors import SpecError


def scenario(space, duration=0.05):
    """The one scenario builder of this file: a 20 m span (4 elements), a parked half-car."""
    deck = vx.DeckSpec(spans=(20.0,), EI=2.0e10, EA=1.0e11, mass_per_length=1.0e4, elements_per_span=4)
    car = vx.half_car(name="c", body_mass=1500.0, pitch_inertia=2.5e3, a_front=1.2, a_rear=1.4,
                      k_suspension=(3.0e5, 3.0e5), c_suspension=(3.0e3, 3.0e3), unsprung_mass=(40.0, 40.0),
                      k_tyre=(2.0e6, 2.0e6), k_longitudinal=1.0e6, c_longitudinal=2.0e3)
    veh = vx.VehiclePlacement(vehicle=car, position=10.0)
    if space == "spatial":
        deck = dataclasses.replace(deck, space="spatial", EI_lateral=1.0e11, GJ=1.0e10, torsional_inertia=4.0e4,
                                   width=8.0, lanes=(vx.Lane(name="C", offset_z=1.0),))
        veh = dataclasses.replace(veh, lane="C", vehicle=car.replace(track_width=1.8, cog_height=0.8, roll_inertia=5e2,
                                                                     yaw_inertia=2.5e3, k_lateral=5e5, c_lateral=5e3))
    return vx.Scenario(deck=deck, vehicles=(veh,), duration=duration, dt=1e-3, name=f"one_run_{space}")


@pytest.mark.parametrize("space", ["planar", "spatial"])
def test_compile_builds_and_the_static_stage_runs_once_on_first_need(space):
    m = vx.compile_scenario(scenario(space))
    assert type(m) is vx.CompiledModel and m.space == space
    assert not m._static_done and m._static_q_ is None  # compile solved nothing
    assert m.channel_names  # the recorder is built with the model
    f = m.modes(3).frequencies  # modes need the static state: solved here
    assert m._static_done and len(f) == 3 and np.all(f > 0)
    q = m.static()
    assert m.static() is q  # once
    assert q.min() < -1e-5  # the deck sags under its weight and the car (m g L^4 / EI ~ 1e-3 m)
    r = m.run()
    assert r.complete and r.time[-1] == pytest.approx(0.05)
    by = r.meta["python_callback_s_by_hook"]
    assert sum(by[k] for k in ("pre_step", "post_newton", "post_step")) == pytest.approx(r.meta["python_callback_s"], rel=1e-9)
    assert 0.0 < by["record"] <= by["post_step"]
    with pytest.raises(RuntimeError):
        m.run()


@pytest.mark.parametrize("method", ["mode_shapes", "modal_properties"])  # modal_damping: both (test_damping_spatial)
def test_planar_only_methods_refuse_a_spatial_model(method):
    m = vx.compile_scenario(scenario("spatial"))
    with pytest.raises(SpecError) as e:
        getattr(m, method)()
    assert e.value.field == "scenario.deck.space" and "planar models only" in str(e.value)


def test_frames_deck_point_weights_are_the_shape_functions():
    from vbi_exudyn.engine.frame import PlanarFrame, SpatialFrame
    from vbi_exudyn.engine.three_d.deck import RYZ, RZY

    p = vx.compile_scenario(scenario("planar"))
    comp, extra = PlanarFrame.deck_point(p._deck, 5.0)  # node 1 (element length 5 m)
    b = p._deck.coord_index[1]
    for c, off in (("x", 0), ("y", 1)):
        idx, w = comp[c]
        w = dict(zip(idx, w))
        assert w[b + off] == pytest.approx(1.0, abs=1e-12)  # Hermite: N1(0) = 1, the others 0
        assert sum(abs(v) for i, v in w.items() if i != b + off) < 1e-12
    assert extra == []
    s = vx.compile_scenario(scenario("spatial"))
    comp, extra = SpatialFrame.deck_point(s._deck, 7.5)  # mid-element 2 (nodes 1, 2)
    b1, b2 = s._deck.coord_index[1], s._deck.coord_index[2]
    for k, c in enumerate("xyz"):
        idx, w = comp[c]
        assert list(idx) == [b1 + k, b2 + k] and np.allclose(w, [0.5, 0.5], atol=1e-12)
    (name, unit, src, idx, w), = extra
    assert (name, unit, src) == ("torsion", "rad", "q")
    assert list(idx) == [b1 + RYZ, b2 + RYZ, b1 + RZY, b2 + RZY] and np.allclose(w, [0.25, 0.25, -0.25, -0.25])
