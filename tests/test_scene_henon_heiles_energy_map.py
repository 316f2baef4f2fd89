#!/usr/bin/env python3
"""test_scene_henon_heiles_energy_map.py CHAOSLAB SCENES_DIR - data/scenes/henon_heiles_energy_map.ini: a
MEGNO map on the energy surface E = 1/8 of H = (px^2 + py^2)/2 + (x^2 + y^2)/2 + x^2 y - y^3/3, with
initial.px = sqrt(2*E - py^2 - y^2 + 2*y^3/3) an expression of the parameter E and the swept y and py
(docs/manual/scenes.md, "Values from other keys"), against what is computed here from the same formula:

1. Each member's px(0) (the first row of its /trajectory, a 3 x 2 grid from t = 2) equals sqrt(2E - py^2 - y^2 +
   2y^3/3) evaluated here to 1e-15 relative (the same IEEE operations in another order of rounding: a few
   ulps), so H(0) = E to 1e-15 absolute; along the orbit H stays within N rtol S of E (as
   test_scene_henon_heiles.py: N accepted steps each commit a local error of at most rtol relative,
   atol = rtol, states below 1, and S = max of the sum of |terms| of H bounds how much a state error moves H).
2. The whole 24 x 22 grid (20 s): the points where 2E - py^2 - y^2 + 2y^3/3 >= 0 are the rows of /chaos
   (finite MEGNO), the others the rows of /failures (sweep.on_failure = record) with status 1, t_reached =
   time.start, and one message each naming initial.px, "no real value", and the negative radicand that
   this test computes (to the message's 6 digits); 338 and 190 of them, as the scene's comment says.
3. With the default sweep.on_failure = stop the run fails (exit 1) with one message naming member 0, its
   swept values and the key initial.px.
4. `chaoslab plot` of the map draws its chaos map: exit 0 and a PNG file.
Prints PASS/FAIL lines; exit status 1 on any failure.
"""
import math
import os
import subprocess

from scene_check import Scenes, check, done, np, table

E = 0.125
SCENE = "henon_heiles_energy_map.ini"


def radicand(y, py):
    """2E - py^2 - y^2 + 2y^3/3 in the order the scene writes it."""
    return 2 * E - py ** 2 - y ** 2 + 2 * y ** 3 / 3


def main():
    with Scenes() as sc:
        # 1. px(0) from the energy, and the energy along the orbit
        f = sc.run(SCENE, "--set", "initial.y=[-0.1, 0.2, 0.6]", "--set", "initial.py=[0.1, 0.45]", "--set",
                   "output.trajectory=on", "--set", "time.start=2", "--set", "time.end=22", "--set",
                   "time.samples=201")
        if f:
            tr = table(f, "trajectory")
            rtol, N = float(f.attrs["rtol"]), int(f.attrs["steps"])
            first = tr["t"] == 2
            y0, py0, px0 = tr["y"][first], tr["py"][first], tr["px"][first]
            want = np.sqrt(radicand(y0, py0))
            rel = np.max(np.abs(px0 - want) / want) if len(want) else math.inf
            check(len(want) == 5 and rel <= 1e-15, "px(0) of the %d members on the surface = sqrt(2E - py^2 - y^2 + "
                  "2y^3/3) to %.1e relative (<= 1e-15)" % (len(want), rel))
            x, y, px, py = tr["x"], tr["y"], tr["px"], tr["py"]
            H = 0.5 * (px ** 2 + py ** 2) + 0.5 * (x ** 2 + y ** 2) + x ** 2 * y - y ** 3 / 3
            S = np.max(0.5 * (px ** 2 + py ** 2) + 0.5 * (x ** 2 + y ** 2) + np.abs(x ** 2 * y) + np.abs(y ** 3) / 3)
            h0 = np.max(np.abs(H[first] - E))
            check(h0 <= 1e-15, "H(0) = E to %.1e absolute (<= 1e-15)" % h0)
            err, bound = np.max(np.abs(H - E)), N * rtol * S
            check(err < bound, "max |H - E| = %.1e over the outputs (< N rtol S = %d * %g * %.3f = %.1e)" % (
                err, N, rtol, S, bound))
            fl = table(f, "failures")
            check(len(fl["member"]) == 1 and fl["initial.y"][0] == 0.6 and fl["initial.py"][0] == 0.45 and
                  fl["member"][0] == 5 and fl["t_reached"][0] == 2 and fl["status"][0] == 1,
                  "the one member off the surface (y = 0.6, py = 0.45: radicand %.4f) is the row of /failures: member "
                  "5, t_reached = time.start = 2, status 1" % radicand(0.6, 0.45))

        # 2. the whole grid: on the surface in /chaos, off it in /failures with the reason
        f = sc.run(SCENE, "--set", "time.end=20")
        if f:
            ys = -0.45 + 0.05 * np.arange(24)      # range(-0.45, 0.7, 0.05): the index times the step
            pys = -0.525 + 0.05 * np.arange(22)    # range(-0.525, 0.525, 0.05)
            gy, gpy = np.repeat(ys, 22), np.tile(pys, 24)   # row-major, the first swept key slowest
            on = radicand(gy, gpy) >= 0
            ch, fl = table(f, "chaos"), table(f, "failures")
            check(on.sum() == 338 and (~on).sum() == 190, "the grid: %d points on the surface, %d off (338 and 190, as "
                  "the scene says)" % (on.sum(), (~on).sum()))
            same = len(ch["megno"]) == on.sum() and np.allclose(ch["initial.y"], gy[on], rtol=0, atol=1e-15) and \
                np.allclose(ch["initial.py"], gpy[on], rtol=0, atol=1e-15)
            check(same and np.all(np.isfinite(ch["megno"])), "/chaos: one row per point on the surface, in member "
                  "order, finite MEGNO (%d rows)" % len(ch["megno"]))
            members = np.nonzero(~on)[0]
            check(len(fl["member"]) == len(members) and np.array_equal(fl["member"].astype(int), members) and
                  np.all(fl["status"] == 1) and np.all(fl["t_reached"] == 0),
                  "/failures: the %d points off the surface, status 1, t_reached = time.start = 0 (%d rows)" % (
                      len(members), len(fl["member"])))
            msgs = f["failures"].attrs["messages"]
            msgs = (msgs.decode() if isinstance(msgs, bytes) else str(msgs)).splitlines()
            bad = []
            for line, m in zip(msgs, members):
                r = "sqrt of %.6g" % radicand(gy[m], gpy[m])
                if not (line.startswith("member %d (" % m) and "initial.px = sqrt(2*E - py^2 - y^2 + 2*y^3/3): no real "
                        "value (%s) for E = 0.125, y = %.6g, py = %.6g" % (r, gy[m], gpy[m]) in line):
                    bad.append(line)
            check(len(msgs) == len(members) and not bad, "every message names its member, initial.px, 'no real value' "
                  "and the radicand computed here (%d lines%s)" % (len(msgs), "; not: " + bad[0] if bad else ""))

            # 4. the figure
            png = os.path.join(sc.w, "fig")
            os.mkdir(png)
            p = subprocess.run([sc.cl, "plot", f.filename, "-o", png], capture_output=True, text=True, env=sc.env)
            files = [n for n in os.listdir(png) if n.endswith("_chaos_map.png")]
            magic = files and open(os.path.join(png, files[0]), "rb").read(8) == b"\x89PNG\r\n\x1a\n"
            check(p.returncode == 0 and magic, "chaoslab plot draws the map: exit %d, %s %s" % (
                p.returncode, files, p.stderr.strip()))

        # 3. the default on_failure: the run stops at member 0 and names it and the key
        out = os.path.join(sc.w, "stop.h5")
        p = subprocess.run([sc.cl, "run", os.path.join(sc.dir, SCENE), "--set", "sweep.on_failure=stop", "--set",
                            "time.end=5", "-o", out, "--quiet"], capture_output=True, text=True, cwd=sc.w, env=sc.env)
        check(p.returncode == 1 and "sweep member 0 (initial.y = -0.45" in p.stderr and
              "initial.px = sqrt(2*E - py^2 - y^2 + 2*y^3/3): no real value (sqrt of -0.288875)" in p.stderr and
              not os.path.exists(out), "sweep.on_failure = stop: exit %d, %s" % (p.returncode, p.stderr.strip()))
    done()


main()
