"""scene_check.py - what the tests of the shipped scenes (tests/test_scene_*.py) share: h5py and numpy
(or a re-run with /usr/bin/python3, which has Debian's python3-h5py), PASS/FAIL lines, and `chaoslab run`
into a temporary directory with its own compile cache (XDG_CACHE_HOME).

    from scene_check import Scenes, check, done
    with Scenes() as sc:                       # argv: CHAOSLAB SCENES_DIR
        f = sc.run("kepler.ini", "--set", "time.end=10")   # an open h5py.File
"""
import os
import shutil
import subprocess
import sys
import tempfile
import time


import h5util  # noqa: E402,F401  (h5py and numpy, or a re-run with /usr/bin/python3)
from h5util import check, done  # noqa: E402,F401
import h5py  # noqa: E402
import numpy as np  # noqa: E402,F401


class Scenes:
    """Runs scenes of SCENES_DIR with CHAOSLAB (sys.argv[1:3]) in a temporary directory."""

    def __init__(self):
        if len(sys.argv) != 3:
            sys.exit("usage: %s CHAOSLAB SCENES_DIR" % os.path.basename(sys.argv[0]))
        self.cl = os.path.abspath(sys.argv[1])
        self.dir = os.path.abspath(sys.argv[2])
        self.n = 0

    def __enter__(self):
        self.w = tempfile.mkdtemp(prefix="cl_test_scene.")
        self.env = dict(os.environ, XDG_CACHE_HOME=os.path.join(self.w, "cache"))
        self.files = []
        return self

    def __exit__(self, *exc):
        for f in self.files:
            f.close()
        shutil.rmtree(self.w, ignore_errors=True)

    def run(self, scene, *args):
        """`chaoslab run SCENES_DIR/scene ARGS -o TMP.h5 --quiet`: the open file, or None (a FAIL line)."""
        self.n += 1
        out = os.path.join(self.w, "run%d.h5" % self.n)
        cmd = [self.cl, "run", os.path.join(self.dir, scene), "-o", out, "--quiet"] + list(args)
        t0 = time.time()
        p = subprocess.run(cmd, capture_output=True, text=True, cwd=self.w, env=self.env)
        what = "chaoslab run %s%s" % (scene, "".join(" " + a for a in args))
        if not check(p.returncode == 0, "%s -> exit %d in %.2f s %s" % (what, p.returncode, time.time() - t0,
                                                                         p.stderr.strip())):
            return None
        f = h5py.File(out, "r")
        self.files.append(f)
        units = [(d, u) for d in f for u in f[d].attrs["units"] if not u]
        check(not units, "%s: every column has a unit (not \"\")%s" % (scene, "; not: %s" % units if units else ""))
        return f


def table(f, name):
    """Dataset name of f as {column: 1-D array}."""
    ds = f[name]
    a = ds[:]
    if a.ndim == 1:
        a = a.reshape(-1, 1)
    return {c: a[:, i] for i, c in enumerate(ds.attrs["columns"])}
