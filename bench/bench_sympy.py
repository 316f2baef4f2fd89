#!/usr/bin/env python3
"""The thesis's own pipeline (Appendix A.2) as a benchmark: sympy derives, scipy integrates, Fig 3.7.

Derivation (timed as derive_s): the Lagrangian of the planar coupled spring pendulum, as text,

  L = 0.5*m1*r1^2*gamma_dot^2 + 0.5*m2*r2^2*theta_dot^2
      - 0.5*k*(sqrt((r1*sin(gamma) - r2*sin(theta))^2 + (M + r2*cos(theta) - r1*cos(gamma))^2) - l0)^2

is parsed by sympy with gamma, theta functions of t (gamma_dot, theta_dot their t-derivatives);
the Euler-Lagrange equations d/dt dL/dq_dot - dL/dq = 0 are formed with sympy.diff and solved for
gamma'' and theta'' with sympy.solve (simplify=False, as the thesis did), and the accelerations are
lambdified (--modules, default math: the RHS is called on Python floats) over
(gamma, gamma_dot, theta, theta_dot, k, m1, m2, r1, r2, l0, M). The right-hand side returns
[gamma_dot, gamma'', theta_dot, theta''] with the parameters passed through solve_ivp's args=.

Sanity check (untimed): the lambdified RHS against the hand-written one (thesis eqs.
1.6-1.7: l^2 = M^2 + 2M(r2 cos th - r1 cos g) + r1^2 + r2^2 - 2 r1 r2 cos(g - th),
F = k(1 - l0/l), g'' = -F (M sin g + r2 sin(g - th))/(m1 r1), th'' = F (M sin th + r1 sin(g - th))/(m2 r2))
at --check-states random states (gamma, theta uniform in [-pi, pi], velocities in [-3, 3]);
rhs_check.max_rel_diff is the max over states of max_i |f_sympy,i - f_hand,i| / max_i |f_hand,i|.

Workload (timed as integrate_s, the median of --repeat runs of solve_ivp alone): Fig 3.7,
solve_ivp DOP853, rtol = atol = 1e-13, y0 = [gamma, gamma_dot, theta, theta_dot] = [1.4, 0, pi, 0],
k = 20, m1 = m2 = 2, r1 = r2 = 1, l0 = 1, M = 3, over [0, T] (T the argument, default 1000; the
chaoslab workload is 10000), no t_eval (solve_ivp keeps its step ends), Poincare section
gamma = 0 crossed upward (an event with direction = +1, i.e. gamma_dot > 0; scipy locates it on
the dense output with brentq). The energy E = sum q_dot dL/dq_dot - L (derived by sympy from the
same L, untimed) is evaluated at the step ends: energy.max_rel_error = max |E - E0| / |E0|.

Prints plain "key value" lines: versions, derive_s, integrate_s (and its min/max and every run),
nfev, steps, crossings, crossing_<n>.t / .theta / .theta_dot for the first 3 crossings (16
significant digits), energy.max_rel_error, rhs_check.max_rel_diff, rhs_ns (one RHS call).

Needs python3 with numpy, scipy and sympy (Debian: python3-scipy python3-sympy, which pull in
python3-numpy and python3-mpmath). If the running interpreter lacks scipy or sympy, build/venv's
python and /usr/bin/python3 are tried (the script re-executes itself with the first that has
both); if none has them it says so in one line on stderr and exits 3.
Usage: bench_sympy.py [T] [--repeat N] [--modules math|numpy] [--check-states N] [--seed S]
"""
import os
import sys

_NEEDED = ("numpy", "scipy.integrate", "sympy")
_REEXEC = "BENCH_SYMPY_REEXEC"


def _missing():
    import importlib
    miss = []
    for mod in _NEEDED:
        try:
            importlib.import_module(mod)
        except ImportError:
            miss.append(mod.split(".")[0])
    return miss


def _ensure_modules():
    """Import check; else re-exec under a python that has everything; else one line, exit 3."""
    miss = _missing()
    if not miss:
        return
    if not os.environ.get(_REEXEC):
        import subprocess
        here = os.path.dirname(os.path.abspath(__file__))
        probe = "import " + ", ".join(_NEEDED)
        for py in (os.path.join(here, "..", "build", "venv", "bin", "python"), "/usr/bin/python3"):
            py = os.path.normpath(py)
            if not os.access(py, os.X_OK) or os.path.realpath(py) == os.path.realpath(sys.executable):
                continue
            if subprocess.run([py, "-c", probe], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL).returncode == 0:
                os.environ[_REEXEC] = "1"
                os.execv(py, [py, os.path.abspath(__file__)] + sys.argv[1:])
    sys.stderr.write(f"bench_sympy.py: needs python modules {', '.join(miss)} (missing in "
                     f"{sys.executable}; Debian: apt-get install python3-scipy python3-sympy)\n")
    sys.exit(3)


_ensure_modules()

import argparse  # noqa: E402
import math  # noqa: E402
import platform  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
import scipy  # noqa: E402
import sympy as smp  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

LAGRANGIAN = ("0.5*m1*r1^2*gamma_dot^2 + 0.5*m2*r2^2*theta_dot^2"
              " - 0.5*k*(sqrt((r1*sin(gamma) - r2*sin(theta))^2"
              " + (M + r2*cos(theta) - r1*cos(gamma))^2) - l0)^2")
PARAM_NAMES = ("k", "m1", "m2", "r1", "r2", "l0", "M")
PARAMS = (20.0, 2.0, 2.0, 1.0, 1.0, 1.0, 3.0)  # k, m1, m2, r1, r2, l0, M
Y0 = [1.4, 0.0, math.pi, 0.0]
TOL = 1e-13
N_SHOW = 3


def out(key, value):
    print(f"{key} {value}", flush=True)


def derive(modules):
    """sympy: L text -> Euler-Lagrange equations -> solved accelerations -> lambdified RHS.
    Returns rhs(t, y, *PARAMS), (argument symbols, energy expression) for the caller to lambdify
    outside the timed part, and the operation count of the two accelerations."""
    from sympy.parsing.sympy_parser import convert_xor, parse_expr, standard_transformations
    t = smp.Symbol("t")
    p = smp.symbols(PARAM_NAMES, real=True)
    G, TH = smp.Function("gamma")(t), smp.Function("theta")(t)
    Gd, THd = G.diff(t), TH.diff(t)
    ns = dict(zip(PARAM_NAMES, p))
    ns.update(gamma=G, theta=TH, gamma_dot=Gd, theta_dot=THd,
              sin=smp.sin, cos=smp.cos, sqrt=smp.sqrt)
    L = parse_expr(LAGRANGIAN, local_dict=ns,
                   transformations=standard_transformations + (convert_xor,))
    EL = [smp.diff(smp.diff(L, qd), t) - smp.diff(L, q) for q, qd in ((G, Gd), (TH, THd))]
    Gdd, THdd = G.diff(t, 2), TH.diff(t, 2)
    sol = smp.solve(EL, [Gdd, THdd], dict=True, simplify=False, rational=False)
    if len(sol) != 1:
        raise RuntimeError(f"sympy.solve gave {len(sol)} solutions")
    # derivatives -> plain symbols (second derivatives first, then first, then the functions)
    g, gd, th, thd = smp.symbols("g gd th thd", real=True)
    to_sym = [(Gdd, smp.Symbol("gdd")), (THdd, smp.Symbol("thdd")), (Gd, gd), (THd, thd), (G, g), (TH, th)]
    acc = [sol[0][Gdd].subs(to_sym), sol[0][THdd].subs(to_sym)]
    args = (g, gd, th, thd) + p
    f_gdd = smp.lambdify(args, acc[0], modules=modules)
    f_thdd = smp.lambdify(args, acc[1], modules=modules)

    def rhs(t, y, *prm):
        g_, gd_, th_, thd_ = y
        return [gd_, f_gdd(g_, gd_, th_, thd_, *prm), thd_, f_thdd(g_, gd_, th_, thd_, *prm)]

    E_sym = (Gd * smp.diff(L, Gd) + THd * smp.diff(L, THd) - L).subs(to_sym)
    return rhs, (args, E_sym), sum(smp.count_ops(a) for a in acc)


def rhs_hand(t, y, k, m1, m2, r1, r2, l0, M):
    """Thesis eqs. 1.6-1.7 by hand."""
    g, gd, th, thd = y
    sd = math.sin(g - th)
    l = math.sqrt(M * M + 2.0 * M * (r2 * math.cos(th) - r1 * math.cos(g)) + r1 * r1 + r2 * r2
                  - 2.0 * r1 * r2 * math.cos(g - th))
    F = k * (1.0 - l0 / l)
    return [gd, -F * (M * math.sin(g) + r2 * sd) / (m1 * r1),
            thd, F * (M * math.sin(th) + r1 * sd) / (m2 * r2)]


def rhs_ns(f, n=20000, reps=5):
    y = [1.4, 0.3, 2.0, -0.2]
    best = []
    for _ in range(reps):
        t0 = time.perf_counter()
        for _ in range(n):
            f(0.0, y, *PARAMS)
        best.append((time.perf_counter() - t0) / n * 1e9)
    return statistics.median(best)


def section_event(t, y, *prm):
    return y[0]


section_event.direction = 1.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("T", nargs="?", type=float, default=1000.0, help="end time [s] (default 1000)")
    ap.add_argument("--repeat", type=int, default=3, help="timed solve_ivp runs (median; default 3)")
    ap.add_argument("--modules", default="math", choices=("math", "numpy"),
                    help="lambdify modules (default math; numpy is lambdify's default, the thesis's)")
    ap.add_argument("--check-states", type=int, default=1000, help="random states for the RHS check")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    if a.T <= 0 or a.repeat < 1:
        ap.error("T > 0 and --repeat >= 1")

    out("python", f"{platform.python_version()} {sys.executable}")
    out("numpy_version", np.__version__)
    out("scipy_version", scipy.__version__)
    out("sympy_version", smp.__version__)
    out("modules", a.modules)
    out("T", f"{a.T:g}")
    out("tol", f"{TOL:g}")

    t0 = time.perf_counter()
    rhs, (e_args, E_sym), ops = derive(a.modules)
    out("derive_s", f"{time.perf_counter() - t0:.3f}")
    out("rhs_ops", ops)
    energy_f = smp.lambdify(e_args, E_sym, modules="numpy")

    # sanity check: sympy's RHS against the hand-written one
    rng = np.random.default_rng(a.seed)
    worst = 0.0
    for _ in range(a.check_states):
        y = [rng.uniform(-np.pi, np.pi), rng.uniform(-3, 3), rng.uniform(-np.pi, np.pi), rng.uniform(-3, 3)]
        fs, fh = np.array(rhs(0.0, y, *PARAMS), float), np.array(rhs_hand(0.0, y, *PARAMS))
        worst = max(worst, float(np.max(np.abs(fs - fh)) / np.max(np.abs(fh))))
    out("rhs_check.states", a.check_states)
    out("rhs_check.max_rel_diff", f"{worst:.3e}")
    out("rhs_ns", f"{rhs_ns(rhs):.0f}")
    out("rhs_hand_ns", f"{rhs_ns(rhs_hand):.0f}")

    walls = []
    for _ in range(a.repeat):
        sol = None  # free the previous run's step array first
        t1 = time.perf_counter()
        sol = solve_ivp(rhs, (0.0, a.T), Y0, method="DOP853", args=PARAMS, rtol=TOL, atol=TOL,
                        events=section_event)
        walls.append(time.perf_counter() - t1)
        if not sol.success:
            sys.stderr.write(f"bench_sympy.py: solve_ivp failed: {sol.message}\n")
            sys.exit(1)
    out("repeat", a.repeat)
    out("integrate_s", f"{statistics.median(walls):.3f}")
    out("integrate_s.min", f"{min(walls):.3f}")
    out("integrate_s.max", f"{max(walls):.3f}")
    out("integrate_s.runs", ",".join(f"{w:.3f}" for w in walls))
    out("nfev", sol.nfev)
    out("steps", len(sol.t) - 1)
    te, ye = sol.t_events[0], sol.y_events[0]
    out("crossings", len(te))
    for i in range(min(N_SHOW, len(te))):
        out(f"crossing_{i + 1}.t", f"{te[i]:.16g}")
        out(f"crossing_{i + 1}.theta", f"{ye[i][2]:.16g}")
        out(f"crossing_{i + 1}.theta_dot", f"{ye[i][3]:.16g}")
    E = energy_f(*sol.y, *PARAMS)
    E0 = float(E[0])
    out("energy.E0", f"{E0:.16g}")
    out("energy.max_rel_error", f"{float(np.max(np.abs(E - E0))) / abs(E0):.3e}")


if __name__ == "__main__":
    main()
