#!/bin/sh
# test_cost.sh - `chaoslab run` says what a run will cost before it starts (src/cost.c, src/cli/run.c):
# --dry-run prints the plan and writes nothing; a run that cannot fit is refused (exit 2, one message
# naming the keys, nothing written, an existing output untouched): too big for the disk (a sweep of
# 1001 members x 1e9 output times: 64 TB, more than any disk here), too big for the memory (64
# Lyapunov histories of 1e9 re-orthonormalisations at once: 2.6 TB), and on a real small file system
# (a 128 kB tmpfs, where mounting works) both sides of the limit; the estimate before a large run
# and the size written next to it; the memory held against the peak RSS; the progress line on a
# terminal (under script(1), CHAOSLAB_PROGRESS_EVERY=0: a report at every call, so no check depends
# on how fast the machine is) for a trajectory, a section (reported at crossings), a Lyapunov run
# (at its stops) and a sweep.
# Usage: test_cost.sh CHAOSLAB SCENES_DIR [sanitize]   (sanitize: a sanitizer build, whose RSS is not the program's)
CL=$1
S=$2
SAN=$3
T=$(mktemp -d)
MNT=""
fails=0
cleanup() {
    if [ -n "$MNT" ]; then umount "$MNT" 2>/dev/null; fi
    rm -rf "$T"
}
trap cleanup EXIT
trap 'exit 1' INT TERM
export XDG_CACHE_HOME="$T/cache"

pass() { echo "PASS: $1"; }
fail() { echo "FAIL: $1"; fails=$((fails + 1)); }
check() { # check DESCRIPTION COMMAND...: pass when the command succeeds
    d=$1
    shift
    if "$@"; then pass "$d"; else fail "$d"; fi
}
# A guard: a run the check fails to refuse would write for hours; stop it (and its files go with $T).
run() { timeout 20 "$CL" run "$@"; }

# ---- --dry-run: the plan, nothing written ----
mkdir "$T/dry"
run "$S/fig3_6_mle_sweep.ini" --set time.end=50 -o "$T/dry/mle.h5" --threads 2 --dry-run >"$T/dry.out" 2>"$T/dry.err"
rc=$?
check "--dry-run exits 0 (rc $rc)" [ "$rc" -eq 0 ]
check "--dry-run writes no file, no temporary file, no journal ($(ls -A "$T/dry" | tr '\n' ' '))" \
    [ -z "$(ls -A "$T/dry")" ]
check "--dry-run: /lyapunov_history 16000 rows (32 members x (time.end - time.start)/lyapunov.tau = 500)" \
    grep -Eq '^  /lyapunov_history +16000 +3 ' "$T/dry.out"
check "--dry-run: the journal, the disk needed and free, the memory" \
    sh -c "grep -q '^  journal ' '$T/dry.out' && grep -Eq '^  disk .* needed, .* free in ' '$T/dry.out' && grep -q '^  memory ' '$T/dry.out'"
check "--dry-run: nothing on stderr" [ ! -s "$T/dry.err" ]
run "$S/fig3_9_section_gamma3_1.ini" -o "$T/dry/s.h5" --dry-run >"$T/drys.out"
check "--dry-run: crossings are not known in advance, said so" \
    sh -c "grep -Eq '^  /section +\\? +6 ' '$T/drys.out' && grep -q 'not known before the integration' '$T/drys.out'"

# ---- refused: too big for the disk ----
mkdir "$T/big"
printf 'an earlier result\n' >"$T/big/out.h5"
cp "$T/big/out.h5" "$T/keep"
run "$S/fig2_6_dop853_precise.ini" --set time.samples=1e9 --set 'initial.gamma=range(0, 1, 0.001)' \
    -o "$T/big/out.h5" >"$T/big.out" 2>"$T/big.err"
rc=$?
check "disk: refused with exit 2 (rc $rc)" [ "$rc" -eq 2 ]
check "disk: one line on stderr ($(wc -l <"$T/big.err"))" [ "$(wc -l <"$T/big.err")" -eq 1 ]
check "disk: the message names time.samples, the members, the size and the free space: $(cat "$T/big.err")" \
    grep -Eq 'the run would write [0-9.]+ TB into .*, which has [0-9.]+ [kMGT]B free: /trajectory [0-9.]+ TB \(time.samples = 1000000000 output times x 1001 members = 1.001e\+12 rows x 8 columns x 8 bytes\)' "$T/big.err"
check "disk: the existing output is untouched" cmp -s "$T/big/out.h5" "$T/keep"
check "disk: nothing else written ($(ls -A "$T/big" | tr '\n' ' '))" [ "$(ls -A "$T/big")" = "out.h5" ]
run "$S/fig2_6_dop853_precise.ini" --set time.samples=1e9 --set 'initial.gamma=range(0, 1, 0.001)' \
    -o "$T/big/out.h5" --dry-run >"$T/bigdry.out" 2>"$T/bigdry.err"
rc=$?
check "disk: --dry-run prints the plan and exits 2 with the same message (rc $rc)" \
    sh -c "[ $rc -eq 2 ] && grep -q '^  /trajectory ' '$T/bigdry.out' && cmp -s '$T/bigdry.err' '$T/big.err'"

# ---- refused: too big for the memory ----
run "$S/fig3_6_convergence.ini" --set time.end=1e4 --set lyapunov.tau=1e-5 --set 'initial.gamma=range(1, 2, 1/63)' \
    --threads 64 -o "$T/big/out.h5" 2>"$T/mem.err"
rc=$?
check "memory: refused with exit 2 (rc $rc)" [ "$rc" -eq 2 ]
check "memory: the message names lyapunov.tau and the members at a time: $(cat "$T/mem.err")" \
    grep -Eq 'the run would hold [0-9.]+ TB in memory, more than the [0-9.]+ [kMGT]B available: Lyapunov history in memory [0-9.]+ TB \(\(time.end - time.start\)/lyapunov.tau = 1e\+09 re-orthonormalisations x 64 members at a time = 6.4e\+10 rows x 5 columns x 8 bytes\)' "$T/mem.err"
check "memory: the existing output is untouched, nothing else written" \
    sh -c "cmp -s '$T/big/out.h5' '$T/keep' && [ \"\$(ls -A '$T/big')\" = out.h5 ]"

# ---- a real small file system: 128 kB ----
mkdir "$T/small"
if mount -t tmpfs -o size=128k tmpfs "$T/small" 2>/dev/null; then
    MNT="$T/small"
    cp "$T/keep" "$T/small/out.h5"
    # 3000 output times: 3 chunks of 1024 rows x 7 columns = 172 kB, more than the 124 kB left
    run "$S/fig2_6_dop853_precise.ini" --set time.samples=3000 -o "$T/small/out.h5" 2>"$T/small.err" >/dev/null
    rc=$?
    check "128 kB tmpfs: 3000 output times refused with exit 2 (rc $rc): $(cat "$T/small.err")" \
        sh -c "[ $rc -eq 2 ] && grep -q 'time.samples = 3000 output times' '$T/small.err'"
    check "128 kB tmpfs: the existing output untouched, nothing else written" \
        sh -c "cmp -s '$T/small/out.h5' '$T/keep' && [ \"\$(ls -A '$T/small')\" = out.h5 ]"
    # 1001 output times: one chunk, 76 kB: fits
    run "$S/fig2_6_dop853_precise.ini" -o "$T/small/out.h5" >"$T/small.out" 2>&1
    rc=$?
    check "128 kB tmpfs: 1001 output times (76 kB) runs (rc $rc)" \
        sh -c "[ $rc -eq 0 ] && grep -Eq '^  wrote .*out.h5, [0-9.]+ kB \\(estimated [0-9.]+ kB\\)' '$T/small.out'"
    umount "$T/small" && MNT=""
else
    echo "SKIP: a 128 kB tmpfs (mount needs root): the refusal above used sizes larger than any disk"
fi

# ---- the estimate before a large run, the size after it, the memory against the peak RSS ----
base=$( (/usr/bin/time -f '%M' "$CL" run "$S/fig2_6_dop853_precise.ini" -o "$T/base.h5" -q) 2>&1 | tail -1)
/usr/bin/time -f 'rss %M' "$CL" run "$S/fig2_6_dop853_precise.ini" --set 'initial.gamma=range(1, 1.7, 0.1)' \
    --set time.samples=100000 --threads 2 -o "$T/m.h5" >"$T/m.out" 2>"$T/m.err"
rc=$?
check "a 100 MB run: exit 0 (rc $rc)" [ "$rc" -eq 0 ]
check "a 100 MB run: the estimate on stderr before it: $(grep 'this run' "$T/m.err")" \
    grep -Eq '^chaoslab: this run writes 51.3 MB to .*m.h5 and a 51.2 MB journal, holds [0-9.]+ MB in memory; [0-9.]+ [kMGT]B free in ' "$T/m.err"
check "a 100 MB run: the wrote line gives the size and the estimate: $(grep wrote "$T/m.out")" \
    grep -Eq '^  wrote .*m.h5, 51.3 MB \(estimated 51.3 MB\), /trajectory 800000 rows' "$T/m.out"
# held: 8 members x 100000 rows x 8 columns x 8 bytes + a member packed for the journal (6.4 MB) = 57.7 MB;
# the peak RSS less that of a small run, within 20 % (HDF5's chunk caches and malloc's arenas vary)
held=$(sed -n 's/.*holds \([0-9.]*\) MB in memory.*/\1/p' "$T/m.err")
rss=$(sed -n 's/^rss //p' "$T/m.err")
if [ "$SAN" = sanitize ]; then
    echo "SKIP: peak RSS against the memory estimate (a sanitizer build's shadow memory and quarantine)"
else
    check "a 100 MB run: peak RSS - baseline = $(((rss - base) * 1024 / 1000000)) MB against $held MB held, within 20 %" \
        awk -v r="$rss" -v b="$base" -v h="$held" 'BEGIN { m = (r - b) * 1024 / 1e6; exit !(m >= 0.8 * h && m <= 1.2 * h) }'
fi
"$CL" run "$S/fig2_6_dop853_precise.ini" -o "$T/q.h5" 2>"$T/q.err" >/dev/null
check "a 76 kB run: no estimate on stderr" [ ! -s "$T/q.err" ]

# ---- progress on a terminal ----
if command -v script >/dev/null 2>&1; then
    prog() { # prog NAME ARGS...: the progress lines of a run under a pseudo-terminal (stdin not read: /dev/null)
        name=$1
        shift
        CHAOSLAB_PROGRESS_EVERY=0 script -qec "$CL run $* -q" /dev/null </dev/null | tr '\r' '\n' |
            grep -a '^chaoslab: ' >"$T/$name.prog"
    }
    re='^chaoslab: t = [0-9.e+]+ of %s s \([0-9.]+%%\), [0-9.e+]+ s/s, elapsed [0-9.]+ s, remaining (~[0-9.]+ s|\?)'
    # CHAOSLAB_PROGRESS_EVERY=0: a report at every sample, crossing, stop or member, whatever the
    # machine's speed or load (by default the first comes after a second, which a short run on an
    # idle machine never reaches and a parallel ctest may or may not).
    prog traj "$S/fig2_6_dop853_precise.ini" --set time.end=6000 --set time.samples=6001 -o "$T/p1.h5"
    check "progress, a trajectory: $(tail -1 "$T/traj.prog")" grep -Eq "$(printf "$re" 6000)" "$T/traj.prog"
    check "progress, a trajectory: a report at each of the 6001 output times ($(grep -c . "$T/traj.prog"))" \
        [ "$(grep -Ec "$(printf "$re" 6000)" "$T/traj.prog")" -eq 6001 ]
    prog sect "$S/fig3_9_section_gamma3_1.ini" --set time.end=2500 -o "$T/p2.h5"
    check "progress, a section (no output times: at the crossings): $(tail -1 "$T/sect.prog")" \
        grep -Eq "$(printf "$re" 2500)" "$T/sect.prog"
    prog lyap "$S/fig3_6_convergence.ini" --set time.end=3000 -o "$T/p3.h5"
    check "progress, Lyapunov exponents (at the re-orthonormalisations): $(tail -1 "$T/lyap.prog")" \
        grep -Eq "$(printf "$re" 3000)" "$T/lyap.prog"
    prog sweep "$S/fig3_10_bifurcation.ini" --threads 2 -o "$T/p4.h5"
    check "progress, a sweep: $(tail -1 "$T/sweep.prog")" \
        grep -Eq '^chaoslab: [0-9]+ of 315 members, [0-9.e+]+ members/s, elapsed [0-9.]+ s, remaining (~[0-9.]+ s|\?)' \
        "$T/sweep.prog"
    # t grows from line to line and the rate is what t and the elapsed time say (set-up excluded: at
    # least; elapsed is printed to 0.1 s, so t / (elapsed + 0.05) bounds it from below)
    check "progress: t grows, rate >= t / elapsed x 0.9" awk '
        { t = $4; r = $9; e = $12; if (n++ && t <= last) bad = 1; last = t;
          if (r < 0.9 * t / (e + 0.05)) bad = 1 }
        END { exit bad || n < 2 }' "$T/traj.prog"
else
    echo "SKIP: progress on a terminal (no script(1)); tests/test_progress.c checks the line itself"
fi

echo "$fails failure(s)"
exit "$fails"
