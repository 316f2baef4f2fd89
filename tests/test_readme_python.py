#!/usr/bin/env python3
"""test_readme_python.py CHAOSLAB README - the README's Python example runs, and h5py reads chaoslab
files as the README says.

Takes the ```python block after the line "<!-- tested: tests/test_readme_python.py -->" of README,
runs it on a fresh `CHAOSLAB run data/scenes/fig2_6_dop853_precise.ini` and checks its output
(the method and every column with its unit). Then, with h5py, on that file, on a sweep over
effects.c1 (a unit with spaces, N m s/rad) and on a `chaoslab precision` file: every string
attribute is a str (a scalar) or a 1-D array of str (columns, units, methods), never bytes; every
number is a scalar (h5py gives a numpy scalar whose .item() is a Python int or float, not an
array); every dataset has len(columns) == len(units) == its number of columns; the precision file's
methods[method_index] are the methods requested.

h5py and numpy must be importable: by this interpreter, else by /usr/bin/python3 (Debian's
python3-h5py installs for it; another python3 may come first in PATH), which then runs this
script. Without them the test fails and says what to install; it does not skip.
Prints PASS/FAIL lines; exit status 1 on any failure.
"""
import os
import re
import subprocess
import sys
import tempfile

MARK = "<!-- tested: tests/test_readme_python.py -->"


import h5util  # noqa: E402  (h5py and numpy, or a re-run with /usr/bin/python3)
from h5util import check  # noqa: E402
import h5py  # noqa: E402
import numpy as np  # noqa: E402


def example(readme):
    """The Python code block after MARK in readme."""
    text = open(readme, encoding="utf-8").read()
    at = text.find(MARK)
    m = re.compile(r"^```python\n(.*?)^```", re.S | re.M).search(text, at) if at >= 0 else None
    if not m:
        return None
    return m.group(1)


def attr_problems(obj):
    """The attributes of obj (a file or dataset) not of the promised form, as 'name: what' strings."""
    bad = []
    for name, v in obj.attrs.items():
        if isinstance(v, str):
            continue
        if isinstance(v, (bytes, np.bytes_)):
            bad.append("%s: bytes %r" % (name, v[:40]))
        elif isinstance(v, np.ndarray):
            ints = v.ndim == 1 and np.issubdtype(v.dtype, np.integer)  # sweep_shape
            if not ints and (v.ndim != 1 or not all(isinstance(s, str) for s in v)):
                bad.append("%s: array %s of %s" % (name, v.shape, v.dtype))
        elif not (np.ndim(v) == 0 and isinstance(v.item() if hasattr(v, "item") else v, (int, float))):
            bad.append("%s: %s" % (name, type(v).__name__))
        elif isinstance(v, np.floating) and not isinstance(v, float):
            bad.append("%s: %s is not a Python float" % (name, type(v).__name__))
    return bad


def check_file(path, what):
    """Every attribute of the file and its datasets; columns and units of every dataset."""
    with h5py.File(path, "r") as f:
        bad = attr_problems(f)
        check(not bad, "%s: root attributes are str, scalar numbers or integer lists%s" % (what, "; not: " + ", ".join(bad) if bad else ""))
        names = [n for n in f if isinstance(f[n], h5py.Dataset)]
        check(len(names) > 0, "%s: has datasets (%s)" % (what, " ".join(names)))
        for n in names:
            ds = f[n]
            bad = attr_problems(ds)
            check(not bad, "%s: /%s attributes are str or scalar numbers%s" % (what, n, "; not: " + ", ".join(bad) if bad else ""))
            cols, units = ds.attrs.get("columns"), ds.attrs.get("units")
            ncol = ds.shape[1] if len(ds.shape) == 2 else 1
            ok = cols is not None and units is not None and len(cols) == len(units) == ncol
            check(ok and all(isinstance(s, str) and s for s in list(cols) + list(units)),
                  "%s: /%s has %d columns, len(columns) = %s, len(units) = %s, all non-empty str" % (
                      what, n, ncol, len(cols) if cols is not None else None, len(units) if units is not None else None))
            check(isinstance(ds.attrs.get("description"), str), "%s: /%s description is a str" % (what, n))


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: test_readme_python.py CHAOSLAB README")
    cl, readme = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    scenes = os.path.join(os.path.dirname(readme), "data", "scenes")
    print("python %s, h5py %s, numpy %s" % (sys.version.split()[0], h5py.__version__, np.__version__))
    with tempfile.TemporaryDirectory(prefix="cl_test_readme_python.") as w:
        def sh(*args):
            p = subprocess.run(list(args), capture_output=True, text=True, cwd=w)
            check(p.returncode == 0, " ".join(os.path.basename(a) if a == cl else a for a in args) +
                  ("" if p.returncode == 0 else " -> exit %d: %s" % (p.returncode, (p.stderr or p.stdout)[-300:])))
            return p

        run = os.path.join(w, "run.h5")
        sh(cl, "run", os.path.join(scenes, "fig2_6_dop853_precise.ini"), "-o", run, "--quiet")
        code = example(readme)
        if check(code is not None, "README has a ```python block after %s" % MARK):
            script = os.path.join(w, "example.py")
            with open(script, "w", encoding="utf-8") as f:
                f.write(code)
            p = sh(sys.executable, script, run)
            out = p.stdout
            print("\n".join("    | " + ln for ln in out.splitlines()))
            with h5py.File(run, "r") as f:
                cols, units = list(f["trajectory"].attrs["columns"]), list(f["trajectory"].attrs["units"])
                method = f.attrs["method"]
            check(isinstance(method, str), "h5py reads the root attribute method as a str (%r)" % (method,))
            check(out.startswith("%s:" % method) and "max |dE/E0|" in out,
                  "the example names the method (%s) and the energy error" % method)
            check(all("%s [%s]" % (c, u) in out for c, u in zip(cols, units)),
                  "the example prints every column with its unit (%d)" % len(cols))
        check_file(run, "run")

        sweep = os.path.join(w, "sweep.h5")
        sh(cl, "run", os.path.join(scenes, "fig2_6_dop853_precise.ini"), "-o", sweep, "--quiet", "--set", "time.end=1",
           "--set", "effects.damping=on", "--set", "effects.c1=[0.1, 0.2]")
        if os.path.exists(sweep):
            check_file(sweep, "sweep over effects.c1")
            with h5py.File(sweep, "r") as f:
                u = list(f["trajectory"].attrs["units"])
            check(u[:2] == ["N m s/rad", "s"], "sweep over effects.c1: units[0] is the one unit 'N m s/rad' (%s)" % u[:2])

        prec = os.path.join(w, "prec.h5")
        sh(cl, "precision", os.path.join(scenes, "fig2_8_precision.ini"), "-o", prec, "--methods", "rk8pd,vern98",
           "--tols", "1e-6,1e-8", "--repeat", "1", "--set", "time.end=5")
        if os.path.exists(prec):
            check_file(prec, "precision")
            with h5py.File(prec, "r") as f:
                methods = list(f["precision"].attrs["methods"])
                idx = [int(i) for i in f["precision"][:, 0]]
            check([methods[i] for i in idx] == ["rk8pd", "rk8pd", "vern98", "vern98"],
                  "precision: methods[method_index] = %s (methods %s, as typed)" % ([methods[i] for i in idx], methods))
    print("%d failure(s)" % h5util.fails)
    return 1 if h5util.fails else 0


if __name__ == "__main__":
    sys.exit(main())
