#!/usr/bin/env python3
"""test_columns.py CHAOSLAB SRCDIR - every column chaoslab writes is described once, in the program, and the
manual shows that description.

The descriptions live in the analyses' tables (`chaoslab list --columns`: DATASET, COLUMN, UNIT, meaning).

1. Written => described: runs that together write every dataset (a conservative trajectory, one where damping
   does work, both with E0 = 0 too, a verified section with Lyapunov exponents, a bifurcation sweep, a sensitivity
   sweep, a chaos map, a sweep with failed members, two precision studies) and checks that each column of each
   dataset (its `columns` attribute) is a row of the table, a pattern row standing for several (KEY: the swept
   keys, STATE: the state names, RECORD: bifurcation.record, a capital suffix: 1, 2, ...), and that its `units`
   element is the row's unit (a row's "the state's" / "the energy's" unit: that state's, J).
2. Described => written: every row of the table is matched by a column of these runs (no row describes a column
   the program does not write).
3. The manual: docs/manual/results.md holds every row as `| `DATASET` | `COLUMN` | UNIT | MEANING |` (the block
   dev/readme-numbers generates from `chaoslab list --columns`), and its text says energy_rel_error is signed.
Prints PASS/FAIL lines; exit status 1 on any failure. About 10 s.
"""
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import h5util  # noqa: E402  (re-runs with an interpreter that has h5py)
import h5py  # noqa: E402
from h5util import check, done  # noqa: E402

CL, SRC = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
SC = os.path.join(SRC, "data", "scenes")
W = tempfile.mkdtemp(prefix="test_columns.")
os.environ["XDG_CACHE_HOME"] = os.path.join(W, "cache")
PENDULUM = {"gamma": "rad", "gamma_dot": "rad/s", "theta": "rad", "theta_dot": "rad/s"}

listing = subprocess.run([CL, "list", "--columns"], capture_output=True, text=True)
rows = [ln.split("\t") for ln in listing.stdout.splitlines()[1:]]
check(listing.returncode == 0 and len(rows) > 20 and all(len(r) == 4 for r in rows),
      "`chaoslab list --columns` prints %d rows of 4 tab-separated fields" % len(rows))
used = [0] * len(rows)


def run(name, args, states, record=()):
    """chaoslab ARGS -o W/NAME.h5; (path, states, record) or None after a FAIL line."""
    out = os.path.join(W, name + ".h5")
    quiet = ["-q"] if args[0] == "run" else []
    p = subprocess.run([CL] + args + ["-o", out] + quiet, capture_output=True, text=True, cwd=W)
    if not check(p.returncode == 0 and os.path.exists(out), "%s: `chaoslab %s` exit %d %s" % (
            name, " ".join(args), p.returncode, p.stderr.strip()[-200:])):
        return None
    return out, states, record


def matches(row, ds, col, keys, states, record):
    """Whether the table's row describes column col of dataset ds."""
    rds, rcol = row[0], row[1]
    if rds == "*":
        return rcol == "KEY" and col in keys
    if rds != ds:
        return False
    if rcol == "STATE":
        return col in states
    if rcol == "RECORD":
        return col in record
    m = re.match(r"^(.*_)([A-Z])$", rcol)
    if m:
        return re.match("^" + re.escape(m.group(1)) + r"[1-9][0-9]*$", col) is not None
    return rcol == col


def unit_ok(row, col, unit, states):
    want = row[2]
    if want == "the state's":
        return states.get(col) in (None, unit)
    if want == "the energy's":
        return unit == "J"
    if want == "the coordinate's":
        return unit == (states[col] if col in states else "s")
    if want == "the key's":
        return True
    return unit == want


E0_ZERO = ["--set", "effects.gravity=on", "--set", "effects.g=1.5", "--set", "effects.gravity_angle=pi",
           "--set", "initial.gamma_dot=3", "--set", "initial.theta=pi", "--set", "initial.gamma=0", "--set",
           "time.end=5"]
FAILING = h5util.FAILING_SWEEP + "[sweep]\non_failure = record\n"
with open(os.path.join(W, "failing.ini"), "w") as f:
    f.write(FAILING)
fig26 = os.path.join(SC, "fig2_6_dop853_precise.ini")
fig38 = os.path.join(SC, "fig3_8_section_gamma1_4.ini")
files = [
    run("conservative", ["run", fig26, "--set", "time.end=10"], PENDULUM),
    run("work", ["run", fig26, "--set", "time.end=10", "--set", "effects.damping=on"], PENDULUM),
    run("e0_zero", ["run", fig26] + E0_ZERO, PENDULUM),
    run("e0_zero_work", ["run", fig26, "--set", "effects.damping=on"] + E0_ZERO, PENDULUM),
    run("verified", ["run", os.path.join(SC, "fig3_9_section_gamma3_1.ini"), "--verify", "--set", "time.end=50",
                     "--set", "lyapunov.exponents=2", "--set", "output.trajectory=on"], PENDULUM),
    run("bifurcation", ["run", os.path.join(SC, "fig3_10_bifurcation.ini"), "--set", "initial.gamma=[1, 2]",
                        "--verify"], PENDULUM, record=("gamma_dot",)),
    run("sensitivity", ["run", os.path.join(SC, "fig3_2_sensitivity.ini")], PENDULUM),
    run("chaos", ["run", os.path.join(SC, "megno_map.ini"), "--set", "initial.gamma=[0.5, 2]",
                  "--set", "initial.theta=[3, 3.2]", "--set", "time.end=20", "--set",
                  "chaos.indicators=megno, fli, sali, gali", "--set", "chaos.vectors=3",
                  "--set", "chaos.series=on"], PENDULUM),
    run("failures", ["run", "failing.ini"], {"x": None, "y": None}),
    run("precision", ["precision", fig38, "--set", "time.end=50", "--methods", "vern98", "--tols", "1e-8",
                      "--repeat", "1"], PENDULUM),
    run("precision_work", ["precision", fig26, "--set", "time.end=10", "--set", "effects.damping=on",
                           "--methods", "vern98", "--tols", "1e-8", "--repeat", "1"], PENDULUM),
]


def strings(a):
    return [v.decode() if isinstance(v, bytes) else str(v) for v in a]


for item in files:
    if not item:
        continue
    path, states, record = item
    states = {k: v for k, v in states.items()}
    with h5py.File(path, "r") as h:
        keys = strings(h.attrs["sweep_keys"]) if "sweep_keys" in h.attrs else []
        for ds in sorted(h):
            obj = h[ds]
            if not isinstance(obj, h5py.Dataset) or "columns" not in obj.attrs:
                continue
            cols, units = strings(obj.attrs["columns"]), strings(obj.attrs["units"])
            bad = []
            for col, unit in zip(cols, units):
                hit = [i for i, r in enumerate(rows) if matches(r, "/" + ds, col, keys, states, record)]
                for i in hit:
                    used[i] += 1
                if not hit:
                    bad.append("%s: not in `list --columns`" % col)
                elif not unit_ok(rows[hit[0]], col, unit, states):
                    bad.append("%s: unit %r, described as %r" % (col, unit, rows[hit[0]][2]))
                elif len(hit) > 1:
                    bad.append("%s: described %d times" % (col, len(hit)))
            check(not bad, "%s /%s: its %d columns are described with their units%s" % (
                os.path.basename(path), ds, len(cols), (": " + "; ".join(bad)) if bad else ""))

unused = ["%s %s" % (r[0], r[1]) for r, n in zip(rows, used) if n == 0]
check(not unused, "every row of `list --columns` is a column these runs wrote%s" % (
    (" (not written: " + ", ".join(unused) + ")") if unused else ""))

manual = open(os.path.join(SRC, "docs", "manual", "results.md")).read()
missing = []
for r in rows:
    line = "| `%s` | `%s` | %s | %s |" % tuple(v.replace("|", "\\|") for v in r)
    if line not in manual:
        missing.append("%s %s" % (r[0], r[1]))
check(not missing, "docs/manual/results.md describes every column as `list --columns` does%s" % (
    (" (not: " + ", ".join(missing) + ")") if missing else ""))
erl = [r for r in rows if r[1] == "energy_rel_error"]
check(len(erl) == 1 and erl[0][3].startswith("conservative: (E - E0)/|E0|, signed"),
      "energy_rel_error is described as signed (E - E0)/|E0|: %s" % (erl[0][3] if erl else "no row"))
analyses = open(os.path.join(SRC, "docs", "manual", "analyses.md")).read()
check("|E − E0|/|E0| at `time.samples`" not in analyses and "signed" in analyses,
      "docs/manual/analyses.md does not call the trajectory's energy column |E - E0|/|E0|")

subprocess.run(["rm", "-rf", W])
done()
