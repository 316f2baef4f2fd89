# compute_time.gp - compute time of several chaoslab runs as a bar chart (thesis Fig 2.8).
#
# One bar per file: the wall time of the run (integration and writing the outputs; the median
# when the run was made with --repeat N, with the min..max range as an error bar). Under each
# bar the method and its tolerance (or dt); above it the accuracy bought with that time,
# max |dE/E0| over the outputs, and the number of right-hand-side evaluations.
# A single file written by `chaoslab precision` (/precision) gives one bar per row of the study
# instead, coloured by method: the median wall time of its interleaved repeats (bars: min..max),
# above it the error against the reference (max over outputs and state components, × where below
# the reference's own error) and the RHS evaluations; the time axis is logarithmic.
#
#   gnuplot -e "cl='build/chaoslab'; files='a.h5 b.h5 c.h5'; out='compute_time.png'" scripts/gnuplot/compute_time.gp
#   gnuplot -e "cl='build/chaoslab'; file='study.h5'; out='study_compute_time.png'" scripts/gnuplot/compute_time.gp
#
# Variables: cl (chaoslab executable, default "chaoslab"), files (space-separated HDF5 files; a
# single file may be given as file), out (PNG, default compute_time.png), title (optional),
# logscale (optional, 1: logarithmic time axis for times that differ by orders of magnitude;
# default 1 for a study, 0 else).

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

# ---- helpers: scripts/gnuplot/lib.gp (beside this script, found through ARG0, its path) ----
_dir(s) = strstrt(s, "/") ? s[1:strstrt(s, "/")] . _dir(s[strstrt(s, "/") + 1:]) : ""
load _dir(exists("ARG0") ? ARG0 : "") . "lib.gp"
_m = clbroken("compute_time.gp"); if (_m ne "") { print _m; exit status 1 }

# a study of `chaoslab precision`: one bar per row of /precision
hp = n == 1 ? dheader(fname[1], "/precision") : ""
study = hp ne ""
if (study) {
    stats dsrc(fname[1], "/precision") using 1 nooutput
    n = STATS_records
    if (n < 1) {
        print sprintf("compute_time.gp: /precision of %s has no rows (every run failed?)", fname[1])
        exit status 1
    }
}
array wt[n]; array wlo[n]; array whi[n]; array rep[n]; array top[n]; array lab[n]; array note[n]; array lc[n]
ymax = 0; reps = 0; mixed = 0
if (study) {
    f = fname[1]
    names = attr(f, "/precision/method_names")
    reps = int(num(attr(f, "/precision/repeats")))
    ref_err = num(attr(f, "/precision/reference_error"))
    array MI[n]; array TOL[n]; array FX[n]; array EMX[n]; array RHS[n]; array RES[n]
    _cw = colof(hp, "wall"); _cl = colof(hp, "wall_min"); _ch = colof(hp, "wall_max"); _cr = colof(hp, "rhs_evals")
    _ce = colof(hp, "err_max"); _cs = colof(hp, "resolved"); _cf = colof(hp, "fixed")
    stats dsrc(f, "/precision") using (_i = int($0) + 1, MI[_i] = int($1), TOL[_i] = $2, FX[_i] = int(column(_cf)), \
          wt[_i] = 1e3 * column(_cw), wlo[_i] = 1e3 * column(_cl), whi[_i] = 1e3 * column(_ch), \
          RHS[_i] = column(_cr), EMX[_i] = column(_ce), RES[_i] = int(column(_cs)), 0) nooutput
    G = 0; array GM[n]
    do for [i = 1:n] {
        g = 0
        do for [k = 1:G] { if (GM[k] == MI[i]) { g = k } }
        if (g == 0) { G = G + 1; GM[G] = MI[i]; g = G }
        lc[i] = g
        nm = word(names, MI[i] + 1)
        al = listcol(nm, 2)
        rep[i] = reps
        top[i] = whi[i]
        ymax = top[i] > ymax ? top[i] : ymax
        lab[i] = esc(al ne "" && al ne "-" ? al : nm) . "\n" . (FX[i] ? sprintf("dt %g s", TOL[i]) : sprintf("tol %s", nice(TOL[i])))
        note[i] = sprintf("{/:Bold %s}\n", fmtms(wt[i])) . sprintf("err %s%s\n", sci(EMX[i]), RES[i] ? "" : " ×") . \
                  sprintf("%.0f RHS", RHS[i])
    }
    if (!exists("logscale")) { logscale = 1 }
    if (!exists("title")) {
        sc = cfg(f, "output.file")
        title = sprintf("Compute time of the work-precision study %s: %s", \
                        esc(strstrt(sc, ".h5") ? sc[1:strstrt(sc, ".h5") - 1] : sc), \
                        reps > 1 ? sprintf("median of %d interleaved repeats (bars: min..max)", reps) : "one run each")
    }
    sub1 = sprintf("err: max over the outputs and state components of |y - y_{ref}| (state units); × below the reference's own error %s", sci(ref_err))
} else {
    do for [i = 1:n] { lc[i] = i }
}
do for [i = 1:(study ? 0 : n)] {         # one bar per file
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

# a study has many narrower bars, its notes a smaller font
Wd = study ? (n > 7 ? 200 + 100 * n : 900) : (n > 4 ? 900 + 150 * (n - 4) : 900)
set terminal pngcairo enhanced size Wd, 600 font "sans,11"
set encoding utf8
set output out
do for [_i = 1:(exists("files") ? words(files) : 1)] { eval incmark(fname[_i]) }   # a file whose run stopped early (complete = 0) says so
set linetype 1 lc rgb "#1f77b4"; set linetype 2 lc rgb "#ff7f0e"; set linetype 3 lc rgb "#2ca02c"
set linetype 4 lc rgb "#d62728"; set linetype 5 lc rgb "#9467bd"; set linetype 6 lc rgb "#8c564b"
set linetype 7 lc rgb "#e377c2"; set linetype 8 lc rgb "#7f7f7f"; set linetype cycle 8
set title (study ? sprintf("%s\n{/*0.75 %s}", title, sub1) : title) font "sans,13"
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
plot wt using 1:2:(lc[int($1)]) with boxes lc variable, \
     wt using 1:(rep[int($1)] > 1 ? wlo[int($1)] : NaN):(0):(whi[int($1)] - wlo[int($1)]) \
        with vectors heads size screen 0.008, 90 lc rgb "black" lw 1.2, \
     wt using 1:(top[int($1)]):(note[int($1)]) with labels offset 0, 2.4 font (study ? "sans,9" : "sans,10")
set output
