"""Bad 3D input gives clear SpecErrors naming the field and the value."""
import numpy as np
import pytest

import vbi_exudyn as vx
from vbi_exudyn.records import GroundMotion

DECK = dict(space="spatial", spans=(30.0,), EI=1e11, EI_lateral=3e11, GJ=2e10, EA=1e11, mass_per_length=12000.0,
            torsional_inertia=1e5, width=10.0)


def _vehicle(width=None, track=2.0):
    base = vx.half_car(name="t", body_mass=12000.0, pitch_inertia=4e4, a_front=2.2, a_rear=1.8,
                       k_suspension=(6e5, 9e5), c_suspension=(1e4, 1.5e4), unsprung_mass=(600.0, 1000.0),
                       k_tyre=(2e6, 3.5e6))
    return base.replace(track_width=track, cog_height=1.5, roll_inertia=1.2e4, yaw_inertia=4.5e4, width=width)


def test_lane_outside_deck_width():
    with pytest.raises(vx.SpecError, match=r"lane\[R\]\.offset_z=4\.0.*outside the deck width"):
        vx.DeckSpec(lanes=(vx.Lane(name="R", offset_z=4.0, width=3.5),), **DECK)


def test_vehicle_wider_than_lane():
    d = vx.DeckSpec(lanes=(vx.Lane(name="N", offset_z=0.0, width=2.4),), **DECK)
    with pytest.raises(vx.SpecError, match=r"vehicle\[t\]\.width=2\.5.*wider than its lane 'N'"):
        vx.Scenario(deck=d, vehicles=(vx.VehiclePlacement(vehicle=_vehicle(width=2.5), lane="N", position=10.0),))


def test_vehicle_pushed_out_of_its_lane_and_unknown_lane():
    d = vx.DeckSpec(lanes=(vx.Lane(name="N", offset_z=0.0, width=3.5),), **DECK)
    with pytest.raises(vx.SpecError, match="lateral_offset"):
        vx.Scenario(deck=d, vehicles=(vx.VehiclePlacement(vehicle=_vehicle(width=2.5), lane="N", position=10.0,
                                                              lateral_offset=0.8),))
    with pytest.raises(vx.SpecError, match=r"lane='X'.*no such lane"):
        vx.Scenario(deck=d, vehicles=(vx.VehiclePlacement(vehicle=_vehicle(), lane="X", position=10.0),))


@pytest.mark.parametrize("angle", [-0.1, 361.0, float("nan")])
def test_incidence_outside_0_360(angle):
    gm = GroundMotion(acc=np.zeros(10), dt=0.01)
    with pytest.raises(vx.SpecError, match=r"incidence_deg=.*0-360"):
        vx.Excitation.uniform(longitudinal=gm, incidence_deg=angle)


def test_other_bad_3d_input():
    with pytest.raises(vx.SpecError, match="track width"):
        _vehicle(width=1.5, track=2.0)
    with pytest.raises(vx.SpecError, match=r"deck\.GJ"):
        vx.DeckSpec(**{**DECK, "GJ": -1.0})
    d = vx.DeckSpec(lanes=(vx.Lane(name="N", offset_z=0.0),), **DECK)
    short = GroundMotion(acc=np.zeros(50), dt=0.01)
    with pytest.raises(vx.SpecError, match=r"excitation\.groups\[default\]\.transverse.*shorter than the requested duration"):
        vx.Scenario(deck=d, duration=2.0, excitation=vx.Excitation.uniform(transverse=short))
    with pytest.raises(vx.SpecError, match="position"):
        vx.Scenario(deck=d, vehicles=(vx.VehiclePlacement(vehicle=_vehicle(), lane="N", position=31.0),))
    with pytest.raises(vx.SpecError, match="dt"):
        vx.Scenario(deck=d, dt=0.05, duration=1.0,
                      vehicles=(vx.VehiclePlacement(vehicle=_vehicle(), lane="N", position=10.0),))
    with pytest.raises(vx.SpecError, match="friction bearings"):
        vx.DeckSpec(**{**DECK, "supports": (vx.pinned(), vx.friction_bearing(mu=0.05, k_stick=1e8))})
