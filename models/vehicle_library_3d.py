"""3D vehicle library: the 2D library vehicles (models/vehicle_library.py) with left/right wheels,
roll and yaw (SI units).

Every 2D number (masses, pitch inertia, axle positions, suspension, tyres) comes unchanged from
``models/vehicle_library.py`` with its source; each 2D axle becomes a left and a right wheel with
half of its values. The numbers added for 3D are in :data:`EXTRA_3D`.

Sources of the 3D numbers
-------------------------
**All are representative values chosen by this project** (not taken from one publication; none
was verified against a table):

* track widths: 1.55 m (mid-size passenger car), 2.0 m (rigid trucks; the legal overall width
  is 2.5 m in Japan and the EU, the tyre-centre track of a truck axle is about 1.8-2.05 m);
* centre-of-mass heights of the sprung body above the road: 0.55 m (car), 1.5 m (loaded
  two-axle truck), 1.8 m (loaded dump truck). The resulting rigid-vehicle static rollover
  thresholds b / (2 h) are about 1.4 g (car) and 0.56-0.7 g (trucks), the orders of magnitude
  usually quoted for passenger cars (static stability factor) and loaded heavy trucks;
* roll / yaw inertias from the body as a uniform block: roll = m (w^2 + H^2) / 12 with the body
  width w and height H, yaw ~ pitch inertia + roll inertia share (values below);
* lateral tyre stiffness per wheel: 1.5e5 N/m (car), 5e5 N/m (truck tyres, twin tyres on the
  rear axles counted as one wheel), damping 1 % critical of the wheel load (order of magnitude);
* tyre friction coefficient 0.7 (dry asphalt, the 2D library's ``tyre_friction`` default);
* overall body widths: 1.8 m (car), 2.5 m (trucks).
"""
from __future__ import annotations

import importlib.util
import math
import os

import vbi_exudyn as vx


def _library_2d():
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "vehicle_library.py")
    spec = importlib.util.spec_from_file_location("vbi_models_vehicle_library", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


LIB2D = _library_2d()

#: 3D additions per library kind (representative values, see the module docstring)
EXTRA_3D = {
    "passenger_car": dict(track_width=1.55, cog_height=0.55, roll_inertia=460.0, yaw_inertia=2700.0,
                          k_lateral=1.5e5, width=1.8, body_height=1.4, verified=False),
    "two_axle_truck": dict(track_width=2.0, cog_height=1.5, roll_inertia=1.2e4, yaw_inertia=4.6e4,
                           k_lateral=5.0e5, width=2.5, body_height=2.5, verified=False),
    "dump_truck": dict(track_width=2.0, cog_height=1.8, roll_inertia=1.8e4, yaw_inertia=7.8e4,
                       k_lateral=5.0e5, width=2.5, body_height=2.6, verified=False),
}
KINDS = tuple(EXTRA_3D)


def make_vehicle_3d(kind: str, name: str, *, tyre_friction: float = 0.7) -> vx.VehicleSpec:
    """The library vehicle ``kind`` called ``name`` with its spatial fields (a :class:`vbi_exudyn.VehicleSpec`
    for a spatial model)."""
    if kind not in EXTRA_3D:
        raise vx.SpecError("vehicle.kind", kind, f"not in the 3D vehicle library; known: {list(EXTRA_3D)}")
    base = LIB2D.make_vehicle(kind, name)
    e = EXTRA_3D[kind]
    g = 9.81
    w_load = base.total_mass * g / (2 * len(base.axles))
    # lateral tyre damping: 1 % of critical for the wheel load on the lateral tyre spring
    c_lat = 2 * 0.01 * math.sqrt(e["k_lateral"] * w_load / g)
    return base.replace(track_width=e["track_width"], cog_height=e["cog_height"],
                        roll_inertia=e["roll_inertia"], yaw_inertia=e["yaw_inertia"], k_lateral=e["k_lateral"],
                        c_lateral=c_lat, tyre_friction=tyre_friction, width=e["width"],
                        source=f"{kind}: 2D {base.source}; 3D additions representative (models/vehicle_library_3d.py)")


def rollover_thresholds() -> dict:
    """Rigid-vehicle static rollover threshold b / (2 h) [g] per kind (with the unsprung masses)."""
    return {k: make_vehicle_3d(k, k).rollover_threshold for k in KINDS}


# --------------------------------------------------------------------- model-script interface
PARAMETERS = {"kind": "dump_truck", "lane": "L1", "position": 40.0, "duration": 2.0, "dt": 2.0e-3}
QUICK = {"duration": 0.1}


def build(*, kind, lane, position, duration, dt):
    """One library vehicle parked in a lane of the 3D reference viaduct deck (no earthquake)."""
    spec = importlib.util.spec_from_file_location(
        "vbi_models_reference_viaduct_3d", os.path.join(os.path.dirname(os.path.abspath(__file__)), "reference_viaduct_3d.py"))
    rv3 = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(rv3)
    return vx.Scenario(deck=rv3.deck(),
                       vehicles=(vx.VehiclePlacement(vehicle=make_vehicle_3d(kind, kind), lane=lane, position=position),),
                       duration=duration, dt=dt, name=f"parked3d_{kind}")


if __name__ == "__main__":
    for k, v in rollover_thresholds().items():
        print(f"{k:16s} b/(2h) = {v:.3f} g")
