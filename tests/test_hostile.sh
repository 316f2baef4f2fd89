#!/bin/sh
# test_hostile.sh CHAOSLAB SOURCE_DIR - text from a scene or a result file never runs a command through
# gnuplot or the shell, and `plot` and `animate` never write through a file planted in the output folder:
#  - a unit with backquotes ([units], [draw] unit) is refused at `run` with the file, line and key; UTF-8
#    units (µm, °) are accepted;
#  - a result file received from someone else (a valid result whose stored scene text, scene path and
#    /trajectory units were rewritten with h5py to carry backquotes, $(...) and quotes) is plotted and
#    animated in a scratch folder: no marker file appears, the figures are made or refused with a message;
#  - a scene whose file name holds backquotes, $(...) and a quote, run, plotted and animated: figures, no marker;
#  - [mass.NAME] names: identifiers of at most 63 characters; longer ones are refused, not truncated;
#  - symlinks planted under the temporary names the old code used (NAME.tmp.PID.dat/.gp/.gif/.log for the
#    PIDs from chaoslab's own on) and at a figure's final name, pointing at a precious file: it is unchanged;
#  - a file without the root attribute complete (a killed run's OUT.h5.tmp.PID) is refused by info, dump,
#    plot and animate with "not a finished chaoslab result file"; complete = 0 (OUT.incomplete.h5) is read;
#  - a /trajectory whose time is NaN is refused with the row, not drawn; one of rank 4 is listed by info
#    with its rank and refused by dump (info once wrote its dimensions past a two-element array).
#  - a received file whose stored scene makes the derivation explode (ten nested sin/cos in a mass position):
#    animate refuses it at once under the derivation bounds, naming the expression.
#  - a result named with newlines and gnuplot's !cmd: animate runs nothing (the name once ended a comment line).
. "$(dirname "$0")/lib.sh"
SRC=$(cd "$2" && pwd)
export XDG_CACHE_HOME="$W/cache"
need_h5py
# markers W: the marker files the hostile texts would create, anywhere under W ("" when none)
markers() { find "$1" -name 'PWNED*' | sort | tr '\n' ' '; }

# ---- (a) units with backquotes: refused at run, with the file, line and key ----
scene() { # scene FILE XUNIT DRAWUNIT: a harmonic oscillator drawn as a rod
    cat > "$1" <<EOF
system = ode
[equations]
x = v
v = -a*x
[parameters]
a = 1
[initial]
x = 1
v = 0
[time]
end = 2
samples = 21
[units]
x = $2
[draw]
pivot = 0, 0
bob = x, 0
rods = pivot-bob
unit = $3
EOF
}
mkdir "$W/a"
scene "$W/a/bq.ini" '`touch PWNED_BY_UNIT`m' 'm'
scene "$W/a/bq2.ini" 'm' '`touch PWNED_BY_DRAWUNIT`m'
for s in bq:14:units.x bq2:19:draw.unit; do
    f=${s%%:*}
    r=${s#*:}
    where="${r%%:*}: ${r#*:}"
    (cd "$W/a" && "$CL" run "$f.ini" -o "$f.h5" --quiet > out 2> err)
    rc=$?
    if [ $rc -eq 2 ] && grep -q "^chaoslab: $f.ini:$where: expected a unit of at most 39 characters: letters" "$W/a/err" &&
        [ ! -e "$W/a/$f.h5" ] && [ -z "$(markers "$W/a")" ]; then
        pass "a backquote unit is refused at run: $(cat "$W/a/err")"
    else
        fail "$f.ini: rc $rc (want 2), stderr $(cat "$W/a/err"), markers: $(markers "$W/a")"
    fi
done
scene "$W/a/utf.ini" 'µm' '°'
if (cd "$W/a" && "$CL" run utf.ini -o utf.h5 --quiet > /dev/null 2> err) && [ -s "$W/a/utf.h5" ]; then
    pass "UTF-8 units (µm, °) are accepted"
else
    fail "UTF-8 units refused: $(cat "$W/a/err")"
fi

# ---- (b) a received hostile result file ----
mkdir "$W/b" "$W/b/recv" "$W/b/recv2"
scene "$W/b/ok.ini" m m
(cd "$W/b" && "$CL" run ok.ini -o ok.h5 --quiet > /dev/null 2>&1) || fail "the run of ok.ini"
# hostile.h5: units and [draw] unit with backquotes in the stored scene (refused when re-created);
# path.h5: a valid scene, but the stored scene path and /trajectory's units carry backquotes, $(...), quotes
"$PY" - "$W/b/ok.h5" "$W/b/recv/hostile.h5" "$W/b/recv2/path.h5" <<'PY' || fail "rewriting the result files with h5py"
import shutil, sys, h5py
src, hostile, path = sys.argv[1:4]
for dst in (hostile, path):
    shutil.copy(src, dst)
with h5py.File(hostile, 'r+') as f:
    t = f.attrs['scene_text']
    t = t.decode() if isinstance(t, bytes) else t
    t = t.replace('x = m\n', 'x = `touch PWNED_BY_UNIT`m\n').replace('unit = m\n', 'unit = `touch PWNED_BY_DRAWUNIT`m\n')
    assert 'PWNED_BY_UNIT' in t and 'PWNED_BY_DRAWUNIT' in t
    f.attrs['scene_text'] = t
    f.attrs['scene_path'] = "/x/dp`touch PWNED_BY_PATH`$(touch PWNED_BY_DOLLAR)'.ini"
with h5py.File(path, 'r+') as f:
    f.attrs['scene_path'] = "/x/it's`touch PWNED_BY_PATH`$(touch PWNED_BY_DOLLAR)'x.ini"
    u = [s.decode() if isinstance(s, bytes) else s for s in f['trajectory'].attrs['units']]
    u[1] = "`touch PWNED_BY_COLUNIT`m'$(touch PWNED_BY_COLUNIT2)"
    f['trajectory'].attrs['units'] = u
PY
cd "$W/b/recv" || exit 1
"$CL" plot hostile.h5 -o p1 > out 2> err
rc=$?
"$CL" animate hostile.h5 -o h.gif > aout 2> aerr
arc=$?
if [ -z "$(markers "$W/b")" ] && [ $rc -eq 0 ] && [ -s p1/hostile_timeseries.png ] && [ ! -e p1/hostile_geometry.png ] &&
    grep -q "no geometry figure: .*units.x: expected a unit" err && [ $arc -eq 2 ] && [ ! -e h.gif ] &&
    grep -q "cannot re-create the system from the stored scene: .*units.x: expected a unit" aerr; then
    pass "a received file with backquote units: no marker; plot draws the rest and says why not the geometry; animate refuses: $(cat aerr)"
else
    fail "received hostile.h5: markers '$(markers "$W/b")', plot rc $rc ($(cat err); made $(ls p1 2>/dev/null | tr '\n' ' ')), animate rc $arc ($(cat aerr))"
fi
cd "$W/b/recv2" || exit 1
"$CL" plot path.h5 -o p2 > out 2> err
rc=$?
"$CL" animate path.h5 -o p.gif --frames 5 > aout 2> aerr
arc=$?
if [ -z "$(markers "$W/b/recv2")" ] && [ $rc -eq 0 ] && [ ! -s err ] && [ -s p2/path_geometry.png ] && [ -s p2/path_timeseries.png ] &&
    [ $arc -eq 0 ] && [ -s p.gif ] && grep -q "^chaoslab animate: path.h5: ode: it's\`touch PWNED_BY_PATH\`" aout; then
    pass "a received file with a backquote scene path and column unit: figures and GIF drawn, no marker"
else
    fail "received path.h5: markers '$(markers "$W/b/recv2")', plot rc $rc ($(cat err)), animate rc $arc ($(cat aerr))"
fi
cd "$W" || exit 1

# ---- (c) a scene whose file name holds backquotes, $(...) and a quote ----
mkdir "$W/c"
name="dp\`touch PWNED_BY_FILENAME\`\$(touch PWNED_BY_DOLLAR)'q"
scene "$W/c/$name.ini" m m
cd "$W/c" || exit 1
h5="fn'\`touch PWNED_BY_H5NAME\`\$(touch PWNED_H5)'.h5"
"$CL" run "$name.ini" -o "$h5" --quiet > out 2> err
rc=$?
"$CL" plot "$h5" -o figs > pout 2> perr
prc=$?
"$CL" animate "$h5" -o "a'\`touch PWNED_GIF\`.gif" --frames 5 > aout 2> aerr
arc=$?
stem="fn'\`touch PWNED_BY_H5NAME\`\$(touch PWNED_H5)'"
if [ $rc -eq 0 ] && [ $prc -eq 0 ] && [ $arc -eq 0 ] && [ -s "figs/${stem}_geometry.png" ] &&
    [ -s "figs/${stem}_phase.png" ] && [ -s "a'\`touch PWNED_GIF\`.gif" ] && [ -z "$(markers "$W/c")" ] &&
    [ -z "$(ls figs | grep -v '\.png$')" ] && [ ! -s perr ]; then
    pass "a scene and a result named with backquotes, \$(...) and a quote: run, plot, animate, no marker"
else
    fail "file names: run rc $rc ($(cat err)), plot rc $prc ($(cat perr)), animate rc $arc ($(cat aerr)), markers '$(markers "$W/c")', figs: $(ls figs 2>/dev/null | tr '\n' ' ')"
fi
# a result whose name holds newlines and gnuplot's shell escape (!cmd at the start of a line): animate
# writes the name into the frames file only as a quoted string (once it ended a comment line there)
nl=$(printf 'r\n!touch PWNED_BY_NEWLINE\n.h5')
cp "$h5" "$nl"
"$CL" animate "$nl" -o nl.gif --frames 3 > nout 2> nerr
nrc=$?
if [ $nrc -eq 0 ] && [ -s nl.gif ] && [ -z "$(markers "$W/c")" ]; then
    pass "a result named with newlines and !touch: animate draws it, no marker"
else
    fail "newline name: animate rc $nrc ($(cat nerr)), markers '$(markers "$W/c")'"
fi
cd "$W" || exit 1

# ---- [mass.NAME] names ----
mkdir "$W/m"
mscene() { # mscene FILE NAME: a pendulum of one point mass named NAME
    cat > "$1" <<EOF
system = lagrangian
[lagrangian]
coordinates = q
V = -g*cos(q)
[mass.$2]
m = 1
x = sin(q)
y = -cos(q)
[parameters]
g = 9.81
[initial]
q = 0.5
[time]
end = 1
samples = 11
EOF
}
# inih cuts a section name to 49 characters: "mass." + 43 is the longest NAME that cannot be a cut one
long43=$(printf 'a%.0s' $(seq 1 43))
for nm in 'a"b;' 'a`touch PWNED_MASS`' 'a b' '1a' "${long43}b" "${long43}bbbbbbbbbbbbbbbbbbbbb"; do
    mscene "$W/m/bad.ini" "$nm"
    (cd "$W/m" && "$CL" show bad.ini > out 2> err)
    rc=$?
    if [ $rc -eq 2 ] && grep -q "^chaoslab: bad.ini:6: mass\..*: '.*' cannot name a point mass (expected \[mass.NAME\] with a NAME of letters" "$W/m/err" &&
        [ -z "$(markers "$W/m")" ]; then
        pass "[mass.$(printf '%.20s' "$nm")] refused: $(cut -c1-120 "$W/m/err")"
    else
        fail "[mass.$nm]: rc $rc (want 2), stderr $(cat "$W/m/err")"
    fi
done
mscene "$W/m/ok.ini" "$long43"
if (cd "$W/m" && "$CL" show ok.ini > out 2> err); then
    pass "[mass.NAME] of 43 characters is accepted"
else
    fail "[mass.<43 characters>]: $(cat "$W/m/err")"
fi

# ---- symlinks planted in the output folder under the old temporary names ----
# One Python process plants the links for its own PID and the next 2000, then becomes chaoslab
# (exec keeps the PID): the names the old code would open are all taken by links to precious.
mkdir "$W/s" "$W/s/out"
echo precious > "$W/s/precious.txt"
cp "$W/s/precious.txt" "$W/s/precious.orig"
cp "$W/b/ok.h5" "$W/s/ok.h5"
plant() { # plant NAME... -- COMMAND...: links NAME (PID: ours and the next 2000) to precious.txt, then exec
    "$PY" - "$W/s/precious.txt" "$@" <<'PY'
import os, sys
precious, rest = sys.argv[1], sys.argv[2:]
cut = rest.index('--')
names, cmd = rest[:cut], rest[cut + 1:]
me = os.getpid()
for pid in range(me, me + 2001):
    for n in names:
        os.symlink(precious, n.replace('PID', str(pid)))
os.execv(cmd[0], cmd)
PY
}
O="$W/s/out"
ln -s "$W/s/precious.txt" "$O/ok_phase.png"   # a figure's final name, too
plant "$O/ok_geometry.png.tmp.PID.dat" "$O/ok_geometry.png.tmp.PID.gp" -- "$CL" plot "$W/s/ok.h5" -o "$O" > "$W/s/out.txt" 2> "$W/s/err"
rc=$?
if cmp -s "$W/s/precious.txt" "$W/s/precious.orig" && [ $rc -eq 0 ] && [ -s "$O/ok_geometry.png" ] &&
    [ -f "$O/ok_phase.png" ] && [ ! -L "$O/ok_phase.png" ]; then
    pass "plot: 4002 planted temporary-name links and a link at a figure's name: precious.txt unchanged, the figures made"
else
    fail "plot with planted links: rc $rc ($(cat "$W/s/err")), precious.txt now: $(head -c 80 "$W/s/precious.txt" | tr -cd '[:print:]')"
fi
cp "$W/s/precious.orig" "$W/s/precious.txt"
plant "$O/a.gif.tmp.PID.gif" "$O/a.gif.tmp.PID.dat" "$O/a.gif.tmp.PID.gp" "$O/a.gif.tmp.PID.log" -- \
    "$CL" animate "$W/s/ok.h5" -o "$O/a.gif" --frames 5 > "$W/s/out.txt" 2> "$W/s/err"
rc=$?
if cmp -s "$W/s/precious.txt" "$W/s/precious.orig" && [ $rc -eq 0 ] && [ -s "$O/a.gif" ]; then
    pass "animate: 8004 planted temporary-name links: precious.txt unchanged, the GIF made"
else
    fail "animate with planted links: rc $rc ($(cat "$W/s/err")), precious.txt now: $(head -c 80 "$W/s/precious.txt" | tr -cd '[:print:]')"
fi

# ---- a file without the root attribute complete ----
mkdir "$W/k"
"$PY" - "$W/b/ok.h5" "$W/k/run.h5.tmp.4242" "$W/k/ok.incomplete.h5" <<'PY' || fail "h5py: the unfinished files"
import shutil, sys, h5py
src, killed, inc = sys.argv[1:4]
shutil.copy(src, killed)
shutil.copy(src, inc)
with h5py.File(killed, 'r+') as f:
    del f.attrs['complete']
with h5py.File(inc, 'r+') as f:
    f.attrs['complete'] = 0
shutil.copy(src, killed + '.yes')
with h5py.File(killed + '.yes', 'r+') as f:
    f.attrs['complete'] = 'yes'
PY
for cmd in "info" "info --attr system" "dump /trajectory" "plot -o $W/k/p" "animate -o $W/k/k.gif"; do
    set -- $cmd
    c=$1
    shift
    "$CL" "$c" "$W/k/run.h5.tmp.4242" "$@" > "$W/k/out" 2> "$W/k/err"
    rc=$?
    if [ $rc -eq 1 ] && [ ! -s "$W/k/out" ] &&
        grep -q "^chaoslab: $W/k/run.h5.tmp.4242: not a finished chaoslab result file (no 'complete' attribute)" "$W/k/err" &&
        [ -z "$(ls "$W/k/p" 2>/dev/null)" ] && [ ! -e "$W/k/k.gif" ]; then
        pass "$c on a file without 'complete': rc 1, $(cut -c1-110 "$W/k/err")"
    else
        fail "$cmd on a file without 'complete': rc $rc (want 1), stdout $(head -c 200 "$W/k/out"), stderr $(cat "$W/k/err")"
    fi
done
"$CL" info "$W/k/run.h5.tmp.4242.yes" > "$W/k/out" 2> "$W/k/err"
rc=$?
if [ $rc -eq 1 ] && [ ! -s "$W/k/out" ] && grep -q "^chaoslab: $W/k/run.h5.tmp.4242.yes: not a chaoslab result file (its attribute 'complete' is 'yes', expected 1" "$W/k/err"; then
    pass "info on complete = 'yes': rc 1, $(cut -c1-120 "$W/k/err")"
else
    fail "info on complete = 'yes': rc $rc, stderr $(cat "$W/k/err")"
fi
if "$CL" info "$W/k/ok.incomplete.h5" --attr complete > "$W/k/out" 2> "$W/k/err" && [ "$(cat "$W/k/out")" = 0 ]; then
    pass "info reads a file marked complete = 0 (OUT.incomplete.h5)"
else
    fail "info on complete = 0: $(cat "$W/k/out" "$W/k/err")"
fi

# ---- a damaged /trajectory: a time that is not finite ----
"$PY" -c 'import h5py, shutil, sys; shutil.copy(sys.argv[1], sys.argv[2]); f = h5py.File(sys.argv[2], "r+"); f["trajectory"][3, 0] = float("nan"); f.close()' \
    "$W/b/ok.h5" "$W/k/nan.h5" || fail "h5py: nan.h5"
"$CL" animate "$W/k/nan.h5" -o "$W/k/nan.gif" > "$W/k/out" 2> "$W/k/err"
rc=$?
if [ $rc -eq 1 ] && [ ! -e "$W/k/nan.gif" ] &&
    grep -q "^chaoslab: $W/k/nan.h5: /trajectory: the time of row 4 (nan) is not finite or decreases" "$W/k/err"; then
    pass "a /trajectory time that is NaN: animate says so, rc 1"
else
    fail "nan.h5: rc $rc (want 1), stderr $(cat "$W/k/err")"
fi

# ---- a dataset of rank 4 in a finished file: info lists it, dump refuses it, neither writes past its array ----
"$PY" -c 'import h5py, shutil, sys; shutil.copy(sys.argv[1], sys.argv[2]); f = h5py.File(sys.argv[2], "r+"); d = f["trajectory"][...]
del f["trajectory"]; f.create_dataset("trajectory", data=d.reshape((1, 1) + d.shape)); f.close()' \
    "$W/b/ok.h5" "$W/k/rank4.h5" || fail "h5py: rank4.h5"
"$CL" info "$W/k/rank4.h5" > "$W/k/out" 2> "$W/k/err"
rc=$?
if [ $rc -eq 0 ] && grep -q "/trajectory  rank 4 (not a chaoslab table)" "$W/k/out"; then
    pass "info on a rank-4 dataset names its rank, rc 0"
else
    fail "info rank4.h5: rc $rc (want 0), $(cat "$W/k/out" "$W/k/err" | head -5)"
fi
"$CL" dump "$W/k/rank4.h5" /trajectory > "$W/k/out" 2> "$W/k/err"
rc=$?
if [ $rc -eq 2 ] && grep -q "/trajectory is not a table (rank 4)" "$W/k/err"; then
    pass "dump of a rank-4 dataset refused, rc 2"
else
    fail "dump rank4.h5: rc $rc (want 2), $(cat "$W/k/err")"
fi

# ---- a received file whose stored scene's derivation explodes: animate refuses it in moments ----
mkdir -p "$W/d"
if "$CL" run "$SRC/data/scenes/double_pendulum.ini" -o "$W/d/dp.h5" --set time.end=2 > /dev/null 2>&1 &&
    "$PY" -c 'import h5py, sys; f = h5py.File(sys.argv[1], "r+"); s = f.attrs["scene_text"]
s = s.decode() if isinstance(s, bytes) else s; old = "x = l1*sin(theta1) + l2*sin(theta2)"; assert old in s
f.attrs["scene_text"] = s.replace(old, "x = l1*sin(theta1) + " + "sin(cos(" * 5 + "theta1*theta2" + ")+theta2)*theta2" * 5); f.close()' \
        "$W/d/dp.h5"; then
    timeout 60 "$CL" animate "$W/d/dp.h5" -o "$W/d/dp.gif" > "$W/d/out" 2> "$W/d/err"
    rc=$?
    if [ $rc -eq 2 ] && [ ! -e "$W/d/dp.gif" ] && grep -q "mass.bob2.x: the derivation of .* grows beyond" "$W/d/err"; then
        pass "a stored scene whose derivation explodes: animate refuses it, naming mass.bob2.x, rc 2"
    else
        fail "exploding stored scene: rc $rc (want 2; 124 = still deriving after 60 s), $(cat "$W/d/err")"
    fi
else
    fail "could not make the exploding result file"
fi

echo "$fails failure(s)"
[ "$fails" -eq 0 ]
