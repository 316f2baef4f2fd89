#!/usr/bin/env python3
"""test_scene_kepler.py CHAOSLAB SCENES_DIR - data/scenes/kepler.ini (system = lagrangian in polar coordinates)
against the closed-form Kepler ellipse (mu = 1, a = 1, e = 0.5, started at periapsis):

- At t = k T, T = 2 pi a^(3/2) / sqrt(mu), k = 1 .. 10 (exact output times), the state is back at its
  start: r = a (1 - e), r_dot = 0, phi = 2 pi k, phi_dot = sqrt(mu a (1 - e^2)) / (a (1 - e))^2.
- At t = k T + T/2 it is at apoapsis: r = a (1 + e), r_dot = 0, phi = (2k + 1) pi.
- E = (r_dot^2 + r^2 phi_dot^2)/2 - mu/r = -mu/(2a) and r^2 phi_dot = sqrt(mu a (1 - e^2)), computed here
  from the states, stay at their exact values at every output.
Tolerance: each of the N accepted steps commits a local error of at most rtol * (1 + |y_i|) in component i
(error control with atol = rtol), and the errors add at worst linearly: N rtol W with W = 1 + max |y|
(phi reaches 20 pi). An error in E changes the period by 3/2 of it relatively, so it shifts phi by up to
3 pi per period still to run: the deviation at t = k T (or k T + T/2) is bounded by N rtol W (1 + 3 pi k),
and E, r^2 phi_dot (conserved by the flow: no drift) by N rtol S with S = 2 sqrt 3 * 2 the largest terms.
The run's errors are about six decades below these worst cases (bounds that hold for any error pattern).
Prints PASS/FAIL lines; exit status 1 on any failure.
"""
import math

from scene_check import Scenes, check, done, np, table

MU, A, ECC = 1.0, 1.0, 0.5


def main():
    T = 2 * math.pi * A ** 1.5 / math.sqrt(MU)
    h = math.sqrt(MU * A * (1 - ECC ** 2))
    rp, ra = A * (1 - ECC), A * (1 + ECC)
    with Scenes() as sc:
        f = sc.run("kepler.ini")
        if not f:
            done()
        d = table(f, "trajectory")
        t = d["t"]
        rtol, N = float(f.attrs["rtol"]), int(f.attrs["steps"])
        check(float(f.attrs["atol"]) == rtol, "atol = rtol = %g (the bound below assumes it)" % rtol)
        Y = np.column_stack([d["r"], d["r_dot"], d["phi"], d["phi_dot"]])
        W = 1 + np.max(np.abs(Y))
        worst = 0.0
        for k in range(1, 11):
            for half in (0, 1):
                tk = k * T - half * T / 2
                i = int(np.argmin(np.abs(t - tk)))
                if not check(abs(t[i] - tk) <= 1e-13 * tk, "an output at t = %g T (%.15g s): %.15g s" % (
                        k - 0.5 * half, tk, t[i])):
                    continue
                want = [ra, 0.0, (2 * k - 1) * math.pi, h / ra ** 2] if half else [rp, 0.0, 2 * math.pi * k, h / rp ** 2]
                kk = k - 0.5 * half
                bound = N * rtol * W * (1 + 3 * math.pi * kk)
                dev = np.abs(Y[i] - want)
                worst = max(worst, np.max(dev) / bound)
                check(np.max(dev) < bound, "t = %4.1f T (%s): |r - %g| = %.1e, |r_dot| = %.1e, |phi - %g pi| = %.1e, "
                      "|phi_dot - %.6f| = %.1e (< N rtol W (1 + 3 pi k) = %d * %g * %.1f * %.1f = %.1e)" % (
                          kk, "apoapsis" if half else "periapsis, the start", want[0], dev[0], dev[1],
                          want[2] / math.pi, dev[2], want[3], dev[3], N, rtol, W, 1 + 3 * math.pi * kk, bound))
        print("largest deviation / bound: %.1e" % worst)
        S = 2 * h / rp
        E = 0.5 * (d["r_dot"] ** 2 + d["r"] ** 2 * d["phi_dot"] ** 2) - MU / d["r"]
        dE = np.max(np.abs(E + MU / (2 * A)))
        check(dE < N * rtol * S, "E = -mu/(2a) = %g at all %d outputs: max |E - E_exact| = %.1e (< N rtol S = %.1e)" % (
            -MU / (2 * A), len(E), dE, N * rtol * S))
        dh = np.max(np.abs(d["r"] ** 2 * d["phi_dot"] - h))
        check(dh < N * rtol * S, "r^2 phi_dot = sqrt(mu a (1 - e^2)) = %.6f at all outputs: max |diff| = %.1e "
              "(< N rtol S = %.1e)" % (h, dh, N * rtol * S))
        dev = np.max(np.abs(f["trajectory"][:, list(f["trajectory"].attrs["columns"]).index("energy")] - E))
        check(dev < 1e-14, "the energy column (chaoslab's E, derived from L) = E here: max |diff| = %.1e (< 1e-14)" % dev)
    done()


main()
