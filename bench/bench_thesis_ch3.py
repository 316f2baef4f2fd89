#!/usr/bin/env python3
"""The thesis's way of computing Figs 3.7-3.8 and 3.10 (Appendix A.2), timed: the python part of bench/bench.

Poincare section (Appendix A.2, "Abbildungen 3.8, 3.7, 3.9"): solve_ivp DOP853, rtol = atol = 1e-13,
IC [gamma, gamma_dot, theta, theta_dot] = [1.4, 0, pi, 0] (the benchmark's gamma(0); the thesis's
Fig 3.8), t_eval = np.linspace(0, 10000, 1000000); a point (theta[i], theta_dot[i]) is recorded
for every sample i with gamma[i] * gamma[i+1] < 0 and gamma_dot[i] > 0 (the sample *before* the
sign change). With --fig37-span S < 10000 only the samples of that same grid with t <= S are
computed (solve_ivp's steps do not depend on t_eval or on t_bound before the last step, so this
is exactly the first part of the thesis's run) and the wall time is scaled by 10000 / S.

Bifurcation diagram ("Abbildung 3.10"): gamma(0) in np.arange(0, np.pi, 0.01) (315 members),
solve_ivp DOP853, rtol = atol = 1e-10, t_eval = np.linspace(0, 40, 11000), the first
int(0.2 * 11000) samples dropped, a point (gamma(0), gamma_dot[i]) for every i with
theta_dot[i-1] * theta_dot[i] < 0 (the sample *after* the sign change). With --fig310-step 0.1
only the N members gamma(0) = 0, 0.1, ..., 3.1 are computed (bench/bench gives chaoslab the same
range(0, 3.14, 0.1)) and the wall time is scaled by 315 / N.

Right-hand sides: "thesis" is Appendix A.2's code verbatim (sympy derives the Euler-Lagrange
equations, lambdify turns them into numpy expressions called on Python floats); it needs sympy.
"math" is written by hand from thesis eqs. 1.6-1.7 with the math module (bench/bench_thesis.py's dSdt),
about 20 times cheaper per call: a faster Python than the thesis's. Timed: solve_ivp plus the
thesis's crossing detection (its list comprehension / loop), time.perf_counter, one run each.

Accuracy (untimed): each recorded sign change is refined with solve_ivp(events=...) from the
sample at its start over that one sample interval (math RHS, rtol = atol = --refine-tol), which
gives the crossing of the same scipy trajectory; the thesis's recorded point is compared with it,
and so is chaoslab's crossing (from --fig37-section / --fig310-bifurcation, text from chaoslab
dump). scipy's steps are counted by stepping scipy.integrate.DOP853 by hand (math RHS, no dense
output): solve_ivp does not report them.

Prints machine-readable lines "key value" (bench/bench parses them): rhs.<rhs>.ns, and per workload
fig37.* / fig310.*: <rhs>.wall_s (measured), <rhs>.wall_s_full (scaled to the whole workload),
<rhs>.nfev, <rhs>.crossings, steps, and the accuracy figures (<what>.max / <what>.median).
Usage: bench_thesis_ch3.py [--rhs thesis,math] [--fig37-span S] [--fig37-section FILE]
                           [--fig310-step STEP] [--fig310-bifurcation FILE] [--only fig37|fig310]
"""
import argparse
import math
import platform
import statistics
import sys
import time

import numpy as np
import scipy
from scipy.integrate import DOP853, solve_ivp

sys.dont_write_bytecode = True  # no scripts/__pycache__ from the import below
from bench_thesis import ARGS, dSdt as dSdt_math, energy, out, rhs_ns  # noqa: E402

# ---- the thesis's workloads (Appendix A.2) ------------------------------------------------------
F37_GAMMA0, F37_T_STOP, F37_SAMPLES, F37_TOL = 1.4, 10000.0, 1000000, 1e-13
F310_T_END, F310_SAMPLES, F310_TOL, F310_CUT = 40.0, 11000, 1e-10, 0.2
F310_GAMMAS = np.arange(0, np.pi, 0.01)  # 315 values 0, 0.01, ..., 3.14


def thesis_rhs():
    """Appendix A.2's base code, verbatim apart from layout: returns its dSdt (7 parameters,
    the signature the Fig 3.10 code calls it with) and the time sympy took."""
    import sympy as smp
    t0 = time.perf_counter()
    t, r1, r2, m1, m2, k, M0, l0 = smp.symbols('t r_1 r_2 m_1 m_2 k M_0 l_0')
    the1, the2 = smp.symbols(r'\theta_1 \theta_2', cls=smp.Function)
    the1 = the1(t)
    the2 = the2(t)
    the1_d = smp.diff(the1, t)
    the2_d = smp.diff(the2, t)
    x1 = -smp.sin(the1) * r1
    y1 = smp.cos(the1) * r1
    x2 = -smp.sin(the2) * r2
    y2 = smp.cos(the2) * r2 + M0
    T = smp.Rational(1, 2) * m1 * (smp.diff(x1, t) ** 2 + smp.diff(y1, t) ** 2) \
        + smp.Rational(1, 2) * m2 * (smp.diff(x2, t) ** 2 + smp.diff(y2, t) ** 2)
    V = smp.Rational(1, 2) * k * (smp.sqrt((smp.sin(the1) * r1 - smp.sin(the2) * r2) ** 2
                                           + (smp.cos(the2) * r2 + M0 - smp.cos(the1) * r1) ** 2) - l0) ** 2
    L = T - V
    LE1 = smp.diff(L, the1) - smp.diff(smp.diff(L, the1_d), t).simplify()
    LE2 = smp.diff(L, the2) - smp.diff(smp.diff(L, the2_d), t).simplify()
    sols = smp.solve([LE1, LE2], (smp.diff(the1_d, t), smp.diff(the2_d, t)),
                     simplify=False, rational=False)
    dz1dt_f = smp.lambdify((t, k, l0, m1, m2, r1, r2, M0, the1, the2, the1_d, the2_d),
                           sols[smp.Derivative(the1, (t, 2))])
    dz2dt_f = smp.lambdify((t, k, l0, m1, m2, r1, r2, M0, the1, the2, the1_d, the2_d),
                           sols[smp.Derivative(the2, (t, 2))])
    dthe1dt_f = smp.lambdify(the1_d, the1_d)
    dthe2dt_f = smp.lambdify(the2_d, the2_d)

    def dSdt(t, S, k, l0, m1, m2, r1, r2, M0):
        the1, z1, the2, z2 = S
        dthe1_dt = dthe1dt_f(z1)
        dz1_dt = dz1dt_f(t, k, l0, m1, m2, r1, r2, M0, the1, the2, z1, z2)
        dthe2_dt = dthe2dt_f(z2)
        dz2_dt = dz2dt_f(t, k, l0, m1, m2, r1, r2, M0, the1, the2, z1, z2)
        return [dthe1_dt, dz1_dt, dthe2_dt, dz2_dt]

    return dSdt, time.perf_counter() - t0



def g(x):
    return f"{x:.3e}"



def load_thesis_rhs():
    """The thesis's sympy-lambdified RHS (Appendix A.2), or None without sympy; prints the versions."""
    try:
        import sympy
    except ImportError:
        out("sympy_version", "none")
        return None
    out("sympy_version", sympy.__version__)
    f, setup = thesis_rhs()
    out("sympy_setup_s", f"{setup:.2f}")
    return f


def count_steps(y0, t_end, tol):
    """scipy's DOP853 stepped by hand (math RHS, no dense output): steps (solve_ivp does not report
    them), nfev, and max |E - E0| / |E0| over the step ends (free of interpolation error)."""
    s = DOP853(lambda t, y: dSdt_math(t, y, *ARGS), 0.0, np.array(y0, float), t_end, rtol=tol, atol=tol)
    steps = 0
    ys = [s.y.copy()]
    while s.status == "running":
        s.step()
        steps += 1
        ys.append(s.y.copy())
    if s.status != "finished":
        sys.exit(f"bench_thesis_ch3.py: DOP853 stepping failed at t = {s.t}")
    E = energy(np.array(ys).T)
    dE = float(np.max(np.abs(E - E[0])) / abs(E[0])) if E[0] != 0 else float(np.max(np.abs(E - E[0])))
    return steps, s.nfev, dE


def refine(y_start, t0, t1, index, direction, tol):
    """Crossing of state component `index` through 0 between samples t0 and t1 (scipy events)."""
    ev = lambda t, y, *a: y[index]  # noqa: E731
    ev.direction = direction
    r = solve_ivp(dSdt_math, (t0, t1), y_start, method="DOP853", args=ARGS, rtol=tol, atol=tol,
                  events=ev)
    if not r.success or len(r.t_events[0]) == 0:
        return None
    return r.t_events[0][0], r.y_events[0][0]


def stats(prefix, a):
    """max and median of |a|, ignoring NaN (crossings that could not be refined or matched)."""
    a = np.abs(np.asarray(a, float))
    a = a[~np.isnan(a)]
    out(prefix + ".max", g(a.max()) if a.size else "nan")
    out(prefix + ".median", g(np.median(a)) if a.size else "nan")


def load(path, cols):
    d = np.loadtxt(path, comments="#", ndmin=2)
    if d.size == 0:
        return np.zeros((0, cols))
    return d


# ---- Fig 3.7 -------------------------------------------------------------------------------------
def fig37(a, rhss):
    t_full = np.linspace(0, F37_T_STOP, F37_SAMPLES)
    t = t_full[t_full <= a.fig37_span] if a.fig37_span < F37_T_STOP else t_full
    t_stop = float(t[-1])
    scale = F37_T_STOP / t_stop
    y0 = [F37_GAMMA0, 0, np.pi, 0]
    out("fig37.span", f"{t_stop:.2f}")
    out("fig37.samples", len(t))
    out("fig37.scale", f"{scale:.6f}")
    sol = None
    for name, f in rhss.items():
        t0 = time.perf_counter()
        s = solve_ivp(f, (0, t_stop), y0=y0, t_eval=t, method='DOP853', args=ARGS,
                      rtol=F37_TOL, atol=F37_TOL)
        t1 = time.perf_counter()
        the1, z1, the2, z2 = s.y
        poincare_points = np.array([[the2[i], z2[i]] for i in range(len(t) - 1)
                                    if the1[i] * the1[i + 1] < 0 and z1[i] > 0])
        t2 = time.perf_counter()
        if not s.success:
            sys.exit(f"bench_thesis_ch3.py: fig37 solve_ivp ({name}) failed: {s.message}")
        out(f"fig37.{name}.solve_s", f"{t1 - t0:.3f}")
        out(f"fig37.{name}.detect_s", f"{t2 - t1:.3f}")
        out(f"fig37.{name}.wall_s", f"{t2 - t0:.3f}")
        out(f"fig37.{name}.wall_s_full", f"{(t2 - t0) * scale:.1f}")
        out(f"fig37.{name}.nfev", s.nfev)
        out(f"fig37.{name}.nfev_full", round(s.nfev * scale))
        out(f"fig37.{name}.crossings", len(poincare_points))
        out(f"fig37.{name}.crossings_full", round(len(poincare_points) * scale))
        if sol is None:
            sol, which = s, name
    out("fig37.accuracy_rhs", which)
    steps, nfev, dE = count_steps(y0, t_stop, F37_TOL)
    out("fig37.steps", steps)
    out("fig37.step_energy_error", g(dE))
    out("fig37.steps_nfev", nfev)
    out("fig37.steps_full", round(steps * scale))
    E = energy(sol.y)
    out("fig37.max_energy_error", g(np.max(np.abs(E - E[0]) / abs(E[0]))))

    the1, z1, the2, z2 = sol.y
    idx = np.nonzero((the1[:-1] * the1[1:] < 0) & (z1[:-1] > 0))[0]
    out("fig37.gamma_at_point.max", g(np.max(np.abs(the1[idx]))))
    out("fig37.gamma_at_point.median", g(np.median(np.abs(the1[idx]))))
    # gamma[i] > 0 > gamma[i+1] with gamma_dot[i] > 0: the orbit turned within the interval, a
    # downward crossing recorded as an upward one (a grazing pass of gamma = 0).
    out("fig37.thesis_down", int(np.sum(the1[idx] > 0)))
    ref = []
    for i in idx:
        r = refine(sol.y[:, i], t[i], t[i + 1], 0, 0, a.refine_tol)
        ref.append((np.nan,) * 5 if r is None else (r[0], *r[1]))
    ref = np.array(ref)
    out("fig37.refine_failed", int(np.isnan(ref[:, 0]).sum()))
    out("fig37.refined_residual.max", g(np.nanmax(np.abs(ref[:, 1]))) if len(ref) else "nan")
    stats("fig37.thesis_vs_refined.theta", the2[idx] - ref[:, 3])
    stats("fig37.thesis_vs_refined.theta_dot", z2[idx] - ref[:, 4])
    if a.fig37_section:
        c = load(a.fig37_section, 6)
        c = c[c[:, 0] <= t_stop]
        out("fig37.cl.crossings", len(c))
        # chaoslab's crossing belonging to a thesis point: the one in (t[i], t[i+1]].
        k = np.searchsorted(c[:, 0], t[idx], side="right")
        ok = (k < len(c))
        ok[ok] = c[k[ok], 0] <= t[idx + 1][ok]
        out("fig37.matched", int(ok.sum()))
        out("fig37.unmatched_thesis", int((~ok).sum()))
        out("fig37.unmatched_cl", int(len(c) - len(np.unique(k[ok]))))
        # Why the thesis's rule has no point for them: the sign change is there but gamma_dot at the
        # sample before is < 0 (the orbit turned), or there is none (down and up within one interval).
        miss = np.setdiff1d(np.arange(len(c)), k[ok])
        kk = np.searchsorted(t, c[miss, 0], side="left")  # t[kk-1] < t_c <= t[kk]
        sc = the1[kk - 1] * the1[kk] < 0
        out("fig37.missed_gamma_dot_test", int(sc.sum()))
        out("fig37.missed_no_sign_change", int((~sc).sum()))
        m, km = idx[ok], k[ok]
        stats("fig37.thesis_vs_cl.theta", the2[m] - c[km, 3])
        stats("fig37.thesis_vs_cl.theta_dot", z2[m] - c[km, 4])
        r = ref[ok]
        stats("fig37.cl_vs_refined.t", c[km, 0] - r[:, 0])
        stats("fig37.cl_vs_refined.theta", c[km, 3] - r[:, 3])
        stats("fig37.cl_vs_refined.theta_dot", c[km, 4] - r[:, 4])
        stats("fig37.cl_vs_refined.gamma_dot", c[km, 2] - r[:, 2])


# ---- Fig 3.10 ------------------------------------------------------------------------------------
def subset(step):
    """gamma(0) = i * step for i = 0, 1, ... up to 3.14, as chaoslab's range(0, 3.14, step) makes
    them (start + i * step; the stop is included when on the grid to 1e-9 step). step = 0.01 gives
    the thesis's np.arange(0, np.pi, 0.01) exactly."""
    n = int(math.floor(3.14 / step + 1e-9)) + 1
    return [i * step for i in range(n)]


def fig310(a, rhss):
    members = subset(a.fig310_step)
    if a.fig310_step == 0.01 and members != list(F310_GAMMAS):
        sys.exit("bench_thesis_ch3.py: range(0, 3.14, 0.01) differs from np.arange(0, np.pi, 0.01)")
    scale = len(F310_GAMMAS) / len(members)
    out("fig310.members", len(members))
    out("fig310.step", a.fig310_step)
    out("fig310.scale", f"{scale:.6f}")
    t = np.linspace(0, F310_T_END, F310_SAMPLES, dtype=np.float64)
    kept = {}
    for name, f in rhss.items():
        walls, nfev, nbif = [], 0, 0
        for j, the10 in enumerate(members):
            bifurkation = []
            t0 = time.perf_counter()
            initial_conditions = [the10, 0, np.pi, 0]
            ans = solve_ivp(f, (0, t.max()), y0=initial_conditions, t_eval=t, method='DOP853',
                            args=ARGS, rtol=F310_TOL, atol=F310_TOL)
            the1 = ans.y[0]
            the1_d = ans.y[1]
            the2 = ans.y[2]
            the2_d = ans.y[3]
            cutoff = int(F310_CUT * len(the2_d))
            the1 = the1[cutoff:]
            the1_d = the1_d[cutoff:]
            the2 = the2[cutoff:]
            the2_d = the2_d[cutoff:]
            for i in range(1, len(the2_d)):
                if the2_d[i - 1] * the2_d[i] < 0:
                    bifurkation.append((the10, the1_d[i]))
            walls.append(time.perf_counter() - t0)
            if not ans.success:
                sys.exit(f"bench_thesis_ch3.py: fig310 solve_ivp ({name}) failed: {ans.message}")
            nfev += ans.nfev
            nbif += len(bifurkation)
            if name == next(iter(rhss)):
                kept[j] = ans.y
        out(f"fig310.{name}.wall_s", f"{sum(walls):.3f}")
        out(f"fig310.{name}.wall_s_member_max", f"{max(walls):.3f}")
        out(f"fig310.{name}.wall_s_full", f"{sum(walls) * scale:.1f}")
        out(f"fig310.{name}.nfev", nfev)
        out(f"fig310.{name}.nfev_full", round(nfev * scale))
        out(f"fig310.{name}.crossings", nbif)
        out(f"fig310.{name}.crossings_full", round(nbif * scale))
    out("fig310.accuracy_rhs", next(iter(rhss)))
    steps = 0
    for the10 in members:
        steps += count_steps([the10, 0, np.pi, 0], F310_T_END, F310_TOL)[0]
    out("fig310.steps", steps)
    out("fig310.steps_full", round(steps * scale))

    cl = None
    if a.fig310_bifurcation:
        cl = load(a.fig310_bifurcation, 5)
    resid, err_th, err_cl, differ, equal, n_cl, bad, agree = [], [], [], 0, 0, 0, 0, 0
    cut = int(F310_CUT * F310_SAMPLES)
    for j, the10 in enumerate(members):
        y = kept[j]
        thd = y[3]
        i = np.arange(cut + 1, F310_SAMPLES)
        i = i[thd[i - 1] * thd[i] < 0]
        resid.extend(np.abs(thd[i]))
        ref = []
        for ii in i:
            r = refine(y[:, ii - 1], t[ii - 1], t[ii], 3, 0, a.refine_tol)
            if r is None:
                bad += 1
                ref.append((np.nan,) * 5)
            else:
                ref.append((r[0], *r[1]))
        ref = np.array(ref).reshape(-1, 5)
        err_th.extend(np.abs(y[1, i] - ref[:, 2]))
        if cl is not None:
            rows = cl[np.abs(cl[:, 0] - the10) < 1e-9]
            n_cl += len(rows)
            if len(rows) == len(i):
                equal += 1
                if len(i):
                    err_cl.append(np.nanmax(np.abs(rows[:, 2] - ref[:, 2])))
                    agree += int(err_cl[-1] < 1e-6)
            else:
                differ += 1
    out("fig310.refine_failed", bad)
    stats("fig310.theta_dot_at_point", resid)
    stats("fig310.thesis_vs_refined.gamma_dot", err_th)
    if cl is not None:
        out("fig310.cl.crossings", n_cl)
        out("fig310.cl.members_equal_count", equal)
        out("fig310.cl.members_other_count", differ)
        out("fig310.cl.members_agree_1e-6", agree)
        # per member (equal counts): max |gamma_dot chaoslab - refined scipy|, in order
        stats("fig310.cl_vs_refined.gamma_dot_member_max", err_cl)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rhs", default="thesis,math",
                    help="comma-separated right-hand sides to time: thesis (needs sympy), math")
    ap.add_argument("--only", choices=("fig37", "fig310"))
    ap.add_argument("--fig37-span", type=float, default=F37_T_STOP,
                    help="integrate the Fig 3.7 workload over [0, S] of the thesis's grid")
    ap.add_argument("--fig37-section", metavar="FILE", help="chaoslab dump of /section (gamma(0) = 1.4)")
    ap.add_argument("--fig310-step", type=float, default=0.01,
                    help="compute the members gamma(0) = range(0, 3.14, STEP) (0.01: all 315)")
    ap.add_argument("--fig310-bifurcation", metavar="FILE",
                    help="chaoslab dump of /bifurcation with record = all, for the same members")
    ap.add_argument("--refine-tol", type=float, default=1e-13)
    a = ap.parse_args()

    out("python", platform.python_version())
    out("numpy_version", np.__version__)
    out("scipy_version", scipy.__version__)
    rhss = {}
    for name in a.rhs.split(","):
        if name == "thesis":
            f = load_thesis_rhs()
            if f is None:
                continue
            d = np.array(f(0.0, [1.4, 0.3, 2.0, -0.2], *ARGS), float) - dSdt_math(0.0, [1.4, 0.3, 2.0, -0.2], *ARGS)
            out("rhs.thesis_vs_math", g(np.max(np.abs(d))))
            rhss["thesis"] = f
        elif name == "math":
            rhss["math"] = dSdt_math
        else:
            sys.exit(f"bench_thesis_ch3.py: unknown --rhs {name}")
    if not rhss:
        sys.exit("bench_thesis_ch3.py: no right-hand side to time")
    out("rhs_list", ",".join(rhss))
    for name, f in rhss.items():
        out(f"rhs.{name}.ns", f"{rhs_ns(f):.0f}")
    if a.only != "fig310":
        fig37(a, rhss)
    if a.only != "fig37":
        fig310(a, rhss)


if __name__ == "__main__":
    main()
