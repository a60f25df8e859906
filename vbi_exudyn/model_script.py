"""Model scripts: a module with ``PARAMETERS`` (name -> default), optional
``QUICK`` (overrides for a quick run) and ``build(**parameters) -> Scenario``."""
from __future__ import annotations

import importlib.util
import pathlib
from types import ModuleType
from typing import Dict, Mapping

from .errors import SpecError


def find_script(name, *, field: str = "model_script", subdirs=("models",)) -> pathlib.Path:
    """Resolve a script path: as given (absolute, or relative to the current working directory),
    then under ``./<subdir>/`` for each of ``subdirs`` (``.py`` may be left out there).

    Never relative to the installed package: after ``pip install .`` the package lives in
    ``site-packages`` and the checkout's ``models/`` is wherever the user keeps it.
    """
    p = pathlib.Path(name).expanduser()
    cwd = pathlib.Path.cwd()
    cands = [p]
    if not p.is_absolute():
        for sub in subdirs:
            cands += [cwd / sub / p, cwd / sub / (str(p) + ".py")]
    for cand in cands:
        if cand.is_file():
            return cand.resolve()
    if p.is_dir():
        raise SpecError(field, str(name), "is a directory; give a .py script file")
    where = "" if p.is_absolute() else f" (relative to the current directory {cwd}" + \
        "".join(f", or under ./{s}/" for s in subdirs) + ")"
    raise SpecError(field, str(name), f"no such file{where}; give the script's path")


def load_script(path) -> ModuleType:
    path = find_script(str(path))
    if path.suffix != ".py":
        raise SpecError("model_script", str(path), "is not a Python file (.py)")
    spec = importlib.util.spec_from_file_location(f"vbi_model_{path.stem}", path)
    mod = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(mod)
    except SpecError:
        raise
    except SyntaxError as e:
        raise SpecError("model_script", str(path), f"is not valid Python (line {e.lineno}: {e.msg})") from None
    except ImportError as e:
        raise SpecError("model_script", str(path), f"cannot be imported ({type(e).__name__}: {e})") from None
    for attr in ("PARAMETERS", "build"):
        if not hasattr(mod, attr):
            raise SpecError("model_script", str(path), f"defines no {attr} (a model script needs PARAMETERS "
                            "and build(**parameters) -> Scenario)")
    if not isinstance(mod.PARAMETERS, Mapping):
        raise SpecError("model_script", str(path), f"PARAMETERS is a {type(mod.PARAMETERS).__name__}, "
                        "not a dict name -> default")
    if not callable(mod.build):
        raise SpecError("model_script", str(path), "build is not a function")
    return mod


def _convert(name: str, text, default):
    if not isinstance(text, str):
        return text
    try:
        if isinstance(default, bool):
            if text.lower() in ("1", "true", "yes", "on"):
                return True
            if text.lower() in ("0", "false", "no", "off"):
                return False
            raise ValueError
        if isinstance(default, int):
            return int(text)
        if isinstance(default, float):
            return float(text)
    except ValueError:
        raise SpecError(name, text, f"cannot be read as {type(default).__name__}") from None
    return text


def resolve_parameters(mod: ModuleType, overrides: Mapping[str, object], *, quick: bool = False) -> Dict[str, object]:
    """Defaults, then ``QUICK`` if asked, then ``overrides``; unknown names are an error."""
    params = dict(mod.PARAMETERS)
    if quick:
        params.update(getattr(mod, "QUICK", {}))
    for k, v in overrides.items():
        if k not in mod.PARAMETERS:
            raise SpecError("--set", k, f"is not a parameter of this model; valid names: {', '.join(sorted(mod.PARAMETERS))}")
        params[k] = _convert(k, v, mod.PARAMETERS[k])
    return params


def build_from_script(path, overrides: Mapping[str, object] = {}, *, quick: bool = False):
    """Scenario and parameters of a model script; ``path=None`` is the built-in default.

    Raises :class:`SpecError` when ``build`` returns anything but a ``Scenario``.
    """
    if path is None:
        from types import SimpleNamespace

        from . import defaults as d

        mod = SimpleNamespace(PARAMETERS=d.SEISMIC_PARAMETERS, QUICK=d.SEISMIC_QUICK, build=d.seismic_scenario)
    else:
        mod = load_script(path)
    params = resolve_parameters(mod, overrides, quick=quick)
    import inspect

    try:
        inspect.signature(mod.build).bind(**params)
    except TypeError as e:
        raise SpecError("model_script", str(path), f"build(**parameters) does not accept its PARAMETERS ({e})") from None
    except ValueError:  # no signature (a builtin): just call it
        pass
    scenario = mod.build(**params)
    from .specs import Scenario

    if not isinstance(scenario, Scenario):
        raise SpecError("model_script", str(path or "built-in default"),
                        f"build() returned {type(scenario).__name__}, not a vbi_exudyn Scenario")
    return scenario, params
