#!/usr/bin/python3
"""Baseline for bench/allocation_bench.cpp: Program III.2 solved by cvxopt.solvers.socp.

Reads an instance written by the benchmark (JSON: M_tt 6 x n, u_h, u_min, u_max, K 6 x r),
solves Program III.2 of the paper with cvxopt and prints one JSON line
{"n":..., "seconds":..., "s":..., "radius":..., "status":...}.

Formulation (the same exact reduction as the C++ route, so both solve the same instance):
variables D (n x r, C = D K^T makes C H = C hold) and s; equalities K^T M_tt D = I_r (r^2
independent rows; the raw M_tt C = H has rank-deficient rows that cvxopt rejects); and the 2n
cones of Program III.2, ||C^T A_i^T|| = ||d_j|| <= s (b_i - A_i u^h), one for each row of A = [I; -I].
Run with /usr/bin/python3 (numpy + cvxopt from Debian).
"""
import json
import sys
import time

import numpy as np
from cvxopt import matrix, solvers, spmatrix


def solve(inst):
    M = np.array(inst["M_tt"])
    K = np.array(inst["K"])
    uh = np.array(inst["u_h"])
    umin, umax = inst["u_min"], inst["u_max"]
    n, r = M.shape[1], K.shape[1]
    sigma = np.linalg.norm(M, 2)
    P = K.T @ (M / sigma)  # scaled as in the C++ route
    nv = n * r + 1  # x = [vec_rowmajor(D), s]
    # Equalities: sum_j P[a, j] D[j, b] = delta_ab.
    rows, cols, vals = [], [], []
    for a in range(r):
        for b in range(r):
            for j in range(n):
                rows.append(a * r + b)
                cols.append(j * r + b)
                vals.append(P[a, j])
    A = spmatrix(vals, rows, cols, (r * r, nv))
    beq = matrix(np.eye(r).reshape(-1))
    # Cones: [m_i s; d_j] in SOC, as h - G x with G = -[m_i e_s; E_j].
    Gs, hs = [], []
    for j in range(n):
        for m in (umax - uh[j], uh[j] - umin):
            gr, gc, gv = [0], [nv - 1], [-m]
            for b in range(r):
                gr.append(1 + b)
                gc.append(j * r + b)
                gv.append(-1.0)
            Gs.append(spmatrix(gv, gr, gc, (r + 1, nv)))
            hs.append(matrix(0.0, (r + 1, 1)))
    c = matrix(0.0, (nv, 1))
    c[nv - 1] = 1.0
    solvers.options["show_progress"] = False
    t0 = time.perf_counter()
    sol = solvers.socp(c, Gq=Gs, hq=hs, A=A, b=beq)
    dt = time.perf_counter() - t0
    s = float(sol["x"][nv - 1]) / sigma
    return {"n": n, "seconds": dt, "s": s, "radius": 1.0 / s if s > 0 else None, "status": sol["status"]}


def main():
    with open(sys.argv[1]) as f:
        inst = json.load(f)
    print(json.dumps(solve(inst)))


if __name__ == "__main__":
    main()
