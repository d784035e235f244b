#!/usr/bin/python3
"""The stiff DC motor of peer_comparison.cc (dc-motor) for SciPy's solve_ivp.

A motor in voltage mode with armature inductance (L / R = 10 us) spins a rotor (about 40 ms)
from rest under a 12 V step for 1 s: x = (i, omega),
    L i' = V - R i - k_e omega,   J omega' = k_t i - b omega.
The reference is exact (the system is linear): x(t) = x_ss + exp(A t) (x0 - x_ss), with exp(A t)
from A's (real, distinct) eigenvalues. Prints one
JSON line: for each method and tolerance (rtol = atol), the best CPU time, the error at the
sample times (relative to 12 A and 240 rad/s, as in the C++ side), steps and evaluations.

    stiff_scipy.py [--repeats N] [--methods Radau,DOP853]
"""
import argparse
import json
import time

import numpy as np
import scipy
from scipy.integrate import solve_ivp

V, R, L, KT, J, B, T_END = 12.0, 1.0, 1e-5, 0.05, 1e-4, 1e-5, 1.0
SAMPLES = [1e-5, 3e-5, 1e-4, 1e-3, 1e-2, 0.1, 1.0]
A = np.array([[-R / L, -KT / L], [KT / J, -B / J]])
BV = np.array([V / L, 0.0])
X_SS = -np.linalg.solve(A, BV)
EIGENVALUES, EIGENVECTORS = np.linalg.eig(A)


def exact(t):
    e = EIGENVECTORS @ np.diag(np.exp(EIGENVALUES * t)) @ np.linalg.inv(EIGENVECTORS)
    return X_SS + e @ (np.zeros(2) - X_SS)


def rhs(t, x):
    return A @ x + BV


def run(method, tol):
    return solve_ivp(rhs, (0.0, T_END), np.zeros(2), method=method, rtol=tol, atol=tol,
                     t_eval=SAMPLES)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--methods", default="Radau")
    args = p.parse_args()
    runs = []
    for method in args.methods.split(","):
        tols = [1e-4, 1e-6, 1e-8, 1e-10] if method == "Radau" else [1e-6]
        for tol in tols:
            # Radau with SciPy's finite-difference Jacobian, as poincare's Radau5 (no user
            # Jacobian); the explicit methods ignore it.
            best = float("inf")
            sol = None
            for _ in range(args.repeats):
                start = time.process_time()
                sol = run(method, tol)
                best = min(best, time.process_time() - start)
            err = 0.0
            for k, t in enumerate(SAMPLES):
                e = exact(t)
                err = max(err, abs(sol.y[0, k] - e[0]) / 12.0, abs(sol.y[1, k] - e[1]) / 240.0)
            runs.append({"method": method, "tolerance": tol, "scipy_cpu_sec": best,
                         "error": err, "derivative_evaluations": int(sol.nfev), "jacobians": int(sol.njev),
                         "lu": int(sol.nlu), "success": bool(sol.success)})
    print(json.dumps({"scipy": scipy.__version__, "runs": runs}))


if __name__ == "__main__":
    main()
