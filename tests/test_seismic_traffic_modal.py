"""Coupled modes vs the 2-DOF closed form (0.5 %), and the in-/out-of-phase classification."""
import math

import numpy as np
import pytest

import vbi_exudyn as vx
from vbi_exudyn.seismic_traffic import load_model, modal

rv = load_model("reference_viaduct")
L, EI, M = 30.0, rv.DECK["E"] * rv.DECK["I"], rv.DECK["mass_per_length"]


def _single_span(Mv, kv):
    deck = vx.DeckSpec(spans=(L,), EI=EI, EA=1e11, mass_per_length=M, elements_per_span=20)
    car = vx.sprung_mass(name="v", mass=Mv, k=kv)
    return (vx.Scenario(deck=deck, duration=0.01, deck_self_weight=False, contact="bilateral"),
            vx.Scenario(deck=deck, vehicles=(vx.VehiclePlacement(vehicle=car, position=L / 2),), duration=0.01,
                        deck_self_weight=False, contact="bilateral"))


@pytest.mark.parametrize("Mv,f_v", [(20000.0, 2.2), (20000.0, 7.0), (20000.0, 4.0)])
def test_coupled_frequencies_vs_two_dof(Mv, f_v):
    """Dump-truck / car mass on the viaduct's 30 m girder as a single span (one symmetric mode)."""
    kv = Mv * (2 * math.pi * f_v) ** 2
    _, sc = _single_span(Mv, kv)
    m = vx.compile_scenario(sc).modes(12)
    vert = np.sort(np.concatenate([m.of_kind("vehicle_vertical"), m.of_kind("deck_vertical")]))[:2]
    kb = (math.pi / L) ** 4 * EI * L / 2
    ref = modal.two_dof_closed_form(M * L / 2, kb, Mv, kv)
    dev = np.abs(vert / ref - 1)
    assert np.all(dev < 0.005), (vert, ref, dev)


def test_phase_classification_two_dof():
    """Lower 2-DOF mode: vehicle and deck in phase; upper: out of phase (closed-form mode shapes)."""
    bsc, sc = _single_span(20000.0, 20000.0 * (2 * math.pi * 5.0) ** 2)
    res = modal.modal_comparison(bsc, sc, n_bridge=3, n_coupled=6)
    vert = [r for r in res["coupled"] if r["vertical"] != "none" and r["kind"] in ("deck_vertical", "vehicle_vertical")]
    vert.sort(key=lambda r: r["f_hz"])
    assert vert[0]["vertical"] == "in-phase" and vert[1]["vertical"] == "out-of-phase"
    assert vert[0]["vertical_in_phase_fraction"] == pytest.approx(1.0)


# ---------------------------------------------------------------------------------------------
# participation factors, effective masses, modal damping, spectra at own damping (issue 16, item 6)

def _two_dof_modes(m_b, k_b, m_v, k_v, L_b):
    """Closed form of the 2-DOF (bridge mode q_b with generalised m_b, k_b and load factor
    L_b = ∫ m φ dx; sprung mass m_v on k_v at φ = 1): ω², mode vectors (a_b, a_v), and for a
    vertical ground translation Γ = (L_b a_b + m_v a_v) / (m_b a_b² + m_v a_v²) and
    M* = (L_b a_b + m_v a_v)² / (m_b a_b² + m_v a_v²)."""
    f = modal.two_dof_closed_form(m_b, k_b, m_v, k_v)
    out = []
    for w2 in (2 * math.pi * f) ** 2:
        a_b, a_v = 1.0, k_v / (k_v - w2 * m_v)  # vehicle row: -k_v a_b + (k_v - w² m_v) a_v = 0
        Ln, mn = L_b * a_b + m_v * a_v, m_b * a_b ** 2 + m_v * a_v ** 2
        out.append({"w2": w2, "a_b": a_b, "a_v": a_v, "gamma": Ln / mn, "meff": Ln ** 2 / mn})
    return out


def _coupled_vertical(props, n=2):
    idx = [i for i, k in enumerate(props["kinds"]) if k in ("vehicle_vertical", "deck_vertical")]
    idx.sort(key=lambda i: props["frequencies"][i])
    return idx[:n]


@pytest.mark.parametrize("f_v", [2.2, 4.0])
def test_participation_two_dof(f_v):
    """Effective vertical masses and Γ·φ(midspan) of the two coupled modes vs the 2-DOF closed
    form (one bridge mode: ∫ m φ₁ = 2 m L / π, 81 % of the deck mass). Measured: M* within
    0.033 % of the total mass; Γ·φ_mid within 1.3 % (lower mode, the deck's higher symmetric
    modes, absent from the 2-DOF, take part) and 0.05 % (upper); tolerance 0.1 % of the total
    mass and 3 % of Γ·φ_mid."""
    Mv = 20000.0
    kv = Mv * (2 * math.pi * f_v) ** 2
    _, sc = _single_span(Mv, kv)
    m = vx.compile_scenario(sc)
    p = m.modal_properties(12)
    sh = m.mode_shapes(12)
    mid = int(np.argmin(np.abs(sh["deck_x_nodes"] - L / 2)))
    kb = (math.pi / L) ** 4 * EI * L / 2
    ref = _two_dof_modes(M * L / 2, kb, Mv, kv, 2 * M * L / math.pi)
    total = M * L + Mv
    assert p["mass_y"] == pytest.approx(total, rel=1e-9)  # rᵀ M r: deck + vehicle, by hand
    for i, r in zip(_coupled_vertical(p), ref):
        assert abs(p["meff_y"][i] - r["meff"]) / total < 0.001, (p["meff_y"][i], r["meff"])
        g_mid = p["gamma_y"][i] * sh["deck/uy"][mid, i]  # invariant of the mode's scaling
        assert g_mid == pytest.approx(r["gamma"] * r["a_b"], rel=0.03), (g_mid, r["gamma"] * r["a_b"])


def test_effective_masses_sum_to_total_mass():
    """Σ M*_n over more and more modes rises to the all-modes limit bᵀ M_r⁻¹ b, which is the
    total mass m L + m_v less what the supports hold of the consistent element masses next to
    them: measured 99.6 % (vertical) with 20 elements. Every mode of the single span (86
    coordinates, 3 fixed) is computed. Sums: to 1e-9 (an identity); support share < 1 %."""
    Mv = 20000.0
    _, sc = _single_span(Mv, Mv * (2 * math.pi * 4.0) ** 2)
    m = vx.compile_scenario(sc)
    p = m.modal_properties(m.n_coordinates)
    cum = np.cumsum(p["meff_y"]) / p["mass_y"]
    assert np.all(np.diff(cum) >= -1e-12)
    assert cum[-1] == pytest.approx(p["complete_y"] / p["mass_y"], abs=1e-9)
    assert 0.99 < cum[-1] <= 1.0 + 1e-12
    two = sum(p["meff_y"][i] for i in _coupled_vertical(p)) / p["mass_y"]
    assert two > 0.78  # the two coupled modes: ≈ (8/π²) m L + m_v over the total (measured 0.822)


def test_effective_masses_reference_viaduct():
    """Fraction of the total mass captured by the first n modes on the reference viaduct
    (legacy fixed/movable layout, 4 elements per span, bridge alone). Measured: longitudinal
    94.4 % (6 modes), 99.0 % (40); vertical 67.5 % (6), 96.5 % (40); the first mode alone 83.9 %
    longitudinal. The total mass rᵀ M r equals deck + piers (columns and caps) by hand to 1e-9."""
    from vbi_exudyn.seismic_traffic import cases as C

    cfg = C.CaseConfig(elements_per_span=4, max_per_lane=3, duration=4.0)
    sc = C.build_case("bridge_alone", record=None, cfg=cfg).replace(duration=0.01, dt=0.002)
    m = vx.compile_scenario(sc)
    p = m.modal_properties(40)
    d = sc.deck
    hand = d.mass_per_length * d.length + sum(s.pier.mass_per_length * s.pier.height + s.pier.cap_mass
                                              for s in d.supports if getattr(s, "pier", None) is not None)
    assert p["mass_x"] == pytest.approx(hand, rel=1e-9)
    cx, cy = np.cumsum(p["meff_x"]) / p["mass_x"], np.cumsum(p["meff_y"]) / p["mass_y"]
    assert cx[0] == pytest.approx(0.839, abs=0.01) and cx[5] > 0.93 and cx[39] > 0.985
    assert cy[39] > 0.95
    assert cx[-1] <= p["complete_x"] / p["mass_x"] + 1e-12 and cy[-1] <= p["complete_y"] / p["mass_y"] + 1e-12


def test_modal_damping_two_dof_vs_state_space():
    """Bridge dashpot (stiffness-proportional deck damping ζ_b = 2 % at its first frequency) and a
    vehicle dashpot c_v: damping ratios and damped |λ| of the two coupled modes vs numpy's eig
    of the 2-DOF state-space matrix [[0, I], [-M⁻¹K, -M⁻¹C]] (c_b = 2 ζ_b ω_b m_b).
    Measured: ζ within 3e-5 absolute, |λ|/2π within 0.025 %; tolerance 2e-4 and 0.1 %."""
    Mv, f_v, zb, zv = 20000.0, 4.0, 0.02, 0.05
    kv = Mv * (2 * math.pi * f_v) ** 2
    cv = 2 * zv * math.sqrt(kv * Mv)
    deck = vx.DeckSpec(spans=(L,), EI=EI, EA=1e11, mass_per_length=M, elements_per_span=20, damping_ratio=zb)
    car = vx.sprung_mass(name="v", mass=Mv, k=kv, c=cv)
    sc = vx.Scenario(deck=deck, vehicles=(vx.VehiclePlacement(vehicle=car, position=L / 2),), duration=0.01,
                     deck_self_weight=False, contact="bilateral")
    p = vx.compile_scenario(sc).modal_properties(12)
    mb, kb = M * L / 2, (math.pi / L) ** 4 * EI * L / 2
    cb = 2 * zb * math.sqrt(kb / mb) * mb
    Mm = np.diag([mb, Mv])
    Km = np.array([[kb + kv, -kv], [-kv, kv]])
    Cm = np.array([[cb + cv, -cv], [-cv, cv]])
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.linalg.solve(Mm, Km), -np.linalg.solve(Mm, Cm)]])
    lam = np.linalg.eigvals(A)
    lam = lam[lam.imag > 0]
    lam = lam[np.argsort(np.abs(lam))]
    for i, l in zip(_coupled_vertical(p), lam):
        assert abs(p["zeta"][i] - (-l.real / abs(l))) < 2e-4, (p["zeta"][i], -l.real / abs(l))
        assert p["f_damped_hz"][i] == pytest.approx(abs(l) / (2 * math.pi), rel=0.001)
        assert p["damping_match"][i] > 0.9


def test_spectral_demand_at_own_damping():
    """spectral_demand at a mode's (T, ζ) is response_spectrum at that (T, ζ) directly (exact)."""
    from vbi_exudyn.records import default_record, response_spectrum

    gm = default_record("horizontal").trimmed(3.0, 7.0)
    rows = modal.spectral_demand({"r": gm}, {"a": {"T_s": 1.22, "zeta": 0.0063, "meff_x_ratio": 0.84},
                                              "b": {"T_s": 0.51, "zeta": 0.12}})
    for r in rows:
        ref = response_spectrum(gm, [r["T_s"]], r["zeta"]).psa[0] / 9.80665
        assert r["psa_g"] == pytest.approx(ref, rel=1e-12)
    assert rows[0]["psa_meff_g"] == pytest.approx(0.84 * rows[0]["psa_g"])
    with pytest.raises(vx.SpecError):
        modal.spectral_demand({"r": gm}, {"c": {"T_s": 1.0, "zeta": float("nan")}})


def test_partner_modes_and_governing_per_case_two_dof():
    """The single span with a stiff-ish car: vertical partners are the two 2-DOF modes (in-phase
    lower, out-of-phase upper), and the governing vertical mode per case shifts by the 2-DOF
    closed form's period (0.5 %)."""
    Mv, f_v = 20000.0, 5.0
    bsc, sc = _single_span(Mv, Mv * (2 * math.pi * f_v) ** 2)
    res = modal.modal_comparison(bsc, sc, n_bridge=3, n_coupled=8)
    pm = modal.partner_modes(res, "y")
    assert pm["in-phase"] is not None and pm["out-of-phase"] is not None
    assert pm["in-phase"]["f_hz"] < pm["out-of-phase"]["f_hz"]
    rows = modal.governing_per_case({"bridge_alone": bsc, "parked": sc}, component="y", n=8)
    kb = (math.pi / L) ** 4 * EI * L / 2
    ref = modal.two_dof_closed_form(M * L / 2, kb, Mv, Mv * (2 * math.pi * f_v) ** 2)
    f_b = math.sqrt(kb / (M * L / 2)) / (2 * math.pi)
    cf = _two_dof_modes(M * L / 2, kb, Mv, Mv * (2 * math.pi * f_v) ** 2, 2 * M * L / math.pi)
    gov = ref[int(np.argmax([c["meff"] for c in cf]))]  # the closed form's governing vertical mode
    assert rows[1]["T_shift"] == pytest.approx(f_b / gov - 1, abs=0.005)
    assert rows[0]["T_shift"] == 0.0 and np.isfinite(rows[1]["zeta_change"])


def test_partners_and_demand_on_the_reference_viaduct():
    """Legacy fixed/movable viaduct (4 elements per span) with the parked traffic (3 vehicles per
    lane): the governing longitudinal mode is the in-phase deck mode (T1 shifted by the traffic's
    mass, measured +1.66 %); its out-of-phase
    partner is a vehicle-longitudinal mode with the same deck shape (MAC ≥ 0.8) at the vehicles'
    tyre-spring frequency (measured 1.955 Hz) with little effective mass (0.09 %)."""
    from vbi_exudyn.records import default_record
    from vbi_exudyn.seismic_traffic import cases as C

    cfg = C.CaseConfig(elements_per_span=4, max_per_lane=3, duration=4.0)
    bsc, csc = (C.build_case(c, record=None, cfg=cfg).replace(duration=0.01, dt=0.002) for c in ("bridge_alone", "parked"))
    res = modal.modal_comparison(bsc, csc, n_bridge=6, n_coupled=60)
    pm = modal.partner_modes(res, "x")
    g, o = pm["in-phase"], pm["out-of-phase"]
    assert g["mode"] == 1 and g["kind"] == "deck_axial" and g["meff_x_ratio"] > 0.8
    assert o is not None and o["kind"] == "vehicle_longitudinal" and o["mac"] >= 0.8 and o["meff_x_ratio"] < 0.01
    assert o["longitudinal"] == "out-of-phase" and 1.0 < o["f_hz"] < 4.0
    shift = g["T_s"] / res["bridge"][0]["T_s"] - 1
    veh = 1 - res["mass_participation"]["bridge"]["mass_x_kg"] / res["mass_participation"]["coupled"]["mass_x_kg"]
    # T² ∝ modal mass: the vehicles (veh = 2.24 % of M) ride on the deck, which carries the mode's
    # largest amplitude, so the shift is of the order of veh (measured 0.74 veh)
    assert 0.3 * veh < shift < veh
    ex = modal.explanation(res, {"bridge_alone": bsc, "parked": csc}, {"r": default_record("horizontal").trimmed(3.0, 7.0)},
                           n=12)
    assert "shapes" not in res and set(ex["partner_shapes"]) == {str(r["mode"]) for r in (g, o, *ex["partners"]["y"].values()) if isinstance(r, dict)}
    labels = {d["mode"] for d in ex["spectral_demand"]}
    assert len(labels) == 3  # bridge-alone governing, in-phase and out-of-phase partners
    gx, gy = ex["governing_per_case"]["x"], ex["governing_per_case"]["y"]
    assert gx[1]["T_shift"] == pytest.approx(shift, rel=1e-6)
    # n = 12 modes of the parked case are all vehicle modes: the search widens until 90 % of the
    # mass is captured and finds the deck's vertical mode (measured T shift -0.2 %), not a bounce mode
    assert gy[1]["modes_searched"] > 12 and abs(gy[1]["T_shift"]) < 0.02 and gy[1]["meff_y_ratio"] > 0.5


def test_bad_component_names_the_field():
    with pytest.raises(vx.SpecError, match="modal.component"):
        modal.governing_mode([{"meff_x_ratio": 1.0}], "z")
    with pytest.raises(vx.SpecError, match="modal.component"):
        modal.governing_per_case({}, component="longitudinal", properties={})
