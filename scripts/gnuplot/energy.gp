# energy.gp - energy error of one or more chaoslab runs (thesis Figs 2.4-2.7, 2.9).
#
# Top panel: |dE/E0| on a log axis; bottom panel: the signed dE/E0 on a linear axis, as the thesis
# plots it ("Relative Abweichung"). One curve per file; the legend names the method, its tolerance
# (rtol/atol, or dt for fixed steps) and the largest error over the plotted range.
#
#   gnuplot -e "cl='build/chaoslab'; file='run.h5'; out='run_energy.png'" scripts/gnuplot/energy.gp
#   gnuplot -e "cl='build/chaoslab'; files='a.h5 b.h5'; out='ab.png'; tmax=10; title='...'" scripts/gnuplot/energy.gp
#
# Variables: cl (chaoslab executable, default "chaoslab"), file or files (space-separated list of
# HDF5 files), out (PNG, default: first file's name with _energy.png), tmax (optional: last time
# shown [s]), title (optional). Data are read through `chaoslab dump FILE /trajectory`; the error
# column is found by name: energy_rel_error, or energy_abs_error [J] when E0 = 0. Where damping or
# drive do work the energy is not conserved: the columns are energy_rel_change/energy_abs_change,
# and with the work W integrated (energy_balance_error) the top panel shows the balance error
# |E - E0 - W| (the accuracy), the bottom one the physical change of E.

if (!exists("cl")) cl = "chaoslab"
# file: one name (may contain spaces); files: a list split at whitespace
if (!exists("files") && !exists("file")) {
    print "energy.gp: set file='run.h5' or files='a.h5 b.h5' (and cl, out) with gnuplot -e"
    exit status 2
}
n = exists("files") ? words(files) : 1
if (n < 1) {
    print "energy.gp: files is empty"
    exit status 2
}
array fname[n]
if (exists("files")) { do for [i = 1:n] { fname[i] = word(files, i) } } else { fname[1] = file }
if (!exists("out")) {
    out = fname[1]
    out = (strstrt(out, ".h5") ? out[1:strstrt(out, ".h5") - 1] : out) . "_energy.png"
}

# ---- helpers: scripts/gnuplot/lib.gp (beside this script, found through ARG0, its path) ----
_dir(s) = strstrt(s, "/") ? s[1:strstrt(s, "/")] . _dir(s[strstrt(s, "/") + 1:]) : ""
load _dir(exists("ARG0") ? ARG0 : "") . "lib.gp"
_m = clbroken("energy.gp"); if (_m ne "") { print _m; exit status 1 }

# ---- per file: columns, labels, largest error in the plotted range ----
array ec[n]     # column of the signed error (relative, or absolute when E0 = 0)
array tc[n]     # column shown on the log axis (the error, or the energy balance error)
array lab[n]
nrel = 0; nabs = 0; nbal = 0; nchg = 0; gmax = 0; lmax = 0
tsel = exists("tmax") ? sprintf("[*:%.17g]", tmax) : "[*:*]"
do for [i = 1:n] {
    f = fname[i]
    h = header(f)
    if (h eq "") {
        print sprintf("energy.gp: cannot read /trajectory of %s", f)
        exit status 1
    }
    # the energy column: its error (conservative), or its change where effects do work
    chg = colof(h, "energy_rel_change") + colof(h, "energy_abs_change") > 0
    nchg = nchg + chg
    ec[i] = colof(h, chg ? "energy_rel_change" : "energy_rel_error")
    if (ec[i] > 0) { nrel = nrel + 1; what = chg ? "|ΔE/E_0| (change)" : "|ΔE/E_0|" } else {
        ec[i] = colof(h, chg ? "energy_abs_change" : "energy_abs_error")
        if (ec[i] == 0) {
            print sprintf("energy.gp: %s has no energy column (a system without energy?)", f)
            exit status 1
        }
        nabs = nabs + 1; what = chg ? "|ΔE| (J, E_0 = 0; change)" : "|ΔE| (J, E_0 = 0)"
    }
    tc[i] = colof(h, "energy_balance_error")
    if (tc[i] > 0) { nbal = nbal + 1; what = "|E-E_0-W| (J)" } else { tc[i] = ec[i] }
    eval sprintf("stats %s src(f) using 1:(abs(column(%d))) nooutput", tsel, tc[i])
    mx = STATS_max_y
    lmax = mx > lmax ? mx : lmax
    if (tc[i] != ec[i]) { eval sprintf("stats %s src(f) using 1:(abs(column(%d))) nooutput", tsel, ec[i]) }
    gmax = STATS_max_y > gmax ? STATS_max_y : gmax
    om = attr(f, "step_mode") eq "fixed" ? "" : outmode(f)
    lab[i] = sprintf("%s, %s%s: max %s = %s%s", esc(mname(f)), tol(f), om ne "" ? ", " . om . " outputs" : "", what, sci(mx), \
                     exists("tmax") ? sprintf(" (t ≤ %g s)", tmax) : "")
}
if (nabs == 0) { ylog = "|ΔE/E_0|"; ylin = "ΔE/E_0" } else {
    if (nrel == 0) { ylog = "|ΔE| (J)"; ylin = "ΔE (J)" } else {
        ylog = "|ΔE/E_0|, or |ΔE| (J) if E_0 = 0"; ylin = "ΔE/E_0, or ΔE (J) if E_0 = 0" }
}
if (nchg > nbal) { ylog = ylog . " (change where effects do work)" }
if (nbal > 0) { ylog = ylog . " or |E-E_0-W| (J)"; ylin = ylin . " (physical change)" }
if (nbal == n) { ylog = "|E-E_0-W| (J), the energy error" }
# the linear panel shows dE/E0 in units of a power of ten when it is small (the thesis: "scaled by 1e-9")
fexp = gmax > 0 ? floor(log10(gmax) + 1e-12) : 0
fexp = (fexp < -2 || fexp > 3) ? fexp : 0
fac = 10.0**fexp
if (fexp != 0) { ylin = ylin . sprintf(" (×10^{%d})", fexp) }
if (!exists("title")) {
    title = n == 1 ? sprintf("Energy %s: %s, %s", nbal ? "balance error |E-E_0-W| (top) and change (bottom)" : \
                             nchg ? "change (effects do work; no error measure without output.work)" : "error", \
                             esc(mname(fname[1])), tol(fname[1])) : \
            nchg ? "Energy of the methods compared" : "Energy error of the methods compared"
}

# ---- layout (in pixels, so it holds for any number of files): title, two panels, legend below ----
H = 600 + 20 * n
keypx = 20 * n + 12                 # legend: one line per file
set terminal pngcairo enhanced size 900, H font "sans,11"
set encoding utf8
set output out
do for [_i = 1:n] { eval incmark(fname[_i]) }   # a file whose run stopped early (complete = 0) says so
set linetype 1 lc rgb "#1f77b4"; set linetype 2 lc rgb "#ff7f0e"; set linetype 3 lc rgb "#2ca02c"
set linetype 4 lc rgb "#d62728"; set linetype 5 lc rgb "#9467bd"; set linetype 6 lc rgb "#8c564b"
set linetype 7 lc rgb "#e377c2"; set linetype 8 lc rgb "#7f7f7f"; set linetype cycle 8
set multiplot title title font "sans,13"
set lmargin at screen 0.115
set rmargin at screen 0.97
bot = (keypx + 62.0) / H            # x tics and label sit between the lower panel and the legend
top = 1 - 52.0 / H
mid = bot + (top - bot) / 2
set grid
set xlabel ""
set format x ""
if (exists("tmax")) { set xrange [*:tmax]; set autoscale xfixmin } else { set autoscale xfix }
set tmargin at screen top
set bmargin at screen mid + 0.02
set logscale y
set format y "10^{%L}"
if (lmax == 0) {        # nothing to show on a log axis: say so instead of failing on "all points undefined"
    set yrange [1e-16:1]
    set label 1 "the error is exactly 0 at every output" at graph 0.5, graph 0.5 center front
}
set ylabel ylog
set key at screen 0.115, screen (keypx + 2.0) / H left top Left reverse maxrows n samplen 3 spacing 1.15
plot for [i = 1:n] src(fname[i]) using 1:(_v = abs(column(tc[i])), _v == 0 ? NaN : _v) \
     with lines lw 1.5 lt i title lab[i]
unset logscale y
unset label 1
set autoscale y
set tmargin at screen mid - 0.02
set bmargin at screen bot
set format x "%g"
set xlabel "t (s)" offset 0, 0.4
set format y "%g"
set ylabel ylin
unset key
plot for [i = 1:n] src(fname[i]) using 1:(column(ec[i]) / fac) with lines lw 1.5 lt i notitle
unset multiplot
set output
