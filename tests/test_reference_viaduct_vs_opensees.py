"""The designed reference viaduct alone (models/reference_viaduct.py, layouts 'jra_fixed_movable' and
'jra_lrb') vs an OpenSeesPy model of the same bridge (tests/reference/opensees_bridge.py
``three_span_bridge``: dispBeamColumn elastic deck and piers with consistent mass, P-Delta
transformation, Steel01 base hinges with the same k0 / My / b, flatSliderBearing Coulomb friction
with the same sticking stiffness plus ElasticPPGap stoppers at the movement limit, Steel01 zeroLength
LRBs with the same K1 / F_y / K2/K1, Rayleigh alpha_m (relative velocities under
UniformExcitation) and beta K_init on the deck and pier elements with the coefficients Exudyn
calibrated, Newmark average acceleration), under two records:

* the built-in JRA 2017 Level 2 Type II record, horizontal with its vertical component;
* FEMA P695 far-field record #2 (Northridge 1994, Canyon Country-WLC, component 1), amplitude-scaled
  to the JRA Level 2 Type II ground II spectrum over 0.2-2 T1 (``jra_scaled_set``).

The hinge law is the bilinear one without degradation (OpenSees Steel01), at levels below the
ultimate rotation (checked).  Required: peaks of pier-top displacement, hinge rotation and bearing
displacement within 2 % (measured errors in the table of each test's docstring).
"""
import numpy as np
import pytest

import vbi_exudyn as vx
from vbi_exudyn.records import default_record, fema_p695_set
from vbi_exudyn.records.scaling import jra_scaled_set
from vbi_exudyn.seismic_traffic import load_model

pytest.importorskip("openseespy.opensees")
from reference.opensees_bridge import three_span_bridge  # noqa: E402

rv = load_model("reference_viaduct")
DT, DURATION, EPS = 2e-3, 15.0, 10
NAMES = ("A1", "P1", "P2", "A2")
#: sliding T1 (jra_fixed_movable) and LRB T1 with K1, for the record scaling
T1 = {"jra_fixed_movable": 0.546, "jra_lrb": 0.723}


def record(which, layout):
    if which in ("jra", "jra_h"):
        h = default_record("horizontal").trimmed(0.0, DURATION + 1.0)
        return h, (default_record("vertical").trimmed(0.0, DURATION + 1.0) if which == "jra" else None)
    gm = fema_p695_set("far_field")[2]  # #2 Northridge 1994, Canyon Country-WLC, first component
    sc = jra_scaled_set([gm], T1=T1[layout])[0]
    return sc.components[0], None


def opensees_params(deck, res, friction="flatSlider"):
    alpha, beta = res.meta["damping"]["alpha"], res.meta["damping"]["beta"]
    bearings, piers = [], {}
    for i, s in enumerate(deck.supports):
        if s.kind == "pinned":
            b = dict(kind="pinned")
        elif s.kind == "friction":
            # k_stick = mu N_dead / delta, N_dead from half of each adjacent span (vx.movable_bearing)
            trib = 0.5 * sum(deck.spans[j] for j in (i - 1, i) if 0 <= j < len(deck.spans))
            k = s.mu * deck.mass_per_length * trib * 9.81 / s.stick_displacement
            b = dict(kind="friction", mu=s.mu, k_elastic=k)
            if friction == "epp":  # constant normal force: the dead-load reaction of the static state
                b.update(kind="friction_epp", N=float(np.asarray(res[f"bearing/{s.name}/normal_force"])[0]))
        elif s.kind == "lead_rubber":
            b = dict(kind="bilinear", Fy=s.law.My, k0=s.law.k0, b=s.law.b)
        else:
            raise AssertionError(s.kind)
        if s.gap is not None:
            b["stopper"] = (s.gap, deck.EA / deck.length)  # default k_stopper = EA / deck length
        bearings.append(b)
        if s.pier is not None:
            p, h = s.pier, s.pier.hinge
            piers[i] = dict(H=p.height, EI=p.EI, EA=p.EA, m=p.mass_per_length, cap_mass=p.cap_mass, n_el=p.elements,
                            beta=beta, hinge=dict(k0=h.k0, My=h.My, b=h.b))
    return dict(spans=list(deck.spans), deck_EI=deck.EI, deck_EA=deck.EA, deck_m=deck.mass_per_length,
                deck_n_el_per_span=deck.elements_per_span, deck_beta=beta, alpha_m=alpha, geom="PDelta",
                bearings=bearings, piers=piers)


def compare(layout, which, friction="flatSlider"):
    gh, gv = record(which, layout)
    deck = rv.viaduct(layout, elements_per_span=EPS, hinge_law="bilinear", degrade=False)
    # ultimate hinge rotations of the same piers with the degrading wrapper (where degradation starts)
    theta_u = {s.name: s.pier.hinge.theta_u for s in rv.viaduct(layout, elements_per_span=2, hinge_law="bilinear").supports
               if s.pier is not None}
    sc = vx.Scenario(deck=deck, duration=DURATION, dt=DT, damping=rv.damping(layout),
                     excitation=vx.Excitation.uniform(longitudinal=gh, vertical=gv))
    res = vx.simulate(sc)
    assert res.complete and not res.meta["validity"]
    ref = three_span_bridge(opensees_params(deck, res, friction), gh.acc, None if gv is None else gv.acc, gh.dt, DT, DURATION,
                            retry_substeps=10)
    rows = {}
    for i, s in enumerate(deck.supports):
        n = s.name
        if s.pier is not None:
            rows[f"pier {n} top ux"] = (np.abs(res[f"pier/{n}/top/ux_rel"]).max(), np.abs(ref["pier_top_ux"][i]).max())
            rows[f"hinge {n} rotation"] = (np.abs(res[f"pier/{n}/hinge/rotation"]).max(),
                                           np.abs(ref["hinge_rotation"][i]).max())
            assert rows[f"hinge {n} rotation"][0] < 0.8 * theta_u[n]  # below the ultimate: no degradation missed
        if s.kind != "pinned":
            rows[f"bearing {n} ux"] = (np.abs(res[f"bearing/{n}/ux_rel"]).max(), np.abs(ref["bearing_ux"][i]).max())
    for k, (a, b) in rows.items():
        print(f"{layout} {which} {friction} {k}: exudyn {a:.6g} opensees {b:.6g} error {a / b - 1:+.3%}")
    # the comparison is in the nonlinear range: a pier or the isolators yield
    duct = max(res.meta["piers"][n]["displacement_ductility"] for n in ("P1", "P2"))
    iso = max((np.abs(res[f"bearing/{s.name}/ux_rel"]).max() * s.law.k0 / s.law.My for s in deck.supports
               if s.law is not None), default=0.0)
    assert max(duct, iso) > 1.0
    return rows


def check(rows, tol, loose=(), loose_tol=None):
    for k, (a, b) in rows.items():
        t = loose_tol if any(k.startswith(x) for x in loose) else tol
        assert a == pytest.approx(b, rel=t), (k, a, b)


@pytest.mark.slow
@pytest.mark.parametrize("which", ["jra_h", "p695"])
def test_fixed_movable_viaduct_matches_opensees(which):
    """jra_fixed_movable under the horizontal built-in record and the scaled P695 record (no vertical
    component), OpenSees friction as Steel01 elastic-perfectly-plastic with the static normal force
    (``friction_epp``).  Measured (15 s, dt = 2 ms, 10 deck elements per span): P695 -- P1 top
    -0.02 %, P1 hinge -0.02 %, P2 top -0.01 %, bearings -0.02 ... -0.13 %; built-in record -- P1 top
    -0.01 %, P1 hinge -0.01 %, P2 top +0.10 %, P2 hinge +0.08 %, bearings -0.01 ... -0.03 %.
    P1 yields (displacement ductility about 2.5 and 3.7), P2 stays elastic.  Tolerance 2 %."""
    check(compare("jra_fixed_movable", which, friction="epp"), 0.02)


@pytest.mark.slow
def test_fixed_movable_viaduct_with_vertical_matches_opensees_flat_slider():
    """jra_fixed_movable under the built-in horizontal + vertical record: OpenSees flatSliderBearing
    (Coulomb friction with the current normal force, as Exudyn's mu N(t)).  Measured: P1 top -0.59 %,
    P1 hinge -0.78 %, bearings -0.60 ... +0.74 %, P2 top +2.55 %, P2 hinge +2.33 %.  P2 (elastic,
    loaded only by the friction force) is the exception: flatSliderBearing2d adds a P-Delta moment
    N u / 2 on each of its nodes (3.9 MN x 0.19 m / 2 = 0.37 MN m on the pier top, ~10 % of the
    friction-induced base moment), which the Exudyn bearing (forces only) does not; with the same
    friction as Steel01 (no P-Delta, constant N) P2 agrees within 0.02 % under the horizontal
    records.  Tolerance 2 %, 4 % on P2."""
    check(compare("jra_fixed_movable", "jra"), 0.02, loose=("pier P2", "hinge P2"), loose_tol=0.04)


@pytest.mark.slow
@pytest.mark.parametrize("which", ["jra", "p695"])
def test_lrb_viaduct_matches_opensees(which):
    """jra_lrb under the built-in horizontal + vertical record and the scaled P695 record; OpenSees LRBs
    as Steel01 with the same K1, F_y, K2/K1.  Measured: built-in -- all peaks within 0.2 % (bearings
    0.43 m at the abutments, 196 % shear strain; piers just yield, mu_disp 1.10); P695 -- within
    0.04 % (piers elastic, isolators yield).  Tolerance 2 %."""
    check(compare("jra_lrb", which), 0.02)
