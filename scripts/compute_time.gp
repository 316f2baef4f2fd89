# compute_time.gp - compute time of several chaoslab runs as a bar chart (thesis Fig 2.8).
#
# One bar per file: the wall time of the run (integration and writing the outputs; the median
# when the run was made with --repeat N, with the min..max range as an error bar). Under each
# bar the method and its tolerance (or dt); above it the accuracy bought with that time,
# max |dE/E0| over the outputs, and the number of right-hand-side evaluations.
#
#   gnuplot -e "cl='build/chaoslab'; files='a.h5 b.h5 c.h5'; out='compute_time.png'" scripts/compute_time.gp
#
# Variables: cl (chaoslab executable, default "chaoslab"), files (space-separated HDF5 files; a
# single file may be given as file), out (PNG, default compute_time.png), title (optional),
# logscale (optional, 1: logarithmic time axis for times that differ by orders of magnitude).

if (!exists("cl")) cl = "chaoslab"
# file: one name (may contain spaces); files: a list split at whitespace
if (!exists("files") && !exists("file")) {
    print "compute_time.gp: set file='run.h5' or files='a.h5 b.h5' (and cl, out) with gnuplot -e"
    exit status 2
}
n = exists("files") ? words(files) : 1
if (n < 1) {
    print "compute_time.gp: files is empty"
    exit status 2
}
array fname[n]
if (exists("files")) { do for [i = 1:n] { fname[i] = word(files, i) } } else { fname[1] = file }
if (!exists("out")) out = "compute_time.png"

# ---- helpers: scripts/lib.gp (beside this script, found through ARG0, its path) ----
_dir(s) = strstrt(s, "/") ? s[1:strstrt(s, "/")] . _dir(s[strstrt(s, "/") + 1:]) : ""
load _dir(exists("ARG0") ? ARG0 : "") . "lib.gp"
_m = clbroken("compute_time.gp"); if (_m ne "") { print _m; exit status 1 }

array wt[n]; array wlo[n]; array whi[n]; array rep[n]; array top[n]; array lab[n]; array note[n]
ymax = 0; reps = 0; mixed = 0
do for [i = 1:n] {
    f = fname[i]
    h = header(f)
    if (h eq "") {
        print sprintf("compute_time.gp: cannot read %s", f)
        exit status 1
    }
    wt[i] = 1e3 * num(attr(f, "wall_time"))
    rep[i] = int(num(attr(f, "repeats")))
    wlo[i] = rep[i] > 1 ? 1e3 * num(attr(f, "wall_time_min")) : wt[i]
    whi[i] = rep[i] > 1 ? 1e3 * num(attr(f, "wall_time_max")) : wt[i]
    top[i] = whi[i]
    ymax = top[i] > ymax ? top[i] : ymax
    if (i == 1) { reps = rep[i] } else { if (rep[i] != reps) { mixed = 1 } }
    tl = tol(f)
    _k = strstrt(tl, ", ")
    om = attr(f, "step_mode") eq "fixed" ? "" : outmode(f)
    lab[i] = esc(mname(f)) . "\n" . (_k ? tl[1:_k - 1] . "\n" . tl[_k + 2:] : tl) . (om ne "" ? "\n" . om . " outputs" : "")
    acc = accuracy(f, h)
    # with damping or drive, E changes for real: the accuracy is the energy balance error |E - E0 - W|
    _cb = colof(h, "energy_balance_error")
    if (_cb > 0) {
        eval sprintf("stats src(f) using (abs(column(%d))) nooutput", _cb)
        acc = sprintf("max |E-E_0-W| = %s J", sci(STATS_max))
    }
    note[i] = sprintf("{/:Bold %.3g ms}\n", wt[i]) . (acc ne "" ? acc . "\n" : "") . sprintf("%s RHS evaluations", attr(f, "rhs_evals"))
}
if (!exists("title")) {
    title = "Compute time" . (mixed ? " (median of --repeat runs where given; bars: min..max)" : \
            reps > 1 ? sprintf(" (median of %d runs; bars: min..max)", reps) : " (one run each)")
}

set terminal pngcairo enhanced size (n > 4 ? 900 + 150 * (n - 4) : 900), 600 font "sans,11"
set encoding utf8
set output out
set linetype 1 lc rgb "#1f77b4"; set linetype 2 lc rgb "#ff7f0e"; set linetype 3 lc rgb "#2ca02c"
set linetype 4 lc rgb "#d62728"; set linetype 5 lc rgb "#9467bd"; set linetype 6 lc rgb "#8c564b"
set linetype 7 lc rgb "#e377c2"; set linetype 8 lc rgb "#7f7f7f"; set linetype cycle 8
set title title font "sans,13"
set bmargin 7
set xrange [0.4:n + 0.6]
set xtics () scale 0 offset 0, -0.3
do for [i = 1:n] { set xtics add (lab[i] i) }
set ylabel "wall time (ms)"
set grid ytics
unset key
set style fill solid 0.75 border -1
set boxwidth 0.6
if (exists("logscale") && logscale) {
    set logscale y
    ymin = wlo[1]; do for [i = 2:n] { ymin = wlo[i] < ymin ? wlo[i] : ymin }
    set yrange [ymin / 3 : ymax * 8]
} else {
    set yrange [0 : ymax * 1.35]
}
plot wt using 1:2:(int($1)) with boxes lc variable, \
     wt using 1:(rep[int($1)] > 1 ? wlo[int($1)] : NaN):(0):(whi[int($1)] - wlo[int($1)]) \
        with vectors heads size screen 0.008, 90 lc rgb "black" lw 1.2, \
     wt using 1:(top[int($1)]):(note[int($1)]) with labels offset 0, 2.4 font "sans,10"
set output
