"""3D example: a truck crossing an eccentric lane while the ground shakes across the deck.

A single 30 m span with torsion, two lanes at z = -/+2.5 m, one 2-axle truck in lane L2 at 60 km/h,
under the built-in JRA 2017 Level 2 record applied across the deck (incidence 90 degrees) plus its
vertical companion. Prints the deck torsion, the truck's roll, lift-off and comfort values.

Run: python examples/transverse_earthquake.py   (VBI_QUICK=1 for a short run)
"""
import os

import numpy as np

import vbi_exudyn as vx
from vbi_exudyn.records import default_record

QUICK = os.environ.get("VBI_QUICK") == "1"


def truck(name: str) -> vx.VehicleSpec:
    base = vx.half_car(name=name, body_mass=12000.0, pitch_inertia=4.0e4, a_front=2.2, a_rear=1.8,
                       k_suspension=(6.0e5, 9.0e5), c_suspension=(1.0e4, 1.5e4), unsprung_mass=(600.0, 1000.0),
                       k_tyre=(2.0e6, 3.5e6), c_tyre=(500.0, 800.0), k_longitudinal=1.0e6, c_longitudinal=1.0e4)
    return base.replace(track_width=2.0, cog_height=1.5, roll_inertia=1.2e4, yaw_inertia=4.5e4,
                            k_lateral=5.0e5, c_lateral=5.0e3)


def main():
    duration = 0.5 if QUICK else 8.0
    deck = vx.DeckSpec(space="spatial", spans=(30.0,), EI=1.0e11, EI_lateral=3.0e11, GJ=2.0e10, EA=1.0e11,
                         mass_per_length=12000.0, torsional_inertia=1.0e5, width=10.0, damping_ratio=0.02,
                         elements_per_span=6 if QUICK else 20,
                         lanes=(vx.Lane(name="L1", offset_z=-2.5), vx.Lane(name="L2", offset_z=2.5)))
    h, v = default_record("horizontal"), default_record("vertical")
    ex = vx.Excitation.uniform(longitudinal=h, vertical=v, incidence_deg=90.0)  # H1 across the deck
    car = vx.VehiclePlacement(vehicle=truck("truck"), lane="L2", entry_time=0.0,
                                speed=vx.SpeedProfile.constant(60 / 3.6))
    sc = vx.Scenario(deck=deck, vehicles=(car,), duration=duration, dt=2e-3 if QUICK else 1e-3, excitation=ex,
                       outputs=vx.OutputSpec(deck_points=(15.0,)))
    res = vx.simulate(sc)
    safety = vx.vehicle_safety.vehicle_safety(res)["truck"]
    print(f"peak midspan torsion {np.abs(res['deck/x=15/torsion']).max():.2e} rad, "
          f"lateral acceleration {np.abs(res['deck/x=15/az']).max():.2f} m/s2")
    print(f"truck: peak roll {np.abs(res['vehicle/truck/body/roll']).max():.4f} rad, "
          f"max unloading ratio {safety.max_unloading_ratio:.2f}, "
          f"longest wheel-line lift-off {max(safety.line_longest_liftoff.values()):.3f} s")
    if duration > 1.0:
        c = vx.comfort.comfort(res, vehicle="truck")
        print(f"ISO 2631-1 point vibration total value a_v = {c.a_v:.2f} m/s2")
    return res


if __name__ == "__main__":
    main()
