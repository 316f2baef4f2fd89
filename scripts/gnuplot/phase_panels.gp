# phase_panels.gp - phase portraits gamma vs gamma_dot, one panel per sweep member (thesis Fig 3.4: a
# 3 x 3 grid for gamma(0) = 0.1 ... 3.1), or one panel for a single run, optionally zoomed (Fig 3.5).
#
# The members are the distinct values of /trajectory's first column when that column is the swept key
# (e.g. initial.gamma), in the order of the file. The transient the scene dropped (time.transient) is
# not in /trajectory; tmin drops more. Each panel is titled with its member's value and its own largest
# energy error |ΔE/E0| over the plotted outputs; the figure title names method and tolerance.
#
#   gnuplot -e "cl='build/chaoslab'; file='out/fig3_4_phase_portraits.h5'; out='out/fig3_4.png'" scripts/gnuplot/phase_panels.gp
#   gnuplot -e "cl='build/chaoslab'; file='out/fig3_5_phase_zoom.h5'; out='out/fig3_5.png'; xmin=0.1; xmax=0.3; ymin=-0.1; ymax=0.3" scripts/gnuplot/phase_panels.gp
#
# Variables: cl (chaoslab executable, default "chaoslab"), file, out (default: file's name with
# _panels.png), fig (optional: prefix of the title, e.g. "Fig 3.4"), x, y (optional: the columns
# plotted, default gamma and gamma_dot; without them the first state column q with a q_dot, else the
# first state against time), xmin, xmax, ymin, ymax (optional: the window shown, a zoom;
# each one alone is allowed), tmin (optional: drop outputs before tmin [s]), cols (optional: panels per
# row, default 3), lw (optional: line width, default 0.6), title (optional: replaces the first title
# line), size (optional: "W,H" in pixels; default 1200 wide, 360 px per row, 900 x 700 for one panel),
# wrap (optional: the angle columns, separated by spaces; `chaoslab plot` passes /trajectory's angles): a
# member whose angle on an axis winds more than one turn (its values span more than 2 pi) shows it wrapped
# to (-pi, pi], the axis labelled "mod 2π" and the line broken where it passes ±pi.
# The data are read once (chaoslab dump), split into one block per member by awk and kept in memory.

if (!exists("cl")) cl = "chaoslab"
if (!exists("file")) {
    print "phase_panels.gp: set file='run.h5' (and cl, out) with gnuplot -e"
    exit status 2
}
if (!exists("out")) out = (strstrt(file, ".h5") ? file[1:strstrt(file, ".h5") - 1] : file) . "_panels.png"
_xygiven = exists("x") || exists("y")
if (!exists("x")) x = "gamma"
if (!exists("y")) y = "gamma_dot"
if (!exists("lw")) lw = 0.6

# ---- helpers: scripts/gnuplot/lib.gp (beside this script, found through ARG0, its path) ----
_dir(s) = strstrt(s, "/") ? s[1:strstrt(s, "/")] . _dir(s[strstrt(s, "/") + 1:]) : ""
load _dir(exists("ARG0") ? ARG0 : "") . "lib.gp"
_m = clbroken("phase_panels.gp"); if (_m ne "") { print _m; exit status 1 }

h = dheader(file, "/trajectory")
if (h eq "") {
    print sprintf("phase_panels.gp: cannot read /trajectory of %s (output.trajectory = off?)", file)
    exit status 1
}
swept = word(h, 2) ne "t"
# another system: its first pair q, q_dot of state columns, or (a one-dimensional one) its state against time
if (!_xygiven && (colof(h, x) == 0 || colof(h, y) == 0)) {
    swept = attr(file, "sweep_key") ne ""
    _s0 = swept ? 4 : 3                 # the word of h of the first state (after "#", the swept key, the time)
    x = ""
    do for [j = _s0:words(h)] { _w = word(h, j); if (x eq "" && !notstate(_w) && colof(h, _w . "_dot") > 0) { x = _w; y = _w . "_dot" } }
    if (x eq "") { x = word(h, _s0 - 1); y = word(h, _s0) }
}
cx = colof(h, x); cy = colof(h, y); ct = swept ? 2 : 1
# the energy's accuracy: its error, or where effects do work the balance E - E0 - W (else its change)
ce = colof(h, "energy_balance_error") ? colof(h, "energy_balance_error") : \
     colof(h, "energy_rel_error") ? colof(h, "energy_rel_error") : colof(h, "energy_rel_change")
elab = colof(h, "energy_balance_error") ? "|E-E_0-W| (J)" : colof(h, "energy_rel_error") ? "|ΔE/E_0|" : \
       "|ΔE/E_0| (change: effects do work)"
if (cx == 0 || cy == 0) {
    print sprintf("phase_panels.gp: /trajectory of %s has no column %s or %s (columns:%s)", file, x, y, h[2:])
    exit status 1
}
key = swept ? word(h, 2) : "initial." . x
tcut = exists("tmin") ? sprintf("%.17g", tmin) : "-1e300"
# one pass over the data: a datablock $D with one block (two blank lines) per member, and per member
# "value rows max|energy_rel_error| min(x) max(x) min(y) max(y)" in $M (the energy error column 0 = none)
load sprintf("< %s dump %s /trajectory | awk -v sw=%d -v ct=%d -v ce=%d -v cx=%d -v cy=%d -v tmin=%s '%s'", q(cl), q(file), swept, ct, ce, cx + 0, cy + 0, tcut, \
     'BEGIN { print "$D << EOD" } /^#/ { next } $ct < tmin { next } ' . \
     '{ v = sw ? $1 : "-"; if (n == 0 || v != last) { if (n) print "\n"; n++; val[n] = v; last = v } print; rows[n]++; ' . \
     '  if (ce) { e = $ce < 0 ? -$ce : $ce; if (e > emax[n]) emax[n] = e } ' . \
     '  if (rows[n] == 1 || $cx < lo[n]) lo[n] = $cx; if (rows[n] == 1 || $cx > hi[n]) hi[n] = $cx; ' . \
     '  if (rows[n] == 1 || $cy < ylo[n]) ylo[n] = $cy; if (rows[n] == 1 || $cy > yhi[n]) yhi[n] = $cy } ' . \
     'END { print "EOD"; print "$M << EOD"; for (i = 1; i <= n; i++) printf "%s %d %.3e %.17g %.17g %.17g %.17g\n", val[i], rows[i], emax[i] + 0, lo[i], hi[i], ylo[i], yhi[i]; print "EOD" }')
np = |$M|
if (np < 1) {
    print sprintf("phase_panels.gp: no outputs to plot in %s", file)
    exit status 1
}
array mval[np]; array mrows[np]; array merr[np]; array mlo[np]; array mhi[np]; array mylo[np]; array myhi[np]
do for [i = 1:np] { mval[i] = word($M[i], 1); mrows[i] = int(word($M[i], 2)); merr[i] = real(word($M[i], 3))
                    mlo[i] = real(word($M[i], 4)); mhi[i] = real(word($M[i], 5))
                    mylo[i] = real(word($M[i], 6)); myhi[i] = real(word($M[i], 7)) }
gmax = 0
do for [i = 1:np] { gmax = merr[i] > gmax ? merr[i] : gmax }
if (!swept) { mval[1] = cfg(file, key) }
kunit = swept ? unitof(file, "/trajectory", key) : unitof(file, "/trajectory", x)
kunit = usuf(kunit)     # " rad"; a dimensionless value has no unit to name

if (!exists("cols")) cols = np >= 3 ? 3 : np
rows = (np + cols - 1) / cols
if (!exists("size")) size = np == 1 ? "900,700" : sprintf("1200,%d", 110 + 360 * rows)
t0 = num(cfg(file, "time.start")); t1 = num(cfg(file, "time.end"))
transient = cfg(file, "time.transient")
tfrom = exists("tmin") ? sprintf("t = %g … %g s", tmin, t1) : \
        (transient ne "" && transient ne "0") ? sprintf("t = %g … %g s, first %s dropped", t0, t1, transient) : sprintf("t = %g … %g s", t0, t1)
zoom = exists("xmin") || exists("xmax") || exists("ymin") || exists("ymax")
lab(n) = ulab(greek(n), unitof(file, "/trajectory", n))
vstr(v) = sprintf("%g", real(v))
# the zoom window, for the title: "γ ∈ [a, b], dγ/dt ∈ [c, d]"
rng(a, b) = sprintf("[%s, %s]", a, b)
win = (exists("xmin") || exists("xmax") ? sprintf("%s ∈ %s", greek(x), rng(exists("xmin") ? sprintf("%g", xmin) : "…", exists("xmax") ? sprintf("%g", xmax) : "…")) : "") . \
      ((exists("xmin") || exists("xmax")) && (exists("ymin") || exists("ymax")) ? ", " : "") . \
      (exists("ymin") || exists("ymax") ? sprintf("%s ∈ %s", greek(y), rng(exists("ymin") ? sprintf("%g", ymin) : "…", exists("ymax") ? sprintf("%g", ymax) : "…")) : "")
if (!exists("title")) {
    title = sprintf("%s%s%s%s", exists("fig") ? fig . ": " : "", cx == ct ? sprintf("State %s against %s", greek(y), greek(x)) : \
                    sprintf("Phase portrait%s %s – %s", np > 1 ? "s" : "", greek(x), greek(y)), \
                    np == 1 && mval[1] ne "" ? sprintf(", %s = %s%s", keyname(key), vstr(mval[1]), kunit) : "", zoom ? " (zoom)" : "")
}
sub1 = sprintf("%s, %d outputs%s; %s, %s", tfrom, mrows[1], np > 1 ? " per member" : "", esc(mname(file)), tol(file))
sub2 = sprintf("%s%s", zoom ? "window " . win . (ce ? "; " : "") : "", \
               ce ? sprintf("max %s = %s over %s", elab, sci(gmax), np > 1 ? "all members" : "all outputs") : "")
# failed members (sweep.on_failure = record) have no rows, so no panel: the title says how many
if (swept) { load _dir(exists("ARG0") ? ARG0 : "") . "lib_failed.gp" } else { failnote = "" }

set terminal pngcairo enhanced size @size font "sans,11"
set encoding utf8
set output out
eval incmark(file)   # a file whose run stopped early (complete = 0) says so (lib.gp)
set grid
unset key
set autoscale xfix
set offsets graph 0.04, graph 0.04, 0, 0
if (exists("xmin")) { set xrange [xmin:] }
if (exists("xmax")) { set xrange [:xmax] }
if (exists("ymin")) { set yrange [ymin:] }
if (exists("ymax")) { set yrange [:ymax] }
# x tic step: at most about 6 tics over the panel's range (narrow panels crowd the labels otherwise)
_s1(r) = 10.0**floor(log10(r / 6.0))
xstep(r) = r <= 0 ? 1 : (r / _s1(r) <= 12 ? 2 * _s1(r) : r / _s1(r) <= 30 ? 5 * _s1(r) : 10 * _s1(r))
top = np == 1 ? 0.85 : 1 - 115.0 / (110 + 360 * rows)
# at least 65 px under the lowest row for its tics and label
_H = real(size[strstrt(size, ",") + 1:])
bot = np == 1 ? 0.1 : (65.0 / _H > 0.06 ? 65.0 / _H : 0.06)
set multiplot layout rows, cols title sprintf("{/:Bold %s}\n{/*0.85 %s}\n{/*0.85 %s}%s", title, sub1, sub2, failline("0.85")) font "sans,13" \
    margins 0.07, 0.98, bot, top spacing 0.07, (np == 1 ? 0 : 0.09)
set xlabel lab(x) offset 0, 0.5
set ylabel lab(y) offset 0.8, 0
do for [i = 1:np] {
    if (np > 1) {
        set title sprintf("%s = %s%s%s", keyname(key), vstr(mval[i]), kunit, \
                          ce ? sprintf("   {/*0.85 (max %s = %s)}", elab, sci(merr[i])) : "") offset 0, -0.6
    }
    _wx = wrapped(x) && mhi[i] - mlo[i] > 2 * pi     # this member's x winds more than a turn: wrapped
    _wy = wrapped(y) && myhi[i] - mylo[i] > 2 * pi
    _lo = exists("xmin") ? xmin : _wx ? -pi : mlo[i]; _hi = exists("xmax") ? xmax : _wx ? pi : mhi[i]
    set xtics xstep(1.1 * (_hi - _lo))
    set xlabel ulab(greek(x) . (_wx ? " mod 2π" : ""), unitof(file, "/trajectory", x)) offset 0, 0.5
    set ylabel ulab(greek(y) . (_wy ? " mod 2π" : ""), unitof(file, "/trajectory", y)) offset 0.8, 0
    if (_wy && !exists("ymin") && !exists("ymax")) { set yrange [-pi:pi] }
    _lx = NaN; _ly = NaN
    plot $D index (i - 1) using (_wx ? wrapx(column(cx)) : column(cx)):(_wy ? wrapy(column(cy)) : column(cy)) \
         with lines lw lw lc rgb "#1f77b4"
    if (_wy && !exists("ymin") && !exists("ymax")) { set autoscale y }
}
unset multiplot
set output
