"""The seismic traffic study v2 on the spatial viaduct (issue 16 item 7).

* the spatial and planar family definitions carry the same vehicles and masses;
* the smeared added mass against closed form (deck vertical and torsional frequencies);
* the spatial designed viaduct against the planar one under longitudinal shaking (same damping);
* bad input (unknown space, a lane missing, spatial-only input to a planar study) is a SpecError
  naming the field;
* a two-record spatial quick study runs (with the planar comparator): energy closes <= 2 % per
  run, the 0 % sweep equals the bridge alone exactly, the report has the spatial sections.
"""
from __future__ import annotations

import dataclasses
import importlib.util
import math

import numpy as np
import pytest

from vbi_exudyn.errors import SpecError
from vbi_exudyn.seismic_traffic import families as F, use_models_dir
from vbi_exudyn.seismic_traffic.cases import static_axle_loads


def _cfg(space="spatial", **kw) -> F.StudyConfig:
    """The one place the tests build study configurations (spatial by default, coarse and short)."""
    from pathlib import Path

    use_models_dir(Path(__file__).resolve().parents[1] / "models")
    base = dict(elements_per_span=4, duration=1.0, max_per_lane=2, space=space)
    base.update(kw)
    return F.StudyConfig(**base)


def _vehicle_rows(sc):
    return sorted((p.vehicle.name, round(p.position, 9), p.direction, p.vehicle.total_mass,
                   tuple((a.x, a.unsprung_mass, a.k_tyre, a.k_suspension) for a in p.vehicle.axles))
                  for p in sc.vehicles)


@pytest.mark.parametrize("case", ["parked", "moving_held", "sweep_parked_10pct"])
def test_spatial_and_planar_families_carry_the_same_vehicles(case):
    sp = F.build(case, record=None, cfg=_cfg())
    pl = F.build(case, record=None, cfg=_cfg("planar"))
    assert sp.space == "spatial" and pl.space == "planar"
    assert len(sp.vehicles) > 0
    # same names, positions, directions, masses and axles (exact: the same planar stream)
    assert _vehicle_rows(sp) == _vehicle_rows(pl)
    if case == "moving_held":
        assert [p.entry_time for p in sp.vehicles] == [p.entry_time for p in pl.vehicles]
    # each vehicle in the lane of its planar lane name, inside the lane, with its spatial fields
    lanes = {ln.name: ln for ln in sp.deck.lanes}
    for p in sp.vehicles:
        assert p.lane == p.vehicle.name.split("_")[0]
        assert p.vehicle.is_spatial and p.vehicle.k_lateral > 0 and p.vehicle.c_lateral > 0
        assert p.vehicle.width <= lanes[p.lane].width
    assert {abs(lanes[p.lane].offset_z) for p in sp.vehicles} <= ({1.75} if "sweep" not in case else {1.3125, 3.9375})


def test_added_mass_carries_the_planar_mass():
    """The smeared spatial added mass and the planar point masses: the same total (axle loads / g =
    vehicle mass; exact to round-off), the lanes' m z^2 in the torsional inertia."""
    for case in ("added_mass", "sweep_added_mass_10pct"):
        sp = F.build(case, record=None, cfg=_cfg())
        pl = F.build(case, record=None, cfg=_cfg("planar"))
        alone = F.build("bridge_alone", record=None, cfg=_cfg())
        m_planar = sum(pm.mass for pm in pl.point_masses)
        m_spatial = (sp.deck.mass_per_length - alone.deck.mass_per_length) * sp.deck.length
        stream = F.case_traffic(case, _cfg())
        assert m_planar == pytest.approx(F.traffic_mass(stream), rel=1e-9)
        assert m_spatial == pytest.approx(m_planar, rel=1e-12)
        z = {ln.name: ln.offset_z for ln in sp.deck.lanes}
        j = sum(tv.placement.vehicle.total_mass * z[tv.lane.name] ** 2 for tv in stream) / sp.deck.length
        assert sp.deck.torsional_inertia - alone.deck.torsional_inertia == pytest.approx(j, rel=1e-12)
        assert not sp.point_masses and not sp.vehicles
    # the static axle loads of the planar point masses are the vehicle weights
    v = F.case_traffic("parked", _cfg())[0].placement.vehicle
    assert static_axle_loads(v).sum() / 9.81 == pytest.approx(v.total_mass, rel=1e-12)


def test_smeared_added_mass_against_closed_form():
    """Deck modes of the spatial viaduct with 30 % smeared traffic mass against the bridge alone:
    a deck-dominated mode's frequency scales with 1/sqrt(mass) (vertical bending: m; torsion: the
    torsional inertia), the closed form of a uniform beam on rigid supports. Measured: first vertical
    mode +1.7e-5 (tolerance 1e-4), first torsional mode +0.39 % (the pier caps' rotary inertia and
    the bearings take part in it; tolerance 1 %) of the closed-form ratio."""
    import vbi_exudyn as vx

    cfg = _cfg(elements_per_span=6)
    a = F.build("bridge_alone", record=None, cfg=cfg)
    b = F.build("sweep_added_mass_30pct", record=None, cfg=cfg)
    ma = vx.compile_scenario(a.replace(duration=0.01, dt=0.002)).modes(24)
    mb = vx.compile_scenario(b.replace(duration=0.01, dt=0.002)).modes(24)

    def first(m, kind):
        return next(float(f) for f, k in zip(m.frequencies, m.kinds) if kind in k)

    rv = math.sqrt(a.deck.mass_per_length / b.deck.mass_per_length)
    assert first(mb, "vertical") / first(ma, "vertical") == pytest.approx(rv, rel=1e-4)
    rt = math.sqrt(a.deck.torsional_inertia / b.deck.torsional_inertia)
    assert first(mb, "torsion") / first(ma, "torsion") == pytest.approx(rt, rel=0.01)


def test_bad_input_names_the_field():
    with pytest.raises(SpecError) as e:
        _cfg(space="cubic")
    assert e.value.field == "config.space" and "cubic" in str(e.value)
    with pytest.raises(SpecError) as e:
        _cfg("planar", incidence_deg=30.0)
    assert e.value.field == "config.incidence_deg"
    with pytest.raises(SpecError) as e:
        _cfg(layout="jra_lrb")
    assert e.value.field == "config.layout"
    # a lane the spatial deck does not have
    cfg = _cfg()
    stream = F.case_traffic("parked", cfg)
    d2 = F.deck(cfg)
    bad = dataclasses.replace(d2, lanes=d2.lanes[:1])
    with pytest.raises(SpecError) as e:
        F.spatial_placements(stream, bad)
    assert e.value.field == "placement.lane" and e.value.value == "L2"
    with pytest.raises(SpecError) as e:
        F.smeared_added_mass(stream, bad)
    assert e.value.field == "placement.lane"
    # a second horizontal given to a planar study
    from vbi_exudyn.records import default_record

    gm = default_record("horizontal").trimmed(3.0, 5.0)
    with pytest.raises(SpecError) as e:
        F.build("bridge_alone", record=gm, transverse=gm, cfg=_cfg("planar"))
    assert e.value.field == "transverse"
    from vbi_exudyn.seismic_traffic import intensity as I

    with pytest.raises(SpecError) as e:
        I.suite("quick", space="cubic")
    assert e.value.field == "records.space"
    # the moving families stay pending in spatial, with the same error
    with pytest.raises(F.PendingModelError) as e:
        F.build("free_flow", record=None, cfg=cfg)
    assert e.value.field == "case"


def test_three_components_share_one_window():
    from vbi_exudyn.records import default_record

    h = default_record("horizontal")
    v = default_record("vertical")
    t = h.scaled(0.5).delayed(1.0).trimmed(0.0, h.duration)
    a, b, c = F.prepare_components(h, v, 6.0, transverse=t)
    assert a.npts == b.npts == c.npts and a.dt == b.dt == c.dt
    # the planar pair is unchanged by the generalisation
    p1, p2 = F.prepare_pair(h, v, 6.0)
    assert np.array_equal(p1.acc, a.acc) and np.array_equal(p2.acc, c.acc)
    sc = F.build("bridge_alone", record=h, vertical=v, transverse=t, cfg=_cfg(incidence_deg=30.0))
    g = sc.excitation.groups["default"]
    assert g.transverse is not None and g.vertical is not None and g.incidence_deg == 30.0


def test_spatial_viaduct_against_planar_under_longitudinal_shaking():
    """Bridge alone under the built-in record along the deck (incidence 0, no transverse, no
    vertical): the spatial designed viaduct against the planar one with the same member damping
    (rayleigh=False). Differences by construction: the spatial deck is straight (planar: cambered)
    and its movable bearings have no stopper (not reached here), its beam elements are ANCF beams
    with the caps' rotary inertia. Measured (4 elements per span, 2 s): P1 pier-top displacement
    -1.13 %, P2 bearing -1.08 %; tolerance 3 %."""
    import vbi_exudyn as vx
    from vbi_exudyn.records import default_record

    gm = default_record("horizontal").trimmed(3.0, 6.0)
    out = {}
    for space in ("planar", "spatial"):
        cfg = _cfg(space, duration=2.0, energy=False, vertical=False, **({"rayleigh": False} if space == "planar" else {}))
        out[space] = vx.simulate(F.build("bridge_alone", record=gm, cfg=cfg))
    pl, sp = out["planar"], out["spatial"]
    u_pl = np.max(np.abs(pl["pier/P1/top/ux_rel"]))
    u_sp = np.max(np.abs(sp["pier/P1/top/ux_rel"]))
    assert u_sp == pytest.approx(u_pl, rel=0.03)
    b_pl = np.max(np.abs(pl["bearing/P2/ux_rel"]))
    b_sp = max(np.max(np.abs(sp["bearing/P2L/ux_rel"])), np.max(np.abs(sp["bearing/P2R/ux_rel"])))
    assert b_sp == pytest.approx(b_pl, rel=0.03)
    print(f"P1 {u_sp / u_pl - 1:+.2e}, P2 bearing {b_sp / b_pl - 1:+.2e}, "
          f"P1 uz / ux {np.max(np.abs(sp['pier/P1/top/uz_rel'])) / u_sp:.2e}")
    # nearly nothing transverse: measured 7.2e-4 of the longitudinal peak (0.12 mm, growing slowly: a
    # small geometric coupling of the spatial model, not an excitation); tolerance 2e-3
    assert np.max(np.abs(sp["pier/P1/top/uz_rel"])) < 2e-3 * u_sp


def _script():
    from vbi_exudyn.seismic_traffic import models_dir

    _cfg()
    spec = importlib.util.spec_from_file_location("stv2_spatial", models_dir() / "studies" / "seismic_traffic_v2.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.slow
def test_two_record_spatial_quick_study(tmp_path):
    """2 records (FEMA P695 far-field #1, #2: both horizontals, incidence 30 deg) x 4 cases, spatial
    plus the planar comparator, 0.6 s windows, 3 elements per span: ~30-60 s on a loaded machine."""
    pytest.importorskip("pandas")
    mod = _script()
    df, bench = mod.run_study(tmp_path, quick=True, suite="p695_far_field", limit=2, duration=0.6,
                              elements_per_span=3, max_per_lane=1, families="bridge_alone,added_mass,parked,sweep_parked",
                              fractions="0", space="spatial", incidence_deg=30.0)
    sp = df[df["space"] == "spatial"]
    pl = df[df["space"] == "planar"]
    assert set(sp["motion"]) == {"ff01", "ff02"} and set(pl["motion"]) == {"ff01a", "ff02a"}
    assert len(sp) == len(pl) == 8 and sp["transverse"].all()
    assert df["valid"].all() and df["complete"].all()
    # the energy partition closes for every run (issue: <= 2 % of the peak input; measured ~4e-5)
    assert (df["energy_closure"] <= 0.02).all()
    # the 0 % sweep is the bridge alone, to the last bit, in both dimensions
    num = [c for c in df.columns if df[c].dtype.kind == "f" and c not in ("wall_time_s", "sweep_fraction")
           and not c.endswith("/alone")]
    for space in ("spatial", "planar"):
        s = df[df["space"] == space]
        for rec in s["record"].unique():
            a = s[(s["record"] == rec) & (s["case"] == "bridge_alone")][num].iloc[0]
            z = s[(s["record"] == rec) & (s["case"] == "sweep_parked_00pct")][num].iloc[0]
            diff = [c for c in num if not np.array_equal(a[[c]].values, z[[c]].values, equal_nan=True)]
            assert diff == [], (space, rec, diff)
    # spatial per-component metrics: both planes of each pier, bearings, torsion, vehicle safety
    for col in ("drift_z_P1", "displacement_ductility_z_P1", "base_shear_z_P1", "pier_top_uz_P2", "bearing_force_z_P1L",
                "bearing_ux_P2", "deck_torsion_max", "deck_az_max"):
        assert sp[col].notna().all() and (sp[col] > 0).all(), col
        assert col not in pl or pl[col].isna().all() or col == "bearing_ux_P2"
    pk = sp[sp["case"] == "parked"]
    for col in ("safety_max_roll", "safety_max_lateral_slip", "vehicle_lateral_drift_max", "safety_max_unloading_ratio"):
        assert pk[col].notna().all() and (pk[col] >= 0).all(), col
    # ratios within each dimension: the bridge alone is 1
    assert (df[df["case"] == "bridge_alone"]["drift_P1/alone"] == 1.0).all()
    assert bench["spatial_runs"] == 8 and bench["spatial_mean_run_time_s"] > 0
    rep = (tmp_path / "report.md").read_text()
    for s in ("small run", "## Planar against spatial, the same records", "## Vehicle safety (spatial)",
              "## Spatial modes", "smeared per lane", "ff01"):
        assert s in rep, s
