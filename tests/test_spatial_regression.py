"""Spatial results unchanged by the one compiler / one run loop of issue 12.

``tests/regression/spatial_main.npz`` holds every channel of three spatial cases
(``tests/regression/spatial_cases.py``: the 3D reference viaduct with 4 vehicles under 3 components,
a core-supports span with a rough road, an eccentric lane and a transverse motion, a viaduct with
friction bearings and the energy balance) computed on main at 57291be, before the rework
(``tests/regression/make_spatial_fixture.py``), plus the step, Newton-iteration, tyre-slide and
contact-switch counts. Every channel must match within 1e-9 of its peak magnitude (as the planar
fixture, tests/test_planar_regression.py). Measured on the commit that wrote the fixture: 0 difference
(bit-identical, same machine); 1e-9 leaves room for BLAS/compiler round-off on another machine.
About 12 s for the three cases.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent / "regression"
sys.path.insert(0, str(HERE))
from spatial_cases import CASES  # noqa: E402
from make_spatial_fixture import EVERY  # noqa: E402

REL_TOL = 1.0e-9
#: a channel whose peak is below FLOOR (in its SI unit) is a round-off zero: compared with REL_TOL * FLOOR
FLOOR = 1.0e-6


@pytest.fixture(scope="module")
def fixture():
    return np.load(HERE / "spatial_main.npz")


@pytest.mark.parametrize("case", sorted(CASES))
def test_spatial_channels_match_main(case, fixture):
    import vbi_exudyn as vx

    r = vx.simulate(CASES[case]())
    ref_keys = [k for k in fixture.files if k.startswith(f"{case}::") and k != f"{case}::time" and "::meta::" not in k]
    ref_names = {k.split("::", 1)[1] for k in ref_keys}
    missing = sorted(ref_names - set(r.channels))
    assert not missing, f"{case}: channels of main missing: {missing[:10]}"
    for k in ("steps", "newton_iterations", "tyre_slide_events", "contact_switches"):
        assert r.meta[k] == int(fixture[f"{case}::meta::{k}"]), f"{case}: meta[{k!r}] changed"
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
