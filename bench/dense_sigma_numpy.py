#!/usr/bin/env python3
"""Dense baseline of the structural indicators (eqs. 28 and 31) in numpy/scipy.

    dense_sigma_numpy.py K.mtx A.mtx B.mtx [--cap SECONDS]

K: the 6n x 6n stiffness (Matrix Market, joint-major DOFs s_x s_y s_z r_x r_y r_z), A: the
n_mb x 6n axial rows M_i^ax K^mb, B: an orthonormal 6n x 6 basis of null(K) (the rigid modes).
The pseudo-inverse is applied through one dense Cholesky factorisation of the shifted matrix
K + a B B^T (positive definite; its inverse is K^+ + B B^T / a because B spans null(K)), solved
for the 3n translational right-hand sides M^tr^T that eqs. (28) and (31) need:
    X = K^+ M^tr^T = (K + a B B^T)^-1 M^tr^T - B B_tr^T / a
    sigma1 = lambda_max(M^tr X)             (eigsh, ARPACK Lanczos on the dense block)
    sigma2 = max_i || A_i X ||              (rows of the sparse-dense product)
Prints one JSON object: sigma1, sigma2, worst_member, seconds (the computation after the files
are read), dofs, blas (the BLAS numpy/scipy load). With --cap, a problem whose estimated time
exceeds the cap is not run and "capped": true is printed instead.
"""
import json
import sys
import time

import numpy as np
import scipy.io
import scipy.linalg
import scipy.sparse.linalg


def blas_name():
    try:
        with open("/proc/self/maps") as f:
            maps = f.read()
    except OSError:
        return "unknown"
    for name in ("openblas", "mkl", "blis", "atlas"):
        if name in maps:
            return name
    return "reference" if "libblas" in maps else "unknown"


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    cap = None
    if "--cap" in argv:
        cap = float(argv[argv.index("--cap") + 1])
        args = [a for a in args if a != argv[argv.index("--cap") + 1]]
    K = scipy.io.mmread(args[0]).tocsr()
    A = scipy.io.mmread(args[1]).tocsr()
    B = np.asarray(scipy.io.mmread(args[2]))
    n = K.shape[0]
    # Rough cost model: Cholesky n^3/3 + triangular solves 2 n^2 (n/2) at ~50 GFlop/s (2 cores).
    estimate = (n ** 3 / 3 + n ** 3) / 50e9
    if cap is not None and estimate > cap:
        print(json.dumps({"capped": True, "estimate_seconds": estimate, "dofs": n, "blas": blas_name()}))
        return 0
    t0 = time.perf_counter()
    Kd = K.toarray()
    a = float(np.mean(Kd.diagonal()))
    Kd += a * (B @ B.T)
    factor = scipy.linalg.cho_factor(Kd, lower=True, overwrite_a=True, check_finite=False)
    tr = np.array([6 * j + k for j in range(n // 6) for k in range(3)])
    rhs = np.zeros((n, tr.size))
    rhs[tr, np.arange(tr.size)] = 1.0
    X = scipy.linalg.cho_solve(factor, rhs, overwrite_b=True, check_finite=False)
    X -= B @ (B[tr, :].T / a)
    C = X[tr, :]
    C = 0.5 * (C + C.T)
    sigma1 = float(scipy.sparse.linalg.eigsh(C, k=1, which="LA", return_eigenvectors=False)[0])
    R = A @ X
    norms = np.sqrt(np.einsum("ij,ij->i", R, R))
    worst = int(np.argmax(norms))
    seconds = time.perf_counter() - t0
    print(json.dumps({"sigma1": sigma1, "sigma2": float(norms[worst]), "worst_member": worst, "seconds": seconds,
                      "dofs": n, "blas": blas_name(), "capped": False}))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
