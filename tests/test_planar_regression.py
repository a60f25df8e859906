"""Planar results unchanged by the one-engine rework (issue 12 guard).

``tests/regression/planar_main.npz`` holds every channel of four planar cases
(``tests/regression/planar_cases.py``: the seismic default run shortened to 6 s, Frýba and
Yang-Yau of ``models/benchmarks``, a rough-road traffic case with the energy balance) computed
on main at 8fc5465, before the rework (``tests/regression/make_fixture.py``). Every channel must
match within 1e-9 of its peak magnitude (the issue's guard). Measured on the commit that wrote the
fixture: 0 difference (bit-identical, same machine); 1e-9 leaves room for BLAS/compiler round-off
on another machine, far below any modelling change (a changed tolerance or damping moves
channels by >= 1e-6 relative).
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent / "regression"
sys.path.insert(0, str(HERE))
from planar_cases import CASES  # noqa: E402
from make_fixture import EVERY  # noqa: E402

REL_TOL = 1.0e-9
#: a channel whose peak is below FLOOR (in its SI unit) is a round-off zero (e.g. 2e-19 m at a fixed
#: bearing): it is compared with REL_TOL * FLOOR
FLOOR = 1.0e-6


@pytest.fixture(scope="module")
def fixture():
    return np.load(HERE / "planar_main.npz")


@pytest.mark.parametrize("case", sorted(CASES))
def test_planar_channels_match_main(case, fixture):
    import vbi_exudyn as vx

    r = vx.simulate(CASES[case]())
    ref_keys = [k for k in fixture.files if k.startswith(f"{case}::") and k != f"{case}::time"]
    ref_names = {k.split("::", 1)[1] for k in ref_keys}
    missing = sorted(ref_names - set(r.channels))
    assert not missing, f"{case}: channels of main missing: {missing[:10]}"
    np.testing.assert_allclose(r.time[::EVERY], fixture[f"{case}::time"], rtol=0, atol=1e-12)
    worst = (0.0, "")
    for k in ref_keys:
        name = k.split("::", 1)[1]
        ref = fixture[k]
        got = np.asarray(r.channels[name], dtype=float)[::EVERY]
        assert got.shape == ref.shape, f"{case}: {name} has {got.shape} samples, main {ref.shape}"
        scale = max(float(np.abs(ref).max()), FLOOR)
        err = float(np.abs(got - ref).max()) / scale
        worst = max(worst, (err, name))
    assert worst[0] <= REL_TOL, f"{case}: {worst[1]} differs from main by {worst[0]:.3g} of its peak"
