#!/usr/bin/env python3
"""The thesis's way of computing Fig 3.6 (Appendix A.2), timed: the Lyapunov python part of bench/bench.

Fig 3.6 ("Abbildung 3.6"): for gamma(0) in np.arange(0, np.pi, 0.1) (32 members), IC [gamma(0), 0,
pi, 0], the maximal Lyapunov exponent from two nearby trajectories: delta0 = 1e-8, the perturbation
delta0 * np.random.randn(4), t = 0 .. 100 s cut into steps of dt = 0.1 s; on each step both
trajectories are integrated by a fresh solve_ivp(dSdt, [t0, t1], ..., t_eval=[t1], rtol=1e-10,
atol=1e-10) - no method=, so scipy's default RK45 - and the separation is renormalised to delta0;
the result is sum(log(|d| / delta0)) / (steps * dt) with |d| = norm(d) + 1e-12. lyapunov_exponent()
below is the thesis's function verbatim apart from layout, the method argument (default RK45, the
thesis's; DOP853 is an extra, for a like-for-like comparison with chaoslab's dop853) and the
bookkeeping (nfev, solve_ivp calls, the log growths for the error estimate); the thesis did not seed
numpy's generator, here np.random.seed(--seed) is called before each member so runs repeat.

Only a few members are computed (--members, default gamma(0) = 0.5, 1.8, 3.1; each value is mapped
to the sweep's i * 0.1, which is what np.arange and chaoslab's range(0, 3.1, 0.1) hold), one run
each, and the whole figure's time is extrapolated as 32 x the mean time per member (labelled as such
by bench/bench).

Right-hand sides: "thesis" is Appendix A.2's sympy-lambdified dSdt (bench_thesis_ch3.thesis_rhs,
needs sympy), "math" the hand-written math-module one (bench_thesis.dSdt), a faster Python.

Error estimate of each Python value, computed exactly as chaoslab's error_1 (the error_estimate
attribute of /lyapunov): the larger of the standard error of the mean of 10 equal-time block
exponents and |lambda(T) - lambda(T/2)|. --chaoslab NAME=FILE (text from chaoslab dump /lyapunov:
gamma(0) lambda_1 error_1 ...) adds, for each computed member, that file's lambda_1 and error_1.

Prints machine-readable lines "key value" (bench/bench parses them):
  rhs.<rhs>.ns                               one RHS call in a tight loop [ns]
  lyap.<rhs>.<METHOD>.<i>.wall_s/.mle/.err/.nfev/.calls  member i (index into the 32) measured
  lyap.<rhs>.<METHOD>.wall_s / .per_member_s / .full_s   sum over the members, mean, 32 x mean
  lyap.<rhs>.<METHOD>.<i>.first_log          log(|d| / delta0) after the first 0.1 s
  init_log                                   log(|delta0 randn(4)| / delta0) of the thesis's first perturbation
  cl.<NAME>.<i>.mle / .err                    chaoslab's values of member i
Usage: bench_thesis_lyap.py [--members 0.5,1.8,3.1] [--t-end 100] [--runs thesis:RK45,math:RK45,math:DOP853]
                            [--seed 1] [--chaoslab NAME=FILE]...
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

sys.dont_write_bytecode = True  # no scripts/__pycache__ from the imports below
from bench_thesis import ARGS, dSdt as dSdt_math, out, rhs_ns  # noqa: E402

STEP, N_MEMBERS = 0.1, 32  # np.arange(0, np.pi, 0.1): 0, 0.1, ..., 3.1
DT, DELTA0, TOL, BLOCKS = 0.1, 1e-8, 1e-10, 10


def lyapunov_exponent(dSdt, method, anfangsbedingung, t_span, dt, *args):
    """Appendix A.2, "Abbildung 3.6" (plus the method argument and bookkeeping)."""
    delta0 = DELTA0
    S0 = np.array(anfangsbedingung)
    perturbation = delta0 * np.random.randn(len(S0))
    total_lyapunov = 0
    steps = int((t_span[1] - t_span[0]) / dt)
    logs, nfev = [], 0
    for i in range(steps):
        t0 = t_span[0] + i * dt
        t1 = t0 + dt
        sol1 = solve_ivp(dSdt, [t0, t1], S0, args=args, t_eval=[t1], rtol=TOL, atol=TOL, method=method)
        sol2 = solve_ivp(dSdt, [t0, t1], S0 + perturbation, args=args, t_eval=[t1], rtol=TOL, atol=TOL,
                         method=method)
        S0 = sol1.y[:, -1]
        perturbation = sol2.y[:, -1] - S0
        diff = np.linalg.norm(perturbation) + 1e-12
        total_lyapunov += np.log(diff / delta0)
        perturbation *= delta0 / diff
        logs.append(np.log(diff / delta0))
        nfev += sol1.nfev + sol2.nfev
    return total_lyapunov / (steps * dt), logs, nfev, 2 * steps


def error_estimate(logs, dt):
    """chaoslab's error_1: max(standard error of BLOCKS block means, |lambda(T) - lambda(T/2)|)."""
    g = np.asarray(logs)
    n = len(g) // BLOCKS * BLOCKS
    blocks = g[:n].reshape(BLOCKS, -1).sum(axis=1) / (n // BLOCKS * dt)
    se = float(np.std(blocks, ddof=1) / math.sqrt(BLOCKS))
    half = len(g) // 2
    drift = abs(g.sum() / (len(g) * dt) - g[:half].sum() / (half * dt))
    return max(se, drift)




def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--members", default="0.5,1.8,3.1",
                    help="gamma(0) values, each rounded to the sweep's i * 0.1 (i = 0 .. 31)")
    ap.add_argument("--t-end", type=float, default=100.0, help="t_span = (0, T); the thesis's 100")
    ap.add_argument("--runs", default="thesis:RK45,math:RK45,math:DOP853",
                    help="comma-separated RHS:METHOD pairs (RHS thesis|math; METHOD a solve_ivp method)")
    ap.add_argument("--seed", type=int, default=1, help="np.random.seed before each member")
    ap.add_argument("--chaoslab", action="append", default=[], metavar="NAME=FILE",
                    help="chaoslab dump of /lyapunov to set beside the python values")
    a = ap.parse_args()

    idx = []
    for v in a.members.split(","):
        i = int(round(float(v) / STEP))
        if not 0 <= i < N_MEMBERS:
            sys.exit(f"bench_thesis_lyap.py: member {v} is not in 0, 0.1, ..., 3.1")
        idx.append(i)
    gammas = np.arange(0, np.pi, STEP)
    assert len(gammas) == N_MEMBERS and all(gammas[i] == i * STEP for i in idx)

    out("python", platform.python_version())
    out("numpy_version", np.__version__)
    out("scipy_version", scipy.__version__)
    out("members", ",".join(str(i) for i in idx))
    for i in idx:
        out(f"gamma0.{i}", repr(i * STEP))
    out("t_end", a.t_end)
    out("seed", a.seed)
    # log(|perturbation(0)| / delta0): np.random.seed(seed); np.random.randn(4) draws these numbers.
    out("init_log", f"{math.log(np.linalg.norm(np.random.RandomState(a.seed).randn(4))):.4f}")

    runs = [r.split(":") for r in a.runs.split(",")]
    rhss = {}
    for name, _ in runs:
        if name in rhss:
            continue
        if name == "thesis":
            from bench_thesis_ch3 import load_thesis_rhs
            f = load_thesis_rhs()
            if f is None:
                continue
            rhss["thesis"] = f
        elif name == "math":
            rhss["math"] = dSdt_math
        else:
            sys.exit(f"bench_thesis_lyap.py: unknown right-hand side {name}")
    runs = [(r, m) for r, m in runs if r in rhss]
    if not runs:
        sys.exit("bench_thesis_lyap.py: nothing to run")
    out("runs", ",".join(f"{r}:{m}" for r, m in runs))
    for name, f in rhss.items():
        out(f"rhs.{name}.ns", f"{rhs_ns(f):.0f}")

    for name, meth in runs:
        key = f"lyap.{name}.{meth}"
        walls = []
        for i in idx:
            np.random.seed(a.seed)
            t0 = time.perf_counter()
            mle, logs, nfev, calls = lyapunov_exponent(rhss[name], meth, [i * STEP, 0.0, np.pi, 0.0],
                                                       (0, a.t_end), DT, *ARGS)
            walls.append(time.perf_counter() - t0)
            out(f"{key}.{i}.wall_s", f"{walls[-1]:.3f}")
            out(f"{key}.{i}.mle", f"{mle:.6f}")
            out(f"{key}.{i}.err", f"{error_estimate(logs, DT):.6f}")
            out(f"{key}.{i}.first_log", f"{logs[0]:.4f}")
            out(f"{key}.{i}.nfev", nfev)
            out(f"{key}.{i}.calls", calls)
        out(f"{key}.wall_s", f"{sum(walls):.3f}")
        out(f"{key}.per_member_s", f"{sum(walls) / len(walls):.3f}")
        out(f"{key}.full_s", f"{sum(walls) / len(walls) * N_MEMBERS:.1f}")

    for spec in a.chaoslab:
        name, _, path = spec.partition("=")
        d = np.loadtxt(path, comments="#", ndmin=2)
        for i in idx:
            row = d[np.abs(d[:, 0] - i * STEP) < 1e-9]
            if len(row) != 1:
                out(f"cl.{name}.{i}.mle", "nan")
                out(f"cl.{name}.{i}.err", "nan")
                continue
            k = (d.shape[1] - 1) // 2  # columns: gamma, lambda_1..k, error_1..k
            out(f"cl.{name}.{i}.mle", f"{row[0, 1]:.6f}")
            out(f"cl.{name}.{i}.err", f"{row[0, 1 + k]:.6f}")


if __name__ == "__main__":
    main()
