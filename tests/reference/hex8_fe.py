"""Trilinear 8-node hexahedra (ABAQUS C3D8 node order) in numpy: a test-only solid FE model.

Isotropic linear elasticity, 2 x 2 x 2 Gauss integration, consistent mass (Zienkiewicz & Taylor,
"The Finite Element Method", vol. 1, ch. 6 and 8); 3 translations per node in node order, the layout of
``vbi_exudyn.fe_deck.FEDeckSpec``. Independent of vbi_exudyn. Full integration locks in bending, so the
model is for round-trip tests (ABAQUS files vs numpy), not for beam frequencies.
"""
from __future__ import annotations

import itertools

import numpy as np

# reference coordinates of the 8 nodes (C3D8: bottom face 1-2-3-4 counter-clockwise, top 5-8)
_XI = np.array([[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1],
                [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]], dtype=float)


def hex8_matrices(xe, E, nu, rho):
    """Stiffness and consistent mass (24 x 24) of one element with node coordinates ``xe`` (8, 3)."""
    lam = E * nu / ((1 + nu) * (1 - 2 * nu))
    mu = E / (2 * (1 + nu))
    D = np.zeros((6, 6))
    D[:3, :3] = lam
    D[np.arange(3), np.arange(3)] += 2 * mu
    D[np.arange(3, 6), np.arange(3, 6)] = mu
    Ke = np.zeros((24, 24))
    Me = np.zeros((24, 24))
    g = 1.0 / np.sqrt(3.0)
    for p in itertools.product((-g, g), repeat=3):
        p = np.array(p)
        N = np.prod(1 + _XI * p, axis=1) / 8.0
        dN = np.empty((8, 3))
        for a in range(3):
            o = [b for b in range(3) if b != a]
            dN[:, a] = _XI[:, a] * (1 + _XI[:, o[0]] * p[o[0]]) * (1 + _XI[:, o[1]] * p[o[1]]) / 8.0
        J = dN.T @ xe
        detJ = np.linalg.det(J)
        dNx = dN @ np.linalg.inv(J).T
        B = np.zeros((6, 24))
        for i in range(8):
            bx, by, bz = dNx[i]
            B[:, 3 * i:3 * i + 3] = [[bx, 0, 0], [0, by, 0], [0, 0, bz], [0, bz, by], [bz, 0, bx], [by, bx, 0]]
        Ke += B.T @ D @ B * detJ
        Nm = np.kron(N, np.eye(3))
        Me += rho * Nm.T @ Nm * detJ
    return Ke, Me


def box_mesh(lx, ly, lz, nx, ny, nz, E=2.0e11, nu=0.3, rho=7850.0):
    """A box [0, lx] x [0, ly] x [0, lz] of nx*ny*nz hexahedra: nodes (n, 3), C3D8 connectivity (0-based),
    dense K and M (3n x 3n)."""
    xs, ys, zs = np.linspace(0, lx, nx + 1), np.linspace(0, ly, ny + 1), np.linspace(0, lz, nz + 1)
    nid = lambda i, j, k: (k * (ny + 1) + j) * (nx + 1) + i  # noqa: E731
    nodes = np.array([[xs[i], ys[j], zs[k]] for k in range(nz + 1) for j in range(ny + 1) for i in range(nx + 1)])
    elems = []
    for k, j, i in itertools.product(range(nz), range(ny), range(nx)):
        elems.append([nid(i, j, k), nid(i + 1, j, k), nid(i + 1, j + 1, k), nid(i, j + 1, k),
                      nid(i, j, k + 1), nid(i + 1, j, k + 1), nid(i + 1, j + 1, k + 1), nid(i, j + 1, k + 1)])
    n = 3 * len(nodes)
    K = np.zeros((n, n))
    M = np.zeros((n, n))
    for el in elems:
        Ke, Me = hex8_matrices(nodes[el], E, nu, rho)
        dofs = np.array([[3 * a, 3 * a + 1, 3 * a + 2] for a in el]).ravel()
        K[np.ix_(dofs, dofs)] += Ke
        M[np.ix_(dofs, dofs)] += Me
    return nodes, np.array(elems), K, M
