"""Moving forces on a spatial deck (``Scenario.moving_forces``, engine/moving_force.py with the
ANCFBeam's centred element coordinate; energy item ``input_loads``).

Independent reference: the planar model of the same simply supported span (Cable2D, validated
against the closed-form moving-load solutions in tests/test_moving_load_benchmarks.py) and the energy
balance of the spatial run."""
import dataclasses

import numpy as np

import vbi_exudyn as vx

L, M = 30.0, 12000.0


def _deck(space):
    """The one place building the test deck (planar, or its spatial twin)."""
    d = vx.DeckSpec(spans=(L,), EI=2e11, EA=1e11, mass_per_length=M, damping_ratio=0.0, elements_per_span=10)
    if space == "planar":
        return d
    return dataclasses.replace(d, space="spatial", elements_per_span=20, EI_lateral=1e12, GJ=8e10,
                               torsional_inertia=1.2e5, width=12.0, lanes=(vx.Lane(name="C", offset_z=0.0),))


def test_moving_force_on_a_spatial_span_matches_planar():
    """200 kN crossing a 30 m span at 20 m/s (1.6 s, 4 ms, no self weight): midspan deflection
    history of the spatial model against the planar one. Measured: peaks 0.5828 vs 0.5848 mm
    (-0.34 %), largest history difference 0.95 % of the peak, spatial energy balance error 6e-6 of
    the input; tolerances 1 %, 2 % and 1e-4."""
    F = vx.MovingForce(name="f", force=2e5, entry_time=0.0, speed=vx.SpeedProfile.constant(20.0))
    u, res = {}, {}
    for space in ("planar", "spatial"):
        r = vx.simulate(vx.Scenario(deck=_deck(space), duration=1.6, dt=4e-3, moving_forces=(F,), deck_self_weight=False,
                                    outputs=vx.OutputSpec(energy=True)))
        u[space], res[space] = r["deck/x=15/uy"], r
    p2, p3 = u["planar"].min(), u["spatial"].min()
    assert abs(p3 / p2 - 1) < 0.01
    assert np.abs(u["planar"] - u["spatial"]).max() < 0.02 * abs(p2)
    e = res["spatial"].meta["energy"]
    assert e["max_error_over_max_input"] < 1e-4
    assert res["spatial"]["energy/input_loads"].max() > 0  # the force did work on the deck
