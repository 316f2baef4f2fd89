#!/usr/bin/env python3
"""test_scene_henon_heiles.py CHAOSLAB SCENES_DIR - data/scenes/henon_heiles.ini (system = ode with an invariant):
the Poincare sections x = 0 (up) of a regular orbit (E = 1/12) and a chaotic one (E = 1/6), against
properties computed here from the section points:

1. Energy. H = (px^2 + py^2)/2 + (x^2 + y^2)/2 + x^2 y - y^3/3, evaluated on every point, equals
   E = px(0)^2 / 2 within N rtol S / E: the N accepted steps (of both members: a bound on each) commit
   local errors of at most rtol relative (atol = rtol, states below 1), adding at worst linearly, and a
   state error moves H by at most S = max of the sum of |terms| of H over the points. Every point lies on
   x = 0 with px > 0.
2. Regular orbit on a smooth closed curve (an invariant torus cut by the plane): (a) box-counting
   dimension ~ 1: the number of occupied boxes of an n x n grid over the points' bounding box doubles when
   n doubles (slope of log count against log n over n = 8, 16, 32 below 1.25); (b) the curve is smooth and
   closed around its centre: the radius from the points' centroid, taken in the order of the angle, jumps
   between neighbours by less than 5 % of its range (a closed smooth curve: r(angle) continuous, and
   ~1500 points leave angular gaps of ~0.01 rad). The chaotic orbit fills an area: slope above 1.5 (2 for an
   area, less where the 1024 boxes of n = 32 approach the number of points).
3. lambda_1: regular below 3 ln T / T (a quasi-periodic orbit's tangent vector grows linearly, so
   lambda_1(T) ~ ln(c T) / T), chaotic above 0.05 1/s (= 20 times that bound) and above 10 error_1.
4. Chaos indicators of the same orbits (a second run with [chaos] megno, sali beside lambda_1, 10^4 s):
   regular: MEGNO <Y> = 2 + O(ln T / T) (Cincotta & Simo 2000: within 0.05 at T = 10^4), SALI stays
   above 1e-2 (two deviation vectors of a torus stay apart); chaotic: MEGNO's slope estimate
   megno_lambda agrees with lambda_1 of the same run within 3 error_1, <Y> above lambda_1 T / 4 (it
   grows like lambda_1 t / 2), SALI below 1e-8 (it falls like e^-(lambda_1 - lambda_2) t).
Prints PASS/FAIL lines; exit status 1 on any failure.
"""
import math

from scene_check import Scenes, check, done, np, table


def boxdim(y, py):
    """Slope of log(occupied boxes) against log n, n = 8, 16, 32, and the counts."""
    counts = []
    for n in (8, 16, 32):
        iy = np.minimum((n * (y - y.min()) / (y.max() - y.min())).astype(int), n - 1)
        ip = np.minimum((n * (py - py.min()) / (py.max() - py.min())).astype(int), n - 1)
        counts.append(len(set(zip(iy.tolist(), ip.tolist()))))
    return np.polyfit(np.log([8, 16, 32]), np.log(counts), 1)[0], counts


def radius_jump(y, py):
    """Largest jump of the radius from the centroid between angle neighbours, over the radius's range."""
    cy, cp = y.mean(), py.mean()
    o = np.argsort(np.arctan2(py - cp, y - cy))
    r = np.hypot(y - cy, py - cp)[o]
    return np.max(np.abs(np.diff(np.r_[r, r[0]]))) / (r.max() - r.min())


def main():
    with Scenes() as sc:
        f = sc.run("henon_heiles.ini")
        if not f:
            done()
        s = table(f, "section")
        ly = table(f, "lyapunov")
        rtol, N = float(f.attrs["rtol"]), int(f.attrs["steps"])
        T = float(f["lyapunov"].attrs["counted_time_member0"])
        lam_bound = 3 * math.log(T) / T
        for px0, what in ((math.sqrt(2 / 12), "regular, E = 1/12"), (math.sqrt(2 / 6), "chaotic, E = 1/6")):
            m = np.abs(s["initial.px"] - px0) < 1e-15
            x, y, px, py = s["x"][m], s["y"][m], s["px"][m], s["py"][m]
            E = px0 ** 2 / 2
            if not check(len(y) > 1000, "%s: %d section points" % (what, len(y))):
                continue
            check(np.all(x == 0) and np.all(px > 0), "%s: every point on x = 0 with px > 0 (max |x| = %.1e, min px = "
                  "%.3f)" % (what, np.max(np.abs(x)), px.min()))
            H = 0.5 * (px ** 2 + py ** 2) + 0.5 * (x ** 2 + y ** 2) + x ** 2 * y - y ** 3 / 3
            S = np.max(0.5 * (px ** 2 + py ** 2) + 0.5 * (x ** 2 + y ** 2) + np.abs(x ** 2 * y) + np.abs(y ** 3) / 3)
            err = np.max(np.abs(H - E)) / E
            bound = N * rtol * S / E
            check(err < bound, "%s: max |H - E|/E = %.1e over the points (< N rtol S/E = %d * %g * %.2f = %.1e)" % (
                what, err, N, rtol, S / E, bound))
            dim, counts = boxdim(y, py)
            lam = float(ly["lambda_1"][np.abs(ly["initial.px"] - px0) < 1e-15][0])
            elam = float(ly["error_1"][np.abs(ly["initial.px"] - px0) < 1e-15][0])
            if what.startswith("regular"):
                check(dim < 1.25, "%s: box-counting dimension %.2f (occupied boxes %s of n = 8, 16, 32; < 1.25: a curve)" % (
                    what, dim, counts))
                jump = radius_jump(y, py)
                check(jump < 0.05, "%s: radius from the centroid in angle order jumps by at most %.3f of its range "
                      "(< 0.05: one smooth closed curve)" % (what, jump))
                check(lam < lam_bound, "%s: lambda_1 = %.5f +- %.5f 1/s (< 3 ln T / T = %.5f)" % (
                    what, lam, elam, lam_bound))
            else:
                check(dim > 1.5, "%s: box-counting dimension %.2f (occupied boxes %s of n = 8, 16, 32; > 1.5: an area)" % (
                    what, dim, counts))
                jump = radius_jump(y, py)
                print("%s: radius jump %.2f of its range (no curve)" % (what, jump))
                check(lam > 20 * lam_bound and lam > 10 * elam, "%s: lambda_1 = %.4f +- %.4f 1/s (> 20 * 3 ln T / T = %.3f "
                      "and > 10 error_1)" % (what, lam, elam, 20 * lam_bound))
        f = sc.run("henon_heiles.ini", "--set", "time.end=10000", "--set", "chaos.indicators=megno, sali",
                   "--set", "lyapunov.exponents=1")
        if not f:
            done()
        ch, ly = table(f, "chaos"), table(f, "lyapunov")
        T = 10000.0
        for k, what in ((0, "regular, E = 1/12"), (1, "chaotic, E = 1/6")):
            Y, lm, sali = float(ch["megno"][k]), float(ch["megno_lambda"][k]), float(ch["sali"][k])
            lam, elam = float(ly["lambda_1"][k]), float(ly["error_1"][k])
            if k == 0:
                check(abs(Y - 2) < 0.05 and sali > 1e-2, "%s: MEGNO <Y> = %.4f (2 within 0.05), SALI = %.3f (> 1e-2)" % (
                    what, Y, sali))
            else:
                check(abs(lm - lam) < 3 * elam and Y > lam * T / 4 and sali < 1e-8,
                      "%s: megno_lambda = %.4f against lambda_1 = %.4f +- %.4f (within 3 error_1), <Y> = %.1f "
                      "(> lambda_1 T / 4 = %.1f), SALI = %.1e (< 1e-8)" % (what, lm, lam, elam, Y, lam * T / 4, sali))
    done()


main()
