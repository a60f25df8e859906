"""Modal explanation: bridge-alone vs coupled vehicle-bridge modes, in-/out-of-phase classification."""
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


def modal_comparison(bridge_scenario: vx.Scenario, coupled_scenario: vx.Scenario, n_bridge: int = 6,
                     n_coupled: int = 40) -> dict:
    """Bridge-alone modes and the coupled modes (vehicles at their positions), each coupled mode
    matched to the bridge mode with the largest MAC of the deck components and classified."""
    b = vx.compile_scenario(bridge_scenario).mode_shapes(n_bridge)
    c = vx.compile_scenario(coupled_scenario).mode_shapes(n_coupled)
    vehicles = [p.vehicle for p in coupled_scenario.vehicles]
    bridge = [{"mode": i + 1, "f_hz": float(f), "T_s": 1.0 / float(f), "kind": k}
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
        coupled.append(row)
    return {"bridge": bridge, "coupled": coupled}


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
