#!/bin/sh
# sundials_same.sh SOURCE_DIR CHAOSLAB - the optimised SUNDIALS that
# scripts/build-sundials makes and Debian's binary package give the same results: build chaoslab a
# second time against the package (build-system/), run the same scenes with both binaries, and
# compare every dataset byte for byte. Skipped (passes, says so) without the optimised build.
set -u
SRC=$(cd "$1" && pwd)
CL=$(cd "$(dirname "$2")" && pwd)/$(basename "$2")
if ! "$CL" --version | grep -q "optimised"; then
    echo "SKIP: this build uses the packaged SUNDIALS already; nothing to compare"
    exit 0
fi
B="$SRC/build-system"
cmake -S "$SRC" -B "$B" -DCMAKE_BUILD_TYPE=Release -DCL_SUNDIALS_LOCAL=OFF > /dev/null && cmake --build "$B" --target chaoslab -j2 > /dev/null || {
    echo "FAIL: cannot build against the packaged SUNDIALS"; exit 1; }
"$B/chaoslab" --version | grep -q "Debian binary package" || { echo "FAIL: build-system/ did not use the package"; exit 1; }
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
fails=0
for spec in "fig2_6_dop853_precise.ini" "fig2_6_rk45_precise.ini" "fig3_8_section_gamma1_4.ini time.end=300" \
            "fig3_2_sensitivity.ini" "fig3_6_mle_sweep.ini time.end=20"; do
    set -- $spec
    scene=$1 set=${2:-}
    # No file of the previous scene may stand in for one this scene failed to write.
    rm -f "$W/opt.h5" "$W/pkg.h5"
    ok=1
    for v in opt pkg; do
        bin=$CL; [ $v = pkg ] && bin="$B/chaoslab"
        "$bin" run "$SRC/data/scenes/$scene" -o "$W/$v.h5" --quiet ${set:+--set "$set"} ||
            { echo "FAIL: $scene ($v)"; fails=$((fails + 1)); ok=0; }
    done
    [ $ok = 1 ] || continue
    dsets=$("$CL" info "$W/opt.h5" | awk '/^  \//{print $1}')
    if [ -n "$dsets" ] && [ "$dsets" = "$("$B/chaoslab" info "$W/pkg.h5" | awk '/^  \//{print $1}')" ]; then
        echo "PASS: $scene: the same datasets ($(echo $dsets))"
    else
        echo "FAIL: $scene: datasets differ or none: '$dsets'"; fails=$((fails + 1))
    fi
    for ds in $dsets; do
        "$B/chaoslab" dump "$W/pkg.h5" "$ds" --binary > "$W/pkg.bin" && "$CL" dump "$W/opt.h5" "$ds" --binary > "$W/opt.bin" &&
            [ -s "$W/opt.bin" ] || { echo "FAIL: $scene $ds: cannot dump (or empty)"; fails=$((fails + 1)); continue; }
        if cmp -s "$W/opt.bin" "$W/pkg.bin"; then
            echo "PASS: $scene $ds: bit-identical with the optimised and the packaged SUNDIALS"
        else
            echo "FAIL: $scene $ds differs"; fails=$((fails + 1))
        fi
        rm -f "$W/pkg.bin" "$W/opt.bin"
    done
    for a in steps rhs_evals; do
        va=$("$CL" info "$W/opt.h5" --attr $a)
        [ -n "$va" ] && [ "$va" = "$("$CL" info "$W/pkg.h5" --attr $a)" ] && echo "PASS: $scene: same $a ($va)" ||
            { echo "FAIL: $scene: $a differ"; fails=$((fails + 1)); }
    done
done
echo "$fails failure(s)"
[ "$fails" -eq 0 ]
