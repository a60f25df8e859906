"""Performance suite (issue 7): every case in its own fresh process, measured side by side in one run.

For each case: wall time, ms per step, Newton iterations per step, Jacobian updates, share of wall
time in Python step hooks (PreStep/PostNewton/PostStep) and, separately, in the Python spring user
functions called inside Newton (hinge laws, bearing friction; timed by wrapping them), peak memory
(max RSS of the process), and:
* bridge alone (the 3-span reference viaduct, flexible piers with hinges, bearings), 20 s record,
  vs the same model in OpenSeesPy at the same dt with its fastest system of equations;
* the reference seismic VBI case (viaduct, 10 vehicles in traffic, 20 s record, dt 1 ms):
  simulated seconds per wall second, and in a separate run the number and time of the Exudyn
  parameter calls that move the contacts (the floor of the Python share with this design);
* scaling with the number of vehicles (0, 5, 10, 20) and deck elements (60, 120, 240) with the
  fitted growth exponent (wall ~ n^p).

    python benchmarks/performance.py [--quick]
"""
import argparse
import multiprocessing as mp
import pathlib
import resource
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]


def _time_user_functions():
    """Wrap the Python spring user functions (hinge laws, bearing friction) with a clock so their
    share inside Newton is measured too (adds ~0.1 us per call)."""
    from vbi_exudyn.engine import hinge, substructure

    spent = [0.0]
    clock = time.perf_counter

    def timed(uf):
        def g(*a):
            t0 = clock()
            r = uf(*a)
            spent[0] += clock() - t0
            return r
        return g

    py_uf, bm_uf = hinge._python_uf, substructure.BearingMonitor._uf
    hinge._python_uf = lambda hs, j, f: timed(py_uf(hs, j, f))
    substructure.BearingMonitor._uf = lambda self, j: timed(bm_uf(self, j))
    return spent


def _vbi_case(kind, n_vehicles, elements_per_span, duration, dt, q):
    uf_spent = _time_user_functions()
    import vbi_exudyn as vx
    from vbi_exudyn.defaults import default_half_car, default_viaduct
    from vbi_exudyn.records import default_record

    gm = default_record("horizontal")
    deck = default_viaduct(elements_per_span=elements_per_span)
    cars = tuple(vx.VehiclePlacement(vehicle=default_half_car(f"truck{i + 1}"), entry_time=1.5 * i,
                                     speed=vx.SpeedProfile.constant(60 / 3.6)) for i in range(n_vehicles))
    sc = vx.Scenario(deck=deck, vehicles=cars, duration=duration, dt=dt,
                     excitation=vx.Excitation.uniform(longitudinal=gm), name=kind)
    t0 = time.perf_counter()
    res = vx.simulate(sc)
    wall = time.perf_counter() - t0
    m = res.meta
    q.put(dict(case=kind, wall=wall, run=m["wall_time_s"], steps=m["steps"], newton=m["newton_iterations"] / m["steps"],
               jac=m["jacobian_updates"], py=m["python_callback_s"] / m["wall_time_s"], uf=uf_spent[0] / m["wall_time_s"],
               rss=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0, coords=m["n_coordinates"],
               peak_P1=float(np.abs(res["pier/P1/top/ux_rel"]).max()), sim=duration))


class _TimedCalls:
    """Stand-in for the MainSystem passed to the contact update that times its Exudyn parameter calls."""

    def __init__(self, mbs, spent):
        self._mbs, self._spent = mbs, spent

    def _timed(self, name, *a):
        t0 = time.perf_counter()
        r = getattr(self._mbs, name)(*a)
        self._spent[0] += time.perf_counter() - t0
        self._spent[1] += 1
        return r

    def SetMarkerParameter(self, *a):
        return self._timed("SetMarkerParameter", *a)

    def SetObjectParameter(self, *a):
        return self._timed("SetObjectParameter", *a)

    def __getattr__(self, k):
        return getattr(self._mbs, k)


def _call_census(n_vehicles, duration, dt, q):
    """The VBI case once more, timing the Exudyn calls the contact update makes (marker positions,
    spring offsets, connector switches): the part of the Python time no Python-side change removes.
    The timing wrapper adds ~0.15 us per call, so the share is an upper bound."""
    from vbi_exudyn.engine import contact

    spent = [0.0, 0]
    for name in ("place", "post_newton"):
        f = getattr(contact.ContactSet, name)

        def g(self, mbs, *a, _f=f):
            return _f(self, _TimedCalls(mbs, spent), *a)
        setattr(contact.ContactSet, name, g)
    q2 = type("Q", (), {"put": lambda self, d: setattr(self, "d", d)})()
    _vbi_case("census", n_vehicles, 10, duration, dt, q2)
    d = q2.d
    q.put(dict(case=f"VBI {n_vehicles} vehicles: Exudyn calls", wall=d["wall"], run=d["run"], steps=d["steps"],
               newton=d["newton"], jac=d["jac"], py=d["py"], uf=d["uf"], rss=d["rss"], coords=d["coords"],
               peak_P1=d["peak_P1"], sim=duration,
               note=f"{spent[1] / d['steps']:.1f} calls/step, {1e6 * spent[0] / d['steps']:.1f} us/step = "
                    f"{100 * spent[0] / d['run']:.0f} % of the run"))


def _opensees_case(system, duration, dt, q):
    sys.path.insert(0, str(ROOT / "tests"))
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from bridge_alone_vs_opensees import opensees_params
    from reference.opensees_bridge import three_span_bridge
    from vbi_exudyn.defaults import default_viaduct
    from vbi_exudyn.records import default_record

    gm = default_record("horizontal")
    t0 = time.perf_counter()
    ref = three_span_bridge(opensees_params(default_viaduct(elements_per_span=10)), gm.acc, None, gm.dt, dt, duration,
                            system=system)
    wall = time.perf_counter() - t0
    q.put(dict(case=f"opensees/{system}", wall=wall, run=ref["wall_time"], steps=ref["n_steps"], newton=float("nan"),
               jac=0, py=float("nan"), uf=float("nan"), rss=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
               coords=ref["n_equations"], peak_P1=float(np.abs(ref["pier_top_ux"][1]).max()), sim=duration))


def run(target, *args):
    ctx = mp.get_context("spawn")
    q = ctx.Queue()
    p = ctx.Process(target=target, args=(*args, q))
    p.start()
    out = q.get()
    p.join()
    return out


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="2 s instead of 20 s of record (smoke test)")
    a = ap.parse_args(argv)
    T = 2.0 if a.quick else 20.0
    rows = []
    for dt in (5e-3, 1e-3):
        alone = run(_vbi_case, f"bridge alone dt={dt:g}", 0, 10, T, dt)
        rows.append(alone)
        ops = [run(_opensees_case, s, T, dt) for s in ("ProfileSPD", "BandSPD", "BandGeneral")]
        for o in ops:
            o["case"] += f" dt={dt:g}"
        rows.extend(ops)
        fastest = min(ops, key=lambda r: r["wall"])
        alone["ratio"] = f"{alone['wall'] / fastest['wall']:.2f} x {fastest['case'].split()[0]}"
        alone["note"] = f"peak P1 {100 * (alone['peak_P1'] / fastest['peak_P1'] - 1):+.2f} %"
    ref = run(_vbi_case, "VBI 10 vehicles dt=0.001", 10, 10, T, 1e-3)
    ref["ratio"] = f"{ref['sim'] / ref['run']:.2f} sim s / wall s"
    rows.append(ref)
    rows.append(run(_call_census, 10, T, 1e-3))
    nv = [0, 5, 10, 20]
    tv = []
    for n in nv:
        r = run(_vbi_case, f"scaling vehicles={n}", n, 10, T, 1e-3)
        tv.append(r["run"])
        rows.append(r)
    ne = [20, 40, 80]  # per span: 60, 120, 240 deck elements
    te = []
    for n in ne:
        r = run(_vbi_case, f"scaling deck elements={3 * n}", 0, n, T, 1e-3)
        te.append(r["run"])
        rows.append(r)
    print(f"{'case':<34} {'wall[s]':>8} {'ms/step':>8} {'Newton':>7} {'Jacob.':>6} {'hooks':>6} {'UFs':>5} {'RSS[MB]':>8} {'coords':>6}  ratio / note")
    for r in rows:
        print(f"{r['case']:<34} {r['wall']:8.2f} {1e3 * r['run'] / max(r['steps'], 1):8.3f} {r['newton']:7.2f} "
              f"{r['jac']:6d} {100 * r['py']:5.0f}% {100 * r['uf']:4.0f}% {r['rss']:8.0f} {r['coords']:6d}  {r.get('ratio', '')} {r.get('note', '')}")
    pv = np.polyfit(np.log(nv[1:]), np.log(tv[1:]), 1)[0]
    pe = np.polyfit(np.log([3 * n for n in ne]), np.log(te), 1)[0]
    print(f"growth exponent: vehicles (5..20) {pv:.2f}, deck elements (60..240) {pe:.2f}")


if __name__ == "__main__":
    main()
