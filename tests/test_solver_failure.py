"""Why the solver stopped (issue 15 item 3) and how the CLI reports a stopped run (issue 14 item 3).

Real Exudyn failures, provoked cheaply on a 4-element deck:

* non-finite: a user ground displacement that turns NaN at t = 0.05 s (a model script can do it);
* Newton did not converge: Newton tolerances no step can meet (1e-30 absolute and relative, set
  on the compiled model's Exudyn settings: the specs keep the absolute tolerance above the
  force-scaled floor, so a user cannot ask for it);
* singular system: the mapping of Exudyn's ``linearSolverCausingRow`` to the named item, on the
  row labels of a compiled viaduct with a pier and a vehicle (the factorisation failure itself
  cannot be provoked through valid specs: every coordinate carries mass).

The diagnosis must name the time reached, the reason and the model item, in the SolveError and in
``meta["solver"]["failure"]``; the CLI prints exactly one line with it and exits 3.
"""
import json
import textwrap
from types import SimpleNamespace

import numpy as np
import pytest

import vbi_exudyn as vx
from vbi_exudyn.cli import main
from vbi_exudyn.engine import model as M
from vbi_exudyn.engine.failure import diagnose


def _deck(**kw):
    return vx.DeckSpec(spans=(25.0,), EI=1e10, EA=5e9, mass_per_length=2303.0, elements_per_span=4, **kw)


def _nan_ground(t):
    t = np.asarray(t)
    return np.where(t < 0.05, 0.0, np.nan)


def _nan_scenario():
    return vx.Scenario(deck=_deck(), duration=0.1, dt=1e-3, ground_displacement=(None, _nan_ground), name="nan_ground")


def _strict(model):
    """Newton tolerances no step can meet: Exudyn halves the first step down to its minimum and stops."""
    nt = model._settings.timeIntegration.newton
    nt.absoluteTolerance = 1e-30
    nt.relativeTolerance = 1e-30


def test_non_finite_ground_motion_names_time_reason_and_driver():
    with pytest.warns(M.SolverWarning):  # the step halvings before the stop are reported too
        with pytest.raises(vx.SolveError) as e:
            vx.simulate(_nan_scenario())
    msg = str(e.value)
    # measured: the last converged step is t = 0.049 s; the NaN enters the y driver of the ground node
    assert "the solver stopped at t = 0.049 s of 0.1 s" in msg, msg
    assert "non-finite" in msg and "ground default driver y" in msg, msg
    assert "results up to there are kept" not in msg
    res = e.value.partial_results
    f = res.meta["solver"]["failure"]
    assert f["reason"] == "non_finite" and f["item"].startswith("ground default driver y")
    assert f["time_reached"] == pytest.approx(0.049, abs=1e-9) == pytest.approx(res.time[-1], abs=1e-12)
    assert f["duration"] == 0.1
    assert "minimum step size" in f["exudyn"]  # Exudyn's own reason is kept
    assert not res.complete


def test_newton_failure_names_the_item_with_the_largest_residual():
    force = vx.MovingForce(name="f", force=1e5, entry_time=0.0, speed=vx.SpeedProfile.constant(20.0))
    model = M.compile_scenario(vx.Scenario(deck=_deck(), duration=0.1, dt=1e-3, moving_forces=(force,), name="strict"))
    _strict(model)
    with pytest.raises(vx.SolveError) as e:  # no step converges: no reduction warning either
        model.run()
    msg = str(e.value)
    f = e.value.partial_results.meta["solver"]["failure"]
    assert "the solver stopped at t = 0 s of 0.1 s: Newton did not converge" in msg, msg
    assert f["reason"] == "newton" and f["time_reached"] == 0.0
    # the item is the row of the largest |residual| of the last attempt, a deck node coordinate here
    assert f["item"].startswith("deck node at x = ") and f"largest residual {f['residual_max']:.3g} at {f['item']}" in msg
    assert f["residual"] is not None and f"last Newton residual {f['residual']:.3g}" in msg
    assert "absolute tolerance 1e-30 N" in msg
    assert f["step_size"] == pytest.approx(1e-8)  # Exudyn's minimum step size was reached


def _viaduct_with_truck():
    pier = vx.PierSpec(height=8.0, EI=5e10, EA=5e10, mass_per_length=5000.0, name="P1")
    deck = vx.DeckSpec(spans=(20.0, 20.0), EI=1e10, EA=5e9, mass_per_length=5000.0, elements_per_span=2,
                       supports=(vx.movable_bearing(mu=0.0, name="A1"), vx.fixed_bearing(name="B1", pier=pier),
                                 vx.movable_bearing(mu=0.0, name="A2")))
    car = vx.VehiclePlacement(vehicle=vx.defaults.default_half_car("truck"), entry_time=0.0,
                              speed=vx.SpeedProfile.constant(20.0))
    return vx.Scenario(deck=deck, vehicles=(car,), duration=0.01, dt=1e-3, name="labels")


def test_every_row_has_a_named_item_and_a_singular_row_maps_to_it():
    model = M.compile_scenario(_viaduct_with_truck())
    from vbi_exudyn.engine.run import row_labels

    labels = row_labels(model)
    sd = model._mbs.systemData
    assert len(labels) == sd.ODE2Size() + sd.ODE1Size() + sd.AEsize()
    assert not [lb for lb in labels if lb.startswith(("coordinate ", "node ", "object "))], labels
    text = "\n".join(labels)
    for needle in ("deck node at x = 20 m (y)", "vehicle truck body (pitch)", "vehicle truck axle2 wheel (y)",
                   "pier P1 top (x)", "bearing B1 vertical (constraint)", "bearing A2 vertical (constraint)"):
        assert needle in text, needle
    row = labels.index("bearing A2 vertical (constraint)")
    # Exudyn's state after a failed factorisation (conv.linearSolverFailed with the causing row)
    state = SimpleNamespace(
        conv=SimpleNamespace(residual=2.5, linearSolverFailed=True, massMatrixNotInvertible=False, linearSolverCausingRow=row,
                             discontinuousIterationSuccessful=True, stepReductionFailed=True),
        it=SimpleNamespace(currentStepSize=1e-8), GetSystemResidual=lambda: np.zeros(len(labels)),
        GetErrorString=lambda: "linear solver failed")
    f = diagnose(state, labels, time_reached=0.25, duration=1.0)
    assert f["reason"] == "singular" and f["item"] == "bearing A2 vertical (constraint)" and f["row"] == row
    assert f["message"].startswith("singular system at bearing A2 vertical (constraint)"), f["message"]
    assert "last Newton residual 2.5" in f["message"]


# ----------------------------------------------------------------------------- the CLI
NAN_SCRIPT = """
import numpy as np
import vbi_exudyn as vx

PARAMETERS = {"duration": 0.1}


def uy(t):
    t = np.asarray(t)
    return np.where(t < 0.05, 0.0, np.nan)


def build(duration):
    deck = vx.DeckSpec(spans=(25.0,), EI=1e10, EA=5e9, mass_per_length=2303.0, elements_per_span=4)
    return vx.Scenario(deck=deck, duration=duration, dt=1e-3, ground_displacement=(None, uy), name="nan_ground")
"""


def _one_line(capsys, rc, code):
    cap = capsys.readouterr()
    assert rc == code, (rc, cap.err, cap.out[-2000:])
    assert "Traceback" not in cap.err + cap.out
    lines = [ln for ln in cap.err.splitlines() if ln.strip()]
    assert len(lines) == 1, cap.err
    return lines[0]


def test_cli_prints_one_line_naming_time_reason_and_item(tmp_path, capsys):
    script = tmp_path / "nan_model.py"
    script.write_text(textwrap.dedent(NAN_SCRIPT))
    out = tmp_path / "o"
    with pytest.warns(M.SolverWarning):
        rc = main(["run", str(script), "--out", str(out), "--quiet"])
    line = _one_line(capsys, rc, 3)
    assert line.startswith("error: the solver stopped at t = 0.049 s of 0.1 s: the solution became non-finite"), line
    assert "ground default driver y" in line and "results_incomplete.h5" in line
    assert line.count("the solver stopped") == 1 and "solution reached" not in line
    s = json.loads((out / "summary.json").read_text())
    assert s["complete"] is False and s["meta"]["solver"]["failure"]["reason"] == "non_finite"


def test_cli_newton_failure_one_line(tmp_path, capsys, monkeypatch):
    import vbi_exudyn.cli as cli

    def strict_run(scenario, progress):
        model = M.compile_scenario(scenario)
        _strict(model)
        return model.run(progress=progress)

    monkeypatch.setattr(cli, "_simulate", strict_run)
    fryba = str(__import__("pathlib").Path(__file__).resolve().parents[1] / "models" / "benchmarks" / "fryba.py")
    rc = main(["run", fryba, "--set", "elements=4", "--set", "speed_kmh=300", "--out", str(tmp_path / "o"), "--quiet"])
    line = _one_line(capsys, rc, 3)
    assert line.startswith("error: the solver stopped at t = 0 s of 0.3 s: Newton did not converge; largest residual"), line
    assert "at deck node at x = " in line and "last Newton residual" in line


UNSEAT_SCRIPT = """
# the scenario of tests/test_unseating.py (the CLI runs in-process: the tests folder is importable)
from test_unseating import scenario

PARAMETERS = {"seat_length": 0.05}


def build(seat_length):
    return scenario(seat_length)
"""


def test_cli_prints_a_stopped_run_first_and_exits_5(tmp_path, capsys):
    script = tmp_path / "unseat.py"
    script.write_text(textwrap.dedent(UNSEAT_SCRIPT))
    out = tmp_path / "o"
    rc = main(["run", str(script), "--out", str(out), "--quiet"])
    cap = capsys.readouterr()
    assert rc == 5, (rc, cap.err, cap.out)
    assert "Traceback" not in cap.err + cap.out
    lines = cap.out.splitlines()
    stop = lines[1]  # after the "model ..." line, before the table
    assert stop.startswith("STOPPED at t = ") and "bearing A1 passed its seat" in stop, cap.out
    assert "seat length 0.05 m" in stop
    assert cap.out.count("passed its seat") + cap.out.count("passed the seat") == 1  # not twice
    assert "[unseated]" not in cap.out and "UNSEATING" not in cap.out
    assert lines.index(stop) < next(i for i, ln in enumerate(lines) if ln.startswith("channel"))
    s = json.loads((out / "summary.json").read_text())
    assert s["complete"] is False and s["meta"]["stopped"] == "unseated" and s["meta"]["valid"] is False
    assert (out / "results.h5").is_file()
    t_stop = s["meta"]["stopped_time"]
    assert f"t = {t_stop:.6g} s" in stop
    # the same script with a long seat runs to the end: exit 0, no STOPPED line
    rc = main(["run", str(script), "--set", "seat_length=5.0", "--out", str(tmp_path / "p"), "--quiet"])
    cap = capsys.readouterr()
    assert rc == 0 and "STOPPED" not in cap.out


def test_cli_help_documents_the_exit_codes(capsys):
    assert main(["--help"]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "3 the solver failed" in out and "5 the run was stopped because the model left its range" in out
