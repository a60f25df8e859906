"""3D reference urban highway viaduct (SI units): the 2D reference viaduct
(models/reference_viaduct.py: 3 x 30 m continuous steel-girder deck on two single-column RC piers
with yielding base hinges) with torsion, transverse bending, two bearings per support line and
two lanes.

Sources of the numbers
----------------------
Everything the 2D model has is taken unchanged from ``models/reference_viaduct.py`` (itself the
project's representative values): spans, E, I (vertical), A, mass, 2 % deck damping, piers
(H = 10 m, D = 2.2 m, cracked EI, cap 100 t, 3 % damping) and the bilinear base hinge
(My = 9.0e7 N m, k0 = EI / (0.5 D), b = 0.02), seat length 0.6 m, and the bearing layout
(fixed on P1, movable elsewhere).

**Transverse and torsional values are representative values chosen here**, not from a
publication:

* carriageway width 10.5 m; lanes 3.5 m wide at z = -1.75 m (``L1``, towards +x) and +1.75 m
  (``L2``, towards -x): Japanese traffic keeps left;
* lateral bending I_lateral = 4.0 m^4 (steel girders plus the composite slab, transformed);
* St Venant torsion J = 0.025 m^4 with G = 7.9e10 Pa (open two-girder section stiffened by the
  slab);
* torsional mass inertia m b^2 / 12 with b = 10.5 m;
* two bearings per support line at z = +-2.5 m; movable bearings are guided (free in x only);
* pier transverse hinge = longitudinal hinge (circular column); pier torsion G J_col with
  J_col = pi D^4 / 32, 50 % cracked; cap inertia of a 10 x 2.5 x 2 m block of 100 t.

The piers are the spatial substructure's flexible ANCF columns (``PierSpec(kind='flexible')`` under a
``DeckSpec(space='spatial')``).
"""
from __future__ import annotations

import dataclasses
import importlib.util
import math
import os

import vbi_exudyn as vx
from vbi_exudyn.hysteresis import Bilinear


def _reference_2d():
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "reference_viaduct.py")
    spec = importlib.util.spec_from_file_location("vbi_models_reference_viaduct", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


RV2D = _reference_2d()
SPANS = RV2D.SPANS
DECK = RV2D.DECK
PIER = RV2D.PIER
TRANSVERSE = {"width": 10.5, "I_lateral": 4.0, "J": 0.025, "G": 7.9e10, "lane_width": 3.5, "lane_offset": 1.75,
              "bearing_z": 2.5, "cap_block": (10.0, 2.5, 2.0)}
LAYOUTS = ("fixed_movable",)


def deck(*, elements_per_span: int = 20, supports=None, pier_elements: int = 8, My: float = PIER["My"],
         cap_rotary_inertia: bool = True) -> vx.DeckSpec:
    """The spatial deck on its piers and bearings (:func:`supports`, or ``supports`` given)."""
    d, t = DECK, TRANSVERSE
    m = d["mass_per_length"]
    if supports is None:
        supports = globals()["supports"](pier_elements=pier_elements, My=My, cap_rotary_inertia=cap_rotary_inertia)
    return vx.DeckSpec(space="spatial", spans=SPANS, EI=d["E"] * d["I"], EI_lateral=d["E"] * t["I_lateral"],
                       GJ=t["G"] * t["J"], EA=d["E"] * d["A"], mass_per_length=m, torsional_inertia=m * t["width"] ** 2 / 12.0,
                       width=t["width"], damping_ratio=d["damping_ratio"], elements_per_span=elements_per_span,
                       lanes=(vx.Lane(name="L1", offset_z=-t["lane_offset"], width=t["lane_width"]),
                              vx.Lane(name="L2", offset_z=t["lane_offset"], width=t["lane_width"])),
                       supports=supports, name="viaduct_3d")


def pier(*, elements: int = 8, My: float = PIER["My"], cap_rotary_inertia: bool = True, name=None) -> vx.PierSpec:
    """A spatial pier; ``cap_rotary_inertia=False`` drops the cap's rotary inertia (the 2D model has none)."""
    p = PIER
    I = math.pi * p["D"] ** 4 / 64.0
    A = math.pi * p["D"] ** 2 / 4.0
    EI = p["cracked"] * p["Ec"] * I
    G = p["Ec"] / (2 * 1.2)
    J = p["cracked"] * math.pi * p["D"] ** 4 / 32.0
    a, b, c = TRANSVERSE["cap_block"]  # z, x, y extents of the cap block
    mc = p["cap_mass"]
    cap_inertia = (mc * (a**2 + c**2) / 12, mc * (a**2 + b**2) / 12, mc * (b**2 + c**2) / 12) if cap_rotary_inertia else (0.0,) * 3
    hinge = Bilinear(k0=EI / (p["Lp_over_D"] * p["D"]), My=My, b=p["b"])
    return vx.PierSpec(height=p["H"], EI=EI, EA=p["Ec"] * A, mass_per_length=p["density"] * A, cap_mass=mc,
                       cap_inertia=cap_inertia, torsional_inertia_per_length=p["density"] * math.pi * p["D"] ** 4 / 32.0,
                       hinge_transverse=hinge, hinge=Bilinear(k0=hinge.k0, My=My, b=p["b"]), kind="flexible",
                       EI_transverse=EI, GJ=G * J, elements=elements, damping_ratio=p["damping_ratio"], name=name)


def supports(*, pier_elements: int = 8, My: float = PIER["My"], cap_rotary_inertia: bool = True):
    """The four support lines: two bearings each at z = +-2.5 m (guided movable on A1, P2, A2, fixed on P1)."""
    e = TRANSVERSE["bearing_z"]
    seat = RV2D.SEAT_LENGTH
    z = (-e, e)
    mov = dict(mu=0.0, free="x", seat_length=seat, bearing_offsets=z)
    kw = dict(elements=pier_elements, My=My, cap_rotary_inertia=cap_rotary_inertia)
    return (vx.movable_bearing(name="A1", **mov),
            vx.fixed_bearing(name="P1", bearing_offsets=z, pier=pier(name="P1", **kw)),
            vx.movable_bearing(name="P2", pier=pier(name="P2", **kw), **mov),
            vx.movable_bearing(name="A2", **mov))


def natural_frequencies(n: int = 8, **kw):
    """[(frequency Hz, kind)] of the 3D bridge alone about its static state."""
    sc = vx.Scenario(deck=deck(**kw), duration=0.01, dt=0.005, name="modes_3d")
    m = vx.compile_scenario(sc).modes(n)
    return list(zip(m.frequencies, m.kinds))


# --------------------------------------------------------------------- the designed viaduct, spatial
#: lanes of the spatial designed viaduct: ``2`` = the two 3.5 m lanes of :func:`deck` (L1 towards +x at
#: z = -1.75 m, L2 towards -x at +1.75 m, the planar study's ``models/traffic.py`` LANES); ``4`` = four
#: 2.625 m queue lanes across the 10.5 m carriageway (L1, L2 towards +x at z = -3.94, -1.31 m; L3, L4
#: towards -x at +1.31, +3.94 m; the planar LANES_4 of the mass sweep). The 4-lane packing is a
#: representative congested queue four abreast (trucks 2.5 m wide fit), not a marked lane layout.
JRA_LANES = {2: (("L1", -1.75, 3.5), ("L2", 1.75, 3.5)),
             4: (("L1", -3.9375, 2.625), ("L2", -1.3125, 2.625), ("L3", 1.3125, 2.625), ("L4", 3.9375, 2.625))}


def jra_spatial_pier(planar: vx.PierSpec) -> vx.PierSpec:
    """A designed pier of :func:`vbi_exudyn.reference_bridge.jra_pier` with its spatial fields: the
    circular column has the same section about both axes, so the transverse hinge is the
    longitudinal law (``hinge_transverse = hinge``, two uncoupled laws; the coupled
    ``CircularBilinear`` would need a bilinear law) and ``EI_transverse = EI``; torsion
    ``GJ = G J`` with G = E_c / 2.4 and J = pi D^4 / 32 halved for cracking (as :func:`pier`); the
    cap's rotary inertia of the 10 x 2.5 x 2 m block of :data:`TRANSVERSE`. D is recovered from the
    pier's mass per length (RC density of the design)."""
    from vbi_exudyn.reference_bridge import JRA_PIER

    rho = JRA_PIER["density"]
    D = math.sqrt(4.0 * planar.mass_per_length / (rho * math.pi))
    G = planar.EA / (math.pi * D ** 2 / 4.0) / 2.4
    J = 0.5 * math.pi * D ** 4 / 32.0
    a, b, c = TRANSVERSE["cap_block"]
    mc = planar.cap_mass
    return dataclasses.replace(planar, hinge_transverse=planar.hinge, EI_transverse=planar.EI, GJ=G * J,
                               cap_inertia=(mc * (a**2 + c**2) / 12, mc * (a**2 + b**2) / 12, mc * (b**2 + c**2) / 12),
                               torsional_inertia_per_length=rho * math.pi * D ** 4 / 32.0)


def jra_deck(layout: str = "jra_fixed_movable", *, elements_per_span: int = 10, pier_elements: int = 4,
             lanes: int = 2, mu=None, hinge_law: str = "takeda") -> vx.DeckSpec:
    """The designed ``'jra_fixed_movable'`` viaduct of :mod:`vbi_exudyn.reference_bridge` as a spatial
    model: the same deck (m, EI, EA, 2 % deck damping), the same designed piers (Takeda hinges with
    their JRA capacities, :func:`jra_spatial_pier`) and bearings (fixed on P1, steel movable with
    Coulomb friction mu = 0.10 elsewhere, 0.85 m abutment seats), plus the transverse values of
    :data:`TRANSVERSE` (I_lateral, J, torsional inertia, width, two bearings per line at z = +-2.5 m;
    representative values chosen here, module docstring). Movable bearings are guided (free in x,
    held in z), the usual pre-1995 Japanese layout with transverse stoppers / shear keys.

    Differences from the planar model, all because the spatial model does not build them yet
    (``vbi_exudyn.engine.three_d``; each would be a SpecError): no movement limit / longitudinal
    stopper on the movable bearings (planar: 0.30 m); no Rayleigh ``DampingSpec`` (use the members'
    stiffness-proportional damping: the deck's 2 % at its first vertical frequency and the piers'
    2 % at their cantilever frequencies, which leaves far less than 2 % at the sliding T1); a
    straight (not cambered) deck. ``lanes``: 2 or 4 (:data:`JRA_LANES`). ``mu``: the movable
    bearings' friction (default the JRA design value).
    """
    from vbi_exudyn import reference_bridge as RB

    if layout != "jra_fixed_movable":
        raise vx.SpecError("layout", layout, "only 'jra_fixed_movable' has a spatial version (rubber bearings are "
                           "planar only so far)")
    if lanes not in JRA_LANES:
        raise vx.SpecError("lanes", lanes, f"must be one of {tuple(JRA_LANES)}")
    planar = RB.viaduct(layout, elements_per_span=elements_per_span, pier_elements=pier_elements,
                        hinge_law=hinge_law, mu=RB.MU_MOVABLE if mu is None else mu)
    e = TRANSVERSE["bearing_z"]
    sup = []
    for s in planar.supports:
        kw = dict(bearing_offsets=(-e, e))
        if s.pier is not None:
            kw["pier"] = jra_spatial_pier(s.pier)
        if s.kind == "friction":
            kw.update(gap=None, k_stopper=None, transverse="fixed")
        sup.append(dataclasses.replace(s, **kw))
    t = TRANSVERSE
    m = planar.mass_per_length
    E = RB.JRA_DECK["E"]
    return vx.DeckSpec(space="spatial", spans=planar.spans, EI=planar.EI, EA=planar.EA, mass_per_length=m,
                       EI_lateral=E * t["I_lateral"], GJ=t["G"] * t["J"], torsional_inertia=m * t["width"] ** 2 / 12.0,
                       width=t["width"], damping_ratio=planar.damping_ratio, elements_per_span=elements_per_span,
                       lanes=tuple(vx.Lane(name=n, offset_z=z, width=w) for n, z, w in JRA_LANES[lanes]),
                       supports=tuple(sup), camber="none", name=f"viaduct_{layout}_spatial")


# --------------------------------------------------------------------- model-script interface
PARAMETERS = {"elements_per_span": 20, "pier_elements": 8, "duration": 10.0, "dt": 2.0e-3, "pga_scale": 1.0,
              "incidence_deg": 0.0}
QUICK = {"duration": 0.2, "elements_per_span": 6, "pier_elements": 4}


def build(*, elements_per_span, pier_elements, duration, dt, pga_scale, incidence_deg):
    """Bridge alone under the built-in JRA 2017 L2 record: H1 and a second horizontal component (the
    same synthetic, delayed 2.5 s, as a stand-in: no second built-in component exists) and the
    vertical companion."""
    from vbi_exudyn.records import default_record

    pga_scale = vx.errors.check_positive("pga_scale", pga_scale)
    h = default_record("horizontal").scaled(pga_scale)
    h2 = h.delayed(2.5).trimmed(0.0, h.duration)
    v = default_record("vertical").scaled(pga_scale)
    ex = vx.Excitation.uniform(longitudinal=h, transverse=h2, vertical=v, incidence_deg=incidence_deg)
    return vx.Scenario(deck=deck(elements_per_span=elements_per_span, pier_elements=pier_elements),
                       duration=duration, dt=dt, excitation=ex, name="reference_viaduct_3d")


if __name__ == "__main__":
    for f, k in natural_frequencies():
        print(f"  T = {1 / f:7.4f} s  f = {f:8.4f} Hz  {k}")
