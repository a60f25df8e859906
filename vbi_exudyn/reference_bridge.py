"""Reference urban highway viaduct of the seismic vehicle-bridge study (SI units): data and builder.

This module is the one implementation of the reference viaduct. ``models/reference_viaduct.py`` is
its model script (it re-exports these names), and :func:`vbi_exudyn.defaults.seismic_scenario` (the
built-in default run, ``vbi-exudyn run`` with no script) runs its ``'jra_fixed_movable'`` layout.


A 3-span continuous steel-girder composite deck (3 x 30 m) on two single-column circular RC piers
(H = 10 m) and two abutments, designed to JRA 2017 Level 2, in these layouts (:data:`LAYOUTS`):

* ``'jra_fixed_movable'``: fixed bearing on pier P1, steel movable bearings with Coulomb friction
  (mu = 0.10) and a movement limit with a stopper on P2 and both abutments A1/A2 -- the classic
  pre-1995 Japanese layout;
* ``'jra_lrb'``: lead-rubber bearings (LRB) on every support line (the usual menshin layout of
  Japanese urban viaducts after 1995), the abutment bearings half the pier ones;
* ``'jra_hdr'``: high-damping rubber bearings (HDR) on every support line, same split;
* ``'legacy_fixed_movable'``, ``'legacy_elastomeric'``: the previous reference viaduct, **bit
  identical** (its numbers are the project's representative values, not a design; kept for the
  tests and studies that pin them). The old names ``'fixed_movable'`` and ``'elastomeric'`` are
  aliases of these two (see "Layout names" below).

Sources of every number
-----------------------
Deck (:data:`JRA_DECK`)
    * 3 x 30 m, continuous over the piers (a common urban-expressway steel I-girder unit).
    * m = 12 t/m: the dead load of a ~10 m wide 2-lane urban deck (9 m carriageway), estimated
      here from its parts: RC slab 10 m x 0.24 m x 2.5 t/m^3 = 6.0 t/m; asphalt pavement
      9 m x 0.08 m x 2.3 t/m^3 = 1.7 t/m; 4 steel plate girders with cross beams and stiffeners
      about 3.0 t/m (0.36 m^2 of steel x 7.85 t/m^3 plus ~10 % secondary steel); two RC barriers /
      parapets and kerbs about 1.3 t/m -- 12.0 t/m.  Representative, not one real bridge.
    * EI: chosen so that the first vertical frequency is f1 = 3.5 Hz, inside the band of
      EN 1991-2:2003 §6.4.4 Fig. 6.10 for L = 30 m (lower limit 23.58 L^-0.592 = 3.15 Hz, upper
      limit 94.76 L^-0.748 = 7.44 Hz; the legacy deck had 7.2 Hz, about the upper limit). For three
      equal continuous spans f1 is the simply-supported span frequency (pi/L)^2 sqrt(EI/m)/(2 pi),
      so EI = m (2 pi f1)^2 (L/pi)^4 = 4.83e10 N m^2, i.e. I = 0.236 m^4 of steel (E = 2.05e11 Pa):
      four composite girders of about 1.7 m depth (L/18) with ~0.06 m^4 each.  f1 is pinned in
      ``tests/test_reference_models.py``.
    * EA = E A_t with the transformed composite area A_t = 0.36 m^2 steel + 2.4 m^2 slab / n
      (n = E_s/E_c = 7) = 0.70 m^2: EA = 1.44e11 N.
Piers (:func:`jra_pier`)
    * Single circular RC columns, H = 10 m (base to bearing), f'c = 30 MPa, SD345 (f_y = 345 MPa),
      cover 0.1 m to the bar centres, D51 longitudinal bars, volumetric hoop ratio 0.8 %,
      RC density 2.5 t/m^3, cap (and bearing) mass 100 t.
    * Longitudinal steel designed by :func:`vbi_exudyn.sections.design_pier` to JRA 2017 Part V
      Level 2, Type II ground motion, ground type II, bridge class B (the smallest rho with
      P_a >= khc W; see that function for the JRA simplifications), axial load the dead load at
      the base (interior reaction of three equal continuous spans 1.1 w L = 396 t + cap + column):
      D = 2.2 m for its tributary 30 m of deck (360 t) + 100 t cap -> rho = 2.65 %, M_N = 33.8 MN m;
      the fixed pier P1 of ``jra_fixed_movable`` carries the inertia of the whole 1080 t deck and
      needs D = 3.0 m -> rho = 2.48 %, M_N = 79.5 MN m.  The designed ratios are stored in
      :data:`DESIGNED_RHO` (re-derived by design_pier in the tests) so that building the viaduct
      needs one moment-curvature analysis per pier, not a design.
    * P2 of ``jra_fixed_movable`` (movable bearing) is the D = 2.2 m pier designed for its
      tributary mass: longitudinally it only takes the friction force, but transversely (not
      modelled here) it carries its tributary deck, which is what sizes it.
    * Piers of the isolated layouts: the D = 2.2 m pier designed for its tributary mass as a
      conventional pier.  Simplification: JRA's isolated-bridge (menshin) design would use the
      isolated period, the bearings' damping (c_E) and a smaller ductility demand on the pier
      (its "mu_a" capped so that the pier stays nearly elastic); here the same non-isolated
      design is kept, which makes the isolated piers on the strong side.
    * Base hinge: :func:`vbi_exudyn.sections.hinge_from_section` (Priestley, Calvi & Kowalsky 2007
      plastic-hinge length and drifts), ``'takeda'`` by default in :func:`viaduct` (``'bilinear'``
      on request; the built-in default run uses ``'bilinear'`` without degradation for speed, see
      :func:`vbi_exudyn.defaults.seismic_scenario`), with
      the :class:`~vbi_exudyn.hysteresis.Degrading` wrapper beyond the ultimate rotation
      (Haselton et al. 2016 post-capping rotation), and the :class:`~vbi_exudyn.PierCapacity`
      so that ``Results.meta["piers"]`` reports drift, displacement ductility and damage state.
Bearings
    * Fixed bearing on P1 (``jra_fixed_movable``): pinned, i.e. the bearing and its shear key are
      idealised rigid and elastic (no key failure).
    * Steel movable bearings: ``vx.movable_bearing`` with mu = 0.10 (the project's JRA design value
      :data:`vbi_exudyn.specs.deck.MU_STEEL_MOVABLE`; PTFE/stainless 0.05-0.15, Constantinou et al.
      1990), movement limit :data:`MOVEMENT_LIMIT` = 0.30 m (chosen here as a representative
      Level 2 movement allowance: the fixed pier's top moves 0.14-0.18 m under the built-in
      record, plus a margin), beyond it a stopper of the default stiffness EA / deck length
      (Maison & Kasai 1992, the usual impact-spring stiffness).
    * Seat length at the abutments (the girder ends): ``vx.jra_seat_length(30)`` = 0.7 + 0.005 x 30
      = 0.85 m (JRA 2017 Part V minimum S_EM). Over P1 and P2 the girder is continuous: no girder
      end, no seat clause, no seat check.
    * LRB (per pier line, the abutments half): G = 1.2 MPa (JRA grade G12), rubber area
      1.16 m^2, total rubber thickness t_r = 0.22 m, lead area 0.053 m^2 (lead yield stress
      10 MPa -> Q_d = 0.53 MN = 15 % of the 360 t tributary weight), K1/K2 = 6.5 (PWRI 1992):
      K2 = 6.33e6 N/m, K1 = 4.11e7 N/m (numbers proposed by the project's bearing work; shear
      strain capacity 250 %, JRA Level 2).
    * HDR (per pier line, the abutments half): A = 1.54 m^2, t_r = 0.22 m, equivalent
      G = 1.2 MPa and damping h = 0.20 at the design strain 175 % (a typical HDR grade; values
      proposed by the project's bearing work, not one maker's catalogue).
Damping (:func:`damping`)
    ``vx.DampingSpec(ratio=0.02)``: Rayleigh relative to the ground, 2 % at T1 and at the first
    deck-vertical mode (calibrated on the modes of the bridge alone).  For ``'jra_fixed_movable'``
    the initial-stiffness modes have the friction bearings stuck (T1 = 0.19 s), so the classical
    two-frequency form is used instead at the sliding T1 = 0.546 s (1.83 Hz, movable bearings
    free) and the first vertical mode 3.5 Hz (:data:`FIXED_MOVABLE_DAMPING_FREQUENCIES`).  For the
    isolated layouts the calibration mode is T1 with the rubber bearings' initial stiffness K1
    (0.72 s LRB, 0.76 s HDR); at the effective isolated period (about 1.4 s) the mass term gives
    about 3 %, on top of the bearings' hysteresis.  Member damping of JRA 2017 Part V (quoted from memory by the project, not
    checked against the code text): steel superstructure 0.02; RC pier 0.02 when its hysteresis
    is modelled explicitly (here it is, by the base hinge); bearings: their hysteresis is modelled
    (LRB/HDR loops, friction), so no viscous term is added for them.

Legacy bridge (:data:`LEGACY_DECK`, :data:`LEGACY_PIER`; project-chosen representative values, not a design)
    * deck: 3 x 30 m continuous steel girder, E = 2.05e11 Pa, I = 1.0 m^4, A = 0.5 m^2, 12 t/m,
      f1 = 7.2 Hz, 2 % stiffness-proportional damping;
    * piers: single RC columns, H = 10 m, D = 2.2 m, E_c = 2.5e10 Pa with 50 % cracked stiffness,
      2.5 t/m^3, 100 t cap, 3 % damping; bilinear base hinges k0 = EI_cr / L_p with L_p = 0.5 D,
      My = 9.0e7 N m (chosen so that the hinges yield under the built-in record; a D = 2.2 m
      column with 1-3 % steel has about 16-35 MN m), 2 % hardening, no capacity checks;
    * bearings: fixed on P1, frictionless movable on P2 and the abutments, 0.6 m seats (layout
      ``'legacy_fixed_movable'``); or linear elastomeric bearings, 4 x 0.6 m x 0.6 m per line,
      t_r = 0.10 m, G = 1.0 MPa, 2 % viscous (``'legacy_elastomeric'``).
    Their governing mode T1 = 1.22 s has only 0.6-0.74 % damping (issue 14): kept for the tests,
    benchmarks and studies that pin its numbers, not for new conclusions.

Layout names
------------
The old names ``'fixed_movable'`` and ``'elastomeric'`` keep meaning the legacy bridge, and
:func:`viaduct`'s and the model script's default layout stays ``'fixed_movable'`` (legacy;
:func:`vbi_exudyn.defaults.default_viaduct` builds the same legacy bridge): the
tests and studies that use them (``tests/test_solver_robustness.py`` pins the quick run,
``tests/test_validity.py`` the legacy seat, ``vbi_exudyn/seismic_traffic``,
``models/studies/traffic_vs_bridge_alone.py``, ``models/reference_viaduct_3d.py``) stay
bit-identical.  Pass ``layout='jra_fixed_movable'`` (or ``'jra_lrb'``, ``'jra_hdr'``) for the
designed bridge.

Response under the built-in JRA L2 Type II record (measured, 20 s, dt = 2 ms, 10 elements/span,
Takeda hinges, :func:`damping`; horizontal only)
----------------------------------------------------------------------------------------------
* ``jra_fixed_movable``: P1 drift 1.36 % (displacement ductility 2.79 of an allowable 4.26,
  "yielded"), P2 elastic (0.39 %), movable bearings 0.14 m (< 0.30 m limit, < 0.85 m seat), no
  validity flag; 1.5 ms/step.
* ``jra_lrb``: bearings 0.43 m at the abutments (197 % shear strain < 250 %), 0.38 m on the piers;
  piers just yield (ductility 1.10); no validity flag.
* ``jra_hdr``: bearings 0.24 m (110 %), piers ductility 1.11; no validity flag.
* Built-in default run (:func:`vbi_exudyn.defaults.seismic_scenario`: ``jra_fixed_movable`` with 6
  trucks at 60 km/h, horizontal + vertical record, 20 s, dt = 1 ms, 10 elements/span), measured:
  bilinear hinges (the default) P1 drift 1.80 % (ductility 3.71, residual drift 0.99 %), movable
  bearings 0.18-0.19 m; Takeda hinges P1 drift 1.37 % (ductility 2.82, residual 0.13 %), bearings
  0.14-0.15 m; P2 elastic, no validity flag in both.
* Against an independent OpenSeesPy model (``tests/test_reference_viaduct_vs_opensees.py``, bilinear
  hinges) the peaks agree within 0.2 % (LRB, friction as Steel01) and within 0.8 % with
  flatSliderBearing, except the friction-loaded P2 (+2.6 %, a P-Delta moment of that element).

What it represents / what it does not
-------------------------------------
It represents a typical Japanese urban-expressway steel-girder unit on single RC columns, in the
longitudinal-vertical plane: the deck's bending and axial flexibility, the piers' flexibility
and mass, the flexural plastic hinge at each pier base with its capacity, Coulomb friction,
stoppers and seats of steel bearings, and the hysteresis of rubber isolators.
It does NOT represent:

* the transverse direction, torsion, skew or curvature (2D; see ``reference_viaduct_3d.py``);
* soil-structure interaction: pier bases and abutments are fixed to the ground (no footing or
  pile flexibility, no abutment backfill), and all supports see the same ground motion unless
  the excitation says otherwise;
* shear failure, lap-splice failure, buckling of bars, P-delta in the capacity (flexure only);
* pounding of the deck against the abutment backwalls or parapets, and expansion-joint gaps:
  only the bearings' stoppers limit the movement; the shear key never fails;
* the deck dropping off its seat: passing the seat stops the run ("unseated");
* bearing uplift, axial-load dependence of the rubber bearings, lead heating, temperature, and
  the velocity/pressure dependence of friction;
* the JRA isolated-bridge design of the piers (see Piers above) and the design of the
  abutments, foundations, stoppers and deck for the seismic forces.

Natural periods: :func:`natural_periods` (computed, not assumed; pinned in
``tests/test_reference_models.py``).
"""
from __future__ import annotations

import math
from functools import lru_cache

from .errors import SpecError
from .specs import (DampingSpec, DeckSpec, PierSpec, Scenario, elastomeric_bearing, fixed_bearing,
                    high_damping_rubber_bearing, jra_seat_length, lead_rubber_bearing, movable_bearing)
from .specs.deck import MU_STEEL_MOVABLE

G = 9.80665
SPANS = (30.0, 30.0, 30.0)

# ------------------------------------------------------------------------------- legacy numbers
#: legacy deck (module docstring "Legacy bridge"; f1 = 7.2 Hz)
LEGACY_DECK = {"E": 2.05e11, "I": 1.0, "A": 0.5, "mass_per_length": 12000.0, "damping_ratio": 0.02}
#: legacy piers (My chosen so that the hinges yield; not a designed capacity)
LEGACY_PIER = {"H": 10.0, "D": 2.2, "Ec": 2.5e10, "cracked": 0.5, "density": 2500.0, "cap_mass": 1.0e5,
               "damping_ratio": 0.03, "My": 9.0e7, "Lp_over_D": 0.5, "b": 0.02}
#: legacy seat length [m]
LEGACY_SEAT_LENGTH = 0.6
#: legacy linear elastomeric bearings (per support line)
LEGACY_ELASTOMERIC = {"bearings_per_line": 4, "side": 0.6, "rubber_thickness": 0.10, "G": 1.0e6, "damping_ratio": 0.02}

# ------------------------------------------------------------------------------- designed bridge
#: deck of the designed layouts (module docstring "Deck")
JRA_DECK = {"E": 2.05e11, "f1": 3.5, "mass_per_length": 12000.0, "A_transformed": 0.70, "damping_ratio": 0.02}
#: RC pier template (module docstring "Piers")
JRA_PIER = {"H": 10.0, "fc": 30.0e6, "fy": 345.0e6, "cover": 0.10, "rho_trans": 0.008, "bar_diameter": 0.051,
            "density": 2500.0, "cap_mass": 1.0e5, "eq_type": "II", "ground": "II", "bridge_class": "B"}
#: longitudinal steel ratio found by vbi_exudyn.sections.design_pier, keyed (D [m], tributary deck mass [kg])
#: (re-derived in tests/test_reference_models.py)
DESIGNED_RHO = {(2.2, 360.0e3): 0.026484375, (3.0, 1080.0e3): 0.024765625}
#: friction coefficient of the steel movable bearings (JRA design value, vbi_exudyn.specs.deck)
MU_MOVABLE = MU_STEEL_MOVABLE
#: movement limit of the steel movable bearings [m] (module docstring "Bearings")
MOVEMENT_LIMIT = 0.30
LRB = {"G": 1.2e6, "rubber_thickness": 0.22, "rubber_area": 1.16, "lead_area": 0.053}
HDR = {"G": 1.2e6, "rubber_thickness": 0.22, "rubber_area": 1.54, "damping_ratio": 0.20, "design_strain": 1.75}
#: target damping ratio (module docstring "Damping")
DAMPING_RATIO = 0.02
#: calibration frequencies [Hz] of the Rayleigh damping of 'jra_fixed_movable': the sliding T1 = 0.546 s
#: (natural_periods('jra_fixed_movable', mu=0)) and the first vertical mode (pinned in the tests)
FIXED_MOVABLE_DAMPING_FREQUENCIES = (1.83, 3.5)

LEGACY_LAYOUTS = ("legacy_fixed_movable", "legacy_elastomeric")
JRA_LAYOUTS = ("jra_fixed_movable", "jra_lrb", "jra_hdr")
#: old names -> legacy layouts
ALIASES = {"fixed_movable": "legacy_fixed_movable", "elastomeric": "legacy_elastomeric"}
LAYOUTS = ("fixed_movable", "elastomeric") + LEGACY_LAYOUTS + JRA_LAYOUTS


def _resolve(layout: str) -> str:
    if layout not in LAYOUTS:
        raise SpecError("viaduct.layout", layout, f"must be one of {LAYOUTS}")
    return ALIASES.get(layout, layout)


# ------------------------------------------------------------------------------- legacy builders
def elastomeric_kx() -> float:
    """Longitudinal stiffness [N/m] of one support line of legacy elastomeric bearings (G A / t_r)."""
    e = LEGACY_ELASTOMERIC
    return e["bearings_per_line"] * e["G"] * e["side"] ** 2 / e["rubber_thickness"]


def legacy_pier(name: str, *, elements: int = 4, My: float = LEGACY_PIER["My"], kind: str = "flexible") -> PierSpec:
    """Legacy pier (bilinear base hinge with the representative My; module docstring "Legacy bridge")."""
    from .hysteresis import Bilinear

    p = LEGACY_PIER
    I = math.pi * p["D"] ** 4 / 64.0
    A = math.pi * p["D"] ** 2 / 4.0
    EI = p["cracked"] * p["Ec"] * I
    return PierSpec(height=p["H"], EI=EI, EA=p["Ec"] * A, mass_per_length=p["density"] * A,
                    cap_mass=p["cap_mass"], hinge=Bilinear(k0=EI / (p["Lp_over_D"] * p["D"]), My=My, b=p["b"]),
                    kind=kind, elements=elements, damping_ratio=p["damping_ratio"], name=name)


def legacy_viaduct(layout: str = "legacy_fixed_movable", *, elements_per_span: int = 10, pier_elements: int = 4,
                   My: float = LEGACY_PIER["My"], pier_kind: str = "flexible", name=None) -> DeckSpec:
    """The legacy bridge (``'legacy_fixed_movable'`` or ``'legacy_elastomeric'``, or their old names)."""
    lay = _resolve(layout)
    if lay not in LEGACY_LAYOUTS:
        raise SpecError("legacy_viaduct.layout", layout, f"must be one of {LEGACY_LAYOUTS} (or {tuple(ALIASES)})")
    P1 = legacy_pier("P1", elements=pier_elements, My=My, kind=pier_kind)
    P2 = legacy_pier("P2", elements=pier_elements, My=My, kind=pier_kind)
    seat = LEGACY_SEAT_LENGTH
    if lay == "legacy_fixed_movable":
        sup = (movable_bearing(name="A1", seat_length=seat, mu=0.0),
               fixed_bearing(name="P1", pier=P1),
               movable_bearing(name="P2", seat_length=seat, mu=0.0, pier=P2),
               movable_bearing(name="A2", seat_length=seat, mu=0.0))
    else:
        kx = elastomeric_kx()
        M = LEGACY_DECK["mass_per_length"] * sum(SPANS)
        cx = 2.0 * LEGACY_ELASTOMERIC["damping_ratio"] * math.sqrt(4 * kx * M) / 4.0
        sup = tuple(elastomeric_bearing(kx=kx, cx=cx, name=n, pier=p, seat_length=seat)
                    for n, p in (("A1", None), ("P1", P1), ("P2", P2), ("A2", None)))
    d = LEGACY_DECK
    old = {"legacy_fixed_movable": "fixed_movable", "legacy_elastomeric": "elastomeric"}[lay]
    return DeckSpec(spans=SPANS, EI=d["E"] * d["I"], EA=d["E"] * d["A"], mass_per_length=d["mass_per_length"],
                    damping_ratio=d["damping_ratio"], elements_per_span=elements_per_span, supports=sup,
                    name=name or f"viaduct_{old}")


# ------------------------------------------------------------------------------- designed builders
def jra_deck_EI() -> float:
    """EI [N m^2] giving f1 = JRA_DECK['f1'] for the 30 m spans: m (2 pi f1)^2 (L/pi)^4."""
    d = JRA_DECK
    L = SPANS[0]
    return d["mass_per_length"] * (2.0 * math.pi * d["f1"]) ** 2 * (L / math.pi) ** 4


def jra_deck_EA() -> float:
    return JRA_DECK["E"] * JRA_DECK["A_transformed"]


def en1991_2_frequency_band(L: float):
    """(lower, upper) first-bending-frequency limits [Hz] of EN 1991-2:2003 §6.4.4 Fig. 6.10."""
    return 23.58 * L ** -0.592, 94.76 * L ** -0.748


def pier_dead_load(D: float) -> float:
    """Axial dead load at the pier base [N]: interior reaction 1.1 w L of three equal continuous
    spans, the cap and the column."""
    p = JRA_PIER
    Ag = math.pi * D ** 2 / 4.0
    return (1.1 * JRA_DECK["mass_per_length"] * SPANS[0] + p["cap_mass"] + p["density"] * Ag * p["H"]) * G


def pier_section(D: float, rho_long: float = 0.01):
    """The circular RC section of the designed piers (module docstring "Piers")."""
    from .sections import CircularRCSection

    p = JRA_PIER
    return CircularRCSection(diameter=D, cover=p["cover"], fc=p["fc"], fy=p["fy"], rho_long=rho_long,
                             rho_trans=p["rho_trans"], axial_load=pier_dead_load(D), bar_diameter=p["bar_diameter"])


def design(D: float, tributary_mass: float, *, law: str = "bilinear", degrade: bool = True):
    """Re-run the JRA Level 2 design (:func:`vbi_exudyn.sections.design_pier`) of a pier: a PierDesign."""
    from .sections import design_pier

    p = JRA_PIER
    return design_pier(pier_section(D), height=p["H"], superstructure_mass=tributary_mass, cap_mass=p["cap_mass"],
                       eq_type=p["eq_type"], ground=p["ground"], bridge_class=p["bridge_class"], law=law,
                       degrade=degrade, density=p["density"])


@lru_cache(maxsize=16)
def _analysis(D: float, rho: float):
    from .sections import analyse_pier

    p = JRA_PIER
    return analyse_pier(pier_section(D, rho), p["H"], eq_type=p["eq_type"], bridge_class=p["bridge_class"])


def jra_pier(name: str, D: float, tributary_mass: float, *, hinge_law: str = "takeda", degrade: bool = True,
             elements: int = 4) -> PierSpec:
    """A designed pier (:data:`DESIGNED_RHO`) as a PierSpec with its hinge law and PierCapacity."""
    from .sections import pier_from_section

    key = (float(D), float(tributary_mass))
    if key not in DESIGNED_RHO:
        raise SpecError("jra_pier.D", D, f"no stored design for (D, tributary mass) = {key}; "
                           f"known: {sorted(DESIGNED_RHO)} (use design() for others)")
    rho = DESIGNED_RHO[key]
    p = JRA_PIER
    return pier_from_section(pier_section(D, rho), p["H"], cap_mass=p["cap_mass"], name=name, law=hinge_law,
                             elements=elements, damping_ratio=DAMPING_RATIO, density=p["density"], degrade=degrade,
                             analysis=_analysis(key[0], rho))


def _rubber(kind: str, name: str, fraction: float, pier_spec):
    seat = jra_seat_length(SPANS[0]) if pier_spec is None else None
    if kind == "jra_lrb":
        b = LRB
        return lead_rubber_bearing(rubber_area=fraction * b["rubber_area"], rubber_thickness=b["rubber_thickness"],
                                      G=b["G"], lead_area=fraction * b["lead_area"], name=name, pier=pier_spec,
                                      seat_length=seat)
    b = HDR
    return high_damping_rubber_bearing(rubber_area=fraction * b["rubber_area"], rubber_thickness=b["rubber_thickness"],
                                          G=b["G"], damping_ratio=b["damping_ratio"], design_strain=b["design_strain"],
                                          name=name, pier=pier_spec, seat_length=seat)


def _designed(layout, elements_per_span, pier_elements, hinge_law, degrade, mu):
    trib = JRA_DECK["mass_per_length"] * SPANS[0]
    kw = dict(hinge_law=hinge_law, degrade=degrade, elements=pier_elements)
    seat = jra_seat_length(SPANS[0])
    if layout == "jra_fixed_movable":
        P1 = jra_pier("P1", 3.0, JRA_DECK["mass_per_length"] * sum(SPANS), **kw)
        P2 = jra_pier("P2", 2.2, trib, **kw)
        mv = dict(mu=mu, movement_limit=MOVEMENT_LIMIT)
        sup = (movable_bearing(name="A1", seat_length=seat, **mv),
               fixed_bearing(name="P1", pier=P1),
               movable_bearing(name="P2", pier=P2, **mv),
               movable_bearing(name="A2", seat_length=seat, **mv))
    else:
        P1, P2 = jra_pier("P1", 2.2, trib, **kw), jra_pier("P2", 2.2, trib, **kw)
        sup = (_rubber(layout, "A1", 0.5, None), _rubber(layout, "P1", 1.0, P1),
               _rubber(layout, "P2", 1.0, P2), _rubber(layout, "A2", 0.5, None))
    d = JRA_DECK
    return DeckSpec(spans=SPANS, EI=jra_deck_EI(), EA=jra_deck_EA(), mass_per_length=d["mass_per_length"],
                       damping_ratio=d["damping_ratio"], elements_per_span=elements_per_span, supports=sup,
                       name=f"viaduct_{layout}")


def viaduct(layout: str = "fixed_movable", *, elements_per_span: int = 10, pier_elements: int = 4,
            My: float = LEGACY_PIER["My"], hinge_law: str = "takeda", degrade: bool = True,
            mu: float = MU_MOVABLE) -> DeckSpec:
    """The reference viaduct (``layout`` in :data:`LAYOUTS`).

    ``My`` only applies to the legacy layouts; ``hinge_law`` ('takeda' or 'bilinear') and
    ``degrade`` (strength degradation beyond the ultimate rotation) only to the designed ones;
    ``mu`` is the friction coefficient of the movable bearings of ``'jra_fixed_movable'``
    (0: frictionless rollers, e.g. for the sliding period T1).
    Use :func:`damping` as ``Scenario.damping`` with the designed layouts.
    """
    lay = _resolve(layout)
    if lay in LEGACY_LAYOUTS:
        return legacy_viaduct(lay, elements_per_span=elements_per_span, pier_elements=pier_elements, My=My)
    return _designed(lay, elements_per_span, pier_elements, hinge_law, degrade, mu)


def damping(layout: str = "jra_fixed_movable"):
    """Scenario damping of the viaduct: ``DampingSpec(0.02)`` for the designed layouts, ``None``
    (the members' own stiffness-proportional damping) for the legacy ones."""
    lay = _resolve(layout)
    if lay in LEGACY_LAYOUTS:
        return None
    if lay == "jra_fixed_movable":
        return DampingSpec(ratio=DAMPING_RATIO, frequencies=FIXED_MOVABLE_DAMPING_FREQUENCIES)
    return DampingSpec(ratio=DAMPING_RATIO)


def natural_periods(layout: str = "fixed_movable", n: int = 6, **kw):
    """[(period s, frequency Hz, kind)] of the bridge alone about its static state (initial stiffness)."""
    from .engine.model import compile_scenario

    sc = Scenario(deck=viaduct(layout, **kw), duration=0.01, dt=0.005, name=f"modes_{layout}")
    m = compile_scenario(sc).modes(n)
    return [(1.0 / f, float(f), k) for f, k in zip(m.frequencies, m.kinds)]
