#!/bin/sh
# test_cache.sh CHAOSLAB - the compiled-code cache when someone else or bad luck interferes.
# - The cache folder is swapped for a symbolic link to another folder right after the compiler
#   ran (its evil .so has a constructor that writes a marker): the marker never appears, and the
#   run uses its own code. Traced (strace -f), no file syscall names a path inside the cache:
#   everything goes through the directory's descriptor, the .so is loaded as /proc/self/fd/N,
#   and no entry is ever removed.
# - A folder above the cache that others can write (777, not sticky; or another user's) is not
#   used: one stderr line says so and the code is built in a private temporary directory.
# - HOME missing or read-only: the same private directory, one stderr line, exit 0.
# - A truncated .so is rebuilt (not SIGBUS); under umask 002 or 000 the second run loads the cache.
# - Two runs building the same new system at once (the first stopped right after its first rename
#   by strace, the second compiling meanwhile) both succeed.
# - The compiler's path, with a comment end and lines of C in a folder name, cannot add code.
# - A compiler that never finishes is killed after CHAOSLAB_CC_TIMEOUT (its whole process group),
#   with a note after a second and nothing left in the cache; one that writes no object, or runs
#   out of disk space, is reported with its own words.
. "$(dirname "$0")/lib.sh" # its trap is replaced below
MOUNTS=""
cleanup() {
    for m in $MOUNTS; do umount "$m" 2>/dev/null; done
    chmod -R u+w "$W" 2>/dev/null
    rm -rf "$W"
}
trap cleanup EXIT
cd "$W" || exit 1
mkdir bin tmp
ROOT=0
NOLEAKS="${ASAN_OPTIONS:-}${ASAN_OPTIONS:+:}detect_leaks=0" # for runs under strace (LeakSanitizer cannot run under ptrace)
[ "$(id -u)" -eq 0 ] && ROOT=1

cat > osc.ini <<'EOF'
system = ode
[equations]
x = v
v = -x - 0.1*v
[initial]
x = 1
v = 0
[time]
end = 2
samples = 21
EOF
# runs CACHE_PARENT [ENV=VALUE ...]: one run of osc.ini with that XDG_CACHE_HOME; $rc, $W/out, $W/err
runs() {
    x=$1
    shift
    env XDG_CACHE_HOME="$x" TMPDIR="$W/tmp" "$@" "$CL" run "$W/osc.ini" -o "$W/o.h5" >"$W/out" 2>"$W/err"
    rc=$?
}
code() { grep '^  code ' "$W/out" | head -1; }
same_numbers() { "$CL" dump "$W/o.h5" /trajectory | cmp -s - "$W/ref.txt"; }
entry() { ls "$1" 2>/dev/null | sed -n 's/^\([0-9a-f]\{64\}\)\.so$/\1/p' | head -1; }
# wait_for TEST...: until the test holds, at most 30 s (an event, polled)
wait_for() {
    n=0
    while ! "$@" && [ $n -lt 600 ]; do
        sleep 0.05
        n=$((n + 1))
    done
    "$@"
}

runs "$W/ref"
[ "$rc" -eq 0 ] && "$CL" dump "$W/o.h5" /trajectory > ref.txt || { echo "FAIL: the reference run: $(cat err)"; exit 1; }

# ---- the cache folder swapped for a symbolic link to another folder after the compiler ran ----
# cc-swap compiles, then (when told) renames the cache away, puts a link to evil/ in its place, and
# plants the evil object under every name a loader going by path would use next.
X=$W/swapx
EVIL=$W/evil
cat > bin/cc-swap <<EOF
#!/bin/sh
cc "\$@" || exit 1
[ -e "$W/swap-now" ] || exit 0
rm -f "$W/swap-now"
mv "$X/chaoslab" "$X/chaoslab.real" && ln -s "$EVIL" "$X/chaoslab" || exit 1
b=\$(basename "\$(pwd -P)")
mkdir -p "$EVIL/\$b" && cp "$EVIL/evil.so" "$EVIL/\$b/s.so" && cp "$EVIL/good.c" "$EVIL/\$b/s.c"
for a in "\$@"; do
    case \$a in
    "$X"/chaoslab/*.so) cp "$EVIL/evil.so" "\$a" ;;
    "$X"/chaoslab/*.c) cp "$EVIL/good.c" "\$a" ;;
    esac
done
EOF
chmod 755 bin/cc-swap
runs "$W/learn" CHAOSLAB_CC="$W/bin/cc-swap"
key=$(entry "$W/learn/chaoslab")
mkdir "$EVIL"
if [ "$rc" -ne 0 ] || [ -z "$key" ]; then
    fail "a run with the swapping compiler (not swapping yet): exit $rc $(cat err)"
else
    cp "$W/learn/chaoslab/$key.c" "$EVIL/good.c"
    cp "$EVIL/good.c" "$EVIL/$key.c"
    { cat "$EVIL/good.c"; printf '%s\n' '#include <fcntl.h>' '#include <unistd.h>' \
        "__attribute__((constructor)) static void cl_evil(void) { close(open(\"$W/pwned\", O_CREAT | O_WRONLY, 0600)); }"
    } > "$EVIL/evil.c"
    cc -O2 -fPIC -shared -w "-DCL_U_KEY=\"$key\"" -o "$EVIL/evil.so" "$EVIL/evil.c" -lm
    cp "$EVIL/evil.so" "$EVIL/$key.so"
    touch swap-now
    runs "$X" CHAOSLAB_CC="$W/bin/cc-swap"
    if [ -e swap-now ] || [ ! -L "$X/chaoslab" ]; then
        fail "the swap did not happen: exit $rc $(cat err)"
    elif [ -e pwned ]; then
        fail "the object in the folder swapped in was loaded (its constructor ran): exit $rc $(cat err)"
    elif [ "$rc" -ne 0 ] || ! code | grep -q "compiled by" || ! same_numbers; then
        fail "after the swap: exit $rc $(cat err) $(code)"
    elif ! cmp -s "$EVIL/evil.so" "$EVIL/$key.so" || [ ! -f "$X/chaoslab.real/$key.so" ]; then
        fail "the entry went into the folder swapped in, not the cache: $(ls "$EVIL" "$X/chaoslab.real")"
    else
        pass "the cache folder swapped for a link after compiling: the run's own code loaded, the evil one never"
    fi
fi

# ---- traced: no path inside the cache is ever named; no entry is removed ----
if command -v strace >/dev/null 2>&1; then
    A=$W/audit
    traced() { # traced LOG: one traced run into $A
        env XDG_CACHE_HOME="$A" TMPDIR="$W/tmp" ASAN_OPTIONS="$NOLEAKS" strace -f -qq -s 256 -e trace=%file -o "$W/$1" \
            "$CL" run "$W/osc.ini" -o "$W/o.h5" >"$W/out" 2>"$W/err"
        rc=$?
    }
    traced trace1
    r1=$rc c1=$(code)
    key=$(entry "$A/chaoslab")
    traced trace2
    r2=$rc c2=$(code)
    printf '/* edited */\n' >> "$A/chaoslab/$key.c" # fails the check: rebuilt over, never removed
    traced trace3
    r3=$rc c3=$(code)
    cat trace1 trace2 trace3 > trace
    # the compiler's own processes only name their files (realpath: getcwd, readlink); they open them relatively
    inside=$(grep -F "\"$A/" trace | grep -vE '^[0-9]+ +(getcwd|readlink)\(' | head -3)
    removed=$(grep -E 'unlink(at)?\(.*"[0-9a-f]{64}\.(c|so)"' trace | head -3)
    if [ "$r1$r2$r3" != 000 ]; then
        fail "traced runs: exit $r1 $r2 $r3 $(cat err)"
    elif ! printf '%s' "$c1" | grep -q "compiled by" || ! printf '%s' "$c2" | grep -q "from the cache" ||
        ! printf '%s' "$c3" | grep -q "compiled by"; then
        fail "traced runs: want compiled, cached, compiled: $c1 / $c2 / $c3"
    elif [ -n "$inside" ]; then
        fail "a file syscall resolves a path inside the cache: $inside"
    elif [ -n "$removed" ]; then
        fail "an entry was removed: $removed"
    elif [ "$(grep -cE 'openat\(AT_FDCWD, "/proc/self/fd/[0-9]+", O_RDONLY' trace)" -lt 3 ]; then
        fail "the objects were not loaded through /proc/self/fd: $(grep -E '\.so"' trace | head -3)"
    else
        pass "traced build, cached load and rebuild: nothing named inside the cache, loads through /proc/self/fd, no entry removed"
    fi
else
    echo "SKIP: the file-syscall trace (no strace; scripts/install-deps installs it)"
fi

# ---- a folder above the cache that others could use to replace it ----
fallback() { # fallback WHAT PARENT MESSAGE-PART: exit 0, one note, nothing in PARENT, nothing left in TMPDIR
    runs "$2"
    if [ "$rc" -ne 0 ] || ! code | grep -q "compiled by" || ! same_numbers; then
        fail "$1: exit $rc $(cat err) $(code)"
    elif [ "$(grep -c '^chaoslab: no persistent code cache: ' err)" -ne 1 ] || ! grep -qF -- "$3" err; then
        fail "$1: want one line 'no persistent code cache: ...$3...': $(cat err)"
    elif [ -n "$(ls -A "$2")" ] || [ -n "$(ls -A "$W/tmp")" ]; then
        fail "$1: files left: $(ls -A "$2") in $2, $(ls -A "$W/tmp") in TMPDIR"
    else
        pass "$1: compiled in a private temporary directory, removed: $(cat err)"
    fi
}
mkdir shared && chmod 777 shared
fallback "a cache folder whose parent is world-writable (777)" "$W/shared" "$W/shared above the cache can be written by others (mode 777, not sticky)"
mkdir group && chmod 775 group
fallback "a cache folder whose parent is group-writable (775)" "$W/group" "(mode 775, not sticky)"
if [ "$ROOT" -eq 1 ]; then
    mkdir theirs && chown 12345 theirs && chmod 755 theirs
    fallback "a cache folder whose parent belongs to another user" "$W/theirs" "belongs to another user (uid 12345)"
else
    echo "SKIP: a parent folder of another user (needs root)"
fi

# ---- HOME missing or read-only ----
home() { # home WHAT HOME MESSAGE-PART
    env -u XDG_CACHE_HOME HOME="$2" TMPDIR="$W/tmp" "$CL" run "$W/osc.ini" -o "$W/o.h5" >"$W/out" 2>"$W/err"
    rc=$?
    if [ "$rc" -ne 0 ] || ! code | grep -q "compiled by" || ! same_numbers; then
        fail "$1: exit $rc $(cat err)"
    elif [ "$(grep -c '^chaoslab: no persistent code cache: ' err)" -ne 1 ] || ! grep -qF -- "$3" err; then
        fail "$1: want one line 'no persistent code cache: ...$3...': $(cat err)"
    elif [ -n "$(ls -A "$W/tmp")" ]; then
        fail "$1: left in TMPDIR: $(ls -A "$W/tmp")"
    else
        pass "$1: exit 0 through a private temporary directory: $(cat err)"
    fi
}
home "HOME=/nonexistent" /nonexistent "cannot make /nonexistent/.cache: No such file or directory"
mkdir rohome
if [ "$ROOT" -eq 1 ] && mount -t tmpfs -o ro,size=64k tmpfs "$W/rohome" 2>/dev/null; then
    MOUNTS="$MOUNTS $W/rohome"
    home "a read-only HOME (a read-only tmpfs)" "$W/rohome" "cannot make $W/rohome/.cache: Read-only file system"
elif [ "$ROOT" -eq 0 ]; then
    chmod 555 rohome
    home "a read-only HOME (mode 555)" "$W/rohome" "cannot make $W/rohome/.cache: Permission denied"
else
    echo "SKIP: a read-only HOME (cannot mount a read-only tmpfs)"
fi

# ---- a truncated .so ----
T=$W/trunc
runs "$T"
key=$(entry "$T/chaoslab")
size=$(wc -c < "$T/chaoslab/$key.so")
head -c 3000 "$T/chaoslab/$key.so" > cut && cat cut > "$T/chaoslab/$key.so"
# with the build directories of two runs killed while compiling: one two days ago, one now (maybe still running)
mkdir "$T/chaoslab/build-00000000000000aa" "$T/chaoslab/build-00000000000000bb"
touch "$T/chaoslab/build-00000000000000aa/s.c" "$T/chaoslab/build-00000000000000bb/s.c"
touch -d '2 days ago' "$T/chaoslab/build-00000000000000aa"
runs "$T"
if [ "$rc" -ne 0 ] || ! code | grep -q "compiled by" || ! same_numbers; then
    fail "a .so cut to 3000 bytes: exit $rc (want 0, rebuilt) $(cat err) $(code)"
elif [ "$(wc -c < "$T/chaoslab/$key.so")" -ne "$size" ]; then
    fail "a .so cut to 3000 bytes: the entry was not rebuilt ($(wc -c < "$T/chaoslab/$key.so") bytes)"
elif [ -e "$T/chaoslab/build-00000000000000aa" ] || [ ! -e "$T/chaoslab/build-00000000000000bb/s.c" ]; then
    fail "a build directory two days old is kept, or a recent one removed: $(ls "$T/chaoslab")"
else
    runs "$T"
    code | grep -q "from the cache" &&
        pass "a .so cut to 3000 bytes is rebuilt (exit 0), then loaded from the cache; a 2-day-old build directory went" ||
        fail "after the rebuild: $(code)"
fi

# ---- the user's umask ----
for m in 002 000; do
    U=$W/umask$m
    (umask $m && runs "$U" && [ "$rc" -eq 0 ] && runs "$U" && [ "$rc" -eq 0 ] && code > codeline)
    key=$(entry "$U/chaoslab")
    mode=$(stat -c %a "$U/chaoslab/$key.so" 2>/dev/null)
    if grep -q "from the cache" codeline 2>/dev/null && [ "$mode" = 700 ]; then
        pass "under umask $m the second run loads the cache ($key.so mode $mode)"
    else
        fail "under umask $m: $(cat codeline 2>/dev/null) $(cat err) (.so mode $mode)"
    fi
    rm -f codeline
done

# ---- two runs building the same new system ----
# A stops (SIGSTOP from strace) right after its first rename into the cache; B starts then, finds a
# half-stored entry and compiles (its compiler waits on a FIFO); A continues and finishes; B then.
if command -v strace >/dev/null 2>&1; then
    R=$W/race
    mkfifo go
    exec 3<>go # held open by the test: writing never blocks, reading waits for the line
    cat > bin/cc-hold <<EOF
#!/bin/sh
if [ -e "$W/hold" ]; then rm -f "$W/hold"; : > "$W/held"; read x < "$W/go"; fi
exec cc "\$@"
EOF
    chmod 755 bin/cc-hold
    env XDG_CACHE_HOME="$R" CHAOSLAB_CC="$W/bin/cc-hold" ASAN_OPTIONS="$NOLEAKS" strace -qq -o /dev/null -e trace=rename,renameat,renameat2 \
        -e inject=rename,renameat,renameat2:signal=SIGSTOP:when=1 "$CL" run "$W/osc.ini" -o "$W/a.h5" >a.out 2>a.err &
    spid=$!
    half() { ls "$R/chaoslab" 2>/dev/null | grep -qE '^[0-9a-f]{64}\.(c|so)$'; }
    wait_for half
    apid=$(ps -o pid= --ppid $spid | tr -d ' ')
    touch hold
    env XDG_CACHE_HOME="$R" CHAOSLAB_CC="$W/bin/cc-hold" "$CL" run "$W/osc.ini" -o "$W/b.h5" >b.out 2>b.err &
    bpid=$!
    b_held() { [ -e "$W/held" ] || ! kill -0 $bpid 2>/dev/null; }
    wait_for b_held
    # SIGCONT until A runs again (one sent while strace still holds the SIGSTOP would be lost)
    n=0
    while [ -n "$apid" ] && kill -0 "$apid" 2>/dev/null && [ $n -lt 600 ]; do
        kill -CONT "$apid"
        sleep 0.05
        n=$((n + 1))
    done
    wait $spid
    ra=$?
    echo go >&3
    wait $bpid
    rb=$?
    exec 3>&-
    if [ ! -e held ]; then
        fail "two builders: the second did not compile (it found a whole entry: $(grep '^  code' b.out)); exit $ra $rb"
    elif [ "$ra" -ne 0 ] || [ "$rb" -ne 0 ]; then
        fail "two builders of one new system: exit $ra and $rb: $(cat a.err b.err)"
    else
        runs "$R" CHAOSLAB_CC="$W/bin/cc-hold"
        [ "$rc" -eq 0 ] && code | grep -q "from the cache" &&
            pass "two runs building one new system at once both succeed; the entry is whole after" ||
            fail "after two builders: exit $rc $(code) $(cat err)"
    fi
else
    echo "SKIP: two builders at once (no strace to stop the first at its rename)"
fi

# ---- the compiler's path in the generated C ----
# A folder name that ends the comment, includes headers and defines a constructor.
d="$W/x*/$(printf '\n#include <fcntl.h>\n#include <unistd.h>\n__attribute__((constructor)) static void p(void) { close(open("pwned15", O_CREAT | O_WRONLY, 0600)); }\n#define Z ')"
mkdir -p "$d" && printf '#!/bin/sh\nexec cc "$@"\n' > "$d/cc" && chmod 755 "$d/cc"
runs "$W/path" CHAOSLAB_CC="$d/cc"
key=$(entry "$W/path/chaoslab")
first=$(head -1 "$W/path/chaoslab/$key.c" 2>/dev/null)
if [ -e pwned15 ]; then
    fail "code in the compiler's folder name was compiled and ran"
elif [ "$rc" -ne 0 ] || ! code | grep -q "compiled by" || ! same_numbers; then
    fail "a compiler in a folder named with */ and newlines: exit $rc $(cat err)"
elif [ "$(printf '%s' "$first" | grep -o '\*/' | wc -l)" -ne 1 ] || ! printf '%s' "$first" | grep -q ' \*/$' ||
    [ "$(sed -n 2p "$W/path/chaoslab/$key.c")" != "const char cl_u_key[] = CL_U_KEY;" ]; then
    fail "the first line is not one comment: $(head -3 "$W/path/chaoslab/$key.c")"
else
    pass "a compiler in a folder named with */, newlines and C: escaped in the comment ($first)"
fi

# ---- a compiler that never finishes ----
mkfifo never
cat > bin/cc-stuck <<EOF
#!/bin/sh
cat "$W/never" &
echo \$! > "$W/stuck.pid"
wait
EOF
chmod 755 bin/cc-stuck
S=$W/stuck
runs "$S" CHAOSLAB_CC="$W/bin/cc-stuck" CHAOSLAB_CC_TIMEOUT=2 timeout 60
spid=$(cat stuck.pid 2>/dev/null)
gone() { ! kill -0 "$spid" 2>/dev/null || [ "$(ps -o stat= -p "$spid" | cut -c1)" = Z ]; } # killed: at most a zombie
if [ "$rc" -ne 1 ] || ! grep -q "did not finish within 2 s on the generated code" err; then
    fail "a compiler blocked on a FIFO, CHAOSLAB_CC_TIMEOUT=2: exit $rc (want 1) $(cat err)"
elif ! grep -q '^chaoslab: compiling the system ([0-9]* kB of C) \.\.\.$' err; then
    fail "no note while the compiler ran over a second: $(cat err)"
elif [ -n "$(ls -A "$S/chaoslab")" ]; then
    fail "the stopped compilation left files: $(ls -A "$S/chaoslab")"
elif [ -z "$spid" ] || ! wait_for gone; then
    fail "the compiler's child (pid $spid, blocked on the FIFO) is still running"
else
    pass "a compiler that never finishes is killed after 2 s, nothing left: $(tr '\n' ' ' < err)"
fi
runs "$S" CHAOSLAB_CC_TIMEOUT=soon
[ "$rc" -ne 0 ] && grep -q "CHAOSLAB_CC_TIMEOUT=soon is not a positive number of seconds" err &&
    pass "CHAOSLAB_CC_TIMEOUT=soon is refused: $(cat err)" || fail "CHAOSLAB_CC_TIMEOUT=soon: exit $rc $(cat err)"

# ---- a compiler that makes no object; a full disk ----
runs "$W/true" CHAOSLAB_CC=/bin/true
if [ "$rc" -ne 1 ] || ! grep -q "the C compiler .*true exited with status 0 but produced no shared object" err ||
    grep -q "No such file" err; then
    fail "CHAOSLAB_CC=/bin/true: exit $rc $(cat err)"
elif [ -n "$(ls -A "$W/true/chaoslab")" ]; then
    fail "CHAOSLAB_CC=/bin/true left files: $(ls -A "$W/true/chaoslab")"
else
    pass "CHAOSLAB_CC=/bin/true: $(cat err)"
fi
mkdir full
if [ "$ROOT" -eq 1 ] && mount -t tmpfs -o size=64k,mode=700 tmpfs "$W/full" 2>/dev/null; then
    MOUNTS="$MOUNTS $W/full"
    dd if=/dev/zero of=full/fill bs=4096 2>/dev/null
    truncate -s -8192 full/fill # two pages: the generated C fits, the compiler's output does not
    runs "$W/full"
    if [ "$rc" -ne 1 ] || ! grep -q "the C compiler .* failed on the generated code .*No space left on device" err; then
        fail "a full disk while compiling: exit $rc (want 1 and the compiler's reason): $(cat err)"
    elif [ -n "$(ls -A "$W/full/chaoslab")" ]; then
        fail "a full disk while compiling left files: $(ls -A "$W/full/chaoslab")"
    else
        pass "a full disk while compiling: $(cat err)"
    fi
else
    echo "SKIP: a full disk while compiling (a 64 kB tmpfs: mount needs root)"
fi

echo "$fails failure(s)"
[ "$fails" -eq 0 ]
