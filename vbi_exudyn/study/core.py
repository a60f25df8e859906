"""Grids of runs executed in separate processes (local pool or Dask), stored and tabulated.

Public API: :class:`Run`, :func:`grid`, :func:`run_grid`.
"""
from __future__ import annotations

import collections
import concurrent.futures as cf
import importlib.util
import itertools
import json
import logging
import math
import multiprocessing as mp
import os
import sys
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Dict, Iterator, List, Mapping, Optional, Sequence

import numpy as np

from ..errors import RecordFormatError, SolveError, SpecError
from .metrics import VALIDITY_COLUMNS, validity_columns
from .store import StudyStore, atomic_write_bytes, jsonable

#: channels stored per run by default (the rest is kept only as min/max/absmax in the summary)
#: channels stored per run by default; the spatial-only patterns (vbi_exudyn.schema: the transverse
#: hinge, z displacements) match nothing in a planar run
DEFAULT_CHANNELS = ("pier/*/top/ux_rel", "pier/*/hinge/rotation", "pier/*/hinge/moment", "bearing/*/ux_rel",
                    "ground/*/ax", "pier/*/top/uz_rel", "pier/*/hinge_transverse/rotation",
                    "pier/*/hinge_transverse/moment", "bearing/*/uz_rel", "ground/*/az")
EXECUTORS = ("local", "dask")
RESERVED_COLUMNS = ("key", "status", "wall_time", "error") + VALIDITY_COLUMNS

# the forkserver imports these once, so a fresh process per run costs a fork, not a 1 s import
_PRELOAD = ["vbi_exudyn", "vbi_exudyn.engine.model", "vbi_exudyn.records", "vbi_exudyn.defaults",
            "vbi_exudyn.study.core"]


@dataclass(frozen=True)
class Run:
    """One run of a study.

    Parameters
    ----------
    key : str
        Unique, stable name of the run; it names the run's file and its row in the table.
    params : dict
        Arguments handed to ``build(params)`` and ``summarize(results, params)``; must be picklable.
    """

    key: str
    params: Mapping[str, object] = field(default_factory=dict)

    def __post_init__(self):
        if not isinstance(self.key, str) or not self.key:
            raise SpecError("Run.key", self.key, "must be a non-empty string")
        if not isinstance(self.params, Mapping):
            raise SpecError("Run.params", self.params, "must be a mapping name -> value")



def _ignore_sigint():
    """Worker initializer: Ctrl-C belongs to the study process, which stops the pool and prints the
    resume command; a worker that got it too would print a traceback of its own."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)

def _fmt(value) -> str:
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return format(float(value), ".6g")
    if isinstance(value, str):
        return value
    return str(getattr(value, "name", value))


def grid(**axes) -> List[Run]:
    """Cartesian product of the axes as runs with readable, stable keys.

    Parameters
    ----------
    **axes : sequence
        Axis name -> values (a scalar or string is a one-value axis). The first axis varies
        slowest.

    Returns
    -------
    list of Run
        Keys look like ``record=elcentro__pga_g=0.3__seed=1`` (axis order as given).

    Examples
    --------
    >>> [r.key for r in grid(record=["a", "b"], scale=[0.5, 1.0])]
    ['record=a__scale=0.5', 'record=a__scale=1', 'record=b__scale=0.5', 'record=b__scale=1']
    """
    names, values = [], []
    for name, vals in axes.items():
        if isinstance(vals, (str, bytes)) or not hasattr(vals, "__iter__"):
            vals = [vals]
        vals = list(vals)
        if not vals:
            raise SpecError(name, vals, "axis has no values")
        labels = [_fmt(v) for v in vals]
        if len(set(labels)) != len(labels):
            # .6g merged two values (or two objects share a name): fall back to repr
            labels = [repr(v) if isinstance(v, float) else lab for v, lab in zip(vals, labels)]
            if len(set(labels)) != len(labels):
                dup = [lab for lab in labels if labels.count(lab) > 1][0]
                raise SpecError(name, dup, "appears twice on this axis")
        names.append(name)
        values.append(list(zip(labels, vals)))
    runs = []
    for combo in itertools.product(*values):
        key = "__".join(f"{n}={lab}" for n, (lab, _) in zip(names, combo))
        runs.append(Run(key=key or "run", params={n: v for n, (_, v) in zip(names, combo)}))
    return runs


# ----------------------------------------------------------------------------- portable callables
@dataclass(frozen=True)
class ScriptFunction:
    """A module-level function of a script file, picklable by (path, name).

    Functions of a script loaded from a file are pickled by module name, which worker processes
    cannot import; this loads the script in the worker (once per process) instead.
    """

    path: str
    name: str
    module_name: str

    def __call__(self, *args, **kwargs):
        return getattr(_script_module(self.path, self.module_name), self.name)(*args, **kwargs)


def _script_module(path: str, module_name: str):
    mod = sys.modules.get(module_name)
    if mod is None or getattr(mod, "__file__", None) != path:
        spec = importlib.util.spec_from_file_location(module_name, path)
        mod = importlib.util.module_from_spec(spec)
        sys.modules[module_name] = mod  # before exec so dataclasses/pickle inside it resolve
        spec.loader.exec_module(mod)
    return mod


def portable(fn: Callable) -> Callable:
    """``fn`` itself if a worker can import it by name, else a :class:`ScriptFunction`."""
    mod_name = getattr(fn, "__module__", None)
    qual = getattr(fn, "__qualname__", "")
    mod = sys.modules.get(mod_name) if mod_name else None
    if mod is None or mod_name == "__main__" or "<" in qual or not getattr(mod, "__file__", None):
        return fn  # __main__ is re-run by spawn/forkserver workers; lambdas fail later with a clear pickle error
    try:
        importable = importlib.util.find_spec(mod_name) is not None
    except (ImportError, ValueError):
        importable = False
    return fn if importable else ScriptFunction(path=mod.__file__, name=qual, module_name=mod_name)


# ----------------------------------------------------------------------------- the worker
def _scalar(name: str, value):
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, np.ndarray) and value.size == 1:
        value = value.item()
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    raise TypeError(f"summarize returned a non-scalar for {name!r}: {type(value).__name__}")


def execute_run(build, summarize, key: str, params: dict, channels: Optional[Sequence[str]]) -> dict:
    """Build, simulate and summarize one run (in a worker process); never raises for run errors."""
    from .. import simulate  # planar and spatial scenarios

    t0 = time.perf_counter()
    out = {"key": key, "status": "failed", "metrics": {}, "error": None, "payload": None, "pid": os.getpid()}
    try:
        scenario = build(dict(params))
        res = simulate(scenario)
        out["validity"] = validity_columns(res)  # of every run, whatever summarize returns
        metrics = summarize(res, dict(params))
        if not isinstance(metrics, Mapping):
            raise TypeError(f"summarize returned {type(metrics).__name__}, not a dict of scalars")
        out["metrics"] = {str(k): _scalar(k, v) for k, v in metrics.items()}
        names = [n for pat in (channels or ()) for n in res.names(pat)]
        out["payload"] = {"time": res.time, "channels": {n: res.channels[n] for n in dict.fromkeys(names)},
                          "units": {n: res.units.get(n, "") for n in names}, "meta": res.meta,
                          "summary": res.summary(), "complete": res.complete}
        out["status"] = "ok"
    except SolveError as e:
        out["error"] = f"SolveError: {e}"
        out["time_reached"] = e.time_reached
        out["validity"] = validity_columns(e.partial_results, failed=True)
    except Exception as e:  # noqa: BLE001 - any failure of one run is recorded, the study goes on
        tb = traceback.format_exc(limit=8)
        out["error"] = f"{type(e).__name__}: {e}"
        out["traceback"] = tb
    out["wall_time"] = time.perf_counter() - t0
    return out


# ----------------------------------------------------------------------------- executors
def _worker_count(workers):
    if workers is None:
        return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1))
    if isinstance(workers, bool) or not isinstance(workers, (int, np.integer)) or workers < 1:
        raise SpecError("workers", workers, "must be an integer >= 1 (or None for one per core)")
    return int(workers)


def _local_context():
    if "forkserver" in mp.get_all_start_methods():
        ctx = mp.get_context("forkserver")
        ctx.set_forkserver_preload(_PRELOAD)
        return ctx
    return mp.get_context("spawn")


def _iter_local(tasks, n_workers, log) -> Iterator[dict]:
    """Yield run outputs as they finish; one fresh process per run (max_tasks_per_child=1).

    A worker that dies without a Python exception (crash, out of memory) breaks the pool and every
    run in flight with it; those runs are then re-run one at a time so the culprit is identified
    and the innocent ones are not recorded as failed.
    """
    ctx = _local_context()
    queue = collections.deque(tasks)
    suspects: collections.deque = collections.deque()
    pool = cf.ProcessPoolExecutor(max_workers=n_workers, mp_context=ctx, max_tasks_per_child=1,
                                  initializer=_ignore_sigint)
    inflight: Dict[cf.Future, tuple] = {}
    try:
        while queue or suspects or inflight:
            if suspects:
                if not inflight:
                    t = suspects.popleft()
                    inflight[pool.submit(execute_run, *t)] = (t, True)
            else:
                while queue and len(inflight) < n_workers:
                    t = queue.popleft()
                    inflight[pool.submit(execute_run, *t)] = (t, False)
            done, _ = cf.wait(inflight, return_when=cf.FIRST_COMPLETED)
            broken = False
            for fut in done:
                t, alone = inflight.pop(fut)
                try:
                    yield fut.result()
                except cf.process.BrokenProcessPool:
                    broken = True
                    if alone:
                        yield {"key": t[2], "status": "failed", "metrics": {}, "payload": None, "wall_time": math.nan,
                               "error": "worker process died without a Python exception (crash or out of memory)"}
                    else:
                        suspects.append(t)
            if broken:
                for fut, (t, alone) in list(inflight.items()):
                    suspects.append(t)
                inflight.clear()
                log.warning("a worker process died; re-running the %d runs in flight one at a time", len(suspects))
                pool.shutdown(wait=True, cancel_futures=True)
                pool = cf.ProcessPoolExecutor(max_workers=n_workers, mp_context=ctx, max_tasks_per_child=1,
                                  initializer=_ignore_sigint)
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _dask_client(scheduler, n_workers, log):
    try:
        from distributed import Client, LocalCluster
    except ImportError as e:  # pragma: no cover - it is a dependency
        raise SpecError("executor", "dask", f"needs dask[distributed] ({e})") from None
    if scheduler:
        try:
            return Client(scheduler, timeout="10s", set_as_default=False), None
        except (OSError, TimeoutError) as e:
            raise SpecError("scheduler", scheduler, f"no Dask scheduler answered there ({type(e).__name__}: {e})") from None
    import dask

    # workers started by forkserver with the package preloaded: spawning each worker with a fresh
    # interpreter re-imported numpy/scipy/exudyn/vbi_exudyn (about 1 s per worker, measured)
    # the worker's statistical profiler samples the running task every 10 ms: measured 10-15 %
    # slower runs with it on
    with dask.config.set({"distributed.worker.multiprocessing-method": "forkserver",
                          "distributed.worker.profile.enabled": False}):
        import multiprocessing as mp

        mp.set_forkserver_preload(list(_PRELOAD))
        cluster = LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True, dashboard_address=None,
                               silence_logs=logging.ERROR)
    log.info("started a Dask LocalCluster with %d worker processes", n_workers)
    return Client(cluster, set_as_default=False), cluster


def _iter_dask(tasks, client) -> Iterator[dict]:
    from distributed import as_completed

    futs = {client.submit(execute_run, *t, key=f"vbi-run-{i}-{os.getpid()}-{time.time_ns()}", pure=False): t
            for i, t in enumerate(tasks)}
    try:
        for fut in as_completed(futs, loop=client.loop):  # loop: the client is not set as default
            t = futs[fut]
            try:
                yield fut.result()
            except Exception as e:  # noqa: BLE001 - e.g. KilledWorker: record it, go on
                yield {"key": t[2], "status": "failed", "metrics": {}, "payload": None, "wall_time": math.nan,
                       "error": f"Dask: {type(e).__name__}: {e}"}
    finally:
        for f in futs:
            f.cancel()


# ----------------------------------------------------------------------------- the table
def _param_value(v):
    if isinstance(v, np.generic):
        v = v.item()
    if v is None or isinstance(v, (bool, int, float, str)):
        return v
    return str(getattr(v, "name", v))


def results_table(runs: Sequence[Run], records: Mapping[str, dict]) -> "pandas.DataFrame":
    """Tidy table: one row per run (in ``runs`` order): key, params..., metrics..., valid, n_validity,
    validity_kinds, stopped (see :func:`vbi_exudyn.study.metrics.validity_columns`; empty for runs
    stored before these existed or pending), status, wall_time, error."""
    import pandas as pd

    pnames = list(dict.fromkeys(n for r in runs for n in r.params))
    mnames = list(dict.fromkeys(n for r in runs for n in (records.get(r.key, {}).get("metrics") or {})))
    clash = set(pnames) | set(RESERVED_COLUMNS)
    mcols = {m: (f"{m}_metric" if m in clash else m) for m in mnames}
    rows = []
    for r in runs:
        rec = records.get(r.key, {})
        row = {"key": r.key}
        row.update({n: _param_value(r.params.get(n)) for n in pnames})
        met = rec.get("metrics") or {}
        row.update({mcols[m]: (math.nan if met.get(m) is None else met.get(m)) for m in mnames})
        if "valid" in rec:
            row.update({c: rec.get(c) for c in VALIDITY_COLUMNS})
        else:  # pending, or stored before the validity columns existed
            row.update(valid=None, n_validity=None, validity_kinds="", stopped="")
        row.update(status=rec.get("status", "pending"), wall_time=rec.get("wall_time", math.nan),
                   error=rec.get("error") or "")
        rows.append(row)
    df = pd.DataFrame(rows, columns=["key", *pnames, *mcols.values(), *VALIDITY_COLUMNS, "status", "wall_time", "error"])
    for c in df.columns:
        if df[c].dtype == object:
            kinds = {type(v) for v in df[c] if v is not None and not (isinstance(v, float) and math.isnan(v))}
            if len(kinds) > 1 or (kinds and not kinds <= {str, bool}):
                df[c] = df[c].map(lambda v: "" if v is None else str(v))  # Parquet wants one type a column
    return df


def write_table(df, out_dir) -> None:
    """``table.parquet`` and ``table.csv`` in ``out_dir``, each written atomically."""
    import io

    buf = io.BytesIO()
    df.to_parquet(buf, engine="pyarrow", index=False)
    atomic_write_bytes(Path(out_dir) / "table.parquet", buf.getvalue())
    atomic_write_bytes(Path(out_dir) / "table.csv", df.to_csv(index=False).encode())


# ----------------------------------------------------------------------------- run_grid
def _logger(out_dir: Path) -> logging.Logger:
    log = logging.getLogger(f"vbi_exudyn.study[{out_dir.resolve()}]")
    log.setLevel(logging.INFO)
    log.propagate = False
    for h in list(log.handlers):
        log.removeHandler(h)
        h.close()
    h = logging.FileHandler(out_dir / "study.log")
    h.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(message)s"))
    log.addHandler(h)
    return log


def run_grid(runs: Sequence[Run], build: Callable, summarize: Callable, out_dir, *, executor: str = "local",
             workers: Optional[int] = None, scheduler: Optional[str] = None, resume: bool = False,
             progress: bool = True, channels: Optional[Sequence[str]] = DEFAULT_CHANNELS):
    """Run every run of a study, each in its own worker process, and tabulate the results.

    Parameters
    ----------
    runs : list of Run
        Unique keys; ``params`` are handed to ``build`` and ``summarize``.
    build : callable
        ``build(params) -> Scenario``; a module-level function (picklable).
    summarize : callable
        ``summarize(results, params) -> dict`` of scalars (the metrics columns).
    out_dir : path
        Study directory (see :mod:`vbi_exudyn.study.store`).
    executor : {'local', 'dask'}
        ``'local'``: a process pool, one fresh process per run (forkserver, else spawn).
        ``'dask'``: Dask distributed on ``scheduler`` or on a LocalCluster started here
        (``processes=True, threads_per_worker=1``); worker processes are reused, each run builds a
        fresh Exudyn system.
    workers : int, optional
        Processes (local, or LocalCluster workers); default one per core.
    scheduler : str, optional
        Address of a running Dask scheduler (``executor='dask'`` only).
    resume : bool
        Skip runs already finished in ``out_dir`` (failed runs are tried again). Without it, an
        ``out_dir`` that already holds runs is an error.
    progress : bool
        Show a tqdm bar (counts, failures, ETA). The log ``out_dir/study.log`` is always written.
    channels : sequence of str, optional
        Glob patterns of the channels stored per run (all channels' min/max/absmax are stored anyway).

    Returns
    -------
    pandas.DataFrame
        One row per run: ``key``, params..., metrics..., ``status`` ('ok' | 'failed'), ``wall_time`` [s],
        ``error``. Also written to ``table.parquet`` and ``table.csv``.

    Raises
    ------
    SpecError
        Before any simulation: unknown executor, bad workers, scheduler with the local executor or not
        answering, duplicate keys, a stored run whose params differ, or ``build`` failing with a
        SpecError (e.g. a record missing from a suite) for any run.
    """
    if executor not in EXECUTORS:
        raise SpecError("executor", executor, f"unknown executor; choose one of {', '.join(EXECUTORS)}")
    if scheduler and executor != "dask":
        raise SpecError("scheduler", scheduler, f"is only used with executor='dask' (executor={executor!r})")
    n_workers = _worker_count(workers)
    runs = list(runs)
    for r in runs:
        if not isinstance(r, Run):
            raise SpecError("runs", r, "must be a list of vbi_exudyn.study.Run")
        clash = set(r.params) & set(RESERVED_COLUMNS)
        if clash:
            raise SpecError("Run.params", sorted(clash)[0], f"is a reserved column name ({', '.join(RESERVED_COLUMNS)})")
    keys = [r.key for r in runs]
    if len(set(keys)) != len(keys):
        raise SpecError("runs", collections.Counter(keys).most_common(1)[0][0], "run key appears twice")
    from .store import run_file_stem

    stems = [run_file_stem(k) for k in keys]
    if len(set(s.lower() for s in stems)) != len(stems):
        raise SpecError("runs", keys[0], "two run keys map to the same file name (they differ only in case?)")
    out_dir = Path(out_dir)
    store = StudyStore(out_dir)
    store.acquire()
    try:
        return _run_grid(runs, portable(build), portable(summarize), store, executor, n_workers, scheduler, resume,
                         progress, tuple(channels or ()))
    finally:
        store.release()


def _run_grid(runs, build, summarize, store, executor, n_workers, scheduler, resume, progress, channels):
    from tqdm.auto import tqdm

    log = _logger(store.root)
    stale = store.remove_stale_temp_files()
    records = store.read_records()
    if records and not resume:
        raise SpecError("out_dir", str(store.root), f"already holds {len(records)} runs; pass resume=True "
                        "(--resume) to continue that study, or choose another directory")
    by_key = {r.key: r for r in runs}
    for k, rec in records.items():
        if k in by_key and json.dumps(jsonable(dict(by_key[k].params)), sort_keys=True) != \
                json.dumps(jsonable(rec.get("params", {})), sort_keys=True):
            raise SpecError("runs", k, f"is stored in {store.root} with other parameters {rec.get('params')}; "
                            "the study definition changed (use a new out_dir)")
    todo = [r for r in runs if records.get(r.key, {}).get("status") != "ok"]
    n_done = len(runs) - len(todo)
    log.info("study in %s: %d runs, %d already finished, %d to run, executor=%s, workers=%d%s%s", store.root,
             len(runs), n_done, len(todo), executor, n_workers, f", scheduler={scheduler}" if scheduler else "",
             f" (removed {stale} temp files of a killed run)" if stale else "")

    # every scenario is built here first (specs only, cheap): a bad spec or a record missing from a
    # suite stops the study before any simulation, instead of failing run after run
    t0 = time.perf_counter()
    for r in todo:
        try:
            build(dict(r.params))
        except SpecError as e:
            log.error("run %s: %s", r.key, e)
            raise SpecError(e.field, e.value, f"{str(e).split(': ', 1)[-1]} (run {r.key!r}; no run was started)") from None
        except RecordFormatError as e:  # a bad record file fails every run that reads it: stop here too
            log.error("run %s: %s", r.key, e)
            raise RecordFormatError(e.path, e.line, f"{str(e).split(': ', 1)[-1]} (run {r.key!r}; no run was "
                                    "started)") from None
        except Exception:  # noqa: BLE001 - not a spec problem: the worker runs it again and records the failure
            pass
    log.info("checked %d scenarios in %.2f s", len(todo), time.perf_counter() - t0)

    tasks = [(build, summarize, r.key, dict(r.params), channels) for r in todo]
    cluster = client = None
    if tasks and executor == "dask":
        # connect first: an unreachable scheduler is an error before the progress bar and any run
        client, cluster = _dask_client(scheduler, n_workers, log)
    bar = tqdm(total=len(runs), initial=n_done, unit="run", disable=not progress, dynamic_ncols=True,
               desc=store.root.name, file=sys.stderr)
    n_failed = 0
    bar.set_postfix(failed=n_failed)
    t_start = time.perf_counter()
    try:
        if not tasks:
            it = iter(())
        elif executor == "local":
            it = _iter_local(tasks, n_workers, log)
        else:
            it = _iter_dask(tasks, client)
        for out in it:
            r = by_key[out["key"]]
            rec = {"key": r.key, "params": dict(r.params), "status": out["status"], "metrics": out.get("metrics", {}),
                   "wall_time": out.get("wall_time", math.nan), "error": out.get("error"),
                   "finished_at": time.strftime("%Y-%m-%dT%H:%M:%S")}
            if "time_reached" in out:
                rec["time_reached"] = out["time_reached"]
            if out.get("validity"):
                rec.update(out["validity"])
            records[r.key] = store.write_run(rec, out.get("payload"))
            store.write_manifest(records.values())
            if out["status"] == "ok":
                log.info("run %s ok in %.2f s", r.key, rec["wall_time"])
            else:
                n_failed += 1
                log.error("run %s FAILED after %.2f s: %s%s", r.key, rec["wall_time"], rec["error"],
                          ("\n" + out["traceback"]) if out.get("traceback") else "")
            bar.update(1)
            bar.set_postfix(failed=n_failed)
    except KeyboardInterrupt:
        log.warning("interrupted; finished runs are stored, rerun with resume to continue")
        raise
    finally:
        bar.close()
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    elapsed = time.perf_counter() - t_start
    store.write_manifest(records.values())
    df = results_table(runs, records)
    write_table(df, store.root)
    log.info("done: %d ok, %d failed, %d run now in %.1f s", int((df.status == "ok").sum()),
             int((df.status == "failed").sum()), len(tasks), elapsed)
    for h in list(log.handlers):
        log.removeHandler(h)
        h.close()
    return df
