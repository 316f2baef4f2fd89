#!/usr/bin/env python3
"""test_show_energy.py CHAOSLAB SCENES_DIR - the energy `chaoslab show` prints for a Lagrangian scene is
simplified (no terms that cancel) and is the energy: data/scenes/double_pendulum.ini and
lagrangian_spring_pendulum.ini against E = T + V written out by hand,

    double pendulum  E = (m1 + m2) l1^2 w1^2 / 2 + m2 l2^2 w2^2 / 2 + m2 l1 l2 w1 w2 cos(theta1 - theta2)
                         - (m1 + m2) g l1 cos(theta1) - m2 g l2 cos(theta2)                  (5 terms)
    spring pendulum  E = m1 r1^2 gamma_dot^2 / 2 + m2 r2^2 theta_dot^2 / 2
                         + k (sqrt((r1 sin gamma - r2 sin theta)^2 + (M + r2 cos theta - r1 cos gamma)^2) - l0)^2 / 2
                                                                                            (3 terms)

1. Terms: the printed E has at most as many top-level terms (summands outside every bracket) as the
   hand-written one. E = sum q_dot_i p_i - L unsimplified has 9 for the double pendulum: the kinetic terms
   of L appear once in sum q_dot_i p_i and once, negated, in -L.
2. Value: the printed expression, evaluated here (Python's math, `^` read as `**`), equals the hand-written E
   at 200 random states (angles in [-pi, pi], velocities in [-3, 3]) to 1e-14 relative to the energy scale
   (the largest |term|): both are sums of a few terms of that size, each with a relative round-off of a few
   1e-16, so a difference above 1e-14 is a different expression, not rounding.
Prints PASS/FAIL lines; exit status 1 on any failure.
"""
import math
import os
import random
import re
import subprocess
import sys

import h5util  # noqa: F401  (PASS/FAIL lines)
from h5util import check, done

SCENES = {
    "double_pendulum.ini": {
        "params": {"m1": 1.0, "m2": 1.0, "l1": 1.0, "l2": 1.0, "g": 9.81},
        "state": ["theta1", "theta1_dot", "theta2", "theta2_dot"],
        "terms": [lambda s, p: 0.5 * (p["m1"] + p["m2"]) * p["l1"] ** 2 * s["theta1_dot"] ** 2,
                  lambda s, p: 0.5 * p["m2"] * p["l2"] ** 2 * s["theta2_dot"] ** 2,
                  lambda s, p: p["m2"] * p["l1"] * p["l2"] * s["theta1_dot"] * s["theta2_dot"]
                  * math.cos(s["theta1"] - s["theta2"]),
                  lambda s, p: -(p["m1"] + p["m2"]) * p["g"] * p["l1"] * math.cos(s["theta1"]),
                  lambda s, p: -p["m2"] * p["g"] * p["l2"] * math.cos(s["theta2"])],
    },
    "lagrangian_spring_pendulum.ini": {
        "params": {"k": 20.0, "m1": 2.0, "m2": 2.0, "r1": 1.0, "r2": 1.0, "l0": 1.0, "M": 3.0},
        "state": ["gamma", "gamma_dot", "theta", "theta_dot"],
        "terms": [lambda s, p: 0.5 * p["m1"] * p["r1"] ** 2 * s["gamma_dot"] ** 2,
                  lambda s, p: 0.5 * p["m2"] * p["r2"] ** 2 * s["theta_dot"] ** 2,
                  lambda s, p: 0.5 * p["k"] * (math.sqrt((p["r1"] * math.sin(s["gamma"]) - p["r2"] * math.sin(s["theta"])) ** 2
                                                         + (p["M"] + p["r2"] * math.cos(s["theta"])
                                                            - p["r1"] * math.cos(s["gamma"])) ** 2) - p["l0"]) ** 2],
    },
}


def top_terms(expr):
    """The summands of expr outside every bracket (a leading sign starts the first)."""
    n, depth, prev = 1, 0, ""
    for ch in expr.replace(" ", ""):
        if ch == "(":
            depth += 1
        elif ch == ")":
            depth -= 1
        elif ch in "+-" and depth == 0 and prev not in ("", "*", "/", "^", "e", "E"):
            n += 1
        prev = ch
    return n


def main():
    cl, scenes = sys.argv[1], sys.argv[2]
    rng = random.Random(20261225)
    for scene, spec in SCENES.items():
        p = subprocess.run([cl, "show", os.path.join(scenes, scene)], capture_output=True, text=True)
        if not check(p.returncode == 0, "chaoslab show %s -> exit %d %s" % (scene, p.returncode, p.stderr.strip())):
            continue
        m = re.search(r"^  E = (.*)$", p.stdout, re.M)
        if not check(m is not None, "%s: show prints a line `E = ...`" % scene):
            continue
        expr = m.group(1)
        n, want = top_terms(expr), len(spec["terms"])
        check(n <= want, "%s: the printed E has %d top-level terms, the hand-written E %d (no cancelling terms): %s"
              % (scene, n, want, expr))
        code = compile(expr.replace("^", "**"), scene, "eval")
        names = {"sin": math.sin, "cos": math.cos, "sqrt": math.sqrt, "pi": math.pi}
        worst = 0.0
        for _ in range(200):
            s = {v: rng.uniform(-3, 3) if v.endswith("_dot") else rng.uniform(-math.pi, math.pi) for v in spec["state"]}
            env = dict(names, **spec["params"], **s)
            terms = [f(s, spec["params"]) for f in spec["terms"]]
            got, ref = eval(code, {"__builtins__": {}}, env), sum(terms)
            worst = max(worst, abs(got - ref) / max(abs(t) for t in terms))
        check(worst <= 1e-14, "%s: printed E = hand-written E at 200 random states: max difference %.2e of the "
              "largest term (bound 1e-14)" % (scene, worst))
    return done()


if __name__ == "__main__":
    sys.exit(main())
