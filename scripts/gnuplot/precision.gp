# precision.gp - work-precision diagram of a `chaoslab precision` study (thesis Fig 2.8, generalised).
#
# Top left:  the error of every run against its median wall time, log-log, one line per method
#            (filled markers; bars: min..max over the repeats). The hollow marker of the same colour on
#            the same row is the run's floor, its RHS evaluations x the cost of one RHS evaluation: the
#            gap between the two (dotted) is what the integrator costs beyond the right-hand side.
# Top right: the same errors against the number of RHS evaluations (the machine-independent cost),
#            each point labelled with its tolerance (rtol = atol) or, for a fixed-step method, its dt.
# Bottom:    a Fig 2.8-style bar chart: for each error target (default 1e-6 and 1e-9) the wall time of
#            each method's cheapest run that meets it (solid part: the floor; bars: min..max).
# Extra lines (optional, variable extra): runs of other tools on the same workload, e.g. scipy's
# solve_ivp (bench/bench_thesis_precision.py writes such a table), drawn in both diagrams as dashed
# black/cyan/olive/grey lines with their own markers (triangle, diamond, inverted triangle, pentagon;
# × where below the reference error), and the cheapest of them per error target named under the bar
# chart (not drawn as bars: their wall times may be orders of magnitude apart from chaoslab's).
# Both diagrams draw the reference's own error (|dop853 - gsl_rk8pd| at 1e-13) as a dashed line: a run
# below it is not resolved (drawn as ×), its true error is only known to be of that order.
#
#   gnuplot -e "cl='build/chaoslab'; file='out/fig2_8_precision.h5'; out='out/precision_fig2_6.png'" scripts/gnuplot/precision.gp
#
# Variables: cl (chaoslab executable, default "chaoslab"), file (HDF5 file written by chaoslab
# precision), out (PNG, default: file's name with .png), title (optional: replaces the first title
# line), scene (optional: the name shown in the title, default the scene's output.file without .h5),
# targets (optional: space-separated error targets of the bar chart, default "1e-6 1e-9"),
# extra (optional: a whitespace table of further runs, '#' lines are comments, one row per run with
# the columns  name tol wall_ms err_max rhs_evals  and optionally  wall_ms_min wall_ms_max  (drawn as
# bars); one line per name, rows of a name in any order; their errors must be measured like chaoslab
# precision's, against the same reference), extra_prefix (optional: put before each name in the
# legend, default "scipy "), extra_note (optional: a line under the title describing the extra runs).
#
#   gnuplot -e "cl='build/chaoslab'; file='study.h5'; extra='scipy.txt'; out='study.png'" scripts/gnuplot/precision.gp
# Data are read through `chaoslab dump FILE /precision`, the attributes of /precision (methods: the
# study's methods as requested, which column method_index indexes from 0; reference_error, horizon,
# rhs_ns, repeats) through `chaoslab info FILE --attr /precision/NAME`.

if (!exists("cl")) cl = "chaoslab"
if (!exists("file")) {
    print "precision.gp: set file='study.h5' (and cl, out) with gnuplot -e"
    exit status 2
}
if (!exists("out")) out = (strstrt(file, ".h5") ? file[1:strstrt(file, ".h5") - 1] : file) . ".png"
if (!exists("targets")) targets = "1e-6 1e-9"
if (!exists("extra")) extra = ""
if (!exists("extra_prefix")) extra_prefix = "scipy "
if (!exists("extra_note")) extra_note = ""

# ---- helpers: scripts/gnuplot/lib.gp (beside this script, found through ARG0, its path) ----
_dir(s) = strstrt(s, "/") ? s[1:strstrt(s, "/")] . _dir(s[strstrt(s, "/") + 1:]) : ""
load _dir(exists("ARG0") ? ARG0 : "") . "lib.gp"
_m = clbroken("precision.gp"); if (_m ne "") { print _m; exit status 1 }
# a tolerance as a power of ten (10^{-8}) where it is one, a step as "dt = 0.01"
pow10(x) = x > 0 && abs(_m(x) - 1) < 1e-9 ? sprintf("10^{%d}", _e(x)) : sprintf("%g", x)
tolstr(x, fx) = fx ? sprintf("dt %g s", x) : pow10(x)

# ---- the study: /precision and its attributes ----
src = "< " . q(cl) . " dump " . q(file) . " /precision"
hdr = system(q(cl) . " dump " . q(file) . " /precision 2>/dev/null | head -n 1")
if (hdr eq "") {
    print sprintf("precision.gp: cannot read /precision of %s (a file written by chaoslab precision?)", file)
    exit status 1
}
want = "# method_index tol_or_dt fixed wall wall_min wall_max rhs_evals steps rejected err_end err_max max_energy_error floor resolved"
# the first 14 columns are what this script draws (section_err, section_points, section_missed may follow)
# where damping or drive do work, column 12 is the balance |E - E0 - W| [J] instead
_bal = strstrt(hdr, " max_energy_balance_error ")
if (_bal) { hdr = hdr[1:_bal] . "max_energy_error" . hdr[_bal + strlen(" max_energy_balance_error"):] }
if (hdr[1:strlen(want)] ne want) {
    print sprintf("precision.gp: unexpected columns in /precision of %s:\n  %s\n  expected\n  %s", file, hdr, want)
    exit status 1
}
names   = attr(file, "/precision/methods")
ref_err = num(attr(file, "/precision/reference_error"))
horizon = num(attr(file, "/precision/horizon"))
rhs_ns  = num(attr(file, "/precision/rhs_ns"))
reps    = int(num(attr(file, "/precision/repeats")))
t0      = num(cfg(file, "time.start"))
t1      = num(cfg(file, "time.end"))
samples = int(num(cfg(file, "time.samples")))
sysname = cfg(file, "system")
if (!exists("scene")) {
    scene = cfg(file, "output.file")
    scene = strstrt(scene, ".h5") ? scene[1:strstrt(scene, ".h5") - 1] : scene
}

stats src using 1 nooutput
N = STATS_records
if (N < 1) {
    print sprintf("precision.gp: /precision of %s has no rows (every run failed?)", file)
    exit status 1
}
array MI[N]; array TOL[N]; array FX[N]; array W[N]; array WLO[N]; array WHI[N]; array RHS[N]
array STP[N]; array EMX[N]; array FLR[N]; array RES[N]
stats src using (_i = int($0) + 1, MI[_i] = int($1), TOL[_i] = $2, FX[_i] = int($3), W[_i] = 1e3 * $4, \
                 WLO[_i] = 1e3 * $5, WHI[_i] = 1e3 * $6, RHS[_i] = $7, STP[_i] = $8, EMX[_i] = $11, \
                 FLR[_i] = 1e3 * $13, RES[_i] = int($14), 0) nooutput

# ---- methods in the order of the study; rows sorted by tolerance (loosest first) within each ----
array GM[N]; array GR[N]
G = 0
do for [i = 1:N] {
    g = 0
    do for [k = 1:G] { if (GM[k] == MI[i]) { g = k } }
    if (g == 0) { G = G + 1; GM[G] = MI[i]; g = G }
    GR[i] = g
}
array O[N]
do for [i = 1:N] { O[i] = i }
do for [i = 2:N] {                     # insertion sort on (method, -tolerance)
    j = i
    while (j > 1 && (GR[O[j - 1]] > GR[O[j]] || (GR[O[j - 1]] == GR[O[j]] && TOL[O[j - 1]] < TOL[O[j]]))) {
        _t = O[j]; O[j] = O[j - 1]; O[j - 1] = _t; j = j - 1
    }
}
# tolerance labels of the RHS diagram: runs of one method that land on the same point (the same cost
# and error, e.g. loose tolerances pinned by the output grid) share one label "10^{-4}, 10^{-6}"
array LB[N]
do for [k = 1:N] {
    i = O[k]
    LB[k] = tolstr(TOL[i], FX[i])
    if (k > 1) {
        p = O[k - 1]
        if (GR[p] == GR[i] && abs(RHS[p] - RHS[i]) <= 0.02 * RHS[i] && EMX[p] > 0 && EMX[i] > 0 && abs(log(EMX[p] / EMX[i])) < 0.2) {
            LB[k] = LB[k - 1] . ", " . LB[k]
            LB[k - 1] = ""
        }
    }
}
array lab[G]; array short[G]; array GF[G]; array PT[G]; array PH[G]
nunres = 0; nfixed = 0; npinned = 0; nadapt = 0; nzero = 0
set print $D                           # one block per method: wall, err, floor, rhs, resolved, min, max, tol, fixed, label
do for [g = 1:G] {
    tmin = 1e300; tmax = 0; fx = 0
    do for [k = 1:N] {
        i = O[k]
        if (GR[i] == g) {
            print sprintf("%.17g %.17g %.17g %.17g %d %.17g %.17g %.17g %d \"%s\"", W[i], EMX[i] > 0 ? EMX[i] : NaN, FLR[i], \
                          RHS[i], RES[i], WLO[i], WHI[i], TOL[i], FX[i], LB[k])
            tmin = TOL[i] < tmin ? TOL[i] : tmin
            tmax = TOL[i] > tmax ? TOL[i] : tmax
            fx = FX[i]
            nunres = nunres + (RES[i] ? 0 : 1)
            nzero = nzero + (EMX[i] > 0 ? 0 : 1)
            if (!FX[i]) {
                nadapt = nadapt + 1
                npinned = npinned + (samples > 1 && STP[i] <= 1.05 * (samples - 1) ? 1 : 0)
            }
        }
    }
    print ""; print ""
    GF[g] = fx
    nfixed = nfixed + fx
    PT[g] = fx ? 5 : 7                 # filled square: fixed step, filled circle: adaptive
    PH[g] = fx ? 4 : 6                 # the same, hollow: the floor
    nm = word(names, GM[g] + 1)
    if (nm eq "") { nm = sprintf("method %d", GM[g]) }
    al = listcol(nm, 2)
    od = listcol(nm, 4)
    nm2 = (al ne "" && al ne "-") ? al : nm
    short[g] = esc(nm2)
    rng = tmin == tmax ? tolstr(tmin, fx) : (fx ? sprintf("dt %g … %g s", tmax, tmin) : \
          sprintf("tol %s … %s", pow10(tmax), pow10(tmin)))
    lab[g] = esc(nm2) . (od ne "" ? " (order " . od . ")" : "") . (fx ? ", fixed step, " : ", ") . rng
}
unset print

# ---- extra runs (variable extra): one block per name, rows sorted by tolerance (loosest first) ----
NX = 0; NXG = 0
if (extra ne "") {
    if (system("test -r " . q(extra) . " && echo ok") ne "ok") {
        print sprintf("precision.gp: cannot read extra='%s'", extra)
        exit status 1
    }
    stats extra using 2 nooutput
    NX = STATS_records
}
array XN[NX > 0 ? NX : 1]; array XT[NX > 0 ? NX : 1]; array XW[NX > 0 ? NX : 1]; array XE[NX > 0 ? NX : 1]
array XR[NX > 0 ? NX : 1]; array XLO[NX > 0 ? NX : 1]; array XHI[NX > 0 ? NX : 1]; array XGR[NX > 0 ? NX : 1]
array XGN[NX > 0 ? NX : 1]; array xlab[NX > 0 ? NX : 1]
array XLC[4] = ["#000000", "#17becf", "#bcbd22", "#7f7f7f"]
array XPT[4] = [9, 13, 11, 15]         # filled triangle, diamond, inverted triangle, pentagon
if (NX > 0) {
    stats extra using (_i = int($0) + 1, XN[_i] = strcol(1), XT[_i] = $2, XW[_i] = $3, XE[_i] = $4, XR[_i] = $5, \
                       XLO[_i] = valid(6) ? $6 : $3, XHI[_i] = valid(7) ? $7 : $3, 0) nooutput
    do for [i = 1:NX] {
        g = 0
        do for [k = 1:NXG] { if (XGN[k] eq XN[i]) { g = k } }
        if (g == 0) { NXG = NXG + 1; XGN[NXG] = XN[i]; g = NXG }
        XGR[i] = g
    }
}
set print $X                           # one block per name: wall, err, rhs, resolved, min, max, tol, label
print "# extra runs"
do for [g = 1:NXG] {
    tmin = 1e300; tmax = 0; last = 1e301
    do for [k = 1:NX] {                # loosest first: repeatedly the largest tolerance below the last one
        best = 0
        do for [i = 1:NX] { if (XGR[i] == g && XT[i] < last && (best == 0 || XT[i] > XT[best])) { best = i } }
        if (best > 0) {
            i = best; last = XT[i]
            print sprintf("%.17g %.17g %.17g %d %.17g %.17g %.17g \"%s\"", XW[i], XE[i] > 0 ? XE[i] : NaN, XR[i], \
                          XE[i] > ref_err, XLO[i], XHI[i], XT[i], pow10(XT[i]))
            tmin = XT[i] < tmin ? XT[i] : tmin
            tmax = XT[i] > tmax ? XT[i] : tmax
            nunres = nunres + (XE[i] > ref_err ? 0 : 1)
            nzero = nzero + (XE[i] > 0 ? 0 : 1)
        }
    }
    print ""; print ""
    xlab[g] = esc(extra_prefix . XGN[g]) . ", " . (tmin == tmax ? pow10(tmin) : sprintf("tol %s … %s", pow10(tmax), pow10(tmin)))
}
unset print
XC(g) = XLC[(g - 1) % 4 + 1]
XP(g) = XPT[(g - 1) % 4 + 1]
# their plot clauses, spliced into the two plot commands as macros (empty without extra runs: a
# "for [g = 1:0]" clause over a data block would still be read, with warnings)
xwall = NXG == 0 ? "" : \
    "for [g = 1:NXG] $X index (g - 1) using 1:2 with lines lc rgb XC(g) dt 2 lw 1.5 notitle, " . \
    "for [g = 1:NXG] $X index (g - 1) using 1:2:5:6 with xerrorbars lc rgb XC(g) lw 1 ps 0 notitle, " . \
    "for [g = 1:NXG] $X index (g - 1) using 1:($4 > 0.5 ? $2 : NaN) with points lc rgb XC(g) pt XP(g) ps 1.4 notitle, " . \
    "for [g = 1:NXG] $X index (g - 1) using 1:($4 > 0.5 ? NaN : $2) with points lc rgb XC(g) pt 2 ps 1.6 lw 2 notitle, " . \
    "for [g = 1:NXG] keyentry with linespoints lc rgb XC(g) dt 2 pt XP(g) ps 1.4 lw 1.5 title xlab[g], "
xrhs = NXG == 0 ? "" : \
    ", for [g = 1:NXG] $X index (g - 1) using 3:2 with lines lc rgb XC(g) dt 2 lw 1.5 notitle" . \
    ", for [g = 1:NXG] $X index (g - 1) using 3:($4 > 0.5 ? $2 : NaN) with points lc rgb XC(g) pt XP(g) ps 1.4 notitle" . \
    ", for [g = 1:NXG] $X index (g - 1) using 3:($4 > 0.5 ? NaN : $2) with points lc rgb XC(g) pt 2 ps 1.6 lw 2 notitle" . \
    ", for [g = 1:NXG] $X index (g - 1) using 3:2:8 with labels offset char -0.5, char -0.6 right font \"sans,7\" tc rgb XC(g) notitle"

# ---- bar chart: per target, each method's cheapest run that meets it ----
NT = words(targets)
array TG[NT]
do for [j = 1:NT] { TG[j] = num(word(targets, j)) }
set print $B                           # x, wall, floor, min, max, method, label (-1: no run meets the target)
do for [j = 1:NT] {
    do for [g = 1:G] {
        best = 0
        do for [i = 1:N] {
            if (GR[i] == g && EMX[i] <= TG[j] && (best == 0 || W[i] < W[best])) { best = i }
        }
        x = (j - 1) * (G + 1) + g
        if (best > 0 && TG[j] > ref_err) {
            print sprintf("%d %.17g %.17g %.17g %.17g %d \"%s%s\"", x, W[best], FLR[best], WLO[best], WHI[best], g, \
                          fmtms(W[best]), "\\n" . tolstr(TOL[best], FX[best]) . (RES[best] ? "" : " ×"))
        } else {
            print sprintf("%d -1 -1 -1 -1 %d \"%s\"", x, g, TG[j] > ref_err ? "not\\nreached" : "below ref.\\nerror")
        }
    }
}
unset print
stats $B using 5 nooutput
bmax = STATS_records > 0 && STATS_max > 0 ? STATS_max : 1
array cheap[NT]                        # the cheapest method per target, for the group labels
do for [j = 1:NT] {
    best = 0
    do for [i = 1:N] { if (EMX[i] <= TG[j] && (best == 0 || W[i] < W[best])) { best = i } }
    cheap[j] = best == 0 || TG[j] <= ref_err ? "none" : short[GR[best]]
}
array xcheap[NT]                       # the cheapest extra run per target, with its ratio to chaoslab's cheapest
do for [j = 1:NT] {
    best = 0; cb = 0
    do for [i = 1:NX] { if (XE[i] <= TG[j] && (best == 0 || XW[i] < XW[best])) { best = i } }
    do for [i = 1:N] { if (EMX[i] <= TG[j] && (cb == 0 || W[i] < W[cb])) { cb = i } }
    xcheap[j] = NX == 0 ? "" : (best == 0 || TG[j] <= ref_err ? esc(extra_prefix) . "none" : \
                sprintf("%s at %s: %s%s", esc(extra_prefix . XN[best]), pow10(XT[best]), fmtms(XW[best]), \
                        cb > 0 ? sprintf(" (%.0f× chaoslab's)", XW[best] / W[cb]) : ""))
}

# ---- axis ranges with room for the markers and labels at the edges ----
xlo = 1e300; xhi = 0; ylo = ref_err > 0 ? ref_err : 1e300; yhi = 0; rlo = 1e300; rhi = 0
do for [i = 1:N] {
    xlo = FLR[i] > 0 && FLR[i] < xlo ? FLR[i] : xlo
    xlo = WLO[i] > 0 && WLO[i] < xlo ? WLO[i] : xlo
    xhi = WHI[i] > xhi ? WHI[i] : xhi
    ylo = EMX[i] > 0 && EMX[i] < ylo ? EMX[i] : ylo
    yhi = EMX[i] > yhi ? EMX[i] : yhi
    rlo = RHS[i] > 0 && RHS[i] < rlo ? RHS[i] : rlo
    rhi = RHS[i] > rhi ? RHS[i] : rhi
}
do for [i = 1:NX] {
    xlo = XLO[i] > 0 && XLO[i] < xlo ? XLO[i] : xlo
    xhi = XHI[i] > xhi ? XHI[i] : xhi
    ylo = XE[i] > 0 && XE[i] < ylo ? XE[i] : ylo
    yhi = XE[i] > yhi ? XE[i] : yhi
    rlo = XR[i] > 0 && XR[i] < rlo ? XR[i] : rlo
    rhi = XR[i] > rhi ? XR[i] : rhi
}
if (yhi <= 0) { ylo = 1e-16; yhi = 1 }
ylo = ylo / 4; yhi = yhi * 4

# ---- titles: what was run, and how accurate the numbers are ----
if (!exists("title")) {
    title = sprintf("Work-precision: %s (%s), t = %g … %g s, %d outputs", esc(scene), esc(sysname), t0, t1, samples)
}
hz = horizon < t1 ? sprintf("errors up to t = %g s (beyond it the references disagree by > 10^{-9})", horizon) : \
     sprintf("errors over the whole run (t ≤ %g s)", horizon)
sub1 = sprintf("error: max over outputs and state components of |y - y_{ref}|, reference dop853 at 10^{-13}, its own error %s (|dop853 - gsl\\_rk8pd|); %s", \
               sci(ref_err), hz)
sub2 = (reps > 1 ? sprintf("wall time: median of %d interleaved repeats (bars: min..max)", reps) : "wall time: one run each (no repeats)") . \
       sprintf(", exact outputs; floor: RHS evaluations × %.1f ns (one RHS evaluation, tight loop)", rhs_ns)
sub3 = npinned > 0 ? sprintf("%d of %d adaptive runs take ≤ 1.05 steps per output interval (Δt = %g s): there the output grid, not the tolerance, sets the step", \
                             npinned, nadapt, (t1 - t0) / (samples - 1)) : ""
if (nunres > 0) { sub3 = sub3 . (sub3 ne "" ? "; " : "") . sprintf("%d run%s below the reference error (×)", nunres, nunres > 1 ? "s" : "") }
if (nzero > 0) { sub3 = sub3 . (sub3 ne "" ? "; " : "") . sprintf("%d run%s with error 0 not shown (log axis)", nzero, nzero > 1 ? "s" : "") }
sub4 = NXG == 0 ? "" : (extra_note ne "" ? extra_note : sprintf("dashed: %d further runs from %s, errors against the same reference", NX, esc(extra)))

# ---- layout in pixels: title, two diagrams side by side, legend, bar chart ----
keyrows = int((G + NXG + 4 + (nfixed > 0) + 2) / 3)     # methods and the marker meanings, three columns
Wd = 1400
TH = sub4 ne "" ? 16 : 0                          # a fourth line under the title
H = 1010 + 18 * keyrows + TH
set terminal pngcairo enhanced size Wd, H font "sans,11"
set encoding utf8
set output out
eval incmark(file)   # a file whose run stopped early (complete = 0) says so (lib.gp)
set linetype 1 lc rgb "#1f77b4"; set linetype 2 lc rgb "#ff7f0e"; set linetype 3 lc rgb "#2ca02c"
set linetype 4 lc rgb "#d62728"; set linetype 5 lc rgb "#9467bd"; set linetype 6 lc rgb "#8c564b"
set linetype 7 lc rgb "#e377c2"; set linetype 8 lc rgb "#7f7f7f"; set linetype cycle 8
ytop = 1 - (114.0 + TH) / H                       # below the title and its three (four) lines
ybot = ytop - 430.0 / H
keytop = ybot - 58.0 / H
bartop = keytop - (18.0 * keyrows + 40) / H
set multiplot
set label 100 title at screen 0.5, screen 1 - 18.0 / H center font "sans,13" front
set label 101 sub1 at screen 0.5, screen 1 - 40.0 / H center font "sans,10" front
set label 102 sub2 at screen 0.5, screen 1 - 56.0 / H center font "sans,10" front
set label 103 sub3 at screen 0.5, screen 1 - 72.0 / H center font "sans,10" front
set label 104 sub4 at screen 0.5, screen 1 - 88.0 / H center font "sans,10" front

# ---- (1) error against wall time ----
set tmargin at screen ytop
set bmargin at screen ybot
set lmargin at screen 0.065
set rmargin at screen 0.485
set logscale xy
set xrange [xlo / 1.6 : xhi * 1.6]
set yrange [ylo : yhi]
set format x "10^{%L}"
set format y "10^{%L}"
set grid xtics ytics mxtics mytics lc rgb "#dddddd", lc rgb "#eeeeee"
set xlabel "wall time (ms)" offset 0, 0.3
set ylabel "max state error (state units)"
set title "error against wall time (hollow: floor = RHS alone)" font "sans,11"
set object 1 rectangle from graph 0, graph 0 to graph 1, first ref_err fillcolor rgb "#f2f2f2" fillstyle solid 1.0 noborder behind
set arrow 1 from graph 0, first ref_err to graph 1, first ref_err nohead lc rgb "#444444" dt 2 lw 1.2 front
set label 1 "reference error (below: not resolved)" at graph 0.02, first ref_err * 1.7 left font "sans,9" tc rgb "#444444" front
set key at screen 0.065, screen keytop left top Left reverse maxrows keyrows samplen 2.5 spacing 1.1 width 2 font "sans,10"
plot for [g = 1:G] $D index (g - 1) using 3:2:($1 - $3):(0) with vectors nohead lt g lw 0.8 dt 3 notitle, \
     for [g = 1:G] $D index (g - 1) using 1:2 with lines lt g lw 1.5 notitle, \
     for [g = 1:G] $D index (g - 1) using 1:2:6:7 with xerrorbars lt g lw 1 ps 0 notitle, \
     for [g = 1:G] $D index (g - 1) using 1:($5 > 0.5 ? $2 : NaN) with points lt g pt PT[g] ps 1.1 notitle, \
     for [g = 1:G] $D index (g - 1) using 1:($5 > 0.5 ? NaN : $2) with points lt g pt 2 ps 1.6 lw 2 notitle, \
     for [g = 1:G] $D index (g - 1) using 3:2 with points lt g pt PH[g] ps 1.1 lw 1.2 notitle, \
     for [g = 1:G] keyentry with linespoints lt g pt PT[g] ps 1.1 lw 1.5 title lab[g], @xwall \
     keyentry with points lc rgb "black" pt 7 ps 1.1 title (reps > 1 ? sprintf("median wall time (bars: min..max of %d)", reps) : "wall time (one run)"), \
     keyentry with points lc rgb "black" pt 6 ps 1.1 lw 1.2 title "floor: RHS evaluations × one RHS evaluation", \
     keyentry with points lc rgb "black" pt 2 ps 1.6 lw 2 title "not resolved (below the reference error)", \
     keyentry with lines lc rgb "black" dt 3 lw 0.8 title "overhead: wall time - floor", \
     for [z = 1:(nfixed > 0)] keyentry with points lc rgb "black" pt 5 ps 1.1 title "fixed step (label: dt)"
unset label 100; unset label 101; unset label 102; unset label 103; unset label 104

# ---- (2) error against RHS evaluations ----
set lmargin at screen 0.565
set rmargin at screen 0.985
set xlabel "right-hand-side evaluations" offset 0, 0.3
set xrange [rlo / 1.4 : rhi * 2.2]
set ylabel "max state error (state units)"
set title "error against RHS evaluations (labels: tolerance or dt)" font "sans,11"
unset key
plot for [g = 1:G] $D index (g - 1) using 4:2 with lines lt g lw 1.5 notitle, \
     for [g = 1:G] $D index (g - 1) using 4:($5 > 0.5 ? $2 : NaN) with points lt g pt PT[g] ps 1.1 notitle, \
     for [g = 1:G] $D index (g - 1) using 4:($5 > 0.5 ? NaN : $2) with points lt g pt 2 ps 1.6 lw 2 notitle, \
     for [g = 1:G] $D index (g - 1) using 4:2:10 with labels offset char 0.5, char 0.55 left font "sans,7" tc lt g notitle @xrhs
unset object 1
unset label 1
unset arrow 1

# ---- (3) bar chart: wall time of each method's cheapest run per error target ----
unset logscale xy
set tmargin at screen bartop
set bmargin at screen 56.0 / H
set lmargin at screen 0.065
set rmargin at screen 0.985
set xrange [0.3 : NT * (G + 1) - 0.3]
set yrange [0 : bmax * 1.45]
set format x ""
set format y "%g"
set xtics () scale 0 font "sans,9" offset 0, 0.3
do for [j = 1:NT] {
    do for [g = 1:G] { set xtics add (short[g] ((j - 1) * (G + 1) + g)) }
    set label 10 + j sprintf("{/:Bold error ≤ %s}: cheapest %s", pow10(TG[j]), cheap[j]) . (xcheap[j] ne "" ? "; " . xcheap[j] : "") \
        at first (j - 1) * (G + 1) + (G + 1) / 2.0, screen 22.0 / H center font "sans,11"
}
set grid noxtics nomxtics ytics nomytics
set xlabel ""
set ylabel "wall time (ms)"
set title "cheapest run of each method that meets the error target (solid: floor; bars: min..max; ×: not resolved)" font "sans,11"
set style fill solid 1.0 border -1
set boxwidth 0.8
plot $B using 1:($2 < 0 ? NaN : $2):6 with boxes lc variable fillstyle solid 0.35 border lc rgb "#555555" notitle, \
     $B using 1:($2 < 0 ? NaN : $3):6 with boxes lc variable fillstyle solid 0.9 noborder notitle, \
     $B using 1:($2 < 0 ? NaN : $4):(0):($5 - $4) with vectors heads size screen 0.004, 90 lc rgb "black" lw 1 notitle, \
     $B using 1:($2 < 0 ? 0 : $5):7 with labels offset 0, 1.4 font "sans,8" notitle
unset multiplot
set output
