"""Command line: ``vbi-exudyn run [MODEL_SCRIPT] [--set name=value ...] [--out DIR]`` and
``vbi-exudyn study SCRIPT --out DIR``.

A user error never shows a traceback: one line ``error: ...`` on stderr naming what is wrong and
how to fix it. Exit codes:

* 0 done (a result with validity flags still exits 0: the flags are printed first, ``INVALID
  RESULT: ...``, and stored in ``summary.json``);
* 2 bad input (specs, record files, scripts, paths, options);
* 3 the solver failed: one line ``error: the solver stopped at t = ... s of ... s: <reason>`` with
  the reason (Newton did not converge / singular system / non-finite values), the model item
  where it happened and the last residual (``Results.meta["solver"]["failure"]``); partial
  results are written, marked incomplete;
* 4 a study finished with failed runs;
* 5 the run was stopped because the model left its range (a bearing passed its seat):
  ``STOPPED at t = ... s: ...`` is printed first, the results up to the stop are written with
  ``complete=false`` (``meta["stopped"]``);
* 130 interrupted (Ctrl-C).
"""
from __future__ import annotations

import argparse
import contextlib
import os
import re
import sys
from pathlib import Path
from types import SimpleNamespace

from . import __version__
from .errors import RecordFormatError, SolveError, SpecError

EXIT_BAD_INPUT = 2
EXIT_SOLVER = 3
EXIT_STOPPED = 5
EXIT_INTERRUPTED = 130

#: files `vbi-exudyn run` writes into its output directory (all of them belong to one run)
RUN_FILES = ("results.h5", "results_incomplete.h5", "summary.json", "time_histories.png", "hinge_hysteresis.png")
#: channels of the default table (deck deflections relative to the supports: see Results.deck_deflection_names)
TABLE_PATTERNS = ("pier/*/top/ux_rel", "pier/*/top/ax", "bearing/*/ux_rel", "@deck_deflections", "deck/*/ay",
                  "vehicle/*/body/ay", "vehicle/*/contact_force", "vehicle/*/lift_off")


class UsageError(Exception):
    """A bad command line (argparse's complaint, turned into one line)."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # argparse prints usage + message and exits; we want one line
        raise UsageError(f"{message} (see {self.prog} --help)")


class MissingExtra(Exception):
    """An optional dependency is not installed."""


def require(modules, extra: str, feature: str) -> None:
    """Raise :class:`MissingExtra` naming the pip extra when one of ``modules`` cannot be imported."""
    import importlib

    missing = []
    for m in modules:
        try:
            importlib.import_module(m)
        except ImportError:
            missing.append(m)
    if missing:
        raise MissingExtra(f"{feature} needs the optional package(s) {', '.join(missing)}: install them with "
                           f"python3 -m pip install 'vbi_exudyn[{extra}]'")


def _parse_sets(items):
    out = {}
    for it in items or []:
        if "=" not in it or not it.split("=", 1)[0].strip():
            raise SpecError("--set", it, "must look like name=value")
        k, v = it.split("=", 1)
        out[k.strip()] = v.strip()
    return out


def _summary_table(results, patterns) -> str:
    s = results.summary()
    rows = []
    for pat in patterns:
        names = results.deck_deflection_names() if pat == "@deck_deflections" else results.names(pat)
        for n in names:
            d = s[n]
            rows.append((n, d["min"], d["max"], d["absmax"], d["time_of_absmax"], d["unit"]))
    w = max([len(r[0]) for r in rows] + [7])
    lines = [f"{'channel':<{w}}  {'min':>12} {'max':>12} {'absmax':>12} {'t_absmax':>9}  unit"]
    for n, a, b, c, t, u in rows:
        lines.append(f"{n:<{w}}  {a:12.5g} {b:12.5g} {c:12.5g} {t:9.3f}  {u}")
    return "\n".join(lines)


def records_option(directory):
    """``--records DIR`` (:func:`vbi_exudyn.records.locate.use_records_dir`)."""
    from .records.locate import use_records_dir

    return use_records_dir(directory, field="--records")


def _remove_run_files(out: Path) -> list:
    """Remove the files an earlier ``vbi-exudyn run`` wrote into ``out`` (so a folder never mixes
    two runs); returns their names."""
    gone = []
    for name in RUN_FILES:
        p = out / name
        if p.is_file() or p.is_symlink():
            p.unlink()
            gone.append(name)
    return gone


def _solve_error_text(e: SolveError) -> str:
    """The solver's reason without the time (printed separately): the engine's diagnosis
    (``partial_results.meta["solver"]["failure"]["message"]``) when there is one, else the
    exception's text without its time and without the remark about partial results of older
    engines (the CLI says itself what it wrote)."""
    res = getattr(e, "partial_results", None)
    fail = ((getattr(res, "meta", None) or {}).get("solver") or {}).get("failure") if res is not None else None
    if isinstance(fail, dict) and fail.get("message"):
        return " ".join(str(fail["message"]).split())
    text = str(e).splitlines()[0] if str(e) else type(e).__name__
    text = re.sub(r";? *results up to there are kept \(complete=False\)", "", text)
    text = re.sub(r" *\(solution reached t = [^)]*\)$", "", text)
    text = re.sub(r"the solver stopped at t = \S+ s of \S+ s: ", "", text)
    return text.strip()


class _Progress:
    """tqdm bar over simulated time (stderr, ETA); disabled with --quiet or when stderr is no TTY."""

    #: [s] of wall time before the bar appears: short runs finish without one
    DELAY = 2.0

    def __init__(self, duration: float, *, enabled: bool):
        self.t = 0.0
        self.duration = float(duration)
        self._k = 0
        self.bar = None
        if enabled:
            from tqdm.auto import tqdm

            self.bar = tqdm(total=self.duration, unit="s", file=sys.stderr, delay=self.DELAY, mininterval=0.5,
                            dynamic_ncols=True, desc="simulated time",
                            bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.2f}/{total:.2f} s "
                                       "[{elapsed}<{remaining}]")

    def __call__(self, t: float) -> None:
        self.t = t
        if self.bar is not None:
            self._k += 1
            if self._k % 20 == 0:
                self.bar.update(min(t, self.duration) - self.bar.n)

    def close(self, *, done: bool = False) -> None:
        if self.bar is not None:
            if done:
                self.bar.update(self.duration - self.bar.n)
            self.bar.close()
            self.bar = None


def _simulate(scenario, progress):
    """Compile and run (planar or spatial) with the progress callback."""
    from .engine.model import compile_scenario

    return compile_scenario(scenario).run(progress=progress)


def cmd_run(args) -> int:
    from .results import check_output_dir

    if args.out is not None:  # checked before anything is built or simulated
        check_output_dir(args.out)
    state = {"progress": None, "out": None}
    try:
        with records_option(args.records):
            scenario, params = _build(args)
            out = state["out"] = check_output_dir(args.out if args.out is not None else Path("results") / scenario.name)
            print(f"model {args.script or 'built-in default'}: " + ", ".join(f"{k}={v}" for k, v in params.items()),
                  flush=True)
            prog = state["progress"] = _Progress(scenario.duration, enabled=not args.quiet and sys.stderr.isatty())
            try:
                with _interrupt_flag() as interrupted:
                    res = _simulate(scenario, prog)
            except SolveError as e:
                prog.close()
                if interrupted["yes"]:  # Ctrl-C landed inside a user function Exudyn called: not a failure
                    raise KeyboardInterrupt from e
                return _report_failed_run(e, scenario, out)
            prog.close(done=True)
    except KeyboardInterrupt:
        prog, out = state["progress"], state["out"]
        if prog is not None:
            prog.close()
            where = f"at t = {prog.t:.4g} s of {prog.duration:g} s"
        else:
            where = "before the simulation started"
        kept = ""
        if out is not None and any((out / f).exists() for f in RUN_FILES):
            kept = f" (the earlier files in {out} are untouched)"
        print(f"interrupted (Ctrl-C) {where}; nothing was written{kept}", file=sys.stderr)
        return EXIT_INTERRUPTED
    return _report_run(res, out)


def _build(args):
    """The script's scenario; an exception other than a spec/record error inside the user's script
    becomes one line naming the script (``VBI_EXUDYN_TRACEBACK=1`` shows the traceback)."""
    from .model_script import build_from_script

    try:
        return build_from_script(args.script, _parse_sets(args.set), quick=args.quick)
    except (SpecError, RecordFormatError, KeyboardInterrupt, OSError, MissingExtra):
        raise
    except Exception as e:  # noqa: BLE001 - the user's script failed
        if os.environ.get("VBI_EXUDYN_TRACEBACK"):
            raise
        raise SpecError("model_script", args.script or "built-in default",
                        f"failed while building the scenario: {type(e).__name__}: {_one_line(e)} "
                        "(set VBI_EXUDYN_TRACEBACK=1 to see where)") from None


def _report_failed_run(e: SolveError, scenario, out: Path) -> int:
    why = _solve_error_text(e)
    res = e.partial_results
    t = getattr(e, "time_reached", None)
    when = f" at t = {t:.6g} s of {scenario.duration:g} s" if t is not None else ""
    gone = _remove_run_files(out)
    stale = f"; removed the earlier run's {', '.join(gone)}" if gone else ""
    if res is not None and len(res.time):
        res.meta["error"] = why
        res.complete = False
        try:
            res.save(out, stem="results_incomplete")
        except ValueError as ve:  # non-finite values: Results.save refuses to write them
            print(f"error: the solver stopped{when}: {why}; the partial results hold non-finite values ({ve}), so "
                  f"nothing was written{stale}", file=sys.stderr)
            return EXIT_SOLVER
        print(f"error: the solver stopped{when}: {why}; partial results (complete=false) written to "
              f"{out / 'results_incomplete.h5'} and {out / 'summary.json'}{stale}", file=sys.stderr)
    else:
        print(f"error: the solver stopped{when}: {why}; nothing was written{stale}", file=sys.stderr)
    return EXIT_SOLVER


def stopped_line(res) -> str:
    """``STOPPED at t = ... s: ...`` for a run the engine stopped (``meta["stopped"]``), else ''."""
    m = res.meta
    why = m.get("stopped")
    if not why:
        return ""
    t = m.get("stopped_time")
    when = f" at t = {t:.6g} s" if t is not None else ""
    if why == "unseated":
        parts = []
        for name in m.get("unseated_bearings") or []:
            b = (m.get("bearings") or {}).get(name) or {}
            seat = ((m.get("model_limits") or {}).get("seat_lengths") or {}).get(name)
            u = b.get("displacement_max")
            detail = ", ".join(x for x in (f"relative displacement {u:.3g} m" if u is not None else "",
                                           f"seat length {seat:.3g} m" if seat is not None else "") if x)
            parts.append(f"bearing {name} passed its seat" + (f" ({detail})" if detail else ""))
        what = "; ".join(parts) or "a bearing passed its seat"
        return (f"STOPPED{when}: {what}; the deck lost its support there, so the run ends here "
                "(results up to the stop, complete=false)")
    return f"STOPPED{when}: {why} (results up to the stop, complete=false)"


def _report_run(res, out: Path) -> int:
    from .plots import default_plot, hysteresis_loops, seismic_plot

    from .validity import format_validity

    stop = stopped_line(res)
    if stop:  # a stopped run says so first
        print(stop)
    entries = res.meta.get("validity") or []
    if stop and res.meta.get("stopped") == "unseated":  # the STOPPED line has said it: not twice
        entries = [e for e in entries if e.get("kind") != "unseated"]
    for line in format_validity(SimpleNamespace(meta={"validity": entries})):  # beyond the model's range: first
        print(line)
    print(_summary_table(res, TABLE_PATTERNS))
    for name, h in res.meta.get("hinges", {}).items():
        # the longitudinal-plane hinge (2D and 3D), and in 3D the transverse one (vbi_exudyn.schema)
        for label, d in ([(name, h)] if "ductility" in h else []) + (
                [(f"{name}/transverse", h["transverse"])] if isinstance(h.get("transverse"), dict) else []):
            print(f"hinge {label}: rotation ductility {d['ductility']:.2f}, residual (plastic) rotation "
                  f"{1e3 * d['residual_rotation']:.3f} mrad, dissipated energy {d['dissipated_energy'] / 1e3:.1f} kJ")
    for line in pier_lines(res):
        print(line)
    m = res.meta
    print(f"{m['steps']} steps in {m['wall_time_s']:.2f} s ({1e3 * m['wall_time_s'] / max(m['steps'], 1):.3f} ms/step)")
    _remove_run_files(out)  # one run per folder: no stale plot or incomplete file of an earlier run
    res.save(out)
    pngs = [seismic_plot(res, out / "time_histories.png") if res.names("pier/*") else default_plot(res, out / "time_histories.png")]
    if res.names("pier/*/hinge/rotation"):
        pngs.append(hysteresis_loops(res, out / "hinge_hysteresis.png"))
    print(f"wrote {out / 'results.h5'}, {out / 'summary.json'}, " + ", ".join(str(p) for p in pngs)
          + (" (complete=false: the run was stopped)" if stop else ""))
    return EXIT_STOPPED if stop else 0


def build_parser() -> argparse.ArgumentParser:
    ap = _Parser(prog="vbi-exudyn", description="Seismic vehicle-bridge interaction in Exudyn",
                 epilog="exit codes: 0 done (validity flags, if any, are printed first); 2 bad input; 3 the solver "
                        "failed (one line: time reached, reason, model item, last residual; partial results written); "
                        "4 a study finished with failed runs; 5 the run was stopped because the model left its range "
                        "(a bearing passed its seat; results up to the stop written, complete=false); "
                        "130 interrupted (Ctrl-C)")
    ap.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = ap.add_subparsers(dest="command", required=True, parser_class=_Parser)
    r = sub.add_parser("run", help="run a model script (default: the built-in default model)")
    r.add_argument("script", nargs="?", help="model script, e.g. models/benchmarks/yang_yau.py (a path as given or "
                                             "relative to the current directory)")
    r.add_argument("--set", action="append", metavar="NAME=VALUE", help="override a model parameter")
    r.add_argument("--out", help="output directory (default results/<scenario>); checked before the run")
    r.add_argument("--quick", action="store_true", help="use the script's QUICK settings (short run)")
    r.add_argument("--records", metavar="DIR", help="directory of real record files (else $VBI_EXUDYN_RECORDS, "
                                                    "./shared/records, ../shared/records)")
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    r.add_argument("--allow-implausible", action="store_true",
                   help="accept implausible input (PGA outside 1e-4-3 g, records > 600 s, speeds > 100 m/s, ...)")
    from .study.script import add_parser as add_study_parser  # `vbi-exudyn study` (issue 5)

    add_study_parser(sub)
    return ap


def main(argv=None) -> int:
    ap = build_parser()
    try:
        args = ap.parse_args(argv)
    except UsageError as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except SystemExit as e:  # --help, --version
        return int(e.code or 0)
    try:
        with _implausible_option(getattr(args, "allow_implausible", False)):
            if args.command == "run":
                return cmd_run(args)
            return args.func(args)
    except (SpecError, RecordFormatError, MissingExtra) as e:
        print(f"error: {_one_line(e)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except SolveError as e:  # e.g. the static stage of a study run checked in this process
        print(f"error: the solver stopped: {_solve_error_text(e)}", file=sys.stderr)
        return EXIT_SOLVER
    except KeyboardInterrupt:
        print("interrupted (Ctrl-C)", file=sys.stderr)
        return EXIT_INTERRUPTED
    except IsADirectoryError as e:
        print(f"error: {e.filename}: is a directory; give a file", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as e:  # a file or directory the user named (missing, no permission, disk full, ...)
        print(f"error: {e.filename or ''}: {e.strerror or e}; check the path, its permissions and the free space",
              file=sys.stderr)
        return EXIT_BAD_INPUT
    except UnicodeDecodeError as e:
        print(f"error: a file is not text ({e.reason} at byte {e.start}); give a text file", file=sys.stderr)
        return EXIT_BAD_INPUT


def pier_lines(res) -> list:
    """One line per pier with a capacity (``meta["piers"]``): drift, displacement ductility against the
    allowable one, residual drift and the damage state."""
    out = []
    for name, pier in res.meta.get("piers", {}).items():
        # the longitudinal plane (2D and 3D), and in 3D the transverse one (vbi_exudyn.schema)
        planes = [(name, pier)] + ([(f"{name}/transverse", pier["transverse"])]
                                   if isinstance(pier, dict) and isinstance(pier.get("transverse"), dict) else [])
        for label, p in planes:
            try:
                out.append(f"pier {label}: drift {100 * p['drift_max']:.2f} % (yield {100 * p['drift_yield']:.2f} %, "
                           f"ultimate {100 * p['drift_ultimate']:.2f} %), displacement ductility "
                           f"{p['displacement_ductility']:.2f} (allowable {p['allowable_ductility']:.2f}), residual drift "
                           f"{100 * p['residual_drift']:.3f} %, damage state {p['damage_state']}")
            except (KeyError, TypeError):  # a partial entry (e.g. a result written by an older version)
                continue
    return out


@contextlib.contextmanager
def _interrupt_flag():
    """While the solver runs, remember a Ctrl-C before raising it as usual: Exudyn catches exceptions
    raised inside Python user functions (hinge laws, friction) and reports a failed solve, which the
    CLI must still report as an interruption (exit 130), not as a solver failure."""
    import signal

    flag = {"yes": False}

    def handler(signum, frame):
        flag["yes"] = True
        raise KeyboardInterrupt

    try:
        old = signal.signal(signal.SIGINT, handler)
    except ValueError:  # not the main thread: leave SIGINT alone
        yield flag
        return
    try:
        yield flag
    finally:
        signal.signal(signal.SIGINT, old)


@contextlib.contextmanager
def _implausible_option(enabled: bool):
    """``--allow-implausible``: switch the plausibility checks off for this command, here and in the
    study worker processes it starts (through the environment variable they inherit)."""
    if not enabled:
        yield
        return
    from .errors import ALLOW_IMPLAUSIBLE_ENV, allow_implausible

    old = os.environ.get(ALLOW_IMPLAUSIBLE_ENV)
    os.environ[ALLOW_IMPLAUSIBLE_ENV] = "1"
    try:
        with allow_implausible():
            yield
    finally:
        if old is None:
            os.environ.pop(ALLOW_IMPLAUSIBLE_ENV, None)
        else:
            os.environ[ALLOW_IMPLAUSIBLE_ENV] = old


def _one_line(e) -> str:
    return " ".join(str(e).split())


if __name__ == "__main__":
    sys.exit(main())
