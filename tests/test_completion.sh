#!/bin/bash
# test_completion.sh CHAOSLAB SRCDIR - data/completion/chaoslab.bash in plain bash (no bash-completion
# loaded): sourced, it registers _chaoslab for chaoslab; called as bash would (COMP_LINE, COMP_POINT,
# COMP_WORDS, COMP_CWORD), it offers the commands of `chaoslab --help`, a command's options, scene
# files for run and result files for info, the scene keys after --set (GROUP.KEY=, with the system
# keys of the scene on the line, else spring_pendulum's), the methods after integrator.method= and
# in precision's --methods list, the datasets of the file after `dump FILE`. COMP_WORDBREAKS holds
# '=' as in bash: what comes after integrator.method= is offered without it.
set -u
CL=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
SRC=$(cd "$2" && pwd)
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
fails=0
pass() { printf 'PASS: %s\n' "$*"; }
fail() { printf 'FAIL: %s\n' "$*"; fails=$((fails + 1)); }
cd "$W" || exit 1
export XDG_CACHE_HOME=$W/cache

cat > small.ini <<'EOS'
[time]
end = 1
samples = 11
EOS
cat > pend.ini <<'EOS'
system = pendulum
[time]
end = 1
EOS
"$CL" run small.ini -o small.h5 --quiet || fail "the small run failed"
mkdir sub
: > notes.txt

# COMPREPLY for the line $1 (cursor at its end), one word a line, from a fresh plain bash (the
# sanitizers' options pass through: without the leak suppressions a sanitized binary's exit
# report would replace what it printed).
comp() {
    env -i PATH="$PATH" HOME="$W" XDG_CACHE_HOME="$W/cache" LINE="$1" SCRIPT="$SRC/data/completion/chaoslab.bash" \
        ${ASAN_OPTIONS+ASAN_OPTIONS="$ASAN_OPTIONS"} ${LSAN_OPTIONS+LSAN_OPTIONS="$LSAN_OPTIONS"} \
        ${UBSAN_OPTIONS+UBSAN_OPTIONS="$UBSAN_OPTIONS"} \
        bash --norc --noprofile -c '
        . "$SCRIPT" || exit 3
        declare -F _init_completion _filedir >/dev/null && { echo "bash-completion is loaded" >&2; exit 3; }
        COMP_LINE=$LINE; COMP_POINT=${#LINE}
        read -ra COMP_WORDS <<<"$LINE"; [[ $LINE == *" " ]] && COMP_WORDS+=("")
        COMP_CWORD=$((${#COMP_WORDS[@]} - 1))
        _chaoslab || exit 4
        printf "%s\n" "${COMPREPLY[@]}"' | sort
}
# has LINE WORD...: every WORD is offered; only LINE WORD...: exactly these are offered.
has() {
    local line=$1 got w; shift
    got=$(comp "$line")
    for w in "$@"; do
        grep -qxF -- "$w" <<<"$got" || { fail "'$line' offers no $w (got: $(echo $got))"; return; }
    done
    pass "'$line' -> $*"
}
only() {
    local line=$1 got want; shift
    got=$(comp "$line" | tr '\n' ' ')
    want=$(printf '%s\n' "$@" | sort | tr '\n' ' ')
    [ "$got" = "$want" ] && pass "'$line' -> $*" || fail "'$line': got '$got', want '$want'"
}
P=$CL

[ "$(bash --norc -c ". '$SRC/data/completion/chaoslab.bash' && complete -p chaoslab")" = "complete -F _chaoslab chaoslab" ] &&
    pass "sourcing registers complete -F _chaoslab chaoslab" || fail "complete -p chaoslab"
only "$P r" run
cmds=$("$CL" --help | sed -n '/^commands:/,/^$/s/^  \([a-z]*\) .*/\1/p')
only "$P " $cmds
has "$P --h" --help
has "$P run small.ini --th" --threads
only "$P animate small.h5 --f" --frames --fps --from
only "$P run s" small.ini sub/
only "$P info " small.h5 sub/
has "$P run small.ini --set integrator.m" integrator.method=
only "$P run small.ini --set integrator.method=vern" vern98 verner65 verner76 verner98
# the tables ARKODE ships beside chaoslab's own by the same method are offered by their arkode_ names
only "$P run small.ini --set integrator.method=arkode_" arkode_heun_euler arkode_verner98 arkode_euler
got=$(comp "$P run small.ini --set integrator.method=")
nbad=0
for m in $got; do "$CL" list | grep -qw -- "$m" || nbad=$((nbad + 1)); done
[ -n "$got" ] && [ "$nbad" = 0 ] && pass "after integrator.method= every word is a method of chaoslab list ($(echo "$got" | wc -l))" ||
    fail "integrator.method=: $nbad words not in chaoslab list"
# Every name of `chaoslab list`'s method table is offered: the names, the aliases and the former
# names (the "alias of" rows), each accepted by integrator.method (cvode_bdf, which the stiffness
# hint names, as much as bdf).
"$CL" list | sed -n '/^methods (/,/^  ("both"/p' | sed '1,2d;$d' |
    awk '$2 == "alias" && $3 == "of" { print $1; next } { print $1; if ($2 != "-") print $2 }' | sort -u > listed
missing=$(printf '%s\n' "$got" | sort -u | comm -23 listed -)
[ "$(wc -l < listed)" -ge 60 ] && grep -qx cvode_bdf listed && grep -qx verner98 listed && [ -z "$missing" ] &&
    pass "after integrator.method= every name, alias and former name of chaoslab list ($(wc -l < listed))" ||
    fail "integrator.method= does not offer $(echo $missing) ($(wc -l < listed) names listed)"
has "$P run small.ini --set=integrator.out" integrator.outputs=
only "$P run small.ini --set integrator.outputs=" auto exact interpolate
has "$P run small.ini --set system=" spring_pendulum pendulum lagrangian ode
has "$P precision small.ini --methods vern98,dop" vern98,dop853
# The system keys: of the scene on the line, else spring_pendulum's.
pk=$("$CL" show pend.ini | sed -n 's/^  \(parameters\.[A-Za-z0-9_]*\) .*/\1=/p')
[ -n "$pk" ] && only "$P run pend.ini --set parameters." $pk
sk=$("$CL" show small.ini | sed -n 's/^  \(parameters\.[A-Za-z0-9_]*\) .*/\1=/p')
only "$P run --set parameters." $sk
[ "$pk" != "$sk" ] && pass "the pendulum's parameters differ from spring_pendulum's" || fail "same parameters"
has "$P show pend.ini --set initial." $("$CL" show pend.ini | sed -n 's/^  \(initial\.[A-Za-z0-9_]*\) .*/\1=/p')
# The datasets of the file after dump FILE.
only "$P dump small.h5 /tr" /trajectory
has "$P dump small.h5 " $("$CL" info small.h5 | sed -n 's|^  \(/[a-z_]*\) .*|\1|p')
only "$P dump small.h5 /trajectory " 
only "$P dump -x" 

[ "$fails" = 0 ] && echo "test_completion: all passed" || echo "test_completion: $fails failed"
exit "$fails"
