#!/bin/sh
# hard.sh CHAOSLAB - the hard cases at the command line (ctest label "hard"): each states its
# expectation and prints the measured number.
#   singular geometry, stiffness, output safety (unwritable, full disk), SIGINT/SIGTERM,
#   reproducibility.
set -u
CL=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
fails=0
pass() { echo "PASS: $*"; }
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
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

# 2. Stiffness: k = 1e6, m = 1. An explicit method with a step budget runs out and says how far
# it got, the step size, and suggests cvode_bdf.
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
    pass "stiff spring, dop853 with 2000 steps: $(echo "$msg" | sed 's/.*\(the run got to t = [0-9.]*\).*\(with step size [0-9.e-]*\).*/\1 \2/')"
else
    fail "stiffness message: rc $rc: $msg"
fi
# cvode_bdf completes the same scene; its energy error is measured and bounded loosely: BDF
# orders 3-5 are not stable on the imaginary axis, so an undamped stiff oscillation is not
# conserved to the tolerance (BDF 2 damps it instead); dop853 at its stability limit does better.
if "$CL" run "$W/stiff.ini" -o "$W/bdf.h5" --set integrator.method=cvode_bdf --set integrator.rtol=1e-10 \
    --set integrator.atol=1e-10 --set integrator.max_steps=1e8 --quiet 2> "$W/err"; then
    e=$(attr "$W/bdf.h5" max_energy_error)
    rm -f "$W/dop.h5"
    "$CL" run "$W/stiff.ini" -o "$W/dop.h5" --set integrator.max_steps=1e8 --quiet || fail "dop853 with an unlimited step budget on the stiff scene"
    ed=$(attr "$W/dop.h5" max_energy_error)
    if awk -v e="$e" 'BEGIN{exit !(e < 1e-4)}'; then
        pass "stiff spring: cvode_bdf (rtol 1e-10) completes 10 s, max |dE/E0| = $e (< 1e-4; dop853 rtol 1e-8: $ed, $(attr "$W/dop.h5" steps) steps vs BDF $(attr "$W/bdf.h5" steps))"
    else
        fail "cvode_bdf energy error $e"
    fi
else
    fail "cvode_bdf on the stiff scene: $(cat "$W/err")"
fi

# 9. Output safety. A good scene; an existing output file that must survive every failure.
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

# SIGINT during a long run: the partial file holds what was computed, is readable, is marked
# incomplete; the target is untouched.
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
sleep 2
kill -INT $pid
wait $pid; rc=$?
rows=$("$CL" dump "$W/keep.incomplete.h5" /section 2>/dev/null | grep -vc '^#')
if [ $rc -eq 1 ] && grep -q "interrupted at t = " "$W/err" && cmp -s "$W/keep.h5" "$W/keep.ref" &&
    [ "$(attr "$W/keep.incomplete.h5" complete)" = 0 ] && h5dump -H "$W/keep.incomplete.h5" > /dev/null 2>&1 && [ "$rows" -gt 10 ]; then
    pass "SIGINT after 2 s: exit 1, $rows crossings kept in keep.incomplete.h5 (complete = 0, h5dump reads it), target untouched"
else
    fail "SIGINT: rc $rc, $(cat "$W/err"), rows $rows"
fi
rm -f "$W/keep.incomplete.h5"
# SIGTERM twice: the second exits at once and removes the temporary file.
"$CL" run "$W/long.ini" -o "$W/keep.h5" > /dev/null 2>&1 &
pid=$!
sleep 1
kill -TERM $pid; sleep 0.05; kill -TERM $pid 2>/dev/null
wait $pid; rc=$?
sleep 0.2
if [ $rc -ne 0 ] && cmp -s "$W/keep.h5" "$W/keep.ref" && ! ls "$W" | grep -q 'tmp\.'; then
    pass "SIGTERM twice: exit $rc (1: stopped cleanly before the second; 143: the second ended it), no temporary file left, target untouched"
else
    fail "second SIGTERM: rc $rc; $(ls "$W")"
fi

# 11. Reproducibility: the same scene twice gives bit-identical datasets.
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
