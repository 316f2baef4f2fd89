#!/usr/bin/env python3
"""The thesis's tools in the Fig 2.6 work-precision study: scipy RK45 and DOP853, timed, for bench/bench.

scipy.integrate.solve_ivp with method RK45 and DOP853 at each --tols value (rtol = atol), on the
Fig 2.6 workload (IC [gamma, gamma_dot, theta, theta_dot] = [1.82, 0, pi, 0], thesis default
parameters, t = 0 .. 40 s) with t_eval = the output times of the chaoslab reference (--ref, the
1001 times of the scene; solve_ivp fills them from its dense output, the thesis's way). The
right-hand side is bench_thesis.py's (math module, parameters through args=, like the thesis's dSdt).

Errors are measured like `chaoslab precision` measures its own: err_max = max over the output
times t <= --horizon and the 4 state components of |y - y_ref|, err_end the same at the last
output time <= horizon, where y_ref is the --ref trajectory (a `chaoslab dump FILE /trajectory` of
chaoslab dop853 at rtol = atol = 1e-13 with exact outputs, the reference `chaoslab precision` uses),
so that scipy's errors and chaoslab's are measured against the same reference.

Timing: each (method, tolerance) runs once untimed (warm-up), then --runs rounds, each round
running every configuration once (interleaved, as `chaoslab precision` does); time.perf_counter
around solve_ivp; the median, min and max of the rounds.

Writes --table: a whitespace table, one row per run, for scripts/gnuplot/precision.gp's extra= variable:
  # name tol wall_ms err_max rhs_evals wall_ms_min wall_ms_max err_end max_energy_error
(name = the solve_ivp method, rhs_evals = solve_ivp's nfev). Prints machine-readable lines
"key value" on stdout:
  python, numpy_version, scipy_version, runs, py_rhs_ns   as bench_thesis.py
  ref.samples / ref.horizon / ref.t_vs_linspace           the reference's output times
  ref.scipy13_err_max                                     scipy DOP853 at 1e-13 against --ref
  check.<NAME>.err_max / .err_end                         each --check NAME=FILE (a chaoslab
                                                          trajectory dump) against --ref
  scipy.<METHOD>.<TOL>.wall_ms / nfev / err_max           the table's rows again
Usage: bench_thesis_precision.py --ref FILE --table OUT [--tols T,...] [--methods M,...] [--runs N]
                                 [--horizon T] [--check NAME=FILE]...
"""
import argparse
import math
import os
import platform
import statistics
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import numpy as np  # noqa: E402
import scipy  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

from bench_thesis import ARGS, Y0, dSdt, max_rel_energy_error  # noqa: E402  (the same RHS as chapter 2)


def load_traj(path):
    """A `chaoslab dump FILE /trajectory` text: columns t gamma gamma_dot theta theta_dot ..."""
    d = np.loadtxt(path, comments="#", ndmin=2)
    if d.shape[1] < 5:
        sys.exit(f"bench_thesis_precision.py: {path}: expected columns t gamma gamma_dot theta theta_dot")
    return d[:, 0], d[:, 1:5].T


def errors(y, y_ref, mask):
    d = np.abs(y[:, mask] - y_ref[:, mask])
    return float(np.max(d)), float(np.max(d[:, -1]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ref", required=True, help="the reference trajectory (chaoslab dump text)")
    ap.add_argument("--table", required=True, help="the table to write (scripts/gnuplot/precision.gp extra=)")
    ap.add_argument("--tols", default="1e-4,1e-6,1e-8,1e-10,1e-12", help="rtol = atol values")
    ap.add_argument("--methods", default="RK45,DOP853", help="solve_ivp methods")
    ap.add_argument("--runs", type=int, default=5, help="timed runs per configuration (median)")
    ap.add_argument("--horizon", type=float, default=math.inf,
                    help="errors over the output times t <= horizon (chaoslab precision's /precision horizon)")
    ap.add_argument("--check", action="append", default=[], metavar="NAME=FILE",
                    help="a chaoslab trajectory (dump text) whose error against --ref is printed")
    a = ap.parse_args()
    tols = [float(s) for s in a.tols.split(",") if s.strip()]
    methods = [s.strip() for s in a.methods.split(",") if s.strip()]
    if a.runs < 1 or not tols or not methods:
        sys.exit("bench_thesis_precision.py: --runs >= 1 and at least one tolerance and method")

    t_ref, y_ref = load_traj(a.ref)
    if t_ref.size < 2 or np.any(np.diff(t_ref) <= 0):
        sys.exit(f"bench_thesis_precision.py: {a.ref}: output times not increasing")
    mask = t_ref <= a.horizon * (1 + 1e-12)
    t_span = (float(t_ref[0]), float(t_ref[-1]))

    def out(key, value):
        print(f"{key} {value}", flush=True)

    out("python", platform.python_version())
    out("numpy_version", np.__version__)
    out("scipy_version", scipy.__version__)
    out("runs", a.runs)
    out("ref.samples", t_ref.size)
    out("ref.horizon", a.horizon if math.isfinite(a.horizon) else t_span[1])
    out("ref.t_vs_linspace", f"{np.max(np.abs(t_ref - np.linspace(t_span[0], t_span[1], t_ref.size))):.1e}")
    if not np.allclose(y_ref[:, 0], Y0, rtol=0, atol=1e-15):
        sys.exit(f"bench_thesis_precision.py: {a.ref}: initial state {y_ref[:, 0]} is not the Fig 2.6 IC {Y0}")

    # The Python RHS alone, as bench_thesis.py measures it.
    n = 100000
    y = list(Y0)
    per = []
    for _ in range(3):
        t0 = time.perf_counter()
        for _ in range(n):
            dSdt(0.0, y, *ARGS)
        per.append((time.perf_counter() - t0) / n * 1e9)
    out("py_rhs_ns", f"{statistics.median(per):.1f}")

    def solve(method, tol):
        sol = solve_ivp(dSdt, t_span, Y0, method=method, t_eval=t_ref, args=ARGS, rtol=tol, atol=tol)
        if not sol.success:
            sys.exit(f"bench_thesis_precision.py: solve_ivp {method} at {tol:g} failed: {sol.message}")
        return sol

    # scipy's own 1e-13 solution against the common (chaoslab) reference: how far apart the two
    # references are (neither is exact; below this scipy and chaoslab cannot be told apart).
    ref13 = solve("DOP853", 1e-13)
    out("ref.scipy13_err_max", f"{errors(ref13.y, y_ref, mask)[0]:.3e}")
    out("ref.scipy13_err_end", f"{errors(ref13.y, y_ref, mask)[1]:.3e}")
    for spec in a.check:
        name, _, path = spec.partition("=")
        tc, yc = load_traj(path)
        if tc.shape != t_ref.shape or np.max(np.abs(tc - t_ref)) > 0:
            sys.exit(f"bench_thesis_precision.py: {path}: output times differ from {a.ref}")
        em, ee = errors(yc, y_ref, mask)
        out(f"check.{name}.err_max", f"{em:.6e}")
        out(f"check.{name}.err_end", f"{ee:.6e}")

    configs = [(m, tol) for m in methods for tol in tols]
    sols = {}
    for c in configs:                      # warm-up, untimed; its solution gives the errors
        sols[c] = solve(*c)
    walls = {c: [] for c in configs}
    for _ in range(a.runs):                # interleaved rounds
        for c in configs:
            t0 = time.perf_counter()
            solve(*c)
            walls[c].append(time.perf_counter() - t0)

    with open(a.table, "w") as f:
        f.write("# scipy solve_ivp (t_eval, Python RHS), errors against " + os.path.basename(a.ref) + "\n")
        f.write("# name tol wall_ms err_max rhs_evals wall_ms_min wall_ms_max err_end max_energy_error\n")
        for c in configs:
            m, tol = c
            sol = sols[c]
            em, ee = errors(sol.y, y_ref, mask)
            w = [1e3 * x for x in walls[c]]
            f.write(f"{m} {tol:.17g} {statistics.median(w):.6g} {em:.6e} {sol.nfev} {min(w):.6g} {max(w):.6g} "
                    f"{ee:.6e} {max_rel_energy_error(sol.y):.3e}\n")
            out(f"scipy.{m}.{tol:g}.wall_ms", f"{statistics.median(w):.3f}")
            out(f"scipy.{m}.{tol:g}.nfev", sol.nfev)
            out(f"scipy.{m}.{tol:g}.err_max", f"{em:.3e}")


if __name__ == "__main__":
    main()
