#!/bin/sh
# test_plot.sh CHAOSLAB TESTS_DIR - the figures: `chaoslab plot` on a shortened scene of every kind of
# result (trajectory, section, bifurcation, Lyapunov sweep and single run, sensitivity, precision study,
# a system without energy) makes exactly the figures of its table, each a non-empty PNG, exit 0 and not a
# word on stderr (no gnuplot warnings); a file that no figure fits fails with a message that says why;
# every gnuplot script in scripts/gnuplot/ refuses a chaoslab binary that does not run (exit 1, one message
# naming the script and cl, not the file).
. "$(dirname "$0")/lib.sh"
SRC=$(cd "$2" && pwd)
SCRIPTS=$SRC/../scripts/gnuplot
# systems written in a scene compile into this private cache, not the user's
export XDG_CACHE_HOME="$W/cache"

# A result file the scripts could read, so that only cl is wrong.
printf '[initial]\ngamma = 1.82\n[time]\nend = 1\nsamples = 11\n' > "$W/run.ini"
"$CL" run "$W/run.ini" -o "$W/run.h5" --quiet > /dev/null 2>&1 || fail "the small run for the cl= checks"

# ---- a wrong cl=: every script says it cannot run the binary, and exits 1 ----
for s in "$SCRIPTS"/*.gp; do
    name=$(basename "$s")
    case $name in lib*.gp) continue ;; esac   # the libraries the scripts load
    for bad in /nonexistent/chaoslab /bin/true; do
        gnuplot -e "cl='$bad'; file='$W/run.h5'; files='$W/run.h5'; out='$W/bad.png'" "$s" > "$W/stdout" 2> "$W/stderr"
        rc=$?
        want="$name: cannot run the chaoslab binary '$bad' (set cl='path/to/chaoslab')"
        if [ $rc -eq 1 ] && [ "$(cat "$W/stderr")" = "$want" ] && [ ! -e "$W/bad.png" ]; then
            pass "$name with cl='$bad': exit 1, '$want'"
        else
            fail "$name with cl='$bad': rc $rc, stderr '$(cat "$W/stderr")' (want '$want')"
        fi
    done
done

# ---- chaoslab plot: the figures of each kind of result ----
SC=$SRC/../data/scenes
# run LABEL OUT ARGS...: chaoslab run (or precision, as the first of ARGS) into $W/OUT.h5
run() {
    label=$1 out=$2; shift 2
    if [ "$1" = precision ]; then shift; set -- precision "$@" -o "$W/$out.h5"; else set -- run "$@" -o "$W/$out.h5" --quiet; fi
    "$CL" "$@" > "$W/run.log" 2>&1 || fail "$label: chaoslab $*: $(tail -3 "$W/run.log")"
}
# plot_case LABEL FILE SUFFIX...: `chaoslab plot FILE -o DIR` prints DIR/STEM_SUFFIX.png for each SUFFIX in
# this order and nothing else, each a non-empty PNG, exit 0, stderr empty
plot_case() {
    label=$1 f=$2; shift 2
    stem=$(basename "$f" .h5)
    rm -rf "$W/png"
    "$CL" plot "$f" -o "$W/png" > "$W/stdout" 2> "$W/stderr"
    rc=$?
    : > "$W/want"
    for s in "$@"; do echo "$W/png/${stem}_$s.png" >> "$W/want"; done
    bad=""
    for s in "$@"; do
        png=$W/png/${stem}_$s.png
        if [ ! -s "$png" ] || [ "$(head -c 4 "$png" | od -An -c | tr -d ' ')" != "211PNG" ]; then bad="$bad ${stem}_$s.png"; fi
    done
    if [ $rc -ne 0 ] || [ -s "$W/stderr" ] || ! cmp -s "$W/stdout" "$W/want" || [ -n "$bad" ] ||
        [ "$(ls "$W/png" | wc -l)" -ne $# ]; then
        fail "plot $label: rc $rc, stderr '$(cat "$W/stderr")', printed '$(cat "$W/stdout" | tr '\n' ' ')', not a PNG:${bad:- -}, in the directory: $(ls "$W/png" | tr '\n' ' ')"
    else
        pass "plot $label: exit 0, $* ($(ls -l "$W/png" | awk 'NR > 1 { printf "%s%d", n++ ? " " : "", $5 }') bytes), stderr empty"
    fi
}
# plot_fails LABEL FILE MESSAGE: chaoslab plot FILE exits 1 with MESSAGE (one line) and makes no PNG
plot_fails() {
    label=$1 f=$2 msg=$3
    rm -rf "$W/png"
    "$CL" plot "$f" -o "$W/png" > "$W/stdout" 2> "$W/stderr"
    rc=$?
    if [ $rc -eq 1 ] && grep -qF -- "$msg" "$W/stderr" && [ "$(wc -l < "$W/stderr")" -eq 1 ] && [ ! -s "$W/stdout" ] &&
        [ -z "$(ls "$W/png" 2>/dev/null)" ]; then
        pass "plot $label: exit 1, $(cat "$W/stderr")"
    else
        fail "plot $label: rc $rc, stderr '$(cat "$W/stderr")' (want '$msg'), stdout '$(cat "$W/stdout")'"
    fi
}

run trajectory traj "$SC/fig2_6_dop853_precise.ini" --set time.end=5
plot_case "a trajectory" "$W/traj.h5" timeseries phase geometry energy
run section section "$SC/fig3_8_section_gamma1_4.ini" --set time.end=200
plot_case "a Poincare section" "$W/section.h5" section
run bifurcation bif "$SC/fig3_10_bifurcation.ini" --set time.end=5
plot_case "a bifurcation sweep" "$W/bif.h5" bifurcation
run "spectrum sweep" spectrum "$SC/fig3_6_spectrum_sweep.ini" --set time.end=20
plot_case "a Lyapunov spectrum sweep" "$W/spectrum.h5" lyapunov spectrum convergence
run "lambda_1 sweep" mle "$SC/fig3_6_mle_sweep.ini" --set time.end=5 --set "initial.gamma=[0.5, 1.5, pi]"
plot_case "a lambda_1 sweep" "$W/mle.h5" lyapunov convergence
# lyapunov.gp with file2: each file's lambda_1 at the right end is named with that file's own swept value
# (it was once labelled with file 1's: the two-trajectory value at 3.1 shown as at pi)
run "two-trajectory sweep" twin "$SC/fig3_6_two_trajectory.ini" --set time.end=5 --set "initial.gamma=[0.5, 1.5, 3.1]"
# lambda_1 ± error_1 of the member with the largest swept value, as lyapunov.gp prints it
last() { "$CL" dump "$1" /lyapunov | awk 'NR > 1 && (n++ == 0 || $1 > x) { x = $1; l = $2; e = $3 } END { printf "%.3f ± %.3f", l, e }'; }
for order in "mle twin" "twin mle"; do
    set -- $order
    gnuplot -e "cl='$CL'; file='$W/$1.h5'; file2='$W/$2.h5'; out='$W/lyap.png'; verbose=1" "$SCRIPTS/lyapunov.gp" \
        > "$W/stdout" 2> "$W/stderr"
    rc=$?
    line=$(grep '^λ_1 ± error' "$W/stderr")
    want_mle="$(last "$W/mle.h5") (tangent, T = 5 s, at γ(0) = π)"
    want_twin="$(last "$W/twin.h5") (two trajectories, at γ(0) = 3.1)"
    if [ $rc -eq 0 ] && [ -s "$W/lyap.png" ] && [ "$(grep -c '' "$W/stderr")" -eq 4 ] &&
        printf '%s' "$line" | grep -qF "$want_mle" && printf '%s' "$line" | grep -qF "$want_twin"; then
        pass "lyapunov.gp file=$1 file2=$2: each right end named with its own value: $line"
    else
        fail "lyapunov.gp file=$1 file2=$2: rc $rc, '$line' (want '$want_mle' and '$want_twin'), stderr $(cat "$W/stderr")"
    fi
done
run "Lyapunov run" conv "$SC/fig3_6_convergence.ini" --set time.end=50
plot_case "a Lyapunov run" "$W/conv.h5" convergence
run sensitivity sens "$SC/fig3_2_sensitivity.ini" --set time.end=10
plot_case "a sensitivity sweep" "$W/sens.h5" panels sensitivity
run "sensitivity without trajectory" sens_only "$SC/fig3_2_sensitivity.ini" --set time.end=10 --set output.trajectory=off
plot_case "a sensitivity sweep without /trajectory" "$W/sens_only.h5" sensitivity
run precision study precision "$SC/fig2_8_precision.ini" --methods dop853,rk45,heun --tols 1e-6,1e-8 --dts 0.01 --repeat 1 \
    --set time.end=10
plot_case "a precision study" "$W/study.h5" precision compute_time energy_cost
run "stroboscopic section" strobe "$SC/driven_pendulum_strobe.ini" --set time.end=300
plot_case "a stroboscopic section" "$W/strobe.h5" section
run "damped trajectory" damped "$SC/fig2_6_dop853_precise.ini" --set effects.damping=on --set output.work=auto \
    --set time.end=5
plot_case "a damped trajectory (energy balance)" "$W/damped.h5" timeseries phase geometry energy
run "damped Lyapunov sweep" dlyap "$SC/fig3_6_mle_sweep.ini" --set effects.damping=on --set time.end=5 \
    --set "initial.gamma=[1, 2]"
plot_case "a damped Lyapunov sweep (energy change)" "$W/dlyap.h5" lyapunov convergence
printf 'system = thesis_ivp\n[time]\nend = 2\n' > "$W/ivp.ini"
run "thesis_ivp" ivp "$W/ivp.ini"
plot_case "a system without energy" "$W/ivp.h5" timeseries phase
run "thesis_ivp sweep" ivps "$W/ivp.ini" --set "initial.y=[1, 2]"
plot_case "a sweep of a system without energy" "$W/ivps.h5" panels
# systems written in the scene: states named otherwise, units "1"; a section x = 0 drawn in (y, py); a
# Lyapunov history thinned to log-spaced rows (lorenz: 25000 re-orthonormalisations)
run "double pendulum" dp "$SC/double_pendulum.ini" --set time.end=5
plot_case "a lagrangian system" "$W/dp.h5" timeseries phase geometry energy
run "Lorenz spectrum" lorenz "$SC/lorenz.ini" --set time.end=2510
plot_case "an ode system's Lyapunov spectrum" "$W/lorenz.h5" convergence
run "Henon-Heiles sections" hh "$SC/henon_heiles.ini" --set time.end=500
plot_case "an ode system's section sweep with lambda_1" "$W/hh.h5" section lyapunov convergence
# chaos indicators: against time for one run with chaos.series = on, against the swept key for a sweep; one
# run without the series has no figure and says so
printf '[initial]\ngamma = 1.4\ntheta = pi\n[time]\nend = 50\n[chaos]\nindicators = megno, fli, sali, gali\nseries = on\n' \
    > "$W/chaos.ini"
run "chaos series" chaos "$W/chaos.ini"
plot_case "chaos indicators of one run" "$W/chaos.h5" chaos
run "chaos sweep" chaoss "$W/chaos.ini" --set "initial.gamma=[1.4, 2.5, 3.1]" --set chaos.series=off
plot_case "chaos indicators of a sweep" "$W/chaoss.h5" chaos
run "chaos without series" chaos1 "$W/chaos.ini" --set chaos.series=off
plot_fails "chaos indicators of one run without the series" "$W/chaos1.h5" "no figure fits this file (chaos.gp needs a sweep)"
# a chaos map: MEGNO over a grid of two swept keys (the shipped map, 4 x 3 points over 20 s)
run "chaos map" cmap "$SC/megno_map.ini" --set "initial.gamma=[0.5, 1.4, 2.5, 3.1]" \
    --set "initial.theta=[2.8, 3.1, 3.4]" --set time.end=20
plot_case "a chaos indicator over two swept keys" "$W/cmap.h5" chaos_map
# a chaos map with failed members (sweep.on_failure = record): x' = -1, y' = sqrt(x + a + b) from x = 0 is singular
# at t = a + b, so over t = 0 .. 1 the members with a + b < 1 fail (14 of the 5 x 4 grid, /failures), the others
# finish. Every cell of the figure, read from the PNG's pixels at its centre, is the grey "no value" colour
# (#a0a0a0) exactly when /failures lists its member (the map once drew a sheared pattern, or nothing, from the
# incomplete rows of /chaos); a grid whose rows do not add up is refused with a message, not drawn.
cat > "$W/fmap.ini" <<'INI'
system = ode
[equations]
x = -1
y = sqrt(x + a + b)
[parameters]
a = [0.1, 0.3, 0.5, 0.7, 0.9]
b = [0, 0.2, 0.4, 0.6]
[initial]
x = 0
y = 0
[time]
end = 1
samples = 11
[chaos]
indicators = megno
tau = 0.05
[sweep]
on_failure = record
INI
run "chaos map with failed members" fmap "$W/fmap.ini"
plot_case "a chaos map with failed members" "$W/fmap.h5" chaos_map
gnuplot -e "cl='$CL'; file='$W/fmap.h5'; out='$W/fmap.png'; verbose=1" "$SCRIPTS/chaos_map.gp" 2> "$W/area"
"$CL" dump "$W/fmap.h5" /failures > "$W/ffail"
if ! cmp -s "$W/fmap.png" "$W/png/fmap_chaos_map.png"; then
    fail "chaos_map.gp by hand and chaoslab plot draw different figures of fmap.h5"
elif python3 - "$SRC/pixels.py" "$W/fmap.png" "$W/area" "$W/ffail" > "$W/cells" <<'PY'
import re, sys
sys.path.insert(0, sys.argv[1].rsplit("/", 1)[0])
from pixels import png_rgb
_, _, rows = png_rgb(sys.argv[2])
x0, x1, y0, y1, a0, a1, b0, b1 = map(float, re.findall(r"-?[0-9]+(?:[.][0-9]*)?(?:e-?[0-9]+)?", open(sys.argv[3]).read())[:8])
failed = {(round(float(l.split()[0]), 6), round(float(l.split()[1]), 6)) for l in open(sys.argv[4]) if l[0] != "#"}
bad = 0
for a in (0.1, 0.3, 0.5, 0.7, 0.9):
    for b in (0, 0.2, 0.4, 0.6):
        px = round(x0 + (a - a0) / (a1 - a0) * (x1 - x0))
        py = round(y1 - (b - b0) / (b1 - b0) * (y1 - y0))
        rgb = rows[py][px] if 0 <= py < len(rows) and 0 <= px < len(rows[0]) else None
        grey = rgb == (0xA0, 0xA0, 0xA0)
        want = (round(a, 6), round(b, 6)) in failed
        print(f"a = {a}, b = {b}: pixel ({px}, {py}) {rgb}, failed {want}")
        bad += grey != want
sys.exit(1 if bad or len(failed) != 14 else 0)
PY
then
    pass "chaos map with 14 of 20 members failed: the failed cells grey (#a0a0a0), the others not"
else
    fail "chaos map with failed members: $(cat "$W/area" "$W/cells" | tr '\n' ';')"
fi
need_h5py
# (the same file with /failures' first row gone)
"$PY" - "$W/fmap.h5" "$W/fmap_short.h5" <<'PY' || fail "h5py: fmap_short.h5"
import shutil, sys, h5py
shutil.copy(sys.argv[1], sys.argv[2])
with h5py.File(sys.argv[2], "r+") as f:
    d, attrs = f["failures"][1:], dict(f["failures"].attrs)
    del f["failures"]
    f["failures"] = d
    f["failures"].attrs.update(attrs)
PY
rm -rf "$W/png"
"$CL" plot "$W/fmap_short.h5" -o "$W/png" > "$W/stdout" 2> "$W/stderr"
rc=$?
if [ $rc -eq 1 ] && [ -z "$(ls "$W/png")" ] &&
    grep -q '/chaos has 6 rows and /failures 13, the grid (sweep_shape .5 4.) 5 x 4 points: the map cannot be drawn' "$W/stderr"; then
    pass "a chaos map whose grid does not fill is refused: exit 1, $(head -n 1 "$W/stderr")"
else
    fail "a chaos map whose grid does not fill: rc $rc, $(cat "$W/stderr"), made $(ls "$W/png")"
fi
# what does not fit: a bifurcation of one run, a file without any of the datasets
run "one-run bifurcation" bif1 "$SC/fig3_10_bifurcation.ini" --set time.end=10 --set initial.gamma=2
plot_fails "a bifurcation of one run" "$W/bif1.h5" "bif1.h5: no figure fits this file (bifurcation.gp needs a sweep)"
# (a finished result file, complete = 1, whose /trajectory is renamed /copy)
need_h5py
"$PY" -c 'import h5py, shutil, sys; shutil.copy(sys.argv[1], sys.argv[2]); h5py.File(sys.argv[2], "r+").move("trajectory", "copy")' \
    "$W/traj.h5" "$W/other.h5" || fail "h5py: other.h5"
plot_fails "a file without a figure's dataset" "$W/other.h5" "other.h5 has no dataset a figure is made from"
"$CL" plot --help | grep -Eq '^  /bifurcation +sweep +bifurcation.gp +bifurcation ' &&
    pass "plot --help lists the figures by dataset" || fail "plot --help: $("$CL" plot --help)"

# scripts/relaxation: four runs, the figure, and relaxation's energy error at round-off while the state error stays
if CL="$CL" "$SRC/../scripts/relaxation" "$W/relax" > "$W/stdout" 2> "$W/stderr" && [ -s "$W/relax/relaxation.png" ] &&
    # relaxation at rounding (450 eps, as test_relaxation), the run without it drifting (7e-5 there) beyond 1e-8
    awk '/^max \|dE\/E0\|/ { ok = $NF + 0 <= 1e-13 && $(NF - 2) + 0 > 1e-8 } END { exit !ok }' "$W/stdout"; then
    pass "scripts/relaxation: $(head -n 2 "$W/stdout" | tr '\n' ';')"
else
    fail "scripts/relaxation: $(cat "$W/stdout" "$W/stderr")"
fi

echo "$fails failure(s)"
[ "$fails" -eq 0 ]
