#!/bin/sh
# test_on_failure.sh CHAOSLAB - sweep.on_failure: a 6-member sweep of a scene-defined ode
# x' = -1, y' = sqrt(x + c) from x = y = 0 over t = 0 .. 1, whose right-hand side is not finite
# from t = c on: members 2 (c = 0.5) and 4 (c = 0.75) fail at t = c, the others finish.
#  - stop (the default): exit 1, OUT.incomplete.h5 and no OUT.h5, as before;
#  - record: exit 0, a complete OUT.h5; /failures holds exactly members 2 and 4 (c, member,
#    t_reached within 1e-6 of c: the singularity is found where the step size collapses, a few
#    1e-7 past it; status 1), failed_members = 2, one message line per failed member; the other
#    datasets dump to the same bytes as a sweep of only the four finishing members;
#  - record without failures: failed_members = 0 and an empty /failures; without a sweep the key is
#    ignored (a failing single run still exits 1);
#  - under `mpirun -np 2` (when mpirun exists): the same datasets, exit 0.
. "$(dirname "$0")/lib.sh"
export XDG_CACHE_HOME="$W/cache"
attr() { "$CL" info "$1" --attr "$2" 2>/dev/null; }
same() { # same A.h5 B.h5 DATASET: both dump to the same bytes
    "$CL" dump "$1" "$3" --binary >"$W/da" 2>/dev/null && "$CL" dump "$2" "$3" --binary >"$W/db" 2>/dev/null &&
        [ -s "$W/da" ] && cmp -s "$W/da" "$W/db"
}
cat >"$W/s.ini" <<'INI'
system = ode
[equations]
x = -1
y = sqrt(x + c)
[parameters]
c = [2, 3, 0.5, 2.5, 0.75, 1.5]
[initial]
x = 0
y = 0
[time]
end = 1
samples = 11
INI
cd "$W" || exit 1

"$CL" run s.ini -o stop.h5 -q 2>err
rc=$?
if [ $rc -eq 1 ] && [ ! -e stop.h5 ] && [ -e stop.incomplete.h5 ] && [ "$(grep -c . err)" = 1 ] &&
    grep -q 'sweep member 2 (parameters.c = 0.5)' err; then
    pass "on_failure = stop: exit 1, one message, stop.incomplete.h5"
else
    fail "on_failure = stop: exit $rc, $(cat err)"
fi

"$CL" run s.ini -o rec.h5 --set sweep.on_failure=record >out 2>err
rc=$?
if [ $rc -ne 0 ] || [ ! -e rec.h5 ] || [ -e rec.incomplete.h5 ] || [ "$(attr rec.h5 complete)" != 1 ]; then
    fail "on_failure = record: exit $rc, files $(ls), $(cat err)"
else
    pass "on_failure = record: exit 0, a complete file"
fi
grep -q '^  failed    2 of the 6 members' out && grep -q 'warning: 2 of the 6 sweep members failed' err &&
    pass "the summary and a warning count the failed members" || fail "summary: $(cat out err)"
[ "$(attr rec.h5 failed_members)" = 2 ] && pass "failed_members = 2" ||
    fail "failed_members = '$(attr rec.h5 failed_members)'"
"$CL" dump rec.h5 /failures >fl 2>&1
if awk 'NR == 1 { ok = $0 == "# parameters.c member t_reached status"; next }
        { n++; c = (n == 1 ? 0.5 : 0.75); m = (n == 1 ? 2 : 4)
          d = $3 - c; if (d < 0) d = -d
          ok = ok && $1 == c && $2 == m && d < 1e-6 && $4 == 1 }
        END { exit !(ok && n == 2) }' fl; then
    pass "/failures: members 2 and 4, t_reached within 1e-6 of c, status 1"
else
    fail "/failures: $(cat fl)"
fi
attr rec.h5 /failures/messages >msg
if [ "$(grep -c . msg)" = 2 ] && grep -q '^member 2 (parameters.c = 0.5): ode is singular at t = 0.5' msg &&
    grep -q '^member 4 (parameters.c = 0.75): ode is singular at t = 0.75' msg; then
    pass "/failures messages: one line per failed member"
else
    fail "/failures messages: $(cat msg)"
fi
"$CL" run s.ini -o ok.h5 -q --set 'parameters.c=[2, 3, 2.5, 1.5]' || fail "the finishing members alone do not run"
same rec.h5 ok.h5 /trajectory && pass "/trajectory equals a sweep of the finishing members only" ||
    fail "/trajectory differs from a sweep of the finishing members only"

"$CL" run s.ini -o none.h5 -q --set 'parameters.c=[2, 3]' --set sweep.on_failure=record
rc=$?
if [ $rc -eq 0 ] && [ "$(attr none.h5 failed_members)" = 0 ] && [ "$("$CL" dump none.h5 /failures | grep -vc '^#')" = 0 ]; then
    pass "record without failures: failed_members = 0, /failures empty"
else
    fail "record without failures: exit $rc, failed_members = '$(attr none.h5 failed_members)'"
fi
"$CL" run s.ini -o single.h5 -q --set parameters.c=0.5 --set sweep.on_failure=record 2>/dev/null
rc=$?
[ $rc -eq 1 ] && [ ! -e single.h5 ] && pass "without a sweep on_failure is ignored: exit 1" ||
    fail "a failing single run with on_failure = record: exit $rc"

# Member 0 fails (c = 0.5): the summary gives the numbers of the first member that finished (member
# 1, c = 2) and says so; they are a single run's at c = 2 (the same scene, members are independent);
# lambda_1's range is over the finishing members; the size estimate names /failures as what it
# could not count (no surface: no crossings to blame).
cat >"$W/f0.ini" <<'INI'
system = ode
[equations]
x = -1
y = sqrt(x + c)
[parameters]
c = [0.5, 2, 3, 0.75]
[initial]
x = 0
y = 0
[time]
end = 1
[lyapunov]
exponents = 1
tau = 0.1
[chaos]
indicators = megno, fli
vectors = 1
tau = 0.1
[sweep]
on_failure = record
INI
"$CL" run f0.ini -o f0.h5 >f0.out 2>f0.err
rc=$?
"$CL" run f0.ini -o one.h5 --set parameters.c=2 >one.out 2>&1
who='(member 1, parameters.c = 2: the first that finished; member 0 failed)'
val() { sed -n "/^  $2 /{n;p;}" "$1" | sed 's/; see.*//; s/^ *//'; } # the line after the label
if [ $rc -eq 0 ] && grep -qF "  chaos     1 deviation vectors, chaos.tau = 0.1 s $who:" f0.out &&
    [ -n "$(val one.out chaos)" ] && [ "$(val f0.out chaos)" = "$(val one.out chaos)" ]; then
    pass "member 0 failed: the chaos line gives member 1's indicators and says so: $(val f0.out chaos)"
else
    fail "member 0 failed: chaos line '$(grep -A1 '^  chaos ' f0.out | tr '\n' ' ')' (a single run at c = 2: '$(val one.out chaos)')"
fi
if grep -qF "random basis $who, counted 1 s:" f0.out && [ -n "$(val one.out lyapunov)" ] &&
    [ "$(val f0.out lyapunov)" = "$(val one.out lyapunov)" ] &&
    grep -q '^            lambda_1 over the 4 members: -0.203517 .. -0.155355 1/s (largest at parameters.c = 3)' f0.out; then
    pass "member 0 failed: the lyapunov lines give member 1's exponent and the finishing members' range"
else
    fail "member 0 failed: lyapunov lines '$(grep -A2 '^  lyapunov ' f0.out | tr '\n' ' ')'"
fi
if grep -q '^  wrote     f0.h5, [0-9.]* kB (estimated [0-9.]* kB without the rows of /failures)' f0.out &&
    ! grep -q crossings f0.out; then
    pass "member 0 failed: the estimate names /failures as not counted, no crossings: $(grep '^  wrote' f0.out)"
else
    fail "the size estimate: $(grep '^  wrote' f0.out)"
fi
"$CL" run f0.ini -o f0.h5 --dry-run >f0.plan 2>&1
grep -q '^            the rows of /failures are not known before the integration: counted as 0 here' f0.plan &&
    ! grep -q crossings f0.plan && pass "--dry-run: the rows of /failures are not known, no crossings named" ||
    fail "--dry-run: $(grep -A1 '^  file' f0.plan)"
"$CL" run f0.ini -o none0.h5 --set 'parameters.c=[0.5, 0.75]' >n0.out 2>&1
grep -q '^  chaos     .*(no member finished)$' n0.out && grep -q '^  lyapunov  .*(no member finished)$' n0.out &&
    ! grep -q '^  energy' n0.out && pass "every member failed: the summary says no member finished" ||
    fail "every member failed: $(cat n0.out)"

MPIRUN=$(command -v mpirun || true)
if [ -n "$MPIRUN" ]; then
    # Under AddressSanitizer Open MPI's own allocations (many in plugins unloaded by exit) read as leaks:
    # no leak checking for the mpirun runs (as in test_mpi.sh).
    export ASAN_OPTIONS="${ASAN_OPTIONS:-}${ASAN_OPTIONS:+:}detect_leaks=0"
    export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
    for t in 1 2; do
        rm -f m.h5
        timeout 60 "$MPIRUN" -q -np 2 "$CL" run s.ini -o m.h5 --threads $t -q --set sweep.on_failure=record \
            </dev/null >mout 2>merr
        rc=$?
        if [ $rc -ne 0 ]; then
            fail "mpirun -np 2 --threads $t, record: exit $rc: $(cat merr)"
        elif ! same rec.h5 m.h5 /trajectory || ! same rec.h5 m.h5 /failures ||
            [ "$(attr m.h5 failed_members)" != 2 ] || [ "$(attr m.h5 mpi_ranks)" != 2 ]; then
            fail "mpirun -np 2 --threads $t, record: the datasets differ from one process's"
        else
            pass "mpirun -np 2 --threads $t, record: exit 0, the same /trajectory and /failures"
        fi
    done
else
    echo "SKIP: no mpirun"
fi
[ $fails -eq 0 ] && echo "all passed" || echo "$fails failed"
exit $((fails != 0))
