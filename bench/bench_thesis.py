#!/usr/bin/env python3
"""The thesis's way of computing Fig 2.6 (Appendix A.2), timed: the python reference for bench/bench.

scipy.integrate.solve_ivp with method DOP853 and RK45 at rtol = atol = 1e-10 (the "precise"
variants), t_eval at 1001 equally spaced times in [0, 40], IC [gamma, gamma_dot, theta, theta_dot]
= [1.82, 0, pi, 0], thesis default parameters (k = 20, m1 = m2 = 2, r1 = r2 = 1, l0 = 1, M = 3).
The right-hand side is written by hand from thesis eqs. 1.6-1.7 with the math module and
returns a list, passed its parameters through args= like the thesis's dSdt. (The thesis's own
dSdt called sympy-lambdified numpy expressions on scalars, which is slower still: these figures
are a generous Python baseline.)

Prints machine-readable lines "key value" (bench/bench parses them):
  scipy.<METHOD>.wall_ms / wall_ms_min / wall_ms_max   median, min, max of --runs timed runs
  scipy.<METHOD>.nfev                                  RHS evaluations (solve_ivp's nfev)
  scipy.<METHOD>.max_energy_error                      max |E - E0| / |E0| over the 1001 outputs
  scipy.<METHOD>.state_err                             max |y - y_ref| over outputs and components
  py_rhs_ns                                            one Python RHS call in a tight loop [ns]
  ref.<what>                                           the reference: scipy DOP853 at --ref-tol
  traj.<NAME>.state_err / .vs_scipy_<METHOD>           for each --traj NAME=FILE (chaoslab dump text)
Usage: bench_thesis.py [--runs N] [--ref-tol TOL] [--traj NAME=FILE]...
"""
import argparse
import math
import platform
import statistics
import sys
import time

import numpy as np
import scipy
from scipy.integrate import solve_ivp

# Thesis §3.2 defaults and the Fig 2.6 initial state.
K, L0, M1, M2, R1, R2, M0 = 20.0, 1.0, 2.0, 2.0, 1.0, 1.0, 3.0
Y0 = [1.82, 0.0, math.pi, 0.0]
T_END, SAMPLES, TOL = 40.0, 1001, 1e-10
METHODS = ("DOP853", "RK45")


def dSdt(t, S, k, l0, m1, m2, r1, r2, M):
    """Thesis eqs. 1.6-1.7, state [gamma, gamma_dot, theta, theta_dot]."""
    g, gd, th, thd = S
    sd = math.sin(g - th)
    l = math.sqrt(M * M + 2.0 * M * (r2 * math.cos(th) - r1 * math.cos(g)) + r1 * r1 + r2 * r2
                  - 2.0 * r1 * r2 * math.cos(g - th))
    F = k * (1.0 - l0 / l)
    return [gd, -F / (m1 * r1) * (M * math.sin(g) + r2 * sd),
            thd, F / (m2 * r2) * (M * math.sin(th) + r1 * sd)]


ARGS = (K, L0, M1, M2, R1, R2, M0)


def energy(y):
    """E = T + V for an array y of shape (4, n)."""
    g, gd, th, thd = y
    l = np.sqrt(M0 ** 2 + 2 * M0 * (R2 * np.cos(th) - R1 * np.cos(g)) + R1 ** 2 + R2 ** 2
                - 2 * R1 * R2 * np.cos(g - th))
    return 0.5 * M1 * R1 ** 2 * gd ** 2 + 0.5 * M2 * R2 ** 2 * thd ** 2 + 0.5 * K * (l - L0) ** 2


def max_rel_energy_error(y):
    E = energy(y)
    return float(np.max(np.abs(E - E[0]) / abs(E[0])))


def solve(method, tol, t_eval):
    sol = solve_ivp(dSdt, (0.0, T_END), Y0, method=method, t_eval=t_eval, args=ARGS,
                    rtol=tol, atol=tol)
    if not sol.success:
        sys.exit(f"bench_thesis.py: solve_ivp {method} failed: {sol.message}")
    return sol


def rhs_ns(f, y=(1.4, 0.3, 2.0, -0.2), n=20000, reps=3):
    """Median ns per call of the right-hand side f(t, y, *ARGS) in a tight loop (shared by the bench scripts)."""
    y = list(y)
    best = []
    for _ in range(reps):
        t0 = time.perf_counter()
        for _ in range(n):
            f(0.0, y, *ARGS)
        best.append((time.perf_counter() - t0) / n * 1e9)
    return statistics.median(best)


def out(key, value):
    print(f"{key} {value}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5, help="timed runs per method (median)")
    ap.add_argument("--ref-tol", type=float, default=1e-13, help="rtol = atol of the reference")
    ap.add_argument("--traj", action="append", default=[], metavar="NAME=FILE",
                    help="a chaoslab trajectory (chaoslab dump text) to compare with the reference")
    a = ap.parse_args()

    t_eval = np.linspace(0.0, T_END, SAMPLES)
    out("python", platform.python_version())
    out("numpy_version", np.__version__)
    out("scipy_version", scipy.__version__)
    out("runs", a.runs)

    # The Python RHS alone (what one of solve_ivp's nfev costs before the step overhead).
    out("py_rhs_ns", f"{rhs_ns(dSdt, Y0, 200000, 5):.1f}")

    ref = solve("DOP853", a.ref_tol, t_eval)
    out("ref.method", "DOP853")
    out("ref.tol", a.ref_tol)
    out("ref.max_energy_error", f"{max_rel_energy_error(ref.y):.3e}")

    sols = {}
    for m in METHODS:
        solve(m, TOL, t_eval)  # warm-up, not timed
        walls = []
        for _ in range(a.runs):
            t0 = time.perf_counter()
            sol = solve(m, TOL, t_eval)
            walls.append(time.perf_counter() - t0)
        sols[m] = sol
        out(f"scipy.{m}.wall_ms", f"{1e3 * statistics.median(walls):.2f}")
        out(f"scipy.{m}.wall_ms_min", f"{1e3 * min(walls):.2f}")
        out(f"scipy.{m}.wall_ms_max", f"{1e3 * max(walls):.2f}")
        out(f"scipy.{m}.nfev", sol.nfev)
        out(f"scipy.{m}.max_energy_error", f"{max_rel_energy_error(sol.y):.3e}")
        out(f"scipy.{m}.state_err", f"{np.max(np.abs(sol.y - ref.y)):.3e}")

    for spec in a.traj:
        name, _, path = spec.partition("=")
        d = np.loadtxt(path, comments="#")
        if d.shape[0] != SAMPLES or abs(d[-1, 0] - T_END) > 1e-12:
            sys.exit(f"bench_thesis.py: {path}: expected {SAMPLES} rows ending at t = {T_END}")
        yc = d[:, 1:5].T
        out(f"traj.{name}.t_max_diff", f"{np.max(np.abs(d[:, 0] - t_eval)):.1e}")
        out(f"traj.{name}.state_err", f"{np.max(np.abs(yc - ref.y)):.3e}")
        out(f"traj.{name}.max_energy_error", f"{max_rel_energy_error(yc):.3e}")
        for m in METHODS:
            out(f"traj.{name}.vs_scipy_{m}", f"{np.max(np.abs(yc - sols[m].y)):.3e}")


if __name__ == "__main__":
    main()
