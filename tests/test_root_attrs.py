#!/usr/bin/env python3
"""test_root_attrs.py CHAOSLAB SOURCE_DIR - every root attribute of a result file has a unit and a description.

Runs a trajectory (damped and driven with work, relaxation), a surface section, a sweep, a sweep of a system
written in the scene that records a failed member, a Lyapunov run with --verify, a stiff scene whose steps the
stability limit sizes, a precision study and a run stopped part-way (OUT.incomplete.h5). In each file, read with
h5py: attribute_names lists every root attribute exactly once (itself and attribute_units and
attribute_descriptions included), the three are string arrays of one length, and no unit or description is
empty. The units of a few against what they mean: times in s (dt, wall_time, t_reached, trust_horizon), the
tolerance rtol and counts dimensionless ("-"), atol in the state units, energies in the system's unit (J for the
spring pendulum, as its dataset /trajectory says). Every row of the table in src/output/provenance.c is met in
some file, so a row whose attribute no run writes is noticed. `chaoslab info` prints the unit after a value and
`info --long` the description after '#', and the default listing has no '#'.
h5py and numpy as test_readme_python (tests/h5util.py). Prints PASS/FAIL lines; exit status 1 on any failure.
"""
import os
import re
import subprocess
import sys
import tempfile

import h5util  # noqa: E402  (h5py and numpy, or a re-run with /usr/bin/python3)
from h5util import check, done  # noqa: E402
import h5py  # noqa: E402

# A system written in the scene, swept over c: y' = sqrt(x + c) is not finite from t = c on, so member 1 fails
# (tests/test_on_failure.sh): with sweep.on_failure = record the file has failed_members and warnings.
FAILING = h5util.FAILING_SWEEP
INDEX = ("attribute_names", "attribute_units", "attribute_descriptions")


def run(cl, args, cwd):
    p = subprocess.run([cl] + args, capture_output=True, text=True, cwd=cwd)
    return p.returncode, p.stdout + p.stderr


def table_names(src):
    """The attribute names of the table root_attrs in src/output/provenance.c."""
    text = open(os.path.join(src, "src/output/provenance.c"), encoding="utf-8").read()
    body = text[text.index("} root_attrs[] = {"):]
    body = body[:body.index("\n};")]
    return re.findall(r'^\s*\{"([a-z0-9_]+)",', body, re.M)


def index_of(path):
    """{name: (unit, description)} from the file's index, after checking it against the file's attributes."""
    with h5py.File(path, "r") as f:
        names = [str(n) for n in f.attrs.get("attribute_names", [])]
        units = [str(u) for u in f.attrs.get("attribute_units", [])]
        docs = [str(d) for d in f.attrs.get("attribute_descriptions", [])]
        present = sorted(f.attrs.keys())
    what = os.path.basename(path)
    check(len(names) == len(units) == len(docs) > 0,
          "%s: attribute_names, _units, _descriptions have one length (%d, %d, %d)" % (what, len(names), len(units),
                                                                                   len(docs)))
    check(sorted(names) == present and len(set(names)) == len(names),
          "%s: attribute_names lists every root attribute once (missing: %s; extra: %s)" %
          (what, sorted(set(present) - set(names)) or "none", sorted(set(names) - set(present)) or "none"))
    ix = {n: (u, d) for n, u, d in zip(names, units, docs)}
    bad_u = [n for n in present if not ix.get(n, ("", ""))[0].strip()]
    bad_d = [n for n in present if not ix.get(n, ("", ""))[1].strip()]
    check(not bad_u, "%s: every root attribute (%d) has a unit%s" % (what, len(present),
                                                                     "; not: " + ", ".join(bad_u) if bad_u else ""))
    check(not bad_d, "%s: every root attribute has a description%s" % (what, "; not: " + ", ".join(bad_d)
                                                                         if bad_d else ""))
    return ix


def attr_lines(text, name):
    """The lines of `chaoslab info` output listing root attribute name (indented by 4, not a text's line)."""
    return [ln for ln in text.splitlines() if ln.startswith("    ") and not ln.startswith("     ") and
            ln.split()[:1] == [name]]


def main():
    if len(sys.argv) != 3:
        print("usage: test_root_attrs.py CHAOSLAB SOURCE_DIR", file=sys.stderr)
        return 2
    cl, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    sc = os.path.join(src, "data/scenes")
    runs = {
        "trajectory": ["run", sc + "/fig2_6_dop853_precise.ini", "--set", "time.end=5", "--set", "effects.damping=on",
                       "--set", "effects.drive=on", "--set", "output.work=on"],
        "relaxation": ["run", sc + "/fig2_6_dop853_precise.ini", "--set", "time.end=5", "--set",
                       "integrator.relaxation=on", "--set", "integrator.method=fehlberg78"],
        "section": ["run", sc + "/fig3_7_section_gamma1_8.ini", "--set", "time.end=50"],
        "sweep": ["run", sc + "/fig3_10_bifurcation.ini", "--set", "initial.gamma=[1, 2]", "--set", "time.end=20"],
        "lyapunov": ["run", sc + "/fig3_9_section_gamma3_1.ini", "--verify", "--set", "time.end=100", "--set",
                     "lyapunov.exponents=1"],
        "failures": ["run", "failing.ini", "--set", "sweep.on_failure=record"],
        "stiff": ["run", sc + "/prothero_robinson.ini"],
        "precision": ["precision", sc + "/fig3_8_section_gamma1_4.ini", "--set", "time.end=10", "--methods", "vern98",
                      "--tols", "1e-8", "--repeat", "1"],
        "stopped": ["run", sc + "/fig2_6_dop853_precise.ini", "--set", "time.end=100", "--set",
                    "integrator.max_steps=50"],
    }
    with tempfile.TemporaryDirectory() as tmp:
        with open(os.path.join(tmp, "failing.ini"), "w", encoding="utf-8") as fh:
            fh.write(FAILING)
        ix, seen = {}, set()
        for what, args in runs.items():
            out = os.path.join(tmp, what + ".h5")
            rc, text = run(cl, args + ["-o", out], tmp)
            path = out if what != "stopped" else os.path.join(tmp, "stopped.incomplete.h5")
            if not check(os.path.exists(path), "%s: %s written (exit %d%s)" % (what, os.path.basename(path), rc,
                                                                              "" if rc == 0 else ": " + text.strip()[-300:])):
                continue
            ix[what] = index_of(path)
            seen |= set(ix[what])
        # units against their meaning
        want = [("trajectory", "rtol", "-"), ("trajectory", "atol", "state units"), ("trajectory", "dt", "s"),
                ("trajectory", "wall_time", "s"), ("trajectory", "steps", "-"), ("trajectory", "config", "-"),
                ("trajectory", "energy_initial", "J"), ("trajectory", "max_energy_balance_error", "J"),
                ("trajectory", "max_energy_change", "-"), ("stopped", "t_reached", "s"),
                ("lyapunov", "trust_horizon", "s"), ("stiff", "stability_limited_first_t", "s"),
                ("stiff", "stability_limited_time_share", "-"), ("sweep", "sweep_shape", "-")]
        for what, name, unit in want:
            got = ix.get(what, {}).get(name, ("(absent)", ""))[0]
            check(got == unit, "%s: %s in %s (got %s)" % (what, name, unit, got))
        if "trajectory" in ix:
            with h5py.File(os.path.join(tmp, "trajectory.h5"), "r") as f:
                cols, units = list(f["trajectory"].attrs["columns"]), list(f["trajectory"].attrs["units"])
            eu = units[cols.index("energy")] if "energy" in cols else "?"
            check(eu == ix["trajectory"]["energy_initial"][0],
                  "trajectory: energy_initial's unit is the energy column's (%s)" % eu)
            d = ix["trajectory"]["rtol"][1]
            check("relative tolerance" in d, "trajectory: rtol's description is the scene key's (%s)" % d)
        rows = table_names(src)
        check(len(rows) > 50, "the table in provenance.c has %d rows" % len(rows))
        unseen = [r for r in rows if r not in seen]
        check(not unseen, "every row of the table is an attribute of some file here%s" %
              ("; not: " + ", ".join(unseen) if unseen else ""))
        extra = sorted(seen - set(rows))
        check(not extra, "every attribute met has a row of its own%s" % ("; not: " + ", ".join(extra) if extra else ""))
        # chaoslab info: the unit after the value, --long the description
        f = os.path.join(tmp, "trajectory.h5")
        if os.path.exists(f):
            rc, short = run(cl, ["info", f], tmp)
            rc2, long_ = run(cl, ["info", f, "--long"], tmp)
            line = attr_lines(short, "wall_time")
            check(rc == 0 and len(line) == 1 and line[0].endswith(" s"),
                  "info: wall_time's line ends in its unit s (%s)" % (line[0].strip() if line else "no line"))
            line = attr_lines(short, "steps")
            check(len(line) == 1 and re.match(r"^\s*steps\s+\d+$", line[0]),
                  "info: a count (steps) has no unit printed (%s)" % (line[0].strip() if line else "no line"))
            attrs = short[short.index("  attributes:"):] if "  attributes:" in short else ""
            check(" # " not in "\n".join(ln for ln in attrs.splitlines() if not ln.startswith("        ")),
                  "info: no description in the default listing")
            check(not any(ln.split()[:1] == [n] for ln in attrs.splitlines() for n in INDEX),
                  "info: the index attributes are not listed themselves")
            line = attr_lines(long_, "rtol")
            d = ix.get("trajectory", {}).get("rtol", ("", "?"))[1]
            check(rc2 == 0 and len(line) == 1 and line[0].endswith("  # " + d),
                  "info --long: rtol's line ends in '# ' and its description (%s)" % (line[0].strip() if line else
                                                                                     "no line"))
    done()


if __name__ == "__main__":
    sys.exit(main())
