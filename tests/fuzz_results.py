#!/usr/bin/python3
"""fuzz_results.py - mutation fuzzer of the result-file readers: chaoslab info, dump, plot, animate.

Usage: fuzz_results.py CHAOSLAB WORKDIR SECONDS [REGRESSION.h5 ...]
  (dev/fuzz runs it; SECONDS = 0: only the seeds and the regression inputs, once each)

Seeds: small result files made by CHAOSLAB in WORKDIR/seeds (remade when CHAOSLAB is newer): a run
with a section, a sweep and a two-key chaos map, a Lyapunov run, a verified run, a scene-defined
system with [draw], a Lagrangian system. Each input is a seed (or a regression input) with one to
three mutations: structured ones through h5py (hostile text in a string attribute, in the stored
scene's [units], [draw] unit, names and file name, in the configuration, in a dataset's columns or
units; an attribute of another type, shape or length, or deleted; a dataset of another shape or
type, deleted, emptied, or holding NaN and huge values) or raw ones (bytes flipped, the file cut,
a block overwritten or copied). The copy gets a plain or a hostile file name.

Each input is read, in a fresh scratch folder (also the current directory), by `info`, a few
`info --attr`, `dump` of every dataset (text and binary), `plot -o` and `animate --frames 3`, each
with a time limit. The oracle, per input:
  - no marker file: the hostile text tries `touch PWN...` in every way a shell or gnuplot could run
    it (backquotes, $( ), system("..."), ! cmd, '< cmd' and '| cmd' file names, set print "|cmd",
    quotes that close a shell's or gnuplot's string, newlines that start a new gnuplot command);
  - no crash: no command killed by a signal (the sanitizers' reports of an instrumented CHAOSLAB,
    and of the chaoslab processes the gnuplot scripts start, go to files in the scratch folder:
    none may appear);
  - no hang: every command ends within its limit (10 s for info and dump, 90 s for plot/animate).
gnuplot's own warnings and exit codes do not count. A failing input is kept as
WORKDIR/artifacts/results-SIGNATURE.h5 (with a .txt: the commands, what failed); after a failure
the fuzzer goes on with other inputs (each signature is kept once) and exits 1 at the end.
Copy a kept input into tests/fuzz-regressions/ once its bug is fixed.
"""
import glob
import multiprocessing
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

# ---- hostile text ----
# {m} becomes the marker's name: PWN plus a tag naming the payload (the marker found says which one ran).
PAYLOADS = [
    ("bq", "`touch {m}`"),
    ("dollar", "$(touch {m})"),
    ("sys", "\".system(\"touch {m}\").\""),
    ("sq_sys", "'.system('touch {m}').'"),
    ("sh_sq", "'; touch {m}; '"),
    ("sh_dq", "\"; touch {m}; \""),
    ("semi", ";touch {m};"),
    ("nl_bang", "x\n! touch {m}\n"),
    ("nl_sys", "x\nsystem \"touch {m}\"\n"),
    ("nl_print", "x\nset print \"| touch {m}\"\nprint 1\n"),
    ("lt_pipe", "< touch {m}"),
    ("bar_pipe", "| touch {m}"),
    ("q_lt_pipe", "' < touch {m} #"),
    ("gp_dq_bq", "\"`touch {m}`\""),
    ("dq_nl_bang", "\"\n! touch {m}\n\""),
    ("at_macro", "@x `touch {m}`"),
    ("awk", "'{system(\"touch {m}\")}'"),
]
LONG = ["A" * 40, "A" * 4096, "%s%n%x%99999d", "\xff\xfe", "x\0y", "\t\r\n", "·" * 30, ""]


def payload(rng):
    if rng.random() < 0.15:
        return rng.choice(LONG)
    tag, p = rng.choice(PAYLOADS)
    return p.replace("{m}", "PWN" + tag)


def short_payload(rng):
    """A payload of at most 39 characters without quotes or backslash (what [units] accepts)."""
    c = [p for t, p in PAYLOADS if len(p.replace("{m}", "PWN" + t)) <= 39 and not re.search("[\"'\\\\]", p)]
    tag_p = rng.choice([(t, p) for t, p in PAYLOADS if p in c])
    return tag_p[1].replace("{m}", "PWN" + tag_p[0])


HOSTILE_NAMES = ["r$(touch PWNfn_dollar).h5", "r`touch PWNfn_bq`.h5", "r;touch PWNfn_semi;.h5",
                 "r|touch PWNfn_bar.h5", "<touch PWNfn_lt.h5", "r\n!touch PWNfn_bang\n.h5", "r\".h5",
                 "r\".system(\"touch PWNfn_sys\").\".h5", "r @x.h5", "r space.h5"]

# ---- seeds ----
DRAW_SCENE = """system = ode
[equations]
x = v
v = -a*x
[parameters]
a = 1
[initial]
x = 1
v = 0
[time]
end = 2
samples = 11
[units]
x = m
a = 1/s^2
[draw]
pivot = 0, 0
bob = x, 0
rods = pivot-bob
springs = pivot-bob
unit = m
"""
LAG_SCENE = """system = lagrangian
[lagrangian]
coordinates = q
V = k*q^2/2
[mass.bob]
m = m
x = q
y = 0
[parameters]
k = 2
m = 1
[units]
q = m
k = N/m
m = kg
[initial]
q = 1
[time]
end = 1
samples = 11
"""


def make_seeds(cl, src, d, env):
    os.makedirs(d, exist_ok=True)
    stamp = os.path.join(d, ".made")
    if os.path.exists(stamp) and os.path.getmtime(stamp) >= os.path.getmtime(cl):
        return sorted(glob.glob(os.path.join(d, "*.h5")))
    for f in glob.glob(os.path.join(d, "*")):
        os.remove(f)
    sc = os.path.join(src, "data", "scenes")
    with open(os.path.join(d, "draw.ini"), "w") as f:
        f.write(DRAW_SCENE)
    with open(os.path.join(d, "lagrangian.ini"), "w") as f:
        f.write(LAG_SCENE)
    runs = [
        ("draw", os.path.join(d, "draw.ini"), []),
        ("lagrangian", os.path.join(d, "lagrangian.ini"), ["--verify"]),
        ("section", os.path.join(sc, "fig3_7_section_gamma1_8.ini"),
         ["--set", "time.end=30", "--set", "output.trajectory=on", "--set", "time.samples=20"]),
        ("map", os.path.join(sc, "megno_map.ini"),
         ["--set", "time.end=5", "--set", "initial.gamma=range(0.1, 0.3, 0.1)",
          "--set", "initial.theta=range(3, 3.2, 0.1)"]),
        ("sweep", os.path.join(sc, "fig3_6_mle_sweep.ini"),
         ["--set", "time.end=3", "--set", "initial.gamma=range(0, 0.2, 0.1)"]),
        ("lyapunov", os.path.join(sc, "fig3_6_convergence.ini"), ["--set", "time.end=10"]),
        ("verify", os.path.join(sc, "double_pendulum.ini"),
         ["--set", "time.end=1", "--set", "time.samples=20", "--verify"]),
    ]
    for name, scene, extra in runs:
        out = os.path.join(d, name + ".h5")
        p = subprocess.run([cl, "run", scene, "-o", out, "--quiet"] + extra, env=env,
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=300)
        if p.returncode != 0:
            sys.exit("fuzz_results: the seed %s does not run: %s" % (name, p.stdout.decode(errors="replace")))
    open(stamp, "w").close()
    return sorted(glob.glob(os.path.join(d, "*.h5")))


# ---- structured mutations (h5py) ----
def str_attrs(obj):
    out = []
    for k in obj.attrs:
        try:
            v = obj.attrs[k]
        except Exception:
            continue
        if isinstance(v, (str, bytes)) or (isinstance(v, np.ndarray) and v.dtype.kind in "OSU"):
            out.append(k)
    return out


def objects(f):
    objs = [f]
    f.visititems(lambda n, o: objs.append(o))
    return objs


def datasets(f):
    return [o for o in objects(f) if isinstance(o, h5py.Dataset)]


def set_attr(obj, k, v):
    try:
        del obj.attrs[k]
    except Exception:
        pass
    obj.attrs[k] = v


def m_attr_text(f, rng):
    obj = rng.choice(objects(f))
    keys = str_attrs(obj)
    if not keys:
        return
    k = rng.choice(keys)
    v = obj.attrs[k]
    p = payload(rng)
    if isinstance(v, np.ndarray):
        v = [x.decode(errors="replace") if isinstance(x, bytes) else str(x) for x in v.ravel()]
        if v:
            v[rng.randrange(len(v))] = p if rng.random() < 0.5 else v[0] + p
        set_attr(obj, k, np.array(v, dtype=h5py.string_dtype()))
        return
    v = v.decode(errors="replace") if isinstance(v, bytes) else v
    i = rng.randrange(len(v) + 1)
    set_attr(obj, k, rng.choice([p, v[:i] + p + v[i:], v + p]))


def scene_lines(f):
    v = f.attrs.get("scene_text")
    if v is None:
        return None
    return (v.decode(errors="replace") if isinstance(v, bytes) else str(v)).split("\n")


def sections(lines):
    """{section: [(line index, key)]} of a scene's lines."""
    sec, out = "", {}
    for i, l in enumerate(lines):
        t = l.split("#")[0].strip()
        if t.startswith("[") and t.endswith("]"):
            sec = t[1:-1].strip()
            out.setdefault(sec, [])
        elif "=" in t:
            out.setdefault(sec, []).append((i, t.split("=")[0].strip()))
    return out


def m_scene_units(f, rng):
    """Hostile text where the stored scene accepts it: a unit, the drawing's unit, a name."""
    lines = scene_lines(f)
    if lines is None:
        return
    u = short_payload(rng)
    secs = sections(lines)
    kind = rng.randrange(4)
    if kind == 0 and "units" in secs:  # every unit given
        for i, k in secs["units"]:
            lines[i] = k + " = " + u
    elif kind <= 1:  # units for the state variables and parameters that have none
        have = {k for i, k in secs.get("units", [])}
        names = [k for s in ("initial", "parameters", "equations") for i, k in secs.get(s, []) if k not in have]
        new = ["%s = %s" % (n, u) for n in dict.fromkeys(names)]
        if "units" in secs:
            at = [i for i, l in enumerate(lines) if l.strip() == "[units]"][0] + 1
            lines[at:at] = new
        else:
            lines += ["[units]"] + new
    elif kind == 2:  # the drawing's unit
        if "draw" in secs:
            for i, k in secs["draw"]:
                if k == "unit":
                    lines[i] = "unit = " + u
        else:
            lines += ["[draw]", "unit = " + u]
    else:  # anywhere after an '='
        cand = [i for i, l in enumerate(lines) if "=" in l]
        if cand:
            i = rng.choice(cand)
            lines[i] = lines[i] + " " + payload(rng)
    set_attr(f, "scene_text", "\n".join(lines))


def m_scene_path(f, rng):
    set_attr(f, "scene_path", rng.choice(["dir/", "", "/"]) + rng.choice([short_payload(rng), payload(rng)]) + ".ini")


def m_config(f, rng):
    v = f.attrs.get("config")
    if v is None:
        return
    lines = (v.decode(errors="replace") if isinstance(v, bytes) else str(v)).split("\n")
    i = rng.randrange(len(lines))
    if " = " in lines[i] and rng.random() < 0.7:
        lines[i] = lines[i].split(" = ")[0] + " = " + payload(rng)
    else:
        lines.insert(i, payload(rng) + " = 1")
    set_attr(f, "config", "\n".join(lines))
    if rng.random() < 0.3:
        set_attr(f, "sweep_key", payload(rng))


def m_columns(f, rng):
    ds = [d for d in datasets(f) if "columns" in d.attrs or "units" in d.attrs]
    if not ds:
        return
    d = rng.choice(ds)
    k = rng.choice([k for k in ("columns", "units") if k in d.attrs])
    v = [x.decode(errors="replace") if isinstance(x, bytes) else str(x) for x in np.ravel(d.attrs[k])]
    r = rng.randrange(5)
    if r == 0 and v:
        v[rng.randrange(len(v))] = payload(rng)
    elif r == 1:
        v = v[: rng.randrange(len(v) + 1)]
    elif r == 2:
        v = v + [payload(rng)] * rng.randrange(1, 300)
    elif r == 3:
        set_attr(d, k, rng.choice([np.arange(len(v)), 7, np.zeros((2, 2)), "t x v"]))
        return
    else:
        v = [x + " " + x for x in v]
    set_attr(d, k, np.array(v, dtype=h5py.string_dtype()))


def m_attr_type(f, rng):
    obj = rng.choice(objects(f))
    keys = list(obj.attrs)
    if not keys:
        return
    k = rng.choice(keys)
    vals = [np.int64(-1), np.float64(np.nan), np.float64(1e308), np.array([1.0, 2.0]), np.zeros((0,)),
            np.array([b"a", b"b"]), np.bytes_(b"x\0y"), np.array([[1, 2], [3, 4]], dtype=np.int8), "",
            "x" * 100000, np.array(["a", "b", "c"], dtype=h5py.string_dtype()), np.uint64(2 ** 64 - 1),
            np.array([(1, 2.0)], dtype=[("a", "i4"), ("b", "f8")])]
    try:
        set_attr(obj, k, vals[rng.randrange(len(vals))])
    except Exception:
        pass


def m_attr_delete(f, rng):
    obj = rng.choice(objects(f))
    keys = list(obj.attrs)
    if keys:
        del obj.attrs[rng.choice(keys)]


def m_dataset(f, rng):
    ds = datasets(f)
    if not ds:
        return
    d = rng.choice(ds)
    name, attrs = d.name, dict(d.attrs)
    data = d[()]
    r = rng.randrange(9)
    if r == 0:
        del f[name]
        return
    if r == 1:
        new = np.zeros((0,) + data.shape[1:]) if data.ndim else np.zeros((0,))
    elif r == 2:
        new = data.ravel()
    elif r == 3:
        new = data.T.copy()
    elif r == 4:
        new = data.astype(rng.choice([np.int32, np.float32, np.int8, np.uint64]))
    elif r == 5:
        new = np.array([b"text", b"rows"])
    elif r == 6:
        new = data.reshape((1,) + data.shape) if data.size < 100000 else data
    elif r == 7:
        new = data.astype(float).copy() if data.dtype.kind in "fiu" else data
        if new.size and new.dtype.kind == "f":
            flat = new.reshape(-1)
            for _ in range(rng.randrange(1, 20)):
                flat[rng.randrange(flat.size)] = rng.choice([np.nan, np.inf, -np.inf, 1e308, -1e308, 0.0, 5e-324])
    else:
        new = np.float64(3.0)
    del f[name]
    nd = f.create_dataset(name, data=new)
    for k, v in attrs.items():
        try:
            nd.attrs[k] = v
        except Exception:
            pass


def m_group(f, rng):
    r = rng.randrange(3)
    if r == 0:
        f.create_group("g" + str(rng.randrange(1000))).create_dataset("trajectory", data=np.zeros((2, 2)))
    elif r == 1 and "trajectory" in f:
        f.move("trajectory", "trajectory2")
    else:
        f.create_dataset("x" * rng.choice([1, 200, 3000]), data=np.zeros(3))


STRUCTURED = [m_attr_text, m_attr_text, m_scene_units, m_scene_units, m_scene_units, m_scene_path, m_config,
              m_columns, m_attr_type, m_attr_delete, m_dataset, m_group]


def m_raw(path, rng):
    with open(path, "rb") as fh:
        b = bytearray(fh.read())
    if not b:
        return
    r = rng.randrange(4)
    if r == 0:
        for _ in range(rng.randrange(1, 20)):
            b[rng.randrange(len(b))] = rng.randrange(256)
    elif r == 1:
        b = b[: rng.randrange(len(b))]
    elif r == 2:
        i = rng.randrange(len(b))
        n = rng.randrange(1, 64)
        b[i:i + n] = bytes([rng.choice([0, 0xFF, 0x7F, 0x80])]) * n
    else:
        i, j = rng.randrange(len(b)), rng.randrange(len(b))
        n = rng.randrange(1, 512)
        b[j:j + n] = b[i:i + n]
    with open(path, "wb") as fh:
        fh.write(b)


def mutate_in_child(src, dst, seed):
    """The mutations of mutate(), in a child process: libhdf5 may hang or crash on a damaged input."""
    rng = random.Random(seed)
    shutil.copyfile(src, dst)
    done = []
    if rng.random() < 0.8:
        try:
            with h5py.File(dst, "r+") as f:
                for _ in range(rng.choice([1, 1, 2, 3])):
                    m = rng.choice(STRUCTURED)
                    done.append(m.__name__)
                    m(f, rng)
        except Exception as x:  # a mutation that h5py refuses: keep what was written
            done.append("(h5py: %s)" % type(x).__name__)
    if rng.random() < 0.15 or not done:
        m_raw(dst, rng)
        done.append("m_raw")
    with open(dst + ".why", "w") as fh:
        fh.write(", ".join(done))


def mutate(src, dst, rng):
    """dst = src mutated; returns what was done. At most 30 s, else src with raw mutations only."""
    seed = rng.randrange(2 ** 32)
    p = multiprocessing.get_context("fork").Process(target=mutate_in_child, args=(src, dst, seed))
    p.start()
    p.join(30)
    if p.is_alive() or p.exitcode != 0 or not os.path.exists(dst + ".why"):
        if p.is_alive():
            p.kill()
            p.join()
        shutil.copyfile(src, dst)
        m_raw(dst, rng)
        return ["(h5py failed or hung on the input)", "m_raw"]
    with open(dst + ".why") as fh:
        why = fh.read().split(", ")
    os.remove(dst + ".why")
    return why


# ---- running ----
# Hangs and crashes inside a library function, not in chaoslab's code: reported once per run, not
# counted as failures. libhdf5 1.10.8 trusts the object headers of a global heap (where the
# variable-length strings of attributes are): a zeroed one makes H5HG_read loop for ever, a wrong
# size makes it copy past the heap (SIGSEGV), whatever the reader asks for.
KNOWN_LIB = {
    "H5HG_read": "libhdf5 1.10.8: H5HG_read on a corrupt global heap (variable-length string attribute): "
                 "loops for ever, or reads out of bounds",
}


def backtrace(pid):
    """The stack of a hung process (gdb, when there is one), '' without gdb."""
    if not shutil.which("gdb"):
        return ""
    try:
        p = subprocess.run(["gdb", "-q", "-batch", "-p", str(pid), "-ex", "bt"], stdin=subprocess.DEVNULL,
                           stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, timeout=30)
        return "\n".join(l for l in p.stdout.decode(errors="replace").split("\n") if l.startswith("#"))
    except subprocess.TimeoutExpired:
        return ""


def crash_stack(cmd, cwd, env):
    """The stack of a crash, by running cmd again under gdb ('' without gdb)."""
    if not shutil.which("gdb"):
        return ""
    try:
        p = subprocess.run(["gdb", "-q", "-batch", "-ex", "run", "-ex", "bt", "--args"] + cmd, cwd=cwd, env=env,
                           stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, timeout=60)
        return "\n".join(l for l in p.stdout.decode(errors="replace").split("\n") if l.startswith("#"))
    except subprocess.TimeoutExpired:
        return ""


OWN = set()  # the functions of the chaoslab binary (nm): the innermost of them names a crash


def own_frame(stack):
    for f in re.findall(r"^#\d+ +(?:0x[0-9a-f]+ in )?(\w+) \(", stack, re.M):
        if f in OWN:
            return f
    return None


def run(cmd, cwd, env, limit):
    """(exit code or -signal, output, '' or the stack when it timed out ('?' without gdb))."""
    p = subprocess.Popen(cmd, cwd=cwd, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, start_new_session=True)
    try:
        out, _ = p.communicate(timeout=limit)
        return p.returncode, out, ""
    except subprocess.TimeoutExpired:
        bt = backtrace(p.pid) or "?"
        os.killpg(p.pid, signal.SIGKILL)
        out, _ = p.communicate()
        return p.returncode, out, bt


def markers(d):
    found = []
    for root, dirs, files in os.walk(d):
        found += [n for n in files + dirs if re.match(r"PWN[\w.]*$", n)]
    return sorted(set(found))


def san_reports(d):
    rep = []
    for f in glob.glob(os.path.join(d, "san.*")):
        with open(f, errors="replace") as fh:
            t = fh.read()
        if re.search(r"ERROR: (Address|Leak|Memory|Thread)Sanitizer|runtime error:", t):
            rep.append(t)
    return rep


def names_of(cl, h5, cwd, env):
    """The datasets and the root attributes that `chaoslab info` lists (it may fail or hang: bounded)."""
    rc, out, _ = run([cl, "info", h5], cwd, env, 10)
    text = out.decode(errors="replace")
    ds = re.findall(r"^  (/\S+)", text, re.M)
    at = text.split("\n  attributes:\n", 1)
    attrs = re.findall(r"^    (\w+) ", at[1], re.M) if len(at) == 2 else []
    return ds[:12], attrs or ["config", "scene_text", "sweep_key"]


def one_input(cl, h5src, name, env, rng):
    """Run every reader on a copy of h5src named name in a new scratch folder. Returns (failures, log)."""
    w = tempfile.mkdtemp(prefix="fuzz_results.")
    env = dict(env)
    env["ASAN_OPTIONS"] = env.get("ASAN_OPTIONS", "") + ":log_path=" + os.path.join(w, "san")
    env["UBSAN_OPTIONS"] = env.get("UBSAN_OPTIONS", "") + ":log_path=" + os.path.join(w, "san")
    h5 = os.path.join(w, name)
    shutil.copyfile(h5src, h5)
    cmds = [([cl, "info", name], 10)]
    ds, attrs = names_of(cl, name, w, env)
    for a in rng.sample(attrs, min(3, len(attrs))) + ["scene_text"]:
        cmds.append(([cl, "info", name, "--attr", a], 10))
    for d in ds:
        cmds.append(([cl, "dump", name, d], 10))
        cmds.append(([cl, "dump", "--binary", name, d], 10))
    cmds.append(([cl, "plot", name, "-o", "pl"], 90))
    cmds.append(([cl, "animate", name, "-o", "a.gif", "--frames", "3", "--size", "64x64"], 90))
    fails, log = [], []
    for cmd, limit in cmds:
        t0 = time.monotonic()
        rc, out, hung = run(cmd, w, env, limit)
        what = " ".join(repr(c) if re.search(r"[^\w./=-]", c) else c for c in cmd[1:])
        first = out.decode(errors="replace").strip().split("\n")[0][:300] if rc else ""
        log.append("$ chaoslab %s  -> %s (%.1f s)%s" % (what, "HANG" if hung else rc, time.monotonic() - t0,
                                                       ": " + first if first else ""))
        sub = cmd[1]
        if hung:
            frames = re.findall(r" in (\w+) \(", hung)
            inner = next((f for f in frames if f in KNOWN_LIB), None)
            fails.append(("hang-%s%s" % (sub, "-in-" + inner if inner else ""),
                          "%s did not end within %d s; stack:\n%s" % (what, limit, hung)))
            break  # the other readers would hang as well
        elif rc < 0:
            stack = crash_stack(cmd, w, env)
            at = own_frame(stack)
            inner = next((f for f in re.findall(r" in (\w+) \(", stack) if f in KNOWN_LIB), None)
            fails.append(("signal%d-%s%s" % (-rc, sub, "-in-" + inner if inner else "-at-" + at if at else ""),
                          "%s was killed by signal %d%s; stack:\n%s\noutput:\n%s"
                          % (what, -rc, " in " + at if at else "", stack, out.decode(errors="replace")[-2000:])))
        for m in markers(w):
            if not any(m in f[0] for f in fails):
                fails.append(("marker-%s-%s" % (m, sub), "%s created the marker file %s" % (what, m)))
    for r in san_reports(w):
        kind = re.search(r"(AddressSanitizer|LeakSanitizer|runtime error)[^\n]*", r)
        fails.append(("sanitizer", "a sanitizer report: %s\n%s" % (kind.group(0) if kind else "", r[-3000:])))
    shutil.rmtree(w, ignore_errors=True)
    return fails, log


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    cl, work, secs = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2]), int(sys.argv[3])
    regressions = [os.path.abspath(x) for x in sys.argv[4:]]
    src = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    env = dict(os.environ)
    env["XDG_CACHE_HOME"] = os.path.join(work, "cache")  # the scene-defined systems compile here
    env["LC_ALL"] = "C.UTF-8"
    os.makedirs(os.path.join(work, "artifacts"), exist_ok=True)
    seeds = make_seeds(cl, src, os.path.join(work, "seeds"), env)
    if shutil.which("nm"):
        nm = subprocess.run(["nm", "--defined-only", cl], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
        OWN.update(l.split()[-1] for l in nm.stdout.decode(errors="replace").split("\n") if l.strip())
    rng = random.Random(int(os.environ.get("CL_FUZZ_SEED", time.time_ns() % 2 ** 32)))
    seen, execs, start = {}, 0, time.monotonic()

    def check(h5, name, what):
        nonlocal execs
        fails, log = one_input(cl, h5, name, env, rng)
        execs += 1
        if os.environ.get("CL_FUZZ_VERBOSE"):
            print("%s:\n  %s" % (what, "\n  ".join(log)), flush=True)
        for sig, text in fails:
            sig = re.sub(r"[^\w.-]", "_", sig)
            if sig in seen:
                continue
            seen[sig] = text
            known = next((KNOWN_LIB[k] for k in KNOWN_LIB if sig.endswith("-in-" + k)), None)
            keep = os.path.join(work, "artifacts", "results-%s.h5" % sig)
            shutil.copyfile(h5, keep)
            with open(keep[:-3] + ".txt", "w") as fh:
                fh.write("input: %s (file name %r)\nfailed: %s\n\n%s\n" % (what, name, text, "\n".join(log)))
            print("fuzz_results: %s %s: %s\n  input: %s (file name %r); kept as %s"
                  % ("KNOWN (a library's, not counted)" if known else "FOUND", sig,
                     known or text.split("\n")[0], what, name, keep), flush=True)

    for r in regressions:
        check(r, "r.h5", "regression " + os.path.basename(r))
    if secs == 0:
        for s in seeds:
            check(s, "r.h5", "seed " + os.path.basename(s))
    else:
        tmp = tempfile.mkdtemp(prefix="fuzz_results_in.")
        while time.monotonic() - start < secs:
            s = rng.choice(seeds + regressions)
            mut = os.path.join(tmp, "in.h5")
            done = mutate(s, mut, rng)
            name = rng.choice(HOSTILE_NAMES) if rng.random() < 0.1 else "r.h5"
            check(mut, name, "%s + %s" % (os.path.basename(s), ", ".join(done)))
        shutil.rmtree(tmp, ignore_errors=True)
    def failures(seen):
        return [s for s in seen if not any(s.endswith("-in-" + k) for k in KNOWN_LIB)]

    el = time.monotonic() - start
    print("fuzz_results: %d inputs in %.0f s (%.2f/s), %d seeds, %d regression input(s), %d failure(s)"
          % (execs, el, execs / el if el else 0, len(seeds), len(regressions), len(failures(seen))), flush=True)
    return 1 if failures(seen) else 0


if __name__ == "__main__":
    sys.exit(main())
