#!/bin/sh
# test_stability_cli.sh CHAOSLAB SOURCE_DIR - stability-limited steps in `chaoslab run`'s summary
# and file (docs/manual/methods.md, "Stability-limited steps"): the stiff Prothero-Robinson problem with rk45 prints
# the stability line, says it is mostly stability-limited and names cvode_bdf; the file records
# the counts (they sum to the step attempts); the thesis's non-stiff orbit prints no stability line
# and records 0; integrator.stability = off prints none and records none; = on where it cannot
# check is refused (exit 2, the key named).
. "$(dirname "$0")/lib.sh"
SRC=$(cd "$2" && pwd)
export XDG_CACHE_HOME="$W/xdg"
cd "$W" || exit 1

cat > pr.ini <<'EOF'
system = ode
[equations]
x = -L*(x - cos(t)) - sin(t)
[parameters]
L = 1e4
[initial]
x = 1
[integrator]
method = rk45
rtol = 1e-6
atol = 1e-6
[time]
end = 2
samples = 11
EOF

if "$CL" run pr.ini -o pr.h5 > out.txt 2> err.txt; then
    line=$(grep '^  stability ' out.txt)
    if [ -n "$line" ] && grep -q 'mostly stability-limited' out.txt && grep -q 'integrator.method = cvode_bdf' out.txt; then
        pass "stiff: the summary says so and names cvode_bdf ($line)"
    else
        fail "stiff: no stability line or advice in: $(cat out.txt)"
    fi
    lim=$("$CL" info pr.h5 --attr steps_stability_limited)
    acc=$("$CL" info pr.h5 --attr steps_accuracy_limited)
    att=$("$CL" info pr.h5 --attr step_attempts)
    # >= 99 %: rk45's stability interval on the real axis is [-3.3, 0], so h_stab = 3.3 / L = 3.3e-4 s, 200 x
    # below the accuracy step on the smooth solution cos t, ~rtol^(1/5) = 0.06 s: every step but the few of
    # the start (the ramp from h0, < 60 of ~6000) is stability-limited (6720 of 6720 measured)
    if [ "$((lim + acc))" -eq "$att" ] && [ "$((100 * lim))" -ge "$((99 * att))" ]; then
        pass "stiff: the file records $lim stability-limited and $acc accuracy-limited of $att attempts"
    else
        fail "stiff: steps_stability_limited $lim + steps_accuracy_limited $acc vs step_attempts $att"
    fi
else
    fail "stiff run failed: $(cat err.txt)"
fi

if "$CL" run pr.ini -o off.h5 --set integrator.stability=off > out.txt 2> err.txt; then
    if ! grep -q '^  stability ' out.txt && ! "$CL" info off.h5 --attr steps_stability_limited > /dev/null 2>&1; then
        pass "integrator.stability = off: no stability line, no counts in the file"
    else
        fail "integrator.stability = off: $(cat out.txt)"
    fi
else
    fail "stiff run with integrator.stability = off failed: $(cat err.txt)"
fi

if "$CL" run "$SRC/data/scenes/fig2_6_dop853_precise.ini" -o orbit.h5 --set time.end=20 > out.txt 2> err.txt; then
    lim=$("$CL" info orbit.h5 --attr steps_stability_limited)
    if ! grep -q '^  stability ' out.txt && [ "$lim" = 0 ]; then
        pass "thesis orbit (fig2_6_dop853_precise): no stability line, 0 stability-limited steps recorded"
    else
        fail "thesis orbit: steps_stability_limited = $lim; $(grep stability out.txt)"
    fi
else
    fail "thesis orbit run failed: $(cat err.txt)"
fi

refused() { # refused WHAT SETS...: exit 2 and the key named
    what=$1
    shift
    "$CL" run pr.ini -o bad.h5 "$@" > out.txt 2> err.txt
    rc=$?
    if [ "$rc" -eq 2 ] && grep -q 'integrator.stability' err.txt; then
        pass "integrator.stability = on $what: refused ($(cat err.txt))"
    else
        fail "integrator.stability = on $what: exit $rc: $(cat err.txt)"
    fi
}
refused "with cvode_bdf" --set integrator.stability=on --set integrator.method=cvode_bdf
refused "with fixed steps" --set integrator.stability=on --set integrator.method=rk4 --set integrator.dt=1e-4

echo "$fails failure(s)"
[ "$fails" -eq 0 ]
