"""test_verify.py - verification (verify.on, `chaoslab run --verify`) against runs made by hand.

The reference inside a verified run is an ordinary run of the scene with the reference's method and
tolerances, sampled at the output times (verify.method = auto: vern98 for the thesis's dop853 runs,
100x tighter; GSL's rk8pd for vern98 runs without crossings). So every number of
/verify, /verify_crossings and /verify_lyapunov is checked against two separate runs, the scene as
given and the scene with the reference's settings, compared here: state and energy differences to
round-off, the trust horizon as the first output where max |x - x_ref| passes verify.threshold, the
crossings paired in time, the exponents' difference in combined errors. The physics: on the
chaotic thesis orbit gamma(0) = 3.1 the horizon exists and moves later with a looser threshold
(the difference grows monotonically in the mean); on the regular gamma(0) = 1.4 there is none; the
Lyapunov exponents of the run and its reference agree within 3 combined errors (both are ergodic
averages of the same orbit's neighbourhood).

    python3 tests/test_verify.py build/chaoslab data/scenes
"""
import os
import subprocess

from scene_check import Scenes, check, done, table, np

CHAOTIC = "fig3_9_section_gamma3_1.ini"   # gamma(0) = 3.1, dop853
REGULAR = "fig3_8_section_gamma1_4.ini"   # gamma(0) = 1.4
TRAJ = ["--set", "output.trajectory=on", "--set", "time.end=120", "--set", "integrator.rtol=1e-10",
        "--set", "integrator.atol=1e-10"]
REF = ["--set", "integrator.method=vern98", "--set", "integrator.rtol=1e-12", "--set", "integrator.atol=1e-12",
       "--set", "output.trajectory=on"]


def states(f):
    tr = table(f, "/trajectory")
    cols = ["gamma", "gamma_dot", "theta", "theta_dot"]
    return tr["t"], np.column_stack([tr[c] for c in cols]), tr["energy"]


with Scenes() as sc:
    # ---- the chaotic orbit: /verify against the two runs by hand ----
    f = sc.run(CHAOTIC, *TRAJ, "--verify")
    plain = sc.run(CHAOTIC, *TRAJ)
    ref = sc.run(CHAOTIC, *TRAJ, *REF)
    if f is not None and plain is not None and ref is not None:
        v = table(f, "/verify")
        t, x, E = states(plain)
        tr, xr, Er = states(ref)
        dx = np.max(np.abs(x - xr), axis=1)
        check(np.array_equal(v["t"], t) and np.array_equal(tr, t), "/verify has a row at every output time")
        check(np.max(np.abs(v["state_difference"] - dx)) <= 1e-15 * np.max(np.abs(x)),
              "state_difference = max |x - x_ref| of the runs by hand (to %.1e)"
              % np.max(np.abs(v["state_difference"] - dx)))
        check(np.max(np.abs(v["energy_difference"] - np.abs(E - Er))) <= 1e-13 * abs(E[0]),
              "energy_difference = |E - E_ref| of the runs by hand")
        same = all(np.array_equal(f["/trajectory"][:], plain["/trajectory"][:]) for _ in [0])
        check(same, "/trajectory of the verified run equals the unverified run's, bit for bit")
        a = f["/verify"].attrs
        check(a["reference_method"] == "vern98" and a["reference_engine"] == "arkode_erk" and
              a["reference_rtol"] == 1e-12 and a["reference_atol"] == 1e-12,
              "reference chosen and recorded: %s (%s), rtol %g, atol %g (100x tighter, another method)"
              % (a["reference_method"], a["reference_engine"], a["reference_rtol"], a["reference_atol"]))
        past = t[dx > 1e-6]
        h = f.attrs.get("trust_horizon")
        check(len(past) > 0 and h is not None and h == past[0] and a["trust_horizon"] == h,
              "trust horizon t = %s s = the first output with max |x - x_ref| > 1e-6 (by hand: %s)"
              % (h, past[0] if len(past) else None))
        check(h is not None and 5 < h < 60, "the chaotic orbit's horizon lies inside the run (%s s)" % h)
        vc = table(f, "/verify_crossings")
        check(h is not None and 0 < len(vc["t"]) and vc["t"].max() <= h and len(vc["t"]) < len(table(f, "/section")["t"]),
              "crossings compared up to the horizon only (%d of %d, the last at %.4g s)"
              % (len(vc["t"]), len(table(f, "/section")["t"]), vc["t"].max() if len(vc["t"]) else float("nan")))
        check(np.isclose(a["max_state_difference"], dx.max(), rtol=1e-15, atol=0),
              "max_state_difference %.3g = the runs' max" % a["max_state_difference"])
        check(ref.attrs["steps"] == a["reference_steps"] and ref.attrs["rhs_evals"] == a["reference_rhs_evals"],
              "the reference's steps and RHS evaluations are those of the run by hand (%d, %d)"
              % (a["reference_steps"], a["reference_rhs_evals"]))
        p = subprocess.run([sc.cl, "plot", f.filename, "-o", sc.w + "/plots"], capture_output=True, text=True, env=sc.env)
        pngs = p.stdout.split()
        check(p.returncode == 0 and any(x.endswith("_verify.png") for x in pngs) and
              all(open(x, "rb").read(8) == b"\x89PNG\r\n\x1a\n" for x in pngs),
              "chaoslab plot draws the verify figure and the shaded ones: %s (%s)"
              % (" ".join(x.rsplit("/", 1)[-1] for x in pngs), p.stderr.strip()[:200]))
        g = sc.run(CHAOTIC, *TRAJ, "--verify", "--set", "verify.threshold=1e-3")
        if g is not None:
            h3 = g.attrs.get("trust_horizon")
            check(h3 is not None and h3 == t[dx > 1e-3][0] and h3 > h,
                  "verify.threshold = 1e-3 moves the horizon later: %s s > %s s" % (h3, h))

    # ---- the regular orbit: no horizon; crossings paired in time ----
    f = sc.run(REGULAR, "--set", "time.end=300", "--set", "integrator.rtol=1e-10", "--set",
               "integrator.atol=1e-10", "--verify")
    plain_args = ["--set", "time.end=300", "--set", "integrator.rtol=1e-10", "--set", "integrator.atol=1e-10"]
    ref = sc.run(REGULAR, *plain_args, *REF)
    if f is not None and ref is not None:
        check("trust_horizon" not in f.attrs and "trust_horizon" not in f["/verify"].attrs,
              "regular orbit: no trust horizon (max |x - x_ref| = %.2g <= 1e-6)"
              % f["/verify"].attrs["max_state_difference"])
        vc = table(f, "/verify_crossings")
        s, sr = table(f, "/section"), table(ref, "/section")
        n = len(s["t"])
        check(len(vc["t"]) == n == len(sr["t"]) and f["/verify_crossings"].attrs["unmatched"] == 0,
              "every crossing paired (%d of %d, reference %d)" % (len(vc["t"]), n, len(sr["t"])))
        if len(vc["t"]) == n == len(sr["t"]):
            cols = ["gamma", "gamma_dot", "theta", "theta_dot"]
            dxs = np.max(np.abs(np.column_stack([s[c] for c in cols]) - np.column_stack([sr[c] for c in cols])), axis=1)
            check(np.array_equal(vc["t"], s["t"]) and np.array_equal(vc["time_reference"], sr["t"]) and
                  np.array_equal(vc["state_difference"], dxs) and
                  np.array_equal(vc["time_difference"], np.abs(s["t"] - sr["t"])),
                  "/verify_crossings: t, t_ref, |dt|, max |dx| equal the two /section by hand")
            check(vc["time_difference"].max() < 1e-8 and vc["state_difference"].max() < 1e-8,
                  "regular orbit at rtol 1e-10: crossings agree to %.1e s, %.1e (well inside 1e-6)"
                  % (vc["time_difference"].max(), vc["state_difference"].max()))

    # ---- bifurcation points: by time where the time is recorded, else in order ----
    for rec, how in [("t, gamma_dot", "by time"), ("gamma_dot", "in order")]:
        f = sc.run("fig3_10_bifurcation.ini", "--set", "initial.gamma=[1.4, 1.5]", "--set", "bifurcation.record=" + rec,
                   "--verify")
        if f is not None:
            vc, b = table(f, "/verify_crossings"), table(f, "/bifurcation")
            ok = len(vc["t"]) == len(b["gamma_dot"]) > 0 and np.all(vc["source"] == 2)
            check(ok and vc["state_difference"].max() < 1e-7 and f["/verify_crossings"].attrs["unmatched"] == 0,
                  "bifurcation.record = %s: %d of %d points paired %s, max |dx| %.1e (regular orbits at 1e-10)"
                  % (rec, len(vc["t"]), len(b["gamma_dot"]), how, vc["state_difference"].max() if ok else -1))
            if rec.startswith("t"):
                check(np.array_equal(vc["t"], b["t"]) and vc["time_difference"].max() < 1e-7,
                      "paired by time: t of /verify_crossings = t of /bifurcation, |dt| <= %.1e s"
                      % vc["time_difference"].max())

    # ---- Lyapunov exponents: the run's and its reference's agree within their errors ----
    ly = ["--set", "time.end=400", "--set", "integrator.rtol=1e-10", "--set", "integrator.atol=1e-10", "--set",
          "lyapunov.exponents=2", "--set", "section.surface="]
    f = sc.run(CHAOTIC, *ly, "--verify")
    ref = sc.run(CHAOTIC, *ly, *REF)
    if f is not None and ref is not None:
        vl, lr = table(f, "/verify_lyapunov"), table(ref, "/lyapunov")
        l0 = table(f, "/lyapunov")
        check(vl["lambda_reference"][0] == lr["lambda_1"][0] and vl["error_reference"][1] == lr["error_2"][0] and
              vl["lambda"][0] == l0["lambda_1"][0],
              "/verify_lyapunov holds the run's and the by-hand reference's exponents")
        sig = vl["sigmas"]
        comb = np.sqrt(vl["error"] ** 2 + vl["error_reference"] ** 2)
        check(np.allclose(sig, np.abs(vl["lambda"] - vl["lambda_reference"]) / comb, rtol=1e-14, atol=0),
              "sigmas = |lambda - lambda_ref| / sqrt(err^2 + err_ref^2)")
        check(sig.max() < 3 and vl["lambda"][0] > 0.4,
              "lambda_1 %.4f +- %.4f vs reference %.4f +- %.4f: %.2f combined errors (< 3)"
              % (vl["lambda"][0], vl["error"][0], vl["lambda_reference"][0], vl["error_reference"][0], sig[0]))

    # ---- a sweep: each member verified, the horizon the earliest ----
    f = sc.run(CHAOTIC, *TRAJ, "--verify", "--set", "initial.gamma=[3.1, 1.4]")
    if f is not None:
        v = table(f, "/verify")
        h = [v["t"][(v["initial.gamma"] == g) & (v["state_difference"] > 1e-6)] for g in (3.1, 1.4)]
        check(len(h[0]) > 0 and len(h[1]) == 0 and f.attrs["trust_horizon"] == h[0][0] and
              f["/verify"].attrs["members_past_horizon"] == 1,
              "sweep: member gamma(0) = 3.1 has the horizon %s s, 1.4 none; members_past_horizon = 1"
              % (h[0][0] if len(h[0]) else None))

    # ---- fixed steps: an adaptive reference at 1e-13 ----
    f = sc.run(REGULAR, "--set", "time.end=20", "--set", "integrator.method=rk4", "--set", "integrator.dt=0.001",
               "--verify")
    if f is not None:
        a = f["/verify"].attrs
        check(a["reference_rtol"] == 1e-13 and a["reference_method"] == "vern98" and
              a["max_state_difference"] < 1e-6,
              "rk4 dt = 1e-3 against vern98 at 1e-13: max difference %.2g (RK4's error ~ (1e-3)^4 * 20 s)"
              % a["max_state_difference"])

    # ---- the default method vern98: GSL's rk8pd, another library, without crossings; dop853 with ----
    f = sc.run(REGULAR, "--set", "time.end=50", "--set", "integrator.method=vern98", "--set", "section.surface=",
               "--verify")
    g = sc.run(REGULAR, "--set", "time.end=50", "--set", "integrator.method=vern98", "--verify")
    if f is not None and g is not None:
        check(f["/verify"].attrs["reference_method"] == "gsl_rk8pd" and g["/verify"].attrs["reference_method"] == "dop853",
              "vern98 runs: reference gsl_rk8pd without crossings, dop853 with")

    # ---- a stiff run: an implicit reference (the run's own cvode_bdf, 100x tighter), of the run's cost ----
    # Van der Pol at mu = 1000 (x' = y, y' = mu (1 - x^2) y - x; Hairer-Wanner II, sec. IV.1), 1000 s: the
    # slow phase and the first jump (t ~ (3/2 - ln 2) mu). BDF's steps are set by accuracy, so at 100x the
    # tolerance they grow like 100^(1/(q+1)), 2-5x for orders 1-5; vern98's steps were held to its stability
    # region, |h| <= ~5/|lambda| with lambda ~ -2 mu (1e6 RHS evaluations against the run's ~1e3).
    # The second scene is the same in millimetres (x(0) = 2000): states of 1e3, where an absolute
    # threshold of 1e-6 asks for 5e-10 of the state.
    vdp = """system = ode
[equations]
x = y
y = mu*(1 - (x/X)^2)*y - x
[parameters]
mu = 1000
X = %s
[initial]
x = %s
y = 0
[integrator]
method = cvode_bdf
rtol = 1e-6
atol = 1e-6
[time]
end = 1000
samples = 301
"""
    for name, X in (("vdp.ini", "1"), ("vdp_mm.ini", "1000")):
        with open(os.path.join(sc.w, name), "w") as fh:
            fh.write(vdp % (X, 2 * float(X)))
    f = sc.run(os.path.join(sc.w, "vdp.ini"), "--verify")
    if f is not None:
        a = f["/verify"].attrs
        check(a["reference_method"] == "cvode_bdf" and a["reference_engine"] == "cvode" and
              a["reference_rtol"] == 1e-8 and "implicit" in a["reference_choice"],
              "stiff run (cvode_bdf): reference %s (%s) at rtol %g, chosen by '%s'"
              % (a["reference_method"], a["reference_engine"], a["reference_rtol"], a["reference_choice"]))
        ratio = a["reference_rhs_evals"] / f.attrs["rhs_evals"]
        check(1 <= ratio <= 10, "the implicit reference costs %.2gx the run's RHS evaluations (%d against %d; "
              "BDF at 100x the tolerance: 2-5x)" % (ratio, a["reference_rhs_evals"], f.attrs["rhs_evals"]))
    p = subprocess.run([sc.cl, "run", os.path.join(sc.w, "vdp_mm.ini"), "--verify", "-o", sc.w + "/mm.h5"],
                       capture_output=True, text=True, env=sc.env)
    check(p.returncode == 0 and "reference cvode_bdf (cvode)" in p.stdout and "reference chosen by auto" in p.stdout
          and "the state reaches |x| = 2e+03" in p.stdout and "--set verify.relative=on" in p.stdout
          and "verify.threshold=0.002" in p.stdout,
          "the summary names the reference and says how to set the threshold for states of 1e3: %s"
          % " / ".join(l.strip() for l in p.stdout.splitlines() if "reference" in l or "reaches" in l))
    g = sc.run(os.path.join(sc.w, "vdp_mm.ini"), "--verify", "--set", "verify.relative=on", "--set", "output.trajectory=on")
    h = sc.run(os.path.join(sc.w, "vdp_mm.ini"), "--verify", "--set", "verify.threshold=0.002", "--set", "output.trajectory=on")
    if g is not None and h is not None:
        scale = g["/verify"].attrs["state_scale"]
        xmax = np.max(np.abs(table(g, "/trajectory")["x"]))
        check(abs(scale - xmax) <= 1e-3 * xmax, "state_scale %.8g = max |x| of the outputs (%.8g)" % (scale, xmax))
        v = table(g, "/verify")
        past = v["t"][v["state_difference"] > 1e-6 * scale]
        hg = g.attrs.get("trust_horizon")
        check(len(past) > 0 and hg == past[0] and hg == h.attrs.get("trust_horizon") and hg > 100,
              "verify.relative = on: the horizon %s s = the first |dx| > 1e-6 x %.4g (by hand %s), as verify.threshold"
              " = 0.002 (%s s)" % (hg, scale, past[0] if len(past) else None, h.attrs.get("trust_horizon")))

    # ---- bad input: one message, exit 2 ----
    for key, want in [("verify.method=dop853", "the reference must be integrated independently"),
                      ("verify.method=rk4", "has no error control"),
                      ("verify.method=nonsense", "unknown method 'nonsense'")]:
        p = subprocess.run([sc.cl, "run", sc.dir + "/" + CHAOTIC, "--verify", "--set", key, "-o", sc.w + "/bad.h5"],
                           capture_output=True, text=True, env=sc.env)
        check(p.returncode == 2 and "verify.method" in p.stderr and want in p.stderr,
              "--set %s: exit %d, %s" % (key, p.returncode, p.stderr.strip()[:160]))
done()
