"""Moving constant force on the reduced simply supported FE deck vs Frýba's closed form, both Exudyn deck
items (modal ObjectGenericODE2, ObjectFFRFreducedOrder), two speeds, damping, and the convergence as
modes are added (issue 17)."""
import numpy as np
import pytest

from vbi_exudyn.engine.fe_deck import run_moving_force
from vbi_exudyn.fe_deck import prismatic_girder, reduce_deck
from reference.beam_closed_form import fryba_moving_force

L, EI, M_BEAM, EA = 25.0, 2.87e9 * 2.9, 2303.0, 5.74e9
F = 5750.0 * 9.81
SUPPORTS = [("A1", "x"), ("A1", "y"), ("A1", "z"), ("A2", "y"), ("A2", "z")]


def girder(**kw):
    """The one scenario helper of this file: the Frýba girder (Yang-Yau data) as a 40-element FE deck."""
    kw.setdefault("cutoff_frequency", 200.0)
    return prismatic_girder(span=L, EI=EI, EA=EA, EI_lateral=3.0 * EI, mass_per_length=M_BEAM, elements=40, **kw)


def fryba_run(red, alpha, kind, zeta=0.0):
    v = alpha * np.pi * np.sqrt(EI / M_BEAM) / L
    f1 = (np.pi / L) ** 2 * np.sqrt(EI / M_BEAM) / (2 * np.pi)
    t_cross = L / v
    duration = t_cross + 1.0 / f1  # the peak can come after the force has left (alpha >= 0.5)
    dt = min(1e-3, t_cross / 800)
    out = run_moving_force(red, kind=kind, lane="L1", speed=v, force=F, duration=duration, dt=dt, fixed=SUPPORTS,
                           points={"mid": L / 2})
    ref = fryba_moving_force(L / 2, out["time"], L, EI, M_BEAM, v, F, n_modes=60, damping_ratio=zeta)
    w = out["uy"]["mid"]
    return w, ref, out


@pytest.mark.parametrize("kind", ["modal", "ffrf"])
@pytest.mark.parametrize("alpha", [0.3, 1.0])
def test_fryba_peak_midspan(kind, alpha):
    red = reduce_deck(girder())
    w, ref, out = fryba_run(red, alpha, kind)
    # measured peak error: -0.076 % (alpha 0.3), -0.052 % (alpha 1.0), both items identical to 1e-12;
    # max deviation over the history 0.11 % / 0.073 % of the peak (dt = t_cross / 800, rho 0.9).
    # Issue 17 asks 1 %; tolerance 0.3 % on the peak, 0.4 % on the history
    assert w.min() == pytest.approx(ref.min(), rel=0.003)
    assert np.abs(w - ref).max() <= 0.004 * np.abs(ref).max()
    assert out["n_coordinates"] == (red.n_coordinates if kind == "modal" else red.n_coordinates + 7)


def test_items_agree_and_damping_per_mode():
    """Both items give the same history; with 2 % modal damping the reduced deck follows Frýba's damped
    series (damping on the fixed-interface modes = the simply supported modes here)."""
    red = reduce_deck(girder(damping_ratio=0.02))
    w_m, ref, out = fryba_run(red, 0.5, "modal", zeta=0.02)
    w_f, _, _ = fryba_run(red, 0.5, "ffrf", zeta=0.02)
    # measured: modal vs FFRF 3.8e-11 of the peak; vs the damped closed form peak -0.035 %, history 0.089 %
    assert np.abs(w_m - w_f).max() <= 1e-9 * np.abs(ref).max()
    assert w_m.min() == pytest.approx(ref.min(), rel=0.003)
    assert np.abs(w_m - ref).max() <= 0.004 * np.abs(ref).max()
    # the damping is seen: the undamped closed form differs from the damped one by more than the tolerance
    w_0 = fryba_moving_force(L / 2, out["time"], L, EI, M_BEAM, 0.5 * np.pi * np.sqrt(EI / M_BEAM) / L, F, n_modes=60)
    assert np.abs(w_0 - ref).max() > 0.05 * np.abs(ref).max()


def test_free_free_reduction_moving_force():
    red = reduce_deck(girder(reduction="free_free", cutoff_frequency=100.0))
    w, ref, _ = fryba_run(red, 0.5, "modal")
    # measured (20 coordinates) peak -0.019 %, history 0.13 % of the peak; tolerance 0.3 % / 0.5 %
    assert w.min() == pytest.approx(ref.min(), rel=0.003)
    assert np.abs(w - ref).max() <= 0.005 * np.abs(ref).max()


def test_convergence_as_modes_are_added():
    """Craig-Bampton modes up to a cut-off: the deviation from Frýba at alpha = 0.5 falls as modes are added
    (the table is printed; run with -s to see it)."""
    rows = []
    for fc in (6.0, 25.0, 50.0, 100.0, 400.0):
        red = reduce_deck(girder(cutoff_frequency=fc))
        w, ref, out = fryba_run(red, 0.5, "modal")
        rows.append((fc, red.n_normal_modes, red.n_coordinates, w.min() / ref.min() - 1,
                     np.abs(w - ref).max() / np.abs(ref).max()))
    print("\ncut-off [Hz] | modes | coordinates | peak error | max deviation / peak")
    for r in rows:
        print(f"{r[0]:12.0f} | {r[1]:5d} | {r[2]:11d} | {100 * r[3]:+9.3f} % | {100 * r[4]:8.3f} %")
    peak_err = np.abs([r[3] for r in rows])
    dev = np.array([r[4] for r in rows])
    # measured (dt = t_cross / 800):
    #   cut-off [Hz] | modes | coordinates | peak error | max deviation / peak
    #              6 |     1 |           7 |   +0.039 % |   0.998 %
    #             25 |     3 |           9 |   +0.039 % |   0.998 %   (+ lateral, axial: no vertical mode)
    #             50 |     6 |          12 |   +0.037 % |   0.184 %   (+ 2nd vertical mode)
    #            100 |    10 |          16 |   +0.037 % |   0.184 %
    #            400 |    28 |          34 |   -0.055 % |   0.061 %
    # the midspan peak is first-mode dominated at alpha = 0.5; the history converges with the modes
    assert np.all(np.diff(dev) <= 1e-6) and dev[0] > 5 * dev[-1]
    assert dev[-1] < 0.002 and dev[2] < 0.005
    assert np.all(peak_err < 0.003)
