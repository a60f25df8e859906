"""3D reference viaduct (models/reference_viaduct_3d.py) against the 2D reference viaduct, and the
3D vehicle library."""
import importlib.util
import os

import numpy as np

import vbi_exudyn as vx
from vbi_exudyn.records import default_record

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _load(name):
    spec = importlib.util.spec_from_file_location(f"_t3d_{name}", os.path.join(ROOT, "models", f"{name}.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_reference_viaduct_3d_reproduces_2d_under_longitudinal_and_vertical():
    """Bridge alone, JRA L2 horizontal + vertical scaled 1.5 (pier P1 yields), 6 s at 2 ms; the 3D
    piers without cap rotary inertia (the 2D model has none). Peaks within 2 % of the 2D model:
    pier-top drifts, hinge moment and rotation (3D: pier/*/hinge, the longitudinal-plane hinge), deck ux / ay / uy_rel, bearing
    displacements and normal force, and P1's hinge ductility. Measured: drifts -0.55 / +0.13 %,
    P1 hinge moment -0.03 %, rotation -1.19 %, ductility -1.19 %, deck uy_rel -1.49 %, bearings
    <= 0.58 %, normal force -0.03 %; the transverse hinges stay at 5e-4 of yield."""
    rv, rv3 = _load("reference_viaduct"), _load("reference_viaduct_3d")
    gh, gv = default_record("horizontal").scaled(1.5), default_record("vertical").scaled(1.5)
    T, dt = 6.0, 2e-3
    r2 = vx.simulate(vx.Scenario(deck=rv.viaduct(elements_per_span=10), duration=T, dt=dt,
                                 excitation=vx.Excitation.uniform(longitudinal=gh, vertical=gv)))
    r3 = vx.simulate(vx.Scenario(deck=rv3.deck(elements_per_span=20, pier_elements=8, cap_rotary_inertia=False),
                                 duration=T, dt=dt, excitation=vx.Excitation.uniform(longitudinal=gh, vertical=gv)))
    pk = lambda r, k: float(np.abs(r[k]).max())  # noqa: E731
    pairs = {
        "P1 drift": (pk(r2, "pier/P1/top/ux_rel"), pk(r3, "pier/P1/top/ux_rel")),
        "P2 drift": (pk(r2, "pier/P2/top/ux_rel"), pk(r3, "pier/P2/top/ux_rel")),
        "P1 moment": (pk(r2, "pier/P1/hinge/moment"), pk(r3, "pier/P1/hinge/moment")),
        "P1 rotation": (pk(r2, "pier/P1/hinge/rotation"), pk(r3, "pier/P1/hinge/rotation")),
        "P2 rotation": (pk(r2, "pier/P2/hinge/rotation"), pk(r3, "pier/P2/hinge/rotation")),
        "deck ux": (pk(r2, "deck/x=15/ux"), pk(r3, "deck/x=15/ux")),
        "deck ay": (pk(r2, "deck/x=45/ay"), pk(r3, "deck/x=45/ay")),
        "deck uy_rel": (pk(r2, "deck/x=45/uy_rel"), float(np.abs(r3["deck/x=45/uy"] - r3["ground/default/uy"]).max())),
        "bearing P2": (pk(r2, "bearing/P2/ux_rel"), pk(r3, "bearing/P2L/ux_rel")),
        "bearing A1": (pk(r2, "bearing/A1/ux_rel"), pk(r3, "bearing/A1R/ux_rel")),
        "P1 normal": (pk(r2, "bearing/P1/normal_force"),
                      float(np.abs(r3["bearing/P1L/normal_force"] + r3["bearing/P1R/normal_force"]).max())),
        "P1 ductility": (r2.meta["hinges"]["P1"]["ductility"], r3.meta["hinges"]["P1"]["ductility"]),
    }
    devs = {k: b / a - 1 for k, (a, b) in pairs.items()}
    worst = max(devs, key=lambda k: abs(devs[k]))
    assert abs(devs[worst]) < 0.02, ", ".join(f"{k} {v:+.2%}" for k, v in devs.items())
    assert r2.meta["hinges"]["P1"]["ductility"] > 1.0  # the case is nonlinear
    assert r3.meta["hinges"]["P1"]["transverse"]["ductility"] < 1e-2
    # symmetric bearings: left and right carry nearly the same (measured 0.2 % apart at the end)
    assert np.allclose(r3["bearing/P1L/normal_force"], r3["bearing/P1R/normal_force"], rtol=1e-2)


def test_vehicle_library_3d():
    """Every 3D library vehicle builds, keeps the 2D axle data, fits a 3.5 m lane, and its
    rigid-vehicle rollover threshold b/(2h) is in the expected band (car > 1 g, trucks 0.5-0.8 g)."""
    lib = _load("vehicle_library_3d")
    lib2 = _load("vehicle_library")
    th = lib.rollover_thresholds()
    for k in lib.KINDS:
        v = lib.make_vehicle_3d(k, k)
        assert v.axles == lib2.make_vehicle(k, k).axles
        assert v.width <= 3.5
    assert th["passenger_car"] > 1.0
    assert all(0.5 < th[k] < 0.8 for k in ("two_axle_truck", "dump_truck"))
