"""FE-deck description: bad input names field and value; ABAQUS import through Exudyn's FEMinterface
gives the same matrices and frequencies as the same model built from numpy (issue 17)."""
import numpy as np
import pytest
import scipy.sparse as sp

from vbi_exudyn.errors import SpecError
from vbi_exudyn.fe_deck import FEDeckSpec, FELane, prismatic_girder, reduce_deck
from reference.hex8_fe import box_mesh

L, EI, M_BEAM, EA = 25.0, 2.87e9 * 2.9, 2303.0, 5.74e9


def girder(**kw):
    """The one scenario helper of this file: a 20-element prismatic girder FE deck."""
    kw.setdefault("n_modes", 4)
    return prismatic_girder(span=L, EI=EI, EA=EA, mass_per_length=M_BEAM, elements=20, **kw)


def _fields(**over):
    g = girder()
    kw = dict(nodes=g.nodes, mass_matrix=g.mass_matrix, stiffness_matrix=g.stiffness_matrix,
              bearings={"A1": (0,), "A2": (20,)}, lanes=(FELane(name="L1", points=((0, 0, 0), (L, 0, 0))),),
              n_modes=4)
    kw.update(over)
    return kw


def test_valid_girder_resolves_lane_and_bearings():
    g = girder()
    nodes, arc = g.lane_nodes["L1"]
    assert list(nodes) == list(range(21))
    np.testing.assert_allclose(arc, np.linspace(0, L, 21), atol=1e-12)
    i, j, wi, wj = g.lane_weights("L1", [3.0, L + 1.0])
    assert (i[0], j[0]) == (2, 3) and wi[0] == pytest.approx(0.6) and wj[0] == pytest.approx(0.4)
    assert wi[1] == wj[1] == 0.0  # off the lane: no load
    # bearings by point: the node at x = L
    s = FEDeckSpec(**_fields(bearings={"A1": ((0.0, 0.0, 0.0),), "A2": ((L, 0.0, 0.0),)}))
    assert s.bearings == {"A1": (0,), "A2": (20,)}


def test_non_symmetric_stiffness_names_field_and_entry():
    K = girder().stiffness_matrix.toarray()
    K[4, 7] *= 1.01
    with pytest.raises(SpecError, match=r"stiffness_matrix=.*entry \(4, 7\).*symmetric") as e:
        FEDeckSpec(**_fields(stiffness_matrix=K))
    assert e.value.field == "stiffness_matrix"


def test_indefinite_matrices():
    K = girder().stiffness_matrix.toarray()
    with pytest.raises(SpecError, match=r"stiffness_matrix=.*negative eigenvalue.*semi-definite"):
        FEDeckSpec(**_fields(stiffness_matrix=-K))
    Mm = girder().mass_matrix.toarray()
    Mm[5, 5] = -Mm[5, 5]
    with pytest.raises(SpecError, match=r"mass_matrix='1 negative eigenvalue"):
        FEDeckSpec(**_fields(mass_matrix=Mm))
    # semi-definite (free deck: rigid-body modes; massless coordinates) is accepted
    Mz = girder().mass_matrix.toarray()
    Mz[2, 2] = 0.0
    FEDeckSpec(**_fields(mass_matrix=sp.csr_matrix(Mz)))


def test_bearing_node_not_in_mesh():
    with pytest.raises(SpecError, match=r"bearings\[A2\]=21: node not in the mesh") as e:
        FEDeckSpec(**_fields(bearings={"A1": (0,), "A2": (21,)}))
    assert e.value.value == 21
    with pytest.raises(SpecError, match=r"bearings\[A2\]=\(25.0, 0.5, 0.0\): no mesh node within"):
        FEDeckSpec(**_fields(bearings={"A1": (0,), "A2": ((L, 0.5, 0.0),)}))


def test_lane_off_the_deck_surface():
    # a vertex 0.3 m above the deck at midspan
    lane = FELane(name="L1", points=((0, 0, 0), (12.5, 0.3, 0), (L, 0, 0)))
    with pytest.raises(SpecError, match=r"lanes\[L1\].points\[1\]=\(12.5, 0.3, 0.0\): is 0.3 m off the deck surface"):
        FEDeckSpec(**_fields(lanes=(lane,)))
    # a lane running past the end of the deck
    lane = FELane(name="L1", points=((0, 0, 0), (L + 2.0, 0, 0)))
    with pytest.raises(SpecError, match=r"lanes\[L1\].points\[1\].*2 m off the deck surface"):
        FEDeckSpec(**_fields(lanes=(lane,)))
    # a lane beside the girder
    lane = FELane(name="L1", points=((0, 0, 3.0), (L, 0, 3.0)))
    with pytest.raises(SpecError, match=r"lanes\[L1\].points=.*off the deck surface"):
        FEDeckSpec(**_fields(lanes=(lane,)))


def test_mode_count_zero_and_cutoff():
    with pytest.raises(SpecError, match=r"n_modes=0: must be an integer >= 1") as e:
        FEDeckSpec(**_fields(n_modes=0))
    assert e.value.field == "n_modes"
    with pytest.raises(SpecError, match=r"give exactly one of n_modes and cutoff_frequency"):
        FEDeckSpec(**_fields(n_modes=None))
    with pytest.raises(SpecError, match=r"cutoff_frequency=1.0: keeps no mode"):
        reduce_deck(FEDeckSpec(**_fields(n_modes=None, cutoff_frequency=1.0)))
    with pytest.raises(SpecError, match=r"damping_ratio=\(0.02,\): gives 1 ratios for 4 kept modes"):
        reduce_deck(FEDeckSpec(**_fields(damping_ratio=(0.02,))))


# ------------------------------------------------------------------------------------------- ABAQUS
def _write_inp(path, nodes, elems, bad_line=None):
    lines = ["*Heading", "** a small solid girder written by the test", "*Part, name=Part-1", "*Node"]
    lines += [f"{i + 1}, {float(x)!r}, {float(y)!r}, {float(z)!r}" for i, (x, y, z) in enumerate(nodes)]
    lines += ["*Element, type=C3D8"]
    lines += [f"{k + 1}, " + ", ".join(str(a + 1) for a in el) for k, el in enumerate(elems)]
    lines += ["*End Part"]
    if bad_line is not None:
        lines[bad_line[0] - 1] = bad_line[1]
    path.write_text("\n".join(lines) + "\n")


def _write_matrix(path, A, triangle=False):
    A = sp.coo_matrix(A)
    keep = A.row <= A.col if triangle else np.ones(A.nnz, bool)
    path.write_text("".join(f"{r + 1} {c + 1} {float(v)!r}\n" for r, c, v in zip(A.row[keep], A.col[keep], A.data[keep])))


def _solid():
    # 6 m x 0.6 m x 0.6 m steel bar, 10 x 2 x 2 hexahedra (99 nodes): bearings at the end faces' bottom edges
    nodes, elems, K, Mm = box_mesh(6.0, 0.6, 0.6, 10, 2, 2)
    ends = {name: tuple(int(i) for i in np.flatnonzero((np.abs(nodes[:, 0] - x) < 1e-9) & (nodes[:, 1] < 1e-9)))
            for name, x in (("A1", 0.0), ("A2", 6.0))}
    top = (np.abs(nodes[:, 1] - 0.6) < 1e-9) & (np.abs(nodes[:, 2] - 0.3) < 1e-9)
    return nodes, elems, K, Mm, ends, top


@pytest.mark.parametrize("triangle", [False, True])
def test_abaqus_import_matches_numpy_model(tmp_path, triangle):
    from vbi_exudyn.engine.fe_deck import read_abaqus

    nodes, elems, K, Mm, ends, top = _solid()
    _write_inp(tmp_path / "girder.inp", nodes, elems)
    _write_matrix(tmp_path / "girder_MASS2.mtx", Mm, triangle)
    _write_matrix(tmp_path / "girder_STIF2.mtx", K, triangle)
    X, Ma, Ka = read_abaqus(str(tmp_path / "girder.inp"), str(tmp_path / "girder_MASS2.mtx"),
                            str(tmp_path / "girder_STIF2.mtx"))
    np.testing.assert_array_equal(X, nodes)
    # repr() writes 17 significant digits: the matrices come back to round-off (measured 0 for the full
    # files, 2.3e-16 of the largest entry for one mirrored triangle: the numpy matrices are symmetric to
    # round-off only); tolerance 1e-14
    assert abs(Ma - sp.csr_matrix(Mm)).max() <= 1e-14 * abs(Mm).max()
    assert abs(Ka - sp.csr_matrix(K)).max() <= 1e-14 * abs(K).max()
    lane = FELane(name="L1", points=((0.0, 0.6, 0.3), (6.0, 0.6, 0.3)))
    common = dict(bearings=ends, lanes=(lane,), n_modes=6, surface_nodes=tuple(np.flatnonzero(top)))
    a = reduce_deck(FEDeckSpec(nodes=X, mass_matrix=Ma, stiffness_matrix=Ka, **common))
    b = reduce_deck(FEDeckSpec(nodes=nodes, mass_matrix=Mm, stiffness_matrix=K, **common))
    # measured 3.6e-12 (one mirrored triangle), tolerance 1e-9
    np.testing.assert_allclose(a.normal_frequencies, b.normal_frequencies, rtol=1e-9)
    np.testing.assert_allclose(a.frequencies()[6:], b.frequencies()[6:], rtol=1e-9)  # 6 rigid-body modes: 0
    assert a.spec.lane_nodes["L1"][0].size == 11


@pytest.mark.parametrize("line_no, text, what", [
    (7, "3, 0.6, abc, 0.0", "expected 'node number, x, y, z'"),
    (6, "2, 0.6, 0.0", "expected 'node number, x, y, z'"),
    (105, "4, 1, 2, 3", "expected 'element number' and 8 node numbers"),
    (104, "*Element, type=S4R", "element type 'S4R' cannot be imported"),
])
def test_unparsable_inp_names_the_line(tmp_path, line_no, text, what):
    from vbi_exudyn.engine.fe_deck import read_abaqus

    nodes, elems, K, Mm, _, _ = _solid()
    p = tmp_path / "bad.inp"
    _write_inp(p, nodes, elems, bad_line=(line_no, text))
    _write_matrix(tmp_path / "m.mtx", Mm)
    _write_matrix(tmp_path / "k.mtx", K)
    with pytest.raises(SpecError, match=rf"abaqus_inp=.*bad.inp, line {line_no}: .*{what}") as e:
        read_abaqus(str(p), str(tmp_path / "m.mtx"), str(tmp_path / "k.mtx"))
    assert e.value.field == "abaqus_inp"


def test_unparsable_matrix_file_names_the_line(tmp_path):
    from vbi_exudyn.engine.fe_deck import read_abaqus

    nodes, elems, K, Mm, _, _ = _solid()
    _write_inp(tmp_path / "g.inp", nodes, elems)
    _write_matrix(tmp_path / "m.mtx", Mm)
    txt = (tmp_path / "m.mtx").read_text().splitlines()
    txt[4] = "5 5"
    (tmp_path / "m.mtx").write_text("\n".join(txt) + "\n")
    _write_matrix(tmp_path / "k.mtx", K)
    with pytest.raises(SpecError, match=r"mass_matrix=.*m.mtx, line 5: '5 5'.*row column value"):
        read_abaqus(str(tmp_path / "g.inp"), str(tmp_path / "m.mtx"), str(tmp_path / "k.mtx"))


def test_bearings_that_do_not_hold_the_deck():
    # one bearing node: the girder can rotate about it (a zero-frequency fixed-interface mode)
    with pytest.raises(SpecError, match=r"bearings=\['A1'\]: the bearing nodes do not hold the deck"):
        reduce_deck(FEDeckSpec(**_fields(bearings={"A1": (0,)})))
