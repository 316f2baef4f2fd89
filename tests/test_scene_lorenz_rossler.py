#!/usr/bin/env python3
"""test_scene_lorenz_rossler.py CHAOSLAB SCENES_DIR - the Lyapunov spectra of data/scenes/lorenz.ini and
data/scenes/rossler.ini (system = ode) against two independent truths:

1. The sum of the exponents is the time average of the trace of the Jacobian over the counted time (the
   log of the tangent map's determinant, Liouville): for Lorenz the constant -(sigma + 1 + beta); for
   Rossler, trace J = a + (x - c), so a - c + <x>, with <x> the trapezoidal mean of x over the counted time
   from the trajectory (a shorter run, T = 10^4 s, with output.trajectory = on and outputs h = 0.05 s
   apart): the trapezoidal rule minus its leading Euler-Maclaurin term h^2/12 (x'(t1) - x'(t0)), x' = -y - z.
   Tolerance: the tangent vectors carry a relative error of at most rtol per step (added linearly over
   N steps, each of the three), so log det is off by at most 3 N rtol and the sum by 3 N rtol / T; for
   Rossler add the size of the end correction itself / T (the next term is smaller by (h omega)^2 / 10,
   omega ~ 1 rad/s).
2. lambda_1 against the published values (J. C. Sprott, Chaos and Time-Series Analysis, Oxford 2003:
   Lorenz 0.9056, Rossler 0.0714 1/s) within twice the run's error bar error_1 (the bar is a standard
   error, max'ed with the T/2 convergence term; runs from other random bases scatter within it), and
   lambda_2 = 0 (the flow direction) within twice error_2.
Prints PASS/FAIL lines; exit status 1 on any failure.
"""
from scene_check import Scenes, check, done, np, table

SPROTT = {"lorenz": 0.9056, "rossler": 0.0714}


def exponents(f):
    ly = table(f, "lyapunov")
    lam = [float(ly["lambda_%d" % i][0]) for i in (1, 2, 3)]
    err = [float(ly["error_%d" % i][0]) for i in (1, 2, 3)]
    return lam, err


def published(name, f):
    lam, err = exponents(f)
    want = SPROTT[name]
    check(abs(lam[0] - want) < 2 * err[0], "%s: lambda_1 = %.4f +- %.4f vs Sprott's %.4f 1/s: |diff| = %.4f (< 2 error_1 = "
          "%.4f)" % (name, lam[0], err[0], want, abs(lam[0] - want), 2 * err[0]))
    check(abs(lam[1]) < 2 * err[1], "%s: lambda_2 = %+.2e +- %.1e vs 0 (< 2 error_2)" % (name, lam[1], err[1]))
    return lam


def counted(f):
    """Counted time T and N steps of a run."""
    return float(f["lyapunov"].attrs["counted_time_member0"]), int(f.attrs["steps"])


def main():
    with Scenes() as sc:
        # ---- Lorenz: the scene as shipped ----
        f = sc.run("lorenz.ini")
        if f:
            lam = published("lorenz", f)
            sigma, beta = 10.0, 8.0 / 3.0
            want = -(sigma + 1 + beta)
            T, N = counted(f)
            tol = 3 * N * float(f.attrs["rtol"]) / T
            s = sum(lam)
            check(abs(s - want) < tol, "lorenz: sum of the exponents %.12f = -(sigma + 1 + beta) = %.12f: |diff| = %.1e "
                  "(< 3 N rtol / T = 3 * %d * %g / %g = %.1e)" % (s, want, abs(s - want), N, float(f.attrs["rtol"]), T, tol))

        # ---- Rossler: the scene as shipped (published lambda_1), then a shorter run with the trajectory ----
        f = sc.run("rossler.ini")
        if f:
            published("rossler", f)
        f = sc.run("rossler.ini", "--set", "time.end=10100", "--set", "time.samples=202001",
                   "--set", "output.trajectory=on")
        if f:
            a, c = 0.2, 5.7
            lam, _ = exponents(f)
            T, N = counted(f)
            d = table(f, "trajectory")
            t, x = d["t"], d["x"]
            t0 = float(f["lyapunov"].attrs["transient"])
            check(abs(t[0] - t0) < 1e-9 and abs(t[-1] - t0 - T) < 1e-9,
                  "rossler: the trajectory spans the counted time %g .. %g s (%g .. %g s)" % (t0, t0 + T, t[0], t[-1]))
            h = t[1] - t[0]
            # the trapezoidal rule with its Euler-Maclaurin end correction h^2/12 (x'(t1) - x'(t0)), x' = -y - z
            xd = -d["y"] - d["z"]
            em = h ** 2 / 12 * (xd[-1] - xd[0])
            mx = (np.trapz(x, t) - em) / (t[-1] - t[0])
            tol = 3 * N * float(f.attrs["rtol"]) / T + abs(em) / T
            want = a - c + mx
            s = sum(lam)
            check(abs(s - want) < tol, "rossler: sum of the exponents %.10f = a - c + <x> = %.10f (<x> = %.10f from %d "
                  "outputs): |diff| = %.1e (< 3 N rtol / T + |h^2/12 (x'(t1) - x'(t0))| / T = %.1e + %.1e)" % (
                      s, want, mx, len(t), abs(s - want), 3 * N * float(f.attrs["rtol"]) / T, abs(em) / T))
    done()


main()
