"""Spatial ground motion through the planar engine's ground driver (engine/ground_motion.py).

Every moving ground node of a spatial model has its x, y, z prescribed by the planar
:class:`~vbi_exudyn.engine.ground_motion.GroundDriver`: the displacement whose generalized-α
acceleration is the record at every step. Checked here: the supports' accelerations and
displacements against the records' components (incidence angle, several support groups with
delays), the one-driver claim (spatial ground node = planar ground node), and wave passage
against the superposition of runs with each support line excited alone.
"""
import math

import numpy as np
import pytest

import vbi_exudyn as vx
from vbi_exudyn.records import GroundMotion, default_record


def _scenario(*, spans, groups, wave_speed=None, supports=None, piers=False, elements_per_span=4, duration, dt,
              deck_points=None, gravity=9.81):
    """The one place that builds the spatial test scenarios (to migrate to the one spec).

    ``groups``: {name: dict(longitudinal=, transverse=, vertical=, incidence_deg=, delay=)};
    ``supports``: per support line (kind, ground) of the deck's own supports; ``piers``: a linear
    substructure instead (elastomeric abutment bearings, elastic flexible piers with fixed bearings
    on the interior lines, the line ``i`` on ground ``supports[i][1]``).
    """
    n_lines = len(spans) + 1
    sup = supports or [("pinned", "default")] * n_lines
    deck_kw = dict(space="spatial", spans=spans, EI=2.05e11 * 1.0, EI_lateral=2.05e11 * 4.0, GJ=2.0e9, EA=2.05e11 * 0.5,
                   mass_per_length=12000.0, torsional_inertia=1.1e5, width=10.5, damping_ratio=0.02,
                   elements_per_span=elements_per_span)
    if piers:
        EI, A = 0.5 * 3.0e10 * math.pi * 2.2 ** 4 / 64, math.pi * 2.2 ** 2 / 4
        # no hinges: base rotations fixed, linear
        pier = dict(height=10.0, mass_per_length=2500.0 * A, cap_mass=1.0e5, kind="flexible",
                    EI=EI, EI_transverse=EI, EA=3.0e10 * A, GJ=0.4 * EI, elements=4, damping_ratio=0.03)
        # the line's stiffness is split between its two bearings (2 x 2e7 N/m each, as before)
        rubber = dict(kx=4.0e7, kz=4.0e7, cx=4.0e5, cz=4.0e5)
        lines = []
        for i, (_, g) in enumerate(sup):
            inner = 0 < i < n_lines - 1
            if inner:
                lines.append(vx.fixed_bearing(name=f"S{i}", ground=g, bearing_offsets=(-2.5, 2.5),
                                              pier=vx.PierSpec(name=f"P{i}", **pier)))
            else:
                lines.append(vx.elastomeric_bearing(name=f"S{i}", ground=g, bearing_offsets=(-2.5, 2.5), **rubber))
        deck_kw["supports"] = tuple(lines)
    else:
        kinds = {"pinned": vx.pinned, "roller": vx.roller}
        deck_kw["supports"] = tuple(kinds[k](ground=g) for k, g in sup)
    ex = vx.Excitation(groups={k: vx.GroundExcitation(**v) for k, v in groups.items()}, wave_speed=wave_speed)
    return vx.Scenario(deck=vx.DeckSpec(**deck_kw), excitation=ex, duration=duration, dt=dt,
                       deck_self_weight=False, gravity=gravity, outputs=vx.OutputSpec(deck_points=deck_points))


def _rotated(g, t, what):
    """(x, y, z) of group ``g`` at times t, written out here: u_x = H1 cos - H2 sin, u_z = H1 sin + H2 cos."""
    th = math.radians(g.get("incidence_deg", 0.0))
    tt = t - g.get("delay", 0.0)

    def comp(k):
        gm = g.get(k)
        return getattr(gm.at(tt), what) if gm is not None else np.zeros_like(t)

    h1, h2, v = comp("longitudinal"), comp("transverse"), comp("vertical")
    return (math.cos(th) * h1 - math.sin(th) * h2, v, math.sin(th) * h1 + math.cos(th) * h2)


H = default_record("horizontal")
V = default_record("vertical")


def test_support_accelerations_follow_the_rotated_records():
    """Two support groups (A: 3 components at 30 degrees incidence; B: another combination at 120
    degrees, 0.35 s later), 3 s at 1 ms: every ground node's acceleration, and the pinned deck
    points', equals the record components in bridge axes at every step to round-off once the
    0.2 s start-up window after the group's start is over (measured 8.5e-9 of PGA: Newton's tolerance
    on the constraints; tolerance 5e-8), and within it differs by the start-up correction only (the built-in records do not start at
    rest: the vertical one at 25 % of its PGA), which meta["ground_start_correction"] reports per
    channel (measured 0.34 % of the vertical PGA, as the planar engine; tolerance 0.5 %).
    Displacements within O(dt^2) of the records' exact integral (measured 2.4e-5 m, tolerance 5e-5)."""
    h2 = H.delayed(2.5).trimmed(0.0, H.duration).scaled(0.8)
    groups = {"A": dict(longitudinal=H, transverse=h2, vertical=V, incidence_deg=30.0),
              "B": dict(longitudinal=h2, transverse=H.scaled(0.5), vertical=V.scaled(0.7), incidence_deg=120.0, delay=0.35)}
    sc = _scenario(spans=(20.0, 20.0), groups=groups, supports=[("pinned", "A"), ("pinned", "A"), ("pinned", "B")],
                   duration=3.0, dt=1e-3, deck_points=(0.0, 20.0, 40.0))
    res = vx.simulate(sc)
    t = res.time
    corr = res.meta["ground_start_correction"]
    assert set(corr) == {f"ground/{g}/a{c}" for g in "AB" for c in "xyz"}
    pga = max(H.pga, V.pga)
    late, early, du = {}, {}, {}
    for name, pts in (("A", ("deck/x=0", "deck/x=20")), ("B", ("deck/x=40",))):
        acc, disp = _rotated(groups[name], t, "acc"), _rotated(groups[name], t, "disp")
        after = t > groups[name].get("delay", 0.0) + 0.2 + 1e-9
        for c, comp in enumerate("xyz"):
            for p in (f"ground/{name}",) + pts:
                e = np.abs(res[f"{p}/a{comp}"] - acc[c])
                late[f"{p}/a{comp}"] = e[after].max() / pga
                early[f"{p}/a{comp}"] = e[1:].max() - corr[f"ground/{name}/a{comp}"]
            du[f"{name}/u{comp}"] = np.abs(res[f"ground/{name}/u{comp}"] - disp[c]).max()
    print(max(late.values()), max(early.values()), max(du.values()), {k: v / pga for k, v in corr.items()})
    assert max(late.values()) < 5e-8, late
    assert max(early.values()) < 5e-8 * pga, early  # inside the window: the reported correction, no more
    assert max(corr.values()) < 0.005 * V.pga, corr
    assert max(du.values()) < 5e-5, du


def test_spatial_ground_node_is_the_planar_one():
    """The same x and y records drive the planar and the spatial ground node through one driver:
    identical ground displacements (measured 0 m; tolerance 1e-12 m) and accelerations to Newton's
    tolerance (measured 6e-10 m/s^2; tolerance 5e-9 m/s^2)."""
    res3 = vx.simulate(_scenario(spans=(20.0,), groups={"default": dict(longitudinal=H, vertical=V)},
                                    duration=1.0, dt=2e-3))
    d2 = vx.DeckSpec(spans=(20.0,), EI=2.05e11, EA=1e11, mass_per_length=12000.0, elements_per_span=4)
    res2 = vx.simulate(vx.Scenario(deck=d2, duration=1.0, dt=2e-3, deck_self_weight=False,
                                   excitation=vx.Excitation.uniform(longitudinal=H, vertical=V)))
    for c in "xy":
        print(c, np.abs(res3[f"ground/default/u{c}"] - res2[f"ground/default/u{c}"]).max(),
              np.abs(res3[f"ground/default/a{c}"] - res2[f"ground/default/a{c}"]).max())
        assert np.abs(res3[f"ground/default/u{c}"] - res2[f"ground/default/u{c}"]).max() < 1e-12
        assert np.abs(res3[f"ground/default/a{c}"] - res2[f"ground/default/a{c}"]).max() < 5e-9
    assert np.abs(res3["ground/default/uz"]).max() == 0.0


SPANS = (30.0, 30.0, 30.0)
C = 250.0  # apparent wave speed [m/s]
SCALE = 1e-3  # small motion: the deck's plan rotation under differential transverse motion is geometrically nonlinear
CH = ["pier/P1/top/ux_rel", "pier/P2/top/uz_rel", "bearing/S0L/ux_rel", "bearing/S3R/uz_rel",
      "bearing/S1L/normal_force", "deck/x=45/ux", "deck/x=45/uy", "deck/x=45/uz", "deck/x=15/torsion"]


def test_wave_passage_equals_superposition_of_lines_excited_alone():
    """Linear spatial bridge (3 x 30 m, elastic flexible piers, elastomeric abutments, no gravity),
    no vehicles, three components at 30 degrees incidence, wave speed 250 m/s, 3 s at 5 ms: the
    wave-passage run equals (a) the run with one group per line delayed by x / c (the same model:
    measured 0, tolerance 1e-9 of the peaks) and (b) the sum of the four runs with one line excited
    alone, the others at rest: pier, bearing and deck channels within 5e-4 of their peaks (measured
    1.4e-4, the bearing normal force; 7.5e-5 pier drift). The records are scaled to 1e-3: the
    deviation is the bridge's geometric nonlinearity (the deck's plan rotation under differential
    transverse motion), proportional to the amplitude (measured 7e-2 / 7e-4 / 7e-5 of the pier drift
    at scale 1 / 1e-2 / 1e-3). Wave passage matters here: the uniform motion gives other peaks
    (checked > 10 % apart on the abutment bearing)."""
    h = H.scaled(SCALE)
    g = dict(longitudinal=h, transverse=h.delayed(2.5).trimmed(0.0, h.duration), vertical=V.scaled(SCALE), incidence_deg=30.0)
    kw = dict(spans=SPANS, piers=True, duration=3.0, dt=5e-3, deck_points=(15.0, 45.0), gravity=0.0)
    xs = np.concatenate(([0.0], np.cumsum(SPANS)))
    wave = vx.simulate(_scenario(groups={"default": g}, wave_speed=C, supports=[("-", "default")] * 4, **kw))
    uniform = vx.simulate(_scenario(groups={"default": g}, supports=[("-", "default")] * 4, **kw))
    lines = [("-", f"L{i}") for i in range(4)]
    delayed = {f"L{i}": dict(g, delay=xs[i] / C) for i in range(4)}
    zero = GroundMotion(acc=np.zeros(int(round(h.duration / h.dt)) + 1), dt=h.dt, name="rest")
    per_line = vx.simulate(_scenario(groups=delayed, supports=lines, **kw))
    alone = []
    for i in range(4):
        grp = {k: (v if k == f"L{i}" else dict(longitudinal=zero)) for k, v in delayed.items()}
        alone.append(vx.simulate(_scenario(groups=grp, supports=lines, **kw)))
    dev_a, dev_b, dev_u = {}, {}, {}
    for ch in CH:
        peak = np.abs(wave[ch]).max()
        dev_a[ch] = np.abs(per_line[ch] - wave[ch]).max() / peak
        dev_b[ch] = np.abs(sum(r[ch] for r in alone) - wave[ch]).max() / peak
        dev_u[ch] = np.abs(uniform[ch]).max() / peak - 1.0
    print({k: f"{v:.1e}" for k, v in dev_b.items()}, {k: f"{v:+.1%}" for k, v in dev_u.items()})
    # each line's ground follows its delayed record (to the start-up correction)
    for i in range(4):
        acc = _rotated(delayed[f"L{i}"], wave.time, "acc")
        assert np.abs(wave[f"ground/default@{i}/ax"][1:] - acc[0][1:]).max() < 0.004 * h.pga
    assert max(dev_a.values()) < 1e-9, dev_a
    assert max(dev_b.values()) < 5e-4, dev_b
    assert abs(dev_u["bearing/S0L/ux_rel"]) > 0.1, dev_u


def test_bad_wave_speed():
    """As planar: the wave speed must be > 0 and wave passage needs exactly one group."""
    g = vx.GroundExcitation(longitudinal=H)
    for bad in (0.0, -100.0, "fast"):
        with pytest.raises(vx.SpecError, match="wave_speed"):
            vx.Excitation(groups={"default": g}, wave_speed=bad)
    with pytest.raises(vx.SpecError, match="wave_speed"):
        vx.Excitation(groups={"A": g, "B": g}, wave_speed=200.0)
    ex = vx.Excitation.wave_passage(speed=200.0, longitudinal=H, transverse=H, incidence_deg=45.0)
    assert ex.wave_speed == 200.0 and ex.groups["default"].incidence_deg == 45.0
