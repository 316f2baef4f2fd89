# timeseries.gp - the state of one chaoslab run against time.
#
# The spring pendulum shows gamma(t) and theta(t) [rad]; another system shows every state column
# (by name, with units from `chaoslab info`). The title names the method, its tolerance (or dt)
# and the accuracy of the run, max |dE/E0| over the outputs.
#
#   gnuplot -e "cl='build/chaoslab'; file='run.h5'; out='run_timeseries.png'" scripts/gnuplot/timeseries.gp
#
# Variables: cl (chaoslab executable, default "chaoslab"), file, out (default: file's name with
# _timeseries.png), tmax (optional: last time shown), title (optional). A verified run (verify.on)
# has what lies past its trust horizon shaded grey.

if (!exists("cl")) cl = "chaoslab"
if (!exists("file")) {
    print "timeseries.gp: set file='run.h5' (and cl, out) with gnuplot -e"
    exit status 2
}
if (!exists("out")) out = (strstrt(file, ".h5") ? file[1:strstrt(file, ".h5") - 1] : file) . "_timeseries.png"

# ---- helpers: scripts/gnuplot/lib.gp (beside this script, found through ARG0, its path) ----
_dir(s) = strstrt(s, "/") ? s[1:strstrt(s, "/")] . _dir(s[strstrt(s, "/") + 1:]) : ""
load _dir(exists("ARG0") ? ARG0 : "") . "lib.gp"
_m = clbroken("timeseries.gp"); if (_m ne "") { print _m; exit status 1 }

h = header(file)
if (h eq "") {
    print sprintf("timeseries.gp: cannot read /trajectory of %s", file)
    exit status 1
}
u = units(file)
tname = word(h, 2)
tu = unitn(u, 1)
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
yunit = unitn(u, int(word(cols, 1)))
same = 1
do for [j = 1:nc] { if (unitn(u, int(word(cols, j))) ne yunit) { same = 0 } }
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
eval incmark(file)   # a file whose run stopped early (complete = 0) says so (lib.gp)
set linetype 1 lc rgb "#1f77b4"; set linetype 2 lc rgb "#ff7f0e"; set linetype 3 lc rgb "#2ca02c"
set linetype 4 lc rgb "#d62728"; set linetype 5 lc rgb "#9467bd"; set linetype 6 lc rgb "#8c564b"
set linetype cycle 6
set title title font "sans,13"
set grid
set key at screen 0.5, screen 0.015 center bottom horizontal Left reverse samplen 3 width 2
set bmargin 5.5
set xlabel ulab(tname, tu)
set ylabel same ? (cg > 0 && ct > 0 ? ulab("angle", yunit) : ulab("state", yunit)) : "state (units in legend)"
if (exists("tmax")) { set xrange [*:tmax]; set autoscale xfixmin } else { set autoscale xfix }
H = horizon(file)
if (!isnan(H)) { # a verified run: past its trust horizon the curves are a shadow of the orbit, not the orbit
    set object 1 rect from first H, graph 0 to graph 1, graph 1 behind fc rgb "#e4e4e4" fs solid 1.0 noborder
    set label 1 sprintf(" past the trust horizon %s = %g%s", tname, H, usuf(tu)) at first H, graph 0.96 left front \
        font "sans,9" tc rgb "#555555"
}
lname(c) = (_n = word(h, c + 1), _n eq "gamma" ? "γ" : _n eq "theta" ? "θ" : esc(_n))
plot for [j = 1:nc] src(file) using 1:(column(int(word(cols, j)))) with lines lw 1.2 lt j \
     title ulab(sprintf("%s(%s)", lname(int(word(cols, j))), tname), unitn(u, int(word(cols, j))))
set output
