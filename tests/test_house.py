#!/usr/bin/env python3
"""test_house.py SOURCE_DIR BUILD_DIR - the two rules that keep chaoslab's layout standing, checked from the
sources and the objects (after REBOUND's .github/function_prefix_checker.bash):

1. Includes follow the layers (docs/manual/layout.md): each file of src/ may include only the headers of its own
   layer and the layers before it,
       1 core utilities   chaoslab.h util.h expr.h (status.c util.c expr.c)
       2 system/ output/  (system/user/ and output/ may use system/: a frame is a drawing of the system;
                          output/ may not use system/user/)
       3 engine/
       4 scene/           (engine/methods.h only: the methods as data)
       5 analysis/        (never engine/engine.h: what an analysis needs of a crossing is system/surface.h)
       6 run.h, the core's run files and sweep/
       7 cli/ and main.c  (chaoslab.h and cli/cli.h only: the commands use the public API)
   and never by a relative path ("../").
2. Names: every object of the library and the command line exports (nm -g --defined-only) only symbols named
   cl_<its stem>_* or its family's prefix (cl_engine_* in engine/, cl_analysis_* in analysis/, cl_executor_* in
   sweep/, cl_system_* in system/, cl_user_* in system/user/, cl_cli_* in cli/), or one of the few names listed
   below with their reason.

Both checks are then run on a scratch copy with a deliberate violation (an analysis including engine/engine.h, a
command including run.h, an object exporting an unprefixed name) and must fail there: a checker that cannot fail
is no test.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

# Layer of a header or source, by its path below src/ (or "chaoslab.h" for include/chaoslab.h).
CORE_RUN = {"run.h", "run.c", "run_scene.c", "member.c", "journal.c", "cost.c", "precision.c", "registry.c"}


def layer(rel):
    """(layer, family) of the file at rel (a path below src/, or 'chaoslab.h')."""
    if rel in ("chaoslab.h", "util.h", "util.c", "expr.h", "expr.c", "status.c"):
        return 1, "core"
    top = rel.split("/")[0]
    if top == "system":
        return 2, "system/user" if rel.startswith("system/user/") else "system"
    if top == "output":
        return 2, "output"
    if top == "engine":
        return 3, "engine"
    if top == "scene":
        return 4, "scene"
    if top == "analysis":
        return 5, "analysis"
    if top == "sweep" or rel in CORE_RUN:
        return 6, "run"
    if top == "cli" or rel == "main.c":
        return 7, "cli"
    return None, None


def include_violation(rel, inc):
    """Why `#include "inc"` in src/rel breaks the rules, or None."""
    if inc.startswith("../") or "/../" in inc:
        return "a relative include"
    lf, ff = layer(rel)
    li, fi = layer(inc)
    if li is None:
        return "an unknown header"
    if ff == "cli":
        if inc not in ("chaoslab.h", "cli/cli.h"):
            return "a command includes only chaoslab.h and cli/cli.h"
        return None
    if ff == "analysis" and inc.startswith("engine/") and inc != "engine/methods.h":
        return "an analysis never includes the engines' headers (only engine/methods.h, the methods as data)"
    if ff == "scene" and inc.startswith("engine/") and inc != "engine/methods.h":
        return "the scene reads the methods as data only (engine/methods.h)"
    if ff == "output" and inc.startswith("system/user/"):
        return "output/ does not reach into the systems written in a scene"
    if ff == "system" and inc.startswith("system/user/"):
        return "the built-in systems do not depend on systems written in a scene"
    if li > lf and not (li == 4 and inc == "engine/methods.h"):
        return "layer %d (%s) includes layer %d (%s)" % (lf, ff, li, fi)
    if li == lf and lf == 2 and ff != fi and not (ff in ("system/user", "output") and fi == "system"):
        return "%s includes %s (same layer, another family)" % (ff, fi)
    return None


def check_includes(src):
    bad = []
    for root, _, files in os.walk(src):
        for f in sorted(files):
            if not f.endswith((".c", ".cc", ".h")):
                continue
            path = os.path.join(root, f)
            rel = os.path.relpath(path, src)
            with open(path, encoding="utf-8") as fh:
                for n, line in enumerate(fh, 1):
                    m = re.match(r'\s*#\s*include\s+"([^"]+)"', line)
                    if m:
                        why = include_violation(rel, m.group(1))
                        if why:
                            bad.append("src/%s:%d: #include \"%s\": %s" % (rel, n, m.group(1), why))
    return bad


# Family prefixes by folder, and stems whose prefix is shorter than the file's name.
FAMILY = {"engine": ["engine"], "analysis": ["analysis"], "sweep": ["executor", "sweep"], "system": ["system"],
          "system/user": ["user", "system"], "cli": ["cli"], "scene": ["scene"], "output": ["output", "h5"]}
STEM = {"symbolic": ["sym"], "cprint": ["cprint", "sym"], "lyapunov_qr": ["lyap"], "hdf5": ["h5"], "hdf5_read": ["h5"],
        "nvector_small": ["nvector"], "file": ["output"], "arkode": ["arkode"], "status": ["status", "error", "note"],
        "methods": ["method", "controller"], "stability": ["stab"], "member": ["rows"], "main": ["cli"],
        "provenance": ["version", "versions"]}
# The registry is the table of contents: its tables keep the names every family knows them by.
EXTRA = {"registry": {"cl_analyses", "cl_executors", "cl_system_factories", "cl_methods"},
         "methods": {"cl_controllers"}}  # the controllers as data, a table beside cl_methods


def allowed(obj_rel, sym):
    """1 when object src/obj_rel (without .o) may export sym."""
    if not sym.startswith("cl_"):
        return False
    stem = os.path.splitext(os.path.basename(obj_rel))[0]
    folder = os.path.dirname(obj_rel)
    prefixes = [stem] + STEM.get(stem, []) + FAMILY.get(folder, [])
    if sym in EXTRA.get(stem, ()):
        return True
    return any(sym == "cl_" + p or sym.startswith("cl_" + p + "_") for p in prefixes)


def exported(obj):
    out = subprocess.run(["nm", "-g", "--defined-only", obj], capture_output=True, text=True, check=True).stdout
    syms = []
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[1] in "TDBRVWGS" and not parts[2].startswith("_Z"):
            syms.append(parts[2])
    return syms


def objects(build, src=None):
    """(path below src/ without .o, object path) of every object built from a source that exists (src: the sources;
    None: every object)."""
    found = []
    for target in ("chaoslab_core.dir", "chaoslab.dir"):
        base = os.path.join(build, "CMakeFiles", target, "src")
        for root, _, files in os.walk(base):
            for f in files:
                if f.endswith(".o"):
                    p = os.path.join(root, f)
                    rel = os.path.relpath(p, base)[:-len(".o")]
                    if src is None or os.path.exists(os.path.join(src, rel)):
                        found.append((rel, p))
    return sorted(found)


def check_names(build, src=None):
    objs = objects(build, src)
    if not objs:
        return ["no objects under %s/CMakeFiles/*/src: build first" % build]
    bad = []
    for rel, path in objs:
        for s in exported(path):
            if s == "main" or s.startswith(("DW.ref.", "__")):
                continue
            if not allowed(rel, s):
                bad.append("src/%s: exports %s (expected cl_%s_* or its family's prefix)" %
                           (rel, s, os.path.splitext(os.path.basename(rel))[0]))
    return bad


def selftest(src):
    """Each checker must reject a deliberate violation."""
    fails = 0
    with tempfile.TemporaryDirectory() as tmp:
        copy = os.path.join(tmp, "src")
        shutil.copytree(src, copy)
        for rel, inc in (("analysis/trajectory.c", "engine/engine.h"), ("cli/dump.c" if os.path.exists(
                os.path.join(copy, "cli/dump.c")) else "cli/cli.c", "run.h"), ("system/pendulum.c", "analysis/analysis.h"),
                         ("scene/scene.c", "engine/engine.h"), ("expr.c", "system/model.h")):
            with open(os.path.join(copy, rel), "a", encoding="utf-8") as fh:
                fh.write('\n#include "%s"\n' % inc)
            bad = check_includes(copy)
            ok = any(b.startswith("src/%s:" % rel) and inc in b for b in bad)
            print("%s: the include check rejects #include \"%s\" in src/%s" % ("PASS" if ok else "FAIL", inc, rel))
            fails += not ok
        objdir = os.path.join(tmp, "build", "CMakeFiles", "chaoslab_core.dir", "src", "analysis")
        os.makedirs(objdir)
        c = os.path.join(tmp, "bad.c")
        with open(c, "w", encoding="utf-8") as fh:
            fh.write("int cl_trajectory_ok(void) { return 0; }\nint cl_engine_step_count(void) { return 1; }\n")
        subprocess.run(["cc", "-c", c, "-o", os.path.join(objdir, "trajectory.c.o")], check=True)
        bad = check_names(os.path.join(tmp, "build"))
        ok = len(bad) == 1 and "cl_engine_step_count" in bad[0]
        print("%s: the name check rejects cl_engine_step_count exported by analysis/trajectory.c and accepts "
              "cl_trajectory_ok" % ("PASS" if ok else "FAIL"))
        fails += not ok
    return fails


def main():
    if len(sys.argv) != 3:
        print("usage: test_house.py SOURCE_DIR BUILD_DIR", file=sys.stderr)
        return 2
    srcdir, build = sys.argv[1], sys.argv[2]
    src = os.path.join(srcdir, "src")
    fails = 0
    bad = check_includes(src)
    for b in bad:
        print("FAIL: " + b)
    print("%s: includes follow the layers (%d violation(s))" % ("FAIL" if bad else "PASS", len(bad)))
    fails += len(bad)
    bad = check_names(build, src)
    for b in bad:
        print("FAIL: " + b)
    print("%s: every object exports only its own or its family's names (%d violation(s))" %
          ("FAIL" if bad else "PASS", len(bad)))
    fails += len(bad)
    fails += selftest(src)
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
