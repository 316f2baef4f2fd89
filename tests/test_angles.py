#!/usr/bin/env python3
"""test_angles.py CHAOSLAB SCENES - which state variables are angles, and where they are wrapped to (-pi, pi].

 (a) the built-in systems' angles are their states of unit rad (the thesis spring pendulum: gamma, theta; the
     driven pendulum: phi), the double pendulum scene's theta1, theta2 are inferred: `chaoslab show` names them
     with the reason, /trajectory's attribute angle_columns names them, and its values stay as integrated;
 (b) inference from a Lagrangian (or an ODE): a coordinate used only inside sin/cos of an integer multiple of it
     is an angle; one used bare (a length r, q^2, sin(q/2) of period 4 pi) is not; angles = ... replaces the
     inference (only the names it gives, "none": no angle), an unknown name is refused with its line;
 (c) a stroboscopic section and a bifurcation diagram of the damped driven pendulum (Baker & Gollub's chaotic
     g_D = 1.5, q = 2, omega_D = 2/3, whose phi rotates over many turns): with output.wrap_angles = on every
     phi is in (-pi, pi] and equals the unwrapped one (a run with the default, figures) minus 2 pi k for an
     integer k, to 1e-12 relative (remainder() is exact, IEEE 754; the double 2 pi differs from 2 pi by
     2.4e-16, so k 2.4e-16 over |phi| < 1e-15), the other columns unchanged; the default and off keep every
     value as integrated (the same bytes);
 (d) `chaoslab plot` of the double pendulum over a long run (theta2 winds over many turns): the phase
     figure's theta2 axis is [-pi, pi] (read from gnuplot's GPVAL_X_MIN/MAX after the script, through a
     gnuplot in PATH that prints them), the thesis section Fig 3.7 (theta swinging about pi, within a
     turn) keeps its axis, and with output.wrap_angles = off the axis spans the raw values.
"""
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import h5util  # noqa: E402  (before h5py: re-runs the test where h5py is importable)
from h5util import check, done  # noqa: E402
import h5py  # noqa: E402
import numpy as np  # noqa: E402

CL = os.path.abspath(sys.argv[1])
SCENES = os.path.abspath(sys.argv[2])
W = tempfile.mkdtemp()
os.environ["XDG_CACHE_HOME"] = os.path.join(W, "cache")


def run(*args):
    """chaoslab ARGS: (status, stdout + stderr)."""
    p = subprocess.run([CL] + list(args), cwd=W, capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


def angles_line(out):
    """The line 'angles: ...' of `chaoslab show`."""
    return next((ln for ln in out.splitlines() if ln.startswith("angles:")), "")


def names(attr):
    return [a.decode() if isinstance(a, bytes) else str(a) for a in attr]


# ---- (a) built-in systems and the double pendulum ----
for scene, want in (("fig3_7_section_gamma1_8.ini", "angles: gamma (unit rad), theta (unit rad);"),
                    ("driven_pendulum_strobe.ini", "angles: phi (unit rad);"),
                    ("double_pendulum.ini", "angles: theta1 (inferred), theta2 (inferred);"),
                    ("kepler.ini", "angles: phi (declared);"),
                    ("lorenz.ini", "angles: none")):
    rc, out = run("show", os.path.join(SCENES, scene))
    check(rc == 0 and angles_line(out).startswith(want), "show %s: '%s' (got '%s')" % (scene, want, angles_line(out)))
rc, out = run("show", os.path.join(SCENES, "henon_heiles.ini"))
check(rc == 0 and angles_line(out).startswith("angles: none"), "show henon_heiles: no angle (x, y are lengths)")

dp = os.path.join(W, "dp.h5")
rc, out = run("run", os.path.join(SCENES, "double_pendulum.ini"), "-o", dp, "-q", "--set", "time.end=200")
check(rc == 0, "the double pendulum over 200 s runs (%s)" % out.strip()[-200:])
with h5py.File(dp) as h:
    tr = h["/trajectory"]
    cols = names(tr.attrs["columns"])
    check(names(tr.attrs["angle_columns"]) == ["theta1", "theta2"], "/trajectory: angle_columns = theta1 theta2")
    check("wrapped_columns" not in tr.attrs, "/trajectory: no wrapped_columns (never wrapped)")
    th2 = tr[:, cols.index("theta2")]
    span = float(th2.max() - th2.min())
    check(span > 8 * math.pi and (th2.max() > math.pi or th2.min() <= -math.pi),
          "/trajectory keeps theta2 as integrated: it spans %.1f rad (> 4 turns)" % span)

# ---- (b) inference ----


def lag(name, coords, body, initial):
    path = os.path.join(W, name + ".ini")
    with open(path, "w") as f:
        f.write("system = lagrangian\n[lagrangian]\ncoordinates = %s\n%s\n[initial]\n%s\n[time]\nend = 1\nsamples = 3\n"
                % (coords, body, initial))
    return path


cases = (  # name, coordinates, [lagrangian] lines, [initial], the angles line expected
    ("only_cos", "q", "L = 0.5*q_dot^2 + cos(q)", "q = 1", "angles: q (inferred);"),
    ("polar", "r, q", "L = 0.5*(r_dot^2 + r^2*q_dot^2) + r*cos(2*q) - r^2", "r = 1\nq = 1", "angles: q (inferred);"),
    ("square", "q", "L = 0.5*q_dot^2 + cos(q) - q^2", "q = 1", "angles: none"),
    ("half", "q", "L = 0.5*q_dot^2 + cos(q/2)", "q = 1", "angles: none"),
    ("bare_r", "r", "L = 0.5*r_dot^2 - r^2", "r = 1", "angles: none"),
    ("declared", "q", "L = 0.5*q_dot^2 - q^2\nangles = q", "q = 1", "angles: q (declared);"),
    ("declared_one", "a, b", "L = 0.5*(a_dot^2 + b_dot^2) + cos(a) + cos(b)\nangles = b", "a = 1\nb = 1",
     "angles: b (declared);"),
    ("declared_none", "a, b", "L = 0.5*(a_dot^2 + b_dot^2) + cos(a) + cos(b)\nangles = none", "a = 1\nb = 1",
     "angles: none"),
)
for name, coords, body, initial, want in cases:
    rc, out = run("show", lag(name, coords, body, initial))
    check(rc == 0 and angles_line(out).startswith(want), "inference, %s (%s): '%s' (got '%s')"
          % (name, body.replace("\n", "; "), want, angles_line(out) or out.strip()[-200:]))
rc, out = run("show", lag("unknown", "q", "L = 0.5*q_dot^2 + cos(q)\nangles = p", "q = 1"))
check(rc == 2 and "unknown.ini:5: lagrangian.angles: 'p' is not a coordinate" in out,
      "angles = p (no such coordinate) refused with its line (%s)" % out.strip())
ode = os.path.join(W, "ode.ini")
with open(ode, "w") as f:
    f.write("system = ode\n[equations]\nx = v\nv = -sin(x) - 0.1*v\n[initial]\nx = 1\nv = 0\n[time]\nend = 1\nsamples = 3\n")
rc, out = run("show", ode)
check(rc == 0 and angles_line(out).startswith("angles: x (inferred);"), "an ODE x' = v, v' = -sin x - 0.1 v: x inferred, "
      "v not (got '%s')" % angles_line(out))

# ---- (c) sections and bifurcation diagrams, wrapped or not ----
bif = os.path.join(W, "bif.ini")
with open(bif, "w") as f:  # Baker & Gollub's chaotic pendulum, two drive amplitudes (a bifurcation needs a sweep)
    f.write("system = pendulum\n[parameters]\ng = 1\n[effects]\ndamping = on\nc = 0.5\ndrive = on\n"
            "drive_amplitude = [1.5, 1.45]\ndrive_omega = 2/3\n[initial]\nphi = 0.2\n[time]\nend = 1500\n"
            "[bifurcation]\nsurface = phi_dot = 0.5\ndirection = both\nrecord = phi, phi_dot\n"
            "[section]\nperiod = 2*pi/drive_omega\n")
files = {}
for mode in ("figures", "on", "off"):
    files[mode] = os.path.join(W, "bif_%s.h5" % mode)
    rc, out = run("run", bif, "-o", files[mode], "-q", "--set", "output.wrap_angles=" + mode)
    check(rc == 0, "the driven pendulum runs with output.wrap_angles = %s (%s)" % (mode, out.strip()[-200:]))
with h5py.File(files["figures"]) as hf, h5py.File(files["on"]) as hn, h5py.File(files["off"]) as ho:
    for ds in ("/section", "/bifurcation"):
        raw, wr, off = hf[ds][...], hn[ds][...], ho[ds][...]
        cols = names(hf[ds].attrs["columns"])
        c = cols.index("phi")
        x, w = raw[:, c], wr[:, c]
        check(raw.shape == wr.shape and raw.shape[0] > 100, "%s: %d rows, the same with the wrap on" % (ds, raw.shape[0]))
        check(x.max() - x.min() > 20 * math.pi, "%s: phi as integrated winds over %.0f turns (the test means something)"
              % (ds, (x.max() - x.min()) / (2 * math.pi)))
        check(bool(np.all((w > -math.pi) & (w <= math.pi))), "%s, wrap on: every phi in (-pi, pi] (%.17g .. %.17g)"
              % (ds, w.min(), w.max()))
        k = (x - w) / (2 * math.pi)
        err = np.abs(x - w - 2 * math.pi * np.round(k)) / np.maximum(np.abs(x), 1.0)
        check(bool(np.all(np.abs(k - np.round(k)) < 1e-12 * np.maximum(np.abs(x), 1.0))) and err.max() <= 1e-12,
              "%s, wrap on: phi = phi as integrated - 2 pi k, k an integer, to 1e-12 relative (max %.1e)" % (ds, err.max()))
        inside = (x > -math.pi) & (x <= math.pi)
        check(bool(np.all(w[inside] == x[inside])), "%s, wrap on: values inside (-pi, pi] unchanged (%d)" % (ds, inside.sum()))
        others = [j for j in range(len(cols)) if j != c]
        check(bool(np.array_equal(raw[:, others], wr[:, others])), "%s, wrap on: the other columns unchanged" % ds)
        check(bool(np.array_equal(raw, off)), "%s: the default (figures) and off write the same values" % ds)
        check(names(hn[ds].attrs["wrapped_columns"]) == ["phi"] and
              int(hn[ds].attrs["wrapped_values"][0]) == int(np.sum(w != x)) > 0,
              "%s, wrap on: wrapped_columns = phi, wrapped_values = %d (the values changed)" % (ds, int(np.sum(w != x))))
        check(names(hf[ds].attrs["angle_columns"]) == ["phi"] and len(hf[ds].attrs["wrapped_columns"]) == 0 and
              "wrapped_values" not in hf[ds].attrs, "%s, default: angle_columns = phi, wrapped_columns empty" % ds)

# ---- (d) the figures ----
gpdir = os.path.join(W, "gp")
os.makedirs(gpdir)
real_gp = subprocess.run(["sh", "-c", "command -v gnuplot"], capture_output=True, text=True).stdout.strip()
ranges = os.path.join(W, "ranges")
with open(os.path.join(gpdir, "gnuplot"), "w") as f:  # gnuplot -e VARS SCRIPT, then the last plot's ranges
    f.write("#!/bin/sh\nexec %s -e \"$2\" \"$3\" -e \"set print '%s' append; print sprintf('%%s %%.17g %%.17g %%.17g "
            "%%.17g', '$(basename \"$3\")', GPVAL_X_MIN, GPVAL_X_MAX, GPVAL_Y_MIN, GPVAL_Y_MAX)\"\n" % (real_gp, ranges))
os.chmod(os.path.join(gpdir, "gnuplot"), 0o755)
env = dict(os.environ, PATH=gpdir + os.pathsep + os.environ["PATH"])


def plot_ranges(h5):
    """`chaoslab plot H5` through the recording gnuplot: {script: (xmin, xmax, ymin, ymax)} of its last plot."""
    if os.path.exists(ranges):
        os.remove(ranges)
    p = subprocess.run([CL, "plot", h5, "-o", W], cwd=W, env=env, capture_output=True, text=True)
    got = {}
    for ln in open(ranges).read().splitlines() if os.path.exists(ranges) else []:
        w = ln.split()
        got[w[0]] = tuple(float(v) for v in w[1:5])
    return p.returncode, got


rc, got = plot_ranges(dp)
ph = got.get("phase.gp")
check(rc == 0 and ph is not None and ph[0] == -math.pi and ph[1] == math.pi,
      "double pendulum, 200 s: the phase figure's theta2 axis is [-pi, pi] (got %s)" % (ph,))
dpoff = os.path.join(W, "dp_off.h5")
run("run", os.path.join(SCENES, "double_pendulum.ini"), "-o", dpoff, "-q", "--set", "time.end=200",
    "--set", "output.wrap_angles=off")
rc, got = plot_ranges(dpoff)
ph = got.get("phase.gp")
check(rc == 0 and ph is not None and ph[0] <= th2.min() and ph[1] >= th2.max(),
      "output.wrap_angles = off: the theta2 axis spans the raw values (got %s)" % (ph,))
rc, got = plot_ranges(files["figures"])
se, bi = got.get("section.gp"), got.get("bifurcation.gp")
check(rc == 0 and se is not None and -4 <= se[0] and se[1] <= 4, "driven pendulum: the section's phi axis within "
      "one turn about 0 (got %s)" % (se,))
check(bi is not None and -4 <= bi[2] and bi[3] <= 4, "driven pendulum: the bifurcation's phi axis within one turn "
      "about 0 (got %s)" % (bi,))
f37 = os.path.join(W, "f37.h5")  # Fig 3.7 over 1000 s: theta swings about pi (1.56 .. 4.72 rad), within a turn
run("run", os.path.join(SCENES, "fig3_7_section_gamma1_8.ini"), "-o", f37, "-q", "--set", "time.end=1000")
with h5py.File(f37) as h:
    th = h["/section"][:, names(h["/section"].attrs["columns"]).index("theta")]
rc, got = plot_ranges(f37)
se = got.get("section.gp")
check(rc == 0 and se is not None and th.max() - th.min() < 2 * math.pi and se[0] > 0 and se[1] > math.pi,
      "Fig 3.7: theta about pi (%.2f .. %.2f rad) is drawn as integrated, not split at pi (axis %s)"
      % (th.min(), th.max(), se))

subprocess.run(["rm", "-rf", W])
done()
