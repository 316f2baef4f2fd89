# lib.sh - sourced by the shell tests (`. "$(dirname "$0")/lib.sh"`, the test's first argument being
# the chaoslab binary):
#   CL            that binary as an absolute path (the tests cd into their scratch folder)
#   W             a scratch folder, removed when the test exits
#   pass / fail   print a PASS: or FAIL: line; fail counts into $fails
# and the helpers below, which a test calls when it needs them.
set -u
CL=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
fails=0
pass() { echo "PASS: $*"; }
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

# need_h5py: sets PY to a python3 that imports h5py (the one on PATH may lack it); the test fails without one.
need_h5py() {
    PY=
    for p in python3 /usr/bin/python3; do
        if "$p" -c 'import h5py' 2> /dev/null; then PY=$p; return 0; fi
    done
    echo "FAIL: no python3 with h5py (apt-get install python3-h5py)"
    exit 1
}

# file_size FILE: its size in bytes, 0 when it does not exist
file_size() { if [ -f "$1" ]; then wc -c < "$1"; else echo 0; fi; }

# wait_for PATTERN [TENTHS]: until a file matching the shell pattern exists, polled every 0.1 s, at most
# TENTHS tenths of a second (default 600: slow builds, the sanitizers, still get there). Fails (status 1) on timeout.
wait_for() {
    n=0
    while [ -z "$(ls $1 2> /dev/null)" ]; do
        [ $n -lt "${2:-600}" ] || return 1
        sleep 0.1
        n=$((n + 1))
    done
}

# wait_size FILE BYTES [TENTHS]: until FILE holds at least BYTES bytes, as wait_for.
wait_size() {
    n=0
    while [ "$(file_size "$1")" -lt "$2" ]; do
        [ $n -lt "${3:-600}" ] || return 1
        sleep 0.1
        n=$((n + 1))
    done
}
