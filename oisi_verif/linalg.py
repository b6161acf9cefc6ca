"""Small dense linear algebra for compiled (numba) kernels, without BLAS/LAPACK calls.

The 1 ms hot paths solve 6 x 6 and 7 x 7 symmetric positive definite systems (the contact
body's implicit step, the arm's implicit Euler step, damped least squares, the impedance
law's Lambda); a call into LAPACK from numba costs more than the arithmetic at these sizes.
"""

from __future__ import annotations

import math

from numba import njit

__all__ = ["cholesky", "cholesky_solve"]


@njit(cache=True)
def cholesky(A):
    """A = L L^T in place: the lower triangle of A becomes L (the upper is left alone).
    A must be symmetric positive definite; a non-positive pivot (round-off on a
    semi-definite matrix) is replaced by 1e-300."""
    n = A.shape[0]
    for j in range(n):
        s = A[j, j]
        for k in range(j):
            s -= A[j, k] * A[j, k]
        if s <= 0.0:
            s = 1e-300
        ljj = math.sqrt(s)
        A[j, j] = ljj
        for i in range(j + 1, n):
            s = A[i, j]
            for k in range(j):
                s -= A[i, k] * A[j, k]
            A[i, j] = s / ljj


@njit(cache=True)
def cholesky_solve(L, b, x):
    """x = (L L^T)^-1 b with L from :func:`cholesky` (x may be b)."""
    n = L.shape[0]
    for i in range(n):
        s = b[i]
        for k in range(i):
            s -= L[i, k] * x[k]
        x[i] = s / L[i, i]
    for i in range(n - 1, -1, -1):
        s = x[i]
        for k in range(i + 1, n):
            s -= L[k, i] * x[k]
        x[i] = s / L[i, i]
