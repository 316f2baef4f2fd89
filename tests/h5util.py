"""h5util.py - what the Python tests share: h5py and numpy, and PASS/FAIL lines with their count.

Importing it imports h5py and numpy, or runs the test again with /usr/bin/python3 (Debian's python3-h5py
installs for it; another python3 may come first in PATH), or fails saying what to install; a test
never skips for want of them.

    import h5util                      # before h5py: re-runs the test where h5py is importable
    from h5util import check, done
"""
import os
import subprocess
import sys


def _reexec_with_h5py():
    """Import h5py and numpy, or run the test with an interpreter that has them, or fail."""
    try:
        import h5py  # noqa: F401
        import numpy  # noqa: F401
        return
    except ImportError as exc:
        why = str(exc)
    tried = [sys.executable]
    for cand in ("/usr/bin/python3",):
        if os.path.realpath(cand) in (os.path.realpath(t) for t in tried) or not os.access(cand, os.X_OK):
            continue
        tried.append(cand)
        if subprocess.run([cand, "-c", "import h5py, numpy"], capture_output=True).returncode == 0:
            print("(h5py is not importable by %s; running with %s)" % (sys.executable, cand), flush=True)
            os.execv(cand, [cand] + sys.argv)
    print("FAIL: h5py and numpy are not importable by %s (%s): install the Debian packages python3-h5py "
          "python3-numpy (scripts/install-deps does)" % (" nor ".join(tried), why))
    sys.exit(1)


_reexec_with_h5py()

# A system written in the scene, swept over c: y' = sqrt(x + c) is not finite from t = c on, so member 1
# fails (the tests of failed members: test_columns, test_root_attrs).
FAILING_SWEEP = """system = ode
[equations]
x = -1
y = sqrt(x + c)
[parameters]
c = [2, 0.5]
[initial]
x = 0
y = 0
[time]
end = 1
samples = 11
"""

fails = 0


def check(ok, what):
    """Print PASS or FAIL with what; count the failures."""
    global fails
    print("%s: %s" % ("PASS" if ok else "FAIL", what), flush=True)
    if not ok:
        fails += 1
    return ok


def done():
    """Print the failure count; exit with status 1 after any failure."""
    print("%d failure%s" % (fails, "" if fails == 1 else "s"))
    sys.exit(1 if fails else 0)
