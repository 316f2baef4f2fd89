#!/usr/bin/env python3
"""test_lyapunov_sum.py CHAOSLAB SCENES_DIR - the summary's line of the sum of the Lyapunov exponents against the
trace of the Jacobian (`sum = S 1/s against the trace of J, HOW: TR 1/s; difference D`). By Liouville's formula
the sum of all exponents is (1/T) int tr J dt along the orbit; the trace is computed here by hand:

1. Constant traces, exact: the Lorenz system (data/scenes/lorenz.ini, 200 s), tr J = -(sigma + 1 + beta); the
   damped spring pendulum, tr J = -(c1/(m1 r1^2) + c2/(m2 r2^2)) (c1 = 0.1, c2 = 0.05, m2 = 2.385, r2 = 0.8); the
   undamped spring pendulum (Hamiltonian), tr J = 0. The line says "constant", its TR is the hand value to the
   digits printed (half a unit of the last one), and S - TR is D.
2. A varying trace: the Van der Pol oscillator x'' = mu (1 - x^2) x' - x (mu = 2, 200 s, tau = 0.1), tr J =
   mu (1 - x^2). Its mean along the orbit from the run's own trajectory (20001 exact outputs, Simpson's rule,
   error ~ h^4 max|f''''| T ~ 1e-8) must equal TR within 3 times the printed trapezoid error (the Richardson
   estimate of the error of TR, sampled every tau) plus 1e-7.
3. Digits: S and TR carry the digits that resolve D: printed to the leading digit of the combined error
   max(D, trapezoid error, 1e-15 max|lambda|), so that |S - TR| computed from the printed strings equals D
   to 2 units of the last digit (with 4 digits, as before, the Lorenz sum showed -1.367e+01 and no difference).
Prints PASS/FAIL lines; exit status 1 on any failure.
"""
import math
import re

from scene_check import Scenes, check, done, table

LINE = re.compile(r"sum = (\S+) 1/s against the trace of J, (constant|its mean along the orbit, \+- (\S+) \(trapezoid "
                  r"over tau\)): (\S+) 1/s; difference (\S+)")

VDP = """system = ode
[equations]
x = v
v = mu*(1 - x^2)*v - x
[parameters]
mu = 2
[initial]
x = 0.5
v = 0
[time]
end = 200
samples = 20001
[lyapunov]
exponents = 2
tau = 0.1
[output]
trajectory = on
"""


def ulp_last(s):
    """One unit of the last printed digit of the number s ("%+.*e" or "0")."""
    if s == "0":
        return 0.0
    m, x = s.lower().split("e")
    decimals = len(m.split(".")[1]) if "." in m else 0
    return 10.0 ** (int(x) - decimals)


def summary_line(sc, scene, *args):
    """The run's summary (not --quiet) and its sum line's groups, or None (a FAIL line)."""
    import os
    import subprocess
    out = os.path.join(sc.w, "sum%d.h5" % len(sc.files))
    p = subprocess.run([sc.cl, "run", scene, "-o", out] + list(args), capture_output=True, text=True, cwd=sc.w,
                       env=sc.env)
    if not check(p.returncode == 0, "chaoslab run %s %s -> exit %d %s" % (scene, " ".join(args), p.returncode,
                                                                           p.stderr.strip()[-300:])):
        return None, out
    m = LINE.search(p.stdout)
    check(m is not None, "%s: the summary has the line `sum = S 1/s against the trace of J, ...: TR 1/s; "
          "difference D`%s" % (scene, "" if m else ": " + " | ".join(l.strip() for l in p.stdout.splitlines()
                                                                        if "sum" in l)))
    return m, out


def digits_ok(name, m):
    s, tr, d = m.group(1), m.group(4), float(m.group(5))
    u = max(ulp_last(s), ulp_last(tr))
    got = abs(float(s) - float(tr))
    check(abs(got - d) <= 2 * u and u <= max(d, 1e-300) * 10,
          "%s: the printed S and TR resolve the difference D = %s: |S - TR| = %.3g from the strings, last digit %.1g"
          % (name, m.group(5), got, u))


def main():
    with Scenes() as sc:
        import os
        cases = [("lorenz", os.path.join(sc.dir, "lorenz.ini"), ["--set", "time.end=200"], -(10 + 1 + 8 / 3)),
                 ("damped spring pendulum", os.path.join(sc.dir, "fig3_6_convergence.ini"),
                  ["--set", "time.end=300", "--set", "effects.damping=on", "--set", "effects.c1=0.1", "--set",
                   "effects.c2=0.05", "--set", "parameters.m2=2.385", "--set", "parameters.r2=0.8"],
                  -(0.1 / (2.0 * 1.0 ** 2) + 0.05 / (2.385 * 0.8 ** 2))),
                 ("spring pendulum", os.path.join(sc.dir, "fig3_6_convergence.ini"), ["--set", "time.end=300"], 0.0)]
        for name, scene, args, want in cases:
            m, _ = summary_line(sc, scene, *args)
            if not m:
                continue
            check(m.group(2) == "constant", "%s: the trace is reported constant (%s)" % (name, m.group(2)))
            tr = float(m.group(4))
            check(abs(tr - want) <= ulp_last(m.group(4)) / 2 + 1e-15 * abs(want),
                  "%s: trace of J printed %s, by hand %.17g" % (name, m.group(4), want))
            check(abs(abs(float(m.group(1)) - tr) - float(m.group(5))) <= 2 * max(ulp_last(m.group(1)), ulp_last(m.group(4))),
                  "%s: difference D = %s is S - TR" % (name, m.group(5)))
            digits_ok(name, m)
        vdp = os.path.join(sc.w, "vdp.ini")
        with open(vdp, "w") as f:
            f.write(VDP)
        m, out = summary_line(sc, vdp)
        if m:
            check(m.group(3) is not None, "van der pol: the trace is reported varying, with its trapezoid error")
            import h5py
            with h5py.File(out, "r") as f:
                d = table(f, "/trajectory")
            x, t = d["x"], d["t"]
            h = t[1] - t[0]
            g = 2.0 * (1 - x ** 2)
            simpson = h / 3 * (g[0] + g[-1] + 4 * g[1:-1:2].sum() + 2 * g[2:-1:2].sum()) / (t[-1] - t[0])
            tr, err = float(m.group(4)), float(m.group(3) or "nan")
            check(abs(tr - simpson) <= 3 * err + 1e-7, "van der pol: mean trace printed %s +- %s, by Simpson's rule on "
                  "the trajectory %.10f (bound 3 x error + 1e-7)" % (m.group(4), m.group(3), simpson))
            check(abs(float(m.group(1)) - simpson) <= 3 * err + 1e-5, "van der pol: sum %s against the mean trace %.10f"
                  % (m.group(1), simpson))
            digits_ok("van der pol", m)
    return done()


if __name__ == "__main__":
    import sys
    sys.exit(main())
