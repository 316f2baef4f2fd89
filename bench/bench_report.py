#!/usr/bin/env python3
"""bench_report.py - the tables of bench/bench: computes and prints every figure the benchmark
reports, from the files its measured commands left in the bench directory (build/bench/).

bench/bench runs the measurements (chaoslab runs, `chaoslab precision`, bench_rhs, the thesis's
scipy scripts) and then calls one report per section:

  bench_report.py ch2 | precision | goal | ch3 | lyap  --dir build/bench --cl CHAOSLAB [options]

Each report prints its tables and writes each one as Markdown to DIR/tables/<section>_<table>.md
(the table, its notes, and the command that produced it), for a README generator to include.
The tables (the scipy ones only where python3 with scipy ran; lyap_runs's N-thread rows only on
more than one core):

  ch2_rhs ch2_runs ch2_walls ch2_accuracy ch2_equal_accuracy
  precision_study precision_scipy precision_cheapest precision_interpolated
  goal_fig2_6 goal_fig3_7
  ch3_fig3_7 ch3_fig3_10
  lyap_runs lyap_python lyap_speed lyap_mle lyap_difference

Helpers the driver needs while measuring (they print one line or set the exit status):

  bench_report.py check-tol --cl CL FILE.h5          tol and err_max of the dop853 row of a study
  bench_report.py sci X                              X as "4.2×10^{-9}" (gnuplot enhanced text)
  bench_report.py ch3-accurate --cl CL --kv P A.h5 B.h5
                                                     exit 0 when run B is at least as accurate as
                                                     scipy at 1e-13 (keys of P), measured against A

HDF5 data are read by name: datasets through `chaoslab dump FILE /DATASET` (first line
"# name name ..."), attributes through `chaoslab info FILE --attr NAME`. The scipy scripts' outputs
are "key value" lines (kv files) and whitespace tables with a "# name ..." header. Only the
standard library is used, so the report runs with any python3 (no scipy needed).
"""
import argparse
import math
import os
import statistics
import subprocess
import sys

NAN = float("nan")


# ==== reading ====================================================================================

class H5:
    """One chaoslab HDF5 file, read through the chaoslab executable (attributes cached)."""

    def __init__(self, cl, path):
        self.cl, self.path, self._attrs = cl, path, {}

    def attr(self, name):
        if name not in self._attrs:
            r = subprocess.run([self.cl, "info", self.path, "--attr", name], capture_output=True, text=True)
            self._attrs[name] = r.stdout.strip() if r.returncode == 0 else ""
        return self._attrs[name]

    def num(self, name):
        return fnum(self.attr(name))

    def table(self, dataset):
        """The rows of a dataset as dicts keyed by the column names of the dump's header."""
        r = subprocess.run([self.cl, "dump", self.path, dataset], capture_output=True, text=True)
        if r.returncode != 0:
            return []
        return parse_table(r.stdout.splitlines())

    def dump(self, dataset):
        r = subprocess.run([self.cl, "dump", self.path, dataset], capture_output=True, text=True)
        return r.stdout if r.returncode == 0 else None


def parse_table(lines):
    """Whitespace columns under a "# name name ..." header (the last comment line with as many
    names as the data have columns); values as floats where they parse, else strings."""
    names, rows, comments = None, [], []
    for line in lines:
        if line.startswith("#"):
            comments.append(line[1:].split())
            continue
        w = line.split()
        if not w:
            continue
        if names is None:
            names = next((c for c in reversed(comments) if len(c) == len(w)), None)
            if names is None:
                raise SystemExit("bench_report: a table without a '# name ...' header")
        rows.append({n: fval(v) for n, v in zip(names, w)})
    return rows


def read_table(path):
    with open(path) as f:
        return parse_table(f.read().splitlines())


def read_kv(path):
    """A "key value" file: the first word after the key, the first occurrence winning (as awk's kv)."""
    kv = {}
    if path and os.path.exists(path):
        with open(path) as f:
            for line in f:
                w = line.split()
                if w and w[0] not in kv:
                    kv[w[0]] = w[1] if len(w) > 1 else ""
    return kv


def fval(s):
    try:
        return float(s)
    except ValueError:
        return s


def fnum(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return NAN


def method_aliases(cl):
    """name -> alias from the methods table of `chaoslab list` (columns found by the header's names)."""
    out = subprocess.run([cl, "list"], capture_output=True, text=True).stdout.splitlines()
    alias, cols = {}, None
    for line in out:
        w = line.split()
        if w[:2] == ["name", "alias"]:
            cols = w
            continue
        if cols and len(w) >= len(cols) - 1 and w[cols.index("steps")] in ("fixed", "both", "adaptive"):
            alias[w[0]] = w[cols.index("alias")]
    return alias


def display_names(cl, names):
    """The study's methods (attribute methods of /precision, as requested: names or aliases) as
    displayed: the alias where there is one."""
    alias = method_aliases(cl)
    return [alias[n] if alias.get(n, "-") != "-" else n for n in names.split()]


# ==== tables =====================================================================================

class Report:
    def __init__(self, a):
        self.cl, self.dir, self.command = a.cl, a.dir, a.command
        self.tables = os.path.join(a.dir, "tables")
        os.makedirs(self.tables, exist_ok=True)

    def h5(self, path):
        return H5(self.cl, path if os.path.isabs(path) or os.path.exists(path) else os.path.join(self.dir, path))

    def say(self, *parts):
        print(" ".join(str(p) for p in parts), flush=True)

    def table(self, key, title, columns):
        return Table(self, key, title, columns)


class Table:
    """A table printed as aligned text and written as DIR/tables/KEY.md. columns: header names
    (a leading "<" left-aligns the column; the first column is always left-aligned)."""

    def __init__(self, rep, key, title, columns):
        self.rep, self.key, self.title = rep, key, title if isinstance(title, list) else [title]
        self.left = [i == 0 or c.startswith("<") for i, c in enumerate(columns)]
        self.columns = [c.lstrip("<") for c in columns]
        self.rows, self.notes, self.measured = [], [], []

    def add(self, *cells):
        self.rows.append([str(c) for c in cells] + [""] * (len(self.columns) - len(cells)))

    def note(self, *lines):
        self.notes.extend(lines)

    def emit(self):
        w = [max([len(c)] + [len(r[i]) for r in self.rows]) for i, c in enumerate(self.columns)]

        def fmt(cells):
            return "  ".join(c.ljust(w[i]) if self.left[i] else c.rjust(w[i]) for i, c in enumerate(cells)).rstrip()
        print()
        for t in self.title:
            print(t)
        print(fmt(self.columns))
        for r in self.rows:
            print(fmt(r))
        for n in self.notes:
            print(n)
        sys.stdout.flush()
        self.write_md()

    def write_md(self):
        esc = lambda s: s.replace("|", "\\|")
        title = " ".join(t.strip() for t in self.title)
        lines = ["**" + esc(title[3:] if title.startswith("== ") else title) + "**", ""]
        lines.append("| " + " | ".join(esc(c) if c else " " for c in self.columns) + " |")
        lines.append("|" + "|".join(":---" if l else "---:" for l in self.left) + "|")
        for r in self.rows:
            lines.append("| " + " | ".join(esc(c.strip()) for c in r) + " |")
        if self.notes:
            lines.append("")
            lines.extend(n.strip() + "  " for n in self.notes)
        lines += ["", "Command: `" + self.rep.command + "`" +
                  ("; measured: " + "; ".join("`" + m + "`" for m in self.measured) if self.measured else ""), ""]
        with open(os.path.join(self.rep.tables, self.key + ".md"), "w") as f:
            f.write("\n".join(lines))


def f(fmt, *x):
    """printf-style formatting that prints n/a for a missing number instead of failing."""
    try:
        return fmt % x
    except (TypeError, ValueError):
        return "n/a"


def ratio(a, b):
    return a / b if b else NAN


def median3(h):
    """ "median (min..max)" of a run made with --repeat."""
    return f("%.2f (%.2f..%.2f)", h.num("wall_time"), h.num("wall_time_min"), h.num("wall_time_max"))


def cheapest(runs, g, T):
    """The cheapest wall time w1 at error T among the runs with grp == g: the cheapest run whose
    error e meets T, or, lower, the log-log interpolation between two consecutive tolerances tl of
    one method meth whose errors bracket T. Returns (wall or None, which run or pair)."""
    best, where, lg = None, "", math.log
    for r in runs:
        if r["grp"] == g and r["e"] <= T and (best is None or r["w1"] < best):
            best, where = r["w1"], "%s at %.0e" % (r["meth"], r["tl"])
    for r in runs:
        if r["grp"] != g or not r["e"] > T:
            continue
        tighter = [b for b in runs if b["meth"] == r["meth"] and b["tl"] < r["tl"]]
        if not tighter:
            continue
        b = max(tighter, key=lambda b: b["tl"])  # the next tighter tolerance of the same method
        if not b["e"] <= T or b["e"] <= 0:
            continue
        w = math.exp(lg(r["w1"]) + (lg(T) - lg(r["e"])) * (lg(b["w1"]) - lg(r["w1"])) / (lg(b["e"]) - lg(r["e"])))
        if best is None or w < best:
            best, where = w, "%s between %.0e and %.0e" % (r["meth"], r["tl"], b["tl"])
    return best, where


def tolkey(x):
    return "%.6g" % x


# ==== chapter 2: Fig 2.6 =========================================================================

def report_ch2(rep, a):
    out = rep.dir
    kb = read_kv(os.path.join(out, "bench_rhs.txt"))
    sc = read_kv(os.path.join(out, "scipy.txt")) if a.scipy else {}
    t = rep.table("ch2_rhs", "== RHS cost (tests/bench_rhs.c: tight loop over the states of the dop853 orbit)",
                  ["call", "ns", "min ns"])
    t.add("cl_model_rhs", kb.get("rhs_ns", "n/a"), kb.get("rhs_ns_min", "n/a"))
    t.add("sys->rhs", kb.get("sys_rhs_ns", "n/a"), kb.get("sys_rhs_ns_min", "n/a"))
    t.add("N_Vector callback", kb.get("sundials_rhs_ns", "n/a"), kb.get("sundials_rhs_ns_min", "n/a"))
    t.add("dependent chain", kb.get("rhs_chain_ns", "n/a"), kb.get("rhs_chain_ns_min", "n/a"))
    if a.scipy:
        t.add("Python RHS (scipy)", sc.get("py_rhs_ns", "n/a"), "")
    t.note("calls %s x %s repetitions (median and min of the repetitions)" % (kb.get("calls", "?"), kb.get("reps", "?")))
    t.measured.append("bench_rhs %s %s %s" % (kb.get("calls", "?"), kb.get("reps", "?"), os.path.join(out, "dop853.txt")))
    t.emit()

    rhs = fnum(kb.get("rhs_ns"))
    title = "== Fig 2.6 workload: t = 0..40 s, 1001 outputs, IC [1.82, 0, pi, 0], rtol = atol = 1e-10"
    cols = ["chaoslab", "wall ms", "RHS evals", "RHS ns", "evals*ns", "overhead", "RHS %", "max|dE/E0|"]
    if a.scipy:
        cols += ["scipy ms", "nfev", "scipy max|dE/E0|", "scipy/cl"]
    t = rep.table("ch2_runs", title, cols)
    tw = rep.table("ch2_walls", "== chaoslab wall times, Fig 2.6 workload (median of the round medians; min and max over all runs)",
                   ["chaoslab", "median ms", "min ms", "max ms"])
    ta = rep.table("ch2_accuracy", ["== accuracy side by side (state err = max |y - y_ref| over the 1001 outputs and 4 components,",
                                    "   y_ref = scipy DOP853 at rtol = atol = 1e-13; wall times compare only at similar accuracy)"],
                   ["chaoslab", "<scipy", "steps", "att", "max|dE/E0|", "state err", "scipy nfev", "scipy max|dE/E0|", "scipy state err"])
    runs, sw, serr = [], {}, {}
    for r in a.runs.split():
        name, meth, _ = r.split(":")
        h = rep.h5(name + ".h5")
        with open(os.path.join(out, name + ".walls")) as fw:
            rounds = [[float(x) for x in line.split()] for line in fw if line.strip()]
        wall = statistics.median([x[0] for x in rounds]) * 1e3
        wmin, wmax = min(x[1] for x in rounds) * 1e3, max(x[2] for x in rounds) * 1e3
        nfe, dE = h.num("rhs_evals"), h.num("max_energy_error")
        rhs_ms = nfe * rhs * 1e-6
        over = ratio(wall, rhs_ms)
        cells = [name, f("%.2f", wall), f("%d", nfe), f("%.1f", rhs), f("%.2f", rhs_ms), f("%.2f", over),
                 f("%.1f%%", 100 / over), f("%.2e", dE)]
        sm = {"dop853": "DOP853", "rk45": "RK45"}[meth]
        if a.scipy:
            s_ms = fnum(sc.get("scipy.%s.wall_ms" % sm))
            cells += [f("%.1f", s_ms), f("%d", fnum(sc.get("scipy.%s.nfev" % sm))),
                      f("%.2e", fnum(sc.get("scipy.%s.max_energy_error" % sm))), f("%.1fx", s_ms / wall)]
            cerr = fnum(sc.get("traj.%s.state_err" % name))
            ta.add(name, sm, f("%d", h.num("steps")), f("%d", h.num("step_attempts")), f("%.2e", dE), f("%.2e", cerr),
                   f("%d", fnum(sc.get("scipy.%s.nfev" % sm))), f("%.2e", fnum(sc.get("scipy.%s.max_energy_error" % sm))),
                   f("%.2e", fnum(sc.get("scipy.%s.state_err" % sm))))
            runs.append((name, wall, cerr))
            sw[sm], serr[sm] = s_ms, fnum(sc.get("scipy.%s.state_err" % sm))
        t.add(*cells)
        tw.add(name, f("%.2f", wall), f("%.2f", wmin), f("%.2f", wmax))
        t.measured.append("chaoslab run %s --set integrator.method=%s --set integrator.outputs=%s --repeat %s"
                          % (os.path.join(out, "fig2_6_precise.ini"), meth, r.split(":")[2], a.repeat))
    t.note("overhead = wall / (RHS evals x RHS ns): how many times the bare RHS work the run takes;",
           "RHS % = its inverse. RHS ns: cl_model_rhs in a tight loop over the orbit's states.",
           "wall ms: median of %s interleaved rounds, each the median of --repeat %s" % (a.rounds, a.repeat))
    t.emit()
    tw.emit()
    if not a.scipy:
        return
    ta.emit()
    te = rep.table("ch2_equal_accuracy", "== equal-accuracy view: each scipy method against the fastest chaoslab run whose state err is no larger",
                   ["scipy", "scipy ms", "scipy state err", "<chaoslab", "chaoslab ms", "chaoslab state err", "scipy/cl"])
    for sm in sw:
        ok = [r for r in runs if r[2] <= serr[sm]]
        if ok:
            b = min(ok, key=lambda r: r[1])
            te.add(sm, f("%.1f", sw[sm]), f("%.2e", serr[sm]), b[0], f("%.2f", b[1]), f("%.2e", b[2]), f("%.1fx", sw[sm] / b[1]))
        else:
            te.add(sm, f("%.1f", sw[sm]), f("%.2e", serr[sm]), "no chaoslab run here is as accurate")
    te.note("reference check: chaoslab dop853 at 1e-13 (exact outputs) vs the scipy 1e-13 reference: %s"
            " (max |dy|; the floor for the state errors above)" % sc.get("traj.ref13.state_err", "n/a"),
            "scipy timing: median of %s runs after one warm-up, time.perf_counter around solve_ivp;"
            " Python RHS written by hand from thesis eqs. 1.6-1.7 (math module), args= like the thesis's dSdt." % a.py_runs)
    te.emit()


# ==== precision: Fig 2.8 as a work-precision study ===============================================

def precision_rows(rep, h5):
    names = display_names(rep.cl, h5.attr("/precision/methods"))
    rows = h5.table("/precision")
    for r in rows:
        r["name"] = names[int(r["method_index"])]
    return rows


def report_check_tol(a):
    """The dop853 row to recompute: at 1e-10 where there is one, else the method's last row."""
    h = H5(a.cl, a.file)
    last = None
    for r in precision_rows(argparse.Namespace(cl=a.cl), h):
        if r["name"] != "dop853":
            continue
        last = r
        if r["tol_or_dt"] == 1e-10:
            break
    if last:
        print("%.17g %.17g" % (last["tol_or_dt"], last["err_max"]))


def report_precision(rep, a):
    out = rep.dir
    h = rep.h5(a.h5)
    rows = precision_rows(rep, h)
    ref = h.num("/precision/reference_error")
    horizon = h.attr("/precision/horizon")
    t = rep.table("precision_study", "== Fig 2.6 work-precision study (chaoslab precision, exact outputs)",
                  ["<method", "<tol / dt", "wall ms", "min ms", "max ms", "floor ms", "RHS", "steps", "rejected", "err_max",
                   "err_end", "|dE/E0|"])
    for r in rows:
        t.add(r["name"], ("%g" if r["fixed"] else "%.1e") % r["tol_or_dt"], f("%.3f", r["wall"] * 1e3),
              f("%.3f", r["wall_min"] * 1e3), f("%.3f", r["wall_max"] * 1e3), f("%.3f", r["floor"] * 1e3), f("%d", r["rhs_evals"]),
              f("%d", r["steps"]), f("%d", r["rejected"]), f("%.2e", r["err_max"]) + (" " if r["resolved"] else "*"),
              f("%.2e", r["err_end"]), f("%.2e", r["max_energy_error"]))
    t.note("(* not resolved: below the reference's own error %.2e.) Errors: max over the outputs and components up to t = %s s;"
           " floor = RHS evaluations x the cost of one in a tight loop" % (ref, horizon))
    t.measured.append("chaoslab precision %s --tols %s --repeat %s" % (a.scene, a.tols, a.repeat))
    # chaoslab precision's own output (printed by the driver) is this table: written, not printed again
    t.write_md()
    rep.say("   table: %s" % os.path.join(rep.tables, t.key + ".md"))
    if not a.scipy:
        rep.say("(no python: chaoslab's study only)")
        return
    ps = read_kv(os.path.join(out, "scipy_precision.txt"))
    pt = read_table(os.path.join(out, "scipy_precision_table.txt"))
    rep.say("   common reference: chaoslab dop853 at rtol = atol = 1e-13, exact outputs (%s), the study's:"
            % os.path.join(out, "precision_ref.txt"))
    if a.check_tol:
        chk_tol = float(a.check_tol)
        chk = next((r["err_max"] for r in rows if r["name"] == "dop853" and r["tol_or_dt"] == chk_tol), NAN)
        got = fnum(ps.get("check.dop853.err_max"))
        same = abs(got - chk) <= 1e-6 * chk
        rep.say("   dop853 at %g recomputed by chaoslab run: err_max %s against it, the study's /precision row %.6e (%s)"
                % (chk_tol, ps.get("check.dop853.err_max", "n/a"), chk,
                   "equal: the same reference" if same else "DIFFERENT: not the study's reference"))
        rep.say("   scipy DOP853 at 1e-13 against it: err_max %s (the two tools' 1e-13 solutions differ by this);"
                " the study's reference error |dop853 - gsl_rk8pd| %.2e; errors up to t = %s s"
                % (ps.get("ref.scipy13_err_max", "n/a"), ref, horizon))

    cl = {(r["name"], tolkey(r["tol_or_dt"])): r for r in rows}
    t = rep.table("precision_scipy", ["== Fig 2.6 work-precision, the thesis's tools beside chaoslab: scipy solve_ivp (t_eval, Python RHS) and chaoslab's",
                                      "   same method at the same rtol = atol (exact outputs); wall ms = median; err = max |y - y_ref| over outputs and components"],
                  ["scipy", "<tol", "scipy wall ms", "nfev", "scipy err", "<chaoslab", "chaoslab wall ms", "RHS", "chaoslab err",
                   "wall sc/cl", "err sc/cl"])
    for s in pt:
        m = s["name"].lower()
        c = cl.get((m, tolkey(s["tol"])))
        cells = [s["name"], "%.0e" % s["tol"], f("%.2f", s["wall_ms"]), f("%d", s["rhs_evals"]), f("%.2e", s["err_max"])]
        if c:
            cw = c["wall"] * 1e3
            cells += [m, f("%.2f", cw), f("%d", c["rhs_evals"]), f("%.2e", c["err_max"]) + ("*" if c["err_max"] <= ref else " "),
                      f("%.3gx", s["wall_ms"] / cw), f("%.3gx", s["err_max"] / c["err_max"] if c["err_max"] > 0 else 0)]
        else:
            cells += [m, "(not in the study)"]
        t.add(*cells)
    t.note("(* below the reference error: not resolved. SUNDIALS's DOP853 estimates its error with the 5th-order embedding",
           " alone, scipy's with Hairer's 5th/3rd-order combination: at the same tolerance chaoslab is more accurate.)")
    t.measured.append("bench/bench_thesis_precision.py --tols %s --methods RK45,DOP853 --runs %s" % (a.tols, a.py_runs))
    t.emit()

    runs = [dict(grp="cl", meth=r["name"], tl=r["tol_or_dt"], w1=r["wall"] * 1e3, e=r["err_max"], r=r["rhs_evals"]) for r in rows]
    runs += [dict(grp="sc", meth="scipy " + s["name"], tl=s["tol"], w1=s["wall_ms"], e=s["err_max"], r=s["rhs_evals"]) for s in pt]
    t = rep.table("precision_cheapest", "== cheapest run per error target (median wall time; a run counts where its err_max <= the target)",
                  ["target", "<chaoslab cheapest", "chaoslab wall ms", "chaoslab err", "RHS", "<scipy cheapest", "scipy wall ms",
                   "scipy err", "nfev", "wall sc/cl", "RHS sc/cl"])
    ti = rep.table("precision_interpolated", ["== cheapest run per error target, interpolated to the target (log-log between the two tolerances whose",
                                              "   errors bracket it, per method; the tolerances are a factor 100 apart, so a run that just misses the target costs the next one)"],
                   ["target", "chaoslab ms", "<chaoslab run", "scipy ms", "<scipy run", "sc/cl"])
    for T in [float(x) for x in a.targets.split()]:
        if T <= ref:
            t.add("%.0e" % T, "below the reference error %.1e: not measurable" % ref)
            continue
        best = {}
        for g in ("cl", "sc"):
            ok = [r for r in runs if r["grp"] == g and r["e"] <= T]
            best[g] = min(ok, key=lambda r: r["w1"]) if ok else None
        cells = ["%.0e" % T]
        for g in ("cl", "sc"):
            b = best[g]
            cells += ["%s at %.0e" % (b["meth"], b["tl"]), f("%.2f", b["w1"]), f("%.2e", b["e"]), f("%d", b["r"])] if b \
                else ["none reaches it", "", "", ""]
        if best["cl"] and best["sc"]:
            cells += [f("%.0fx", best["sc"]["w1"] / best["cl"]["w1"]), f("%.2fx", best["sc"]["r"] / best["cl"]["r"])]
        t.add(*cells)
        wa, ia = cheapest(runs, "cl", T)
        wb, ib = cheapest(runs, "sc", T)
        if wa and wb:
            ti.add("%.0e" % T, f("%.2f", wa), ia, f("%.2f", wb), ib, f("%.0fx", wb / wa))
    t.emit()
    ti.note("scipy timing: time.perf_counter around solve_ivp, median of %s rounds over all (method, tol) after one warm-up each;" % a.py_runs,
            "   chaoslab: median of %s interleaved repeats. chaoslab stops at every output time (exact outputs), so below" % a.repeat,
            "   about 1000 steps over 40 s (loose tolerances) its cost is set by the output grid; scipy fills t_eval from its dense output.")
    ti.emit()


def report_sci(a):
    x = float(a.x)
    if x <= 0:
        print(a.x)
        return
    e = int(math.log(x) / math.log(10))
    if 10.0 ** e > x:
        e -= 1
    print("%.1f×10^{%d}" % (x / 10.0 ** e, e))


# ==== goal: the default ARKODE path against GSL rk8pd at equal measured error ====================

def report_goal(rep, a):
    want = a.methods.split(",")
    for spec in a.study:
        name, scene, tols, reps = spec.split(":")
        h = rep.h5("goal_%s.h5" % name)
        names = h.attr("/precision/methods").split()
        rows = h.table("/precision")
        runs = [dict(grp=names[int(r["method_index"])], meth=names[int(r["method_index"])], tl=r["tol_or_dt"],
                     w1=r["wall"] * 1e3, e=r["err_max"], res=r["resolved"]) for r in rows]
        cols = ["gsl tol", "gsl err", "gsl ms"]
        for m in want:
            cols += [m + " ms", "ratio"]
        t = rep.table("goal_" + name, "== goal, %s: %s and GSL rk8pd at equal measured error (%s)"
                      % (name, " and ".join(want), scene), cols)
        for r in runs:
            if r["meth"] != "gsl_rk8pd":
                continue
            cells = ["%.0e" % r["tl"], "%.2e" % r["e"], f("%.3f", r["w1"])]
            for m in want:
                c, _ = cheapest(runs, m, r["e"])
                if not r["res"]:
                    cells += ["(not resolved)", ""]
                elif c is None:
                    cells += ["(out of range)", ""]
                else:
                    cells += [f("%.3f", c), f("%.2fx", c / r["w1"])]
            t.add(*cells)
        t.note("ratio = the ARKODE method's wall time interpolated along its curve at GSL's error / GSL's (< 1: ARKODE faster);",
               "the default method is %s." % default_method(rep.cl))
        t.measured.append("chaoslab precision %s --methods %s,gsl_rk8pd --tols %s --repeat %s" % (scene, a.methods, tols, reps))
        t.emit()


def default_method(cl):
    r = subprocess.run([cl, "run", "--help"], capture_output=True, text=True)
    for line in r.stdout.splitlines():
        w = line.split()
        if len(w) > 3 and w[0] == "integrator.method":
            return w[3]
    return "vern98"


# ==== chapter 3: Figs 3.7 and 3.10 ===============================================================

def section_diff(cl, a, b):
    """max |d t|, |d theta|, |d theta_dot| between the /section points of two runs (None when the
    numbers of points differ)."""
    ra, rb = H5(cl, a).table("/section"), H5(cl, b).table("/section")
    if len(ra) != len(rb):
        return None
    return [max([abs(x[k] - y[k]) for x, y in zip(ra, rb)] + [0.0]) for k in ("t", "theta", "theta_dot")]


def report_ch3_accurate(a):
    p = read_kv(a.kv)
    d = section_diff(a.cl, a.ref, a.run)
    if d is None:
        sys.exit(1)
    ok = (H5(a.cl, a.run).num("max_energy_error") <= fnum(p.get("fig37.step_energy_error")) and
          d[1] <= fnum(p.get("fig37.cl_vs_refined.theta.max")) and d[2] <= fnum(p.get("fig37.cl_vs_refined.theta_dot.max")))
    sys.exit(0 if ok else 1)


def rhsname(r):
    return {"thesis": "scipy, thesis's RHS (sympy)", "math": "scipy, hand-written RHS"}.get(r, "scipy, " + r)


def report_ch3(rep, a):
    p = read_kv(os.path.join(rep.dir, "scipy_ch3.txt")) if a.python else {}
    h37, h1, hn = rep.h5(a.h37), rep.h5(a.h310_1), rep.h5(a.h310_n)
    rhsl = p.get("rhs_list", "").split(",") if a.python else []
    nsec = lambda h, d: len(h.table(d))
    cols = ["", "wall s", "steps", "RHS evals", "<crossings"]
    t = rep.table("ch3_fig3_7", ["== Fig 3.7 workload: Poincare section gamma = 0 upward, gamma(0) = 1.4 (the thesis's",
                                 "   Fig 3.8; its Fig 3.7 is gamma(0) = 1.8), theta(0) = pi, t = 0..10000 s, DOP853 rtol = atol = 1e-13"], cols)
    t.add("chaoslab, 1 thread", median3(h37), h37.attr("steps"), h37.attr("rhs_evals"),
          "%d up (%s both ways)" % (nsec(h37, "/section"), h37.attr("crossings_found")))
    t.measured.append("chaoslab run %s --threads 1 --repeat %s" % (os.path.join(rep.dir, "fig3_7_section.ini"), a.repeat))
    cl37 = h37.num("wall_time")
    if a.python:
        X = "" if p.get("fig37.scale") == "1.000000" else "e"
        for r in rhsl:
            t.add(rhsname(r), f("%.1f", fnum(p.get("fig37.%s.wall_s_full" % r))) + X, p.get("fig37.steps_full", "") + X,
                  p.get("fig37.%s.nfev_full" % r, "") + X, p.get("fig37.%s.crossings_full" % r, "") + X)
        t.measured.append("bench/bench_thesis_ch3.py --fig37-span %s --fig310-step %s" % (a.py_span, a.py_step))
        if X:
            t.note("e = extrapolated linearly (x %s) from Python's measured 0..%s s, the first %s samples of the thesis's 1000000"
                   % (p.get("fig37.scale"), p.get("fig37.span"), p.get("fig37.samples")))
        t.note("scipy steps: scipy.integrate.DOP853 stepped by hand over the same span (solve_ivp does not report them);"
               " its nfev includes 3 extra evaluations per step for the dense output t_eval needs")
        for r in rhsl:
            pw = fnum(p.get("fig37.%s.wall_s_full" % r))
            t.note("speed vs %s: %s of its time" % (rhsname(r), f("%.1fx faster; chaoslab needs %.2f %%", pw / cl37, 100 * cl37 / pw)))
        if X:
            h37s = rep.h5(a.h37s)
            cls = h37s.num("wall_time")
            line = "measured on the same 0..%s s, no extrapolation: chaoslab %s s" % (a.py_span, f("%.3f", cls))
            for r in rhsl:
                pw = fnum(p.get("fig37.%s.wall_s" % r))
                line += "; %s %s s (%s)" % (rhsname(r), p.get("fig37.%s.wall_s" % r), f("%.1fx", pw / cls))
            t.note(line)
        ac = p.get("fig37.accuracy_rhs", "")
        g = lambda k: p.get(k, "n/a")
        t.note("crossings over 0..%s s: chaoslab %s upward; the thesis's rule (gamma[i]*gamma[i+1] < 0 and gamma_dot[i] > 0) %s points,"
               " of which %s downward crossings (grazing passes) taken as upward; %s in the same sample interval as a chaoslab crossing;"
               " chaoslab crossings without a thesis point: %s (%s with the sign change but gamma_dot < 0 at the sample before,"
               " %s with no sign change: down and up again within one sample interval)"
               % (g("fig37.span"), g("fig37.cl.crossings"), g("fig37.%s.crossings" % ac), g("fig37.thesis_down"), g("fig37.matched"),
                  g("fig37.unmatched_cl"), g("fig37.missed_gamma_dot_test"), g("fig37.missed_no_sign_change")))
        t.note("tolerance: at the same rtol = atol chaoslab takes %sx scipy's steps (SUNDIALS's DOP853 estimates the error with the"
               " 5th-order embedding alone, scipy with Hairer's combined 5th/3rd-order estimate), and is correspondingly more accurate"
               " (energy below)" % f("%.1f", h37.num("steps") / fnum(p.get("fig37.steps_full"))))
        t.note("accuracy: the thesis plots the sample before the sign change: |gamma| there max %s, median %s; off the crossing"
               " (refined on the same scipy orbit) by |d theta| max %s, median %s, |d theta_dot| max %s, median %s"
               % (g("fig37.gamma_at_point.max"), g("fig37.gamma_at_point.median"), g("fig37.thesis_vs_refined.theta.max"),
                  g("fig37.thesis_vs_refined.theta.median"), g("fig37.thesis_vs_refined.theta_dot.max"),
                  g("fig37.thesis_vs_refined.theta_dot.median")))
        t.note("          chaoslab: /section max_residual %s (max |gamma| at its points: the Henon step lands on gamma = 0 exactly);"
               " its points vs scipy's crossings refined by root finding (solve_ivp events, 1e-13) from the sample before:"
               " |dt| max %s, |d theta| max %s, |d theta_dot| max %s, median %s (two 1e-13 integrations over %s s)"
               % (h37.attr("/section/max_residual"), g("fig37.cl_vs_refined.t.max"), g("fig37.cl_vs_refined.theta.max"),
                  g("fig37.cl_vs_refined.theta_dot.max"), g("fig37.cl_vs_refined.theta_dot.median"), g("fig37.span")))
        t.note("          energy: chaoslab max |dE/E0| %s at its crossings over 10000 s; scipy %s at its step ends, %s at the samples,"
               " over 0..%s s" % (f("%.2e", h37.num("max_energy_error")), g("fig37.step_energy_error"), g("fig37.max_energy_error"),
                                  g("fig37.span")))
        if a.eq_tol:
            he = rep.h5(a.eq_h5)
            d = section_diff(rep.cl, rep.h5(a.h37s).path, he.path)
            line = ("equal-accuracy view (0..%s s): chaoslab at rtol = atol = %s, the loosest of %s at least as accurate as scipy at"
                    " 1e-13: max |dE/E0| %s at its crossings (scipy %s); its points off chaoslab's 1e-13 points by |d theta| %.3e,"
                    " |d theta_dot| %.3e (scipy's 1e-13 points: %s, %s); %s s, %s steps"
                    % (a.py_span, a.eq_tol, a.eq_tried, f("%.2e", he.num("max_energy_error")), g("fig37.step_energy_error"),
                       d[1], d[2], g("fig37.cl_vs_refined.theta.max"), g("fig37.cl_vs_refined.theta_dot.max"),
                       f("%.3f", he.num("wall_time")), he.attr("steps")))
            for r in rhsl:
                pw = fnum(p.get("fig37.%s.wall_s" % r))
                line += "; %s %s" % (rhsname(r), f("%.1fx, %.2f %%", pw / he.num("wall_time"), 100 * he.num("wall_time") / pw))
            t.note(line)
    else:
        t.note("(no python: chaoslab only)")
    t.emit()

    t = rep.table("ch3_fig3_10", ["== Fig 3.10 workload: bifurcation diagram, gamma(0) = 0, 0.01, ..., 3.14 (315 members), theta(0) = pi,",
                                  "   t = 0..40 s, first 20 % dropped, gamma_dot at every crossing of theta_dot = 0, DOP853 rtol = atol = 1e-10"], cols)
    t.add("chaoslab, 1 thread", median3(h1), h1.attr("steps"), h1.attr("rhs_evals"),
          "%d after the transient (%s in all)" % (nsec(h1, "/bifurcation"), h1.attr("crossings_found")))
    multi = os.path.abspath(hn.path) != os.path.abspath(h1.path)
    if multi:
        t.add("chaoslab, %s threads" % hn.attr("threads"), median3(hn), hn.attr("steps"), hn.attr("rhs_evals"), str(nsec(hn, "/bifurcation")))
    t.measured.append("chaoslab run %s --threads 1 --repeat %s" % (os.path.join(rep.dir, "fig3_10_bifurcation.ini"), a.repeat_310))
    cl1, cln = h1.num("wall_time"), hn.num("wall_time")
    if a.python:
        X = "" if p.get("fig310.members") == "315" else "e"
        for r in rhsl:
            t.add(rhsname(r), f("%.1f", fnum(p.get("fig310.%s.wall_s_full" % r))) + X, p.get("fig310.steps_full", "") + X,
                  p.get("fig310.%s.nfev_full" % r, "") + X, p.get("fig310.%s.crossings_full" % r, "") + X)
        t.measured.append("bench/bench_thesis_ch3.py --fig37-span %s --fig310-step %s" % (a.py_span, a.py_step))
        lst = "range(0, 3.14, %s)" % a.py_step
        if X:
            t.note("e = extrapolated linearly (x %s) from Python's measured %s members gamma(0) = %s of the 315"
                   % (p.get("fig310.scale"), a.nsub, lst))
        for r in rhsl:
            pw = fnum(p.get("fig310.%s.wall_s_full" % r))
            line = "speed vs %s: 1 thread %s of its time" % (rhsname(r), f("%.1fx faster, %.2f %%", pw / cl1, 100 * cl1 / pw))
            if multi:
                line += "; %s threads %s" % (a.threads, f("%.1fx, %.2f %%", pw / cln, 100 * cln / pw))
            t.note(line)
        if X:
            cls = rep.h5(a.h310s).num("wall_time")
            line = "measured on the same %s members, no extrapolation: chaoslab 1 thread %s s" % (a.nsub, f("%.3f", cls))
            for r in rhsl:
                pw = fnum(p.get("fig310.%s.wall_s" % r))
                line += "; %s %s s (%s)" % (rhsname(r), p.get("fig310.%s.wall_s" % r), f("%.1fx", pw / cls))
            t.note(line)
        ac = p.get("fig310.accuracy_rhs", "")
        g = lambda k: p.get(k, "n/a")
        t.note("crossings of the %s members after the transient: chaoslab %s; the thesis's sign changes %s; members with equal counts %s of %s"
               % (a.nsub, g("fig310.cl.crossings"), g("fig310.%s.crossings" % ac), g("fig310.cl.members_equal_count"), a.nsub))
        t.note("accuracy: the thesis plots gamma_dot at the sample after the sign change: |theta_dot| there max %s, median %s;"
               " its gamma_dot is off the crossing's (refined on the same scipy orbit) by max %s, median %s"
               % (g("fig310.theta_dot_at_point.max"), g("fig310.theta_dot_at_point.median"),
                  g("fig310.thesis_vs_refined.gamma_dot.max"), g("fig310.thesis_vs_refined.gamma_dot.median")))
        t.note("          chaoslab: /bifurcation max_residual %s (max |theta_dot| at its points); per member with equal counts,"
               " max |d gamma_dot| vs scipy's refined crossings: median %s, within 1e-6 for %s of %s members (in the others the"
               " two 1e-10 orbits separate: chaos)" % (h1.attr("/bifurcation/max_residual"), g("fig310.cl_vs_refined.gamma_dot_member_max.median"),
                                                      g("fig310.cl.members_agree_1e-6"), g("fig310.cl.members_equal_count")))
        t.note("          energy: chaoslab max |dE/E0| %s at the crossings of all members" % f("%.2e", h1.num("max_energy_error")))
        t.note("python timing: one run each, time.perf_counter around solve_ivp plus the thesis's crossing detection;"
               " thesis's RHS = Appendix A.2's sympy-lambdified dSdt (what the thesis ran), hand-written = math-module RHS (a faster Python).")
    else:
        t.note("(no python: chaoslab only)")
    t.emit()


# ==== Lyapunov: Fig 3.6 ==========================================================================

CFGLABEL = {"mle1": "tangent, 1 exponent", "spec4": "tangent, 4 exponents", "two": "two_trajectory",
            "two_rk45": "two_trajectory, rk45"}


def pyname(r):
    rhs, meth = r.split(":")
    return "scipy %s, %s" % (meth, "thesis's RHS (sympy)" if rhs == "thesis" else "hand-written RHS")


def report_lyap(rep, a):
    th, long_t = int(a.threads), a.long_t
    cfgs = [c.split(":")[0] for c in a.cfgs.split()]
    tlist = ["100", long_t]
    lh = lambda n, T, t, tag="": rep.h5("lyap_%s_T%s_t%s%s.h5" % (n, T, t, tag))
    t = rep.table("lyap_runs", ["== Fig 3.6 workload: maximal Lyapunov exponent, gamma(0) = 0, 0.1, ..., 3.1 (32 members), theta(0) = pi,",
                                "   renormalised every tau = 0.1 s (the thesis's), delta0 = 1e-8 (two_trajectory), basis random (seed 1; the thesis: randn), rtol = atol = 1e-10"],
                  ["chaoslab (dop853 unless noted)", "T s", "thr", "wall s median (min..max)", "ms/member", "speedup", "steps", "RHS evals"])

    def row(h, label, T, base=None):
        w = h.num("wall_time")
        t.add(label, T, h.attr("threads"), median3(h), f("%.2f", 1e3 * w / h.num("members")),
              f("%.2fx", base.num("wall_time") / w) if base else "-", h.attr("steps"), h.attr("rhs_evals"))
    for T in tlist:
        for n in cfgs:
            row(lh(n, T, 1), CFGLABEL[n], T)
            if th > 1:
                row(lh(n, T, th), CFGLABEL[n], T, lh(n, T, 1))
    row(lh("two_rk45", 100, 1), CFGLABEL["two_rk45"] + " (thesis's RK)", "100")
    t.measured.append("chaoslab run %s --set time.end=T --set lyapunov.exponents=K --set lyapunov.method=M --threads N --repeat %s"
                      % (os.path.join(rep.dir, "fig3_6_lyapunov.ini"), a.repeat))
    t.note("ms/member = wall / 32 (with %d threads: the sweep's wall time shared out, not one member's latency);"
           " speedup = 1-thread wall / %d-thread wall" % (th, th))
    line = "T = %s vs T = 100, 1 thread:" % long_t
    for n in cfgs:
        line += " %s %s;" % (CFGLABEL[n], f("%.2fx", lh(n, long_t, 1).num("wall_time") / lh(n, 100, 1).num("wall_time")))
    t.note(line.rstrip(";") + " (time is linear in T: %gx expected)" % (float(long_t) / 100))
    if th > 1:
        differ = [n + "_T" + T for T in tlist for n in cfgs if lh(n, T, 1).dump("/lyapunov") != lh(n, T, th).dump("/lyapunov")]
        t.note("determinism: /lyapunov identical on 1 and %d threads for every run above" % th if not differ else
               "determinism: /lyapunov DIFFERS between 1 and %d threads for: %s" % (th, " ".join(differ)))
    try:
        with open("/proc/loadavg") as fl:
            load = " ".join(fl.read().split()[:3])
    except OSError:
        load = "?"
    t.note("loadavg now %s: with other processes busy, the %d-thread speedup is below %d" % (load, th, th))
    t.emit()
    if not a.python:
        return

    pl = read_kv(os.path.join(rep.dir, "scipy_lyap.txt"))
    g = lambda k: pl.get(k, "n/a")
    pruns, pidx = pl.get("runs", "").split(","), pl.get("members", "").split(",")
    npm = len(pidx)
    X = "" if npm == 32 else "e"
    t = rep.table("lyap_python", "== Fig 3.6, the thesis's loop (Appendix A.2: two solve_ivp calls per 0.1 s, t_eval = [t1], rtol = atol = 1e-10,"
                  " no method= so RK45; perturbation delta0 * randn(4), np.random.seed(%s)), T = 100, one run per member" % g("seed"),
                  ["python"] + ["g0=%s s" % g("gamma0." + i) for i in pidx] + ["s/member", "32 members s", "nfev/mbr"])
    for r in pruns:
        k = "lyap." + r.replace(":", ".")
        nf = sum(int(fnum(pl.get("%s.%s.nfev" % (k, i), "0"))) for i in pidx)
        t.add(pyname(r), *([g("%s.%s.wall_s" % (k, i)) for i in pidx] + [g(k + ".per_member_s"), g(k + ".full_s") + X, nf // npm]))
    if X:
        t.note("e = extrapolated: 32 x the mean time of the %d members computed (gamma(0) = %s), not measured" % (npm, a.py_members))
    r0 = pruns[0].replace(":", ".")
    t.note("solve_ivp calls per member: %s (2 per 0.1 s interval, each restarting the integrator with a fresh initial-step estimate);"
           " nfev/mbr = RHS evaluations per member, both trajectories" % g("lyap.%s.%s.calls" % (r0, pidx[0])))
    t.measured.append("bench/bench_thesis_lyap.py --members %s --runs %s" % (a.py_members, a.py_runs))
    t.emit()

    two1, rk, tan1 = lh("two", 100, 1), lh("two_rk45", 100, 1), lh("mle1", 100, 1)
    cols = ["python", "vs two_trajectory 1 thread"] + (["vs two_trajectory %d threads" % th] if th > 1 else []) + \
        ["vs two_trajectory rk45 1 thread", "vs tangent 1 exponent 1 thread"]
    t = rep.table("lyap_speed", "== speed ratios, whole 32-member sweep at T = 100 (python%s / chaoslab)" % (" extrapolated" if X else ""), cols)
    for r in pruns:
        pw = fnum(pl.get("lyap.%s.full_s" % r.replace(":", ".")))
        cells = [pyname(r), f("%.0fx", pw / two1.num("wall_time"))]
        if th > 1:
            cells.append(f("%.0fx", pw / lh("two", 100, th).num("wall_time")))
        t.add(*(cells + [f("%.0fx", pw / rk.num("wall_time")), f("%.0fx", pw / tan1.num("wall_time"))]))
    h2s, h2rks, h1s = lh("two", 100, 1, "_subset"), lh("two_rk45", 100, 1, "_subset"), lh("mle1", 100, 1, "_subset")
    line = "measured on the same %d members, no extrapolation (1 thread): chaoslab two_trajectory %s s, rk45 %s s, tangent %s s" \
        % (npm, f("%.3f", h2s.num("wall_time")), f("%.3f", h2rks.num("wall_time")), f("%.3f", h1s.num("wall_time")))
    for r in pruns:
        pw = fnum(pl.get("lyap.%s.wall_s" % r.replace(":", ".")))
        line += "; %s %s s (%s)" % (pyname(r), g("lyap.%s.wall_s" % r.replace(":", ".")),
                                    f("%.0fx / %.0fx / %.0fx", pw / h2s.num("wall_time"), pw / h2rks.num("wall_time"), pw / h1s.num("wall_time")))
    t.note(line + " (ratios vs two_trajectory / rk45 / tangent)")
    t.emit()

    t = rep.table("lyap_mle", ["== MLE lambda_1 +- error_1 (1/s) at T = 100 (errors computed alike: max of the standard error of 10 block means and",
                               "   |lambda(T) - lambda(T/2)|; the thesis's loop through the same formula on its log growths)"],
                  [""] + ["gamma(0) = %s" % g("gamma0." + i) for i in pidx])
    pm = lambda m, e: f("%.4f +- %.4f", fnum(m), fnum(e))
    for r in pruns:
        k = "lyap." + r.replace(":", ".")
        t.add("python " + pyname(r), *[pm(pl.get("%s.%s.mle" % (k, i)), pl.get("%s.%s.err" % (k, i))) for i in pidx])
    for key, label in (("two", "chaoslab two_trajectory"), ("two_rk45", "chaoslab two_trajectory, rk45"),
                       ("tangent", "chaoslab tangent, 1 exponent"), ("spec4", "chaoslab tangent, 4 exponents (lambda_1)"),
                       ("twoL", "chaoslab two_trajectory, T = %s" % long_t), ("tangentL", "chaoslab tangent, T = %s" % long_t)):
        t.add(label, *[pm(pl.get("cl.%s.%s.mle" % (key, i)), pl.get("cl.%s.%s.err" % (key, i))) for i in pidx])
    t.emit()

    t = rep.table("lyap_difference", "== thesis's loop (%s) - chaoslab two_trajectory at T = 100, |difference| against chaoslab's error_1"
                  % pyname(pruns[0]), ["gamma(0)", "<kind", "|d|", "|d| / error_1", "error_1", "<verdict"])
    for i in pidx:
        g0 = fnum(pl.get("gamma0." + i))
        d = abs(fnum(pl.get("lyap.%s.%s.mle" % (r0, i))) - fnum(pl.get("cl.two.%s.mle" % i)))
        ce = fnum(pl.get("cl.two.%s.err" % i))
        kind = "regular" if g0 <= 1.80000001 else "chaotic"
        t.add(pl.get("gamma0." + i), kind + " per the thesis's Figs 3.4/3.10", f("%.4f", d), f("%.2f", d / ce), f("%.4f", ce),
              ("within" if d <= ce else "outside") +
              (" (chaotic: finite-time estimates along different trajectories, which separate within ~40 s)" if kind == "chaotic" else ""))
    t.note("the thesis's perturbation starts at |d| = delta0 |randn(4)|, not delta0 (chaoslab: delta0), and its first log growth counts"
           " that: log(|d(0)| / delta0) = log |randn(4)| = %s, log(|d(0.1)| / delta0) = %s at gamma(0) = %s, a bias of"
           " log |randn(4)| / 100 s = %s 1/s in its lambda_1 at T = 100"
           % (g("init_log"), g("lyap.%s.%s.first_log" % (r0, pidx[0])), g("gamma0." + pidx[0]), f("%.4f", fnum(pl.get("init_log")) / 100)))
    t.note("member-set independence: two_trajectory on the %d members alone vs in the 32-member sweep: %s"
           % (npm, "; ".join("%s / %s" % (g("cl.two_subset.%s.mle" % i), g("cl.two.%s.mle" % i)) for i in pidx)))
    t.note("python timing: time.perf_counter around lyapunov_exponent() per member, one run each; thesis's RHS = Appendix A.2's"
           " sympy-lambdified dSdt (what the thesis ran), hand-written = math-module RHS (a faster Python).")
    t.emit()


# ==== command line ===============================================================================

def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)

    def section(name):
        s = sub.add_parser(name)
        s.add_argument("--dir", required=True, help="the bench directory (build/bench)")
        s.add_argument("--cl", required=True, help="the chaoslab executable")
        s.add_argument("--command", default="bench/bench --only " + name, help="the command shown under each table")
        return s
    s = section("ch2")
    s.add_argument("--runs", required=True, help="NAME:METHOD:OUTPUTS ... as bench/bench runs them")
    s.add_argument("--scipy", type=int, default=0)
    s.add_argument("--rounds", default="?")
    s.add_argument("--repeat", default="?")
    s.add_argument("--py-runs", default="?")
    s = section("precision")
    for o in ("--h5", "--scene", "--tols", "--repeat", "--targets"):
        s.add_argument(o, required=True)
    s.add_argument("--scipy", type=int, default=0)
    s.add_argument("--check-tol", default="")
    s.add_argument("--py-runs", default="?")
    s = section("goal")
    s.add_argument("--methods", required=True)
    s.add_argument("--study", action="append", required=True, help="NAME:SCENE:TOLS:REPEAT, one per study")
    s = section("ch3")
    for o in ("--h37", "--h310-1", "--h310-n", "--threads", "--repeat", "--repeat-310"):
        s.add_argument(o, required=True)
    for o in ("--h37s", "--h310s", "--nsub", "--py-span", "--py-step", "--eq-tol", "--eq-h5", "--eq-tried"):
        s.add_argument(o, default="")
    s.add_argument("--python", type=int, default=0)
    s = section("lyap")
    for o in ("--threads", "--long-t", "--cfgs", "--repeat"):
        s.add_argument(o, required=True)
    s.add_argument("--python", type=int, default=0)
    s.add_argument("--py-members", default="")
    s.add_argument("--py-runs", default="")
    s = sub.add_parser("check-tol")
    s.add_argument("--cl", required=True)
    s.add_argument("file")
    s = sub.add_parser("sci")
    s.add_argument("x")
    s = sub.add_parser("ch3-accurate")
    s.add_argument("--cl", required=True)
    s.add_argument("--kv", required=True)
    s.add_argument("ref")
    s.add_argument("run")
    a = ap.parse_args()
    if a.cmd == "check-tol":
        return report_check_tol(a)
    if a.cmd == "sci":
        return report_sci(a)
    if a.cmd == "ch3-accurate":
        return report_ch3_accurate(a)
    {"ch2": report_ch2, "precision": report_precision, "goal": report_goal, "ch3": report_ch3,
     "lyap": report_lyap}[a.cmd](Report(a), a)


if __name__ == "__main__":
    main()
