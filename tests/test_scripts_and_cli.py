"""Every model script and example runs (quick mode); the CLI checks its parameters."""
import json
import os
import pathlib
import runpy
import subprocess
import sys

import numpy as np
import pytest

import vbi_exudyn as vx
from vbi_exudyn.cli import main as cli_main
from vbi_exudyn.model_script import build_from_script

REPO = pathlib.Path(__file__).resolve().parents[1]
MODEL_SCRIPTS = sorted(p for p in (REPO / "models").rglob("*.py") if not p.name.startswith("_"))
EXAMPLES = sorted((REPO / "examples").glob("*.py"))


@pytest.mark.parametrize("script", MODEL_SCRIPTS, ids=lambda p: str(p.relative_to(REPO)))
def test_model_script_runs_quick(script):
    sc, params = build_from_script(script, quick=True)
    res = vx.simulate(sc)
    assert res.complete
    for name, v in res.channels.items():
        assert np.all(np.isfinite(v)), name


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda p: p.name)
def test_example_runs_quick(example, monkeypatch, tmp_path):
    monkeypatch.setenv("VBI_QUICK", "1")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "argv", [str(example)])  # as if run as `python example.py`
    runpy.run_path(str(example), run_name="__main__")


def test_cli_unknown_set_name_lists_valid_names(capsys):
    rc = cli_main(["run", "models/benchmarks/yang_yau.py", "--set", "speed=3"])
    err = capsys.readouterr().err
    assert rc == 2
    assert "speed" in err and "speed_kmh" in err and "kv" in err and "elements" in err


def test_cli_bad_value_names_the_parameter(capsys):
    rc = cli_main(["run", "models/benchmarks/yang_yau.py", "--set", "kv=stiff"])
    assert rc == 2 and "kv" in capsys.readouterr().err


def test_cli_runs_a_benchmark_and_writes_results(tmp_path, capsys):
    rc = cli_main(["run", "models/benchmarks/fryba.py", "--set", "elements=8", "--set", "speed_kmh=150",
                   "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert rc == 0 and "deck/x=12.5/uy" in out
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["complete"] is True
    assert summary["channels"]["deck/x=12.5/uy"]["min"] < 0
    assert (tmp_path / "results.h5").stat().st_size > 0 and (tmp_path / "time_histories.png").stat().st_size > 0
    back = vx.Results.load(tmp_path)
    assert back["deck/x=12.5/uy"].min() == pytest.approx(summary["channels"]["deck/x=12.5/uy"]["min"])


def test_console_script_default_quick(tmp_path):
    """`vbi-exudyn run` with no script runs the built-in default (quick here)."""
    exe = pathlib.Path(sys.executable).with_name("vbi-exudyn")
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "vbi_exudyn.cli"]
    r = subprocess.run(cmd + ["run", "--quick", "--out", str(tmp_path)], capture_output=True, text=True, cwd=tmp_path,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    assert "vehicle/truck1/axle1/contact_force" in r.stdout
    # under the earthquake the table shows the deck's own deflection, not the ground's motion
    rows = [ln.split()[0] for ln in r.stdout.splitlines() if ln.startswith("deck/")]
    assert any(n.endswith("/uy_rel") for n in rows) and not any(n.endswith("/uy") for n in rows), rows


def test_deck_deflection_is_relative_to_the_supports_in_table_and_metrics():
    """`uy_rel` (deck minus the ground under the first support) where the ground moves, `uy` where it
    does not; the study metric `max_deck_uy` follows, `max_deck_uy_abs` keeps the absolute value."""
    from vbi_exudyn.cli import TABLE_PATTERNS, _summary_table
    from vbi_exudyn.study import bridge_metrics

    t = np.linspace(0.0, 1.0, 11)
    ground = 0.2 * np.sin(t)
    own = -0.013 * t
    res = vx.Results(time=t, channels={"deck/x=45/uy": ground + own, "deck/x=45/uy_rel": own,
                                       "deck/x=15/uy": own},  # a point without uy_rel (fixed ground)
                     units={"deck/x=45/uy": "m", "deck/x=45/uy_rel": "m", "deck/x=15/uy": "m"})
    assert res.deck_deflection_names() == ["deck/x=45/uy_rel", "deck/x=15/uy"]
    table = _summary_table(res, TABLE_PATTERNS)
    assert "deck/x=45/uy_rel" in table and "deck/x=15/uy " in table and "deck/x=45/uy " not in table
    m = bridge_metrics(res)
    assert m["max_deck_uy"] == pytest.approx(0.013)
    assert m["max_deck_uy_abs"] == pytest.approx(np.abs(ground + own).max())


def test_same_inputs_same_numbers():
    sc, _ = build_from_script("models/default_crossing.py", quick=True)
    a, b = vx.simulate(sc), vx.simulate(sc)
    for n in a.channels:
        np.testing.assert_array_equal(a[n], b[n])


def test_cli_runs_a_3d_model_script(tmp_path, capsys):
    """`vbi-exudyn run` hands a spatial Scenario to the spatial engine; per-direction hinges are printed and the
    stored results load back equal to the printed summary."""
    rc = cli_main(["run", "models/reference_viaduct_3d.py", "--quick", "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert rc == 0 and "hinge P1: rotation ductility" in out and "hinge P1/transverse" in out and "pier/P1/top/ux_rel" in out
    summary = json.loads((tmp_path / "summary.json").read_text())
    back = vx.Results.load(tmp_path)
    assert back["pier/P1/top/ux_rel"].max() == pytest.approx(summary["channels"]["pier/P1/top/ux_rel"]["max"])


def test_packaging_ranges_and_constraints_agree():
    """pyproject.toml: compatible ranges (no `==`), Python >= 3.11, the `study` and `test` extras;
    constraints.txt (what CI installs with) pins every dependency to a version inside its range."""
    import tomllib

    from packaging.requirements import Requirement
    from packaging.version import Version

    proj = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    assert proj["requires-python"] == ">=3.11"
    extras = proj["optional-dependencies"]
    reqs = [Requirement(r) for r in proj["dependencies"]] + [Requirement(r) for e in extras.values() for r in e]
    names = {r.name.lower() for r in reqs}
    assert {"dask", "pandas", "pyarrow"} <= {Requirement(r).name for r in extras["study"]}
    assert not {"dask", "pandas", "pyarrow"} & {Requirement(r).name for r in proj["dependencies"]}
    assert "vbi_exudyn[study]" in extras["test"]
    pins = {}
    for line in (REPO / "constraints.txt").read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            r = Requirement(line)
            (spec,) = r.specifier
            assert spec.operator == "==" and not r.extras, line
            pins[r.name.lower()] = Version(spec.version)
    for r in reqs:
        if r.name.lower() in ("vbi_exudyn", "vbi-exudyn"):
            continue
        assert not any(s.operator == "==" for s in r.specifier), f"{r} is pinned in pyproject.toml"
        assert r.name.lower() in pins, f"{r.name} has no pin in constraints.txt"
        assert r.specifier.contains(pins[r.name.lower()]), f"constraints.txt {r.name}=={pins[r.name.lower()]} vs {r}"
    assert names - {"vbi_exudyn"} <= set(pins)
