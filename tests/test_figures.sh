#!/bin/sh
# test_figures.sh CHAOSLAB TESTS_DIR - what the figures say, read from their text: every gnuplot script of
# scripts/gnuplot run by `chaoslab plot` with its terminal switched to svg (CHAOSLAB_DATA: a copy of the
# scripts whose `set terminal pngcairo` is `set terminal svg`), so that each figure's words are in the file.
#  - incomplete input: a sweep with failed members (sweep.on_failure = record) makes every sweep figure, each
#    naming "3 of the 6 members failed"; a file whose run stopped (complete = 0, OUT.incomplete.h5: a sweep
#    stopped at a failing member, a single run stopped at a singularity) makes every figure that fits it with
#    the line "INCOMPLETE FILE", and those that cannot be drawn from it (sensitivity without a second member,
#    a section or bifurcation diagram without a point) are refused with a message naming the file;
#  - a unit "1" is no unit: no axis label "NAME (1)", no value "= 2.5 1" (a system written in a scene has
#    units 1);
#  - the thesis's T = 100 s and "the thesis's method" appear only in figures of the thesis's system
#    (spring_pendulum), not in those of a system written in a scene;
#  - the chaos map's title fits the canvas (its PNG's pixels: nothing but white at both edges of the title
#    band) with keys whose names are long;
#  - the run summary of a sweep says its counters are totals ("over all N members") and calls the file's
#    failed_steps "failed steps".
. "$(dirname "$0")/lib.sh"
SRC=$(cd "$2" && pwd)
export XDG_CACHE_HOME="$W/cache"
mkdir -p "$W/data/scripts"
cp "$SRC"/../scripts/gnuplot/*.gp "$W/data/scripts/"
sed -i 's/^set terminal pngcairo /set terminal svg /' "$W/data/scripts/"*.gp
cd "$W" || exit 1

# words FIGURE...: the text of each <text> element of the SVG figures, one line each
words() {
    python3 - "$@" <<'PY'
import html, re, sys
for f in sys.argv[1:]:
    for t in re.findall(r"<text\b.*?</text>", open(f, encoding="utf-8").read(), re.S):
        print(html.unescape(re.sub(r"<[^>]+>", "", t)).strip())
PY
}
# svgplot FILE DIR: chaoslab plot FILE -o DIR with the svg scripts; the figures' paths in DIR.list
svgplot() {
    rm -rf "$2"
    CHAOSLAB_DATA=$W/data "$CL" plot "$1" -o "$2" > "$2.list" 2> "$2.err"
}
# has LABEL TEXT FIGURE...: each FIGURE's words contain TEXT
has() {
    label=$1 text=$2; shift 2
    miss=""
    for f in "$@"; do words "$f" | grep -F -- "$text" > /dev/null || miss="$miss $(basename "$f")"; done
    if [ -z "$miss" ] && [ $# -gt 0 ]; then pass "$label: '$text' in each of $#"; else fail "$label: '$text' not in:${miss:- (no figure)}"; fi
}

# ---- a sweep with failed members: x'' = -x - 0.1 x^3 beside w' = sqrt(c - s), s = t, which is not finite past
# t = c: the members c = 0.5, 6, 1 fail before t = 8, the others finish ----
cat > f.ini <<'INI'
system = ode
[equations]
x = v
v = -x - 0.1*x^3
s = 1
w = sqrt(c - s)
[parameters]
c = [20, 0.5, 30, 6, 40, 1]
[invariant]
energy = 0.5*v^2 + 0.5*x^2 + 0.025*x^4
[initial]
x = 1
v = 0
s = 0
w = 0
[time]
end = 8
samples = 41
[section]
surface = x = 0
[bifurcation]
surface = v = 0
record = x
[lyapunov]
exponents = 2
tau = 0.5
[chaos]
indicators = megno, sali
tau = 0.5
[sensitivity]
threshold = 0.1
[output]
trajectory = on
[sweep]
on_failure = record
INI
"$CL" run f.ini -o f.h5 > f.log 2>&1 || fail "the sweep with failed members: $(tail -3 f.log)"
svgplot f.h5 pf
rc=$?
n=$(grep -c . pf.list)
if [ $rc -eq 0 ] && [ ! -s pf.err ] && [ "$n" -eq 8 ]; then
    pass "a sweep with 3 of 6 members failed: $n figures, exit 0, stderr empty"
else
    fail "a sweep with failed members: rc $rc, $n figures ($(tr '\n' ' ' < pf.list)), stderr $(cat pf.err)"
fi
has "every figure of a sweep with failed members" "3 of the 6 members failed (sweep.on_failure = record)" $(cat pf.list)
# the figures whose x axis is the swept key draw the failed members as grey lines, and their key says so
has "the figures over the swept key" "failed member (3 of 6): no value" pf/f_lyapunov.png pf/f_spectrum.png
# the summary of that sweep: totals said to be totals, the file's name for failed steps
if grep -Eq '^  counters  over all 6 members: [0-9]+ steps, [0-9]+ attempts, [0-9]+ failed steps, ' f.log &&
    grep -Eq '^  crossings [0-9]+ found over all 6 members; ' f.log && ! grep -q 'rejected,' f.log; then
    pass "run summary of a sweep: $(grep -E '^  (counters|crossings)' f.log | tr '\n' ';')"
else
    fail "run summary of a sweep: $(grep -E '^  (counters|crossings)' f.log | tr '\n' ';')"
fi
# ---- a unit "1" is not printed: the ode system's states, parameters and time... (units 1; time s) ----
words $(cat pf.list) > pf.words
if grep -E '\(1\)|[0-9] 1( |,|$)' pf.words > bad1; [ ! -s bad1 ] && grep -q '^x$' pf.words; then
    pass "no unit 1 in the figures of a system with units 1 (axis 'x', not 'x (1)')"
else
    fail "a unit 1 printed: $(tr '\n' ';' < bad1)"
fi

# ---- stopped runs (complete = 0): marked, or refused with a message ----
sed 's/on_failure = record/on_failure = stop/' f.ini > g.ini
"$CL" run g.ini -o g.h5 > g.log 2>&1 && fail "the sweep with on_failure = stop exits 1"
svgplot g.incomplete.h5 pg
rc=$?
n=$(grep -c . pg.list)
if [ $rc -eq 1 ] && [ "$n" -eq 7 ] &&
    grep -qF "sensitivity.gp: g.incomplete.h5 has no member besides member 0 (the reference): no separations to draw" pg.err; then
    pass "a stopped sweep: $n figures, sensitivity refused: $(grep "^sensitivity" pg.err)"
else
    fail "a stopped sweep: rc $rc, $n figures ($(tr '\n' ' ' < pg.list)), stderr $(cat pg.err)"
fi
has "every figure of a stopped sweep" "INCOMPLETE FILE (complete = 0): the run stopped before its end" $(cat pg.list)
sed -e '/^\[parameters\]/,/^c = /d' -e '/^\[sensitivity\]/,/^threshold/d' -e 's/sqrt(c - s)/sqrt(0.5 - s)/' -e '/^\[sweep\]/,$d' f.ini > h.ini
"$CL" run h.ini -o h.h5 > h.log 2>&1 && fail "the singular single run exits 1"
svgplot h.incomplete.h5 ph
n=$(grep -c . ph.list)
[ "$n" -eq 3 ] && pass "a stopped run: timeseries, phase, energy drawn" || fail "a stopped run: $(cat ph.list ph.err)"
has "every figure of a stopped run" "INCOMPLETE FILE (complete = 0)" $(cat ph.list)
# a sweep stopped in member 0 at t = 0.3, before a crossing, a re-orthonormalisation or a second member: the
# trajectory's figure drawn and marked, each other one refused with its own message
sed 's/^c = .*/c = [0.3, 20, 30]/' g.ini > z.ini
"$CL" run z.ini -o z.h5 > z.log 2>&1 && fail "the sweep stopped in member 0 exits 1"
svgplot z.incomplete.h5 pz
has "the figure of a sweep stopped in member 0" "INCOMPLETE FILE (complete = 0)" $(cat pz.list)
# refusals DIR SCRIPT...: each SCRIPT failed with a message of its own ("SCRIPT: ... of FILE ..."), and stderr has
# nothing else but gnuplot's notes on an axis of one value ("Warning: empty x range")
refusals() {
    d=$1; shift
    bad=$(grep -Ev '^[a-z_]+[.]gp: .*incomplete[.]h5|^chaoslab plot: gnuplot failed on .*[.]gp [(]status 1[)]$|^Warning: empty [xyc]b? range' "$d.err")
    miss=""
    for s in "$@"; do
        grep -q "^$s: " "$d.err" && grep -q "gnuplot failed on .*/$s " "$d.err" || miss="$miss $s"
    done
    if [ -z "$bad" ] && [ -z "$miss" ] && [ "$(grep -c 'gnuplot failed' "$d.err")" -eq $# ]; then
        pass "$d: refused with a message each: $*"
    else
        fail "$d: refused without a message of their own:${miss:- -}; other stderr: $bad"
    fi
}
refusals pz section.gp bifurcation.gp lyapunov.gp lyapunov_spectrum.gp lyapunov_convergence.gp chaos.gp sensitivity.gp
refusals ph section.gp lyapunov_convergence.gp
refusals pg sensitivity.gp
# a complete file is not marked
if words $(cat pf.list) | grep INCOMPLETE > /dev/null; then fail "a complete file marked INCOMPLETE"; else pass "a complete file: no INCOMPLETE mark"; fi

# ---- the thesis: quoted in figures of its system only ----
# a system written in a scene, lambda_i(t) over t = 0 .. 120 (past the thesis's T = 100 s)
cat > ly.ini <<'INI'
system = ode
[equations]
x = v
v = -x - 0.1*x^3
[initial]
x = 1
v = 0
[time]
end = 120
[lyapunov]
exponents = 2
tau = 1
INI
"$CL" run ly.ini -o ly.h5 --quiet > /dev/null 2>&1 || fail "ly.ini"
"$CL" run ly.ini -o lt.h5 --quiet --set lyapunov.method=two_trajectory --set lyapunov.exponents=1 \
    --set "initial.x=[0.5, 1]" > /dev/null 2>&1 || fail "ly.ini two_trajectory"
svgplot ly.h5 py1
svgplot lt.h5 py2
if words $(cat py1.list py2.list) | grep -i thesis > th; [ ! -s th ] && [ "$(cat py1.list py2.list | wc -l)" -eq 3 ]; then
    pass "figures of an ode system quote no thesis ($(cat py1.list py2.list | xargs -n 1 basename | tr '\n' ' '))"
else
    fail "figures of an ode system: $(tr '\n' ';' < th) ($(cat py1.list py2.list))"
fi
# (one run: no "over all")
"$CL" run ly.ini -o one.h5 > one.log 2>&1
if grep -Eq '^  counters  [0-9]+ steps, [0-9]+ attempts, [0-9]+ failed steps, ' one.log &&
    [ "$(grep '^  counters' one.log | awk '{ print $6 }')" = "$("$CL" info one.h5 --attr failed_steps)" ]; then
    pass "run summary of one run: $(grep '^  counters' one.log), failed_steps = $("$CL" info one.h5 --attr failed_steps)"
else
    fail "run summary of one run: $(grep '^  counters' one.log) (failed_steps $("$CL" info one.h5 --attr failed_steps))"
fi

# the thesis's system still has its mark
"$CL" run "$SRC/../data/scenes/fig3_6_convergence.ini" --set time.end=110 -o sp.h5 --quiet > /dev/null 2>&1 || fail "fig3_6_convergence"
svgplot sp.h5 psp
has "the thesis's system" "thesis: T = 100 s" psp/sp_convergence.png

# ---- the chaos map's title fits the canvas (real pngcairo output: its pixels) ----
cat > lm.ini <<'INI'
system = ode
[equations]
x = v
v = -x - coupling_strength_between_the_two_oscillators*x^3 + forcing_amplitude_of_the_drive*cos(t)
[parameters]
coupling_strength_between_the_two_oscillators = [0.1, 0.2]
forcing_amplitude_of_the_drive = [0, 0.1]
[initial]
x = 1
v = 0
[time]
end = 5
[chaos]
indicators = megno
INI
"$CL" run lm.ini -o lm.h5 --quiet > /dev/null 2>&1 || fail "lm.ini"
gnuplot -e "cl='$CL'; file='lm.h5'; out='$W/lm.png'; verbose=1" "$SRC/../scripts/gnuplot/chaos_map.gp" 2> lm.area
# the title band: above the plot area (its top in pixels from the verbose line); the 3 columns at each edge
if python3 - "$SRC" lm.png lm.area > lm.edges <<'PY'
import re, sys
sys.path.insert(0, sys.argv[1])
from pixels import png_rgb
w, h, rows = png_rgb(sys.argv[2])
top = float(re.findall(r"y (-?[0-9.]+) \.\.", open(sys.argv[3]).read())[0])
ink = [sum(rows[y][x] != (255, 255, 255) for y in range(int(top) - 5)) for x in (0, 1, 2, w - 3, w - 2, w - 1)]
print(f"title band rows 0 .. {int(top) - 5}, non-white pixels in the edge columns: {ink}")
sys.exit(1 if any(ink) or top < 20 else 0)
PY
then
    pass "chaos map with long key names: the title is not clipped ($(cat lm.edges))"
else
    fail "chaos map title clipped: $(cat lm.edges lm.area)"
fi

echo "$fails failure(s)"
[ "$fails" -eq 0 ]
