#!/bin/sh
# test_build_sundials.sh SOURCE_DIR - dev/build-sundials, run in a scratch copy against a
# mirror that refuses connections, fails with one line on stderr that says what to do, exit 1,
# and leaves /etc/apt alone (no file of its own there).
set -u
SRC=$(cd "$1" && pwd)
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
fails=0
mkdir -p "$W/dev"
cp "$SRC/dev/build-sundials" "$W/dev/"
before=$(ls /etc/apt/sources.list.d 2>/dev/null | sort | tr '\n' ' ')
CHAOSLAB_DEBIAN_MIRROR=http://127.0.0.1:9/debian sh "$W/dev/build-sundials" > "$W/out" 2> "$W/err"
rc=$?
after=$(ls /etc/apt/sources.list.d 2>/dev/null | sort | tr '\n' ' ')
if [ "$rc" -eq 1 ] && [ "$(wc -l < "$W/err")" -eq 1 ] && [ ! -s "$W/out" ] &&
    grep -q "^build-sundials: cannot read the package lists of http://127.0.0.1:9/debian trixie; chaoslab needs SUNDIALS 7.x built from Debian 13's source package (see .*/build/sundials/log; rerun dev/build-sundials once http://127.0.0.1:9/debian is reachable)$" "$W/err"; then
    echo "PASS: an unreachable mirror: exit 1, one line: $(cat "$W/err")"
else
    echo "FAIL: unreachable mirror: exit $rc, stdout '$(cat "$W/out")', stderr '$(cat "$W/err")'"
    fails=$((fails + 1))
fi
if [ "$before" = "$after" ]; then
    echo "PASS: /etc/apt/sources.list.d unchanged ($before)"
else
    echo "FAIL: /etc/apt/sources.list.d changed: '$before' -> '$after'"
    fails=$((fails + 1))
fi
[ -f "$W/build/sundials/apt/sources.list" ] && grep -q "^deb-src .* http://127.0.0.1:9/debian trixie main$" "$W/build/sundials/apt/sources.list" &&
    echo "PASS: the private sources list names trixie's deb-src" || { echo "FAIL: no private sources list"; fails=$((fails + 1)); }
# the real build is a silent no-op once built
if out=$(sh "$SRC/dev/build-sundials" 2>&1) && [ -z "$out" ]; then
    echo "PASS: build-sundials is a silent no-op when built"
else
    echo "FAIL: build-sundials when built: '$out'"
    fails=$((fails + 1))
fi
echo "$fails failure(s)"
[ "$fails" -eq 0 ]
