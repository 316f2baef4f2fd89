#!/bin/sh
# test_cli.sh CHAOSLAB TESTS_DIR - the command line: every bad scene under tests/bad/ and every
# input the fuzzer found under tests/fuzz-regressions/ (its first
# line says "# expect: MESSAGE") gives that one-line message, exit code 2, and leaves a
# pre-existing output file byte-identical; bad usage gives exit 2; unwritable outputs give
# exit 1 and lose nothing; --help, --version, list, dump, info and plot work.
. "$(dirname "$0")/lib.sh"
SRC=$2
export XDG_CACHE_HOME="$W/cache" # scenes that define a system compile it: into a private cache
# systems written in a scene compile into this private cache, not the user's
export XDG_CACHE_HOME="$W/cache"

# A pre-existing output file that no failed run may touch.
printf 'precious bytes\n' > "$W/out.h5"
cp "$W/out.h5" "$W/out.ref"

expect_fail() { # expect_fail CODE MESSAGE ARGS...: run, compare exit code and message
    code=$1; msg=$2; shift 2
    "$CL" "$@" >"$W/stdout" 2>"$W/stderr"
    rc=$?
    if [ "$rc" -ne "$code" ]; then
        fail "$* -> exit $rc (want $code): $(cat "$W/stderr")"
    elif ! grep -qF -- "$msg" "$W/stderr"; then
        fail "$* -> message '$(cat "$W/stderr")' lacks '$msg'"
    elif [ "$(wc -l < "$W/stderr")" -ne 1 ]; then
        fail "$* -> message is not one line: $(cat "$W/stderr")"
    elif ! cmp -s "$W/out.h5" "$W/out.ref"; then
        fail "$* -> the existing output file was modified"
    elif ls "$W" | grep -q '\.tmp\.'; then
        fail "$* -> a temporary file was left behind"
    else
        pass "$* -> exit $code: $(cat "$W/stderr")"
    fi
}

SRC=$(cd "$SRC" && pwd)
cd "$W" || exit 1
for f in "$SRC"/bad/*.ini "$SRC"/fuzz-regressions/*.ini; do
    base=$(basename "$f")
    want=$(sed -n '1s/^# expect: //p' "$f")
    [ -z "$want" ] && want="$base: time.end: missing required key" # the empty file
    cp "$f" "$W/$base"
    expect_fail 2 "$want" run "$base" -o out.h5
done
cd - >/dev/null || exit 1

# Scenes that are not files.
mkdir "$W/adir.ini"
expect_fail 2 "adir.ini: is a directory (expected a scene file)" run "$W/adir.ini" -o "$W/out.h5"
expect_fail 2 "nosuch.ini: cannot read the scene: No such file or directory" run "$W/nosuch.ini" -o "$W/out.h5"
if [ "$(id -u)" -ne 0 ]; then
    printf '[time]\nend = 1\n' > "$W/unreadable.ini"; chmod 000 "$W/unreadable.ini"
    expect_fail 2 "cannot read the scene: Permission denied" run "$W/unreadable.ini" -o "$W/out.h5"
fi

# A good scene for the remaining checks.
printf '[initial]\ngamma = 1.82\ntheta = pi\n[integrator]\nmethod = rk45\n[time]\nend = 2\nsamples = 21\n' > "$W/good.ini"

# --set goes through the same reader.
expect_fail 2 "--set: time.end: 'abc': unknown name" run "$W/good.ini" -o "$W/out.h5" --set time.end=abc
expect_fail 2 "--set: initial.gama: unknown key for system spring_pendulum; did you mean 'initial.gamma'?" run "$W/good.ini" -o "$W/out.h5" --set initial.gama=1
expect_fail 2 "--set noequals: expected GROUP.KEY=VALUE" run "$W/good.ini" -o "$W/out.h5" --set noequals
expect_fail 2 "--set: parameters.M: -3 is out of range" run "$W/good.ini" -o "$W/out.h5" --set parameters.M=-3
expect_fail 2 "unknown option '--bogus'" run "$W/good.ini" --bogus
expect_fail 2 "no scene given" run
expect_fail 2 "unknown command 'frobnicate'" frobnicate

# Step controllers: only for ARKODE ERK methods with adaptive steps; integrator.soderlind only with soderlind.
expect_fail 2 "integrator.controller: method cvode_adams runs on cvode, which controls its steps itself" run "$W/good.ini" \
    -o "$W/out.h5" --set integrator.method=cvode_adams --set integrator.controller=pid
expect_fail 2 "integrator.controller: method gsl_rk8pd runs on gsl, which controls its steps itself" run "$W/good.ini" \
    -o "$W/out.h5" --set integrator.method=gsl_rk8pd --set integrator.controller=soderlind
expect_fail 2 "integrator.controller: fixed steps (integrator.dt) have no step control" run "$W/good.ini" -o "$W/out.h5" \
    --set integrator.dt=0.01 --set integrator.controller=i
expect_fail 2 "integrator.controller: 'pd' is not a known choice (expected one of auto|default|pid|pi|i|expgus|impgus|imexgus|soderlind)" run \
    "$W/good.ini" -o "$W/out.h5" --set integrator.controller=pd
expect_fail 2 "integrator.soderlind: '1, 2' is not five numbers" run "$W/good.ini" -o "$W/out.h5" \
    --set integrator.controller=soderlind --set "integrator.soderlind=1, 2"
expect_fail 2 "integrator.soderlind: set, but the controller is impgus" run "$W/good.ini" -o "$W/out.h5" \
    --set integrator.controller=impgus --set "integrator.soderlind=1, 0, 0, 0, 0"
expect_fail 2 "--controllers: unknown step controller 'pd'" precision "$W/good.ini" -o "$W/out.h5" --controllers pi,pd

# Output paths that cannot be written: exit 1, nothing lost.
mkdir "$W/outdir.h5"
expect_fail 1 "output path is a directory" run "$W/good.ini" -o "$W/outdir.h5"
expect_fail 1 "does not exist" run "$W/good.ini" -o "$W/no/such/dir/out.h5"

# A successful run over the existing file replaces it; the summary names what was done.
if "$CL" run "$W/good.ini" -o "$W/out.h5" --set time.end=3*pi/4 > "$W/stdout" 2>&1; then
    if grep -q "ARKODE_DORMAND_PRINCE_7_4_5" "$W/stdout" && grep -q "RHS evaluations" "$W/stdout" && grep -q "wall time" "$W/stdout"; then
        pass "run prints a summary (method, counters, wall time)"
    else
        fail "run summary incomplete: $(cat "$W/stdout")"
    fi
else
    fail "good scene failed: $(cat "$W/stdout")"
fi
cp "$W/out.h5" "$W/out.ref"
if "$CL" info "$W/out.h5" --attr config | grep -q "time.end = 2.3561944901923448"; then
    pass "--set time.end=3*pi/4 was evaluated and recorded in the provenance"
else
    fail "--set value not in the provenance"
fi
n=$("$CL" dump "$W/out.h5" /trajectory | wc -l)
[ "$n" -eq 22 ] && pass "dump prints a header and 21 rows" || fail "dump printed $n lines (want 22)"
expect_fail 2 "no dataset /nothing" dump "$W/out.h5" /nothing
expect_fail 1 "not an HDF5 file" info "$W/good.ini"
"$CL" info "$W/out.h5" | grep -q "columns: t gamma gamma_dot theta theta_dot energy energy_rel_error" &&
    pass "info shows columns" || fail "info lacks the columns"

# Fixed step with rtol given: the summary says rtol/atol are ignored.
"$CL" run "$W/good.ini" -o "$W/fixed.h5" --set integrator.method=rk4 --set integrator.dt=0.01 --set integrator.rtol=1e-6 > "$W/stdout" 2>&1
grep -q "rtol and atol are ignored" "$W/stdout" && pass "fixed step: rtol/atol ignored, and said so" || fail "fixed-step note missing: $(cat "$W/stdout")"

# Every shipped scene runs (the 10^4 s section runs cut to 200 s), and every key carries a comment.
for f in "$SRC"/../data/scenes/*.ini; do
    short=""
    grep -qE '^end *= *[0-9]{4,}' "$f" && short="time.end=200"
    if "$CL" run "$f" -o "$W/scene.h5" --quiet ${short:+--set "$short"} > "$W/stdout" 2>&1; then
        pass "data/scenes/$(basename "$f") runs"
    else
        fail "data/scenes/$(basename "$f"): $(cat "$W/stdout")"
    fi
    bare=$(grep -E '^[[:space:]]*[A-Za-z_]+[[:space:]]*=' "$f" | grep -v '#' | head -1)
    [ -z "$bare" ] && pass "data/scenes/$(basename "$f"): every key commented" || fail "$(basename "$f"): uncommented key: $bare"
done

# A system written in the scene prints the same C in every process: GiNaC orders the terms of sums and
# products by hashes made from addresses, which change from run to run (address-space randomisation), so
# symbolic.cc prints expanded expressions in an order of its own. Five runs: one cache entry, one result.
mkdir "$W/det"
for i in 1 2 3 4 5; do
    XDG_CACHE_HOME="$W/det/cache" "$CL" run "$SRC/../data/scenes/double_pendulum.ini" -o "$W/det/run$i.h5" --quiet \
        --set time.end=2 --set time.samples=3 > /dev/null 2>&1
    "$CL" dump "$W/det/run$i.h5" /trajectory > "$W/det/run$i.txt" 2>&1
done
nsrc=$(ls "$W/det/cache/chaoslab/"*.c 2>/dev/null | wc -l)
same=1
for i in 2 3 4 5; do cmp -s "$W/det/run1.txt" "$W/det/run$i.txt" || same=0; done
if [ "$nsrc" -eq 1 ] && [ $same -eq 1 ] && [ -s "$W/det/run1.txt" ]; then
    pass "double_pendulum.ini in five processes: one generated source in the cache, bit-identical trajectories"
else
    fail "double_pendulum.ini in five processes: $nsrc generated sources (want 1), trajectories identical: $same"
fi

# Help, version, list.
for c in "--help" "run --help" "dump --help" "info --help" "plot --help" "list --help" "--version" "list"; do
    # shellcheck disable=SC2086
    if "$CL" $c > "$W/stdout" 2>&1 && [ -s "$W/stdout" ]; then pass "chaoslab $c"; else fail "chaoslab $c"; fi
done
"$CL" run --help | grep -q "parameters.k" && pass "run --help lists the scene keys" || fail "run --help lacks keys"
"$CL" list | grep -q "ARKODE_VERNER_8_5_6" && pass "list shows the ARKODE tables" || fail "list lacks tables"
# renamed methods: list marks the former names as aliases, and a scene naming one runs the same method
"$CL" list | grep -q "^  verner98 *alias of arkode_verner98 (ARKODE_VERNER_16_8_9)$" &&
    "$CL" list | grep -q "^  rk8pd *alias of gsl_rk8pd$" && pass "list marks the former names as aliases" ||
    fail "list: former names: $("$CL" list | grep "alias of")"
for pair in verner98:arkode_verner98 heun_euler:arkode_heun_euler forward_euler:arkode_euler rk8pd:gsl_rk8pd; do
    old=${pair%%:*} new=${pair#*:} fx=
    case $old in forward_euler) fx="--set integrator.dt=0.01" ;; esac
    # shellcheck disable=SC2086
    "$CL" run "$W/good.ini" -o "$W/old_$old.h5" --quiet --set integrator.method="$old" $fx > /dev/null 2>&1 &&
        "$CL" run "$W/good.ini" -o "$W/new_$old.h5" --quiet --set integrator.method="$new" $fx > /dev/null 2>&1 &&
        "$CL" dump "$W/old_$old.h5" /trajectory > "$W/old_$old.txt" && "$CL" dump "$W/new_$old.h5" /trajectory > "$W/new_$old.txt" &&
        cmp -s "$W/old_$old.txt" "$W/new_$old.txt" && pass "integrator.method = $old runs $new" ||
        fail "integrator.method = $old and $new differ"
done
# The analyses and their datasets come from the analyses themselves, in registry order (src/registry.c).
got=$("$CL" list | awk '/^analyses:/ {on = 1; next} /^$/ {on = 0} on && /^  [a-z]/ {printf "%s ", $1}')
[ "$got" = "section strobe bifurcation lyapunov chaos sensitivity verify sweeps precision " ] &&
    "$CL" list | grep -q "^  /chaos        megno, megno_lambda" && "$CL" plot --help | grep -q "^  /verify .* verify.gp" &&
    pass "list and plot --help show each analysis's own text, datasets and figures" ||
    fail "list: analyses [$got]"
"$CL" --version | grep -q "SUNDIALS 7\.[1-9]" && pass "--version names the libraries" || fail "--version lacks libraries"

# integrator.max_steps holds over the whole run even when every output takes one step: 10 steps
# (CVODE adaptive with outputs 0.04 s apart), or 2000 with fixed steps whose 1000 steps of dt pass the
# check before the run but whose 100001 outputs cut them (ERKStep fixed, GSL fixed); then exit 1
# with the partial file.
# budget_case SCENE MAX LABEL ARGS...: the run stops with exit 1 after at most MAX steps, and its
# partial file says how many it took.
budget_case() {
    scene=$1 max=$2 label=$3; shift 3
    "$CL" run "$scene" -o "$W/budget.h5" --quiet --set integrator.max_steps="$max" "$@" > "$W/stdout" 2>&1
    rc=$?
    steps=$("$CL" info "$W/budget.incomplete.h5" --attr steps 2>/dev/null)
    if [ $rc -eq 1 ] && grep -q "max_steps = $max steps taken" "$W/stdout" && [ "${steps:-0}" -le "$max" ]; then
        pass "max_steps = $max stops the run after $steps steps ($label)"
    else
        fail "max_steps = $max, $label: rc $rc, ${steps:-no} steps, $(cat "$W/stdout")"
    fi
    rm -f "$W/budget.incomplete.h5"
}
budget_case "$SRC/../data/scenes/fig2_4_heun.ini" 2000 heun --set integrator.method=heun --set time.samples=100001
budget_case "$SRC/../data/scenes/fig2_4_heun.ini" 10 cvode_adams --set integrator.method=cvode_adams --set integrator.dt=0
budget_case "$SRC/../data/scenes/fig2_4_heun.ini" 2000 gsl_rk4 --set integrator.method=gsl_rk4 --set time.samples=100001

# CVODE restarts at every re-orthonormalisation (CVodeReInit zeroes its counters): a Lyapunov run
# reports the steps of all 50 segments (at least one each), and max_steps holds over all of them.
for m in cvode_adams cvode_bdf; do
    if "$CL" run "$SRC/../data/scenes/fig3_6_convergence.ini" -o "$W/lyap.h5" --quiet --set time.end=50 \
        --set integrator.method=$m > "$W/stdout" 2>&1; then
        steps=$("$CL" info "$W/lyap.h5" --attr steps)
        [ "$steps" -ge 50 ] && pass "$m Lyapunov run: $steps steps over 50 segments" || fail "$m Lyapunov run: $steps steps"
    else
        fail "$m Lyapunov run: $(cat "$W/stdout")"
    fi
    budget_case "$SRC/../data/scenes/fig3_6_convergence.ini" 500 "$m Lyapunov run, across the restarts" \
        --set time.end=50 --set integrator.method=$m
done

"$CL" run --help | grep -q "unless the scene has a section, bifurcation or Lyapunov analysis" &&
    pass "run --help: output.trajectory = auto is off with a Lyapunov analysis too" || fail "run --help: output.trajectory auto text"

# Fail before working: `--set KEY VALUE` (no '=') is a usage error naming the fix, not "more than
# one scene given"; `precision -o` into a missing directory fails before the study (no table).
for c in run precision; do
    "$CL" $c "$SRC/../data/scenes/fig2_6_dop853_precise.ini" --set initial.gamma 1 > "$W/stdout" 2>&1
    rc=$?
    [ $rc -eq 2 ] && grep -q "expected GROUP.KEY=VALUE in one word (e.g. --set initial.gamma=1)" "$W/stdout" &&
        pass "$c --set KEY VALUE: exit 2 with the fix" || fail "$c --set KEY VALUE: rc $rc, $(cat "$W/stdout")"
done
"$CL" precision "$SRC/../data/scenes/fig2_6_dop853_precise.ini" -o "$W/nodir/p.h5" > "$W/stdout" 2> "$W/stderr"
rc=$?
if [ $rc -eq 1 ] && grep -q "output directory .*nodir does not exist" "$W/stderr" && [ ! -s "$W/stdout" ]; then
    pass "precision -o into a missing directory fails before the study"
else
    fail "precision -o nodir: rc $rc, stdout $(wc -c < "$W/stdout") bytes, $(cat "$W/stderr")"
fi

# Warnings where a result is likely worthless: stderr and the file's "warnings" attribute, exit 0;
# none for an ordinary run.
warn_case() { # label, expected text, run arguments...
    label=$1 want=$2; shift 2
    "$CL" run "$@" -o "$W/warn.h5" --quiet > "$W/stdout" 2> "$W/stderr"
    rc=$?
    attr=$("$CL" info "$W/warn.h5" --attr warnings 2>/dev/null)
    if [ $rc -eq 0 ] && grep -q "^chaoslab: warning: .*$want" "$W/stderr" && printf '%s' "$attr" | grep -q "$want"; then
        pass "warning, $label: exit 0, on stderr and in /warnings"
    else
        fail "warning, $label: rc $rc, stderr $(cat "$W/stderr"), attribute '$attr'"
    fi
}
P26=$SRC/../data/scenes/fig2_6_dop853_precise.ini
warn_case "an angle in degrees" "initial.gamma = 90 rad is outside \[-2 pi, 2 pi\]: degrees?" "$P26" --set initial.gamma=90
warn_case "a sweep of one member" "is a sweep of one member" "$P26" --set "initial.gamma=range(0, pi, 100)"
warn_case "Lyapunov exponents from euler at dt 0.01" "on a conservative system: the integration is too coarse" \
    "$SRC/../data/scenes/fig3_6_convergence.ini" --set integrator.method=euler --set integrator.dt=0.01 --set time.end=100
"$CL" run "$P26" -o "$W/warn.h5" --quiet > "$W/stdout" 2> "$W/stderr"
if [ ! -s "$W/stderr" ] && ! "$CL" info "$W/warn.h5" --attr warnings > /dev/null 2>&1; then
    pass "no warning for an ordinary run"
else
    fail "an ordinary run warns: $(cat "$W/stderr")"
fi
"$CL" run "$P26" -o "$W/warn.h5" --quiet --set effects.damping=on --set integrator.method=euler --set integrator.dt=0.01 \
    > "$W/stdout" 2> "$W/stderr"
[ ! -s "$W/stderr" ] && pass "no energy warning where energy is not conserved (damping)" ||
    fail "damped run warns about energy: $(cat "$W/stderr")"

# Steps and outputs as they are: a fixed dt that does not divide the output spacing is reported as
# the step actually used, with the steps that divide it; precision marks rows whose steps are pinned
# to the outputs, names methods as typed, and claims no error target from an unresolved row.
"$CL" run "$P26" -o "$W/dt.h5" --set integrator.method=rk4 --set integrator.dt=0.007 > "$W/stdout" 2>&1
grep -q "fixed step dt = 0.007 s asked, 0.00666667 s on average used" "$W/stdout" &&
    grep -q "steps that divide it: 0.00666667 (6 per output), 0.008 (5 per output)" "$W/stdout" &&
    pass "rk4 dt = 0.007 on 0.04 s outputs: the step used and the ones that divide the spacing" ||
    fail "rk4 dt = 0.007: $(grep -A1 method "$W/stdout")"
"$CL" run "$P26" -o "$W/dt.h5" --set integrator.method=rk4 --set integrator.dt=0.008 > "$W/stdout" 2>&1
grep -q "fixed step dt = 0.008 s (rtol and atol are ignored)" "$W/stdout" && pass "rk4 dt = 0.008: the step as asked" ||
    fail "rk4 dt = 0.008: $(grep method "$W/stdout")"
# (ERKStep's own controller: there vern98 at 1e-13 is below the reference's error, an unresolved row)
"$CL" precision "$P26" --methods vern98,rk45 --tols 1e-4,1e-13 --repeat 1 --set integrator.controller=default \
    -o "$W/p.h5" > "$W/stdout" 2>&1
grep -Eq "^  vern98 +1.0e-04 .* 10[0-4][0-9]= " "$W/stdout" && grep -q "steps are pinned to the 1001 outputs" "$W/stdout" &&
    pass "precision: vern98 at 1e-4 is marked as pinned to the outputs" || fail "precision pinned marker: $(cat "$W/stdout")"
grep -Eq "^  rk45 +1.0e-04" "$W/stdout" && ! grep -q "ARKODE_DORMAND_PRINCE" "$W/stdout" &&
    pass "precision: methods named as typed (rk45)" || fail "precision: method names"
# the file names them as typed too, and method_index counts in that list: rows 0 0 1 1
pm=$("$CL" info "$W/p.h5" --attr /precision/methods 2>&1)
pi=$("$CL" dump "$W/p.h5" /precision 2>&1 | awk '!/^#/ { printf "%s%s", n++ ? " " : "", $1 }')
[ "$pm" = "vern98 rk45" ] && [ "$pi" = "0 0 1 1" ] &&
    pass "precision: /precision/methods = '$pm' (as typed), method_index = $pi" ||
    fail "precision: /precision/methods = '$pm', method_index = '$pi' (want 'vern98 rk45', '0 0 1 1')"
# vern98 at 1e-13 is below the reference's own error (unresolved) and cheaper than rk45 at 1e-13: it
# must not be named for 1e-11
grep -Eq "err <= 1e-11: rk45 +at 1.0e-13" "$W/stdout" && pass "precision: an unresolved row claims no target" ||
    fail "precision: err <= 1e-11 from $(grep 'err <= 1e-11' "$W/stdout")"
grep -q "err <= 1e-12: not measurable (below the reference's own error" "$W/stdout" &&
    pass "precision: no Pareto claim below the reference's own error" || fail "precision Pareto: $(grep 'err <=' "$W/stdout")"

# precision --controllers: ERK rows once per controller, named method + controller; others once ("default").
"$CL" precision "$P26" --set time.end=4 --methods rk45,gsl_rk8pd --tols 1e-8 --controllers pi,impgus --repeat 1 \
    -o "$W/pc.h5" > "$W/stdout" 2>&1
pc=$("$CL" info "$W/pc.h5" --attr /precision/controllers 2>&1)
ci=$("$CL" dump "$W/pc.h5" /precision 2>&1 | awk '!/^#/ { printf "%s%s", n++ ? " " : "", $NF }')
grep -q "rk45 impgus" "$W/stdout" && [ "$pc" = "pi impgus default" ] && [ "$ci" = "0 1 2" ] &&
    pass "precision --controllers: rows 'rk45 pi', 'rk45 impgus', gsl_rk8pd once; controllers = '$pc', index $ci" ||
    fail "precision --controllers: controllers '$pc', controller_index '$ci', table $(grep -c rk45 "$W/stdout") rk45 rows"
# the resolved controller is recorded: auto is ERKStep's own (default), a named one is recorded as such
"$CL" run "$W/good.ini" -o "$W/ctl.h5" --quiet --set integrator.method=vern98 --set integrator.controller=impgus >/dev/null 2>&1
"$CL" run "$W/good.ini" -o "$W/ctl2.h5" --quiet --set integrator.method=cvode_adams >/dev/null 2>&1
"$CL" run "$W/good.ini" -o "$W/ctl3.h5" --quiet --set integrator.method=vern98 >/dev/null 2>&1
c1=$("$CL" info "$W/ctl.h5" --attr config 2>&1 | grep -o "integrator.controller = [a-z]*")
c2=$("$CL" info "$W/ctl2.h5" --attr config 2>&1 | grep -o "integrator.controller = [a-z]*")
c3=$("$CL" info "$W/ctl3.h5" --attr config 2>&1 | grep -o "integrator.controller = [a-z]*")
[ "$c1" = "integrator.controller = impgus" ] && [ "$c2" = "integrator.controller = default" ] &&
    [ "$c3" = "integrator.controller = default" ] &&
    pass "the recorded configuration names the controller that ran ($c1; cvode: $c2)" ||
    fail "recorded controller: vern98 '$c1', cvode_adams '$c2'"

# A swept effect parameter keeps its unit in every dataset's first column.
"$CL" run "$P26" -o "$W/sweepunit.h5" --quiet --set effects.damping=on --set "effects.c1=[0.1, 0.2]" --set time.end=1 \
    > /dev/null 2>&1
# (info prints a string array on one line, a space inside an element as U+00B7)
"$CL" info "$W/sweepunit.h5" --attr /trajectory/units 2>/dev/null | grep -q "^N·m·s/rad s " &&
    pass "a swept effect parameter (effects.c1) has its unit N m s/rad (printed N·m·s/rad)" ||
    fail "swept effect parameter unit: $("$CL" info "$W/sweepunit.h5" --attr /trajectory/units 2>&1)"
# scripts/gnuplot/lib.gp reads that line back: one unit per column, its spaces restored (the axis labels)
lg=$(gnuplot -e "cl='$CL'; f='$W/sweepunit.h5'; load '$SRC/../scripts/gnuplot/lib.gp'" \
     -e "print unitof(f, '/trajectory', 'effects.c1') . '|' . unitof(f, '/trajectory', 'theta_dot') . '|' . tunit(f)" 2>&1)
[ "$lg" = "N m s/rad|rad/s| s" ] && pass "lib.gp: unitof gives 'N m s/rad' and 'rad/s', tunit ' s' on the sweep" ||
    fail "lib.gp on the sweep over effects.c1: unitof|unitof|tunit = '$lg' (want 'N m s/rad|rad/s| s')"

# A grid: the summary names every key and the shape, in the scene's order of the keys (the file gives
# [parameters] k before [initial] gamma; --set keeps a key's place); plot draws no one-key figure from it.
"$CL" run "$P26" -o "$W/grid.h5" --set "initial.gamma=[1.4, 2.5, 3.1]" --set "parameters.k=[30, 40]" --set time.end=1 \
    > "$W/stdout" 2>&1
grep -qF "sweep     parameters.k x initial.gamma = 2 x 3 = 6 members on" "$W/stdout" &&
    pass "run prints the grid: $(grep -F "sweep " "$W/stdout")" || fail "grid summary: $(cat "$W/stdout")"
"$CL" plot "$W/grid.h5" -o "$W/gridfig" >/dev/null 2>"$W/stderr"
rc=$?
[ "$rc" -eq 1 ] && grep -qF "no figure fits this file (it sweeps the grid parameters.k x initial.gamma" "$W/stderr" &&
    [ -z "$(ls "$W/gridfig" 2>/dev/null)" ] && pass "plot on a grid: exit 1, no figure: $(cat "$W/stderr")" ||
    fail "plot on a grid: exit $rc, $(cat "$W/stderr"), made: $(ls "$W/gridfig" 2>/dev/null)"

# The work W states its sign convention where it is written.
"$CL" run "$P26" -o "$W/work.h5" --quiet --set effects.damping=on --set output.work=on > /dev/null 2>&1
"$CL" info "$W/work.h5" --attr /trajectory/work 2>/dev/null | grep -q "damping removes energy, W < 0" &&
    pass "/trajectory states the sign of the work W" || fail "/trajectory lacks the work's sign convention"

# Where effects do work the energy changes: the columns and attributes call it the change, W is
# integrated by default (output.work = auto) and the balance E - E0 - W is the error, bounded like
# an energy drift: at most N steps x rtol x |E0| (each step's local error below rtol).
"$CL" run "$P26" -o "$W/damped.h5" --set effects.damping=on --set effects.drive=on --set time.end=10 \
    --set output.work=auto > "$W/stdout" 2>&1
cols=$("$CL" dump "$W/damped.h5" /trajectory 2>/dev/null | head -n 1)
[ "$cols" = "# t gamma gamma_dot theta theta_dot work energy energy_rel_change energy_balance_error" ] &&
    pass "damping and drive on: /trajectory has work, energy_rel_change and the balance" || fail "damped columns: $cols"
"$CL" info "$W/damped.h5" --attr max_energy_change > /dev/null 2>&1 &&
    ! "$CL" info "$W/damped.h5" --attr max_energy_error > /dev/null 2>&1 &&
    pass "damped run: max_energy_change, no max_energy_error" || fail "damped run: energy attributes"
bal=$("$CL" info "$W/damped.h5" --attr max_energy_balance_error 2>/dev/null)
steps=$("$CL" info "$W/damped.h5" --attr steps 2>/dev/null)
e0=$("$CL" info "$W/damped.h5" --attr energy_initial 2>/dev/null)
# N rtol |E0|: the balance's global error is at most the steps' local errors (rtol 1e-10 each) added up
awk -v b="$bal" -v n="$steps" -v e="$e0" 'BEGIN { exit !(b != "" && b + 0 <= n * 1e-10 * e) }' &&
    pass "damped run: balance $bal J <= N rtol |E0| = $steps x 1e-10 x $e0" || fail "damped balance $bal (N = $steps)"
grep -q "max |E - E0|/|E0| = .*(energy change: effects do work; not an error)" "$W/stdout" &&
    grep -q "balance   max |E - E0 - W| = .* the energy error" "$W/stdout" &&
    pass "damped run summary: the change is no error, the balance is" || fail "damped summary: $(cat "$W/stdout")"
"$CL" run "$P26" -o "$W/nowork.h5" --set effects.damping=on --set time.end=1 --set output.work=off > "$W/stdout" 2>&1
grep -q "balance   not measured (output.work = off)" "$W/stdout" && pass "output.work = off: the summary says no balance" ||
    fail "no-work summary: $(cat "$W/stdout")"
"$CL" run "$P26" -o "$W/cons.h5" --set time.end=1 --quiet > /dev/null 2>&1
cols=$("$CL" dump "$W/cons.h5" /trajectory 2>/dev/null | head -n 1)
[ "$cols" = "# t gamma gamma_dot theta theta_dot energy energy_rel_error" ] &&
    pass "conservative run: energy_rel_error, no work integrated" || fail "conservative columns: $cols"
expect_fail 2 "output.work: no non-conservative effect is on, so W = 0" run "$P26" --set output.work=on -o out.h5
expect_fail 2 "output.work: the work W cannot be integrated together with a Lyapunov analysis" run "$P26" \
    --set effects.damping=on --set output.work=on --set lyapunov.exponents=1 -o out.h5
# Relaxation: refused where there is no invariant or the method cannot; on, it keeps E and says so.
R="--set integrator.relaxation=on"
printf '[time]\nend = 1\n' > "$W/empty_ivp.ini"
expect_fail 2 "integrator.relaxation: effects.damping does work, so the energy is not conserved: relaxation needs an invariant (expected effects.damping = off)" \
    run "$P26" $R --set effects.damping=on -o out.h5
expect_fail 2 "integrator.relaxation: effects.drive does work" run "$P26" $R --set effects.drive=on -o out.h5
expect_fail 2 "integrator.relaxation: dop853 has a negative weight b_i, which relaxation cannot use (SUNDIALS refuses such tables; expected integrator.method = one of fehlberg78," \
    run "$P26" $R -o out.h5
expect_fail 2 "integrator.relaxation: cvode_bdf is a cvode method: relaxation is for ARKODE's explicit Runge-Kutta methods (expected integrator.method = one of fehlberg78," \
    run "$P26" $R --set integrator.method=cvode_bdf -o out.h5
expect_fail 2 "integrator.relaxation: gsl_rk8pd is a gsl method" run "$P26" $R --set integrator.method=gsl_rk8pd -o out.h5
expect_fail 2 "integrator.relaxation: system thesis_ivp has no energy function" \
    run "$W/empty_ivp.ini" --set system=thesis_ivp --set time.end=1 $R --set integrator.method=rk4 --set integrator.dt=0.1 -o out.h5
expect_fail 2 "integrator.relaxation: lyapunov.exponents cannot be combined with relaxation" \
    run "$P26" $R --set integrator.method=fehlberg78 --set lyapunov.exponents=1 -o out.h5
expect_fail 2 "integrator.relaxation: section.surface cannot be combined with relaxation" \
    run "$P26" $R --set integrator.method=fehlberg78 --set section.surface=gamma=0 -o out.h5
expect_fail 2 "integrator.relaxation: a stop at every output cannot be combined with relaxation" \
    run "$P26" $R --set integrator.method=fehlberg78 --set integrator.outputs=exact -o out.h5
"$CL" run "$P26" $R --set integrator.method=fehlberg78 --set integrator.rtol=1e-6 --set integrator.atol=1e-6 \
    --set time.end=20 --set integrator.max_steps=100000 -o "$W/relax.h5" > "$W/stdout" 2>&1
grep -q "^  outputs   relaxation at every step; outputs interpolated (Hermite degree 5) and projected onto E = E0" "$W/stdout" &&
    grep -q "^  relax     [0-9]* energy and [0-9]* gradient evaluations" "$W/stdout" &&
    [ "$("$CL" info "$W/relax.h5" --attr relaxation)" = 1 ] &&
    [ "$("$CL" info "$W/relax.h5" --attr relax_projections)" = 1000 ] &&
    # relaxation keeps E to its rounding, a few eps (test_relaxation: 1e-15 measured); 1e-13 = 450 eps
    awk -v d="$("$CL" info "$W/relax.h5" --attr max_energy_error)" 'BEGIN { exit !(d + 0 <= 1e-13) }' &&
    pass "relaxation run: summary, counters and max |dE/E0| = $("$CL" info "$W/relax.h5" --attr max_energy_error)" ||
    fail "relaxation run: $(cat "$W/stdout")"
expect_fail 2 "integrator.relaxation: a work-precision study runs its methods without relaxation" \
    precision "$P26" $R --set integrator.method=fehlberg78 --methods fehlberg78 --tols 1e-8 -o out.h5
"$CL" list | grep -q "^  ARKODE_FEHLBERG_13_7_8 .* yes   Fehlberg 8(7)" && "$CL" list | grep -q "^  dop853 .* both      -     " &&
    pass "list marks the methods relaxation can use" || fail "list: relax column"
"$CL" precision "$P26" --set effects.damping=on --set time.end=2 --methods rk45 --tols 1e-8 -o "$W/pd.h5" \
    > "$W/stdout" 2>&1
grep -q "|E-E0-W|$" "$W/stdout" && grep -q "every run integrates the work W too" "$W/stdout" &&
    pass "precision with damping reports the balance |E-E0-W|" || fail "precision damping: $(cat "$W/stdout")"
# ... and that balance is an error (N steps x rtol x |E0| at most), not the change of E (~1e-2 here)
awk -v e0="$("$CL" info "$W/damped.h5" --attr energy_initial)" '$1 == "rk45" && $2 == "1.0e-08" {
        n = $6 + 0; b = $NF + 0; ok = b > 0 && b <= n * 1e-8 * e0; found = 1 }
    END { exit !(found && ok) }' "$W/stdout" && pass "precision with damping: |E-E0-W| within N rtol |E0|" ||
    fail "precision damping balance: $(grep rk45 "$W/stdout")"
[ "$("$CL" info "$W/pd.h5" --attr /precision/columns | awk '{ print $12 }')" = max_energy_balance_error ] &&
    pass "precision file with damping: column max_energy_balance_error" ||
    fail "precision columns: $("$CL" info "$W/pd.h5" --attr /precision/columns)"
# The figures' accuracy phrase (lib.gp eacc): the energy error, or the balance where effects do work
ea=$(gnuplot -e "cl='$CL'; load '$SRC/../scripts/gnuplot/lib.gp'" -e "print eacc('$W/cons.h5')" 2>&1)
eb=$(gnuplot -e "cl='$CL'; load '$SRC/../scripts/gnuplot/lib.gp'" -e "print eacc('$W/damped.h5')" 2>&1)
case "$ea|$eb" in
    "max |ΔE/E_0| = "*"|max |E-E_0-W| = "*" J (effects do work: max |ΔE/E_0| = "*")") pass "lib.gp eacc: '$ea', '$eb'" ;;
    *) fail "lib.gp eacc: conservative '$ea', damped '$eb'" ;;
esac

# A stroboscopic section: the state once per drive period, into /section.
"$CL" run "$P26" -o "$W/strobe.h5" --set effects.drive=on --set effects.drive_omega=2 --set time.end=31.5 \
    --set "section.period=2*pi/drive_omega" --set output.trajectory=off > "$W/stdout" 2>&1
n=$("$CL" dump "$W/strobe.h5" /section 2>/dev/null | grep -vc "^#")
[ "$n" = 11 ] && grep -q "section   /section 11 records, stroboscopic" "$W/stdout" &&
    pass "stroboscopic section: 11 records in 31.5 s at T = pi" || fail "stroboscopic records: $n; $(cat "$W/stdout")"
expect_fail 2 "section.period: given together with section.surface (expected one kind of section" run "$P26" \
    --set "section.period=1" --set "section.surface=gamma = 0" -o out.h5
expect_fail 2 "section.period: '2*pi/drive_omega': drive_omega is a parameter of the effect drive, which is off" run \
    "$P26" --set "section.period=2*pi/drive_omega" -o out.h5
expect_fail 2 "section.phase: given without section.period" run "$P26" --set "section.phase=1" -o out.h5
expect_fail 2 "section.phase: '7' = 7 (expected a phase in [0, period) = [0, 6.283185307179586))" run "$P26" \
    --set "section.period=2*pi" --set "section.phase=7" -o out.h5
expect_fail 2 "section.period: with sweep member 1 (effects.drive_omega = 0), section.period '2*pi/drive_omega': value is not finite" \
    run "$P26" --set effects.drive=on --set "effects.drive_omega=[1, 0]" --set "section.period=2*pi/drive_omega" -o out.h5
expect_fail 2 "section.surface: 't' is the time, which a surface of section cannot use" run "$P26" \
    --set "section.surface=t = 0" -o out.h5

# The simple pendulum from the command line: listed; damping and drive (the drive with the spring
# pendulum's key names) run and keep E - E0 - W at the tolerance; the period between section
# crossings at phi0 = 0.2 is the exact 4 sqrt(r/g) K(sin(phi0/2)) (K by the AGM).
"$CL" list | grep -q "^  pendulum: damped driven simple pendulum" && "$CL" list | grep -q "state: phi \[rad\], phi_dot \[rad/s\]" &&
    pass "list shows the pendulum and its state" || fail "list lacks the pendulum"
printf 'system = pendulum\n[parameters]\nm = 2.385\nr = 0.7\n[initial]\nphi = 1\n[effects]\ndamping = on\nc = 0.3\ndrive = on\ndrive_amplitude = 2\ndrive_omega = 2.1\n[output]\nwork = on\n[time]\nend = 20\nsamples = 201\n' > "$W/pend.ini"
if "$CL" run "$W/pend.ini" -o "$W/pend.h5" --quiet > "$W/stdout" 2>&1; then
    cols=$("$CL" info "$W/pend.h5" --attr /trajectory/columns)
    bal=$("$CL" info "$W/pend.h5" --attr max_energy_balance_error)
    [ "$("$CL" info "$W/pend.h5" --attr system)" = pendulum ] &&
        [ "$cols" = "t phi phi_dot work energy energy_rel_change energy_balance_error" ] &&
        # the default rtol 1e-10 over 20 s of a damped driven orbit: C rtol with C < 100 (test_energy's bound)
        awk -v b="$bal" 'BEGIN { exit !(b < 1e-8) }' &&
        pass "system = pendulum with damping and drive runs: $cols; max |E - E0 - W| = $bal J" ||
        fail "pendulum with damping and drive: system $("$CL" info "$W/pend.h5" --attr system), columns '$cols', balance $bal"
else
    fail "system = pendulum with damping and drive: $(cat "$W/stdout")"
fi
printf 'system = pendulum\n[parameters]\nr = 0.7\ng = 3.71\n[section]\nsurface = phi = 0\ndirection = up\n[integrator]\nrtol = 1e-12\natol = 1e-12\n[time]\nend = 30\n' > "$W/pendsec.ini"
if "$CL" run "$W/pendsec.ini" -o "$W/pendsec.h5" --quiet > "$W/stdout" 2>&1 &&
    "$CL" dump "$W/pendsec.h5" /section > "$W/pendsec.txt" 2>&1; then
    res=$(awk '!/^#/ { if (n == 0) t0 = $1; t1 = $1; n++ }
        END { k = sin(0.1); a = 1; b = sqrt(1 - k * k)
              for (i = 0; i < 8; i++) { c = (a + b) / 2; b = sqrt(a * b); a = c }
              T = 4 * sqrt(0.7 / 3.71) * 3.14159265358979324 / (2 * a); Tm = (t1 - t0) / (n - 1)
              printf "%d crossings: %.12g s, exact %.12g s, rel. difference %.1e ", n, Tm, T, (Tm - T) / T
              print (n >= 5 && (Tm - T) / T < 1e-9 && (T - Tm) / T < 1e-9) }' "$W/pendsec.txt")
    [ "${res##* }" = 1 ] && pass "pendulum phi0 = 0.2: the period between section crossings is 4 sqrt(r/g) K(sin(phi0/2)): ${res% *}" ||
        fail "pendulum section period: $res"
else
    fail "pendulum section run: $(cat "$W/stdout" "$W/pendsec.txt" 2>/dev/null)"
fi

# Symplectic (SPRK) methods: the messages of what they cannot do, and one run of each kind.
expect_fail 2 "integrator.method: effects.damping makes the velocity equation depend on the velocities, so the system is not separable: symplectic methods need H = T(v) + V(t, q)" \
    run "$W/good.ini" -o "$W/out.h5" --set integrator.method=leapfrog --set integrator.dt=0.01 --set effects.damping=on
expect_fail 2 "(expected effects.damping = off or a non-SPRK method)" \
    run "$W/good.ini" -o "$W/out.h5" --set integrator.method=leapfrog --set integrator.dt=0.01 --set effects.damping=on
printf 'system = thesis_ivp\n[time]\nstart = 1\nend = 3\n' > "$W/ivp.ini"
expect_fail 2 "integrator.method: system thesis_ivp is one first-order equation, without positions and velocities, so it is not separable" \
    run "$W/ivp.ini" -o "$W/out.h5" --set integrator.method=yoshida6 --set integrator.dt=0.01
expect_fail 2 "integrator.dt: method ARKODE_SPRK_MCLACHLAN_4_4 is symplectic: SPRK methods are fixed-step, they have no error estimate to adapt the step with (expected integrator.dt > 0)" \
    run "$W/good.ini" -o "$W/out.h5" --set integrator.method=mclachlan4 --set integrator.dt=0
expect_fail 2 "integrator.compensated: only SPRK (symplectic) methods have compensated sums, not dop853 (expected integrator.compensated = off or an ARKODE_SPRK_* method)" \
    run "$W/good.ini" -o "$W/out.h5" --set integrator.method=dop853 --set integrator.compensated=on
expect_fail 2 "output.work: the work W cannot be integrated by the symplectic method ARKODE_SPRK_LEAPFROG_2_2" \
    run "$W/good.ini" -o "$W/out.h5" --set integrator.method=leapfrog --set integrator.dt=0.01 --set effects.drive=on --set output.work=on
# the drive keeps the system separable (V depends on t); output.work = auto resolves to off
if "$CL" run "$W/good.ini" -o "$W/sprk.h5" --set integrator.method=leapfrog --set integrator.dt=0.01 --set effects.drive=on \
    --set effects.gravity=on --set integrator.compensated=on > "$W/stdout" 2>&1 &&
    "$CL" info "$W/sprk.h5" > "$W/info.txt" 2>&1 && ! grep -q '\bW\b' "$W/info.txt" &&
    grep -q "arkode_sprk" "$W/stdout" && grep -q "compensated sums" "$W/stdout"; then
    pass "leapfrog with gravity and the drive, compensated sums: runs, no work W integrated (output.work = auto = off)"
else
    fail "leapfrog with gravity and the drive: $(cat "$W/stdout" "$W/info.txt" 2>/dev/null)"
fi
"$CL" list > "$W/list.txt" 2>&1
grep -q "ARKODE_SPRK_SOFRONIOU_10_36 *sofroniou10 *arkode_sprk *10 " "$W/list.txt" && pass "list shows the SPRK tables (engine arkode_sprk, order)" ||
    fail "list lacks the SPRK tables: $(grep SPRK "$W/list.txt")"

# A precision study runs a method with relaxation as NAME+relaxation: its energy error is round-off
# (<= 1e-13 over 50 s, the relaxation tests' bound), the plain method's is not; a method or a scene
# relaxation cannot use is refused before any work.
"$CL" precision "$P26" --set time.end=50 --methods fehlberg78,fehlberg78+relaxation --tols 1e-6 --repeat 1 \
    -o "$W/prelax.h5" > "$W/stdout" 2>&1
awk '$1 == "fehlberg78" { plain = $NF + 0 } $1 == "fehlberg78+relaxation" { rel = $NF + 0; found = 1 }
    END { exit !(found && rel <= 1e-13 && plain > 1e-9) }' "$W/stdout" &&
    [ "$("$CL" info "$W/prelax.h5" --attr /precision/methods)" = "fehlberg78 fehlberg78+relaxation" ] &&
    pass "precision: fehlberg78+relaxation keeps |dE/E0| <= 1e-13, the plain method does not" ||
    fail "precision with relaxation: $(grep fehlberg78 "$W/stdout")"
expect_fail 2 "precision: --methods: dop853+relaxation: this method cannot use relaxation" precision "$P26" \
    --methods dop853+relaxation --tols 1e-6 -o out.h5
expect_fail 2 "precision: --methods: fehlberg78+relaxation: the scene's energy is not conserved" precision "$P26" \
    --set effects.damping=on --methods fehlberg78+relaxation --tols 1e-6 -o out.h5

# A system written in the scene is compiled once: the generated C depends on the equations alone (not on
# GiNaC's hash order, which changes with the address layout of each process), so three runs with one
# cache leave one entry and give byte-identical crossings.
UL=$SRC/../bench/lagrangian_fig3_8.ini
mkdir -p "$W/ucache"
for i in 1 2 3; do
    XDG_CACHE_HOME=$W/ucache "$CL" run "$UL" --set time.end=30 -o "$W/user$i.h5" --quiet > "$W/stdout" 2>&1 &&
        "$CL" dump "$W/user$i.h5" /section > "$W/user$i.txt" 2>&1
done
nc=$(ls "$W/ucache/chaoslab" 2>/dev/null | grep -c '\.c$')
if [ "$nc" -eq 1 ] && [ -s "$W/user1.txt" ] && cmp -s "$W/user1.txt" "$W/user2.txt" && cmp -s "$W/user1.txt" "$W/user3.txt"; then
    pass "system = lagrangian: three runs, one cache entry, identical crossings"
else
    fail "system = lagrangian: $nc cache entries after three runs (want 1), crossings identical: $(cmp "$W/user1.txt" "$W/user2.txt" 2>&1; cmp "$W/user1.txt" "$W/user3.txt" 2>&1)"
fi

# lyapunov.history = off: no /lyapunov_history, the same /lyapunov
LS=$SRC/../data/scenes/fig3_6_mle_sweep.ini
if "$CL" run "$LS" --set time.end=20 -o "$W/hist_on.h5" --quiet && \
   "$CL" run "$LS" --set time.end=20 --set lyapunov.history=off -o "$W/hist_off.h5" --quiet; then
    "$CL" dump "$W/hist_on.h5" /lyapunov > "$W/lyap_on.txt"; "$CL" dump "$W/hist_off.h5" /lyapunov > "$W/lyap_off.txt"
    if "$CL" info "$W/hist_on.h5" | grep -q "^  /lyapunov_history " && ! "$CL" info "$W/hist_off.h5" | grep -q "^  /lyapunov_history " && \
       cmp -s "$W/lyap_on.txt" "$W/lyap_off.txt"; then
        pass "lyapunov.history = off: no /lyapunov_history, /lyapunov unchanged"
    else
        fail "lyapunov.history = off: /lyapunov_history still written or /lyapunov changed"
    fi
else
    fail "lyapunov.history runs failed"
fi

echo "$fails failure(s)"
[ "$fails" -eq 0 ]
