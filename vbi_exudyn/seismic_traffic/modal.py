"""Modal explanation: bridge-alone vs coupled vehicle-bridge modes, in-/out-of-phase classification,
participation factors and effective modal masses, modal damping, spectral demand at each mode's
own period and damping, and the governing mode per case.

Definitions (Chopra, "Dynamics of Structures", 5th ed., §13.1-13.2; Eurocode 8-1 §4.3.3.3.1):
participation factor Γ_n = φ_nᵀ M r / φ_nᵀ M φ_n (φ_n scaled to a unit largest component), effective
modal mass M*_n = (φ_nᵀ M r)² / φ_nᵀ M φ_n, r the influence vector of a rigid ground translation
(longitudinal ``x`` or vertical ``y``), ratio M*_n / rᵀ M r; the modal damping ratio ζ_n of the
complex mode of Exudyn's linearised damped system that belongs to mode n
(:func:`vbi_exudyn.engine.participation.modal_properties`). Limits: linear, about the static state
(yielding hinges and sliding bearings change both periods and damping during the record);
uniform support excitation.
"""
from __future__ import annotations

import math

import numpy as np

import vbi_exudyn as vx


def two_dof_closed_form(m_b: float, k_b: float, m_v: float, k_v: float) -> np.ndarray:
    """Frequencies [Hz] (ascending) of one bridge mode (generalised m_b, k_b, unit mode value under the
    vehicle) carrying a sprung mass m_v on k_v:
    m_b m_v w^4 - [(k_b + k_v) m_v + k_v m_b] w^2 + k_b k_v = 0."""
    a = m_b * m_v
    B = (k_b + k_v) * m_v + k_v * m_b
    disc = math.sqrt(B * B - 4.0 * a * k_b * k_v)
    hi = (B + disc) / (2.0 * a)
    lo = k_b * k_v / (a * hi)
    return np.sqrt([lo, hi]) / (2.0 * math.pi)


def _deck_vector(sh, j):
    return np.concatenate([sh["deck/ux"][:, j], sh["deck/uy"][:, j]])


def classify(sh: dict, j: int, vehicles) -> dict:
    """Phase of the vehicles against the deck in mode ``j``.

    Vertical: sign of body uy times the mean deck uy under the axles; longitudinal: sign of
    body ux times the deck ux (interpolated at the mean axle x). Each vehicle votes with the
    weight m * |body motion| * |deck motion|; returns the labels and the weight fractions."""
    xn = sh["deck_x_nodes"]
    out = {}
    for comp in ("vertical", "longitudinal"):
        w_in = w_out = 0.0
        for v in vehicles:
            nm = v.name
            axles = [k for k in sh if k.startswith(f"vehicle/{nm}/axle") and k.endswith("/deck_uy")]
            if not axles:
                continue
            if comp == "vertical":
                body = sh[f"vehicle/{nm}/body/uy"][j]
                deck = float(np.mean([sh[a][j] for a in axles]))
            else:
                body = sh[f"vehicle/{nm}/body/ux"][j]
                xa = float(np.mean([sh[a.replace("deck_uy", "x")] for a in axles]))
                deck = float(np.interp(xa, xn, sh["deck/ux"][:, j]))
            w = v.total_mass * abs(body) * abs(deck)
            if body * deck >= 0:
                w_in += w
            else:
                w_out += w
        tot = w_in + w_out
        out[comp] = ("none" if tot <= 1e-30 else ("in-phase" if w_in >= w_out else "out-of-phase"))
        out[f"{comp}_in_phase_fraction"] = float(w_in / tot) if tot > 1e-30 else float("nan")
    return out


PROPERTY_KEYS = ("gamma_x", "gamma_y", "meff_x_ratio", "meff_y_ratio", "zeta", "f_damped_hz", "damping_match")


def _properties(model, n: int, damping: bool = True):
    """(per-mode dicts of PROPERTY_KEYS, totals) of a compiled model's lowest ``n`` modes; the totals
    also hold the ``frequencies`` [Hz]."""
    p = model.modal_properties(n, damping=damping)
    rows = []
    for i in range(len(p["frequencies"])):
        rows.append({"gamma_x": float(p["gamma_x"][i]), "gamma_y": float(p["gamma_y"][i]),
                     "meff_x_ratio": float(p["meff_x"][i] / p["mass_x"]),
                     "meff_y_ratio": float(p["meff_y"][i] / p["mass_y"]), "zeta": float(p["zeta"][i]),
                     "f_damped_hz": float(p["f_damped_hz"][i]), "damping_match": float(p["damping_match"][i])})
    tot = {"mass_x_kg": p["mass_x"], "mass_y_kg": p["mass_y"], "complete_x_ratio": p["complete_x"] / p["mass_x"],
           "complete_y_ratio": p["complete_y"] / p["mass_y"], "n_modes": len(rows),
           "captured_x_ratio": float(np.sum(p["meff_x"]) / p["mass_x"]),
           "captured_y_ratio": float(np.sum(p["meff_y"]) / p["mass_y"])}
    return rows, dict(tot, frequencies=p["frequencies"])


def modal_comparison(bridge_scenario: vx.Scenario, coupled_scenario: vx.Scenario, n_bridge: int = 6,
                     n_coupled: int = 40) -> dict:
    """Bridge-alone modes and the coupled modes (vehicles at their positions), each coupled mode
    matched to the bridge mode with the largest MAC of the deck components and classified.

    Every row also carries the participation factors ``gamma_x``/``gamma_y``, the effective
    modal mass ratios ``meff_x_ratio``/``meff_y_ratio``, the modal damping ``zeta`` (see the
    module docstring) and ``f_damped_hz``; ``mass_participation`` holds the totals (rᵀ M r and
    the fraction of it the listed modes capture) of ``bridge`` and ``coupled``; ``shapes`` the
    deck and vehicle components of every coupled mode (for :func:`partner_modes`)."""
    bm = vx.compile_scenario(bridge_scenario)
    cm = vx.compile_scenario(coupled_scenario)
    b = bm.mode_shapes(n_bridge)
    c = cm.mode_shapes(n_coupled)
    bprop, btot = _properties(bm, n_bridge)
    cprop, ctot = _properties(cm, n_coupled)
    btot.pop("frequencies")
    ctot.pop("frequencies")
    vehicles = [p.vehicle for p in coupled_scenario.vehicles]
    bridge = [{"mode": i + 1, "f_hz": float(f), "T_s": 1.0 / float(f), "kind": k, **bprop[i]}
              for i, (f, k) in enumerate(zip(b["frequencies"], b["kinds"]))]
    Bv = [_deck_vector(b, i) for i in range(len(bridge))]
    coupled = []
    for j, (f, k) in enumerate(zip(c["frequencies"], c["kinds"])):
        dv = _deck_vector(c, j)
        macs = [float((bv @ dv) ** 2 / max((bv @ bv) * (dv @ dv), 1e-300)) for bv in Bv]
        i = int(np.argmax(macs))
        sh = c["shares"][j]
        row = {"mode": j + 1, "f_hz": float(f), "T_s": 1.0 / float(f), "kind": k,
               "bridge_mode": i + 1, "mac": macs[i], "bridge_f_hz": bridge[i]["f_hz"],
               "deck_share": float(sh.get("deck_vertical", 0.0) + sh.get("deck_axial", 0.0))}  # kinetic-energy share
        row.update(classify(c, j, vehicles))
        row.update(cprop[j])
        coupled.append(row)
    return {"bridge": bridge, "coupled": coupled, "mass_participation": {"bridge": btot, "coupled": ctot},
            "shapes": _shape_data(c, vehicles)}


def _shape_data(sh: dict, vehicles) -> dict:
    """Deck and vehicle-body components of every mode (JSON-ready lists, modes as columns)."""
    out = {"deck_x": [float(x) for x in sh["deck_x_nodes"]], "deck_ux": sh["deck/ux"].T.tolist(),
           "deck_uy": sh["deck/uy"].T.tolist(), "vehicles": []}
    for v in vehicles:
        nm = v.name
        axles = [k for k in sh if k.startswith(f"vehicle/{nm}/axle") and k.endswith("/x")]
        if not axles:
            continue
        out["vehicles"].append({"name": nm, "x": float(np.mean([sh[a] for a in axles])),
                                "ux": [float(u) for u in sh[f"vehicle/{nm}/body/ux"]],
                                "uy": [float(u) for u in sh[f"vehicle/{nm}/body/uy"]]})
    return out


def governing_mode(rows: list, component: str = "x") -> dict:
    """The row with the largest effective modal mass ratio in ``component`` ('x' longitudinal,
    'y' vertical)."""
    if component not in ("x", "y"):
        raise vx.SpecError("modal.component", component, "must be 'x' (longitudinal) or 'y' (vertical)")
    if not rows:
        raise vx.SpecError("modal.rows", rows, "no modes")
    return max(rows, key=lambda r: r[f"meff_{component}_ratio"])


def partner_modes(result: dict, component: str = "x", mac_min: float = 0.8) -> dict:
    """The in-phase and the out-of-phase partner of the coupled system's governing mode.

    The governing coupled mode (largest M*_n in ``component``) is one partner; the other is the
    coupled mode of the opposite phase class (:func:`classify`, longitudinal for 'x', vertical
    for 'y') whose deck shape matches the same bridge mode (MAC >= ``mac_min``) with the largest
    deck kinetic-energy share (the vehicle mode that carries the most deck motion of that
    shape). Returns ``{"in-phase":
    row or None, "out-of-phase": row or None, "component": ...}``."""
    comp = "longitudinal" if component == "x" else "vertical"
    g = governing_mode(result["coupled"], component)
    out = {"in-phase": None, "out-of-phase": None, "component": comp}
    if g[comp] not in ("in-phase", "out-of-phase"):  # no vehicle moves in this mode: no partner
        out["in-phase"] = g
        return out
    other = "out-of-phase" if g[comp] == "in-phase" else "in-phase"
    cands = [r for r in result["coupled"] if r[comp] == other and r["bridge_mode"] == g["bridge_mode"]
             and r["mode"] != g["mode"] and r["mac"] >= mac_min]
    out[g[comp]] = g
    out[other] = max(cands, key=lambda r: r["deck_share"], default=None)
    return out


def case_properties(scenarios: dict, n: int = 40, captured: float = 0.9) -> dict:
    """case name -> (per-mode property rows, frequencies [Hz]) of each scenario's lowest modes: at
    least ``n``, doubled until they capture ``captured`` of the total mass in both directions
    (EN 1998-1 §4.3.3.3.1's 90 %), so that dense vehicle modes below the governing deck mode do
    not hide it; one compile per case (pass it to :func:`governing_per_case` for several
    components)."""
    out = {}
    for case, sc in scenarios.items():
        m = vx.compile_scenario(sc)
        k = n
        while k < m.n_coordinates:  # widen on the undamped modes only (cheap), then damp once
            _, tot = _properties(m, k, damping=False)
            if min(tot["captured_x_ratio"], tot["captured_y_ratio"]) >= captured:
                break
            k = min(2 * k, m.n_coordinates)
        prop, tot = _properties(m, k)
        out[case] = (prop, np.asarray(tot["frequencies"], dtype=float))
    return out


def governing_per_case(scenarios: dict, component: str = "x", n: int = 40, properties: dict = None) -> list:
    """Period shift and damping change of the governing mode per case.

    ``scenarios``: case name -> Scenario (the first is the reference, e.g. the bridge alone);
    ``properties``: :func:`case_properties` of them, if already computed. Returns one row per
    case: mode, T_s, zeta, gamma, meff ratio of the governing mode (largest M*_n in
    ``component``), and ``T_shift`` = T/T_ref - 1, ``zeta_change`` = ζ - ζ_ref."""
    if component not in ("x", "y"):
        raise vx.SpecError("modal.component", component, "must be 'x' (longitudinal) or 'y' (vertical)")
    props = properties if properties is not None else case_properties(scenarios, n)
    rows = []
    for case in scenarios:
        prop, f = props[case]
        i = max(range(len(prop)), key=lambda k: prop[k][f"meff_{component}_ratio"])
        rows.append({"case": case, "mode": i + 1, "modes_searched": len(prop), "f_hz": float(f[i]), "T_s": 1.0 / float(f[i]),
                     "zeta": prop[i]["zeta"], f"gamma_{component}": prop[i][f"gamma_{component}"],
                     f"meff_{component}_ratio": prop[i][f"meff_{component}_ratio"]})
    ref = rows[0]
    for r in rows:
        r["T_shift"] = r["T_s"] / ref["T_s"] - 1.0
        r["zeta_change"] = r["zeta"] - ref["zeta"]
    return rows


def spectral_demand(records: dict, modes: dict) -> list:
    """Pseudo-spectral acceleration of each record at each mode's own period and damping.

    ``records``: name -> GroundMotion; ``modes``: label -> row (with ``T_s`` and ``zeta``, and
    optionally ``meff_x_ratio``). Returns rows {record, mode, T_s, zeta, psa_g, psa_meff_g}
    (``psa_meff_g`` = M*_n/M × PSa/g: the mode's share of the base shear over the total weight,
    the demand the mode carries). A mode without a damping ratio (overdamped) raises SpecError."""
    from vbi_exudyn.records import response_spectrum

    out = []
    for label, r in modes.items():
        T, z = float(r["T_s"]), float(r["zeta"])
        if not (np.isfinite(z) and 0.0 <= z < 1.0):
            raise vx.SpecError(f"modes[{label}].zeta", z, "needs an underdamped mode (0 <= zeta < 1)")
        for name, gm in records.items():
            psa = float(response_spectrum(gm, [T], z).psa[0]) / 9.80665
            out.append({"record": name, "mode": label, "T_s": T, "zeta": z, "psa_g": psa,
                        "psa_meff_g": psa * float(r.get("meff_x_ratio", np.nan))})
    return out


def bridge_dominated(coupled: list, mac_min: float = 0.8, deck_share_min: float = 0.5) -> list:
    """Coupled modes whose deck shape matches a bridge mode (MAC >= mac_min) and that live mostly in
    the deck (kinetic-energy share deck_share >= deck_share_min), lowest per bridge mode. The
    deck-share criterion keeps vehicle bounce modes, whose small deck motion can have a
    bridge-like shape, out of the table."""
    best = {}
    for r in coupled:
        k = r["bridge_mode"]
        if r.get("deck_share", 1.0) < deck_share_min:
            continue
        if r["mac"] >= mac_min and (k not in best or r["mac"] > best[k]["mac"] + 0.05):
            best[k] = r
    return [best[k] for k in sorted(best)]


def _partner_shapes(result: dict, modes) -> dict:
    """Deck and vehicle components of the listed coupled mode numbers (from ``result['shapes']``)."""
    sh = result.get("shapes")
    if not sh:
        return {}
    out = {}
    for mno in modes:
        j = mno - 1
        out[str(mno)] = {"deck_x": sh["deck_x"], "deck_ux": sh["deck_ux"][j], "deck_uy": sh["deck_uy"][j],
                         "vehicles": [{"name": v["name"], "x": v["x"], "ux": v["ux"][j], "uy": v["uy"][j]}
                                      for v in sh["vehicles"]]}
    return out


def explanation(result: dict, scenarios: dict, records: dict, n: int = 40) -> dict:
    """The modal explanation of one study: partner modes, governing mode per case, spectral demand.

    ``result``: :func:`modal_comparison` of the bridge alone and the coupled (parked) case;
    ``scenarios``: case name -> Scenario for :func:`governing_per_case` (first: the bridge
    alone); ``records``: name -> GroundMotion (as run). Returns ``partners`` (component 'x', 'y'
    -> :func:`partner_modes`), ``partner_shapes`` (mode number -> deck and vehicle components),
    ``governing_per_case`` (longitudinal and vertical rows), ``spectral_demand`` (rows of
    :func:`spectral_demand` for the bridge-alone governing longitudinal mode and both coupled
    partners, each at its own period and damping). Drops the bulky ``result['shapes']``."""
    partners = {c: partner_modes(result, c) for c in ("x", "y")}
    nums = sorted({r["mode"] for p in partners.values() for k, r in p.items() if k != "component" and r})
    out = {"partners": partners, "partner_shapes": _partner_shapes(result, nums),
           "governing_per_case": {}}
    props = case_properties(scenarios, n)
    out["governing_per_case"] = {c: governing_per_case(scenarios, c, n, properties=props) for c in ("x", "y")}
    result.pop("shapes", None)
    modes = {"bridge alone, governing": governing_mode(result["bridge"], "x")}
    for k in ("in-phase", "out-of-phase"):
        r = partners["x"][k]
        if r is not None and np.isfinite(r["zeta"]):
            modes[f"coupled {k} partner (mode {r['mode']})"] = r
    out["spectral_demand"] = spectral_demand(records, modes) if records else []
    return out
