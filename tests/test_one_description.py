"""One description for planar and spatial models (issue 12): the dimension is ``DeckSpec.space``;
spatial-only fields given to a planar model are a SpecError naming the field; a spatial model
checks what it needs; ``vx.compile_scenario`` / ``vx.simulate`` serve both spaces."""
import dataclasses

import numpy as np
import pytest

import vbi_exudyn as vx
from vbi_exudyn.errors import SpecError
from vbi_exudyn.hysteresis import Bilinear
from vbi_exudyn.records import GroundMotion
from vbi_exudyn.specs._space import SPATIAL_ONLY

SPATIAL = dict(EI_lateral=3e11, GJ=2e10, torsional_inertia=1e5, width=10.0)
TRUCK_3D = dict(track_width=2.0, cog_height=1.5, roll_inertia=1.2e4, yaw_inertia=4.5e4)
LAW = Bilinear(k0=5e9, My=2e7, b=0.02)


def _deck(space="planar", **kw):
    """The one helper building the test decks: a 2 x 20 m deck, planar or spatial."""
    d = dict(spans=(20.0, 20.0), EI=1e11, EA=1e11, mass_per_length=1.2e4, elements_per_span=4)
    if space == "spatial":
        d.update(SPATIAL, lanes=(vx.Lane(name="L1", offset_z=-2.0),))
    d.update(kw)
    return vx.DeckSpec(space=space, **d)


def _truck(**kw):
    return vx.half_car(name="t", body_mass=12000.0, pitch_inertia=4e4, a_front=2.2, a_rear=1.8,
                       k_suspension=(6e5, 9e5), c_suspension=(1e4, 1.5e4), unsprung_mass=(600.0, 1000.0),
                       k_tyre=(2e6, 3.5e6)).replace(**kw)


def _pier(**kw):
    return vx.PierSpec(height=8.0, EI=1e10, EA=1e11, mass_per_length=9000.0, hinge=LAW, kind="rigid", name="P1", **kw)


def _gm(n=400):
    return GroundMotion(acc=np.zeros(n), dt=0.01, name="zero")


def _field(fn):
    with pytest.raises(SpecError) as ei:
        fn()
    return ei.value


# ------------------------------------------------------------------ spatial-only fields in a planar model
@pytest.mark.parametrize("name, build, field, value", [
    ("deck.GJ", lambda: _deck(GJ=2e10), "deck.GJ", 2e10),
    ("deck.lanes", lambda: _deck(lanes=(vx.Lane(name="L1", offset_z=0.0),)), "deck.lanes", None),
    ("deck.width", lambda: _deck(width=10.0), "deck.width", 10.0),
    ("support.transverse", lambda: _deck(supports=(vx.pinned(transverse="free"), vx.roller(), vx.roller())),
     "deck.supports[0].transverse", "free"),
    ("support.bearing_offsets", lambda: _deck(supports=(vx.pinned(), vx.roller(bearing_offsets=(-2.0, 2.0)), vx.roller())),
     "deck.supports[1].bearing_offsets", (-2.0, 2.0)),
    ("support.kz", lambda: _deck(supports=(vx.elastomeric_bearing(kx=1e7, kz=2e7), vx.roller(), vx.roller())),
     "deck.supports[0].kz", 2e7),
    ("support.seat_width", lambda: _deck(supports=(vx.pinned(), vx.roller(seat_width=0.5), vx.roller())),
     "deck.supports[1].seat_width", 0.5),
    ("movable_bearing.free", lambda: _deck(supports=(vx.pinned(), vx.movable_bearing(mu=0.0, free="x"), vx.roller())),
     "deck.supports[1].transverse", "fixed"),
    ("pier.hinge_transverse", lambda: _deck(supports=(vx.pinned(), vx.roller(pier=_pier(hinge_transverse=LAW)), vx.roller())),
     "deck.supports[1].pier.hinge_transverse", None),
    ("pier.cap_inertia", lambda: _deck(supports=(vx.pinned(), vx.roller(pier=_pier(cap_inertia=(1.0, 2.0, 3.0))), vx.roller())),
     "deck.supports[1].pier.cap_inertia", (1.0, 2.0, 3.0)),
    ("pier.GJ", lambda: _deck(supports=(vx.pinned(), vx.roller(pier=_pier(GJ=1e9)), vx.roller())),
     "deck.supports[1].pier.GJ", 1e9),
    ("vehicle.track_width", lambda: vx.Scenario(deck=_deck(), vehicles=(vx.VehiclePlacement(
        vehicle=_truck(**TRUCK_3D), position=10.0),)), "vehicle[t].track_width", 2.0),
    ("placement.lane", lambda: vx.Scenario(deck=_deck(), vehicles=(vx.VehiclePlacement(
        vehicle=_truck(), position=10.0, lane="L1"),)), "vehicle[t].lane", "L1"),
    ("placement.lateral_offset", lambda: vx.Scenario(deck=_deck(), vehicles=(vx.VehiclePlacement(
        vehicle=_truck(), position=10.0, lateral_offset=0.3),)), "vehicle[t].lateral_offset", 0.3),
    ("excitation.transverse", lambda: vx.Scenario(deck=_deck(), duration=1.0,
                                                  excitation=vx.Excitation.uniform(longitudinal=_gm(), transverse=_gm())),
     "excitation.groups[default].transverse", None),
    ("excitation.incidence_deg", lambda: vx.Scenario(deck=_deck(), duration=1.0,
                                                     excitation=vx.Excitation.uniform(longitudinal=_gm(), incidence_deg=30.0)),
     "excitation.groups[default].incidence_deg", 30.0),
    ("vehicle.tyre_friction", lambda: _truck(tyre_friction=0.5), "vehicle[t].tyre_friction", 0.5),
    ("scenario.iterate_tyre_slip", lambda: vx.Scenario(deck=_deck(), iterate_tyre_slip=False),
     "scenario.iterate_tyre_slip", False),
])
def test_spatial_only_field_in_a_planar_model_names_the_field(name, build, field, value):
    err = _field(build)
    assert err.field == field, name
    assert SPATIAL_ONLY in str(err)
    if value is not None:
        assert err.value == value


# ------------------------------------------------------------------ what a spatial model needs
@pytest.mark.parametrize("name, build, field, match", [
    ("deck needs GJ", lambda: _deck("spatial", GJ=None), "deck.GJ", "spatial deck needs it"),
    ("deck bad width", lambda: _deck("spatial", width=-1.0), "deck.width", "> 0"),
    ("bad space", lambda: _deck("3d"), "deck.space", "planar"),
    ("placement needs a lane", lambda: vx.Scenario(deck=_deck("spatial"), vehicles=(vx.VehiclePlacement(
        vehicle=_truck(**TRUCK_3D), position=10.0),)), "vehicle[t].lane", "needs a lane"),
    ("vehicle needs its spatial fields", lambda: vx.Scenario(deck=_deck("spatial"), vehicles=(vx.VehiclePlacement(
        vehicle=_truck(), position=10.0, lane="L1"),)), "vehicle[t].track_width", "spatial model needs"),
    ("partial spatial vehicle", lambda: _truck(track_width=2.0), "vehicle[t].cog_height", "spatial vehicle needs"),
    ("unknown lane", lambda: vx.Scenario(deck=_deck("spatial"), vehicles=(vx.VehiclePlacement(
        vehicle=_truck(**TRUCK_3D), position=10.0, lane="X"),)), "lane", "no such lane"),
    ("flexible pier needs GJ", lambda: _deck("spatial", supports=(vx.pinned(bearing_offsets=(-2.0, 2.0)), vx.roller(
        pier=vx.PierSpec(height=8.0, EI=1e10, EA=1e11, mass_per_length=9e3, EI_transverse=1e10)), vx.roller())),
     "deck.supports[1].pier.GJ", "flexible spatial pier needs it"),
    ("rigid pier damping", lambda: _deck("spatial", supports=(vx.pinned(bearing_offsets=(-2.0, 2.0)), vx.roller(
        pier=_pier(damping_ratio=0.02)), vx.roller())), "deck.supports[1].pier.damping_ratio", "no viscous damping"),
    ("no torsion restraint", lambda: _deck("spatial", supports=(vx.pinned(), vx.roller(pier=_pier()), vx.roller())),
     "deck.supports.bearing_offsets", "torsion"),
    ("bearing off the deck", lambda: _deck("spatial", supports=(vx.pinned(bearing_offsets=(-6.0, 2.0)), vx.roller(),
                                                                  vx.roller())),
     "deck.supports[0].bearing_offsets", "outside the deck width"),
    ("friction on the core supports", lambda: _deck("spatial", supports=(vx.pinned(), vx.friction_bearing(mu=0.1, k_stick=1e8),
                                                                           vx.roller())),
     "deck.supports[1].kind", "friction bearings"),
    # stoppers are built by the spatial substructure (tests/test_bearings_spatial.py), not by the core supports
    ("stopper on the core supports", lambda: _deck("spatial", supports=(vx.fixed_bearing(gap=0.01), vx.roller(), vx.roller())),
     "deck.supports[0].kind", "need bearing_offsets"),
    ("nothing transverse", lambda: _deck("spatial", supports=(vx.pinned(transverse="free"), vx.roller(transverse="free"),
                                                                vx.roller(transverse="free"))),
     "deck.supports.transverse", "transversely"),
    ("movable free z with friction", lambda: vx.movable_bearing(free="z"), "movable_bearing.free", "mu=0"),
    ("transverse spring needs kz", lambda: vx.pinned(transverse="spring"), "support.kz", "kz > 0"),
    ("bad transverse", lambda: vx.pinned(transverse="guided"), "support.transverse", "one of"),
    ("incidence", lambda: vx.GroundExcitation(longitudinal=_gm(), incidence_deg=400.0), "excitation.incidence_deg",
     "0-360"),
])
def test_spatial_model_checks_name_the_field(name, build, field, match):
    err = _field(build)
    assert err.field == field, name
    assert match in str(err), name


def test_planar_only_features_are_refused_by_the_spatial_compiler():
    """Features the spatial engine does not build yet: a SpecError, never a silently ignored input."""
    gd = (lambda t: 0.0, None)
    sc = vx.Scenario(deck=_deck("spatial"), duration=0.01, dt=0.005, ground_displacement=gd)
    err = _field(lambda: vx.compile_scenario(sc))
    assert err.field == "scenario.ground_displacement" and "spatial" in str(err)
    # (damping, point_masses and moving_forces are built in spatial models: tests/test_damping_spatial.py,
    # test_point_masses_spatial.py, test_moving_force_spatial.py)


# ------------------------------------------------------------------ defaults and the public API
def test_planar_defaults_are_unchanged():
    """The spatial-only fields add nothing to a planar spec: defaults None / () / 0, planar factories as before."""
    d = _deck()
    assert d.space == "planar" and d.lanes == () and d.GJ is None
    assert vx.movable_bearing() == vx.SupportSpec(kind="friction", mu=0.10, stick_displacement=2.5e-4)
    assert vx.movable_bearing(mu=0.0) == vx.SupportSpec(kind="roller")
    p = vx.PierSpec(height=8.0, EI=1e10, EA=1e11, mass_per_length=9e3)
    assert (p.kind, p.elements, p.cap_inertia, p.hinge_transverse) == ("flexible", 4, (0.0, 0.0, 0.0), None)
    v = _truck()
    assert v.track_width is None and not v.is_spatial
    pl = vx.VehiclePlacement(vehicle=v, position=10.0)
    assert pl.lane is None and pl.lateral_offset == 0.0
    sc = vx.Scenario(deck=d)
    assert sc.space == "planar" and sc.iterate_tyre_slip is True


def test_spatial_factories_map_to_the_one_support_spec():
    """The planar factories take the spatial keywords (the former *_3d factories)."""
    assert vx.movable_bearing(mu=0.0, free="x") == vx.roller(transverse="fixed")
    assert vx.movable_bearing(mu=0.0, free="z") == vx.pinned(transverse="free")
    assert vx.movable_bearing(mu=0.0, free="xz") == vx.roller(transverse="free")
    s = vx.movable_bearing(free="x")  # steel sliding bearing guided in x
    assert s.kind == "friction" and s.transverse_kind == "fixed"
    e = vx.elastomeric_bearing(kx=1e7, cx=1e4)
    assert e.transverse_kind == "spring" and e.transverse_spring == (1e7, 1e4)  # isotropic by default
    assert vx.elastomeric_bearing(kx=1e7, kz=2e7, cz=5.0).transverse_spring == (2e7, 5.0)
    assert vx.friction_bearing(mu=0.1, k_stick=1e8).transverse_kind == "free"  # circular in x-z
    assert vx.pinned(bearing_offsets=(-2.5, 2.5)).bearing_names("P1") == ("P1L", "P1R")
    assert vx.pinned().bearing_names("A1") == ("A1",)
    assert vx.pinned(bearing_offsets=(-2.0, 0.0, 2.0)).bearing_names("A1") == ("A1_1", "A1_2", "A1_3")


def test_one_public_entry_point():
    """No 3D names in the public API: one compile_scenario, one simulate, one set of specs."""
    for gone in ("simulate_3d", "compile_scenario_3d", "CompiledModel3D", "Scenario3D", "Deck3DSpec", "Vehicle3DSpec",
                 "VehiclePlacement3D", "Excitation3D", "GroundMotion3D", "Output3DSpec", "Substructure3D"):
        assert not hasattr(vx, gone), gone
    assert vx.simulate is vx.engine.model.simulate
    assert "Lane" in vx.specs.__all__


def test_the_same_fields_build_both_spaces():
    """A planar deck turned spatial by adding only its spatial fields (dataclasses.replace): the first two
    vertical bending frequencies agree within 1 % (Cable2D 10 el/span vs ANCF beam 20 el/span, nearly
    shear-rigid). Measured: 5.0384 / 7.8710 Hz planar vs 5.0531 / 7.9086 Hz spatial (+0.29 % / +0.48 %).
    Dropping the spatial fields again gives back the planar deck (equal specs)."""
    d2 = vx.DeckSpec(spans=(30.0, 30.0), EI=1e11, EA=1e11, mass_per_length=12000.0, elements_per_span=10)
    d3 = dataclasses.replace(d2, space="spatial", elements_per_span=20, **SPATIAL)
    m2 = vx.compile_scenario(vx.Scenario(deck=d2, duration=0.01, dt=0.005)).modes(4)
    m3 = vx.compile_scenario(vx.Scenario(deck=d3, duration=0.01, dt=0.005)).modes(8)
    f2, f3 = m2.of_kind("deck_vertical"), m3.of_kind("deck_vertical")
    assert np.all(np.abs(f3[:2] / f2[:2] - 1.0) < 0.01), (f2, f3)
    assert dataclasses.replace(d3, space="planar", elements_per_span=10, **{k: None for k in SPATIAL}) == d2
