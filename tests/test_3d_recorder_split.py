"""The spatial substructure's recorder split (issue 12, the planar recorder's per-step cost): the hinge
channels derived after the run from the histories committed once per converged step
(:meth:`BuiltSubstructure3D.hinge_channels`), the flexible pier tops as linear channels of the state
(:meth:`BuiltSubstructure3D.linear_channels`) and the per-step rest (:meth:`step_channel_vector`) give
the same values as the per-step :meth:`channels_at_step` of every step (the independent reference:
the test rig records that one in a PostStep hook after the builder's commits).

Measured: identical (0 difference) for uncoupled Bilinear hinges on a rigid pier and a coupled
CircularBilinear hinge on a flexible pier, both yielding; tolerance 1e-12 of each channel's peak.
"""
import numpy as np

from vbi_exudyn.hysteresis import Bilinear
from vbi_exudyn.hysteresis.biaxial import CircularBilinear
from vbi_exudyn.specs import PierSpec, fixed_bearing
from reference.rig_3d import run_test_rig

H, M_COL, CAP, MD = 10.0, 5000.0, 1.0e5, 2.0e5
DT, DUR = 0.002, 1.2


def _spatial_pier(**kw):
    """The scenario helper of this file (one place for the one-spec migration)."""
    return PierSpec(height=H, cap_mass=CAP, GJ=1.0e10, **kw)


def _run():
    p1 = _spatial_pier(name="P1", kind="rigid", mass_per_length=M_COL, cap_inertia=(2.0e5, 1.0e4, 4.0e5), EI=1.0e10,
                       EA=1.0e11, hinge_transverse=Bilinear(k0=3.0e9, My=2.0e6, b=0.02),
                       hinge=Bilinear(k0=3.0e9, My=2.0e6, b=0.02))
    # the flexible coupled-hinge pier of test_3d_substructure's 45-degree OpenSees check
    p2 = _spatial_pier(name="P2", kind="flexible", mass_per_length=9500.0, EI=1.43e10, EI_transverse=1.43e10, EA=9.5e10,
                       elements=8, damping_ratio=0.02, biaxial_hinge=CircularBilinear(k0=1.3e10, My=8.0e6, b=0.02))
    t = np.arange(0.0, DUR + DT, DT)
    ag = 0.6 * 9.81 * np.sin(2 * np.pi * 1.5 * t) * (t < 1.0)
    return run_test_rig(piers={"P1": (p1, 0.0), "P2": (p2, 30.0)}, bearings=[("B1", fixed_bearing(), 0.0, 0.0, "P1", MD)],
                        ground_acc={"x": ag, "z": 0.7 * ag}, dt_record=DT, dt=DT, duration=DUR)


def test_hinge_channels_from_committed_histories_equal_per_step():
    r = _run()
    sub = r.substructure
    names = sub.hinge_channel_names()
    assert {n.split("/")[1] for n in names} == {"P1", "P2"} and len(names) == 16
    derived = sub.hinge_channels(r.time, 1e-9 * DT)
    yielded = 0
    for n, h in zip(names, derived):
        ref = r.channels[n]
        assert h.shape == ref.shape
        peak = max(np.max(np.abs(ref)), 1e-300)
        assert np.max(np.abs(h - ref)) <= 1e-12 * peak, n
        yielded += n.endswith("plastic_rotation") and peak > 0
    assert yielded == 4  # every hinge direction went plastic: the histories are not trivially elastic


def test_linear_and_step_channels_cover_the_per_step_ones():
    r = _run()
    sub = r.substructure
    n = sub._mbs.systemData.ODE2Size()
    lin = sub.linear_channels(n + 1)
    assert {c[0] for c in lin} == {f"pier/P2/top/{q}" for q in ("ux", "uy", "uz", "ux_rel", "uz_rel", "ax", "az")}
    # the three parts are disjoint and together are every channel of channels_at_step
    parts = [set(sub.hinge_channel_names()), {c[0] for c in lin}, set(sub.step_channel_names())]
    assert sum(len(p) for p in parts) == len(set.union(*parts)) == len(sub.channel_names())
    # at the final state: the linear maps and the per-step vector reproduce channels_at_step exactly
    sd = sub._mbs.systemData
    q = np.append(sd.GetODE2Coordinates(), 0.0)
    a = np.append(sd.GetODE2Coordinates_tt(), 0.0)
    full = sub.channels_at_step()
    for name, _, src, idx, w in lin:
        assert float(np.dot((q if src == "q" else a)[idx], w)) == full[name], name
    assert np.max(np.abs(full["pier/P2/top/ux"])) > 1e-3  # the top moved
    step = sub.step_channel_vector(q)
    assert [full[k] for k in sub.step_channel_names()] == list(step)
