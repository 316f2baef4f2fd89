#!/bin/sh
# test_limits.sh CHAOSLAB SOURCE_DIR [sanitize] - scenes that ask for the impossible are refused at once,
# with one message naming the file, line and key (or the time and state), and nothing written:
# a number literal beyond the range of a double (1e999, 0x1p99999) in an equation; a derivation that
# grows beyond its bounds (nested functions in a mass's position, a polynomial whose kinetic energy
# expands beyond the memory bound or, with CHAOSLAB_DERIVE_TIMEOUT=1, beyond the time bound, an exact power
# 2^(10^10)), refused in seconds under a 2 GB address
# space, while the shipped scene-defined systems and a chain of four pendulums still derive; a FIFO
# nobody writes as the scene (given up after 10 s; a pipe with a writer, <(cat S), still works);
# a fixed-step run whose step count exceeds integrator.max_steps; a long rejected --set value (the
# reason is kept whole); a parameter so large that f overflows (the time and state where the run
# was, not NaN); a time span below the resolution of t.
# sanitize: a sanitizer build (its shadow memory needs more than the 2 GB address space).
. "$(dirname "$0")/lib.sh"
SRC=$(cd "$2" && pwd)
SAN=${3:-plain}
trap 'exit 1' INT TERM
export XDG_CACHE_HOME="$W/cache"
: > "$W/failed"
fail() { echo "FAIL: $*"; echo x >> "$W/failed"; } # (a file: some checks run in the background)
cd "$W" || exit 1

# refused NAME RC WANT COMMAND...: exit RC (not timeout's 124), stderr holds WANT; RC 2 (refused
# before the run): no NAME.h5 or NAME.incomplete.h5 written. A regression cannot take the machine:
# GUARD s (default 60), and (unsanitized) 2 GB of address space.
refused() {
    name=$1 want_rc=$2 want=$3
    shift 3
    if [ "$SAN" = sanitize ]; then
        timeout "${GUARD:-60}" "$@" >"$W/$name.out" 2>"$W/$name.err"
    else
        (ulimit -v 2000000; exec timeout "${GUARD:-60}" "$@") >"$W/$name.out" 2>"$W/$name.err"
    fi
    rc=$?
    if [ "$rc" -ne "$want_rc" ]; then
        fail "$name: exit $rc (want $want_rc): $(head -c 400 "$W/$name.err") $(head -c 200 "$W/$name.out")"
    elif ! grep -qF -- "$want" "$W/$name.err"; then
        fail "$name: the message lacks '$want': $(head -c 600 "$W/$name.err")"
    elif [ "$want_rc" -eq 2 ] && { [ -e "$W/$name.h5" ] || [ -e "$W/$name.incomplete.h5" ]; }; then
        fail "$name: a result was written: $(ls "$W")"
    else
        pass "$name: exit $rc: $(head -c 300 "$W/$name.err")"
    fi
}

# ---- a number literal beyond the range of a double ----
ode() { # ode FILE RHS: a one-equation system x' = RHS
    printf 'system = ode\n[equations]\nx = %s\n[initial]\nx = 1\n[time]\nend = 1\nsamples = 11\n' "$2" > "$1"
}
ode inf.ini '-1e999*x'
refused inf_show 2 "inf.ini:3: equations.x: number 1e999 is not finite" "$CL" show inf.ini
grep -q 1024 "$W/inf_show.out" && fail "show printed an invented number: $(grep 1024 "$W/inf_show.out")"
refused inf 2 "inf.ini:3: equations.x: number 1e999 is not finite" "$CL" run inf.ini -o inf.h5
ode hex.ini '0x1p99999*x + 1'
refused hex 2 "hex.ini:3: equations.x: number 0x1p99999 is not finite" "$CL" run hex.ini -o hex.h5
ode pow.ini '2^(10^10)*x'
refused pow 2 "pow.ini:3: equations.x: the number 2^10000000000 is beyond the range of a double" "$CL" run pow.ini -o pow.h5

# ---- derivations that grow beyond their bounds ----
two_masses() { # two_masses FILE X: a double pendulum whose second mass is at (X, -cos(q1) - cos(q2))
    cat > "$1" <<EOF
system = lagrangian
[lagrangian]
coordinates = q1, q2
V = -g*(cos(q1) + cos(q2))
[mass.a]
m = 1
x = sin(q1)
y = -cos(q1)
[mass.b]
m = 1
x = $2
y = -cos(q1) - cos(q2)
[parameters]
g = 9.81
[initial]
q1 = 0.1
q2 = 0.2
[time]
end = 1
samples = 11
EOF
}
two_masses d1.ini 'sin(q1) + cos(sin(cos(sin(cos(q1*q2)+q2)*q2)+q2)*q2)'
refused d1 2 "d1.ini:11: mass.b.x: the derivation of b[0] (the equation of q1) grows beyond 20000 terms" \
    "$CL" run d1.ini -o d1.h5
refused d1_show 2 "d1.ini:11: mass.b.x: the derivation of" "$CL" show d1.ini
two_masses d2.ini 'sin(q1) + sin(cos(sin(cos(sin(cos(sin(cos(sin(cos(q1*q2)+q2)*q2)+q2)*q2)+q2)*q2)+q2)*q2)+q2)'
refused d2 2 "d2.ini:11: mass.b.x: the derivation of the expanded kinetic energy T grows beyond 20000 terms" \
    "$CL" run d2.ini -o d2.h5
# Small before the expansion, beyond the memory bound within it (one GiNaC call): the bound on
# what GiNaC allocates, and the note after a second.
cat > d5.ini <<'EOF'
system = lagrangian
[lagrangian]
coordinates = q1, q2, q3, q4
V = q1^2 + q2^2 + q3^2 + q4^2
[mass.a]
m = 1
x = (q1+q2+q3+q4+1)^4*(q1-q2+q3-q4+2)^4*(q1+2*q2+3*q3+q4)^4*(2*q1+q2+q3+3*q4+1)^4
y = q2
z = q3
[mass.b]
m = 1
x = q4
y = q1
[initial]
q1 = 0.1
q2 = 0.2
q3 = 0.1
q4 = 0.1
[time]
end = 1
samples = 11
EOF
# (about 5 s of GiNaC's work before the bound trips: a longer guard for a loaded or sanitized machine)
GUARD=240
# (the time bound set beyond the guard: the memory bound is what trips, however slow the machine)
refused d5 2 "d5.ini:7: mass.a.x: the derivation of the expanded kinetic energy T needs more than 1024 MB of memory" \
    env CHAOSLAB_DERIVE_TIMEOUT=1000 "$CL" show d5.ini
GUARD=60
# the time bound (CHAOSLAB_DERIVE_TIMEOUT, default 120 s) trips first when it is shorter, naming the same expression
refused d5_time 2 "d5.ini:7: mass.a.x: the derivation of the expanded kinetic energy T takes longer than 1 s" \
    env CHAOSLAB_DERIVE_TIMEOUT=1 "$CL" show d5.ini
refused d5_badtime 2 "CHAOSLAB_DERIVE_TIMEOUT=soon is not a positive number of seconds" \
    env CHAOSLAB_DERIVE_TIMEOUT=soon "$CL" show d5.ini
grep -q "the derivation of the equations takes a while (now: the expanded kinetic energy T" "$W/d5.err" &&
    [ "$(grep -c 'takes a while' "$W/d5.err")" -eq 1 ] && pass "d5: one note that the derivation takes a while" ||
    fail "d5: no single note that the derivation takes a while: $(cat "$W/d5.err")"

# Realistic systems still derive: the shipped ones, and a chain of four pendulums (the largest
# Lagrangian a state of 8 holds).
for f in "$SRC"/data/scenes/*.ini; do
    grep -qE '^system = (ode|lagrangian)' "$f" || continue
    if "$CL" show "$f" >"$W/show.out" 2>"$W/show.err" && grep -q '^derived equations:' "$W/show.out"; then
        pass "$(basename "$f") derives"
    else
        fail "$(basename "$f") does not derive: $(head -c 400 "$W/show.err")"
    fi
done
{
    echo "system = lagrangian"
    echo "[lagrangian]"
    echo "coordinates = q1, q2, q3, q4"
    echo "V = g*(-4*cos(q1) - 3*cos(q2) - 2*cos(q3) - cos(q4))"
    X="" Y=""
    for i in 1 2 3 4; do
        X="$X${X:+ + }l*sin(q$i)" Y="$Y - l*cos(q$i)"
        printf '[mass.b%s]\nm = m\nx = %s\ny = %s\n' "$i" "$X" "$Y"
    done
    printf '[parameters]\ng = 9.81\nm = 1\nl = 1\n[initial]\nq1 = 0.1\nq2 = 0.2\nq3 = 0.3\nq4 = 0.4\n'
    printf '[time]\nend = 1\nsamples = 11\n'
} > chain4.ini
if "$CL" run chain4.ini -o chain4.h5 >"$W/chain.out" 2>"$W/chain.err" && [ -f chain4.h5 ]; then
    pass "a chain of four pendulums derives and runs"
else
    fail "a chain of four pendulums: $(head -c 400 "$W/chain.err")"
fi

# ---- a FIFO as the scene ----
mkfifo fifo.ini
refused fifo_run 2 "fifo.ini: nothing to read from the pipe after 10 s" "$CL" run fifo.ini -o fifo_run.h5 &
refused fifo_show 2 "fifo.ini: nothing to read from the pipe after 10 s" "$CL" show fifo.ini &
wait
if bash -c '"$1" show <(cat "$2")' sh "$CL" "$SRC/data/scenes/lorenz.ini" >"$W/ps.out" 2>"$W/ps.err" &&
    grep -q 'system ode' "$W/ps.out"; then
    pass "a pipe with a writer (process substitution) is read"
else
    fail "process substitution: $(cat "$W/ps.err")"
fi
refused chardev 2 "/dev/null: is a character device, not a regular file or a pipe" "$CL" show /dev/null

# ---- the fixed-step budget, before the run ----
refused dt 2 "the run needs (time.end - time.start) / integrator.dt = (40 - 0) / 1e-12 = 4e+13 fixed steps, more than integrator.max_steps = 100000000" \
    "$CL" run "$SRC/data/scenes/fig2_4_heun.ini" --set integrator.dt=1e-12 --set time.end=40 -o dt.h5

# ---- messages ----
long=$(printf '1+%.0s' $(seq 400))q   # q: no key of lorenz.ini (x would be initial.x, a value from another key)
refused long_set 2 "…': unknown name 'q' (known: sigma, rho, beta, x, y, z, pi, e, sqrt, sin, cos, tan, exp, log, abs) at column 801 (expected a number, or an expression of numbers and the parameters, initial values and effect parameters by name)" \
    "$CL" run "$SRC/data/scenes/lorenz.ini" --set "parameters.sigma=$long" -o long_set.h5
refused huge_k 1 "spring_pendulum: a step from t = 0 (gamma = 1.8200000000000001, gamma_dot = 0, theta = 3.1415926535897931, theta_dot = 0) reached values that are not finite" \
    "$CL" run "$SRC/data/scenes/fig2_6_dop853_precise.ini" --set parameters.k=1e308 -o huge_k.h5
grep -qi nan "$W/huge_k.err" && fail "huge_k: the message reports NaN: $(cat "$W/huge_k.err")"
refused huge_k_bdf 1 "spring_pendulum: a step from t = 0 reached values that are not finite" \
    "$CL" run "$SRC/data/scenes/fig2_6_dop853_precise.ini" --set parameters.k=1e308 --set integrator.method=cvode_bdf \
    -o huge_k_bdf.h5
grep -qi nan "$W/huge_k_bdf.err" && fail "huge_k_bdf: the message reports NaN: $(cat "$W/huge_k_bdf.err")"
refused tiny_span 2 "--set: time.end: time.end - time.start = 1e-300 - 0 = 1e-300 is below the resolution of t" \
    "$CL" run "$SRC/data/scenes/fig2_6_dop853_precise.ini" --set time.end=1e-300 -o tiny_span.h5

fails=$(wc -l < "$W/failed")
echo "$fails failure(s)"
[ "$fails" -eq 0 ]
