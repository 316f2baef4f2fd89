# precision_energy.gp - what energy and what state accuracy the methods of a `chaoslab precision` study buy
# per right-hand-side evaluation (thesis chapter 2's question, answered with structure-preserving methods).
#
# Left:  the largest energy error max |ΔE/E_0| over the outputs (where damping or drive do work: the balance
#        |E - E_0 - W|) against the RHS evaluations, log-log, one line per method (its tolerances or steps).
# Right: the state error against the reference for the same runs (max over the outputs up to the
#        reference's horizon), with the reference's own error as a dashed line (runs below it: ×).
# A symplectic method's energy error stays bounded while its state error grows; relaxation holds the
# energy to round-off but not the phase: the two panels show both.
#
#   gnuplot -e "cl='build/chaoslab'; file='out/energy_cost.h5'; out='out/energy_cost.png'" scripts/gnuplot/precision_energy.gp
#
# Variables: cl (chaoslab executable, default "chaoslab"), file (HDF5 file written by chaoslab precision),
# out (PNG, default: file's name with _energy.png), title (optional: replaces the title).

if (!exists("cl")) cl = "chaoslab"
if (!exists("file")) {
    print "precision_energy.gp: set file='study.h5' (and cl, out) with gnuplot -e"
    exit status 2
}
if (!exists("out")) out = (strstrt(file, ".h5") ? file[1:strstrt(file, ".h5") - 1] : file) . "_energy.png"

# ---- helpers: scripts/gnuplot/lib.gp (beside this script, found through ARG0, its path) ----
_dir(s) = strstrt(s, "/") ? s[1:strstrt(s, "/")] . _dir(s[strstrt(s, "/") + 1:]) : ""
load _dir(exists("ARG0") ? ARG0 : "") . "lib.gp"
_m = clbroken("precision_energy.gp"); if (_m ne "") { print _m; exit status 1 }

hdr = system(q(cl) . " dump " . q(file) . " /precision 2>/dev/null | head -n 1")
if (hdr eq "") {
    print sprintf("precision_energy.gp: cannot read /precision of %s (a file written by chaoslab precision?)", file)
    exit status 1
}
cmi = colof(hdr, "method_index"); crhs = colof(hdr, "rhs_evals"); cerr = colof(hdr, "err_max")
bal = colof(hdr, "max_energy_balance_error") > 0
cen = bal ? colof(hdr, "max_energy_balance_error") : colof(hdr, "max_energy_error")
if (cmi * crhs * cerr * cen == 0) {
    print sprintf("precision_energy.gp: /precision of %s lacks method_index, rhs_evals, err_max or the energy column", file)
    exit status 1
}
names   = attr(file, "/precision/methods")
ref_err = num(attr(file, "/precision/reference_error"))
horizon = num(attr(file, "/precision/horizon"))
t1      = num(cfg(file, "time.end"))
G = words(names)
src = "< " . q(cl) . " dump " . q(file) . " /precision | grep -v '^#' | sort -g -k" . cmi . "," . cmi . " -k" . crhs . "," . crhs
ename = bal ? "|E-E_0-W| (J)" : "max |ΔE/E_0|"
if (!exists("title")) {
    title = sprintf("Energy and state error against cost, t = 0 … %g s (%s)", t1, esc(cfg(file, "output.file")))
}

set terminal pngcairo enhanced size 1200, 560 font "sans,11"
set encoding utf8
set output out
eval incmark(file)   # a file whose run stopped early (complete = 0) says so (lib.gp)
set linetype 1 lc rgb "#1f77b4" pt 7; set linetype 2 lc rgb "#ff7f0e" pt 5; set linetype 3 lc rgb "#2ca02c" pt 9
set linetype 4 lc rgb "#d62728" pt 11; set linetype 5 lc rgb "#9467bd" pt 13; set linetype 6 lc rgb "#8c564b" pt 7
set linetype 7 lc rgb "#e377c2" pt 5; set linetype 8 lc rgb "#7f7f7f" pt 9; set linetype 9 lc rgb "#bcbd22" pt 11
set linetype 10 lc rgb "#17becf" pt 13; set linetype cycle 10
set multiplot layout 1, 2 title title font "sans,13"
set grid
set logscale xy
set format x "10^{%L}"; set format y "10^{%L}"
set xlabel "RHS evaluations"
set key top right font "sans,9" spacing 1.0 samplen 2
set ylabel ename
set title sprintf("energy: %s over the outputs", bal ? "the balance |E - E_0 - W|" : "max |ΔE/E_0|")
plot for [g = 0:G - 1] src using (int(column(cmi)) == g ? column(crhs) : NaN):(column(cen) > 0 ? column(cen) : NaN) \
     with linespoints lw 1.5 ps 0.9 lt g + 1 title esc(word(names, g + 1))
set ylabel "max state error (state units)"
set title sprintf("state: max |y - y_{ref}| up to t = %g s; dashed: the reference's own error", horizon)
unset key
plot for [g = 0:G - 1] src using (int(column(cmi)) == g ? column(crhs) : NaN):(column(cerr) > ref_err ? column(cerr) : NaN) \
     with linespoints lw 1.5 ps 0.9 lt g + 1 notitle, \
     for [g = 0:G - 1] src using (int(column(cmi)) == g ? column(crhs) : NaN):(column(cerr) <= ref_err ? ref_err : NaN) \
     with points pt 2 ps 1.2 lt g + 1 notitle, \
     ref_err with lines dt 2 lc rgb "black" notitle
unset multiplot
set output
