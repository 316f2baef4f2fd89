#!/bin/sh
# test_outputs.sh CHAOSLAB OUTPUTS_HELPER - what `run` writes beside its target, and what it refuses:
# a target that is not a regular file (a device, a FIFO, a link to one) is refused before any
# work and stays as it was; the temporary file and the journal never follow a symbolic link
# planted at their names; a killed run's temporary file is removed by the next run (one of a
# running process is left); a journal record edited to pass its checksum, a journal of another
# build or with a cut header is refused with its reason; file system errors name their cause;
# a sweep stopped by a full disk says that --resume continues it.
. "$(dirname "$0")/lib.sh"
HELPER=$(cd "$(dirname "$2")" && pwd)/$(basename "$2")
skip() { echo "SKIP: $*"; }
cd "$W" || exit 1
ROOT=0
[ "$(id -u)" = 0 ] && ROOT=1

cat > one.ini <<'EOF2'
[initial]
theta = 1
[time]
end = 20
EOF2
# 17 members of a Lyapunov sweep, about 0.25 s each on one thread (as in test_resume.sh)
cat > sw.ini <<'EOF2'
[initial]
gamma = range(1.0, 3.0, 0.125)
theta = pi
[time]
end = 2000
[lyapunov]
exponents = 2
EOF2

# 200001 samples (11 MB) over a few seconds
cat > long.ini <<'EOF2'
[initial]
theta = 1
[time]
end = 20000
samples = 200001
EOF2

# ---- a target that exists and is not a regular file ----
kind() { stat -c '%F %t %T' "$1" 2>/dev/null; }
mkfifo ff
ln -s ff lnk_ff
targets="ff lnk_ff"
if [ $ROOT = 1 ]; then
    mknod nulldev c 1 3
    ln -s nulldev lnk_dev
    targets="nulldev lnk_dev $targets"
else
    skip "-o onto a character device: mknod needs root"
fi
for t in $targets; do
    before=$(kind "$t")
    "$CL" run one.ini -o "$t" --quiet > out.txt 2> err.txt < /dev/null
    rc=$?
    if [ $rc -ne 0 ] && [ "$(kind "$t")" = "$before" ] &&
        grep -q "$t: exists and is not a regular file (.*); chaoslab replaces only regular files" err.txt &&
        [ -z "$(ls | grep '\.tmp\.')" ]; then
        pass "-o $t: refused (exit $rc), still '$before': $(cat err.txt)"
    else
        fail "-o $t: rc $rc, now '$(kind "$t")' (was '$before'), $(ls), $(cat err.txt)"
    fi
done

# ---- an empty output name: refused at once ----
"$CL" run one.ini -o '' --quiet > out.txt 2> err.txt
rc=$?
if [ $rc -ne 0 ] && grep -q 'the output file name is empty' err.txt && [ -z "$(ls -a | grep '\.tmp\.')" ]; then
    pass "-o '': refused (exit $rc): $(cat err.txt)"
else
    fail "-o '': rc $rc, $(cat err.txt)"
fi

# ---- a name too long for the file system: its reason ----
long=$(printf '%0250d' 0).h5
"$CL" run one.ini -o "$long" --quiet > out.txt 2> err.txt
rc=$?
if [ $rc -ne 0 ] && grep -q 'File name too long' err.txt && [ -z "$(ls | grep '\.tmp\.')" ]; then
    pass "a 253-character file name: refused with the reason (File name too long)"
else
    fail "a 253-character file name: rc $rc, $(cat err.txt)"
fi

# ---- links planted at the temporary names and at the journal's ----
echo precious > precious.txt
cp precious.txt precious.orig
mkdir shared
python3 -c "
import os
p = os.getpid()
for q in range(p + 1, p + 2001):
    os.symlink(os.path.abspath('precious.txt'), 'shared/out.h5.tmp.%d' % q)
"
"$CL" run one.ini -o shared/out.h5 --quiet > out.txt 2> err.txt
rc=$?
if [ $rc -eq 0 ] && cmp -s precious.txt precious.orig && [ -f shared/out.h5 ] && [ ! -L shared/out.h5 ] &&
    [ "$(ls shared | grep -c '\.tmp\.')" = 2000 ]; then
    pass "2000 links at out.h5.tmp.PID: the run wrote its own file (exit 0), the linked file unchanged, the links left"
else
    fail "links at the temporary names: rc $rc, precious: $(head -c 40 precious.txt | tr -cd '[:print:]'), $(cat err.txt)"
fi
ln -s "$W/precious.txt" shared/sw.resume
"$CL" run sw.ini -o shared/sw.h5 --quiet --set time.end=50 > out.txt 2> err.txt
rc=$?
if [ $rc -eq 0 ] && cmp -s precious.txt precious.orig && [ -f shared/sw.h5 ] && [ ! -e shared/sw.resume ]; then
    pass "a link at the journal's name: replaced by the sweep's own journal (exit 0), the linked file unchanged"
else
    fail "a link at the journal's name: rc $rc, precious: $(head -c 40 precious.txt | tr -cd '[:print:]'), $(cat err.txt)"
fi
ln -s "$W/precious.txt" shared/sw.resume
"$CL" run sw.ini -o shared/sw.h5 --quiet --set time.end=50 --resume > out.txt 2> err.txt
rc=$?
if [ $rc -ne 0 ] && cmp -s precious.txt precious.orig && grep -q 'sw.resume: a symbolic link' err.txt; then
    pass "--resume from a link at the journal's name: refused (exit $rc), the linked file unchanged: $(cat err.txt)"
else
    fail "--resume from a link: rc $rc, precious: $(head -c 40 precious.txt | tr -cd '[:print:]'), $(cat err.txt)"
fi
rm -f shared/sw.resume
# the HDF5 file itself is created exclusively: a link at its name is refused, never followed
ln -s "$W/precious.txt" shared/x.h5
"$HELPER" create shared/x.h5 > out.txt
rc=$?
if [ $rc -ne 0 ] && cmp -s precious.txt precious.orig && grep -q '^refused (errno EEXIST)' out.txt; then
    pass "cl_h5_create on a link: $(cat out.txt); the linked file unchanged"
else
    fail "cl_h5_create on a link: rc $rc, $(cat out.txt), precious: $(head -c 40 precious.txt | tr -cd '[:print:]')"
fi
rm -f shared/x.h5

# ---- a killed run's temporary file ----
"$CL" run sw.ini -o k.h5 --threads 1 --quiet > /dev/null 2>&1 &
pid=$!
wait_for "k.h5.tmp.$pid.*"
kill -9 $pid
wait $pid 2>/dev/null
left=$(ls | grep "^k\.h5\.tmp\.$pid\.[0-9a-f]\{12\}\$")
# a file of this (running) shell under the same pattern, which must be left alone
touch "k.h5.tmp.$$.0123456789ab"
"$CL" run one.ini -o k.h5 --quiet > out.txt 2> err.txt
rc=$?
if [ -n "$left" ] && [ $rc -eq 0 ] && [ ! -e "$left" ] &&
    grep -q "removed $left, the unfinished file of a run (process $pid) that is gone ([0-9.]* MB freed)" err.txt &&
    [ -e "k.h5.tmp.$$.0123456789ab" ] && grep -q "k.h5.tmp.$$.0123456789ab (.*) is being written by process $$, still running; left alone" err.txt; then
    pass "SIGKILLed run's $left removed by the next run, a running process's file left: $(cat err.txt | tr '\n' ' ')"
else
    fail "killed run's temporary file: left '$left', rc $rc, files $(ls | grep tmp | tr '\n' ' '), $(cat err.txt)"
fi
rm -f k.h5.tmp.* k.resume k.incomplete.h5

# ---- journal records edited to pass their checksum; other builds; damaged headers ----
"$CL" run sw.ini -o j.h5 --threads 1 --quiet 2> /dev/null &
pid=$!
wait_size j.resume 4000 # a finished member (several kB) in the journal, at most 60 s
kill -9 $pid
wait $pid 2>/dev/null
rm -f j.h5.tmp.*
cp j.resume journal.orig
# record 0 (after the header, which ends with the line "members N"): its length, the packed member, its hash
python3 - <<'EOF2' || fail "cannot take record 0 out of the journal"
b = open('journal.orig', 'rb').read()
pos = b.index(b'\nmembers ') + 1
pos = b.index(b'\n', pos) + 1
n = int.from_bytes(b[pos:pos + 8], 'little')
open('rec.bin', 'wb').write(b[pos + 8:pos + 8 + n])
open('rec.pos', 'w').write('%d %d' % (pos, n))
EOF2
"$HELPER" edit rec.bin rec2.bin > edit.txt 2> head.txt || fail "outputs_helper edit: $(cat edit.txt head.txt)"
# a record holds its member's rows and a header of what is used (the struct is about 4 kB, mostly empty)
hb=$(sed -n 's/^header \([0-9]*\) bytes$/\1/p' head.txt)
if [ -n "$hb" ] && [ "$hb" -lt 1024 ]; then
    pass "a journal record's header packs into $hb bytes"
else
    fail "a journal record's header: '$hb' bytes (want under 1024): $(cat head.txt)"
fi
python3 - <<'EOF2' || fail "cannot put the edited record back"
b = bytearray(open('journal.orig', 'rb').read())
pos, n = map(int, open('rec.pos').read().split())
r = open('rec2.bin', 'rb').read()
assert len(r) == n, (len(r), n)
h = 1469598103934665603
for x in r:
    h = ((h ^ x) * 1099511628211) & (2**64 - 1)
b[pos + 8:pos + 8 + n] = r
b[pos + 8 + n:pos + 16 + n] = h.to_bytes(8, 'little')
open('j.resume', 'wb').write(b)
EOF2
"$CL" run sw.ini -o j.h5 --threads 1 --resume > out.txt 2> err.txt
rc=$?
planned=$(sed -n 's/^table [0-9.]*: [0-9]* x \([0-9]*\) -> .*/\1/p' edit.txt)
if [ $rc -ne 0 ] && [ ! -e j.h5 ] && [ -n "$planned" ] &&
    grep -q "journal j.resume: record 0 does not match the scene's plan (table /lyapunov has 1 columns, the plan $planned)" err.txt; then
    pass "a record reshaped with its checksum recomputed ($(cat edit.txt)): --resume refused (exit $rc), no j.h5: $(cat err.txt)"
else
    fail "an edited record: rc $rc, files $(ls j*), $(cat err.txt)"
fi
# another build's journal: its version line changed
sed '2s/^version .*/version 0.0.1 (git 0000000) build 00/' journal.orig > j.resume
"$CL" run sw.ini -o j.h5 --threads 1 --resume > out.txt 2> err.txt
rc=$?
if [ $rc -ne 0 ] && [ ! -e j.h5 ] && grep -q "journal j.resume: written by chaoslab 0.0.1 (git 0000000) build 00, this is chaoslab .*run without --resume to start over" err.txt; then
    pass "a journal of another build: refused (exit $rc): $(cat err.txt)"
else
    fail "a journal of another build: rc $rc, $(cat err.txt)"
fi
# a header cut short
head -c 30 journal.orig > j.resume
"$CL" run sw.ini -o j.h5 --threads 1 --resume > out.txt 2> err.txt
rc=$?
if [ $rc -ne 0 ] && [ ! -e j.h5 ] && grep -q "journal j.resume is damaged: its header is cut short" err.txt &&
    ! grep -q 'belongs to another' err.txt; then
    pass "a journal with its header cut short: reported as damaged (exit $rc)"
else
    fail "a header cut short: rc $rc, $(cat err.txt)"
fi
# --resume without a journal: says so, and computes everything
rm -f j.resume j.h5
"$CL" run sw.ini -o j.h5 --resume --set time.end=50 > out.txt 2> err.txt
rc=$?
if [ $rc -eq 0 ] && [ -f j.h5 ] && grep -q "no journal j.resume; starting from the beginning" err.txt; then
    pass "--resume without a journal: '$(cat err.txt)', every member computed"
else
    fail "--resume without a journal: rc $rc, $(cat err.txt)"
fi

# ---- a full disk: a small tmpfs of our own (a private mount namespace) ----
if [ $ROOT = 1 ] && command -v unshare > /dev/null && unshare -m true 2> /dev/null; then
    mkdir full
    cp sw.ini full/
    unshare -m sh -c '
        mount -t tmpfs -o size=16m tmpfs full || exit 3
        cp sw.ini full/
        cd full
        "$1" run sw.ini -o f.h5 --threads 1 --quiet > out1.txt 2> err1.txt &
        pid=$!
        n=0
        while [ "$(if [ -f f.resume ]; then wc -c < f.resume; else echo 0; fi)" -lt 4000 ] && kill -0 $pid 2> /dev/null &&
            [ $n -lt 600 ]; do
            sleep 0.1
            n=$((n + 1))
        done
        dd if=/dev/zero of=fill bs=64k 2> /dev/null
        wait $pid
        rc=$?
        rm -f fill
        echo $rc > rc1
        "$1" run sw.ini -o f.h5 --threads 1 --resume > out2.txt 2> err2.txt
        echo $? > rc2
        cp out1.txt err1.txt rc1 out2.txt err2.txt rc2 ../ 2> /dev/null
        [ -f f.h5 ] && echo yes > ../made
        rm -f f.h5
        # a single run (no journal) writing its trajectory when the disk fills
        "$1" run ../long.ini -o t.h5 --quiet > /dev/null 2> ../err3.txt &
        pid=$!
        n=0
        while [ -z "$(ls t.h5.tmp.* 2> /dev/null)" ] && kill -0 $pid 2> /dev/null && [ $n -lt 600 ]; do
            sleep 0.05
            n=$((n + 1))
        done
        dd if=/dev/zero of=fill bs=64k 2> /dev/null
        wait $pid
        echo $? > ../rc3
        rm -f fill
        ls > ../left3.txt
    ' sh "$CL"
    if [ "$(cat rc1 2>/dev/null)" != 0 ] && grep -q 'No space left on device' err1.txt &&
        grep -q 'the journal f.resume keeps the [0-9]* finished members: .chaoslab run --resume. continues from them' err1.txt &&
        [ "$(cat rc2 2>/dev/null)" = 0 ] && [ -f made ] && grep -q '^  resumed   [1-9]' out2.txt; then
        pass "a full disk mid-sweep: '$(cat err1.txt)'; --resume then finished it ($(sed -n 's/^  resumed   //p' out2.txt))"
    else
        fail "a full disk: rc $(cat rc1 2>/dev/null) '$(cat err1.txt 2>/dev/null)', resume rc $(cat rc2 2>/dev/null) $(cat err2.txt 2>/dev/null)"
    fi
    if [ "$(cat rc3 2>/dev/null)" = 1 ] && grep -q 't.h5: .* failed: No space left on device' err3.txt &&
        ! grep -q 't.h5' left3.txt; then
        pass "a full disk mid-run: '$(cat err3.txt)', no temporary file left"
    else
        fail "a full disk mid-run: rc $(cat rc3 2>/dev/null), '$(cat err3.txt 2>/dev/null)', left $(cat left3.txt 2>/dev/null)"
    fi
else
    skip "a full disk: mounting a small tmpfs in a private namespace needs root (unshare -m)"
fi

echo "$fails failure(s)"
[ "$fails" -eq 0 ]
