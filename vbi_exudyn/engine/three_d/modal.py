"""Undamped modes of a 3D system with a singular mass matrix (massless ANCF cross-section coordinates).

Exudyn's ComputeODE2Eigenvalues calls eigh(K, M), which needs M positive definite. Here the
ODE2 mass and stiffness matrices and the constraint Jacobian are taken from Exudyn's static
solver (as ComputeODE2Eigenvalues does), the constraints are eliminated by an SVD null space,
and eigh(M_r, K_r) gives 1/omega^2 (0 for massless combinations, which are dropped).
"""
from __future__ import annotations

import numpy as np
import scipy.linalg as sl

from .._exu import exu


def system_matrices(mbs, settings):
    solver = exu.MainSolverStatic()
    solver.InitializeSolver(mbs, settings)
    n2 = solver.GetODE2size()
    nae = solver.GetAEsize()
    solver.ComputeMassMatrix(mbs)
    M = np.array(solver.GetSystemMassMatrix())
    solver.ComputeJacobianODE2RHS(mbs, scalarFactor_ODE2=-1, scalarFactor_ODE2_t=0, scalarFactor_ODE1=0)
    if nae:
        solver.ComputeJacobianAE(mbs, scalarFactor_ODE2=1.0, scalarFactor_ODE2_t=0.0, scalarFactor_ODE1=0.0,
                                 velocityLevel=False)
    J = np.array(solver.GetSystemJacobian())
    solver.FinalizeSolver(mbs, settings)
    K = J[:n2, :n2]
    C = J[n2:n2 + nae, :n2] if nae else np.zeros((0, n2))
    return M, K, C


def modes(mbs, settings, n: int):
    """(frequencies [Hz] (n,), vectors (n_ode2, n)) of the lowest n modes about the current state."""
    M, K, C = system_matrices(mbs, settings)
    K = 0.5 * (K + K.T)
    if C.shape[0]:
        _, s, vt = np.linalg.svd(C)
        rank = int(np.sum(s > 1e-10 * s.max()))
        T = vt[rank:].T
    else:
        T = np.eye(M.shape[0])
    Mr, Kr = T.T @ M @ T, T.T @ K @ T
    mu, V = sl.eigh(0.5 * (Mr + Mr.T), Kr)
    order = np.argsort(-mu)
    mu, V = mu[order], V[:, order]
    keep = mu > 1e-14 * mu.max()
    mu, V = mu[keep][:n], V[:, keep][:, :n]
    return 1.0 / np.sqrt(mu) / (2.0 * np.pi), T @ V
