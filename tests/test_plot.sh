#!/bin/sh
# test_plot.sh CHAOSLAB TESTS_DIR - the figures: every gnuplot script in scripts/ refuses a chaoslab
# binary that does not run (exit 1, one message naming the script and cl, not the file).
set -u
CL=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
SRC=$(cd "$2" && pwd)
SCRIPTS=$SRC/../scripts
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
fails=0
pass() { echo "PASS: $*"; }
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

# A result file the scripts could read, so that only cl is wrong.
printf '[initial]\ngamma = 1.82\n[time]\nend = 1\nsamples = 11\n' > "$W/run.ini"
"$CL" run "$W/run.ini" -o "$W/run.h5" --quiet > /dev/null 2>&1 || fail "the small run for the cl= checks"

# ---- a wrong cl=: every script says it cannot run the binary, and exits 1 ----
for s in "$SCRIPTS"/*.gp; do
    name=$(basename "$s")
    [ "$name" = lib.gp ] && continue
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

echo "$fails failure(s)"
[ "$fails" -eq 0 ]
