"""Bad-input suite (issue 15, acceptance): records, specs, traffic and studies through the Python API.

Every case must end in a clear error (:class:`SpecError` / :class:`RecordFormatError`, whose message
names the field or file), or a :class:`PlausibilityWarning` — never a plain wrong result and never a
raw ``KeyError`` / ``IndexError`` / ``ZeroDivisionError`` / ``TypeError``. Each case states the
text its message must contain (the field name, the file, the value). Nothing here simulates: every
check happens when the input is built, before any solver runs, so the suite takes seconds.
(CLI and file-system cases live in their own suite; tests/test_bad_input.py stays as it is.)
"""
import math
import re

import numpy as np
import pytest

import vbi_exudyn as vx
from vbi_exudyn.errors import PlausibilityError, PlausibilityWarning, RecordFormatError, SpecError
from vbi_exudyn.records import G, GroundMotion, read_knet, read_peer_at2, read_record, read_text

CASES = []  # (id, kind, expected text, function(tmp_path))


def case(cid, expect, kind="error"):
    def deco(fn):
        CASES.append(pytest.param(kind, expect, fn, id=cid))
        return fn
    return deco


def cases(prefix, expect_fn, kind="error"):
    """Register one case per (name, function) of a table."""
    def deco(table):
        for name, fn, expect in table:
            CASES.append(pytest.param(kind, expect, fn, id=f"{prefix}-{name}"))
        return table
    return deco


# ---------------------------------------------------------------- helpers (valid building blocks)
def _deck(**kw):
    d = dict(spans=(20.0, 20.0), EI=1e10, EA=1e11, mass_per_length=1e4, elements_per_span=4)
    d.update(kw)
    return vx.DeckSpec(**d)


def _car(name="car"):
    return vx.sprung_mass(name=name, mass=5000.0, k=1e6)


def _truck(name="truck"):
    from vbi_exudyn.defaults import default_half_car

    return default_half_car(name)


def _gm(acc=None, dt=0.01, **kw):
    t = np.arange(0.0, 5.0, dt)
    a = 2.0 * np.sin(2 * np.pi * t) * np.exp(-0.3 * t) if acc is None else acc
    return GroundMotion(acc=a, dt=dt, name="sine", **kw)


def _scenario(**kw):
    d = dict(deck=_deck(), duration=1.0, dt=1e-3)
    d.update(kw)
    return vx.Scenario(**d)


def _at2(path, body, *, units="ACCELERATION TIME SERIES IN UNITS OF G", npts_line="NPTS=  5, DT= .0100 SEC"):
    path.write_text(f"PEER NGA STRONG MOTION DATABASE RECORD\nTest 2000, Nowhere, 90\n{units}\n{npts_line}\n{body}")
    return path


def _at2_values(path, values, dt=0.01, units="G"):
    body = "\n".join(" ".join(f"{v:.7E}" for v in values[i:i + 5]) for i in range(0, len(values), 5)) + "\n"
    return _at2(path, body, units=f"ACCELERATION TIME SERIES IN UNITS OF {units}",
                npts_line=f"NPTS= {len(values)}, DT= {dt:.5f} SEC")


def _w(path, content):
    """Write ``content`` (str or bytes) to ``path`` and return the path."""
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content)
    return path


def _sine_g(n=2000, dt=0.01, amp=0.3):
    t = np.arange(n) * dt
    return amp * np.sin(2 * np.pi * 1.5 * t) * np.exp(-0.1 * t)


# =============================================================================== records: files
FIVE = ".01 -.02 .03 .04 .05\n"

cases("at2", None)([
    ("empty-file", lambda p: read_peer_at2(_w(p / "e.AT2", "")), "e.AT2"),
    ("no-npts-line", lambda p: read_peer_at2(_at2(p / "a.AT2", FIVE, npts_line="FIVE POINTS")), "NPTS"),
    ("npts-too-many", lambda p: read_peer_at2(_at2(p / "a.AT2", FIVE, npts_line="NPTS= 6, DT= .01")),
     "NPTS=6 in header"),
    ("npts-too-few", lambda p: read_peer_at2(_at2(p / "a.AT2", FIVE, npts_line="NPTS= 4, DT= .01")),
     "NPTS=4 in header"),
    ("npts-one", lambda p: read_peer_at2(_at2(p / "a.AT2", ".1\n", npts_line="NPTS= 1, DT= .01")), "NPTS=1"),
    ("missing-dt", lambda p: read_peer_at2(_at2(p / "a.AT2", FIVE, npts_line="NPTS= 5,")), "missing DT"),
    ("dt-zero", lambda p: read_peer_at2(_at2(p / "a.AT2", FIVE, npts_line="NPTS= 5, DT= 0.0")), "DT=0.0"),
    ("non-numeric-value", lambda p: read_peer_at2(_at2(p / "a.AT2", ".01 -.02 x.03 .04 .05\n")), "x.03"),
    ("nan-value", lambda p: read_peer_at2(_at2(p / "a.AT2", ".01 nan .03 .04 .05\n")), "nan"),
    ("inf-value", lambda p: read_peer_at2(_at2(p / "a.AT2", ".01 inf .03 .04 .05\n")), "inf"),
    ("unknown-units", lambda p: read_peer_at2(_at2(p / "a.AT2", FIVE, units="ACCELERATION IN UNITS OF FURLONGS")),
     "FURLONGS"),
    ("velocity-file", lambda p: read_peer_at2(_at2(p / "a.VT2", FIVE, units="VELOCITY TIME SERIES IN UNITS OF CM/S")),
     "not an acceleration"),
    ("no-units-line", lambda p: read_peer_at2(_at2(p / "a.AT2", FIVE, units="ACCELERATION TIME SERIES")), "UNITS"),
    ("missing-file", lambda p: read_record(p / "nowhere.AT2"), "nowhere.AT2"),
    ("directory", lambda p: read_record(p), "cannot read file"),
    ("binary-garbage", lambda p: read_record(_w(p / "g.bin", bytes(range(256)) * 4),
                                             dt=0.01, units="g"), "g.bin"),
    ("unknown-reader-option", lambda p: read_record(_at2(p / "a.AT2", FIVE), dt=0.01), "dt"),
])

cases("text", None)([
    ("no-units", lambda p: read_text(_w(p / "t.txt", "1\n2\n"), dt=0.01), "units"),
    ("no-dt", lambda p: read_text(_w(p / "t.txt", "1\n2\n"), units="g"), "dt"),
    ("dt-negative", lambda p: read_text(_w(p / "t.txt", "1\n2\n"), dt=-0.01, units="g"),
     "dt=-0.01"),
    ("dt-nan", lambda p: read_text(_w(p / "t.txt", "1\n2\n"), dt=float("nan"), units="g"),
     "dt=nan"),
    ("dt-string", lambda p: read_text(_w(p / "t.txt", "1\n2\n"), dt="fast", units="g"),
     "dt='fast'"),
    ("unknown-units", lambda p: read_text(_w(p / "t.txt", "1\n2\n"), dt=0.01,
                                          units="furlong/s2"), "units='furlong/s2'"),
    ("units-not-a-string", lambda p: read_text(_w(p / "t.txt", "1\n2\n"), dt=0.01, units=9.81),
     "units=9.81"),
    ("ragged-columns", lambda p: read_text(_w(p / "t.txt", "1 2\n3 4\n5\n"), dt=0.01,
                                           units="g"), "line 3"),
    ("column-out-of-range", lambda p: read_text(_w(p / "t.txt", "1 2\n3 4\n"), dt=0.01,
                                                units="g", column=5), "column=5"),
    ("column-not-an-integer", lambda p: read_text(_w(p / "t.txt", "1 2\n3 4\n"), dt=0.01,
                                                  units="g", column="second"), "column='second'"),
    ("column-negative", lambda p: read_text(_w(p / "t.txt", "1 2\n3 4\n"), dt=0.01,
                                            units="g", column=-1), "column=-1"),
    ("only-comments", lambda p: read_text(_w(p / "t.txt", "# a\n% b\n"), dt=0.01, units="g"),
     "no numeric data"),
    ("one-sample", lambda p: read_text(_w(p / "t.txt", "0.1\n"), dt=0.01, units="g"),
     "at least 2 samples"),
    ("time-column-not-uniform", lambda p: read_text(_w(p / "t.txt", "0 1\n0.1 2\n0.3 3\n"),
                                                    units="g", time_column=True), "not uniformly increasing"),
    ("time-column-decreasing", lambda p: read_text(_w(p / "t.txt", "0.2 1\n0.1 2\n0.0 3\n"),
                                                   units="g", time_column=True), "not uniformly increasing"),
    ("dt-disagrees-with-time", lambda p: read_text(_w(p / "t.txt", "0 1\n0.1 2\n0.2 3\n"),
                                                   dt=0.05, units="g", time_column=True), "dt=0.05"),
])


def _knet(path, counts=(1, 2, 3), scale="7845(gal)/8223790", freq="100Hz", memo=True):
    head = [("Station Code", "TST001"), ("Sampling Freq(Hz)", freq), ("Dir.", "N-S"), ("Scale Factor", scale)]
    if memo:
        head.append(("Memo.", ""))
    lines = [f"{k:<18}{v}" for k, v in head] + [" ".join(str(c) for c in counts)]
    path.write_text("\n".join(lines) + "\n")
    return path


cases("knet", None)([
    ("bad-scale-factor", lambda p: read_knet(_knet(p / "k.NS", scale="lots")), "scale factor"),
    ("unknown-units", lambda p: read_knet(_knet(p / "k.NS", scale="7845(furlong)/8223790")), "furlong"),
    ("frequency-text", lambda p: read_knet(_knet(p / "k.NS", freq="fastHz")), "fast"),
    ("frequency-zero", lambda p: read_knet(_knet(p / "k.NS", freq="0Hz")), "must be > 0"),
    ("no-memo-line", lambda p: read_knet(_knet(p / "k.NS", memo=False)), "Memo"),
    ("one-count", lambda p: read_knet(_knet(p / "k.NS", counts=(5,))), "fewer than 2"),
])

# ======================================================================= records: plausibility
cases("plausible", None)([
    # the case: numbers in cm/s2, header says g -> ~300 g; the message names the likely unit
    ("pga-cms2-read-as-g", lambda p: read_peer_at2(_at2_values(p / "cms2.AT2", _sine_g() * 981.0)),
     "cms2.AT2 pga"),
    ("pga-hint-names-cms2", lambda p: read_peer_at2(_at2_values(p / "cms2.AT2", _sine_g() * 981.0)), "cm/s2 (PGA 0.29"),
    ("pga-g-read-as-m_s2-tiny", lambda p: read_text(_w(p / "t.txt", 
        "\n".join(str(v) for v in _sine_g(amp=3e-5))), dt=0.01, units="m/s2"), "pga"),
    ("pga-too-small-in-g", lambda p: read_peer_at2(_at2_values(p / "tiny.AT2", _sine_g(amp=5e-5))), "< 0.0001 g"),
    ("all-zero-file", lambda p: read_peer_at2(_at2_values(p / "zero.AT2", np.zeros(100))), "zero.AT2 pga"),
    # a DT typo: 0.1 instead of 0.01 on a 50,000-point file -> 5,000 s
    ("duration-dt-typo", lambda p: read_peer_at2(_at2_values(p / "long.AT2", _sine_g(n=50000, amp=0.2), dt=0.1)),
     "duration"),
    ("duration-hint", lambda p: read_peer_at2(_at2_values(p / "long.AT2", _sine_g(n=50000, amp=0.2), dt=0.1)),
     "dt = 0.01 s would give"),
    # a constant offset of 0.1 g over 300 s: after baseline correction still hundreds of metres
    ("pgd-after-baseline", lambda p: read_text(_w(p / "drift.txt", 
        "\n".join(str(0.25 * math.sin(2 * math.pi * 0.01 * i * 0.05)) for i in range(6000))),
        dt=0.05, units="g"), "pgd"),
    ("knet-pga-too-large", lambda p: read_knet(_knet(p / "k.NS", counts=(0, 8223790 * 5, -8223790 * 5, 0),
                                                     scale="7845(gal)/8223790")), "pga"),
    ("scenario-record-x100", lambda p: _scenario(
        excitation=vx.Excitation.uniform(longitudinal=vx.records.default_record("horizontal").scaled(100.0))),
     "excitation.groups[default].longitudinal"),
    ("scenario-record-pga-names-scaling", lambda p: _scenario(
        excitation=vx.Excitation.uniform(longitudinal=vx.records.default_record("horizontal").scaled(100.0))),
     "scaled x100"),
    ("scenario-record-tiny", lambda p: _scenario(excitation=vx.Excitation.uniform(longitudinal=_gm().scaled(1e-5))),
     "pga"),
    ("scenario-vertical-x50", lambda p: _scenario(excitation=vx.Excitation.uniform(
        vertical=vx.records.default_record("vertical").scaled(50.0))), "vertical"),
    ("speed-1000-m_s", lambda p: _scenario(vehicles=(vx.VehiclePlacement(vehicle=_car(), entry_time=0.0,
                                                                          speed=1000.0),)), "vehicle[car].speed"),
    ("speed-km_h-given-as-m_s", lambda p: _scenario(vehicles=(vx.VehiclePlacement(vehicle=_car(), entry_time=0.0,
                                                                                   speed=300.0),)), "83.33 m/s"),
    ("speed-time-table-peak", lambda p: _scenario(vehicles=(vx.VehiclePlacement(
        vehicle=_car(), entry_time=0.0, speed=vx.SpeedProfile.time_table([0.0, 1.0], [20.0, 150.0])),)), "speed"),
    ("moving-force-speed", lambda p: _scenario(moving_forces=(vx.MovingForce(name="F", force=1e4, entry_time=0.0,
                                                                              speed=500.0),)),
     "moving_force[F].speed"),
])

# ================================================================== records: GroundMotion values
cases("motion", None)([
    ("acc-2d", lambda p: GroundMotion(acc=np.ones((3, 2)), dt=0.01), "acc"),
    ("acc-nan", lambda p: GroundMotion(acc=[0.0, float("nan"), 1.0], dt=0.01), "acc[1]"),
    ("acc-inf", lambda p: GroundMotion(acc=[0.0, 1.0, float("inf")], dt=0.01), "acc[2]"),
    ("acc-strings", lambda p: GroundMotion(acc=["a", "b"], dt=0.01), "acc"),
    ("acc-one-sample", lambda p: GroundMotion(acc=[1.0], dt=0.01), "at least 2 samples"),
    ("dt-zero", lambda p: GroundMotion(acc=[0.0, 1.0], dt=0.0), "dt=0.0"),
    ("dt-nan", lambda p: GroundMotion(acc=[0.0, 1.0], dt=float("nan")), "dt=nan"),
    ("dt-none", lambda p: GroundMotion(acc=[0.0, 1.0], dt=None), "dt=None"),
    ("scaled-zero", lambda p: _gm().scaled(0.0), "factor=0.0"),
    ("scaled-nan", lambda p: _gm().scaled(float("nan")), "factor=nan"),
    ("scaled-to-negative-pga", lambda p: _gm().scaled_to_pga(-1.0), "pga_m_s2=-1.0"),
    ("scaled-all-zero", lambda p: _gm(acc=np.zeros(10)).scaled_to_pga(1.0), "all-zero"),
    ("trimmed-past-end", lambda p: _gm().trimmed(0.0, 60.0), "duration=60.0"),
    ("trimmed-empty", lambda p: _gm().trimmed(1.0, 1.0), "end=1.0"),
    ("padded-negative", lambda p: _gm().padded(after=-1.0), "after=-1.0"),
    ("baseline-order", lambda p: _gm().baseline_corrected(order=20), "order=20"),
    ("delayed-negative", lambda p: _gm().delayed(-0.5), "seconds=-0.5"),
    ("at-after-end", lambda p: _gm().at(100.0), ""),
])

# ======================================================================================== specs
cases("deck", None)([
    ("no-spans", lambda p: _deck(spans=()), "deck.spans"),
    ("negative-span", lambda p: _deck(spans=(20.0, -5.0)), "deck.spans[1]"),
    ("nan-span", lambda p: _deck(spans=(float("nan"),)), "deck.spans[0]"),
    ("span-string", lambda p: _deck(spans=("long",)), "deck.spans[0]"),
    ("EI-zero", lambda p: _deck(EI=0.0), "deck.EI"),
    ("EA-nan", lambda p: _deck(EA=float("nan")), "deck.EA"),
    ("mass-string", lambda p: _deck(mass_per_length="heavy"), "deck.mass_per_length"),
    ("damping-negative", lambda p: _deck(damping_ratio=-0.02), "deck.damping_ratio"),
    ("damping-percent", lambda p: _deck(damping_ratio=2.0), "deck.damping_ratio"),
    ("elements-zero", lambda p: _deck(elements_per_span=0), "deck.elements_per_span"),
    ("elements-fraction", lambda p: _deck(elements_per_span=2.5), "deck.elements_per_span"),
    ("elements-string", lambda p: _deck(elements_per_span="many"), "deck.elements_per_span"),
    ("supports-count", lambda p: _deck(supports=(vx.pinned(), vx.roller())), "deck.supports"),
    ("supports-not-restrained", lambda p: _deck(supports=(vx.roller(), vx.roller(), vx.roller())), "deck.supports"),
    ("support-wrong-type", lambda p: _deck(supports=(vx.pinned(), "roller", vx.roller())), "deck.supports[1]"),
])


def _pier(**kw):
    from vbi_exudyn.hysteresis import Bilinear

    d = dict(height=10.0, EI=1e10, EA=1e11, mass_per_length=5000.0, cap_mass=1e5,
             hinge=Bilinear(k0=1e10, My=1e7, b=0.02), name="P")
    d.update(kw)
    return vx.PierSpec(**d)


def _bilinear(**kw):
    from vbi_exudyn.hysteresis import Bilinear

    d = dict(k0=1e10, My=1e7, b=0.02)
    d.update(kw)
    return Bilinear(**d)


cases("pier", None)([
    ("height-zero", lambda p: _pier(height=0.0), "pier.height"),
    ("EI-negative", lambda p: _pier(EI=-1.0), "pier.EI"),
    ("cap-mass-negative", lambda p: _pier(cap_mass=-1.0), "pier.cap_mass"),
    ("kind-unknown", lambda p: _pier(kind="wobbly"), "pier.kind"),
    ("hinge-wrong-type", lambda p: _pier(hinge="bilinear"), "pier.hinge"),
    ("elements-zero", lambda p: _pier(elements=0), "pier.elements"),
    ("bilinear-k0-zero", lambda p: _bilinear(k0=0.0), "k0"),
    ("bilinear-My-negative", lambda p: _bilinear(My=-1.0), "My"),
    ("bilinear-b-above-1", lambda p: _bilinear(b=1.5), "b"),
])

cases("vehicle", None)([
    ("axle-k-zero", lambda p: vx.AxleSpec(k_suspension=0.0), "axle.k_suspension"),
    ("axle-c-negative", lambda p: vx.AxleSpec(c_suspension=-1.0), "axle.c_suspension"),
    ("axle-unsprung-negative", lambda p: vx.AxleSpec(unsprung_mass=-5.0), "axle.unsprung_mass"),
    ("axle-tyre-missing", lambda p: vx.AxleSpec(unsprung_mass=50.0), "axle.k_tyre"),
    ("axle-tyre-without-mass", lambda p: vx.AxleSpec(k_tyre=1e6), "axle.k_tyre"),
    ("axle-friction-zero", lambda p: vx.AxleSpec(tyre_friction=0.0), "axle.tyre_friction"),
    ("axle-x-string", lambda p: vx.AxleSpec(x="front"), "axle.x"),
    ("name-empty", lambda p: vx.sprung_mass(name="", mass=1.0, k=1.0), "vehicle.name"),
    ("name-slash", lambda p: vx.sprung_mass(name="a/b", mass=1.0, k=1.0), "vehicle.name"),
    ("mass-zero", lambda p: vx.sprung_mass(name="c", mass=0.0, k=1.0), "vehicle[c].body_mass"),
    ("mass-nan", lambda p: vx.sprung_mass(name="c", mass=float("nan"), k=1.0), "vehicle[c].body_mass"),
    ("no-axles", lambda p: vx.VehicleSpec(name="c", body_mass=1.0, axles=()), "vehicle[c].axles"),
    ("axles-rear-first", lambda p: vx.VehicleSpec(name="c", body_mass=1.0, pitch_inertia=1.0,
                                                  axles=(vx.AxleSpec(x=-1.0), vx.AxleSpec(x=1.0))),
     "vehicle[c].axles.x"),
    ("pitch-inertia-missing", lambda p: vx.VehicleSpec(name="c", body_mass=1.0,
                                                       axles=(vx.AxleSpec(x=1.0), vx.AxleSpec(x=-1.0))),
     "vehicle[c].pitch_inertia"),
    ("single-axle-off-com", lambda p: vx.VehicleSpec(name="c", body_mass=1.0, axles=(vx.AxleSpec(x=0.5),)),
     "vehicle[c].axles[0].x"),
    ("half-car-a-front-negative", lambda p: vx.half_car(name="h", body_mass=1e4, pitch_inertia=1e4, a_front=-1.0,
                                                        a_rear=1.0, k_suspension=(1e5, 1e5), c_suspension=(0, 0),
                                                        unsprung_mass=(0, 0), k_tyre=(1e6, 1e6)),
     "vehicle[h].a_front"),
])

cases("travel", None)([
    ("speed-kind", lambda p: vx.SpeedProfile(kind="warp"), "speed.kind"),
    ("speed-negative", lambda p: vx.SpeedProfile.constant(-5.0), "speed.speeds[0]"),
    ("speed-nan", lambda p: vx.SpeedProfile.constant(float("nan")), "speed.speeds[0]"),
    ("table-not-increasing", lambda p: vx.SpeedProfile.time_table([0.0, 2.0, 1.0], [1.0, 2.0, 3.0]), "speed.times[2]"),
    ("table-length-mismatch", lambda p: vx.SpeedProfile.time_table([0.0, 1.0], [1.0, 2.0, 3.0]), "speed.times"),
    ("position-table-stops", lambda p: vx.SpeedProfile.position_table([0.0, 10.0], [10.0, 0.0]), "speed.speeds"),
    ("both-position-and-entry", lambda p: vx.VehiclePlacement(vehicle=_car(), position=5.0, entry_time=0.0, speed=10.0),
     "position/entry_time"),
    ("neither-position-nor-entry", lambda p: vx.VehiclePlacement(vehicle=_car(), speed=10.0), "position/entry_time"),
    ("direction-zero", lambda p: vx.VehiclePlacement(vehicle=_car(), entry_time=0.0, direction=0, speed=10.0),
     "vehicle[car].direction"),
    ("speed-wrong-type", lambda p: vx.VehiclePlacement(vehicle=_car(), entry_time=0.0, speed="fast"),
     "vehicle[car].speed"),
    ("entry-time-negative", lambda p: vx.VehiclePlacement(vehicle=_car(), entry_time=-1.0, speed=10.0),
     "vehicle[car].entry_time"),
    ("entry-at-rest", lambda p: vx.VehiclePlacement(vehicle=_car(), entry_time=1.0, speed=0.0), "vehicle[car].speed"),
    ("vehicle-wrong-type", lambda p: vx.VehiclePlacement(vehicle="truck", entry_time=0.0, speed=10.0),
     "placement.vehicle"),
    ("force-zero", lambda p: vx.MovingForce(name="F", force=0.0, entry_time=0.0, speed=10.0), "moving_force[F].force"),
    ("force-name-empty", lambda p: vx.MovingForce(name="", force=1.0, entry_time=0.0, speed=10.0),
     "moving_force.name"),
    ("point-mass-zero", lambda p: vx.PointMass(name="m", x=1.0, mass=0.0), "point_mass[m].mass"),
    ("point-mass-x-negative", lambda p: vx.PointMass(name="m", x=-1.0, mass=1.0), "point_mass[m].x"),
])

cases("scenario", None)([
    ("deck-wrong-type", lambda p: vx.Scenario(deck="bridge"), "scenario.deck"),
    ("duration-zero", lambda p: _scenario(duration=0.0), "scenario.duration"),
    ("duration-nan", lambda p: _scenario(duration=float("nan")), "scenario.duration"),
    ("dt-negative", lambda p: _scenario(dt=-1e-3), "scenario.dt"),
    ("dt-longer-than-run", lambda p: _scenario(duration=0.1, dt=0.5), "scenario.dt"),
    ("dt-too-large-for-tyres", lambda p: _scenario(dt=0.05, vehicles=(vx.VehiclePlacement(
        vehicle=_truck(), entry_time=0.0, speed=20.0),)), "scenario.dt"),
    ("contact-unknown", lambda p: _scenario(contact="sticky"), "scenario.contact"),
    ("gravity-negative", lambda p: _scenario(gravity=-9.81), "scenario.gravity"),
    ("vehicles-wrong-type", lambda p: _scenario(vehicles=(_car(),)), "scenario.vehicles"),
    ("position-off-deck", lambda p: _scenario(vehicles=(vx.VehiclePlacement(vehicle=_car(), position=55.0),)),
     "vehicle[car].position"),
    ("duplicate-names", lambda p: _scenario(vehicles=(vx.VehiclePlacement(vehicle=_car(), position=5.0),
                                                      vx.VehiclePlacement(vehicle=_car(), position=15.0))),
     "vehicle.name"),
    ("point-mass-off-deck", lambda p: _scenario(point_masses=(vx.PointMass(name="m", x=100.0, mass=1.0),)),
     "point_mass[m].x"),
    ("excitation-wrong-type", lambda p: _scenario(excitation=_gm()), "scenario.excitation"),
    ("record-shorter-than-run", lambda p: _scenario(duration=10.0, excitation=vx.Excitation.uniform(
        longitudinal=_gm())), "excitation.groups[default].longitudinal"),
    ("support-group-without-motion", lambda p: _scenario(
        deck=_deck(supports=(vx.pinned(ground="west"), vx.roller(), vx.roller())),
        excitation=vx.Excitation.uniform(longitudinal=_gm())), "deck.supports[0].ground"),
    ("deck-points-off-deck", lambda p: _scenario(outputs=vx.OutputSpec(deck_points=(50.0,))), "outputs.deck_points"),
    ("outputs-every-zero", lambda p: vx.OutputSpec(every=0), "outputs.every"),
    ("outputs-energy-string", lambda p: vx.OutputSpec(energy="yes"), "outputs.energy"),
    ("outputs-wrong-type", lambda p: _scenario(outputs={"every": 2}), "scenario.outputs"),
    ("solver-spectral-radius", lambda p: vx.SolverSpec(spectral_radius=1.5), "solver.spectral_radius"),
    ("solver-rel-tol-zero", lambda p: vx.SolverSpec(newton_rel_tol=0.0), "solver.newton_rel_tol"),
    ("solver-iterations-zero", lambda p: vx.SolverSpec(max_discontinuous_iterations=0),
     "solver.max_discontinuous_iterations"),
    ("solver-wrong-type", lambda p: _scenario(solver="fast"), "scenario.solver"),
    ("allow-implausible-string", lambda p: _scenario(allow_implausible="yes"), "scenario.allow_implausible"),
    ("roughness-wrong-type", lambda p: _scenario(roughness=0.01), "scenario.roughness"),
    ("excitation-no-groups", lambda p: vx.Excitation(groups={}), "excitation.groups"),
    ("excitation-group-wrong-type", lambda p: vx.Excitation(groups={"a": _gm()}), "excitation.groups[a]"),
    ("excitation-wave-speed-zero", lambda p: vx.Excitation.wave_passage(speed=0.0, longitudinal=_gm()),
     "excitation.wave_speed"),
    ("ground-excitation-empty", lambda p: vx.GroundExcitation(), "excitation"),
    ("ground-excitation-delay", lambda p: vx.GroundExcitation(longitudinal=_gm(), delay=-1.0), "excitation.delay"),
    ("ground-excitation-array", lambda p: vx.GroundExcitation(longitudinal=np.zeros(10)), "excitation.longitudinal"),
])

def _scenario_3d(speed=16.7, entry_time=0.0, scale=1.0, duration=1.0):
    from vbi_exudyn.records import default_record

    deck = vx.DeckSpec(space="spatial", spans=(30.0,), EI=1e11, EI_lateral=3e11, GJ=2e10, EA=1e11, mass_per_length=12000.0,
                         torsional_inertia=1e5, width=10.0, lanes=(vx.Lane(name="L1", offset_z=-2.5),))
    truck = _truck("t").replace(track_width=2.0, cog_height=1.5, roll_inertia=1.2e4,
                             yaw_inertia=4.5e4, k_lateral=5e5)
    return vx.Scenario(deck=deck, duration=duration, dt=1e-3, vehicles=(vx.VehiclePlacement(
        vehicle=truck, lane="L1", entry_time=entry_time, speed=vx.SpeedProfile.constant(speed)),),
        excitation=vx.Excitation.uniform(longitudinal=default_record("horizontal").scaled(scale)))


cases("spatial", None)([
    ("speed-1000", lambda p: _scenario_3d(speed=1000.0), "vehicle[t].speed"),
    ("record-x100", lambda p: _scenario_3d(scale=100.0), "excitation.groups[default].longitudinal.pga"),
    ("allow-implausible-string", lambda p: vx.Scenario(deck=_scenario_3d().deck, allow_implausible=1),
     "scenario.allow_implausible"),
])

# ==================================================================================== warnings
cases("warn", None, kind="warn")([
    ("vehicle-enters-after-the-run", lambda p: _scenario(duration=1.0, vehicles=(vx.VehiclePlacement(
        vehicle=_car(), entry_time=5.0, speed=20.0),)), r"vehicle\[car\] never reaches the deck.*t = 5 s.*duration 1 s"),
    ("vehicle-enters-at-the-end", lambda p: _scenario(duration=1.0, vehicles=(vx.VehiclePlacement(
        vehicle=_car(), entry_time=1.0, speed=20.0),)), r"x = -20\.0 m"),
    ("reverse-vehicle-enters-late", lambda p: _scenario(duration=1.0, vehicles=(vx.VehiclePlacement(
        vehicle=_car(), entry_time=3.0, direction=-1, speed=10.0),)), r"x = 70\.0 m"),
    ("moving-force-enters-late", lambda p: _scenario(duration=1.0, moving_forces=(vx.MovingForce(
        name="F", force=1e4, entry_time=2.0, speed=10.0),)), r"moving_force\[F\] never reaches the deck"),
    ("3d-vehicle-enters-late", lambda p: _scenario_3d(entry_time=3.0), r"vehicle\[t\] never reaches the deck"),
])

# ===================================================================================== traffic
from vbi_exudyn.seismic_traffic import traffic as tr  # noqa: E402

L1 = tr.Lane("L1", 1)


def _tv(name, position=None, entry_time=None, speed=0.0, lane=L1, direction=None, kind="passenger_car"):
    veh = tr._lib().make_vehicle(kind, name)
    pl = vx.VehiclePlacement(vehicle=veh, position=position, entry_time=entry_time,
                             direction=lane.direction if direction is None else direction, speed=speed)
    return tr.TrafficVehicle(lane, kind, pl)


cases("traffic", None)([
    ("lane-name-empty", lambda p: tr.Lane("", 1), "lane.name"),
    ("lane-direction", lambda p: tr.Lane("L", 2), "lane[L].direction"),
    ("lanes-data-missing-key", lambda p: tr.lanes_from_data([{"name": "L1"}]), "traffic.lanes[0]"),
    ("lanes-data-direction", lambda p: tr.lanes_from_data([{"name": "L1", "direction": "east"}]),
     "traffic.lanes[0].direction"),
    ("lanes-data-empty", lambda p: tr.lanes_from_data([]), "traffic.lanes"),
    ("standstill-seed-negative", lambda p: tr.standstill([L1], 60.0, seed=-1), "traffic.standstill.seed"),
    ("standstill-max-per-lane-negative", lambda p: tr.standstill([L1], 60.0, max_per_lane=-3),
     "traffic.standstill.max_per_lane"),
    ("standstill-max-per-lane-fraction", lambda p: tr.standstill([L1], 60.0, max_per_lane=2.5),
     "traffic.standstill.max_per_lane"),
    ("standstill-deck-length-zero", lambda p: tr.standstill([L1], 0.0), "traffic.standstill.deck_length"),
    ("standstill-no-lanes", lambda p: tr.standstill([], 60.0), "traffic.standstill.lanes"),
    ("standstill-lane-wrong-type", lambda p: tr.standstill(["L1"], 60.0), "traffic.standstill.lanes"),
    ("standstill-duplicate-lanes", lambda p: tr.standstill([L1, tr.Lane("L1", -1)], 60.0),
     "traffic.standstill.lanes"),
    ("standstill-gap-min-above-max", lambda p: tr.standstill([L1], 60.0, data={"gap_min": 3.0, "gap_max": 2.0}),
     "traffic.standstill.data.gap_min"),
    ("standstill-data-missing", lambda p: tr.standstill([L1], 60.0, data={"gap_min": 2.0}),
     "traffic.standstill.data.gap_max"),
    ("crawling-duration-zero", lambda p: tr.crawling([L1], 60.0, 0.0), "traffic.crawling.duration"),
    ("crawling-speed-negative", lambda p: tr.crawling([L1], 60.0, 5.0, data={
        "speed_kmh_min": -5.0, "speed_kmh_max": 10.0, "gap_min": 4.0, "gap_max": 8.0}),
     "traffic.crawling.data.speed_kmh_min"),
    ("free-flow-seed-fraction", lambda p: tr.free_flow([L1], 60.0, 5.0, seed=1.5), "traffic.free_flow.seed"),
    ("free-flow-headway-mean-below-min", lambda p: tr.free_flow([L1], 60.0, 5.0, data={
        "speed_kmh_min": 60.0, "speed_kmh_max": 80.0, "headway_min_s": 2.0, "headway_mean_s": 1.0}),
     "traffic.free_flow.data.headway_mean_s"),
    ("free-flow-headway-zero", lambda p: tr.free_flow([L1], 60.0, 5.0, data={
        "speed_kmh_min": 60.0, "speed_kmh_max": 80.0, "headway_min_s": 0.0, "headway_mean_s": 1.0}),
     "traffic.free_flow.data.headway_min_s"),
    ("random-kinds-negative", lambda p: tr.random_kinds(-3, np.random.default_rng(1)), "traffic.n"),
    ("random-kinds-mix-negative", lambda p: tr.random_kinds(2, np.random.default_rng(1), mix={"passenger_car": -1.0}),
     "traffic.mix"),
    ("random-kinds-mix-empty", lambda p: tr.random_kinds(2, np.random.default_rng(1), mix={}), "traffic.mix"),
    ("queue-unknown-kind", lambda p: tr.queue(L1, ["bicycle"], 60.0, [2.0]), "traffic.kind"),
    ("queue-gap-negative", lambda p: tr.queue(L1, ["passenger_car"] * 2, 60.0, [2.0, -1.0]),
     "traffic.queue[L1].gaps[1]"),
    ("queue-too-few-gaps", lambda p: tr.queue(L1, ["passenger_car"] * 3, 60.0, [2.0]), "traffic.queue[L1].gaps"),
    ("queue-does-not-fit", lambda p: tr.queue(L1, ["dump_truck"] * 10, 30.0, [2.0] * 10), "traffic.queue[L1]"),
    ("queue-lane-wrong-type", lambda p: tr.queue("L1", ["passenger_car"], 60.0, [2.0]), "traffic.queue.lane"),
    ("stream-overlap", lambda p: tr.check_stream((_tv("a", position=20.0), _tv("b", position=21.0)), 60.0, 5.0),
     "traffic.lane[L1]"),
    ("stream-catch-up", lambda p: tr.check_stream((_tv("slow", position=30.0, speed=5.0),
                                                   _tv("fast", position=10.0, speed=20.0)), 60.0, 5.0),
     "traffic.lane[L1]"),
    ("stream-duplicate-names", lambda p: tr.check_stream((_tv("a", position=20.0), _tv("a", position=40.0)), 60.0, 5.0),
     "traffic.vehicle.name"),
    ("stream-direction-mismatch", lambda p: tr.check_stream((_tv("a", position=20.0, direction=-1),), 60.0, 5.0),
     "traffic.vehicle[a].direction"),
    ("stream-n-times", lambda p: tr.check_stream((_tv("a", position=20.0),), 60.0, 5.0, n_times=1),
     "traffic.n_times"),
    ("stream-wrong-item", lambda p: tr.check_stream(("a",), 60.0, 5.0), "traffic.stream"),
])


def _load_model(name):
    from vbi_exudyn.seismic_traffic import load_model

    return load_model(name)


cases("model-script", None)([
    ("default-n-vehicles-negative", lambda p: vx.defaults.default_scenario(n_vehicles=-3, duration=0.5),
     "n_vehicles=-3"),
    ("default-n-vehicles-fraction", lambda p: vx.defaults.default_scenario(n_vehicles=2.5, duration=0.5),
     "n_vehicles=2.5"),
    ("default-n-vehicles-string", lambda p: vx.defaults.default_scenario(n_vehicles="four", duration=0.5),
     "n_vehicles='four'"),
    ("seismic-n-vehicles-negative", lambda p: vx.defaults.seismic_scenario(n_vehicles=-3, duration=0.5),
     "n_vehicles=-3"),
    ("seismic-headway-negative", lambda p: vx.defaults.seismic_scenario(headway_s=-1.0, duration=0.5), "headway_s"),
    ("seismic-pga-scale-zero", lambda p: vx.defaults.seismic_scenario(pga_scale=0.0, duration=0.5), "pga_scale=0.0"),  # the user-facing parameter is named, not the record method
    ("seismic-pga-scale-x10", lambda p: vx.defaults.seismic_scenario(pga_scale=10.0, duration=0.5), "pga"),
    ("default-speed-kmh-huge", lambda p: vx.defaults.default_scenario(speed_kmh=3600.0, duration=0.5), "speed"),
    ("traffic-model-state", lambda p: _load_model("traffic").build(state="jam", seed=1, duration=0.2, dt=2e-3),
     "state='jam'"),
    ("traffic-model-seed", lambda p: _load_model("traffic").build(state="free_flow", seed=-2, duration=0.2, dt=2e-3),
     "seed=-2"),
])


# ===================================================================================== studies
def _build_ok(params):
    return vx.defaults.default_scenario(n_vehicles=0, duration=0.01, elements_per_span=2)


def _summarize(results, params):
    return {"n": len(results.time)}


def _build_missing_record(params):
    return _load_model("studies/ida_demo").build_run(record=params["record"], pga_g=0.3, duration=1.0, dt=5e-3,
                                                      elements_per_span=2, My=9e7)


def _build_bad_scale(params):
    return _load_model("studies/ida_demo").build_run(record="jra_L2_seed1", pga_g=params["pga_g"], duration=1.0,
                                                      dt=5e-3, elements_per_span=2, My=9e7)


def _run_grid(p, runs, build=_build_ok, **kw):
    from vbi_exudyn.study import run_grid

    return run_grid(runs, build, _summarize, p / "study", progress=False, **kw)


def _grid(**axes):
    from vbi_exudyn.study import grid

    return grid(**axes)


def _run(**kw):
    from vbi_exudyn.study import Run

    return Run(**kw)


cases("study", None)([
    ("grid-empty-axis", lambda p: _grid(record=[]), "record"),
    ("grid-duplicate-values", lambda p: _grid(record=["a", "a"]), "record"),
    ("run-key-empty", lambda p: _run(key="", params={}), "Run.key"),
    ("run-params-not-a-mapping", lambda p: _run(key="a", params=[1, 2]), "Run.params"),
    ("unknown-executor", lambda p: _run_grid(p, _grid(x=[1]), executor="slurm"), "executor='slurm'"),
    ("workers-zero", lambda p: _run_grid(p, _grid(x=[1]), workers=0), "workers=0"),
    ("workers-string", lambda p: _run_grid(p, _grid(x=[1]), workers="two"), "workers='two'"),
    ("scheduler-with-local", lambda p: _run_grid(p, _grid(x=[1]), scheduler="tcp://h:8786"), "scheduler"),
    ("runs-wrong-type", lambda p: _run_grid(p, ["x=1"]), "runs"),
    ("duplicate-run-keys", lambda p: _run_grid(p, [_run(key="a"), _run(key="a")]), "runs"),
    ("reserved-column", lambda p: _run_grid(p, [_run(key="a", params={"status": 1})]), "Run.params"),
    ("missing-record", lambda p: _run_grid(p, _grid(record=["no_such_record"]), build=_build_missing_record),
     "no run was started"),
    ("missing-record-names-it", lambda p: _run_grid(p, _grid(record=["no_such_record"]),
                                                    build=_build_missing_record), "record='no_such_record'"),
    ("negative-intensity", lambda p: _run_grid(p, _grid(pga_g=[0.3, -0.3]), build=_build_bad_scale), "pga_m_s2"),
    ("implausible-intensity", lambda p: _run_grid(p, _grid(pga_g=[0.3, 50.0]), build=_build_bad_scale), "pga"),
])


# ====================================================================================== the test
@pytest.mark.parametrize("kind,expect,fn", CASES)
def test_bad_input(tmp_path, kind, expect, fn, recwarn):
    if kind == "warn":
        with pytest.warns(PlausibilityWarning, match=expect):
            fn(tmp_path)
        return
    with pytest.raises((SpecError, RecordFormatError)) as info:
        fn(tmp_path)
    msg = str(info.value)
    if expect:
        assert expect in msg, f"{msg!r} does not name {expect!r}"
    # one line, naming a value or a file; never a bare repr of a Python exception
    assert "\n" not in msg and "Traceback" not in msg
    assert re.search(r"=|: ", msg), msg


def test_suite_has_enough_cases():
    assert len(CASES) >= 80, len(CASES)


def test_override_lets_an_expert_through(tmp_path):
    """allow_implausible=True (keyword), the context manager and the environment variable all accept
    the implausible values the cases above refuse, and the value is used unchanged."""
    import os
    from unittest import mock

    from vbi_exudyn.errors import ALLOW_IMPLAUSIBLE_ENV, allow_implausible

    f = _at2_values(tmp_path / "cms2.AT2", _sine_g() * 981.0)
    assert read_peer_at2(f, allow_implausible=True).pga / G == pytest.approx(np.abs(_sine_g()).max() * 981.0, rel=1e-6)
    fast = (vx.VehiclePlacement(vehicle=_car(), entry_time=0.0, speed=1000.0),)
    assert _scenario(vehicles=fast, allow_implausible=True).vehicles[0].speed.speeds == (1000.0,)
    with allow_implausible():
        read_peer_at2(f)
        _scenario(vehicles=fast)
    with pytest.raises(PlausibilityError):  # the context ends with the block
        _scenario(vehicles=fast)
    with mock.patch.dict(os.environ, {ALLOW_IMPLAUSIBLE_ENV: "1"}):
        _scenario(vehicles=fast)
        assert read_record(f).npts == 2000
