"""Support accelerations equal the record (engine/ground_motion.py: integrator-consistent ground).

The ground nodes are prescribed in displacement; the table they follow is the displacement whose
generalized-α acceleration is the record at every step, so the supports (ground nodes, pier
bases, fixed bearings) feel the record itself. Before (exact cubic displacement of the record) the
supports' accelerations zig-zagged about the record by 16 % of PGA (El Centro PEER), 8.6 %
(NGA-W2), 3.6 % (built-in horizontal) and 25 % (built-in vertical) at dt = 1 ms.
"""
import numpy as np
import pytest

import vbi_exudyn as vx
from vbi_exudyn.engine.ground_motion import alpha_parameters, consistent_history
from vbi_exudyn.records import GroundMotion, default_record, fema_p695_set, read_record
from vbi_exudyn.seismic_traffic import load_model

DT = 1e-3
TOL = 0.01  # of PGA, the goal; measured errors are given per test


def _stiff_bridge():
    return vx.DeckSpec(spans=(10.0, 10.0), EI=1e12, EA=1e12, mass_per_length=5000.0, elements_per_span=2,
                       supports=(vx.fixed_bearing(), vx.fixed_bearing(), vx.fixed_bearing()))


def _support_errors(gm, component, duration=None):
    """Max |a - record| / PGA for t >= dt of the ground node and of the deck at the three
    (pinned) support points, and the max displacement difference to the exact integral."""
    dur = gm.duration if duration is None else min(duration, gm.duration)
    kw = {"longitudinal": gm} if component == "x" else {"vertical": gm}
    sc = vx.Scenario(deck=_stiff_bridge(), duration=dur, dt=DT, deck_self_weight=True,
                     outputs=vx.OutputSpec(deck_points=(0.0, 10.0, 20.0)), excitation=vx.Excitation.uniform(**kw))
    res = vx.simulate(sc)
    t = res.time
    ref = gm.at(t)
    errs = [np.abs(res[f"{p}/a{component}"][1:] - ref.acc[1:]).max() / gm.pga
            for p in ("ground/default", "deck/x=0", "deck/x=10", "deck/x=20")]
    du = np.abs(res[f"ground/default/u{component}"] - ref.disp).max()
    return max(errs), du, res


def _numpy_acceleration(d, h, rho):
    """Independent check: Arnold & Bruls (2007) Algorithm 1 run backwards -- the acceleration a
    generalized-alpha integrator recovers from a prescribed displacement sequence d (from rest)."""
    am, af, g, b = alpha_parameters(rho)
    q2 = np.zeros(len(d))
    a = 0.0
    v = 0.0
    for k in range(len(d) - 1):
        a1 = (d[k + 1] - d[k] - h * v - h * h * (0.5 - b) * a) / (b * h * h)
        q2[k + 1] = ((1 - am) * a1 + am * a - af * q2[k]) / (1 - af)
        v += h * ((1 - g) * a + g * a1)
        a = a1
    return q2


@pytest.mark.parametrize("rho", [0.9, 0.6])
def test_table_reproduces_the_record_under_the_integrator_relations(rho):
    """The table, fed back through the integrator's relations (numpy, written here), gives the record
    at every step (measured 4e-9 of PGA) and stays within O(dt^2) of the exact displacement
    (measured 2.4e-5 m on the built-in vertical record inside the start-up window, 5e-7 m after it)."""
    gm = default_record("vertical")
    hh = consistent_history(gm, shift=0.0, h=DT, n_steps=5000, t_hold=5.0, spectral_radius=rho)
    acc = _numpy_acceleration(hh.disp, DT, rho)
    t = np.arange(len(acc)) * DT
    rec = gm.at(np.minimum(t, 5.0)).acc
    assert np.abs(acc[1:] - hh.acc[1:]).max() < 1e-7 * gm.pga
    # the start-up correction (the record jumps to 25 % of PGA at t = 0) is small and short
    assert hh.peak_correction < 0.005 * gm.pga  # measured 0.34 %
    assert np.abs(hh.acc - rec)[t > 0.2].max() == 0.0
    inside = t <= 5.0  # (two more steps, with the acceleration held, for the solver's look-ahead)
    du = np.abs(hh.disp[inside] - gm.at(t[inside]).disp)
    assert du.max() < 5e-5
    assert du[t[inside] > 0.2].max() < 5e-6


@pytest.mark.parametrize("component", ["horizontal", "vertical"])
def test_builtin_records_at_the_supports(component):
    """Measured: horizontal 0.003 % of PGA, vertical 0.34 % (the start-up correction of a record that
    starts at 25 % of its PGA); exact-displacement driver before: 3.6 % and 25 %."""
    gm = default_record(component)
    err, du, res = _support_errors(gm, "x" if component == "horizontal" else "y", duration=20.0)
    assert err < TOL, err
    assert du < 5e-5  # m, measured 2.4e-5 (vertical), 5e-7 (horizontal)
    assert res.meta["ground_start_correction"][f"ground/default/a{'x' if component == 'horizontal' else 'y'}"] < 0.005 * gm.pga


@pytest.mark.parametrize("index", [0, 5, 20])
def test_fema_p695_records_at_the_supports(index):
    """Three FEMA P695 far-field components (Northridge Beverly Hills, Duzce Bolu #2,
    ...): measured < 0.01 % of PGA."""
    gm = fema_p695_set("far_field")[index]
    err, du, _ = _support_errors(gm, "x", duration=20.0)
    assert err < TOL, (gm.name, err)
    assert du < 5e-5


def _shared_motions(folder):
    out = []
    for f in sorted(folder.glob("*.AT2")):
        out.append((f.name, read_record(f)))
    for f in sorted(folder.glob("*_cms2_dt0.005.txt")):
        for col in (0, 1):
            out.append((f"{f.name}[{col}]", read_record(f, dt=0.005, units="cm/s2", column=col)))
    for f in sorted(folder.glob("kobe1995_Takatori_*_cms2_TAT95000*.txt")):  # 3 header lines, 8 values per line
        lines = f.read_text().splitlines()
        dt = float(lines[2].split()[1])
        vals = np.array([float(x) for ln in lines[3:] for x in ln.split()])
        out.append((f.name, GroundMotion(acc=0.01 * vals, dt=dt, name=f.name)))
    return out


@pytest.fixture
def records_folder(shared_records):
    """../shared/records (or VBI_EXUDYN_RECORDS): the conftest fixture, so this extra test is
    deselected (not skipped) when the folder is absent."""
    return shared_records


@pytest.mark.slow
def test_shared_records_at_the_supports(records_folder):
    """Every record of ../shared/records (27 components; deselected when absent), first 40 s, vertical
    components as vertical motion: measured max 0.032 % of PGA (Takatori UD: the start-up correction of
    a record that does not start at rest); before: up to 16 % (El Centro PEER) and 8.6 % (NGA-W2)."""
    worst = {}
    for name, gm in _shared_motions(records_folder):
        comp = "y" if ("UP" in name or "UD" in name) else "x"
        err, du, _ = _support_errors(gm, comp, duration=40.0)
        worst[name] = err
        assert err < TOL, (name, err)
        assert du < 1e-3, (name, du)
    print({k: round(100 * v, 4) for k, v in worst.items()})  # % of PGA, shown with -s
    assert len(worst) >= 20


def test_bridge_response_unchanged_against_the_exact_displacement_driver():
    """Reference viaduct (yielding hinges, fixed/movable bearings) under the built-in horizontal record,
    10 s at dt = 1 ms: the previous formulation (exact displacement of the record, here through the
    ``ground_displacement`` driver) against the integrator-consistent one. Relative responses agree
    within 0.5 % of their peaks (measured 0.03 %); only the supports' acceleration noise is gone."""
    rv = load_model("reference_viaduct")
    gm = default_record("horizontal").trimmed(0.0, 10.0)
    deck = rv.viaduct("fixed_movable", elements_per_span=6)
    base = vx.Scenario(deck=deck, duration=10.0, dt=DT)
    new = vx.simulate(base.replace(excitation=vx.Excitation.uniform(longitudinal=gm)))
    old = vx.simulate(base.replace(ground_displacement=(lambda t: gm.at(t).disp, None)))
    for ch in ("pier/P1/top/ux_rel", "pier/P2/top/ux_rel", "bearing/A1/ux_rel", "pier/P1/hinge/moment",
               "deck/x=45/uy"):
        peak = np.abs(old[ch]).max()
        assert np.abs(new[ch] - old[ch]).max() < 0.005 * peak, ch
    # the pier-top absolute acceleration differs only by the removed support noise
    assert np.abs(new["pier/P1/top/ax"] - old["pier/P1/top/ax"]).max() < 0.2 * gm.pga
    err_old = np.abs(old["ground/default/ax"][1:] - gm.at(old.time[1:]).acc).max() / gm.pga
    err_new = np.abs(new["ground/default/ax"][1:] - gm.at(new.time[1:]).acc).max() / gm.pga
    assert err_new < 1e-4 and err_old > 0.01


def test_wave_passage_supports_follow_their_delayed_record():
    """Each support line's ground starts at x / c: acceleration equals the delayed record at every
    step (measured 3e-9 of PGA), with no start-up kick at the delay."""
    h = default_record("horizontal").trimmed(0.0, 4.0)
    c = 150.0
    deck = vx.DeckSpec(spans=(20.0, 20.0), EI=1e10, EA=1e10, mass_per_length=5000.0, elements_per_span=4,
                       supports=(vx.roller(), vx.elastomeric_bearing(kx=1e7), vx.roller()))
    res = vx.simulate(vx.Scenario(deck=deck, duration=3.0, dt=DT, excitation=vx.Excitation.wave_passage(speed=c, longitudinal=h)))
    t = res.time
    for i, x in enumerate(deck.support_positions):
        a = res[f"ground/default@{i}/ax"]
        ref = h.at(t - x / c).acc
        assert np.abs(a[1:] - ref[1:]).max() < 1e-3 * h.pga, i
