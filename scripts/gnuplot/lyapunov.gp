# lyapunov.gp - maximal Lyapunov exponent lambda_1 of a chaoslab sweep against the swept key, with error
# bars (thesis Fig 3.6: lambda_1 against gamma(0) = 0, 0.1, ..., 3.1), from /lyapunov of up to three files
# on one figure (e.g. the tangent-linear and the thesis's two-trajectory method, or two run lengths).
#
# One point per member and file, lambda_1 ± error_1. The legend names each file's method, counted time T,
# re-orthonormalisation interval tau (and delta0 of the two-trajectory method); the subtitle says how
# accurate the points are: integrator and tolerance, the largest energy error of all members, the error of
# lambda_1 at the right end, and (at the bottom) what the error bar is: the error_estimate attribute of
# /lyapunov, verbatim.
#
#   gnuplot -e "cl='build/chaoslab'; file='out/fig3_6_mle_sweep.h5'; file2='out/fig3_6_two_trajectory.h5'; out='out/fig3_6.png'" scripts/gnuplot/lyapunov.gp
#
# Variables: cl (chaoslab executable, default "chaoslab"), file, out (default: file's name with
# _lyapunov.png), file2, file3 (optional: more /lyapunov sweeps of the same key, drawn in the same axes),
# fig (optional: prefix of the title, e.g. "Fig 3.6"), title (optional: replaces the first title line),
# size (optional: "W,H" in pixels, default "1100,750"), dodge (optional: shift of file2/file3's points
# along x in axis units so that overlapping error bars stay visible, default 0), verbose (optional, 1:
# print the title lines on stderr). The subtitle gives lambda_1 ± error at each file's own right end
# (its largest swept value), and each file's sweep where they differ.

if (!exists("cl")) cl = "chaoslab"
if (!exists("file")) {
    print "lyapunov.gp: set file='run.h5' (and cl, out, file2, file3) with gnuplot -e"
    exit status 2
}
if (!exists("out")) out = (strstrt(file, ".h5") ? file[1:strstrt(file, ".h5") - 1] : file) . "_lyapunov.png"
if (!exists("size")) size = "1100,750"
if (!exists("dodge")) dodge = 0

# ---- helpers: scripts/gnuplot/lib.gp (beside this script, found through ARG0, its path) ----
_dir(s) = strstrt(s, "/") ? s[1:strstrt(s, "/")] . _dir(s[strstrt(s, "/") + 1:]) : ""
load _dir(exists("ARG0") ? ARG0 : "") . "lib.gp"
_m = clbroken("lyapunov.gp"); if (_m ne "") { print _m; exit status 1 }

# ---- the files ----
nf = 1
array F[3]
F[1] = file
if (exists("file2") && file2 ne "") { nf = nf + 1; F[nf] = file2 }
if (exists("file3") && file3 ne "") { nf = nf + 1; F[nf] = file3 }
array KEY[3]; array CL1[3]; array CE1[3]; array LEG[3]; array TOLS[3]; array EERR[3]; array CHG[3]; array NM[3]; array SV[3]
array SHORT[3]
array LAST[3]; array LASTE[3]; array LASTX[3]; array NCOL[3]
do for [i = 1:nf] {
    f = F[i]
    h = dheader(f, "/lyapunov")
    if (h eq "") {
        print sprintf("lyapunov.gp: %s has no /lyapunov (does the scene have [lyapunov] exponents >= 1?)", f)
        exit status 1
    }
    _m = norows("lyapunov.gp", f, "/lyapunov"); if (_m ne "") { print _m; exit status 1 }
    KEY[i] = word(h, 2)
    NCOL[i] = words(h) - 1
    CL1[i] = colof(h, "lambda_1"); CE1[i] = colof(h, "error_1")
    if (KEY[i] eq "lambda_1" || CL1[i] == 0 || CE1[i] == 0) {
        print sprintf("lyapunov.gp: /lyapunov of %s is not a sweep with lambda_1 and error_1 (columns:%s)", f, h[2:])
        exit status 1
    }
    if (KEY[i] ne KEY[1]) {
        print sprintf("lyapunov.gp: %s sweeps %s, %s sweeps %s: not the same axis", F[1], KEY[1], f, KEY[i])
        exit status 1
    }
    meth = attr(f, "/lyapunov/method")
    T = num(attr(f, "/lyapunov/counted_time_member0"))
    tau = num(attr(f, "/lyapunov/tau"))
    d0 = num(attr(f, "/lyapunov/delta0"))
    LEG[i] = sprintf("%s, T = %g s, τ = %g s%s", \
                     meth eq "two_trajectory" ? "two trajectories" . (attr(f, "system") eq "spring_pendulum" ? " (the thesis's method)" : "") : \
                     meth eq "tangent" ? "tangent-linear system" : esc(meth), T, tau, \
                     meth eq "two_trajectory" ? sprintf(", δ_0 = %s", nice(d0)) : "")
    TOLS[i] = esc(mname(f)) . ", " . tol(f)
    # the energy error, or (damping, drive: W is not integrated with a Lyapunov analysis) its change
    _a = attr(f, "max_energy_error"); CHG[i] = _a eq ""; _a = _a eq "" ? attr(f, "max_energy_change") : _a
    EERR[i] = _a eq "" ? NaN : num(_a)
    NM[i] = int(num(attr(f, "members")))
    SV[i] = attr(f, "sweep_values")
    SHORT[i] = meth eq "two_trajectory" ? "two trajectories" : sprintf("%s, T = %g s", esc(meth), T)
    # the member at the right end (largest swept value): lambda_1 ± error_1 for the subtitle
    stats dsrc(f, "/lyapunov") using 1 nooutput
    xmax_i = STATS_max
    stats dsrc(f, "/lyapunov") using (abs($1 - xmax_i) < 1e-12 * (1 + abs(xmax_i)) ? column(CL1[i]) : NaN) nooutput
    LAST[i] = STATS_max
    stats dsrc(f, "/lyapunov") using (abs($1 - xmax_i) < 1e-12 * (1 + abs(xmax_i)) ? column(CE1[i]) : NaN) nooutput
    LASTE[i] = STATS_max
    LASTX[i] = xmax_i
}
key = KEY[1]
same_tol = 1
do for [i = 2:nf] { if (TOLS[i] ne TOLS[1]) { same_tol = 0 } }
eerr = EERR[1]
do for [i = 2:nf] { if (EERR[i] > eerr) { eerr = EERR[i] } }
anychg = 0
do for [i = 1:nf] { anychg = anychg || CHG[i] }

if (!exists("title")) {
    title = sprintf("%sMaximal Lyapunov exponent λ_1 against %s", exists("fig") ? fig . ": " : "", keyname(key))
}
# the other initial values (the config's initial.* keys but the swept one): "dγ/dt(0) = 0, θ(0) = π, ..."
ics = system(q(cl) . " info " . q(F[1]) . " --attr config 2>/dev/null | awk -v k=" . q(key) . \
             " '/^initial\\./ && $1 != k { v = $3; sub(/^initial\\./, \"\", $1); printf \"%s %s \", $1, v }'")
icname(v) = abs(v - pi) < 1e-15 ? "π" : sprintf("%g", v)
ictext = ""
do for [j = 1:words(ics) / 2] {
    ictext = ictext . sprintf(", %s = %s", keyname("initial." . word(ics, 2 * j - 1)), icname(num(word(ics, 2 * j))))
}
# the sweep: one, or each file's where they differ
same_sweep = 1
do for [i = 2:nf] { if (SV[i] ne SV[1] || NM[i] != NM[1]) { same_sweep = 0 } }
sub1 = sprintf("%s = %s: %d members", keyname(key), SV[1], NM[1])
if (!same_sweep) {
    sub1 = sprintf("%s = %s: %d members (%s)", keyname(key), SV[1], NM[1], SHORT[1])
    do for [i = 2:nf] { sub1 = sub1 . sprintf(", %s: %d members (%s)", SV[i], NM[i], SHORT[i]) }
}
sub1 = sub1 . ictext
sub2 = sprintf("%s; %s = %s (all members%s)", \
               same_tol ? TOLS[1] : TOLS[1] . " | " . TOLS[2] . (nf > 2 ? " | " . TOLS[3] : ""), \
               anychg ? "energy change (effects do work) max |ΔE/E_0|" : "max |ΔE/E_0|", sci(eerr), \
               nf > 1 ? " and files" : "")
# lambda_1 ± error at each file's right end, named with that file's own swept value (one "at" when all
# files end at the same value)
same_x = 1
do for [i = 2:nf] { if (abs(LASTX[i] - LASTX[1]) > 1e-12 * (1 + abs(LASTX[1]))) { same_x = 0 } }
sub3 = "λ_1 ± error" . (same_x ? sprintf(" at %s = %s", keyname(key), icname(LASTX[1])) : "") . ": "
do for [i = 1:nf] {
    sub3 = sub3 . sprintf("%s%.3f ± %.3f (%s%s)", i > 1 ? ", " : "", LAST[i], LASTE[i], SHORT[i], \
                          same_x ? "" : sprintf(", at %s = %s", keyname(key), icname(LASTX[i])))
}
sub3 = sub3 . " 1/s"
# the error bar, in the words of the file (error_estimate of /lyapunov), folded to the figure's width
ebar = system(q(cl) . " info " . q(F[1]) . " --attr /lyapunov/error_estimate 2>/dev/null | fold -s -w 150") . \
       sprintf(" (lyapunov.blocks = %s)", cfg(F[1], "lyapunov.blocks"))

# failed members of file (sweep.on_failure = record): grey lines at their values, each file's line broken there
failmarks = 1
load _dir(exists("ARG0") ? ARG0 : "") . "lib_failed.gp"
sub4 = failnote ne "" ? sprintf("\n{/*0.9 %s}", failnote) : ""

if (exists("verbose") && verbose) { print title; print sub1; print sub2; print sub3; if (failnote ne "") { print failnote } }

set terminal pngcairo enhanced size @size font "sans,11"
set encoding utf8
set output out
do for [_i = 1:nf] { eval incmark(F[_i]) }   # a file whose run stopped early (complete = 0) says so
set grid
set title sprintf("{/:Bold %s}\n{/*0.9 %s}\n{/*0.9 %s}\n{/*0.9 %s}%s", title, sub1, sub2, sub3, sub4) offset 0, -0.3
set xlabel ulab(keyname(key), unitof(F[1], "/lyapunov", key))
set ylabel ulab("λ_1", unitof(F[1], "/lyapunov", "lambda_1"))
set key top left box opaque spacing 1.2 title "λ_1 ± error ({/:Italic error bar: see below})"
set bmargin 7
set label 1 "error bar = " . ebar at screen 0.01, screen 0.045 left font "sans,9" noenhanced
set autoscale xfix
set offsets graph 0.02, graph 0.02, graph 0.05, graph 0.03
set xzeroaxis lt -1 lw 1
array COL[3] = ["#1f77b4", "#d62728", "#7f7f7f"]
# file 1 wide and filled, file 2 thin and open on top of it (where they agree, both show), file 3 thin and dashed
# behind them: drawn in the order 3, 1, 2, the key (keyentry) in file order
array PT[3] = [7, 6, 4]
array PS[3] = [1.5, 1.0, 1.0]
array LW[3] = [3, 1.2, 1]
array DT[3] = [1, 1, 2]
array ORD[3] = [3, 1, 2]
plot for [j = (nf == 3 ? 1 : 2):(nf == 1 ? 2 : 3)] msrc(F[ORD[j]], "/lyapunov", NCOL[ORD[j]]) \
         using ($1 + (ORD[j] - 1) * dodge):(column(CL1[ORD[j]])):(column(CE1[ORD[j]])) \
         with yerrorlines lc rgb COL[ORD[j]] pt PT[ORD[j]] ps PS[ORD[j]] lw LW[ORD[j]] dt DT[ORD[j]] notitle, \
     for [i = 1:nf] keyentry with yerrorlines lc rgb COL[i] pt PT[i] ps PS[i] lw LW[i] dt DT[i] title (LEG[i]), \
     for [_k = 1:(nfail > 0)] keyentry with lines lc rgb failgrey lw 2 title failtitle
set output
