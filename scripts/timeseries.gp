# timeseries.gp - the state of one chaoslab run against time.
#
# The spring pendulum shows gamma(t) and theta(t) [rad]; another system shows every state column
# (by name, with units from `chaoslab info`). The title names the method, its tolerance (or dt)
# and the accuracy of the run, max |dE/E0| over the outputs.
#
#   gnuplot -e "cl='build/chaoslab'; file='run.h5'; out='run_timeseries.png'" scripts/timeseries.gp
#
# Variables: cl (chaoslab executable, default "chaoslab"), file, out (default: file's name with
# _timeseries.png), tmax (optional: last time shown), title (optional).

if (!exists("cl")) cl = "chaoslab"
if (!exists("file")) {
    print "timeseries.gp: set file='run.h5' (and cl, out) with gnuplot -e"
    exit status 2
}
if (!exists("out")) out = (strstrt(file, ".h5") ? file[1:strstrt(file, ".h5") - 1] : file) . "_timeseries.png"

# ---- helpers (the same in every chaoslab script) ----
q(s) = "'" . s . "'"
attr(f, a) = system(q(cl) . " info " . q(f) . " --attr " . a . " 2>/dev/null")
header(f) = system(q(cl) . " dump " . q(f) . " /trajectory 2>/dev/null | head -n 1")
units(f) = system(q(cl) . " info " . q(f) . ' 2>/dev/null | awk ''$1 == "/trajectory" { f = 1 } f && $1 == "units:" { print; exit }''')
src(f) = "< " . q(cl) . " dump " . q(f) . " /trajectory"
esc(s) = (_p = strstrt(s, "_")) ? s[1:_p - 1] . "\\_" . esc(s[_p + 1:]) : s
isnan(x) = (x != x)
# gnuplot 5.4 reads "1e-10" (no decimal point) as 1 plus trailing garbage: insert ".0" first
num(s) = (_k = strstrt(s, "e"), _k > 1 && !strstrt(s, ".") && s ne "none" ? real(s[1:_k - 1] . ".0" . s[_k:]) : real(s))
_e(x) = floor(log10(abs(x)) + 1e-12)
_m(x) = abs(x) / 10.0**_e(x)
sci(x) = isnan(x) ? "n/a" : (x == 0 ? "0" : (sprintf("%.1f", _m(x)) eq "10.0" ? \
         sprintf("1.0×10^{%d}", _e(x) + 1) : sprintf("%.1f×10^{%d}", _m(x), _e(x))))
nice(x) = isnan(x) ? "n/a" : (x > 0 && abs(_m(x) - 1) < 1e-9 ? sprintf("1e%d", _e(x)) : sprintf("%g", x))
mname(f) = (_a = attr(f, "method_alias"), _a ne "" ? _a : attr(f, "method"))
tunit(f) = (_u = word(units(f), 2), _u eq "1" || _u eq "" ? "" : " " . _u)
tol(f) = attr(f, "step_mode") eq "fixed" ? sprintf("dt = %g%s", num(attr(f, "dt")), tunit(f)) : \
         sprintf("rtol = %s, atol = %s", nice(num(attr(f, "rtol"))), nice(num(attr(f, "atol"))))
# how the outputs were made (adaptive steps): "interpolated" between steps, or "exact" (a step ends on each)
outmode(f) = (_o = attr(f, "outputs"), strstrt(_o, "interpolated") == 1 ? "interpolated" : strstrt(_o, "exact") == 1 ? "exact" : "")
colof(h, name) = (_c = 0, sum [_j = 2:words(h)] (word(h, _j) eq name ? (_c = _j - 1, 0) : 0), _c)
# accuracy of the run for titles: max |dE/E0| (or |dE| when E0 = 0), "" for a system without energy
accuracy(f, h) = colof(h, "energy_rel_error") ? sprintf("max |ΔE/E_0| = %s", sci(num(attr(f, "max_energy_error")))) : \
                 colof(h, "energy_abs_error") ? sprintf("max |ΔE| = %s J", sci(num(attr(f, "max_energy_error")))) : ""
notstate(w) = (w eq "work" || w eq "energy" || w eq "energy_rel_error" || w eq "energy_abs_error" || \
               w eq "energy_balance_error")

h = header(file)
if (h eq "") {
    print sprintf("timeseries.gp: cannot read /trajectory of %s", file)
    exit status 1
}
u = units(file)
tname = word(h, 2)
tu = word(u, 2)
# the columns to plot: gamma and theta when both exist, else every state column
cg = colof(h, "gamma"); ct = colof(h, "theta")
if (cg > 0 && ct > 0) { cols = sprintf("%d %d", cg, ct) } else {
    cols = ""
    do for [j = 3:words(h)] { if (!notstate(word(h, j))) { cols = cols . sprintf(" %d", j - 1) } }
}
nc = words(cols)
if (nc == 0) {
    print sprintf("timeseries.gp: %s has no state column", file)
    exit status 1
}
yunit = word(u, int(word(cols, 1)) + 1)
same = 1
do for [j = 1:nc] { if (word(u, int(word(cols, j)) + 1) ne yunit) { same = 0 } }
acc = accuracy(file, h)
# with damping or drive, E changes for real: the accuracy is the energy balance error |E - E0 - W|
_cb = colof(h, "energy_balance_error")
if (_cb > 0) {
    eval sprintf("stats src(file) using (abs(column(%d))) nooutput", _cb)
    acc = sprintf("max |E-E_0-W| = %s J", sci(STATS_max))
}
if (!exists("title")) {
    title = sprintf("%s: %s, %s%s", cg > 0 && ct > 0 ? "Angles of the pendulums" : "State", esc(mname(file)), \
                    tol(file), acc ne "" ? ", " . acc : "")
}

set terminal pngcairo enhanced size 900, 600 font "sans,11"
set encoding utf8
set output out
set linetype 1 lc rgb "#1f77b4"; set linetype 2 lc rgb "#ff7f0e"; set linetype 3 lc rgb "#2ca02c"
set linetype 4 lc rgb "#d62728"; set linetype 5 lc rgb "#9467bd"; set linetype 6 lc rgb "#8c564b"
set linetype cycle 6
set title title font "sans,13"
set grid
set key at screen 0.5, screen 0.015 center bottom horizontal Left reverse samplen 3 width 2
set bmargin 5.5
set xlabel sprintf("%s (%s)", tname, tu)
set ylabel same ? (cg > 0 && ct > 0 ? sprintf("angle (%s)", yunit) : sprintf("state (%s)", yunit)) : "state (units in legend)"
if (exists("tmax")) { set xrange [*:tmax]; set autoscale xfixmin } else { set autoscale xfix }
lname(c) = (_n = word(h, c + 1), _n eq "gamma" ? "γ" : _n eq "theta" ? "θ" : esc(_n))
plot for [j = 1:nc] src(file) using 1:(column(int(word(cols, j)))) with lines lw 1.2 lt j \
     title sprintf("%s(%s) (%s)", lname(int(word(cols, j))), tname, word(u, int(word(cols, j)) + 1))
set output
