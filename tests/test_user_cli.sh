#!/bin/sh
# test_user_cli.sh CHAOSLAB SOURCE_DIR - systems written in a scene, on the command line:
# a right-hand side that becomes undefined stops the run (exit 1, time and state in the message,
# the computed part kept in OUT.incomplete.h5 without a NaN or Inf); a scene can never run code
# (names that are not plain identifiers, C keywords and libm names are refused before anything is
# compiled); the code cache is private (0700), and an entry whose .c or .so was changed is rebuilt,
# never loaded; a cache directory of another user is refused; a world-writable XDG_CACHE_HOME is
# used through a private subdirectory; without HOME and XDG_CACHE_HOME a private temporary
# directory is used and removed.
. "$(dirname "$0")/lib.sh" # its trap is replaced below
SRC=$(cd "$2" && pwd)
trap 'rm -rf "$W"; rm -f /tmp/pwned.chaoslab' EXIT
export XDG_CACHE_HOME="$W/xdg"
C="$XDG_CACHE_HOME/chaoslab"
cd "$W" || exit 1

# One line of the summary: the code line says how the system's code was made.
code_line() { grep '^  code ' "$W/stdout" | head -1; }

# ---- a right-hand side that becomes undefined ----
no_nonfinite() { # no_nonfinite FILE DATASET: every number of the dataset is finite
    "$CL" dump "$1" "$2" > "$W/dump.txt" 2>&1 && [ -s "$W/dump.txt" ] && ! grep -qiE 'nan|inf' "$W/dump.txt"
}
stops() { # stops NAME MESSAGE-PART SCENE-TEXT: exit 1, message, NAME.incomplete.h5 finite, no NAME.h5
    name=$1; want=$2
    printf '%s\n' "$3" > "$W/$name.ini"
    "$CL" run "$W/$name.ini" -o "$W/$name.h5" >"$W/stdout" 2>"$W/stderr"
    rc=$?
    msg=$(cat "$W/stderr")
    if [ "$rc" -ne 1 ]; then
        fail "$name: exit $rc (want 1): $msg"
    elif ! printf '%s' "$msg" | grep -qF -- "$want"; then
        fail "$name: message '$msg' lacks '$want'"
    elif [ -e "$W/$name.h5" ] || [ ! -f "$W/$name.incomplete.h5" ]; then
        fail "$name: want $name.incomplete.h5 and no $name.h5: $(ls "$W")"
    elif ! no_nonfinite "$W/$name.incomplete.h5" /trajectory; then
        fail "$name: /trajectory of $name.incomplete.h5 is empty or has a NaN or Inf: $(head -c 300 "$W/dump.txt")"
    elif [ "$("$CL" dump "$W/$name.incomplete.h5" /trajectory | wc -l)" -lt 5 ]; then
        fail "$name: the rows computed before the failure are not kept"
    else
        pass "$name: exit 1, rows kept and finite: $msg"
    fi
}
stops ode_sqrt "ode is singular at t = 1.0000" "system = ode
[equations]
x = -1
y = sqrt(x)
[initial]
x = 1
y = 0
[time]
end = 3
samples = 31"
grep -qE '\(x = -[0-9.e-]+, y = 0\.666666' "$W/stderr" && pass "the message gives the state where sqrt(x) failed" ||
    fail "no state in the message: $(cat "$W/stderr")"
stops ode_log "ode is singular at t = 1.0000" "system = ode
[equations]
x = -1
y = log(x)
[initial]
x = 1
y = 0
[time]
end = 3
samples = 31"
# x' = -1/x runs into its pole at t = x0^2/2 = 0.5 without f ever being non-finite: the steps shrink
# to the resolution of t and the run stops there (not after the whole step budget of 1e8 steps)
stops ode_pole "the step fell to the resolution of t" "system = ode
[equations]
x = -1/x
[initial]
x = 1
[time]
end = 1
samples = 101"
grep -q 'at t = 0.4999999' "$W/stderr" && pass "the pole is met at t = 0.4999999...: $(head -c 120 "$W/stderr")" ||
    fail "the pole of x' = -1/x (t = 0.5) not where the run stopped: $(cat "$W/stderr")"
# M = [[1, t], [t, 1]] is singular at t = 1 and not positive definite after; at rest the
# accelerations are 0 before, so the run reaches t = 1 exactly
stops lagrangian_singular_M "lagrangian is singular at t = 1 (a = 1, a_dot = 0, b = 0, b_dot = 0)" "system = lagrangian
[lagrangian]
coordinates = a, b
L = 0.5*a_dot^2 + 0.5*b_dot^2 + t*a_dot*b_dot
[initial]
a = 1
b = 0
[time]
end = 3
samples = 31"

# ---- names that could be read as code ----
rm -rf "$XDG_CACHE_HOME"
refused() { # refused WHAT MESSAGE-PART SCENE-TEXT [--set ...]: exit 2, nothing compiled
    what=$1; want=$2; text=$3; shift 3
    printf '%s\n' "$text" > "$W/name.ini"
    "$CL" run "$W/name.ini" -o "$W/name.h5" "$@" >"$W/stdout" 2>"$W/stderr"
    rc=$?
    if [ "$rc" -ne 2 ]; then
        fail "$what: exit $rc (want 2): $(cat "$W/stderr")"
    elif ! grep -qF -- "$want" "$W/stderr"; then
        fail "$what: message '$(cat "$W/stderr")' lacks '$want'"
    elif [ -e /tmp/pwned.chaoslab ] || [ -e "$W/name.h5" ]; then
        fail "$what: something ran or was written"
    elif [ -n "$(ls -A "$C" 2>/dev/null)" ]; then
        fail "$what: the cache has files: $(ls "$C")"
    else
        pass "$what: exit 2, nothing compiled: $(cat "$W/stderr")"
    fi
}
EVIL='x); system("touch /tmp/pwned.chaoslab'
ODE='system = ode
[equations]
x = v
v = -x
[initial]
x = 1
v = 0
[time]
end = 1'
refused "a coordinate named like code" "lagrangian.coordinates: 'x); system(\"touch" "system = lagrangian
[lagrangian]
coordinates = $EVIL
L = 0.5*x_dot^2
[initial]
x = 1
[time]
end = 1"
refused "a parameter named like code (--set)" "is not a name" "$ODE" --set "parameters.$EVIL=1"
refused "a parameter named like code (scene)" "" "$ODE
[parameters]
$EVIL = 1"
refused "a state variable named like code" "" "system = ode
[equations]
$EVIL = 1
[initial]
x = 1
[time]
end = 1"
refused "a coordinate named int" "lagrangian.coordinates: 'int' is reserved" "system = lagrangian
[lagrangian]
coordinates = int
L = 0.5*int_dot^2
[initial]
int = 1
[time]
end = 1"
refused "a parameter named pow" "parameters.pow: 'pow' is reserved" "$ODE
[parameters]
pow = 2"
refused "a state variable named exit" "equations.exit: 'exit' is reserved" "system = ode
[equations]
exit = 1
[initial]
exit = 0
[time]
end = 1"
refused "an effect parameter named cl_u_rhs" "'cl_u_rhs' is reserved" "$ODE
[effect.push]
v = cl_u_rhs
[effects]
push = on
cl_u_rhs = 1"

# ---- the cache ----
SCENE="$SRC/data/scenes/lagrangian_spring_pendulum.ini"
rm -rf "$XDG_CACHE_HOME"
"$CL" run "$SCENE" -o "$W/ref.h5" --set time.end=5 >"$W/stdout" 2>"$W/stderr"
rc=$?
code_line | grep -q "compiled by" && [ "$rc" -eq 0 ] && pass "first run compiles: $(code_line)" ||
    fail "first run (exit $rc): $(cat "$W/stderr") $(code_line)"
[ "$(stat -c %a "$XDG_CACHE_HOME")" = 700 ] && [ "$(stat -c %a "$C")" = 700 ] &&
    pass "the cache directory and its parent are made with mode 0700" ||
    fail "cache modes $(stat -c %a "$XDG_CACHE_HOME") $(stat -c %a "$C")"
"$CL" dump "$W/ref.h5" /trajectory > "$W/ref.txt"
key=$(ls "$C" | sed -n 's/\.so$//p')
[ "$(ls "$C" | wc -l)" -eq 2 ] && [ "$(sha256sum < "$C/$key.c" | cut -c1-64)" = "$key" ] &&
    pass "one entry, KEY.c hashes to KEY" || fail "cache: $(ls "$C")"
"$CL" run "$SCENE" -o "$W/again.h5" --set time.end=5 >"$W/stdout" 2>&1
code_line | grep -q "from the cache ($key.so)" && pass "the second run loads the entry: $(code_line)" ||
    fail "second run: $(code_line)"
"$CL" dump "$W/again.h5" /trajectory | cmp -s - "$W/ref.txt" && pass "compiled and cached code give the same bits" ||
    fail "cached code gives other numbers"

# The C text is a function of the scene alone (GiNaC's own term order follows load addresses):
# every run of the same scene, each a fresh process, finds the one entry.
same=0
for i in 1 2 3 4 5 6; do
    "$CL" run "$SCENE" -o "$W/det.h5" --set time.end=1 --set effects.gravity=on --set effects.damping=on \
        --set effects.drive=on >"$W/stdout" 2>&1
    [ "$i" -gt 1 ] && code_line | grep -q "from the cache" && same=$((same + 1))
done
[ "$same" -eq 5 ] && pass "six runs with all effects on: one cache entry, loaded by runs 2-6" ||
    fail "the generated C differs between runs of one scene ($same of 5 runs found the entry)"

rerun_rebuilds() { # rerun_rebuilds WHAT: the run compiles anew and gives the reference numbers
    "$CL" run "$SCENE" -o "$W/re.h5" --set time.end=5 >"$W/stdout" 2>"$W/stderr"
    rc=$?
    if [ "$rc" -ne 0 ] || ! code_line | grep -q "compiled by"; then
        fail "$1: exit $rc, $(code_line) $(cat "$W/stderr")"
    elif ! "$CL" dump "$W/re.h5" /trajectory | cmp -s - "$W/ref.txt"; then
        fail "$1: the numbers changed"
    elif [ "$(sha256sum < "$C/$key.c" | cut -c1-64)" != "$key" ]; then
        fail "$1: the entry was not rewritten"
    else
        pass "$1: rebuilt, not loaded; the numbers are the reference's"
    fi
}
# an edited .c (it no longer hashes to its name), its .so made from it
printf '/* edited */\n' >> "$C/$key.c"
rerun_rebuilds "an entry whose .c was edited"
# the .so of another system put in its place (its functions return other values)
printf '%s\n' "$ODE" > "$W/other.ini"
"$CL" run "$W/other.ini" -o "$W/other.h5" >/dev/null 2>&1
other=$(ls "$C" | sed -n 's/\.so$//p' | grep -v "$key" | head -1)
[ -n "$other" ] && cp "$C/$other.so" "$C/$key.so"
cmp -s "$C/$other.so" "$C/$key.so" && rerun_rebuilds "an entry whose .so is another entry's" ||
    fail "could not replace $key.so by another entry's .so"
# an entry writable by others, or a symlink, is not trusted either
chmod 666 "$C/$key.so"
rerun_rebuilds "an entry whose .so is writable by others"
mv "$C/$key.so" "$W/moved.so" && ln -s "$W/moved.so" "$C/$key.so"
rerun_rebuilds "an entry whose .so is a symbolic link"
[ ! -L "$C/$key.so" ] && pass "the symbolic link was replaced by a file" || fail "the symbolic link is still there"

# a cache directory of another user: refused (as root: chown nobody)
if [ "$(id -u)" -eq 0 ] && id nobody >/dev/null 2>&1; then
    chown -R nobody "$C"
    before=$(ls -la "$C" | md5sum)
    "$CL" run "$SCENE" -o "$W/nobody.h5" --set time.end=5 >"$W/stdout" 2>"$W/stderr"
    rc=$?
    if [ "$rc" -eq 0 ] || ! grep -q "belongs to another user" "$W/stderr" || [ -e "$W/nobody.h5" ]; then
        fail "a cache of another user: exit $rc: $(cat "$W/stderr")"
    elif [ "$(ls -la "$C" | md5sum)" != "$before" ]; then
        fail "a cache of another user was changed"
    else
        pass "a cache directory of another user is refused: $(cat "$W/stderr")"
    fi
    chown -R root "$C"
else
    echo "SKIP: a cache of another user (needs root)"
fi
# a cache directory that is a symbolic link to another directory: refused
mkdir "$W/elsewhere" && rm -rf "$C" && ln -s "$W/elsewhere" "$C"
"$CL" run "$SCENE" -o "$W/link.h5" --set time.end=5 >"$W/stdout" 2>"$W/stderr"
[ $? -ne 0 ] && grep -q "is not a directory" "$W/stderr" && [ -z "$(ls -A "$W/elsewhere")" ] &&
    pass "a cache directory that is a symbolic link is refused: $(cat "$W/stderr")" ||
    fail "symbolic link cache: $(cat "$W/stderr") $(ls "$W/elsewhere")"
rm -f "$C"

# XDG_CACHE_HOME world-writable (as /tmp is): the cache is a private subdirectory of it
mkdir "$W/pub" && chmod 1777 "$W/pub"
XDG_CACHE_HOME="$W/pub" "$CL" run "$SCENE" -o "$W/pub.h5" --set time.end=5 >"$W/stdout" 2>"$W/stderr"
rc=$?
[ "$rc" -eq 0 ] && [ "$(stat -c %a "$W/pub/chaoslab")" = 700 ] && [ "$(stat -c %a "$W/pub")" = 1777 ] &&
    "$CL" dump "$W/pub.h5" /trajectory | cmp -s - "$W/ref.txt" &&
    pass "XDG_CACHE_HOME world-writable: works through $W/pub/chaoslab, mode 700" ||
    fail "XDG_CACHE_HOME world-writable: exit $rc $(cat "$W/stderr") $(stat -c %a "$W/pub/chaoslab")"

# neither HOME nor XDG_CACHE_HOME: a private temporary directory, removed after
mkdir "$W/tmp"
env -u HOME -u XDG_CACHE_HOME TMPDIR="$W/tmp" "$CL" run "$SCENE" -o "$W/nohome.h5" --set time.end=5 \
    >"$W/stdout" 2>"$W/stderr"
rc=$?
[ "$rc" -eq 0 ] && code_line | grep -q "compiled by" && [ -z "$(ls -A "$W/tmp")" ] &&
    "$CL" dump "$W/nohome.h5" /trajectory | cmp -s - "$W/ref.txt" &&
    pass "without HOME and XDG_CACHE_HOME: compiled in a private temporary directory, removed after" ||
    fail "without HOME: exit $rc $(cat "$W/stderr") left: $(ls -A "$W/tmp")"

echo "$fails failure(s)"
[ "$fails" -eq 0 ]
