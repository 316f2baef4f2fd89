#!/bin/sh
# test_mpi.sh CHAOSLAB MPIRUN SCENES_DIR - the MPI sweep executor (built when CMake finds MPI):
#  - a 12-member Lyapunov sweep under `mpirun -np 1, 2, 3` x `--threads 1, 2` writes /lyapunov and
#    /lyapunov_history byte-identical to `chaoslab run --threads 1` (no MPI), records mpi_ranks and
#    threads, prints the summary once (rank 0), and the other ranks computed some of the members
#    (the summary counts the members rank 0 received; who computes what is dynamic, so the count
#    is checked over the runs with 2 and 3 ranks together);
#  - a member that fails (its step budget, integrator.max_steps, runs out) stops the run within
#    the timeout with exit 1 and the serial run's one-line message, and the incomplete file holds
#    the same rows as the serial run's;
#  - a scene without a sweep under mpirun: rank 0 runs it (the same trajectory), the others idle;
#  - a missing scene and bad usage give one message from rank 0 (the others stay silent);
#  - without mpirun, MPI is not initialised (mpi_ranks = 1).
# Every mpirun gets `timeout` (a protocol that hangs fails here instead of stalling ctest) and
# </dev/null (mpirun forwards its stdin to rank 0 and would eat a caller's input).
. "$(dirname "$0")/lib.sh"
MPIRUN=$2
SCENES=$3
export XDG_CACHE_HOME="$W/cache"
# Under AddressSanitizer (scripts/test --sanitize) Open MPI's own allocations, many in plugins it has
# unloaded by exit (no module name to suppress), are reported as leaks: leak checking is off for these
# runs (chaoslab's code paths are leak-checked by the tests without MPI).
export ASAN_OPTIONS="${ASAN_OPTIONS:-}${ASAN_OPTIONS:+:}detect_leaks=0"
# As root mpirun refuses to start without these; -np 3 on 2 cores needs oversubscription.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1

SWEEP=$SCENES/fig3_6_mle_sweep.ini
set -- --set 'initial.gamma=range(0, 1.1, 0.1)' --set time.end=20
DSETS="/lyapunov /lyapunov_history"

same_dsets() { # same_dsets A.h5 B.h5 DATASETS...: 0 when every dataset dumps to the same bytes
    a=$1; b=$2; shift 2
    for d in "$@"; do
        "$CL" dump "$a" "$d" --binary >"$W/da" 2>/dev/null && "$CL" dump "$b" "$d" --binary >"$W/db" 2>/dev/null &&
            [ -s "$W/da" ] && cmp -s "$W/da" "$W/db" || return 1
    done
    return 0
}
attr() { "$CL" info "$1" --attr "$2" 2>/dev/null; }

# The reference: one process, one thread, no MPI.
"$CL" run "$SWEEP" -o "$W/ref.h5" --threads 1 -q "$@" || fail "the reference sweep does not run"
[ "$(attr "$W/ref.h5" mpi_ranks)" = 1 ] && pass "without mpirun: mpi_ranks = 1" ||
    fail "without mpirun: mpi_ranks = '$(attr "$W/ref.h5" mpi_ranks)' (want 1)"

remote=0
for np in 1 2 3; do
    for t in 1 2; do
        what="mpirun -np $np, --threads $t"
        rm -f "$W/m.h5"
        timeout 60 "$MPIRUN" -q -np $np "$CL" run "$SWEEP" -o "$W/m.h5" --threads $t "$@" </dev/null >"$W/out" 2>"$W/err"
        rc=$?
        got=$(sed -n 's/^ *\([0-9]*\) members from the other ranks.*/\1/p' "$W/out")
        if [ $rc -ne 0 ]; then
            fail "$what: exit $rc: $(cat "$W/err")"
        elif ! same_dsets "$W/ref.h5" "$W/m.h5" $DSETS; then
            fail "$what: the datasets differ from the serial run's"
        elif [ "$(attr "$W/m.h5" mpi_ranks)" != $np ] || [ "$(attr "$W/m.h5" threads)" != $t ]; then
            fail "$what: mpi_ranks = $(attr "$W/m.h5" mpi_ranks), threads = $(attr "$W/m.h5" threads)"
        elif [ "$(grep -c '^chaoslab: ' "$W/out")" -ne 1 ] || [ -s "$W/err" ]; then
            fail "$what: the summary is not printed exactly once, or something went to stderr: $(cat "$W/out" "$W/err")"
        else
            remote=$((remote + ${got:-0}))
            pass "$what: datasets byte-identical to the serial run, mpi_ranks = $np, threads = $t${got:+, $got members from the other ranks}"
        fi
    done
done

[ $remote -gt 0 ] && pass "the other ranks computed $remote members of the runs with 2 and 3 ranks" ||
    fail "the other ranks computed no member in any run with 2 or 3 ranks"

# A failing member: with t = 0 .. 5 s, member 7 (gamma(0) = 0.7) is the first in member order to
# exhaust 250 steps; members after it are being computed by the other ranks when it fails.
set -- --set 'initial.gamma=range(0, 1.1, 0.1)' --set time.end=5 --set integrator.max_steps=250
"$CL" run "$SWEEP" -o "$W/f.h5" --threads 1 -q "$@" 2>"$W/ref.err"
rc=$?
mv "$W/f.incomplete.h5" "$W/fref.h5" 2>/dev/null
if [ $rc -ne 1 ] || ! grep -q 'sweep member 7 ' "$W/ref.err"; then
    fail "the serial failing sweep: exit $rc, $(cat "$W/ref.err")"
fi
for np in 2 3; do
    what="mpirun -np $np, a failing member"
    timeout 30 "$MPIRUN" -q -np $np "$CL" run "$SWEEP" -o "$W/f.h5" --threads 2 -q "$@" </dev/null >"$W/out" 2>"$W/err"
    rc=$?
    if [ $rc -eq 124 ]; then
        fail "$what: hangs (killed after 30 s)"
    elif [ $rc -ne 1 ] || ! cmp -s "$W/err" "$W/ref.err"; then
        fail "$what: exit $rc (want 1), message '$(cat "$W/err")' (want the serial run's '$(cat "$W/ref.err")')"
    elif [ -e "$W/f.h5" ] || ! same_dsets "$W/fref.h5" "$W/f.incomplete.h5" $DSETS; then
        fail "$what: the incomplete file differs from the serial run's (or a complete one was written)"
    else
        pass "$what: exit 1, the serial run's one-line message, the same incomplete file"
    fi
    rm -f "$W/f.incomplete.h5"
done

# A scene without a sweep: rank 0 runs it, the others idle and exit 0.
ONE=$SCENES/fig2_4_heun.ini
"$CL" run "$ONE" -o "$W/one.h5" -q 2>/dev/null
timeout 30 "$MPIRUN" -q -np 2 "$CL" run "$ONE" -o "$W/onem.h5" </dev/null >"$W/out" 2>"$W/err"
rc=$?
if [ $rc -ne 0 ] || ! same_dsets "$W/one.h5" "$W/onem.h5" /trajectory; then
    fail "mpirun -np 2, no sweep: exit $rc, or the trajectory differs: $(cat "$W/err")"
elif [ "$(grep -c '^chaoslab: ' "$W/out")" -ne 1 ] || [ "$(attr "$W/onem.h5" mpi_ranks)" != 2 ]; then
    fail "mpirun -np 2, no sweep: summary printed $(grep -c '^chaoslab: ' "$W/out") times, mpi_ranks = $(attr "$W/onem.h5" mpi_ranks)"
else
    pass "mpirun -np 2, no sweep: rank 0 ran it (same trajectory), the other rank idled, exit 0"
fi

# Killed under mpirun (SIGTERM to mpirun, as a batch system does), then --resume under mpirun: the
# datasets equal the serial run's (the ranks exchange the scene's member indices).
printf '[initial]\ngamma = range(1.0, 3.0, 0.0625)\ntheta = pi\n[time]\nend = 2000\n[lyapunov]\nexponents = 2\n' > "$W/kill.ini"
"$CL" run "$W/kill.ini" -o "$W/kill_ref.h5" --threads 1 --quiet
timeout 60 "$MPIRUN" -q -np 2 "$CL" run "$W/kill.ini" -o "$W/kill.h5" --threads 1 --quiet </dev/null >"$W/out" 2>"$W/err" &
kpid=$!
# until rank 0 journals a finished member (a few kB): the event, with lib.sh's 60 s guard as the failure
wait_size "$W/kill.resume" 4000 || fail "mpirun -np 2: no member journaled within 60 s"
kill -TERM $kpid
wait $kpid
krc=$?
# the guard against a hang, not a time limit: the 31 members left take ~70 s under the sanitizers
timeout 240 "$MPIRUN" -q -np 2 "$CL" run "$W/kill.ini" -o "$W/kill.h5" --threads 1 --resume </dev/null >"$W/out2" 2>"$W/err2"
rc=$?
if [ $krc -ne 0 ] && [ $rc -eq 0 ] && grep -q '^  resumed   ' "$W/out2" && same_dsets "$W/kill_ref.h5" "$W/kill.h5" /lyapunov; then
    pass "mpirun killed, then --resume under mpirun: $(sed -n 's/^  resumed   //p' "$W/out2"); /lyapunov equals the serial run's"
else
    fail "mpirun killed (exit $krc: $(cat "$W/err")), then --resume (exit $rc): $(cat "$W/out2" "$W/err2" | head -5)"
fi

# A scene that does not load: one message, exit 2, no hang.
timeout 30 "$MPIRUN" -q -np 2 "$CL" run "$W/missing.ini" </dev/null >"$W/out" 2>"$W/err"
rc=$?
if [ $rc -eq 2 ] && [ "$(wc -l <"$W/err")" -eq 1 ] && grep -q 'cannot read the scene' "$W/err"; then
    pass "mpirun -np 2, a missing scene: exit 2, one message"
else
    fail "mpirun -np 2, a missing scene: exit $rc, '$(cat "$W/err")'"
fi

# Bad usage: every rank parses the command line; only rank 0 says what is wrong.
timeout 30 "$MPIRUN" -q -np 2 "$CL" run "$ONE" --bogus </dev/null >"$W/out" 2>"$W/err"
rc=$?
if [ $rc -eq 2 ] && [ "$(wc -l <"$W/err")" -eq 1 ] && [ ! -s "$W/out" ]; then
    pass "mpirun -np 2, bad usage: exit 2, one message: $(cat "$W/err")"
else
    fail "mpirun -np 2, bad usage: exit $rc, stderr '$(cat "$W/err")', stdout '$(cat "$W/out")'"
fi

echo "$fails failure(s)"
exit $fails
