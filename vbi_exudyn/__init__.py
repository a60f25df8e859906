"""vbi_exudyn: seismic vehicle-bridge interaction in Exudyn.

Data flow: specs (frozen dataclasses, SI units) -> :class:`Scenario` ->
:func:`compile_scenario` (a fresh Exudyn system with named handles) ->
:func:`simulate` -> :class:`Results` (named channels).
"""

__version__ = "0.1.0"

from .errors import SpecError, RecordFormatError, SolveError  # noqa: F401
from .specs import *  # noqa: F401,F403
from .results import Results  # noqa: F401
from .engine.model import CompiledModel, compile_scenario, simulate  # noqa: F401
from .roughness import RoughnessProfile, iso8608_profile, profile_from_file  # noqa: F401
# post-processing; the functions stay in their modules (vx.vehicle_safety.vehicle_safety,
# vx.comfort.comfort) so that the package attributes keep naming the modules
from .vehicle_safety import VehicleSafety, safety_summary, safety_table  # noqa: F401
from .comfort import AxisComfort, ComfortReport, comfort_table  # noqa: F401
from .specs.three_d import (Deck3DSpec, Excitation3D, GroundMotion3D, Lane, Output3DSpec, Scenario3D,  # noqa: F401,E402
                            Transverse3D, Vehicle3DSpec, VehiclePlacement3D)
from .engine.three_d.model import CompiledModel3D, compile_scenario_3d, simulate_3d  # noqa: F401,E402
from .specs.three_d import Bearing3D, SupportLine3D, Substructure3D  # noqa: F401,E402
from .engine.model import simulate as _simulate_2d  # noqa: E402


def simulate(scenario):  # noqa: F811
    """Compile ``scenario`` into a fresh system and run it: a :class:`Scenario` in 2D, a
    :class:`Scenario3D` in 3D (:func:`simulate_3d`)."""
    if isinstance(scenario, Scenario3D):
        return simulate_3d(scenario)
    return _simulate_2d(scenario)
