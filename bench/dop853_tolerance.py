#!/usr/bin/env python3
"""How chaoslab's dop853 tolerance compares to scipy's DOP853, measured on two problems.

Both integrate Hairer's DOP853 coefficients (Hairer, Norsett, Wanner I, sec. II.10); they differ in the
error estimate that controls the step. scipy (like Hairer's Fortran DOP853) combines the 5th- and 3rd-order
embedded differences, err = err5^2 / sqrt(err5^2 + 0.01 err3^2) (eq. (10.17)), an estimate of the 8th-order
solution's error; ARKODE's ERKStep takes the 5th-order embedding alone, the error of a 5th-order solution,
far larger than the 8th-order step's: at equal rtol chaoslab takes smaller steps and is more accurate.

The problems: arenstorf, bench/arenstorf.ini, one period T of a periodic orbit, so the global error is
max |y(T) - y(0)| over the 4 components, no reference run needed; thesis, the Fig 2.6 workload
(data/scenes/fig2_6_dop853_precise.ini: the spring pendulum from [1.82, 0, pi, 0], chaotic, 40 s), the
error max |y(40) - y_ref(40)| against chaoslab vern98 at 1e-14 (a floor of ~1e-12: scipy tolerances whose
error is below 100x that are left out). chaoslab runs at rtol = atol on a grid of 10^(-k/4) (1e-3 ..
1e-14), scipy's solve_ivp(method="DOP853") at 1e-5 .. 1e-12, both to the end without outputs between.
For each scipy tolerance: the chaoslab tolerance that gives the same error (log-log interpolation between
the two grid points that bracket it, scanning from the loosest), and their ratio, the factor by which
chaoslab's rtol must be looser for scipy's accuracy. The factor depends on the problem: the 5th-order
estimate overstates the step's error by a factor that grows with the solution's higher derivatives.

Writes --out (default bench/dop853_tolerance.txt), read by tests/test_dop853_tolerance.py (which
re-runs the chaoslab column and, where scipy is importable, the scipy column) and quoted by
`chaoslab list` and docs/manual/methods.md. Needs numpy, h5py and scipy (a venv: python3 -m venv V &&
V/bin/pip install numpy h5py scipy).

Usage: bench/dop853_tolerance.py [--chaoslab build/chaoslab] [--out bench/dop853_tolerance.txt]
"""
import argparse
import math
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(ROOT, "bench", "arenstorf.ini")
MU = 0.012277471
T = 17.0652165601579625588917206249
Y0 = [0.994, 0.0, 0.0, -2.00158510637908252240537862224]
CL_TOLS = [10.0 ** (-k / 4.0) for k in range(12, 57)]
SP_TOLS = [10.0 ** -k for k in range(5, 13)]


def arenstorf(t, u):
    """The scene's equations (bench/arenstorf.ini), the same expressions."""
    x, y, vx, vy = u
    d1 = ((x + MU) ** 2 + y ** 2) * math.sqrt((x + MU) ** 2 + y ** 2)
    d2 = ((x - 1 + MU) ** 2 + y ** 2) * math.sqrt((x - 1 + MU) ** 2 + y ** 2)
    return [vx, vy, x + 2 * vy - (1 - MU) * (x + MU) / d1 - MU * (x - 1 + MU) / d2,
            y - 2 * vx - (1 - MU) * y / d1 - MU * y / d2]


K, L0, M1, M2, R1, R2, M0 = 20.0, 1.0, 2.0, 2.0, 1.0, 1.0, 3.0  # thesis sec. 3.2 defaults


def spring_pendulum(t, u):
    """Thesis eqs. 1.6-1.7 (bench/bench_thesis.py's dSdt), state [gamma, gamma_dot, theta, theta_dot]."""
    g, gd, th, thd = u
    sd = math.sin(g - th)
    l = math.sqrt(M0 * M0 + 2.0 * M0 * (R2 * math.cos(th) - R1 * math.cos(g)) + R1 * R1 + R2 * R2
                  - 2.0 * R1 * R2 * math.cos(g - th))
    F = K * (1.0 - L0 / l)
    return [gd, -F / (M1 * R1) * (M0 * math.sin(g) + R2 * sd), thd, F / (M2 * R2) * (M0 * math.sin(th) + R1 * sd)]


# name: scene, extra --set, right-hand side, y0, end, reference end state (None: y0, a periodic orbit)
PROBLEMS = {
    "arenstorf": (SCENE, [], arenstorf, Y0, T),
    "thesis": (os.path.join(ROOT, "data", "scenes", "fig2_6_dop853_precise.ini"), [], spring_pendulum,
               [1.82, 0.0, math.pi, 0.0], 40.0),
}
FLOOR = {"arenstorf": 0.0, "thesis": 1e-10}


def chaoslab_run(cl, scene, sets, tol, work, method="dop853"):
    """The end state of `chaoslab run SCENE` at rtol = atol = tol (2 outputs: start and end), its RHS evaluations."""
    out = os.path.join(work, "a.h5")
    subprocess.run([cl, "run", scene, "-o", out, "--quiet", "--set", "integrator.method=" + method,
                    "--set", "integrator.rtol=%.17g" % tol, "--set", "integrator.atol=%.17g" % tol,
                    "--set", "time.samples=2", "--set", "integrator.outputs=exact"] + sets,
                   check=True, capture_output=True, env=dict(os.environ, XDG_CACHE_HOME=os.path.join(work, "cache")))
    with h5py.File(out, "r") as f:
        tr = f["/trajectory"][:]
        return tr[-1, 1:5].copy(), int(f.attrs["rhs_evals"])


def reference(name, cl, work):
    scene, sets, _, y0, _ = PROBLEMS[name]
    return np.array(y0) if name == "arenstorf" else chaoslab_run(cl, scene, sets, 1e-14, work, "vern98")[0]


def chaoslab_error(name, cl, tol, work, ref):
    """max |y(T) - y_ref(T)| of chaoslab's dop853 at rtol = atol = tol, and its RHS evaluations."""
    scene, sets = PROBLEMS[name][:2]
    y, n = chaoslab_run(cl, scene, sets, tol, work)
    return float(np.max(np.abs(y - ref))), n


def scipy_error(name, tol, ref):
    from scipy.integrate import solve_ivp
    _, _, f, y0, end = PROBLEMS[name]
    s = solve_ivp(f, (0.0, end), y0, method="DOP853", rtol=tol, atol=tol)
    return float(np.max(np.abs(s.y[:, -1] - ref))), int(s.nfev)


def equivalent_tol(tols, errs, target):
    """The tolerance at which errs (over tols, loosest first) first reaches target, log-log interpolated."""
    for i in range(1, len(tols)):
        if errs[i] <= target:
            a, b = math.log(errs[i - 1]), math.log(errs[i])
            w = 0.0 if a == b else (math.log(target) - a) / (b - a)
            return math.exp(math.log(tols[i - 1]) + min(max(w, 0.0), 1.0) * (math.log(tols[i]) - math.log(tols[i - 1])))
    return float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--chaoslab", default=os.path.join(ROOT, "build", "chaoslab"))
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "dop853_tolerance.txt"))
    a = ap.parse_args()
    import scipy
    lines = ["# bench/dop853_tolerance.py: chaoslab dop853 (ARKODE ERKStep, 5th-order embedding) against scipy %s "
             "DOP853 (Hairer's 5th/3rd-order estimate); err = max |y(end) - y_ref(end)| over the state"
             % scipy.__version__,
             "# chaoslab PROBLEM tol err rhs_evals",
             "# scipy PROBLEM tol err nfev chaoslab_tol_for_the_same_err factor",
             "# factor PROBLEM min max (over the scipy tolerances whose error is above the reference's floor)"]
    for name in PROBLEMS:
        with tempfile.TemporaryDirectory() as work:
            ref = reference(name, a.chaoslab, work)
            cl = [chaoslab_error(name, a.chaoslab, t, work, ref) for t in CL_TOLS]
        sp = [scipy_error(name, t, ref) for t in SP_TOLS]
        lines += ["chaoslab %s %.6e %.6e %d" % (name, t, e, n) for t, (e, n) in zip(CL_TOLS, cl)]
        factors = []
        for t, (e, n) in zip(SP_TOLS, sp):
            if e <= FLOOR[name]:
                continue
            eq = equivalent_tol(CL_TOLS, [x[0] for x in cl], e)
            factors.append(eq / t)
            lines.append("scipy %s %.6e %.6e %d %.6e %.6g" % (name, t, e, n, eq, eq / t))
        ok = [f for f in factors if not math.isnan(f)]
        lines.append("factor %s %.0f %.0f" % (name, min(ok), max(ok)))
    with open(a.out, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    sys.exit(main())
