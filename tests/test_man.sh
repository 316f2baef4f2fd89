#!/bin/sh
# test_man.sh CHAOSLAB SRCDIR - `chaoslab man` is the manual page made from the tables behind --help:
# groff renders it without a warning (and man -l when man-db is there); every key of the key table
# that `chaoslab run --help` prints (the scene keys and the built-in systems' keys) has its entry,
# and every entry is such a key; every command of `chaoslab --help` has its section and synopsis,
# and no other section (but the hidden `complete`); every option of each command's --help is in
# its section, and the command's parser accepts it; the exit statuses are CL_STATUS_LIST's of
# include/chaoslab.h, each under its code, and the program exits with them; text lines carry no
# unescaped hyphen and no line starts with a dot that is not a known macro.
. "$(dirname "$0")/lib.sh"
SRC=$(cd "$2" && pwd)
cd "$W" || exit 1

"$CL" man > man.1 && [ -s man.1 ] && pass "chaoslab man prints a page" || fail "chaoslab man failed"
head -2 man.1 | grep -q '^\.TH CHAOSLAB 1 [0-9]\{4\}-[0-9][0-9]-[0-9][0-9] "chaoslab [0-9]' &&
    pass ".TH CHAOSLAB 1 DATE VERSION" || fail ".TH line: $(sed -n 2p man.1)"
if command -v groff >/dev/null 2>&1; then
    groff -man -Tutf8 -ww -z man.1 2> groff.err
    [ ! -s groff.err ] && pass "groff -man -ww: no warnings" || fail "groff warns: $(head -5 groff.err)"
else
    fail "groff not installed (scripts/install-deps installs groff-base)"
fi
if command -v man >/dev/null 2>&1; then
    MANWIDTH=100 man -l man.1 2> man.err | col -b > man.txt
    [ ! -s man.err ] && grep -q '^SCENE KEYS' man.txt && grep -q '^EXIT STATUS' man.txt &&
        pass "man -l renders it" || fail "man -l: $(head -3 man.err)"
fi

# Lines starting with a dot are macros; text lines have every hyphen escaped (\-).
bad=$(grep '^[.'"'"']' man.1 | grep -Ev '^\.(TH|SH|SS|PP|TP|B|I|BR|RS|RE|nf|fi|br|nh|hy|ad|\\")( |$)' | head -3)
[ -z "$bad" ] && pass "every line starting with . is a known macro" || fail "unknown requests: $bad"
bad=$(grep -v '^\.' man.1 | grep -E '(^|[^\\])-' | head -3)
[ -z "$bad" ] && pass "no unescaped hyphen in the text" || fail "unescaped hyphens: $bad"

# The key table of run --help: scene keys (two spaces), system keys (four or six).
"$CL" run --help | sed -n '/^Scene keys/,$p' |
    sed -n 's/^ \{2,6\}\([A-Za-z_][A-Za-z0-9_.]*\) .* default .*/\1/p' > help.keys
sed -n 's/^\\fB\([A-Za-z_][A-Za-z0-9_.]*\)\\fR (.*/\1/p' man.1 > man.keys
nh=$(wc -l < help.keys)
[ "$nh" -gt 80 ] && grep -qx 'integrator.method' help.keys && grep -qx 'parameters.k' help.keys &&
    grep -qx 'effects.damping' help.keys && pass "run --help lists $nh keys" || fail "run --help keys parsed: $nh"
missing=$(grep -vxF -f man.keys help.keys | head -5)
[ -z "$missing" ] && pass "every key of run --help is in the manual page" || fail "keys missing from the page: $missing"
extra=$(grep -vxF -f help.keys man.keys | head -5)
[ -z "$extra" ] && pass "every key of the page is in run --help" || fail "keys only in the page: $extra"
[ "$(sort -u help.keys | wc -l)" = "$(sort -u man.keys | wc -l)" ] && pass "as many keys in both" ||
    fail "keys: $(sort -u help.keys | wc -l) in --help, $(sort -u man.keys | wc -l) in the page"
grep -q '^\\fBintegrator.outputs\\fR (choice; default auto; one of auto|exact|interpolate)$' man.1 &&
    pass "a key's entry gives type, default and choices" || fail "integrator.outputs entry: $(grep -A1 'fBintegrator.outputs' man.1)"

# The commands of chaoslab --help.
"$CL" --help | sed -n '/^commands:/,/^$/s/^  \([a-z]*\) .*/\1/p' > help.cmds
sed -n 's/^\.SS \([a-z]*\)$/\1/p' man.1 > man.cmds
[ "$(wc -l < help.cmds)" -ge 9 ] && grep -qx man help.cmds && pass "chaoslab --help lists $(wc -l < help.cmds) commands" ||
    fail "commands parsed from --help: $(cat help.cmds)"
for c in $(cat help.cmds); do
    grep -qx "$c" man.cmds && grep -q "^\\\\fBchaoslab $c\\\\fR" man.1 || fail "command $c: no section or synopsis in the page"
done
[ "$(grep -vxF -f help.cmds man.cmds)" = "complete" ] && pass "every command has its section (and the hidden complete)" ||
    fail "sections that are not commands of --help: $(grep -vxF -f help.cmds man.cmds)"

# Each command's options: in its section, and accepted by its parser.
awk '/^\.SS /{c=$2} /^\.TP$/{getline; if ($0 ~ /^\\fB\\-/) print c, $0}' man.1 > man.opts
nopt=0
for c in $(cat help.cmds) complete; do
    for o in $("$CL" "$c" --help | sed -n '/^options:/,$s/^  \(-[^ ]*\).*/\1/p' | tr -d ,) \
             $("$CL" "$c" --help | sed -n '/^options:/,$s/^  -[^ ]*, \(-[^ ]*\).*/\1/p'); do
        nopt=$((nopt + 1))
        esc=$(printf '%s' "$o" | sed 's/-/\\\\-/g')
        grep "^$c " man.opts | grep -q "\\\\fB$esc\\\\fR" || fail "$c $o: not in the page"
        if "$CL" "$c" "$o" x 2>&1 | grep -q "unknown option"; then fail "$c $o: the parser does not know it"; fi
    done
done
[ "$nopt" -ge 25 ] && pass "$nopt options of the commands' --help in the page, each accepted" || fail "only $nopt options parsed"

# Exit statuses: CL_STATUS_LIST's codes and texts, each under its code in EXIT STATUS.
sed -n '/^\.SH "EXIT STATUS"/,/^\.SH ENVIRONMENT/p' man.1 > exit.roff
sed -n 's/^ *X(\(CL_[A-Z_]*\), \([0-9]\), "\([^"]*\)").*/\2 \1 \3/p' "$SRC/include/chaoslab.h" > status.list
[ "$(wc -l < status.list)" -ge 5 ] && pass "CL_STATUS_LIST: $(wc -l < status.list) statuses" || fail "CL_STATUS_LIST not parsed"
awk '/^\.B [0-9]$/{code=$2; next} code != "" && !/^\./{print code, $0}' exit.roff > exit.txt
while read -r code name text; do
    grep -qF "$code $text ($name)" exit.txt || fail "exit status $code $name ($text) not under .B $code"
done < status.list
[ "$(awk '{print $1}' status.list | sort -u | tr '\n' ' ')" = "$(sed -n 's/^\.B \([0-9]\)$/\1/p' exit.roff | sort -u | tr '\n' ' ')" ] &&
    pass "the page's exit codes are CL_STATUS_LIST's" || fail "exit codes: $(cat exit.roff)"
for code in $(awk '{print $1}' status.list | sort -u); do
    texts=$(awk -v c="$code" '$1 == c {$1 = ""; $2 = ""; sub(/^  /, ""); printf "%s%s", n++ ? ", " : "", $0}' status.list)
    "$CL" --help | grep -qF "$code $texts" || fail "chaoslab --help: exit code $code is not \"$texts\""
done
"$CL" no-such-command 2>/dev/null; [ $? = 2 ] && pass "an unknown command exits 2 (bad usage)" || fail "unknown command exit"
"$CL" run "$W/none.ini" 2>/dev/null; [ $? = 2 ] && pass "a missing scene exits 2 (bad scene)" || fail "missing scene exit"
"$CL" dump "$W/none.h5" /trajectory 2>/dev/null; [ $? = 1 ] && pass "an unreadable file exits 1 (I/O failed)" || fail "unreadable file exit"

for s in XDG_CACHE_HOME CHAOSLAB_CC CHAOSLAB_CC_TIMEOUT CHAOSLAB_DERIVE_TIMEOUT CHAOSLAB_PROGRESS_EVERY CHAOSLAB_DATA; do
    sed -n '/^\.SH ENVIRONMENT/,/^\.SH FILES/p' man.1 | grep -q "^\.B $s$" || fail "ENVIRONMENT lacks $s"
done
for f in '~/.cache/chaoslab' 'OUT.incomplete.h5' 'OUT.resume' 'share/chaoslab/scripts/*.gp' 'share/chaoslab/scenes/*.ini'; do
    grep -qxF ".I $f" man.1 || fail "FILES lacks $f"
done
grep -q '^\.BR gnuplot (1),$' man.1 && grep -q '^\.BR h5dump (1)$' man.1 && pass "ENVIRONMENT, FILES, SEE ALSO" ||
    fail "SEE ALSO"
[ "$fails" = 0 ] && echo "test_man: all passed" || echo "test_man: $fails failed"
exit "$fails"
