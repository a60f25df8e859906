"""Study scripts and study files, the generic study runner and the ``vbi-exudyn study`` command.

A **study script** is a module with

* ``PARAMETERS`` – name -> default of every run parameter (so it is also a model script);
* ``GRID`` – axis name -> values (cartesian product, see :func:`grid`); ``QUICK`` and
  ``QUICK_GRID`` replace parameters / axes in quick mode;
* ``build_run(**params) -> Scenario`` (or ``build``);
* optional ``summarize(results, params) -> dict`` (default :func:`bridge_metrics`),
  ``LIMIT_STATES`` (sequence of :class:`LimitState`), ``IM`` (table column of the intensity),
  ``RECORD`` (column naming the record, default ``'record'``), ``EDPS`` (metrics for IDA plots),
  ``FRAGILITY_METHOD`` (``'binomial'`` or ``'censored'``), ``CHANNELS`` (stored channel patterns);
* or ``run_study(out_dir, *, executor, workers, scheduler, resume, quick)``, which then does
  everything itself (the CLI calls it instead of the generic runner).

A **study file** (``.json``) names a model script (a path as given, relative to the current
directory, or relative to the study file) and the same items::

    {"model": "models/benchmarks/fryba.py", "parameters": {"elements": 8},
     "grid": {"speed_kmh": [100, 200]}, "quick_grid": {"speed_kmh": [100]},
     "im": "speed_kmh", "edps": ["max_deck_uy"],
     "limit_states": [{"name": "uy > 2 mm", "metric": "max_deck_uy", "threshold": 0.002}]}
"""
from __future__ import annotations

import hashlib
import json
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Dict, Optional, Sequence

from ..errors import SpecError


@dataclass(frozen=True)
class KwargsCall:
    """Picklable adaptor: ``KwargsCall(f)(params) == f(**params)``."""

    fn: Callable

    def __call__(self, params):
        return self.fn(**params)


@dataclass(frozen=True)
class StudyDefinition:
    """Everything the generic runner needs, resolved from a script or a file."""

    name: str
    runs: tuple
    build: Callable
    summarize: Callable
    limit_states: tuple = ()
    im: Optional[str] = None
    record: str = "record"
    edps: tuple = ()
    fragility_method: str = "binomial"
    channels: Optional[tuple] = None
    run_study: Optional[Callable] = None


def _find(path) -> Path:
    """As given (absolute or relative to the current directory), then ``./models/``,
    ``./models/studies/``; never relative to the installed package."""
    from ..model_script import find_script

    p = find_script(str(path), field="study", subdirs=("models", "models/studies"))
    if p.suffix not in (".py", ".json"):
        raise SpecError("study", str(path), "must be a study script (.py) or a study file (.json)")
    return p


def load_study_module(path):
    """Import a study script under a unique module name (kept in ``sys.modules``)."""
    from .core import _script_module

    import os

    p = _find(path)
    name = f"seismic_traffic_{p.stem}_{hashlib.sha1(str(p).encode()).hexdigest()[:8]}"
    try:
        return _script_module(str(p), name)
    except (SpecError, KeyboardInterrupt):
        raise
    except SyntaxError as e:
        sys.modules.pop(name, None)
        raise SpecError("study", str(p), f"is not valid Python (line {e.lineno}: {e.msg})") from None
    except Exception as e:  # noqa: BLE001 - the user's script failed while it was imported
        sys.modules.pop(name, None)
        if os.environ.get("VBI_EXUDYN_TRACEBACK"):
            raise
        raise SpecError("study", str(p), f"failed on import: {type(e).__name__}: {' '.join(str(e).split())} "
                        "(set VBI_EXUDYN_TRACEBACK=1 to see where)") from None


def _runs(parameters: Dict, axes: Dict, where: str):
    from .core import Run, grid

    if not isinstance(axes, dict) or not axes:
        raise SpecError(where, axes, "must be a non-empty dict axis -> values")
    if parameters:
        for a in axes:
            if a not in parameters:
                raise SpecError(where, a, f"is not a parameter; valid names: {', '.join(sorted(parameters))}")
    return tuple(Run(key=r.key, params={**parameters, **r.params}) for r in grid(**axes))


def _limit_states(items) -> tuple:
    from .metrics import LimitState

    out = []
    for it in items or ():
        if isinstance(it, LimitState):
            out.append(it)
            continue
        if not isinstance(it, dict) or set(it) != {"name", "metric", "threshold"}:
            raise SpecError("limit_states", it, "each limit state needs exactly name, metric and threshold")
        out.append(LimitState(**it))
    return tuple(out)


_STUDY_FILE_KEYS = {"model": str, "parameters": dict, "quick": dict, "grid": dict, "quick_grid": dict, "im": str,
                    "record": str, "edps": list, "limit_states": list, "fragility_method": str, "channels": list}


def _read_study_file(p: Path) -> dict:
    """The study file's JSON object, its keys and their types checked (SpecError naming the key)."""
    try:
        spec = json.loads(p.read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise SpecError("study file", str(p), "is not a UTF-8 text file") from None
    except json.JSONDecodeError as e:
        raise SpecError("study file", str(p), f"is not valid JSON (line {e.lineno}, column {e.colno}: {e.msg})") from None
    if not isinstance(spec, dict):
        raise SpecError("study file", str(p), f"must hold a JSON object, not a {type(spec).__name__}")
    for k, v in spec.items():
        if k not in _STUDY_FILE_KEYS:
            raise SpecError("study file key", k, f"unknown; valid keys: {', '.join(_STUDY_FILE_KEYS)}")
        if not isinstance(v, _STUDY_FILE_KEYS[k]):
            raise SpecError(f"study file '{k}'", v, f"must be a JSON {_STUDY_FILE_KEYS[k].__name__.replace('dict', 'object').replace('str', 'string').replace('list', 'array')}")
    if "model" not in spec:
        raise SpecError("study file", str(p), "names no 'model' script")
    return spec


def load_study(path, *, quick: bool = False) -> StudyDefinition:
    """Resolve a study script (``.py``) or study file (``.json``) into a :class:`StudyDefinition`."""
    from .core import ScriptFunction
    from .metrics import default_summarize

    p = _find(path)
    if p.suffix == ".json":
        spec = _read_study_file(p)
        from ..model_script import find_script

        try:  # as given / relative to the current directory, then relative to the study file
            model = find_script(str(spec["model"]), field="study file 'model'")
        except SpecError:
            beside = p.parent / str(spec["model"])
            if Path(spec["model"]).is_absolute() or not beside.is_file():
                raise
            model = beside.resolve()
        mod = load_study_module(model)  # the model script, as a module
        params = {**mod.PARAMETERS, **spec.get("parameters", {})}
        if quick:
            params.update(getattr(mod, "QUICK", {}))
            params.update(spec.get("quick", {}))
        axes = dict(spec.get("grid", {}))
        if quick:
            axes.update(spec.get("quick_grid", {}))
        build = KwargsCall(ScriptFunction(str(model), "build", mod.__name__))
        return StudyDefinition(name=p.stem, runs=_runs(params, axes, "grid"), build=build,
                               summarize=default_summarize, limit_states=_limit_states(spec.get("limit_states")),
                               im=spec.get("im"), record=spec.get("record", "record"),
                               edps=tuple(spec.get("edps", ())),
                               fragility_method=spec.get("fragility_method", "binomial"),
                               channels=tuple(spec["channels"]) if "channels" in spec else None)
    mod = load_study_module(p)
    if hasattr(mod, "run_study"):
        return StudyDefinition(name=p.stem, runs=(), build=None, summarize=None, run_study=mod.run_study)
    fn_name = "build_run" if hasattr(mod, "build_run") else "build" if hasattr(mod, "build") else None
    if fn_name is None or not hasattr(mod, "GRID"):
        raise SpecError("study", str(p), "defines neither run_study nor GRID with build_run (or build)")
    params = dict(getattr(mod, "PARAMETERS", {}))
    if quick:
        params.update(getattr(mod, "QUICK", {}))
    axes = dict(mod.GRID)
    if quick:
        axes.update(getattr(mod, "QUICK_GRID", {}))
    summarize = ScriptFunction(str(p), "summarize", mod.__name__) if hasattr(mod, "summarize") else default_summarize
    return StudyDefinition(name=p.stem, runs=_runs(params, axes, "GRID"),
                           build=KwargsCall(ScriptFunction(str(p), fn_name, mod.__name__)), summarize=summarize,
                           limit_states=_limit_states(getattr(mod, "LIMIT_STATES", ())), im=getattr(mod, "IM", None),
                           record=getattr(mod, "RECORD", "record"), edps=tuple(getattr(mod, "EDPS", ())),
                           fragility_method=getattr(mod, "FRAGILITY_METHOD", "binomial"),
                           channels=tuple(mod.CHANNELS) if hasattr(mod, "CHANNELS") else None)


def postprocess(table, out_dir, *, im: Optional[str], record: str = "record", edps: Sequence[str] = (),
                limit_states: Sequence = (), method: str = "binomial") -> list:
    """IDA plots (``ida_<edp>.png``) and fragility fits (``fragility.csv``, ``fragility.png``).

    Returns the paths written. Needs an intensity column ``im``; without it nothing is done.
    """
    from .analysis import fit_fragilities, fragility_table, plot_fragility, plot_ida
    from .store import atomic_write_text

    out = Path(out_dir)
    written = []
    ok = table[table["status"] == "ok"]
    if im is None or ok.empty:
        return written
    if record in table.columns:
        for edp in edps:
            written.append(plot_ida(table, out / f"ida_{edp}.png", im=im, edp=edp, record=record,
                                    limit_states=limit_states))
    if limit_states:
        fits = fit_fragilities(table, limit_states, im=im, record=record, method=method)
        ft = fragility_table(fits, limit_states)
        atomic_write_text(out / "fragility.csv", ft.to_csv(index=False))
        written.append(out / "fragility.csv")
        written.append(plot_fragility(table, fits, limit_states, out / "fragility.png", im=im))
    return written


def run_study_script(path, out_dir, *, executor: str = "local", workers: Optional[int] = None,
                     scheduler: Optional[str] = None, resume: bool = False, quick: bool = False,
                     progress: bool = True):
    """Run a study script or file: its own ``run_study`` if it has one, else the generic grid.

    Returns the study table (or whatever ``run_study`` returns).
    """
    from .core import DEFAULT_CHANNELS, EXECUTORS, run_grid

    # checked here too so a study's own run_study gets the same clear errors up front
    if executor not in EXECUTORS:
        raise SpecError("--executor", executor, f"unknown executor; choose one of {', '.join(EXECUTORS)}")
    if scheduler and executor != "dask":
        raise SpecError("--scheduler", scheduler, "is only used with --executor dask")
    study = load_study(path, quick=quick)
    if study.run_study is not None:
        return study.run_study(Path(out_dir), executor=executor, workers=workers, scheduler=scheduler,
                               resume=resume, quick=quick)
    table = run_grid(list(study.runs), study.build, study.summarize, out_dir, executor=executor, workers=workers,
                     scheduler=scheduler, resume=resume, progress=progress,
                     channels=DEFAULT_CHANNELS if study.channels is None else study.channels)
    postprocess(table, out_dir, im=study.im, record=study.record, edps=study.edps, limit_states=study.limit_states,
                method=study.fragility_method)
    return table


# ----------------------------------------------------------------------------- CLI
def add_parser(subparsers) -> None:
    """Register ``vbi-exudyn study`` on the CLI's subparsers."""
    s = subparsers.add_parser("study", help="run a study script (grid of runs) in parallel, resumable")
    s.add_argument("script", help="study script (.py) or study file (.json), e.g. models/studies/ida_demo.py")
    s.add_argument("--executor", default="local", help="local (process pool, default) or dask")
    s.add_argument("--workers", type=int, default=None, help="worker processes (default: one per core)")
    s.add_argument("--scheduler", default=None, help="address of a running Dask scheduler (with --executor dask)")
    s.add_argument("--out", required=True, help="study directory")
    s.add_argument("--resume", action="store_true", help="continue a study in --out, skipping finished runs")
    s.add_argument("--quick", action="store_true", help="the script's QUICK settings and QUICK_GRID")
    s.add_argument("--records", metavar="DIR", default=None,
                   help="directory of real record files (else $VBI_EXUDYN_RECORDS, ./shared/records, ../shared/records)")
    s.add_argument("--no-progress", action="store_true", help="no progress bar (the log file is still written)")
    s.add_argument("--allow-implausible", action="store_true",
                   help="accept implausible input in every run (also set in the worker processes)")
    s.set_defaults(func=cmd_study)


def resume_command(args) -> str:
    """The command line that continues the study ``args`` describes."""
    import shlex

    parts = ["vbi-exudyn", "study", args.script, "--out", str(args.out), "--resume"]
    if args.executor != "local":
        parts += ["--executor", args.executor]
    if args.workers is not None:
        parts += ["--workers", str(args.workers)]
    if args.scheduler:
        parts += ["--scheduler", args.scheduler]
    if args.quick:
        parts.append("--quick")
    if args.records:
        parts += ["--records", str(args.records)]
    return " ".join(shlex.quote(p) for p in parts)


def cmd_study(args) -> int:
    """``vbi-exudyn study``: 0 if every run finished, 4 if some failed (they are in the table)."""
    from ..cli import EXIT_INTERRUPTED, records_option, require
    from ..results import check_output_dir

    require(["pandas", "pyarrow"] + (["distributed"] if args.executor == "dask" else []), "study",
            "vbi-exudyn study")
    if args.workers is not None and args.workers < 1:
        raise SpecError("--workers", args.workers, "must be an integer >= 1 (or leave it out: one per core)")
    check_output_dir(args.out)  # a file, under a file or read-only: before anything runs
    try:
        with records_option(args.records):
            table = run_study_script(args.script, args.out, executor=args.executor, workers=args.workers,
                                     scheduler=args.scheduler, resume=args.resume, quick=args.quick,
                                     progress=not args.no_progress and sys.stderr.isatty())
    except KeyboardInterrupt:
        print(f"interrupted (Ctrl-C); finished runs are stored in {args.out}; continue with: {resume_command(args)}",
              file=sys.stderr)
        return EXIT_INTERRUPTED
    out = Path(args.out)
    if table is None or not hasattr(table, "columns") or "status" not in table.columns:
        print(f"study {args.script} finished; results in {out}")
        return 0
    n_ok = int((table["status"] == "ok").sum())
    failed = table[table["status"] != "ok"]
    print(f"study {args.script}: {len(table)} runs, {n_ok} ok, {len(failed)} failed; "
          f"table {out / 'table.parquet'} and {out / 'table.csv'}, log {out / 'study.log'}")
    for _, r in failed.iterrows():
        print(f"  FAILED {r['key']}: {r['error']}", file=sys.stderr)
    pngs = sorted(p.name for p in out.glob("*.png"))
    if pngs:
        print("plots: " + ", ".join(pngs))
    if (out / "fragility.csv").exists():
        print((out / "fragility.csv").read_text().strip())
    return 0 if failed.empty else 4
