#!/bin/sh
# test_uninstall.sh SOURCE_DIR - scripts/uninstall on a scratch prefix whose manifest lists, besides
# regular files it installed, what it must never remove: a planted symbolic link (to a file outside
# the prefix), a file reached through a linked directory, paths outside the prefix (absolute, and
# climbing out with ..), a FIFO and a directory. Only the listed regular files under the prefix go,
# each named; everything else stays and is named with its reason (exit 1, the manifest kept); files
# it did not list stay; with the hostile entries gone a second run removes the rest (exit 0) and the
# data directory's empty folders. test_install runs the installed copy on a real install.
set -u
U=$(cd "$1" && pwd)/scripts/uninstall
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
pass() { echo "PASS: $*"; }
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

P=$T/prefix
O=$T/outside
mkdir -p "$P/bin" "$P/share/chaoslab/scenes" "$P/share/chaoslab/scripts" "$P/share/man/man1" "$O/dir"
for f in bin/chaoslab share/chaoslab/scenes/a.ini share/chaoslab/scripts/lib.gp share/man/man1/chaoslab.1; do
    echo installed > "$P/$f"
done
echo "the user's own" > "$P/share/chaoslab/scenes/mine.ini"  # not listed: stays
echo "the user's" > "$P/share/man/man1/other.1"              # not listed: stays, and so does man1
for v in victim link_target abs dotdot dirvictim; do echo precious > "$O/$v"; done
echo precious > "$O/dir/x.gp"
ln -s "$O/link_target" "$P/share/chaoslab/scripts/section.gp"  # a planted link, listed
ln -s "$O/dir" "$P/share/chaoslab/linked"                      # a linked directory, a file listed through it
mkfifo "$P/share/chaoslab/fifo"
mkdir "$P/share/chaoslab/adir"
cat > "$P/share/chaoslab/install_manifest.txt" <<EOF
# chaoslab install manifest (a test's)
bin/chaoslab
share/chaoslab/scenes/a.ini
share/chaoslab/scripts/lib.gp
share/chaoslab/scripts/section.gp
share/chaoslab/linked/x.gp
$O/abs
../outside/dotdot
share/chaoslab/../../../outside/victim
share/chaoslab/fifo
share/chaoslab/adir
share/man/man1/chaoslab.1
share/chaoslab/gone.gp
share/chaoslab/install_manifest.txt
EOF

sh "$U" --dry-run "$P" > "$T/dry.out" 2> "$T/dry.err"
rc=$?
[ $rc -eq 1 ] && grep -qx "would remove $P/bin/chaoslab" "$T/dry.out" && [ -f "$P/bin/chaoslab" ] &&
    pass "--dry-run: exit 1, says what it would remove, removes nothing" || fail "--dry-run: rc $rc: $(cat "$T/dry.out")"

sh "$U" "$P" > "$T/out" 2> "$T/err"
rc=$?
cat "$T/out" "$T/err"
[ $rc -eq 1 ] && pass "kept paths: exit 1" || fail "kept paths: exit $rc (1 expected)"
for f in bin/chaoslab share/chaoslab/scenes/a.ini share/chaoslab/scripts/lib.gp share/man/man1/chaoslab.1; do
    [ ! -e "$P/$f" ] && grep -qx "removed $P/$f" "$T/out" && pass "removed and named: $f" ||
        fail "$f: $(ls -l "$P/$f" 2>&1), said: $(grep -F "$f" "$T/out" "$T/err")"
done
for v in victim link_target abs dotdot dir/x.gp; do
    [ "$(cat "$O/$v")" = precious ] && pass "outside the prefix, untouched: $v" || fail "outside the prefix: $v gone"
done
[ -L "$P/share/chaoslab/scripts/section.gp" ] &&
    grep -q "^kept: $P/share/chaoslab/scripts/section.gp: a symbolic link" "$T/err" &&
    pass "the planted link kept (not followed, not removed) and named" || fail "the planted link: $(cat "$T/err")"
grep -q "^kept: share/chaoslab/linked/x.gp: $P/share/chaoslab/linked is a symbolic link" "$T/err" &&
    pass "a file through a linked directory: kept, the link named" || fail "through a linked directory: $(cat "$T/err")"
grep -q "^kept: $O/abs: an absolute path: outside the prefix" "$T/err" &&
    grep -q "^kept: \.\./outside/dotdot: climbs out with '\.\.': outside the prefix" "$T/err" &&
    grep -q "^kept: share/chaoslab/\.\./\.\./\.\./outside/victim: climbs out" "$T/err" &&
    pass "paths outside the prefix refused, each named" || fail "outside paths: $(cat "$T/err")"
[ -p "$P/share/chaoslab/fifo" ] && [ -d "$P/share/chaoslab/adir" ] &&
    grep -q "^kept: $P/share/chaoslab/fifo: not a regular file" "$T/err" &&
    grep -q "^kept: $P/share/chaoslab/adir: not a regular file" "$T/err" &&
    pass "a FIFO and a directory: not regular files, kept" || fail "non-regular files: $(cat "$T/err")"
grep -qx "already gone: $P/share/chaoslab/gone.gp" "$T/out" && pass "a listed file already gone: said" ||
    fail "already gone: $(cat "$T/out")"
[ -f "$P/share/chaoslab/install_manifest.txt" ] && grep -q "the manifest .* stays" "$T/err" &&
    [ -f "$P/share/chaoslab/scenes/mine.ini" ] && [ -f "$P/share/man/man1/other.1" ] &&
    pass "the manifest stays for another try; files it does not list stay" || fail "manifest or unlisted files"

# The hostile entries removed from the manifest (and the link and FIFO by hand): the rest goes, then
# the data directory's empty folders; folders outside it (share/man/man1) and non-empty ones stay.
rm "$P/share/chaoslab/scripts/section.gp" "$P/share/chaoslab/fifo" "$P/share/chaoslab/linked"
rmdir "$P/share/chaoslab/adir"
grep -v "section.gp\|linked\|outside\|fifo\|adir" "$P/share/chaoslab/install_manifest.txt" > "$T/m"
cp "$T/m" "$P/share/chaoslab/install_manifest.txt"
sh "$U" "$P" > "$T/out2" 2> "$T/err2"
rc=$?
[ $rc -eq 0 ] && [ ! -e "$P/share/chaoslab/install_manifest.txt" ] && [ ! -e "$P/share/chaoslab/scripts" ] &&
    grep -qx "removed $P/share/chaoslab/install_manifest.txt" "$T/out2" &&
    grep -qx "removed directory $P/share/chaoslab/scripts" "$T/out2" && [ -f "$P/share/chaoslab/scenes/mine.ini" ] &&
    [ -d "$P/share/man/man1" ] && [ -d "$P/bin" ] &&
    pass "a second run: exit 0, the manifest last, empty data folders removed, the user's scene kept" ||
    fail "second run: rc $rc: $(cat "$T/out2" "$T/err2")"
sh "$U" "$P" > /dev/null 2> "$T/err3"
rc=$?
[ $rc -eq 2 ] && grep -q "no manifest" "$T/err3" && pass "no manifest: exit 2: $(cat "$T/err3")" ||
    fail "no manifest: rc $rc"
# The manifest itself reached through a link: refused, nothing removed.
mkdir -p "$T/p2/share" "$T/real/chaoslab"
ln -s "$T/real/chaoslab" "$T/p2/share/chaoslab"
echo precious > "$T/real/chaoslab/f"
printf 'share/chaoslab/f\nshare/chaoslab/install_manifest.txt\n' > "$T/real/chaoslab/install_manifest.txt"
sh "$U" "$T/p2" > /dev/null 2> "$T/err4"
rc=$?
[ $rc -eq 2 ] && [ -f "$T/real/chaoslab/f" ] && pass "a manifest behind a linked share/chaoslab: refused (exit 2)" ||
    fail "a linked data directory: rc $rc: $(cat "$T/err4")"

echo "$fails failure(s)"
[ "$fails" -eq 0 ]
