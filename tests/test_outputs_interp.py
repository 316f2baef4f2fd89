"""test_outputs_interp.py - integrator.outputs = interpolate with a method whose interpolant is of lower order.

ERKStep's Hermite interpolant has degree <= 5, so between step ends vern98 (order 9) outputs carry the
interpolant's error, 1e-6 .. 1e-5 on the chaotic double pendulum (data/scenes/double_pendulum.ini) at rtol
1e-11, against ~1e-11 at step ends. What must hold:
  - the last output time is an exact stop: the final state is the steps', so its energy error is of the
    exact run's size (theory: a step end carries the method's error, not the interpolant's), and with no
    output between the start and the end an interpolating run and an exact one take the same steps to the
    same final state (bit for bit: the interpolant is never asked);
  - the run says what interpolation cost: a warning (stderr and the file's `warnings`) naming the
    interpolant's degree against the method's order and the measured max |x_interp - x_stop| at outputs
    re-integrated to with a stop (attributes interpolation_checks, interpolation_error), which agrees with
    the interpolated outputs' distance from a tight reference (16 of 1000 outputs: within a factor 20
    below, never above by more than the run's own error);
  - outputs closer together than a step end at t_final too (the end a stop from the start);
  - the `outputs` attribute of an exact run says what made the outputs, "exact (stop time at every
    output)", not an interpolant ("Hermite").

    python3 tests/test_outputs_interp.py build/chaoslab data/scenes
"""
import os
import subprocess

from scene_check import Scenes, check, done, table, np

SCENE = "double_pendulum.ini"
RUN = ["--set", "integrator.method=vern98", "--set", "time.end=10", "--set", "time.samples=1001"]
TOL = ["--set", "integrator.rtol=1e-11", "--set", "integrator.atol=1e-11"]
STATE = ["theta1", "theta1_dot", "theta2", "theta2_dot"]


def states(f):
    tr = table(f, "/trajectory")
    return np.column_stack([tr[c] for c in STATE]), tr["energy_rel_error"]


with Scenes() as sc:
    exact = sc.run(SCENE, *RUN, *TOL, "--set", "integrator.outputs=exact")
    interp = sc.run(SCENE, *RUN, *TOL, "--set", "integrator.outputs=interpolate")
    ref = sc.run(SCENE, *RUN, "--set", "integrator.rtol=1e-14", "--set", "integrator.atol=1e-14",
                 "--set", "integrator.outputs=exact")
    if exact is not None and interp is not None and ref is not None:
        note = exact.attrs["outputs"]
        check(note == "exact (stop time at every output)" and "Hermite" not in note,
              "outputs attribute of an exact run: '%s' (what produced the outputs, no interpolant)" % note)
        xe, ee = states(exact)
        xi, ei = states(interp)
        xr, _ = states(ref)
        emax = np.max(np.abs(ee))
        check(np.max(np.abs(ei)) > 1e3 * emax,
              "the trap is there: interpolated max |dE/E0| %.2g against %.2g at exact stops"
              % (np.max(np.abs(ei)), emax))
        check(abs(ei[-1]) <= 10 * emax,
              "the final state is an exact stop: its |dE/E0| = %.2g, within 10x the exact run's max %.2g"
              % (abs(ei[-1]), emax))
        w = interp.attrs.get("warnings", "")
        check("integrator.outputs = interpolate with vern98 (order 9)" in w and "degree 5" in w and
              "max |x_interp - x_stop|" in w, "the file's warnings say what interpolation costs: %s" % w.strip())
        n = int(interp.attrs.get("interpolation_checks", 0))
        err = float(interp.attrs.get("interpolation_error", np.nan))
        truth = np.max(np.abs(xi - xr))
        own = np.max(np.abs(xi[-1] - xr[-1]))  # the run's own error at a step end
        check(10 <= n <= 16 and truth / 20 <= err <= truth + own,
              "interpolation_error %.2g at %d outputs against max |x_interp - x_ref| = %.2g over all 1001 "
              "(the run's own error at the end %.2g)" % (err, n, truth, own))
        check("interpolation_error" not in exact.attrs and "warnings" not in exact.attrs,
              "an exact run has no interpolation attributes and no warning")
    # the same steps to the same end when no output lies between: the end is never interpolated
    two = ["--set", "time.samples=2"]
    a = sc.run(SCENE, *RUN, *TOL, *two, "--set", "integrator.outputs=interpolate")
    b = sc.run(SCENE, *RUN, *TOL, *two, "--set", "integrator.outputs=exact")
    if a is not None and b is not None:
        xa, _ = states(a)
        xb, _ = states(b)
        check(np.array_equal(xa[-1], xb[-1]) and a.attrs["steps"] == b.attrs["steps"],
              "2 outputs: interpolate and exact end in the same state (max diff %.2g, %d and %d steps)"
              % (np.max(np.abs(xa[-1] - xb[-1])), a.attrs["steps"], b.attrs["steps"]))
    # outputs closer than a step (10001 over 10 s, steps ~0.03 s): the step that passes the last but one
    # output would pass the end too, unless the end is a stop from the start (a stop set only on the last
    # call lies behind the current time: ARKODE refuses it)
    dense = ["--set", "time.samples=10001", "--set", "integrator.outputs=interpolate"]
    for m, tol in (("vern98", TOL), ("cvode_adams", ["--set", "integrator.rtol=1e-10", "--set", "integrator.atol=1e-10"])):
        d = sc.run(SCENE, *RUN, "--set", "integrator.method=" + m, *tol, *dense)
        if d is not None:
            td = table(d, "/trajectory")
            check(td["t"][-1] == 10.0 and len(td["t"]) == 10001,
                  "%s, 10001 interpolated outputs: all written, the last at t = %.17g" % (m, td["t"][-1]))
    # an interpolant of the method's order (rk45, Hermite degree 4 for order 5): nothing lost, nothing measured
    # (the check re-integrates: it is paid only where auto would have stopped at every output)
    r45 = sc.run(SCENE, *RUN, "--set", "integrator.method=rk45", *TOL, "--set", "integrator.outputs=interpolate")
    if r45 is not None:
        check("interpolation_checks" not in r45.attrs and "warnings" not in r45.attrs,
              "rk45 interpolated: no interpolation check, no warning (attributes: %s)"
              % sorted(k for k in r45.attrs if k.startswith("interp") or k == "warnings"))
    # the summary's warning on stderr, also with --quiet
    p = subprocess.run([sc.cl, "run", os.path.join(sc.dir, SCENE), *RUN, *TOL, "--set", "time.samples=101",
                        "--set", "integrator.outputs=interpolate", "-o", os.path.join(sc.w, "w.h5"), "--quiet"],
                       capture_output=True, text=True, env=sc.env)
    check(p.returncode == 0 and "warning: integrator.outputs = interpolate with vern98" in p.stderr,
          "the warning on stderr: %s" % p.stderr.strip())
done()
