"""A prismatic girder as a finite-element model in the FE-deck layout (3 translations per node).

:func:`prismatic_girder` assembles Euler-Bernoulli beam elements (cubic Hermite bending about z and y,
linear axial bar; Przemieniecki 1968, ch. 5) with lumped translational mass ``m le`` per node and
condenses the nodal rotations statically (Guyan 1965). The rotations carry no mass, so the condensation
is exact for this discrete model: the condensed model has the beam's exact static flexibility at the
nodes and only the lumped-mass discretisation error in frequency (measured -2.6e-8 on f1, -2.2e-6 on f3
with 40 elements, tests/test_fe_deck_frequencies.py).

Limits: no torsion (a line of nodes with 3 translations has no rotation about its axis: torsion needs a
beam-like shell or solid mesh), no shear deformation, no rotary inertia; the condensed stiffness is dense
(every node couples to every other), fine for the few hundred nodes of a girder line. Loads on the node
line (a moving wheel between two nodes, the lumped self weight) are nodal forces without the element's
fixed-end moments: an O((le/L)^2) error (measured -0.11 % / -0.018 % on Frýba's midspan peak at 100 km/h
with 40 / 80 elements, -0.05 % on the self-weight deflection with 40), so use ~80 elements for 0.02 %.
"""
from __future__ import annotations

import numpy as np

from ..errors import check_count, check_positive
from .spec import FEDeckSpec, FELane

__all__ = ["prismatic_girder"]


def _bending_element(EI: float, le: float) -> np.ndarray:
    """4x4 Euler-Bernoulli bending stiffness on (w_i, theta_i, w_j, theta_j), theta = dw/dx."""
    l2 = le * le
    return EI / le**3 * np.array([[12.0, 6 * le, -12.0, 6 * le],
                                  [6 * le, 4 * l2, -6 * le, 2 * l2],
                                  [-12.0, -6 * le, 12.0, -6 * le],
                                  [6 * le, 2 * l2, -6 * le, 4 * l2]])


def prismatic_girder(*, span: float, EI: float, EA: float, mass_per_length: float, elements: int = 40,
                     EI_lateral: float = None, lane_name: str = "L1", **spec_kw) -> FEDeckSpec:
    """A single-span prismatic girder along x (nodes at y = z = 0) as an :class:`FEDeckSpec`.

    Parameters
    ----------
    span : float
        Length [m]; nodes at x = 0 .. span.
    EI, EI_lateral : float
        Bending stiffness about z (vertical bending, uy) and about y (lateral bending, uz) [N m^2];
        ``EI_lateral`` defaults to ``EI``.
    EA : float
        Axial stiffness [N].
    mass_per_length : float
        [kg/m], lumped to the nodes in x, y and z.
    elements : int
        Number of beam elements (>= 2).
    lane_name : str
        Name of the lane along the girder axis (x = 0 -> span).
    **spec_kw
        Further :class:`FEDeckSpec` fields (``n_modes`` or ``cutoff_frequency``, ``reduction``,
        ``damping_ratio``, ...). The bearings are ``{"A1": (0,), "A2": (elements,)}``, the end nodes.
    """
    L = check_positive("span", span)
    EIv = check_positive("EI", EI)
    EIl = EIv if EI_lateral is None else check_positive("EI_lateral", EI_lateral)
    EA = check_positive("EA", EA)
    m = check_positive("mass_per_length", mass_per_length)
    ne = check_count("elements", elements, minimum=2)
    nn = ne + 1
    le = L / ne
    X = np.zeros((nn, 3))
    X[:, 0] = np.linspace(0.0, L, nn)
    # full DOF vector: translations t = 3 i + a, rotations r = (theta_z, theta_y) per node
    nt, nr = 3 * nn, 2 * nn
    K = np.zeros((nt + nr, nt + nr))
    kb_v = _bending_element(EIv, le)
    kb_l = _bending_element(EIl, le)
    ka = EA / le * np.array([[1.0, -1.0], [-1.0, 1.0]])
    for e in range(ne):
        i, j = e, e + 1
        ax = [3 * i, 3 * j]
        K[np.ix_(ax, ax)] += ka
        # vertical bending in the x-y plane: w = uy, theta_z = duy/dx
        dv = [3 * i + 1, nt + 2 * i, 3 * j + 1, nt + 2 * j]
        K[np.ix_(dv, dv)] += kb_v
        # lateral bending in the x-z plane: w = uz, rotation variable = duz/dx (same element matrix)
        dl = [3 * i + 2, nt + 2 * i + 1, 3 * j + 2, nt + 2 * j + 1]
        K[np.ix_(dl, dl)] += kb_l
    Ktt, Ktr, Krr = K[:nt, :nt], K[:nt, nt:], K[nt:, nt:]
    Kc = Ktt - Ktr @ np.linalg.solve(Krr, Ktr.T)
    Kc = 0.5 * (Kc + Kc.T)
    # no entry is dropped: the far couplings are small (decaying ~0.27 per element) but dropping them
    # below 1e-12 of the largest breaks the rigid-body null space at 1e-7
    mass = np.full(nn, m * le)
    mass[[0, -1]] *= 0.5
    M = np.diag(np.repeat(mass, 3))
    spec_kw.setdefault("name", "girder")
    return FEDeckSpec(nodes=X, mass_matrix=M, stiffness_matrix=Kc, bearings={"A1": (0,), "A2": (ne,)},
                      lanes=(FELane(name=lane_name, points=((0.0, 0.0, 0.0), (L, 0.0, 0.0))),), **spec_kw)
