"""Model description as data: frozen dataclasses in SI units, validated on creation; one description
for planar and spatial models (the dimension is ``DeckSpec.space``)."""
from .deck import (  # noqa: F401
    DeckSpec,
    Lane,
    SupportSpec,
    elastomeric_bearing,
    fixed_bearing,
    friction_bearing,
    high_damping_rubber_bearing,
    jra_seat_length,
    lead_rubber_bearing,
    movable_bearing,
    pinned,
    roller,
    spring_support,
)
from .pier import PierCapacity, PierSpec  # noqa: F401
from .excitation import Excitation, GroundExcitation  # noqa: F401
from .damping import DampingSpec  # noqa: F401
from .vehicles import (  # noqa: F401
    AxleSpec,
    VehicleSpec,
    sprung_mass,
    quarter_car,
    half_car,
    three_axle_truck,
)
from .travel import MovingForce, PointMass, SpeedProfile, VehiclePlacement  # noqa: F401
from .scenario import Scenario, SolverSpec, OutputSpec  # noqa: F401

#: the public spec names; ``vbi_exudyn`` re-exports every one (tests/test_package_namespace.py)
__all__ = ["DeckSpec", "Lane", "SupportSpec", "elastomeric_bearing", "fixed_bearing", "friction_bearing",
           "high_damping_rubber_bearing", "jra_seat_length", "lead_rubber_bearing", "movable_bearing", "pinned",
           "roller", "spring_support", "PierCapacity", "PierSpec", "Excitation", "GroundExcitation", "AxleSpec",
           "VehicleSpec", "sprung_mass", "quarter_car", "half_car", "three_axle_truck", "MovingForce", "PointMass",
           "SpeedProfile", "VehiclePlacement", "Scenario", "SolverSpec", "OutputSpec", "DampingSpec"]
