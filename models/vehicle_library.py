"""Vehicle library for the seismic vehicle-bridge study (2D half-car / three-axle models, SI units).

Every number is data in :data:`VEHICLES` with its source. A 2D model carries a whole axle
(both wheels of the axle) in one "axle": per-wheel values from a source are doubled (or
multiplied by the number of tyres of the axle).

Sources
-------
passenger_car
    Half car built from the full-vehicle (7-DOF) passive-suspension data of
    Hindawi, *ISRN* (2015), article 974020, "Equivalent Air Spring Suspension Model for
    Quarter-Passive Model of Passenger Vehicles", **Table 2** ("The numerical values of the
    passive suspension system"): sprung mass 1460 kg, pitch moment of inertia 2460 kg m^2,
    CG to front axle 1.011 m, CG to rear axle 1.803 m, suspension stiffness 19960 N/m (front,
    per wheel) / 17500 N/m (rear, per wheel), suspension damping 1290 / 1690 N s/m per wheel,
    tyre stiffness 175500 N/m per wheel, tyre damping 14.6 N s/m per wheel, wheel mass
    40 kg (front) / 35.5 kg (rear) per wheel.  (Values read from the table as published at
    https://www.hindawi.com/journals/isrn/2015/974020/tab2; the half car doubles the
    per-wheel values.)  Body length and overhangs (4.5 m overall) are representative values
    chosen by this project.
two_axle_truck
    The project's representative 2-axle rigid truck (``vbi_exudyn/defaults.py``:
    12 t body, 1.8 Hz bounce, 10-12 Hz wheel hop).  **Representative values, not taken
    from one publication.**
dump_truck
    A three-axle (steering axle + tandem) dump truck of about 20 t gross.  **Representative
    values chosen by this project**: sprung mass 17.5 t, unsprung 0.7 t (front) and
    0.9 t per rear axle (total 20.0 t), body bounce about 2.2 Hz, wheel hop 10-13 Hz,
    pitch inertia ~ m L^2 / 12 of a 7 m body.  The Kobe-University truck models of Kim,
    Kawatani & Kim (2005), *Computers and Structures* 83:1627-1645 ("Three-dimensional
    dynamic analysis for bridge-vehicle interaction with roadway roughness") include such a
    dump truck, but their parameter table could not be verified here, so no number is
    attributed to that paper.

Longitudinal tyre stiffness (``k_longitudinal``, per axle, braked/parked vehicle, no slip
limit in the model) is a representative value for every vehicle: 5e5 N/m per axle for the
car, 1e6 N/m per axle for the trucks.
"""
from __future__ import annotations

import vbi_exudyn as vx

#: vehicle data: kind -> parameters (2D axle values) and metadata
VEHICLES = {
    "passenger_car": {
        "builder": "half_car",
        "params": dict(body_mass=1460.0, pitch_inertia=2460.0, a_front=1.011, a_rear=1.803,
                       k_suspension=(2 * 19960.0, 2 * 17500.0), c_suspension=(2 * 1290.0, 2 * 1690.0),
                       unsprung_mass=(2 * 40.0, 2 * 35.5), k_tyre=(2 * 175500.0, 2 * 175500.0),
                       c_tyre=(2 * 14.6, 2 * 14.6), k_longitudinal=5.0e5),
        "front_overhang": 0.85, "rear_overhang": 0.83,  # 4.5 m overall (representative)
        "source": "Hindawi ISRN 2015 art. 974020 Table 2 (per-wheel values doubled); overhangs and "
                  "k_longitudinal representative",
        "verified": True,
    },
    "two_axle_truck": {
        "builder": "half_car",
        "params": dict(body_mass=12000.0, pitch_inertia=4.0e4, a_front=2.2, a_rear=1.8,
                       k_suspension=(6.0e5, 9.0e5), c_suspension=(1.0e4, 1.5e4),
                       unsprung_mass=(600.0, 1000.0), k_tyre=(2.0e6, 3.5e6), c_tyre=(500.0, 800.0),
                       k_longitudinal=1.0e6),
        "front_overhang": 1.3, "rear_overhang": 2.7,  # 8.0 m overall
        "source": "representative values of vbi_exudyn/defaults.py (not one publication)",
        "verified": False,
    },
    "dump_truck": {
        "builder": "three_axle_truck",
        "params": dict(body_mass=17500.0, pitch_inertia=7.0e4, axle_x=(3.3, -1.5, -2.8),
                       k_suspension=(1.0e6, 2.0e6, 2.0e6), c_suspension=(2.0e4, 3.0e4, 3.0e4),
                       unsprung_mass=(700.0, 900.0, 900.0), k_tyre=(2.0e6, 4.0e6, 4.0e6),
                       c_tyre=(1.0e3, 2.0e3, 2.0e3), k_longitudinal=1.0e6),
        "front_overhang": 1.3, "rear_overhang": 1.1,  # 8.5 m overall
        "source": "representative values chosen by this project (about 20 t gross; not one publication)",
        "verified": False,
    },
}

KINDS = tuple(VEHICLES)


def make_vehicle(kind: str, name: str) -> "vx.VehicleSpec":
    """A :class:`vbi_exudyn.VehicleSpec` of library ``kind`` called ``name``."""
    if kind not in VEHICLES:
        raise vx.SpecError("vehicle.kind", kind, f"not in the vehicle library; known: {list(VEHICLES)}")
    d = VEHICLES[kind]
    fn = getattr(vx, d["builder"])
    return fn(name=name, source=f"{kind}: {d['source']}", **d["params"])


def length(kind: str) -> float:
    """Overall (bumper to bumper) length [m]."""
    d = VEHICLES[kind]
    v = make_vehicle(kind, "x")
    return float(d["front_overhang"] + v.wheelbase + d["rear_overhang"])


# --------------------------------------------------------------------- model-script interface
PARAMETERS = {"kind": "dump_truck", "position": 40.0, "duration": 2.0, "dt": 2.0e-3}
QUICK = {"duration": 0.1}


def build(*, kind, position, duration, dt):
    """One library vehicle parked on the reference viaduct (no earthquake)."""
    from vbi_exudyn.seismic_traffic import load_model

    rv = load_model("reference_viaduct")
    return vx.Scenario(deck=rv.viaduct(), vehicles=(vx.VehiclePlacement(vehicle=make_vehicle(kind, kind), position=position),),
                       duration=duration, dt=dt, name=f"parked_{kind}")
