#!/bin/sh
# test_animate.sh CHAOSLAB SOURCE_DIR - `chaoslab animate`: the GIF exists, is a GIF89a whose frame count (image
# descriptors and graphic control extensions, read by walking the file's blocks) and delay are the ones asked; the
# default output name; the summary; the scene-defined double pendulum; the files that cannot be animated (no
# /trajectory, not drawable, a sweep, an -o that cannot be written, a failing gnuplot) give one message, the exit
# code, and leave no file (neither the GIF nor a temporary one); the frames' colours (the traces in theirs, decoded
# with tests/pixels.py). The geometry and the frames' numbers: test_draw.
. "$(dirname "$0")/lib.sh"
SRC=$(cd "$2" && pwd)
export XDG_CACHE_HOME="$W/cache"

# gif_info FILE: "FRAMES GCES DELAY" (DELAY: of the first graphic control extension, 1/100 s), or "bad: why"
gif_info() {
    python3 - "$1" <<'PY'
import sys
b = open(sys.argv[1], 'rb').read()
def table(flags):
    return 3 * 2 ** ((flags & 7) + 1) if flags & 0x80 else 0
def sub(i):                      # skip data sub-blocks
    while b[i]:
        i += b[i] + 1
    return i + 1
if b[:6] != b'GIF89a':
    print('bad: not GIF89a: %r' % b[:6]); sys.exit()
i, n, g, delay = 13 + table(b[10]), 0, 0, -1
while i < len(b) and b[i] != 0x3B:
    if b[i] == 0x21:
        if b[i + 1] == 0xF9:
            g += 1
            delay = b[i + 4] | b[i + 5] << 8 if delay < 0 else delay
        i = sub(i + 2)
    elif b[i] == 0x2C:
        n += 1
        i = sub(i + 10 + table(b[i + 9]) + 1)
    else:
        print('bad: block 0x%02x at byte %d' % (b[i], i)); sys.exit()
print('%d %d %d' % (n, g, delay) if i < len(b) else 'bad: no trailer')
PY
}
# no_leftovers DIR: nothing chaoslab animate writes for itself is left there
leftovers() { ls "$1" | grep -E '\.tmp\.' | tr '\n' ' '; }

SC=$SRC/data/scenes
"$CL" run "$SC/fig2_6_dop853_precise.ini" --set time.end=10 -o "$W/sp.h5" --quiet > /dev/null 2>&1 || fail "the run"

# ---- the frames asked, the delay of the fps asked, the summary ----
"$CL" animate "$W/sp.h5" -o "$W/a.gif" --frames 37 --fps 20 --trace 0.5 --size 320x240 > "$W/out" 2> "$W/err"
rc=$?
info=$(gif_info "$W/a.gif" 2>&1)
if [ $rc -eq 0 ] && [ ! -s "$W/err" ] && [ "$info" = "37 37 5" ] && grep -q '^  frames    37, t = 0 .. 10 s' "$W/out" &&
    grep -q '^  gif       320x240, 20 fps (delay 5/100 s): 1.85 s of playback' "$W/out" &&
    grep -q "^  wrote     $W/a.gif\$" "$W/out" && [ -z "$(leftovers "$W")" ]; then
    pass "--frames 37 --fps 20: a GIF89a of 37 frames (37 graphic control blocks), delay 5/100 s; $(sed -n 3p "$W/out")"
else
    fail "--frames 37 --fps 20: rc $rc, GIF '$info' (want '37 37 5'), stdout $(cat "$W/out"), stderr $(cat "$W/err"), left: $(leftovers "$W")"
fi
# the default: OUT.gif beside OUT.h5, 200 frames at 25 fps
"$CL" animate "$W/sp.h5" > "$W/out" 2> "$W/err"
rc=$?
info=$(gif_info "$W/sp.gif" 2>&1)
w=$(python3 -c "import sys; b = open(sys.argv[1], 'rb').read(); print(b[6] | b[7] << 8, b[8] | b[9] << 8)" "$W/sp.gif" 2>&1)
if [ $rc -eq 0 ] && [ "$info" = "200 200 4" ] && [ "$w" = "480 480" ] && [ -z "$(leftovers "$W")" ]; then
    pass "default: $W/sp.gif, 200 frames, delay 4/100 s (25 fps), 480x480 ($(wc -c < "$W/sp.gif") bytes)"
else
    fail "default: rc $rc, GIF '$info' (want '200 200 4'), size '$w', stdout $(cat "$W/out"), stderr $(cat "$W/err")"
fi
# a system written in the scene
"$CL" run "$SC/double_pendulum.ini" --set time.end=5 -o "$W/dp.h5" --quiet > /dev/null 2>&1 || fail "double pendulum run"
"$CL" animate "$W/dp.h5" --frames 12 > "$W/out" 2> "$W/err"
rc=$?
info=$(gif_info "$W/dp.gif" 2>&1)
if [ $rc -eq 0 ] && [ "$info" = "12 12 4" ] && head -n 1 "$W/out" | grep -q ': lagrangian: double_pendulum.ini$'; then
    pass "double_pendulum.ini: 12 frames; $(head -n 1 "$W/out")"
else
    fail "double_pendulum.ini: rc $rc, GIF '$info', stdout $(cat "$W/out"), stderr $(cat "$W/err")"
fi

# ---- the colours of the frames (decoded by tests/pixels.py) ----
# The same 20 frames with traces of the last 2 s and without: the pixels where frames 5, 15 and 19 differ are the
# traces', and each must have a trace colour, a bob's colour faded towards white in steps of 1/16 (src/output/
# frames.c, fade() and DRAW_FADE_LEVELS); both bobs keep their own colours (#d62728, #1f77b4) in every frame. (Traces
# were once black: `gif animate optimize` took one colour table from frame 0, which has no trace, and every later
# colour was an index past it.)
"$CL" animate "$W/sp.h5" -o "$W/tr.gif" --frames 20 --trace 2 > /dev/null 2>&1 &&
    "$CL" animate "$W/sp.h5" -o "$W/notr.gif" --frames 20 --trace 0 > /dev/null 2>&1 || fail "animate --trace 2 / 0"
if python3 - "$SRC/tests" "$W/tr.gif" "$W/notr.gif" > "$W/colours" <<'PY'
import math, sys
sys.path.insert(0, sys.argv[1])
from pixels import gif_frames
def fade(c, a):  # as frames.c: c blended with white, lround
    return tuple(math.floor(255 - a * (255 - v) + 0.5) for v in ((c >> 16) & 255, (c >> 8) & 255, c & 255))
bobs = (0xD62728, 0x1F77B4)
trace = {fade(c, l / 16) for c in bobs for l in range(1, 17)}
_, _, ft = gif_frames(sys.argv[2])
_, _, fn = gif_frames(sys.argv[3])
ok = len(ft) == len(fn) == 20
for k in (5, 15, 19):
    d = [p for rt, rn in zip(ft[k], fn[k]) for p, q in zip(rt, rn) if p != q]
    other = [p for p in d if p not in trace]
    own = [sum(p == fade(c, 1) for row in ft[k] for p in row) for c in bobs]
    print(f"frame {k}: {len(d)} trace pixels, {len(other)} not a trace colour {sorted(set(other))[:4]}; "
          f"pixels of the bobs' colours {own}")
    ok = ok and len(d) > 100 and not other and min(own) > 50
sys.exit(0 if ok else 1)
PY
then
    pass "traces in the trace colours: $(tr '\n' ';' < "$W/colours")"
else
    fail "trace colours: $(tr '\n' ';' < "$W/colours")"
fi

# ---- refused: one message on stderr, the exit code, no file ----
# refused LABEL RC MESSAGE ARGS...: chaoslab animate ARGS -o $W/bad/x.gif (unless ARGS give -o)
mkdir -p "$W/bad"
refused() {
    label=$1 want_rc=$2 msg=$3; shift 3
    "$CL" animate "$@" > "$W/out" 2> "$W/err"
    rc=$?
    if [ $rc -eq "$want_rc" ] && grep -qF -- "$msg" "$W/err" && [ "$(wc -l < "$W/err")" -eq 1 ] && [ ! -s "$W/out" ] &&
        [ -z "$(ls "$W/bad")" ] && [ -z "$(leftovers "$W")" ]; then
        pass "$label: exit $rc, $(cat "$W/err")"
    else
        fail "$label: rc $rc (want $want_rc), stderr '$(cat "$W/err")' (want '$msg'), stdout '$(cat "$W/out")', in bad/: $(ls "$W/bad")"
    fi
}
"$CL" run "$SC/fig3_8_section_gamma1_4.ini" --set time.end=100 -o "$W/section.h5" --quiet > /dev/null 2>&1 || fail "section run"
refused "a section run" 2 "$W/section.h5: no /trajectory to draw (the file has: /section; run the scene with output.trajectory = on)" \
    "$W/section.h5" -o "$W/bad/x.gif"
printf 'system = thesis_ivp\n[time]\nend = 1\n' > "$W/ivp.ini"
"$CL" run "$W/ivp.ini" -o "$W/ivp.h5" --quiet > /dev/null 2>&1 || fail "thesis_ivp run"
refused "a system without a drawing" 2 "$W/ivp.h5: system thesis_ivp has no drawing" "$W/ivp.h5" -o "$W/bad/x.gif"
"$CL" run "$SC/fig2_6_dop853_precise.ini" --set time.end=1 --set "initial.gamma=[1, 2]" -o "$W/sweep.h5" --quiet \
    > /dev/null 2>&1 || fail "sweep run"
refused "a sweep" 2 "$W/sweep.h5: a sweep of initial.gamma" "$W/sweep.h5" -o "$W/bad/x.gif"
refused "an -o in a directory that does not exist" 1 "$W/bad/no/x.gif: output directory $W/bad/no does not exist" \
    "$W/sp.h5" -o "$W/bad/no/x.gif"
refused "an -o that is a directory" 1 "$W/bad: output path is a directory" "$W/sp.h5" -o "$W/bad"
refused "a missing file" 1 "$W/none.h5: cannot open" "$W/none.h5" -o "$W/bad/x.gif"
refused "--fps 0" 2 "--fps 0: expected a whole number from 1 to 100" "$W/sp.h5" -o "$W/bad/x.gif" --fps 0
refused "a window outside the run" 2 "the window t = 20 .. 10 is not inside" "$W/sp.h5" -o "$W/bad/x.gif" --from 20
# a gnuplot that fails after writing part of the GIF: exit 1, its message, no GIF and no temporary file left
mkdir -p "$W/fake"
cat > "$W/fake/gnuplot" <<'GP'
#!/bin/sh
o=$(printf '%s' "$2" | sed "s/.*out='\([^']*\)'.*/\1/")
echo partial > "$o"
echo "broken terminal" >&2
exit 3
GP
chmod +x "$W/fake/gnuplot"
OLDPATH=$PATH
PATH="$W/fake:$PATH"
refused "gnuplot fails" 1 "gnuplot failed on $SRC/scripts/gnuplot/animate.gp (status 3): broken terminal; $W/bad/x.gif not written" \
    "$W/sp.h5" -o "$W/bad/x.gif"
PATH=$OLDPATH
"$CL" animate --help | grep -q '^  springs = a-b ' && pass "animate --help explains [draw]" || fail "animate --help"

echo "$fails failure(s)"
[ "$fails" -eq 0 ]
