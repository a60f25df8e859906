"""vbi_exudyn: seismic vehicle-bridge interaction in Exudyn.

Data flow: specs (frozen dataclasses, SI units) -> :class:`Scenario` ->
:func:`compile_scenario` (a fresh Exudyn system with named handles) ->
:func:`simulate` -> :class:`Results` (named channels).

``import vbi_exudyn`` is cheap (only the exceptions are imported): every other public name is
imported on first use through a module ``__getattr__`` (PEP 562), so ``vx.Scenario``,
``vx.simulate``, ``vx.vehicle_safety.vehicle_safety`` … work as before, but numpy, scipy and
Exudyn are loaded only when a name needs them. Importing the package changes no process-wide
state (no matplotlib backend, no solver flags, no multiprocessing start method).
"""
from __future__ import annotations

import importlib

__version__ = "0.1.0"

from .errors import RecordFormatError, SolveError, SpecError  # noqa: E402,F401  (light: no imports)

#: the names of ``vbi_exudyn.specs.__all__`` (kept equal by tests/test_package_namespace.py)
_SPECS = ("DeckSpec Lane SupportSpec elastomeric_bearing fixed_bearing friction_bearing high_damping_rubber_bearing "
          "jra_seat_length lead_rubber_bearing movable_bearing pinned roller spring_support PierCapacity PierSpec "
          "Excitation GroundExcitation AxleSpec VehicleSpec sprung_mass quarter_car half_car three_axle_truck "
          "MovingForce PointMass SpeedProfile VehiclePlacement Scenario SolverSpec OutputSpec DampingSpec").split()

#: public name -> module that defines it (imported on first access)
_LAZY = {
    **{n: ".specs" for n in _SPECS},
    "Results": ".results",
    "CompiledModel": ".engine.model", "compile_scenario": ".engine.model", "simulate": ".engine.model",
    "RoughnessProfile": ".roughness", "iso8608_profile": ".roughness", "profile_from_file": ".roughness",
    # post-processing; the functions stay in their modules (vx.vehicle_safety.vehicle_safety,
    # vx.comfort.comfort) so that the package attributes keep naming the modules
    "VehicleSafety": ".vehicle_safety", "safety_summary": ".vehicle_safety", "safety_table": ".vehicle_safety",
    "AxisComfort": ".comfort", "ComfortReport": ".comfort", "comfort_table": ".comfort",
}
#: attribute -> module (the package's own submodules, and the spec modules that the former
#: ``from .specs import *`` exposed as package attributes)
_MODULES = {
    **{m: f".{m}" for m in ("cli", "comfort", "defaults", "engine", "errors", "hysteresis", "model_script", "plots",
                            "records", "reference_bridge", "results", "roughness", "schema", "sections", "specs", "study", "validity",
                            "seismic_traffic", "vehicle_safety")},
    **{m: f".specs.{m}" for m in ("deck", "excitation", "pier", "scenario", "travel", "vehicles")},
}

__all__ = sorted(["SpecError", "RecordFormatError", "SolveError", *_LAZY])


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name], __name__), name)
    elif name in _MODULES:
        value = importlib.import_module(_MODULES[name], __name__)
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value  # later look-ups skip __getattr__
    return value


def __dir__():
    return sorted(set(globals()) | set(_LAZY) | set(_MODULES))
