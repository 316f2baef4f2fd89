#!/usr/bin/env python3
"""test_scene_double_pendulum.py CHAOSLAB SCENES_DIR - data/scenes/double_pendulum.ini (system = lagrangian,
two point masses and V) against truths derived here, not by chaoslab:

1. Energy. E = T + V of the double pendulum written out by hand,
       T = (m1 + m2) l1^2 w1^2 / 2 + m2 l2^2 w2^2 / 2 + m2 l1 l2 w1 w2 cos(theta1 - theta2),
       V = -(m1 + m2) g l1 cos(theta1) - m2 g l2 cos(theta2),
   evaluated on every output state, equals the energy column (chaoslab's E, derived by GiNaC from the
   masses) to round-off, and stays at E0 within rtol * steps * S / |E0|: each accepted step commits a
   local error of at most about rtol relative to the state (error control with rtol = atol and states
   of order 1), the errors of N steps add at worst linearly, and a relative state error moves E by at
   most the energy scale S = g (m1 l1 + m2 (l1 + l2)) (the size of V's terms; T is below it at this E0),
   so |E - E0| <= N rtol S. The run's error is six decades below this worst case.
2. Normal modes. Linearised about the hanging state, M0 q'' = -K q with
       M0 = [[(m1 + m2) l1^2, m2 l1 l2], [m2 l1 l2, m2 l2^2]],  K = diag((m1 + m2) g l1, m2 g l2),
   so omega^2 are the eigenvalues of M0^-1 K (for m1 = m2, l1 = l2 = l: (g/l)(2 -+ sqrt 2)). A pure mode,
   q(0) = A v at rest with the eigenvector v scaled to max |q_i| = A = 1e-3 rad, oscillates with the
   period 2 pi / omega (1 + c A^2 + O(A^4)). The measured period, the mean spacing of the upward zero
   crossings of theta1 (section theta1 = 0, root-found to the tolerance), must agree to 2 A^2 = 2e-6
   (c = 1/16 for a simple pendulum; 0.04 and 0.93 for the two modes here), and the extrapolation
   (4 T(A/2) - T(A)) / 3, which cancels the c A^2 term, to 1e-9 (what is left: c' A^4 ~ 1e-12, and
   the crossing times' global error, ~ steps * rtol ~ 1e-8 s over 40 s, 3e-10 relative). Both modes as
   one sweep, for the scene's parameters (equal masses and rods: the closed form) and for unequal ones
   (the eigenvalues of M0^-1 K).
Prints PASS/FAIL lines; exit status 1 on any failure.
"""
import math

from scene_check import Scenes, check, done, np, table

SCENE = "double_pendulum.ini"


def energy(d, m1, m2, l1, l2, g):
    """E = T + V of the double pendulum, by hand, at the rows of the trajectory d."""
    t1, w1, t2, w2 = d["theta1"], d["theta1_dot"], d["theta2"], d["theta2_dot"]
    T = 0.5 * (m1 + m2) * l1 ** 2 * w1 ** 2 + 0.5 * m2 * l2 ** 2 * w2 ** 2 + m2 * l1 * l2 * w1 * w2 * np.cos(t1 - t2)
    V = -(m1 + m2) * g * l1 * np.cos(t1) - m2 * g * l2 * np.cos(t2)
    return T + V


def modes(m1, m2, l1, l2, g):
    """(omega, shape theta2/theta1) of the two normal modes, slow first, from M0^-1 K."""
    M0 = np.array([[(m1 + m2) * l1 ** 2, m2 * l1 * l2], [m2 * l1 * l2, m2 * l2 ** 2]])
    K = np.diag([(m1 + m2) * g * l1, m2 * g * l2])
    w2, v = np.linalg.eig(np.linalg.solve(M0, K))
    order = np.argsort(w2)
    return [(math.sqrt(w2[i]), v[1, i] / v[0, i]) for i in order]


def main():
    with Scenes() as sc:
        # ---- 1. energy, on the scene as shipped (chaotic: theta1 = 2, theta2 = 1) ----
        P = dict(m1=1.0, m2=1.0, l1=1.0, l2=1.0, g=9.81)
        f = sc.run(SCENE)
        if f:
            d = table(f, "trajectory")
            E = energy(d, **P)
            E0 = E[0]
            S = P["g"] * (P["m1"] * P["l1"] + P["m2"] * (P["l1"] + P["l2"]))
            dev = np.max(np.abs(d["energy"] - E)) / S
            check(dev < 1e-13, "E of the derived equations = T + V by hand on all %d outputs: max |diff| / S = %.1e "
                  "(< 1e-13, round-off of terms of size S = %.4g J)" % (len(E), dev, S))
            rtol, steps = float(f.attrs["rtol"]), int(f.attrs["steps"])
            bound = rtol * steps * S / abs(E0)
            err = np.max(np.abs(E - E0)) / abs(E0)
            check(err < bound, "max |E - E0|/|E0| = %.2e over t = 0 .. %g s (< rtol * steps * S/|E0| = %g * %d * %.2f = "
                  "%.1e)" % (err, d["t"][-1], rtol, steps, S / abs(E0), bound))
            check(abs(E0 - (-2 * 9.81 * math.cos(2) - 9.81 * math.cos(1))) < 1e-12,
                  "E0 = %.12f J = -2 g cos 2 - g cos 1 (at rest)" % E0)

        # ---- 2. normal modes, both as a sweep over theta2(0) ----
        A = 1e-3
        l = 1.0
        closed = [math.sqrt(9.81 / l * (2 - math.sqrt(2))), math.sqrt(9.81 / l * (2 + math.sqrt(2)))]
        for label, Q in (("m1 = m2, l1 = l2 (the scene's)", P),
                         ("m1 = 1.3, m2 = 0.7, l1 = 1.1, l2 = 0.6 kg, m", dict(m1=1.3, m2=0.7, l1=1.1, l2=0.6, g=9.81))):
            md = modes(**Q)
            if Q is P:
                for (w, _), wc in zip(md, closed):
                    check(abs(w - wc) < 1e-12 * wc, "eig(M0^-1 K) gives the closed form (g/l)(2 -+ sqrt 2): omega = %.12f "
                          "vs %.12f rad/s" % (w, wc))
            # one theta1(0) for both members (one swept key), max |q_i(0)| = amp
            t1 = A / max([1.0] + [abs(r) for _, r in md])
            amp = max([t1] + [abs(t1 * r) for _, r in md])
            periods = []
            for scale in (1.0, 0.5):
                th2 = [scale * t1 * r for _, r in md]
                args = ["--set", "initial.theta1=%.17g" % (scale * t1), "--set", "initial.theta2=[%.17g, %.17g]" % tuple(th2),
                        "--set", "time.end=40", "--set", "section.surface=theta1 = 0", "--set", "section.direction=up"]
                for k in ("m1", "m2", "l1", "l2"):
                    args += ["--set", "parameters.%s=%.17g" % (k, Q[k])]
                f = sc.run(SCENE, *args)
                if not f:
                    break
                s = table(f, "section")
                periods.append([])
                for i, (w, r) in enumerate(md):
                    t = s["t"][s["initial.theta2"] == th2[i]]
                    if not check(len(t) >= 10, "%s, mode %d, amplitude %.1e rad: %d upward crossings of theta1 = 0" % (
                            label, i + 1, scale * amp, len(t))):
                        break
                    periods[-1].append((t[-1] - t[0]) / (len(t) - 1))
            if len(periods) != 2 or min(len(p) for p in periods) != 2:
                continue
            for i, (w, r) in enumerate(md):
                want = 2 * math.pi / w
                T, Th = periods[0][i], periods[1][i]
                rel = abs(T - want) / want
                check(rel < 2 * amp ** 2, "%s, mode %d (theta2/theta1 = %+.4f, max amplitude A = %.1e rad): period %.9f s "
                      "vs 2 pi/omega = %.9f s, |rel| = %.1e (< 2 A^2 = %.1e)" % (label, i + 1, r, amp, T, want, rel,
                                                                                2 * amp ** 2))
                ext = (4 * Th - T) / 3
                rel = abs(ext - want) / want
                check(rel < 1e-9, "%s, mode %d: (4 T(A/2) - T(A))/3 = %.12f s vs %.12f s, |rel| = %.1e (< 1e-9; "
                      "c = %.3f in T = T0 (1 + c A^2))" % (label, i + 1, ext, want, rel, (T / want - 1) / amp ** 2))
    done()


main()
