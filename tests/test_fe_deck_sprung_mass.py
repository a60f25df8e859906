"""Yang-Yau moving sprung mass on the reduced FE deck (modal ObjectGenericODE2 item + a linear coupling
ObjectGenericODE2 updated per step) vs the modal reference (issue 17: 1 % / 3 %)."""
import functools

import numpy as np
import pytest

from vbi_exudyn.engine.fe_deck import run_sprung_mass
from vbi_exudyn.fe_deck import prismatic_girder, reduce_deck
from reference.vbi_modal import sprung_mass_modal

L, EI, M_BEAM, EA = 25.0, 2.87e9 * 2.9, 2303.0, 5.74e9
MV, KV = 5750.0, 1.595e6
SUPPORTS = [("A1", "x"), ("A1", "y"), ("A1", "z"), ("A2", "y"), ("A2", "z")]


@functools.lru_cache(maxsize=None)
def girder(**kw):
    """The one scenario helper of this file: the Yang-Yau girder as an 80-element FE deck, CB to 400 Hz."""
    return prismatic_girder(span=L, EI=EI, EA=EA, EI_lateral=3.0 * EI, mass_per_length=M_BEAM, elements=80,
                            cutoff_frequency=400.0, **kw)


@functools.lru_cache(maxsize=None)
def _reference(v):
    # 10 sine modes at rtol 1e-8 differ from 20 modes at 1e-10 by <= 1.1e-4 (deflection) / 3.5e-4
    # (acceleration) and take 3-4 s instead of 12-21 s on this machine
    return sprung_mass_modal(L, EI, M_BEAM, MV, KV, 0.0, v, t_end=L / v, dt_out=1e-3, n_modes=10, g=9.81, rtol=1e-8)


@functools.lru_cache(maxsize=None)
def reduced():
    return reduce_deck(girder())


@pytest.mark.parametrize("speed_kmh, kind", [(100.0, "modal"), (200.0, "modal"), (100.0, "ffrf")])
def test_yang_yau_sprung_mass_on_reduced_deck(speed_kmh, kind):
    v = speed_kmh / 3.6
    red = reduced()
    out = run_sprung_mass(red, kind=kind, lane="L1", speed=v, mass=MV, k=KV, duration=L / v, dt=1e-3, fixed=SUPPORTS,
                          points={"mid": L / 2})
    ref = _reference(v)
    w, a = out["uy"]["mid"], out["acceleration"]
    # measured at 100 / 200 km/h: midspan peak -0.031 % / -0.009 %, vehicle acceleration peak +0.028 % / -0.018 %;
    # the FFRF item (marker on the lane nodes + Cartesian spring) gives the modal item's numbers to 1e-12.
    # Issue 17 asks 1 % / 3 %: tolerance 0.3 % / 1 %
    assert w.min() == pytest.approx(ref["beam_deflection"].min(), rel=0.003)
    assert np.abs(a).max() == pytest.approx(np.abs(ref["vehicle_acceleration"]).max(), rel=0.01)
    assert out["jacobian_updates"] <= 3  # linear coupling: the solver keeps its Jacobian
