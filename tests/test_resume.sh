#!/bin/sh
# test_resume.sh CHAOSLAB - a sweep killed part-way keeps its finished members: SIGTERM (what a
# batch system sends at the end of a slot) and SIGINT leave OUT.incomplete.h5 and the journal
# OUT.resume; `run --resume` computes only the missing members and writes datasets equal, byte for
# byte, to an uninterrupted run's, then removes the journal and the partial file. A journal is
# never continued by another scene or configuration; a journal cut short (a kill mid-write) is
# read up to its last whole member.
. "$(dirname "$0")/lib.sh"
cd "$W" || exit 1

# 17 members of a Lyapunov sweep, about 0.25 s each (2000 s of the spring pendulum, two exponents) on one thread
cat > sw.ini <<'EOF'
[initial]
gamma = range(1.0, 3.0, 0.125)
theta = pi
[time]
end = 2000
[lyapunov]
exponents = 2
EOF
"$CL" run sw.ini -o full.h5 --threads 1 --quiet || fail "the uninterrupted sweep failed"
DSETS=$("$CL" info full.h5 | sed -n 's|^  \(/[a-z_]*\) .*|\1|p')
for d in $DSETS; do
    "$CL" dump full.h5 "$d" > "full$(echo "$d" | tr / _).txt"
done
[ "$(echo $DSETS)" = "/lyapunov /lyapunov_history" ] || fail "the sweep writes $DSETS (want /lyapunov /lyapunov_history)"

# wait_member JOURNAL: until the journal holds a finished member (a member packs to several kB; the header
# is ~100 bytes), at most 60 s: slow builds (the sanitizers) then still kill the sweep part-way
wait_member() { wait_size "$1" 4000; }

# same_as_full FILE: every dataset of FILE dumps to the same text (17 digits) as full.h5's
same_as_full() {
    for d in $DSETS; do
        "$CL" dump "$1" "$d" > got.txt 2>&1 && cmp -s got.txt "full$(echo "$d" | tr / _).txt" || return 1
    done
}

for sig in TERM INT; do
    rm -f part*.h5 part.resume
    "$CL" run sw.ini -o part.h5 --threads 1 --quiet > stdout.txt 2> stderr.txt &
    pid=$!
    wait_member part.resume
    kill -$sig $pid
    wait $pid
    rc=$?
    if [ $rc -eq 0 ]; then
        fail "SIG$sig: the sweep finished before the signal (members too fast for this test?)"
        continue
    fi
    if [ $rc -eq 1 ] && [ -f part.incomplete.h5 ] && [ -f part.resume ] && [ ! -e part.h5 ] &&
        grep -q -- '--resume. continues from the [0-9]* finished members' stderr.txt; then
        pass "SIG$sig: exit 1, part.incomplete.h5 and part.resume kept: $(grep -o 'continues from the [0-9]* finished members' stderr.txt)"
    else
        fail "SIG$sig: rc $rc, files: $(ls), stderr: $(cat stderr.txt)"
    fi
    done_before=$(grep -o 'from the [0-9]*' stderr.txt | grep -o '[0-9]*')
    "$CL" run sw.ini -o part.h5 --threads 2 --resume > stdout.txt 2> stderr.txt
    rc=$?
    resumed=$(sed -n 's/^  resumed   \([0-9]*\) of.*/\1/p' stdout.txt)
    if [ $rc -eq 0 ] && same_as_full part.h5 && [ ! -e part.resume ] && [ ! -e part.incomplete.h5 ] &&
        [ "${resumed:-0}" = "${done_before:-x}" ]; then
        pass "SIG$sig: --resume took $resumed members from the journal, computed the rest; its datasets equal the uninterrupted run's; journal and partial file removed"
    else
        fail "SIG$sig: --resume: rc $rc, resumed '$resumed' (journal had '$done_before'), files: $(ls), $(cat stderr.txt)"
    fi
done

# A journal cut short, or with a damaged last member: it ends at the last whole, intact member.
rm -f part*.h5 part.resume
"$CL" run sw.ini -o part.h5 --threads 1 --quiet 2> stderr.txt &
pid=$!
wait_member part.resume
kill -TERM $pid
wait $pid
cp part.resume journal.orig
cp part.incomplete.h5 incomplete.orig
size=$(wc -c < journal.orig)
for damage in cut flip; do
    cp journal.orig part.resume
    cp incomplete.orig part.incomplete.h5
    rm -f part.h5
    if [ $damage = cut ]; then
        head -c $((size - 100)) journal.orig > part.resume
    else # one byte of the last member's last row changed (the last double before its 8-byte hash)
        printf 'X' | dd of=part.resume bs=1 seek=$((size - 11)) conv=notrunc 2>/dev/null
    fi
    "$CL" run sw.ini -o part.h5 --threads 1 --resume > stdout.txt 2> stderr.txt
    rc=$?
    if [ $rc -eq 0 ] && same_as_full part.h5; then
        pass "a journal $damage: resumed from $(sed -n 's/^  resumed   \([0-9]*\) of.*/\1/p' stdout.txt) intact members, the file equals the uninterrupted run's"
    else
        fail "a journal $damage: rc $rc, $(cat stderr.txt)"
    fi
done

# Another configuration never continues the journal.
rm -f part*.h5 part.resume
"$CL" run sw.ini -o part.h5 --threads 1 --quiet 2> /dev/null &
pid=$!
wait_member part.resume || fail "another configuration: no member journaled within the guard time"
kill -TERM $pid
wait $pid
"$CL" run sw.ini -o part.h5 --resume --set time.end=900 > stdout.txt 2> stderr.txt
rc=$?
if [ $rc -eq 2 ] && grep -q 'belongs to another scene, configuration or sweep' stderr.txt && [ -f part.resume ] &&
    [ ! -e part.h5 ]; then
    pass "--resume with another configuration: exit 2, the journal untouched: $(cat stderr.txt)"
else
    fail "--resume with another configuration: rc $rc, $(cat stderr.txt)"
fi

# --resume without a journal computes everything; a finished sweep leaves no journal.
rm -f part*.h5 part.resume
"$CL" run sw.ini -o part.h5 --threads 2 --resume > stdout.txt 2>&1
if [ $? -eq 0 ] && same_as_full part.h5 && [ ! -e part.resume ] && ! grep -q '^  resumed' stdout.txt; then
    pass "--resume without a journal: every member computed, no journal left"
else
    fail "--resume without a journal: $(cat stdout.txt)"
fi

echo "$fails failure(s)"
[ "$fails" -eq 0 ]
