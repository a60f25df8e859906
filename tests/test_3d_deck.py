"""3D deck (ANCF beam chain with torsion): frequencies vs closed form, eccentric static load."""
import math

import pytest

import vbi_exudyn as vx

L = 30.0
M = 12000.0
P = dict(EI=1.0e11, EI_lateral=3.0e11, GJ=2.0e10, EA=1.0e11, mass_per_length=M, torsional_inertia=1.0e5,
         width=10.0)


def _timoshenko(EI, GA, n=1, L=L):
    """Simply supported shear beam without rotary inertia: w^2 = EI k^4 / (m (1 + EI k^2 / GA))."""
    k = n * math.pi / L
    return k**2 * math.sqrt(EI / M / (1.0 + EI * k**2 / GA)) / (2 * math.pi)


def _torsion(n=1, L=L):
    """Fork-supported St Venant torsion: f_n = n / (2 L) sqrt(GJ / I_m)."""
    return n / (2 * L) * math.sqrt(P["GJ"] / P["torsional_inertia"])


@pytest.mark.parametrize("GA", [None, 2.0e11])
def test_deck_frequencies_vs_closed_form(GA):
    """First vertical, lateral, torsional and axial frequencies of a fork-supported span within
    0.5 %, second modes within 1.5 % (the elements interpolate linearly: errors ~ h^2).

    Measured (20 elements, Exudyn 1.13.6, GA shear-rigid / 2e11 N): vertical +0.31 / +0.31 %,
    lateral +0.31 / +0.31 %, torsion +0.05 / +0.02 %; second vertical +1.24 / +1.23 %, second
    torsion +0.19 / +0.09 %; axial (pinned-roller) f = 1/(4L) sqrt(EA/m) +0.03 %.
    """
    d = vx.DeckSpec(space="spatial", spans=(L,), GA=GA, **P)
    f = vx.compile_scenario(vx.Scenario(deck=d, duration=0.01, dt=0.005)).modes(8)
    ga = d.shear_stiffness
    got = {}
    for fr, k in zip(f.frequencies, f.kinds):
        got.setdefault(k, []).append(fr)
    ref = {"deck_vertical": [_timoshenko(P["EI"], ga, 1), _timoshenko(P["EI"], ga, 2)],
           "deck_lateral": [_timoshenko(P["EI_lateral"], ga, 1)],
           "deck_torsion": [_torsion(1), _torsion(2)],
           "deck_axial": [1.0 / (4 * L) * math.sqrt(P["EA"] / M)]}
    for kind, fs in ref.items():
        for i, fr in enumerate(fs):
            dev = got[kind][i] / fr - 1.0
            assert abs(dev) < (0.015 if i else 0.005), f"{kind} mode {i + 1}: {got[kind][i]:.4f} Hz vs {fr:.4f} Hz ({dev:+.2%})"


def test_continuous_deck_torsion_and_lateral():
    """Two equal continuous spans with forks at every line: torsion f1 = that of one span (the
    middle fork decouples them) within 0.5 %; lateral f1 = simply supported span value (the
    antisymmetric mode) within 0.5 %. Measured +0.05 % / +0.3 %."""
    d = vx.DeckSpec(space="spatial", spans=(L, L), **P)
    f = vx.compile_scenario(vx.Scenario(deck=d, duration=0.01, dt=0.005)).modes(8)
    tors = [fr for fr, k in zip(f.frequencies, f.kinds) if k == "deck_torsion"]
    lat = [fr for fr, k in zip(f.frequencies, f.kinds) if k == "deck_lateral"]
    assert abs(tors[0] / _torsion(1) - 1) < 0.005, (tors[0], _torsion(1))
    assert abs(lat[0] / _timoshenko(P["EI_lateral"], d.shear_stiffness) - 1) < 0.005, lat[0]


def test_self_weight_deflection():
    """Self-weight (consistent nodal loads of the linear elements) of a simply supported span:
    midspan and quarter-point deflections vs 5 w L^4 / (384 EI) and the elastic line within 1 %
    (measured -0.37 / -0.39 % with 20 elements: the linear elements are slightly stiff)."""
    d = vx.DeckSpec(space="spatial", spans=(L,), **P)
    res = vx.simulate(vx.Scenario(deck=d, duration=0.01, dt=0.005, outputs=vx.OutputSpec(deck_points=(15.0, 7.5))))
    w = M * 9.81
    EI = P["EI"]
    ref_mid = -5 * w * L**4 / (384 * EI)
    ref_q = -w * 7.5 * (L**3 - 2 * L * 7.5**2 + 7.5**3) / (24 * EI)
    assert abs(res["deck/x=15/uy"][0] / ref_mid - 1) < 0.01, (res["deck/x=15/uy"][0], ref_mid)
    assert abs(res["deck/x=7.5/uy"][0] / ref_q - 1) < 0.01, (res["deck/x=7.5/uy"][0], ref_q)
    assert abs(res["deck/x=15/torsion"][0]) < 1e-12


def test_core_support_reactions_are_the_statics_of_the_continuous_beam():
    """Two-span continuous deck under self-weight on pinned / roller / roller: bearing normal forces
    3/8, 10/8, 3/8 w L of the continuous beam within 1 % at t = 0 and after 20 dynamic steps
    (Exudyn's static and dynamic multipliers have opposite signs); shear forces ~0. Measured
    +0.07 / -0.04 / +0.07 %. (With LoadMassProportional on the ANCF beam elements the end
    reactions were -6.6 / +6.7 %: it puts each element's weight at its +x end, so the deck uses
    nodal loads.)"""
    d = vx.DeckSpec(space="spatial", spans=(L, L), elements_per_span=20, **P)
    res = vx.simulate(vx.Scenario(deck=d, duration=0.2, dt=0.01))
    wL = M * 9.81 * L
    for nm, ref in (("s0", 3 / 8 * wL), ("s1", 10 / 8 * wL), ("s2", 3 / 8 * wL)):
        N = res[f"bearing/{nm}/normal_force"]
        assert abs(N[0] / ref - 1) < 0.01 and abs(N[-1] / ref - 1) < 0.01, (nm, N[0], N[-1], ref)
        assert abs(res[f"bearing/{nm}/shear_force_z"]).max() < 1e-6 * wL
    assert abs(res["bearing/s0/shear_force"]).max() < 1e-3 * wL
