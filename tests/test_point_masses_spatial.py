"""Point masses on a spatial deck (``Scenario.point_masses``, engine/three_d/model.py
``_build_point_masses``): an ObjectMassPoint on the nearest deck node with its weight.

Independent references: the Rayleigh quotient of a simply supported beam with a midspan mass
(closed form), the planar model with the same mass, and the midspan deflection of the weight
P L^3 / (48 EI) (closed form)."""
import dataclasses

import numpy as np
import pytest

import vbi_exudyn as vx

L, M, EI = 30.0, 12000.0, 2e11


def _deck(space):
    """The one place building the test deck (planar, or its spatial twin)."""
    d = vx.DeckSpec(spans=(L,), EI=EI, EA=1e11, mass_per_length=M, damping_ratio=0.0, elements_per_span=10)
    if space == "planar":
        return d
    return dataclasses.replace(d, space="spatial", elements_per_span=20, EI_lateral=1e12, GJ=8e10,
                               torsional_inertia=1.2e5, width=12.0, lanes=(vx.Lane(name="C", offset_z=0.0),))


def _f_vertical(deck, pms):
    mo = vx.compile_scenario(vx.Scenario(deck=deck, duration=0.1, dt=2e-3, point_masses=pms)).modes(6)
    return [f for f, k in zip(mo.frequencies, mo.kinds) if k == "deck_vertical"][0]


def test_midspan_mass_shifts_the_first_vertical_frequency():
    """A 10 % mass (0.1 m L) at midspan of a 30 m simply supported span: f/f0 against the Rayleigh
    quotient with the unchanged sine mode 1/sqrt(1 + 2 Mp/(m L)) = 0.91287 and against the planar
    model. Measured: spatial 0.91237 (-5.4e-4 vs closed form), planar 0.91268 (spatial -3.4e-4);
    tolerance 2e-3 (closed form: the mode shape changes, an upper bound) and 1e-3 (planar)."""
    Mp = 0.1 * M * L
    pm = (vx.PointMass(name="p", x=L / 2, mass=Mp),)
    r3 = _f_vertical(_deck("spatial"), pm) / _f_vertical(_deck("spatial"), ())
    r2 = _f_vertical(_deck("planar"), pm) / _f_vertical(_deck("planar"), ())
    closed = 1.0 / np.sqrt(1.0 + 2.0 * Mp / (M * L))
    assert r3 == pytest.approx(closed, rel=2e-3)
    assert r3 <= closed  # Rayleigh's quotient is an upper bound
    assert r3 == pytest.approx(r2, rel=1e-3)


def test_point_mass_weight_deflects_the_deck():
    """The weight of the point mass at midspan: the added static midspan deflection is
    P L^3 / (48 EI). Measured: 0.99102 mm vs 0.99326 mm (-0.23 %, 20 ANCF elements); tolerance 1 %.
    The energy layout accepts the mass (balance error 0: the run stays at the static state)."""
    Mp = 0.1 * M * L
    uy = []
    for pms in ((), (vx.PointMass(name="p", x=L / 2, mass=Mp),)):
        res = vx.simulate(vx.Scenario(deck=_deck("spatial"), duration=0.02, dt=5e-3, point_masses=pms,
                                      outputs=vx.OutputSpec(energy=True)))
        uy.append(float(res["deck/x=15/uy"][0]))
        assert res.meta["energy"]["max_error_over_max_input"] < 1e-3
    closed = Mp * 9.81 * L ** 3 / (48 * EI)
    print("deflection", uy, uy[0] - uy[1], closed)
    assert uy[0] - uy[1] == pytest.approx(closed, rel=0.01)

