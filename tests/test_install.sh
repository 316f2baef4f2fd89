#!/bin/sh
# test_install.sh BUILD_DIR SOURCE_DIR - chaoslab installed works without its build and source trees.
# Everything happens in a scratch build directory configured from SOURCE_DIR (BUILD_DIR, the user's,
# is only hidden and checked untouched: its install_manifest.txt, which `cmake --install` and cpack
# rewrite, stays what the user's own install wrote, and cpack does not rebuild it): `cmake --install`
# into a temporary prefix, the manifest it keeps there, the prefix moved elsewhere (the binary finds
# its data relative to itself), then, with the source and build trees hidden (empty tmpfs mounted
# over them in a private mount namespace: unshare -m, as root), `--version`, `list`, `run`, `plot`,
# `precision`, a system written in a scene (compiled with gcc) and `man -l` from another directory;
# then the installed PREFIX/share/chaoslab/uninstall removes every file the manifest lists and
# nothing else. Then the Debian package (cpack -G DEB): its control fields and contents (dpkg-deb),
# installed into and removed from a scratch root (dpkg --root), and run from there.
set -u
B=$(cd "$1" && pwd)
SRC=$(cd "$2" && pwd)
T=$(mktemp -d)
SB=$(mktemp -d) # the scratch build directory (outside T: it is hidden with the trees)
trap 'rm -rf "$T" "$SB"' EXIT
fails=0
pass() { echo "PASS: $*"; }
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
manifest_state() { if [ -e "$B/install_manifest.txt" ]; then cksum < "$B/install_manifest.txt"; else echo absent; fi; }
before=$(manifest_state)

# ---- the scratch build: only the binary and its man page; cpack's preinstall builds nothing more ----
if cmake -S "$SRC" -B "$SB" -DCMAKE_BUILD_TYPE=Release -DCMAKE_SKIP_INSTALL_ALL_DEPENDENCY=ON > "$T/build.log" 2>&1 &&
   cmake --build "$SB" -j2 --target chaoslab manpage >> "$T/build.log" 2>&1; then
    pass "a scratch build directory, $SB"
else
    fail "the scratch build: $(tail -5 "$T/build.log")"
fi

# ---- cmake --install, then moved ----
if cmake --install "$SB" --prefix "$T/p" > "$T/install.log" 2>&1; then
    pass "cmake --install $SB --prefix $T/p ($(grep -c Installing "$T/install.log") files)"
else
    fail "cmake --install: $(tail -3 "$T/install.log")"
fi
# The manifest in the prefix: every installed file, relative to the prefix, nothing else.
M=$T/p/share/chaoslab/install_manifest.txt
(cd "$T/p" && find . -type f | sed 's|^\./||' | sort) > "$T/files"
grep -v '^#' "$M" 2>/dev/null | sort > "$T/listed"
if [ -s "$T/listed" ] && cmp -s "$T/files" "$T/listed" && grep -qx bin/chaoslab "$T/listed" && ! grep -q '^/' "$T/listed"; then
    pass "the manifest share/chaoslab/install_manifest.txt lists the $(wc -l < "$T/listed") installed files, relative to the prefix"
else
    fail "the manifest in the prefix: $(diff "$T/files" "$T/listed" | head -5)"
fi
if grep -q "$SRC\|$B\|$SB" "$T/p/share/man/man1/chaoslab.1" 2>/dev/null; then
    fail "the installed man page names the build or source tree: $(grep -m1 "$SRC\|$B\|$SB" "$T/p/share/man/man1/chaoslab.1")"
else
    pass "the installed man page names no path of the build or source tree (PREFIX/share/chaoslab/...)"
fi
for f in bin/chaoslab share/chaoslab/scripts/lib.gp share/chaoslab/scripts/section.gp \
         share/chaoslab/scenes/fig3_8_section_gamma1_4.ini share/man/man1/chaoslab.1 \
         share/bash-completion/completions/chaoslab; do
    [ -e "$T/p/$f" ] && pass "installed $f" || fail "not installed: $f"
done
mv "$T/p" "$T/moved"
P=$T/moved
mkdir -p "$T/work"

# The checks, run from $T/work with the trees hidden (or not, see below); results as PASS/FAIL lines.
cat > "$T/checks.sh" <<EOF
set -u
cd "$T/work"
export XDG_CACHE_HOME="$T/cache" CHAOSLAB_DATA=
unset CHAOSLAB_DATA
CL=$P/bin/chaoslab
S=$P/share/chaoslab/scenes
ok() { echo "PASS: \$*"; }
no() { echo "FAIL: \$*"; }
[ -e "$SRC/scripts/gnuplot/lib.gp" ] && echo "NOTE: the source tree is visible" || echo "NOTE: the source tree is hidden"
v=\$("\$CL" --version 2>&1)
echo "\$v" | grep -q "^data: $P/share/chaoslab (relative to the binary" && ok "--version: \$(echo "\$v" | tail -1)" ||
    no "--version does not find the data beside the binary: \$v"
"\$CL" list > list.txt 2>&1 && grep -q vern98 list.txt && ok "list" || no "list: \$(head -3 list.txt)"
if "\$CL" run "\$S/fig3_8_section_gamma1_4.ini" --set time.end=100 --set output.trajectory=on -o run.h5 --quiet 2> run.err; then
    ok "run \$S/fig3_8_section_gamma1_4.ini"
else
    no "run: \$(cat run.err)"
fi
if "\$CL" plot run.h5 -o figs > plot.txt 2> plot.err && [ -s figs/run_section.png ] && [ -s figs/run_timeseries.png ]; then
    ok "plot: \$(wc -l < plot.txt) figures from the installed scripts"
else
    no "plot: \$(cat plot.err)"
fi
if "\$CL" precision "\$S/fig2_6_dop853_precise.ini" --methods rk45,vern98 --tols 1e-6 --repeat 1 --set time.end=10 \
       -o prec.h5 > prec.txt 2> prec.err; then
    ok "precision: \$(grep -c rk45 prec.txt) rk45 line(s)"
else
    no "precision: \$(cat prec.err)"
fi
if "\$CL" run "\$S/lorenz.ini" --set time.end=20 --set time.transient=0 -o lorenz.h5 --quiet 2> lorenz.err; then
    ok "run \$S/lorenz.ini (a system written in the scene, compiled by gcc)"
else
    no "lorenz: \$(cat lorenz.err)"
fi
# CHAOSLAB_DATA: a binary away from its data finds it through the variable, and says so
mkdir -p elsewhere && cp "\$CL" elsewhere/chaoslab
v=\$(CHAOSLAB_DATA=$P/share/chaoslab elsewhere/chaoslab --version 2>&1 | tail -1)
if [ "\$v" = "data: $P/share/chaoslab (CHAOSLAB_DATA)" ] &&
   CHAOSLAB_DATA=$P/share/chaoslab elsewhere/chaoslab plot run.h5 -o figs2 > /dev/null 2>&1 && [ -s figs2/run_section.png ]; then
    ok "CHAOSLAB_DATA: \$v; plot works from a copy of the binary elsewhere"
else
    no "CHAOSLAB_DATA: \$v"
fi
elsewhere/chaoslab plot run.h5 -o figs3 > /dev/null 2> nodata.err
rc=\$?
[ \$rc -eq 1 ] && grep -q "no gnuplot scripts: data directory not found" nodata.err && [ ! -e figs3/run_section.png ] &&
    ok "no data beside a copied binary: plot exits 1: \$(cat nodata.err)" || no "no data: exit \$rc: \$(cat nodata.err)"
if man -l "$P/share/man/man1/chaoslab.1" > man.txt 2> man.err && grep -q "integrator.method" man.txt; then
    ok "man -l: \$(wc -l < man.txt) lines, integrator.method among the keys"
else
    no "man -l: \$(cat man.err)"
fi
EOF
# Hide the trees: a private mount namespace (unshare -m, root) with empty tmpfs over them.
if unshare -m true 2>/dev/null; then
    unshare -m sh -c "mount -t tmpfs none '$SRC' && mount -t tmpfs none '$SB' && { [ -d '$B/CMakeFiles' ] && mount -t tmpfs none '$B' || true; } && sh '$T/checks.sh'" > "$T/checks.out" 2>&1
else
    echo "NOTE: unshare -m is not permitted here: the trees stay visible (the checks still run from elsewhere)"
    sh "$T/checks.sh" > "$T/checks.out" 2>&1
fi
cat "$T/checks.out"
grep -q "NOTE: the source tree is hidden" "$T/checks.out" || echo "NOTE: the source tree was not hidden"
fails=$((fails + $(grep -c '^FAIL' "$T/checks.out")))
[ "$(grep -c '^PASS' "$T/checks.out")" -ge 9 ] || fail "fewer checks passed than run"

# ---- uninstalling: the installed script, its own prefix (moved), the manifest's files and no other ----
mkdir -p "$P/share/man/man1" && echo "another program's" > "$P/share/man/man1/other.1"
if sh "$P/share/chaoslab/uninstall" > "$T/un.out" 2> "$T/un.err" &&
   [ "$(grep -c "^removed $P/" "$T/un.out")" -eq "$(wc -l < "$T/listed")" ] &&
   [ "$(find "$P" -type f)" = "$P/share/man/man1/other.1" ] && [ ! -e "$P/share/chaoslab" ] && [ ! -s "$T/un.err" ]; then
    pass "PREFIX/share/chaoslab/uninstall: removed and named the $(wc -l < "$T/listed") listed files, kept another program's"
else
    fail "uninstall: $(cat "$T/un.err"); left: $(find "$P" -type f | head -5)"
fi

# ---- the Debian package ----
if cpack -G DEB -B "$T/pkg" --config "$SB/CPackConfig.cmake" > "$T/cpack.log" 2>&1; then
    deb=$(ls "$T"/pkg/*.deb 2>/dev/null | head -1)
    pass "cpack -G DEB: $(basename "$deb")"
else
    deb=""
    fail "cpack: $(tail -5 "$T/cpack.log")"
fi
if [ -n "$deb" ]; then
    dep=$(dpkg-deb -f "$deb" Depends)
    for lib in libgsl libhdf5 libinih libginac libnettle libgomp gnuplot; do
        echo "$dep" | grep -q "$lib" && pass "Depends names $lib" || fail "Depends lacks $lib: $dep"
    done
    echo "$dep" | grep -qi sundials && fail "Depends names SUNDIALS (it is linked statically): $dep" ||
        pass "no SUNDIALS dependency (linked statically)"
    dpkg-deb -c "$deb" > "$T/contents"
    for f in ./usr/bin/chaoslab ./usr/share/chaoslab/scripts/lib.gp ./usr/share/chaoslab/scenes/lorenz.ini \
             ./usr/share/man/man1/chaoslab.1 ./usr/share/bash-completion/completions/chaoslab; do
        grep -q " $f\(.gz\)\?$" "$T/contents" && pass "package holds $f" || fail "package lacks $f"
    done
    R=$T/root
    mkdir -p "$R/var/lib/dpkg/info" "$R/var/lib/dpkg/updates" "$R/usr/bin"
    touch "$R/var/lib/dpkg/status" "$R/var/lib/dpkg/available"
    if dpkg --root="$R" --force-depends --force-not-root --log=/dev/null -i "$deb" > "$T/dpkg.log" 2>&1; then
        v=$("$R/usr/bin/chaoslab" --version 2>&1 | tail -1)
        echo "$v" | grep -q "^data: $R/usr/share/chaoslab (relative" && pass "dpkg -i into a scratch root: $v" ||
            fail "the packaged binary does not find its data: $v"
    else
        fail "dpkg -i: $(tail -3 "$T/dpkg.log")"
    fi
    if dpkg --root="$R" --force-not-root --log=/dev/null -r chaoslab > "$T/dpkg_r.log" 2>&1 &&
       [ ! -e "$R/usr/bin/chaoslab" ] && [ ! -e "$R/usr/share/chaoslab" ]; then
        pass "dpkg -r: removed cleanly (no usr/bin/chaoslab, no usr/share/chaoslab)"
    else
        fail "dpkg -r: $(tail -3 "$T/dpkg_r.log"); left: $(find "$R/usr" -name '*chaoslab*' | head -3)"
    fi
fi
[ "$(manifest_state)" = "$before" ] && pass "$B/install_manifest.txt untouched ($before)" ||
    fail "the build tree's install_manifest.txt changed: $before -> $(manifest_state)"
echo "$fails failure(s)"
[ "$fails" -eq 0 ]
