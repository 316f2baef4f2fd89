#!/bin/sh
# hard.sh CHAOSLAB - the hard cases at the command line (ctest label "hard"): each states its
# expectation and prints the measured number.
#   singular geometry, stiffness, output safety (unwritable, full disk), SIGINT/SIGTERM,
#   reproducibility.
. "$(dirname "$0")/../lib.sh"
attr() { "$CL" info "$1" --attr "$2" 2>/dev/null; }
no_nonfinite() { # no NaN or Inf in any dataset of $1
    for ds in $("$CL" info "$1" | awk '/^  \//{print $1}'); do
        if "$CL" dump "$1" "$ds" | grep -v '^#' | grep -qiE 'nan|inf'; then return 1; fi
    done
    return 0
}

# 1. Near-singular geometry: M < r1 + r2 and a symmetric start (x1 = x2 for all t) that drives
# the masses head-on into each other at gamma = pi/3. Expect: exit 1, the message names t and
# the state, the results up to then kept in sing.incomplete.h5 (complete = 0), no NaN/Inf.
cat > "$W/sing.ini" <<'EOS'
[parameters]
M = 1
l0 = 0.5
[initial]
gamma_dot = 1
theta = pi
theta_dot = -1
[time]
end = 10
EOS
"$CL" run "$W/sing.ini" -o "$W/sing.h5" > "$W/out" 2> "$W/err"; rc=$?
msg=$(cat "$W/err")
if [ $rc -eq 1 ] && echo "$msg" | grep -q "singular at t = 0.83" && echo "$msg" | grep -q "gamma = 1.047" &&
    [ ! -e "$W/sing.h5" ] && [ "$(attr "$W/sing.incomplete.h5" complete)" = 0 ] && no_nonfinite "$W/sing.incomplete.h5"; then
    pass "masses meet at t = $(attr "$W/sing.incomplete.h5" t_reached)+ (gamma = pi/3 = 1.0472): exit 1, state named, partial file kept and marked incomplete, no NaN"
else
    fail "singular geometry: rc $rc: $msg"
fi
h5dump -H "$W/sing.incomplete.h5" > /dev/null 2>&1 && pass "the incomplete file is readable by h5dump" || fail "incomplete file unreadable"

# 2. Stiffness: k = 1e6, m = 1. The default method (explicit; the scene names none, so the default of
# integrator.method in `chaoslab run --help`) with a step budget runs out and says how far it got, the
# step size, and suggests cvode_bdf.
def=$("$CL" run --help | awk '$1 == "integrator.method" {print $4}')
cat > "$W/stiff.ini" <<'EOS'
[parameters]
k = 1e6
m1 = 1
m2 = 1
[initial]
gamma_dot = 1
theta = pi
theta_dot = 1
[integrator]
rtol = 1e-8
atol = 1e-8
max_steps = 2000
[time]
end = 10
EOS
"$CL" run "$W/stiff.ini" -o "$W/stiff.h5" > "$W/out" 2> "$W/err"; rc=$?
msg=$(cat "$W/err")
if [ $rc -eq 1 ] && echo "$msg" | grep -q "step budget exhausted" && echo "$msg" | grep -q "the run got to t = " &&
    echo "$msg" | grep -q "with step size" && echo "$msg" | grep -q "cvode_bdf"; then
    pass "stiff spring, the default $def with 2000 steps: $(echo "$msg" | sed 's/.*\(the run got to t = [0-9.]*\).*\(with step size [0-9.e-]*\).*/\1 \2/')"
else
    fail "stiffness message: rc $rc: $msg"
fi
# cvode_bdf completes the same scene; its energy error is measured and bounded loosely: BDF
# orders 3-5 are not stable on the imaginary axis, so an undamped stiff oscillation is not
# conserved to the tolerance (BDF 2 damps it instead); the explicit default at its stability limit does better.
if "$CL" run "$W/stiff.ini" -o "$W/bdf.h5" --set integrator.method=cvode_bdf --set integrator.rtol=1e-10 \
    --set integrator.atol=1e-10 --set integrator.max_steps=1e8 --quiet 2> "$W/err"; then
    e=$(attr "$W/bdf.h5" max_energy_error)
    rm -f "$W/erk.h5"
    "$CL" run "$W/stiff.ini" -o "$W/erk.h5" --set integrator.max_steps=1e8 --quiet || fail "$def with an unlimited step budget on the stiff scene"
    ed=$(attr "$W/erk.h5" max_energy_error)
    # 1e-4: BDF's order 3-5 drift on an undamped oscillation (5e-6 measured at rtol 1e-10), with a margin of 20
    if awk -v e="$e" 'BEGIN{exit !(e < 1e-4)}'; then
        pass "stiff spring: cvode_bdf (rtol 1e-10) completes 10 s, max |dE/E0| = $e (< 1e-4; $(attr "$W/erk.h5" method) rtol 1e-8: $ed, $(attr "$W/erk.h5" steps) steps vs BDF $(attr "$W/bdf.h5" steps))"
    else
        fail "cvode_bdf energy error $e"
    fi
else
    fail "cvode_bdf on the stiff scene: $(cat "$W/err")"
fi

# 3. Output safety. A good scene; an existing output file that must survive every failure.
printf '[initial]\ngamma = 1.82\ntheta = pi\n[time]\nend = 20\nsamples = 20001\n' > "$W/good.ini"
printf 'precious bytes\n' > "$W/keep.h5"; cp "$W/keep.h5" "$W/keep.ref"
# an unwritable place (as root every directory is writable, so use /proc)
"$CL" run "$W/good.ini" -o /proc/chaoslab_test.h5 > /dev/null 2> "$W/err"; rc=$?
[ $rc -eq 1 ] && grep -q "cannot create the HDF5 file" "$W/err" && pass "unwritable output: exit 1: $(cat "$W/err")" ||
    fail "unwritable output: rc $rc $(cat "$W/err")"
# a full disk: a file-size limit of 64 KiB (ulimit -f, SIGXFSZ ignored: writes fail with EFBIG)
(ulimit -f 128; trap '' XFSZ; "$CL" run "$W/good.ini" -o "$W/keep.h5" > /dev/null 2> "$W/err"); rc=$?
if [ $rc -eq 1 ] && cmp -s "$W/keep.h5" "$W/keep.ref" && ! ls "$W" | grep -q 'tmp\.'; then
    pass "full disk (64 KiB file limit): exit 1, existing file byte-identical, no temporary left: $(cat "$W/err")"
else
    fail "full disk: rc $rc, $(cat "$W/err"); $(ls "$W")"
fi

# 4. SIGINT during a long run: the partial file holds what was computed (the crossings up to where it
# stopped: as many in the first 20 s as a run that ends there; the orbit is chaotic, so 20 s where a
# difference of rounding size, e^(lambda t) 1e-13 with lambda < 1/s, stays below 1e-4), is readable, is
# marked incomplete; the target is untouched.
# The signal follows the event "integrating" (the temporary file exists: the run's handlers are in
# place), not a fixed sleep.
cat > "$W/long.ini" <<'EOS'
[initial]
gamma = 3.1
theta = pi
[integrator]
rtol = 1e-13
atol = 1e-13
[time]
end = 1e6
[section]
surface = gamma = 0
EOS
"$CL" run "$W/long.ini" -o "$W/keep.h5" > /dev/null 2> "$W/err" &
pid=$!
wait_for "$W/keep.h5.tmp.$pid.*" || fail "SIGINT: no temporary file within 60 s"
kill -INT $pid
wait $pid; rc=$?
rows=$("$CL" dump "$W/keep.incomplete.h5" /section 2>/dev/null | grep -vc '^#')
# the crossings before min(t reached, 20 s) - 0.5 s (clear of where either run ends), against the reference
tcut=$(attr "$W/keep.incomplete.h5" t_reached | awk '{t = $1 < 20 ? $1 : 20; print t - 0.5}')
"$CL" run "$W/long.ini" -o "$W/short.h5" --set time.end=21 --quiet || fail "SIGINT: the reference run"
before() { "$CL" dump "$1" /section 2>/dev/null | awk -v c="$tcut" '!/^#/ && $1 < c' | wc -l; }
kept=$(before "$W/keep.incomplete.h5") want=$(before "$W/short.h5")
if [ $rc -eq 1 ] && grep -q "interrupted at t = " "$W/err" && cmp -s "$W/keep.h5" "$W/keep.ref" &&
    [ "$(attr "$W/keep.incomplete.h5" complete)" = 0 ] && h5dump -H "$W/keep.incomplete.h5" > /dev/null 2>&1 &&
    [ "$kept" -eq "$want" ]; then
    pass "SIGINT while integrating: exit 1, the crossings kept in keep.incomplete.h5 (the $kept before t = $tcut as in a run to 21 s; complete = 0, h5dump reads it), target untouched"
else
    fail "SIGINT: rc $rc, $(cat "$W/err"), rows $rows, before t = $tcut: $kept kept, $want in the reference"
fi
rm -f "$W/keep.incomplete.h5"
# 5. SIGTERM twice: the first asks for a clean stop, the second ends the process at once with
# 128 + SIGTERM = 143 (cl_cli_on_signal's _exit(128 + sig)), leaving no temporary file. So that the
# second surely comes while the first stop is still under way, stderr is a FIFO whose pipe is full: the
# stop blocks in writing its message (after keep.incomplete.h5 appears) until the second signal.
rm -f "$W/short.h5"
mkfifo "$W/fifo"
exec 3<> "$W/fifo"
python3 -c '
import os
os.set_blocking(3, False)
for size in (65536, 4096, 1):   # writes of up to PIPE_BUF bytes are all or nothing: fill to the last byte
    try:
        while True:
            os.write(3, b"x" * size)
    except BlockingIOError:
        pass
'
"$CL" run "$W/long.ini" -o "$W/keep.h5" > /dev/null 2> "$W/fifo" &
pid=$!
wait_for "$W/keep.h5.tmp.$pid.*" || fail "SIGTERM: no temporary file within 60 s"
kill -TERM $pid
wait_for "$W/keep.incomplete.h5" || fail "SIGTERM: the first did not stop the run within 60 s"
kill -TERM $pid
wait $pid; rc=$?
exec 3<&-
if [ $rc -eq 143 ] && cmp -s "$W/keep.h5" "$W/keep.ref" && ! ls "$W" | grep -q 'tmp\.'; then
    pass "SIGTERM twice: exit 143 (128 + SIGTERM: the second ended it), no temporary file left, target untouched"
else
    fail "second SIGTERM: rc $rc (want 143); $(ls "$W")"
fi

# 6. Reproducibility: the same scene twice gives bit-identical datasets.
rm -f "$W/a.h5" "$W/b.h5"
if "$CL" run "$W/good.ini" -o "$W/a.h5" --quiet && "$CL" run "$W/good.ini" -o "$W/b.h5" --quiet &&
    "$CL" dump "$W/a.h5" /trajectory --binary > "$W/a.bin" && "$CL" dump "$W/b.h5" /trajectory --binary > "$W/b.bin" &&
    [ "$(wc -c < "$W/a.bin")" -eq $((20001 * 7 * 8)) ] && cmp -s "$W/a.bin" "$W/b.bin"; then
    pass "two runs of one scene: /trajectory bit-identical (20001 rows)"
else
    fail "repeated runs differ, or did not run: $(ls -l "$W"/a.bin "$W"/b.bin 2>&1)"
fi

echo "$fails failure(s)"
[ "$fails" -eq 0 ]
