"""test_dop853_tolerance.py - what `chaoslab list` and the manual say about dop853's tolerance against scipy's.

chaoslab's dop853 has Hairer's DOP853 coefficients but ARKODE's error estimate, the 5th-order embedding
alone; scipy's DOP853 controls Hairer's 5th/3rd-order combination (Hairer-Norsett-Wanner I, sec. II.10,
eq. (10.17)), which estimates the 8th-order solution's error. So at the same rtol chaoslab's steps are
smaller and its error smaller: for scipy's error at rtol r chaoslab needs a looser rtol, r x factor.
bench/dop853_tolerance.py measures the factor (with scipy, from a venv) into bench/dop853_tolerance.txt.
What must hold, without network or scipy:
  - the chaoslab column of that file is this build's: each recorded tolerance re-run gives the recorded
    error (within 2x: the runs are deterministic, the margin is for another compiler's round-off, which a
    chaotic orbit amplifies; the factor's claim is its order of magnitude);
  - the factors follow from the file's own numbers (the bench's interpolation, re-done);
  - `chaoslab list` and docs/manual/methods.md quote the file's range (min-max over both problems, two
    significant digits) and do not call dop853 "scipy's DOP853";
  - with scipy importable, the scipy column is re-measured (deterministic: within 1e-5 relative, the file's 7 digits).

    python3 tests/test_dop853_tolerance.py build/chaoslab SOURCE_DIR
"""
import importlib.util
import os
import subprocess
import sys
import tempfile

import h5util  # noqa: F401  (h5py and numpy, or a re-run with /usr/bin/python3)
from h5util import check, done

cl, root = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
spec = importlib.util.spec_from_file_location("dop853_tolerance", os.path.join(root, "bench", "dop853_tolerance.py"))
bench = importlib.util.module_from_spec(spec)
spec.loader.exec_module(bench)

rows = {"chaoslab": [], "scipy": [], "factor": []}
with open(os.path.join(root, "bench", "dop853_tolerance.txt")) as fh:
    for line in fh:
        if line.strip() and not line.startswith("#"):
            w = line.split()
            rows[w[0]].append([w[1]] + [float(x) for x in w[2:]])


def sig2(x):
    return float("%.2g" % x)


lo = min(r[1] for r in rows["factor"])
hi = max(r[2] for r in rows["factor"])
text = "%g-%g" % (sig2(lo), sig2(hi))
check(len(rows["factor"]) == 2 and 1 < lo < hi, "bench/dop853_tolerance.txt: factors %s over %s"
      % (text, ", ".join(r[0] for r in rows["factor"])))

# the chaoslab column is this build's (every 4th tolerance, both problems)
with tempfile.TemporaryDirectory() as work:
    for name in bench.PROBLEMS:
        ref = bench.reference(name, cl, work)
        mine = [r for r in rows["chaoslab"] if r[0] == name]
        worst = 1.0
        for r in mine[::4]:
            e, n = bench.chaoslab_error(name, cl, r[1], work, ref)
            worst = max(worst, e / r[2], r[2] / e)
        check(len(mine) == len(bench.CL_TOLS) and worst <= 2.0,
              "%s: chaoslab dop853's errors at %d recorded tolerances re-measured within %.3gx of the file's"
              % (name, len(mine[::4]), worst))
        # the factors from the file's own numbers
        tols, errs = [r[1] for r in mine], [r[2] for r in mine]
        fs = []
        for s in (r for r in rows["scipy"] if r[0] == name):
            eq = bench.equivalent_tol(tols, errs, s[2])
            fs.append(eq / s[1])
            check(abs(eq / s[4] - 1) < 1e-5 and abs(fs[-1] / s[5] - 1) < 1e-4,
                  "%s, scipy rtol %.0e: chaoslab's rtol for the same error %.3e, factor %.4g (file: %.4g)"
                  % (name, s[1], eq, fs[-1], s[5]))
        f = [r for r in rows["factor"] if r[0] == name][0]
        check(fs and round(min(fs)) == f[1] and round(max(fs)) == f[2],
              "%s: factor %g-%g, as the file says" % (name, f[1], f[2]))

p = subprocess.run([cl, "list"], capture_output=True, text=True)
line = [x for x in p.stdout.splitlines() if x.split()[:1] == ["dop853"]]
check(len(line) == 1 and "scipy's DOP853" not in line[0] and "ARKODE's 5th-order error estimate" in line[0]
      and ("rtol %s r" % text) in line[0], "chaoslab list: %s" % (line[0].strip() if line else p.stdout[:200]))
man = open(os.path.join(root, "docs", "manual", "methods.md")).read()
check(("rtol %s r" % text) in man and "bench/dop853_tolerance.py" in man,
      "docs/manual/methods.md quotes the measured range (rtol %s r) and the bench" % text)

try:
    import scipy  # noqa: F401
    have_scipy = True
except ImportError:
    have_scipy = False
    print("(scipy is not importable: the scipy column is taken from the file; bench/dop853_tolerance.py "
          "re-measures it)")
if have_scipy:
    for name in bench.PROBLEMS:
        ref = None
        with tempfile.TemporaryDirectory() as work:
            ref = bench.reference(name, cl, work)
        worst = 0.0
        for s in (r for r in rows["scipy"] if r[0] == name):
            e, n = bench.scipy_error(name, s[1], ref)
            worst = max(worst, abs(e / s[2] - 1))
        check(worst < 1e-5,
              "%s: scipy DOP853's errors re-measured (max relative difference %.2g)" % (name, worst))
done()
