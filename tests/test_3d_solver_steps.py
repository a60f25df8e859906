"""3D engine: step reductions of Exudyn's adaptive stepping are reported (SolverWarning and
``meta["solver"]``) and the output stays on the uniform grid, as in 2D; Newton's absolute tolerance
scales with the model's forces so an unloaded deck runs at the requested step.

Case: a 30 m deck without self weight under a three-component burst (tests/test_3d_ground.py).
With the former fixed absolute tolerance of 1e-6 N (below the round-off of the axial forces,
eps * EA ~ 2e-5 N with EA = 1e11 N) Newton stagnates and Exudyn halves the step: measured 21
reductions in 200 requested steps, down to 1.25 ms.  Reference: the same run with the force-scaled
tolerance (no reduction).
"""
import math
import warnings

import numpy as np
import pytest

import vbi_exudyn as vx
from vbi_exudyn.engine.output_grid import SolverWarning
from vbi_exudyn.engine.model import compile_scenario
from vbi_exudyn.engine.three_d.model import newton_abs_tol_3d

from test_3d_ground import DECK, L, _burst  # the same deck and burst as the incidence test

H1, H2, V = _burst(2.0, 3.0, name="h1"), _burst(1.3, 2.0, name="h2"), _burst(4.0, 1.0, name="v")


def _scenario():
    ex = vx.Excitation.uniform(longitudinal=H1, transverse=H2, vertical=V, incidence_deg=30.0)
    return vx.Scenario(deck=vx.DeckSpec(space="spatial", spans=(L,), elements_per_span=4, **DECK), duration=1.0, dt=5e-3,
                         excitation=ex, deck_self_weight=False, name="burst3d")


def _uniform(res, sc):
    assert len(res.time) == sc.n_steps + 1
    np.testing.assert_allclose(np.diff(res.time), sc.dt, rtol=0, atol=1e-9 * sc.dt)


def test_unloaded_3d_deck_runs_at_the_requested_step():
    sc = _scenario()
    assert newton_abs_tol_3d(sc) == pytest.approx(1e-13 * DECK["EA"])  # EA dominates the weight here
    with warnings.catch_warnings():
        warnings.simplefilter("error", SolverWarning)
        res = vx.simulate(sc)
    assert res.complete
    s = res.meta["solver"]
    assert s["step_reductions"] == 0 and s["interpolated_samples"] == 0 and s["min_step"] == sc.dt
    assert s["abs_tol"] == pytest.approx(1e-13 * DECK["EA"])
    assert res.meta["steps"] == sc.n_steps
    _uniform(res, sc)


def test_3d_step_reductions_warn_and_keep_the_output_grid_uniform():
    sc = _scenario()
    ref = vx.simulate(sc)
    m = compile_scenario(sc)
    m._settings.timeIntegration.newton.absoluteTolerance = 1e-6  # the former fixed tolerance
    with pytest.warns(SolverWarning, match="reduced the time step"):
        res = m.run()
    assert res.complete
    s = res.meta["solver"]
    assert s["step_reductions"] > 0 and s["min_step"] < sc.dt  # measured 21, 1.25e-3 s
    assert res.meta["steps"] > sc.n_steps  # the sub-steps happened ...
    _uniform(res, sc)  # ... and the output is on the requested grid
    np.testing.assert_allclose(res.time, ref.time, rtol=0, atol=1e-12)
    # the ground driver (engine/ground_motion.py, as planar) follows the record's acceleration on the
    # sub-steps too (the table's, linear between grid points), and grid samples a step jumped over
    # are interpolated linearly: ground acceleration within 2e-3 of max|a| of the record (measured
    # 8.2e-4; 2.8e-5 without reductions: the start-up correction); the ground displacement is the
    # sub-stepped integrator's double integral of the record, within h^2 max|a| of the exact one
    # (measured 0.42 h^2 max|a| = 3.8e-5 m; 0.08 h^2 max|a| without reductions)
    t = res.time
    c, sn = math.cos(math.radians(30.0)), math.sin(math.radians(30.0))
    ux = c * H1.at(t).disp - sn * H2.at(t).disp
    ax = c * H1.at(t).acc - sn * H2.at(t).acc
    a_max = np.abs(c * H1.acc - sn * H2.acc).max()
    assert np.abs(res["ground/default/ax"] - ax).max() <= 2e-3 * a_max
    assert np.abs(res["ground/default/ux"] - ux).max() <= sc.dt ** 2 * a_max
    # and the deck response matches the run without reductions (max difference / peak, measured:
    # ux 7.7e-4, uz 4.0e-4, uy 5.5e-3 -- the small vertical response; the absolute displacements
    # carry the ground's O(h^2) difference between the sub-stepped and the full-step run)
    for ch, tol in (("deck/x=15/ux", 2e-3), ("deck/x=15/uz", 1e-3), ("deck/x=15/uy", 1.5e-2)):
        err = np.abs(res[ch] - ref[ch]).max() / np.abs(ref[ch]).max()
        assert err < tol, (ch, err)


def test_3d_solver_failure_names_time_reason_and_item():
    # Newton tolerances no step can meet (1e-30): Exudyn halves the first step to its minimum and stops
    m = compile_scenario(_scenario())
    nt = m._settings.timeIntegration.newton
    nt.absoluteTolerance = nt.relativeTolerance = 1e-30
    with pytest.raises(vx.SolveError) as e:
        m.run()
    msg = str(e.value)
    f = e.value.partial_results.meta["solver"]["failure"]
    assert "the solver stopped at t = 0 s of 1 s: Newton did not converge" in msg, msg
    assert f["reason"] == "newton" and f["item"] and f"largest residual {f['residual_max']:.3g} at {f['item']}" in msg
    assert not f["item"].startswith(("node ", "coordinate ")), f["item"]  # a named item
    assert "results up to there" not in msg
    from vbi_exudyn.engine.run import row_labels as _row_labels

    labels = _row_labels(m)
    assert not [lb for lb in labels if lb.startswith(("node ", "coordinate ", "object ", "constraint "))], labels
    assert "ground default driver z (constraint)" in labels and "support s1 y (constraint)" in labels
