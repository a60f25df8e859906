"""Reduced FE deck frequencies: a prismatic girder FE model (Euler-Bernoulli, rotations condensed), reduced
by Craig-Bampton or free-free + static modes, vs the closed form and vs vbi_exudyn's ANCF deck (issue 17)."""
import numpy as np
import pytest
from scipy.linalg import eigh

import vbi_exudyn as vx
from vbi_exudyn.fe_deck import prismatic_girder, reduce_deck
from reference.beam_closed_form import simply_supported_frequencies

L, EI, M_BEAM, EA = 25.0, 2.87e9 * 2.9, 2303.0, 5.74e9
EI_LAT = 3.0 * EI
#: rigid supports of a simply supported girder: pinned at A1, vertical + lateral at A2 (axially free)
SUPPORTS = [("A1", "x"), ("A1", "y"), ("A1", "z"), ("A2", "y"), ("A2", "z")]


def girder(**kw):
    """The one scenario helper of this file: a 40-element girder FE deck (vertical EI, lateral 3 EI)."""
    return prismatic_girder(span=L, EI=EI, EA=EA, EI_lateral=EI_LAT, mass_per_length=M_BEAM, elements=40, **kw)


def supported_modes(red, fixed=SUPPORTS):
    """Frequencies [Hz] and the kind ('vertical', 'lateral', 'axial') of the supported reduced deck's modes,
    by the dominant axis of the mode shape u = psi q."""
    drop = {red.interface_index(*f) for f in fixed}
    keep = [k for k in range(red.n_coordinates) if k not in drop]
    lam, vec = eigh(red.K[np.ix_(keep, keep)], red.M[np.ix_(keep, keep)])
    u = np.asarray(red.psi)[:, keep] @ vec
    share = np.stack([np.sum(u[a::3] ** 2, axis=0) for a in range(3)])
    kinds = np.array(["axial", "vertical", "lateral"])[np.argmax(share, axis=0)]
    return np.sqrt(np.clip(lam, 0, None)) / (2 * np.pi), kinds


def ancf_vertical(n=3):
    deck = vx.DeckSpec(spans=(L,), EI=EI, EA=EA, mass_per_length=M_BEAM, elements_per_span=20)
    modes = vx.compile_scenario(vx.Scenario(deck=deck, duration=0.01, deck_self_weight=False)).modes(3 * n + 6)
    return np.asarray(modes.of_kind("deck_vertical")[:n])


@pytest.mark.parametrize("method", ["craig_bampton", "free_free"])
def test_vertical_and_lateral_frequencies_vs_closed_form_and_ancf(method):
    red = reduce_deck(girder(n_modes=12, reduction=method))
    f, kind = supported_modes(red)
    fv, fl = f[kind == "vertical"][:3], f[kind == "lateral"][:3]
    ref_v = simply_supported_frequencies(L, EI, M_BEAM, 3)
    ref_l = simply_supported_frequencies(L, EI_LAT, M_BEAM, 3)
    # measured (relative): CB vertical and lateral -2.6e-8 / -4.3e-7 / -2.2e-6; free-free
    # vertical <= 1.4e-6, lateral <= 2.9e-5 (3rd lateral mode, 12 free-free modes): the lumped-mass
    # discretisation of the 40-element mesh. Issue 17 asks 1 %; tolerance 1e-4, a few times the measured error
    np.testing.assert_allclose(fv, ref_v, rtol=1e-4)
    np.testing.assert_allclose(fl, ref_l, rtol=1e-4)
    # vs the ANCF DeckSpec of the same girder (20 elements) through compile_scenario(...).modes(): measured
    # -5e-7 / -7e-6 / -3.6e-5 (mostly the ANCF mesh's error); tolerance 2e-4
    np.testing.assert_allclose(fv, ancf_vertical(3), rtol=2e-4)


def test_mode_count_from_cutoff_is_reported():
    """Below 50 Hz the fixed-interface (pinned-pinned, axially fixed-fixed) girder has 3 vertical, 2 lateral
    modes and the first axial mode (sqrt(EA/m) / 2L = 31.6 Hz): 6 modes."""
    red = reduce_deck(girder(cutoff_frequency=50.0))
    ref = np.sort(np.concatenate([simply_supported_frequencies(L, EI, M_BEAM, 3),
                                  simply_supported_frequencies(L, EI_LAT, M_BEAM, 3),
                                  [np.sqrt(EA / M_BEAM) / (2 * L)]]))
    ref = ref[ref <= 50.0]
    assert red.n_normal_modes == ref.size == 6
    assert red.n_coordinates == 6 + 6  # 2 bearing nodes x 3 interface coordinates + 6 modes
    # lumped-mass and axial discretisation: measured <= 0.05 %; tolerance 0.5 %
    np.testing.assert_allclose(red.normal_frequencies, ref, rtol=0.005)


def test_craig_bampton_basis_and_damping_per_mode():
    red = reduce_deck(girder(n_modes=4, damping_ratio=(0.01, 0.02, 0.03, 0.04)))
    nb = red.n_interface
    # the interface coordinates are the bearing nodes' displacements
    k = red.interface_index("A2", "y")
    assert red.interface[k] == ("A2", 40, "y")
    np.testing.assert_array_equal(red.node_vector(40, "y"), np.eye(red.n_coordinates)[k])
    # fixed-interface modes mass-normalised, K diagonal omega^2, C = 2 zeta omega per mode
    w = 2 * np.pi * red.normal_frequencies
    np.testing.assert_allclose(red.M[nb:, nb:], np.eye(4), atol=1e-10)
    np.testing.assert_allclose(np.diag(red.K[nb:, nb:]), w**2, rtol=1e-8)  # round-off 2e-10
    np.testing.assert_allclose(np.diag(red.C[nb:, nb:]), 2 * np.array([0.01, 0.02, 0.03, 0.04]) * w, rtol=1e-12)
    # unit vertical displacement of both bearings: the static constraint modes reproduce the rigid-body
    # translation, so u = 1 at every node and the reduced mass is the girder's, m L (round-off 1e-15)
    q = np.zeros(red.n_coordinates)
    q[[red.interface_index("A1", "y"), red.interface_index("A2", "y")]] = 1.0
    np.testing.assert_allclose((np.asarray(red.psi) @ q)[1::3], 1.0, rtol=1e-9)
    assert q @ red.M @ q == pytest.approx(M_BEAM * L, rel=1e-9)
    assert red.nbytes > 0 and red.seconds > 0


@pytest.mark.parametrize("kind", ["modal", "ffrf"])
def test_exudyn_items_on_elastic_bearings_vs_full_fe_model(kind):
    """Both Exudyn deck items, held by bearing springs on the interface coordinates (vertical k = 2e8 N/m,
    lateral rigid, axially fixed at A1), vs the eigenvalues of the *unreduced* FE model with the same
    springs added to its stiffness (scipy, independent of the reduction and of Exudyn)."""
    from vbi_exudyn.engine.fe_deck import supported_deck_frequencies

    spec = girder(cutoff_frequency=400.0)
    red = reduce_deck(spec)
    k_v = 2.0e8
    f = supported_deck_frequencies(red, kind=kind, fixed=[("A1", "x"), ("A1", "z"), ("A2", "z")],
                                   springs=[("A1", "y", k_v, 0.0), ("A2", "y", k_v, 0.0)], n=6)
    K = spec.stiffness_matrix.toarray()
    K[1, 1] += k_v
    K[3 * 40 + 1, 3 * 40 + 1] += k_v
    keep = [i for i in range(K.shape[0]) if i not in (0, 2, 3 * 40 + 2)]
    lam = eigh(K[np.ix_(keep, keep)], spec.mass_matrix.toarray()[np.ix_(keep, keep)], eigvals_only=True)
    ref = np.sqrt(lam[:6]) / (2 * np.pi)
    # the springs lower f1 by 5 % vs rigid supports (visible). Measured reduced vs full (both items): modes 1-6
    # (vertical, lateral, vertical, axial fixed-free, vertical, lateral) 3e-9 / 5e-12 / 3.1e-6 / 5.1e-6 /
    # 3.0e-5 / 4e-13 with the 400 Hz cut-off (34 coordinates); 150 Hz gives up to 4e-4: modal truncation
    # of the fixed-interface basis. Tolerance 1e-4
    assert ref[0] < 0.99 * simply_supported_frequencies(L, EI, M_BEAM, 1)[0]
    np.testing.assert_allclose(f, ref, rtol=1e-4)


@pytest.mark.parametrize("method", ["craig_bampton", "free_free"])
@pytest.mark.parametrize("count", [{"n_modes": 8}, {"cutoff_frequency": 60.0}])
def test_sparse_eigen_path_matches_dense(monkeypatch, method, count):
    """Large models use shift-invert Lanczos (ARPACK) instead of LAPACK: same modes, same reduced deck."""
    import vbi_exudyn.fe_deck.reduction as R

    spec = girder(reduction=method, **count)
    dense = reduce_deck(spec)
    monkeypatch.setattr(R, "DENSE_LIMIT", 10)
    sparse = reduce_deck(spec)
    assert sparse.n_normal_modes == dense.n_normal_modes
    # measured: kept normal modes <= 1e-12 relative; supported reduced deck <= 1.0e-8 (free-free: the attachment
    # modes' orthonormalisation); tolerance 1e-8 / 1e-6
    np.testing.assert_allclose(sparse.normal_frequencies, dense.normal_frequencies, rtol=1e-8, atol=1e-8)
    np.testing.assert_allclose(sparse.frequencies(SUPPORTS, n=8), dense.frequencies(SUPPORTS, n=8), rtol=1e-6)


@pytest.mark.parametrize("cutoff, tol", [(10.0, 1e-2), (400.0, 1e-3)])
def test_self_weight_deflection_vs_closed_form(cutoff, tol):
    """Static midspan deflection under self weight, 5 m g L^4 / (384 EI), from the reduced deck's consistent
    gravity vector; converges with the modes kept (the static constraint modes carry no span load)."""
    red = reduce_deck(girder(cutoff_frequency=cutoff))
    q = red.static_response(red.self_weight_vector(9.81), fixed=SUPPORTS)
    w_mid = red.lane_vector("L1", L / 2) @ q
    ref = -5 * M_BEAM * 9.81 * L**4 / (384 * EI)
    # measured: 10 Hz cut-off (1st vertical + 1st lateral mode) +0.33 %, 50 Hz -0.077 %, 400 Hz (28 modes)
    # -0.050 % = 0.8 (le / L)^2, the fixed-end moments a lumped (nodal-force) gravity load leaves out with
    # 40 elements; tolerance 1 % / 0.1 %
    assert w_mid == pytest.approx(ref, rel=tol)
    assert np.sum(red.self_weight_vector(9.81)[[red.interface_index("A1", "y"), red.interface_index("A2", "y")]]) \
        == pytest.approx(-M_BEAM * L * 9.81, rel=1e-9)  # the static modes carry the whole weight to the bearings
