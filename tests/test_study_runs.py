"""Study machinery: grid keys, failures recorded, resume after a kill, local == Dask, CLI, demo script."""
import json
import os
import pathlib
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pandas as pd
import pytest

from vbi_exudyn.cli import main as cli_main
from vbi_exudyn.errors import SpecError
from vbi_exudyn.study import Run, grid, load_run, load_study, run_grid, run_study_script

REPO = pathlib.Path(__file__).resolve().parents[1]

# a tiny study: the default viaduct with 4 elements a span, bridge alone, the built-in record at dt = 5 ms;
# `boom` makes one run raise inside the worker
TINY = textwrap.dedent('''
    import vbi_exudyn as vx
    from vbi_exudyn.defaults import default_viaduct
    from vbi_exudyn.records import default_record
    from vbi_exudyn.study import bridge_metrics

    PARAMETERS = {"scale": 1.0, "duration": 1.0, "boom": False}
    GRID = {"scale": [0.5, 1.0, 1.5, 2.0]}
    QUICK_GRID = {"scale": [0.5, 1.0]}
    IM = "scale"
    RECORD = "duration"

    def build_run(*, scale, duration, boom):
        if boom:
            raise RuntimeError(f"boom at scale {scale}")
        gm = default_record("horizontal").trimmed(0.0, duration + 0.5).scaled(scale)
        return vx.Scenario(deck=default_viaduct(elements_per_span=4), duration=duration, dt=5e-3,
                           excitation=vx.Excitation.uniform(longitudinal=gm), name="tiny")

    def summarize(results, params):
        m = bridge_metrics(results, params, pier_height=10.0)
        m["pid"] = __import__("os").getpid()
        return m
''')


@pytest.fixture
def tiny(tmp_path):
    p = tmp_path / "tiny_study.py"
    p.write_text(TINY)
    return p


def _metrics(df):
    return df.drop(columns=["wall_time", "pid"]).reset_index(drop=True)


def test_grid_keys_are_readable_stable_and_unique():
    runs = grid(record=["elcentro", "kobe"], pga_g=[0.1, 0.30000000000000004], seed=3)
    assert [r.key for r in runs][:2] == ["record=elcentro__pga_g=0.1__seed=3", "record=elcentro__pga_g=0.3__seed=3"]
    assert runs[3].params == {"record": "kobe", "pga_g": 0.30000000000000004, "seed": 3}
    assert [r.key for r in grid(record=["elcentro", "kobe"], pga_g=[0.1, 0.30000000000000004], seed=3)] == \
        [r.key for r in runs]
    with pytest.raises(SpecError, match="pga_g"):
        grid(pga_g=[0.1, 0.1])
    with pytest.raises(SpecError, match="x"):
        grid(x=[])


def test_bad_executor_workers_scheduler_and_duplicates_fail_before_running(tmp_path, tiny):
    st = load_study(tiny)
    args = (list(st.runs), st.build, st.summarize)
    with pytest.raises(SpecError, match="executor='slurm'"):
        run_grid(*args, tmp_path / "a", executor="slurm")
    with pytest.raises(SpecError, match="scheduler"):
        run_grid(*args, tmp_path / "b", scheduler="tcp://127.0.0.1:8786")
    with pytest.raises(SpecError, match="workers=0"):
        run_grid(*args, tmp_path / "c", workers=0)
    with pytest.raises(SpecError, match="twice"):
        run_grid([Run(key="a"), Run(key="a")], st.build, st.summarize, tmp_path / "d")
    assert not any((tmp_path / d / "runs").glob("*") for d in "abcd" if (tmp_path / d / "runs").exists())


def test_missing_record_in_suite_stops_before_any_run(tmp_path):
    """The demo's suite: an unknown record is a SpecError naming it, raised before any simulation."""
    st = load_study(REPO / "models" / "studies" / "ida_demo.py", quick=True)
    runs = list(st.runs[:2]) + [Run(key="bad", params={**st.runs[0].params, "record": "loma_prieta"})]
    with pytest.raises(SpecError, match="loma_prieta.*suite.*no run was started"):
        run_grid(runs, st.build, st.summarize, tmp_path, progress=False)
    assert list((tmp_path / "runs").glob("*")) == []


def test_failed_run_is_recorded_and_the_study_completes(tmp_path, tiny):
    st = load_study(tiny, quick=True)
    runs = list(st.runs) + [Run(key="boom", params={**st.runs[0].params, "boom": True})]
    df = run_grid(runs, st.build, st.summarize, tmp_path, workers=2, progress=False)
    assert list(df["key"]) == [r.key for r in runs]
    assert list(df["status"]) == ["ok", "ok", "failed"]
    assert "RuntimeError: boom at scale 0.5" in df.loc[2, "error"]
    assert np.isnan(df.loc[2, "max_ductility"]) and df.loc[:1, "max_ductility"].gt(0).all()
    # each run in its own process (a fresh model)
    assert df.loc[0, "pid"] != df.loc[1, "pid"] and os.getpid() not in set(df["pid"])
    manifest = [json.loads(s) for s in (tmp_path / "manifest.jsonl").read_text().splitlines()]
    assert sorted(m["key"] for m in manifest) == sorted(r.key for r in runs)
    assert {m["key"]: m["status"] for m in manifest}["boom"] == "failed"
    back = pd.read_parquet(tmp_path / "table.parquet")
    pd.testing.assert_frame_equal(back, df, check_dtype=False)
    assert (tmp_path / "table.csv").exists() and "FAILED" in (tmp_path / "study.log").read_text()
    res = load_run(tmp_path, runs[0].key)
    assert res.names("pier/*/top/ux_rel") and res.meta["metrics"]["max_ductility"] == df.loc[0, "max_ductility"]
    # the study directory now holds runs: without resume it is refused
    with pytest.raises(SpecError, match="resume"):
        run_grid(runs, st.build, st.summarize, tmp_path, progress=False)


def _finished(runs_dir):
    out = {}
    for p in runs_dir.glob("*.json"):
        rec = json.loads(p.read_text())
        if rec["status"] == "ok":
            st = p.stat()
            h5 = runs_dir / rec["file"]
            out[rec["key"]] = (st.st_mtime_ns, st.st_ino, h5.stat().st_mtime_ns, h5.stat().st_ino)
    return out


def test_resume_after_kill_redoes_nothing_and_loses_nothing(tmp_path, tiny):
    out = tmp_path / "study"
    text = TINY.replace('GRID = {"scale": [0.5, 1.0, 1.5, 2.0]}', 'GRID = {"scale": [0.2 * i for i in range(1, 13)]}')
    tiny.write_text(text.replace('"duration": 1.0', '"duration": 4.0'))
    cmd = [sys.executable, "-m", "vbi_exudyn.cli", "study", str(tiny), "--out", str(out), "--workers", "1",
           "--no-progress"]
    proc = subprocess.Popen(cmd, cwd=tmp_path, start_new_session=True, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE)
    t0 = time.time()
    try:
        while time.time() - t0 < 60:
            if len(_finished(out / "runs")) >= 3 if (out / "runs").exists() else False:
                break
            if proc.poll() is not None:
                pytest.fail(f"study ended before it was killed: {proc.stderr.read().decode()}")
            time.sleep(0.05)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)  # the study and its worker processes, mid-run
        proc.wait()
    before = _finished(out / "runs")
    assert 3 <= len(before) < 12
    # nothing that looks finished beyond the finished runs: no h5 without its ok record
    assert {p.stem for p in (out / "runs").glob("*.h5")} <= {k for k in before}

    st = load_study(tiny)
    df = run_grid(list(st.runs), st.build, st.summarize, out, workers=2, resume=True, progress=False)
    assert (df["status"] == "ok").all() and len(df) == 12
    after = _finished(out / "runs")
    assert set(after) == set(df["key"])
    for k, v in before.items():
        assert after[k] == v, f"run {k} was redone"
    manifest = [json.loads(s) for s in (out / "manifest.jsonl").read_text().splitlines()]
    assert sorted(m["key"] for m in manifest) == sorted(df["key"])  # each run once
    assert f"{len(before)} already finished, {12 - len(before)} to run" in (out / "study.log").read_text()
    assert not list(out.rglob(".*.part*"))


def test_local_and_dask_give_identical_tables(tmp_path, tiny):
    st = load_study(tiny)
    local = run_grid(list(st.runs), st.build, st.summarize, tmp_path / "local", workers=2, progress=False)
    dask = run_grid(list(st.runs), st.build, st.summarize, tmp_path / "dask", executor="dask", workers=2,
                    progress=False)
    assert (local["status"] == "ok").all()
    pd.testing.assert_frame_equal(_metrics(local), _metrics(dask))
    a, b = load_run(tmp_path / "local", st.runs[-1].key), load_run(tmp_path / "dask", st.runs[-1].key)
    for n in a.channels:
        np.testing.assert_array_equal(a[n], b[n])


def test_demo_study_runs_quick_through_the_cli(tmp_path, capsys):
    """The demo study runs in quick mode through `vbi-exudyn study --quick` (other studies test themselves)."""
    for script in [REPO / "models" / "studies" / "ida_demo.py"]:
        out = tmp_path / script.stem
        rc = cli_main(["study", str(script), "--quick", "--out", str(out), "--no-progress"])
        assert rc == 0, capsys.readouterr().err
        df = pd.read_parquet(out / "table.parquet")
        assert (df["status"] == "ok").all() and len(df) >= 2
        for png in out.glob("*.png"):
            assert png.stat().st_size > 1000
        # resume of a finished study runs nothing
        assert cli_main(["study", str(script), "--quick", "--out", str(out), "--resume", "--no-progress"]) == 0
        assert f"{len(df)} already finished, 0 to run" in (out / "study.log").read_text()
    assert (tmp_path / "ida_demo" / "fragility.png").exists() and (tmp_path / "ida_demo" / "ida_max_ductility.png").exists()


def test_cli_unknown_executor_is_a_clear_error(tmp_path, tiny, capsys):
    assert cli_main(["study", str(tiny), "--executor", "mpi", "--out", str(tmp_path)]) == 2
    assert "--executor='mpi'" in capsys.readouterr().err


def test_run_study_hook_is_called(tmp_path):
    """The issue-4 contract: a script with run_study(out_dir, *, executor, workers, scheduler, resume, quick)."""
    p = tmp_path / "hook.py"
    p.write_text("CALLS = []\n"
                 "def run_study(out_dir, *, executor, workers, scheduler, resume, quick):\n"
                 "    CALLS.append((str(out_dir), executor, workers, scheduler, resume, quick))\n"
                 "    return None\n")
    assert run_study_script(p, tmp_path / "o", executor="dask", workers=3, resume=True, quick=True) is None
    import sys as _s
    mod = [m for n, m in _s.modules.items() if n.startswith("seismic_traffic_hook_")][0]
    assert mod.CALLS == [(str(tmp_path / "o"), "dask", 3, None, True, True)]
