# lyapunov_spectrum.gp - the Lyapunov spectrum lambda_1 >= ... >= lambda_k of a chaoslab sweep against the
# swept key, with error bars (an extension of thesis Fig 3.6: all four exponents against gamma(0)), from
# /lyapunov, and below it (with all four exponents of the thesis's system) the checks: the sum of the
# exponents, the pair sum lambda_1 + lambda_4 and the two zero exponents lambda_2, lambda_3.
#
# Upper panel: one point per member and exponent, lambda_i ± error_i. Lower panel (log scale, only with
# k = 4 exponents): |sum_i lambda_i| (the mean trace of the Jacobian: 0 for the thesis's Hamiltonian system
# with its constant mass matrix, so what shows is rounding), |lambda_1 + lambda_4| (= |lambda_2 + lambda_3|
# by the sum; 0 in the limit T -> infinity for a Hamiltonian system: what shows is the finite-time error)
# and |lambda_2|, |lambda_3| (0 in the limit: the flow direction and the energy), against ln T / T.
# Members whose value is exactly 0 cannot be drawn on the log scale and are said so. The subtitle says how accurate the
# points are: integrator and tolerance, the largest energy error of all members, the spectrum at the right
# end; the footer what the error bar is (the error_estimate attribute of /lyapunov, verbatim).
#
#   gnuplot -e "cl='build/chaoslab'; file='out/fig3_6_spectrum_sweep.h5'; out='out/fig3_6_spectrum.png'" scripts/gnuplot/lyapunov_spectrum.gp
#
# Variables: cl (chaoslab executable, default "chaoslab"), file, out (default: file's name with
# _spectrum.png), fig (optional: prefix of the title, e.g. "Fig 3.6"), title (optional: replaces the first
# title line), size (optional: "W,H" in pixels, default "1100,900").

if (!exists("cl")) cl = "chaoslab"
if (!exists("file")) {
    print "lyapunov_spectrum.gp: set file='run.h5' (and cl, out) with gnuplot -e"
    exit status 2
}
if (!exists("out")) out = (strstrt(file, ".h5") ? file[1:strstrt(file, ".h5") - 1] : file) . "_spectrum.png"
if (!exists("size")) size = "1100,900"

# ---- helpers: scripts/gnuplot/lib.gp (beside this script, found through ARG0, its path) ----
_dir(s) = strstrt(s, "/") ? s[1:strstrt(s, "/")] . _dir(s[strstrt(s, "/") + 1:]) : ""
load _dir(exists("ARG0") ? ARG0 : "") . "lib.gp"
_m = clbroken("lyapunov_spectrum.gp"); if (_m ne "") { print _m; exit status 1 }

h = dheader(file, "/lyapunov")
if (h eq "") {
    print sprintf("lyapunov_spectrum.gp: %s has no /lyapunov (does the scene have [lyapunov] exponents >= 1?)", file)
    exit status 1
}
_m = norows("lyapunov_spectrum.gp", file, "/lyapunov"); if (_m ne "") { print _m; exit status 1 }
key = word(h, 2)
c1 = colof(h, "lambda_1"); e1 = colof(h, "error_1")
if (key eq "lambda_1" || c1 == 0 || e1 == 0) {
    print sprintf("lyapunov_spectrum.gp: /lyapunov of %s is not a sweep with lambda_i and error_i (columns:%s)", file, h[2:])
    exit status 1
}
nexp = 0
do for [j = 2:words(h)] { if (strstrt(word(h, j), "lambda_") == 1) { nexp = nexp + 1 } }
if (nexp < 2) {
    print sprintf("lyapunov_spectrum.gp: %s has one exponent only (lyapunov.exponents = 1): use lyapunov.gp", file)
    exit status 1
}
meth = attr(file, "/lyapunov/method")
T = num(attr(file, "/lyapunov/counted_time_member0"))
tau = num(attr(file, "/lyapunov/tau"))
members = int(num(attr(file, "members")))
lsum(dummy) = sum [_i = 0:nexp - 1] column(c1 + _i)
lpair(i) = column(c1 + i - 1) + column(c1 + nexp - i)
stats dsrc(file, "/lyapunov") using 1 nooutput
xmax = STATS_max
atend(c) = abs($1 - xmax) < 1e-12 * (1 + abs(xmax)) ? column(c) : NaN
stats dsrc(file, "/lyapunov") using (abs(lsum(0))) nooutput
maxsum = STATS_max
stats dsrc(file, "/lyapunov") using (lsum(0) == 0 ? 1 : 0) nooutput
zerosum = int(STATS_sum)
# the spectrum at the right end
endtxt = ""
do for [i = 1:nexp] {
    stats dsrc(file, "/lyapunov") using (atend(c1 + i - 1)) nooutput
    v = STATS_max
    stats dsrc(file, "/lyapunov") using (atend(e1 + i - 1)) nooutput
    endtxt = endtxt . sprintf("%sλ_%d = %+.4f ± %.4f", i > 1 ? ", " : "", i, v, STATS_max)
}
# the other initial values (the config's initial.* keys but the swept one): "dγ/dt(0) = 0, θ(0) = π, ..."
ics = system(q(cl) . " info " . q(file) . " --attr config 2>/dev/null | awk -v k=" . q(key) . \
             " '/^initial\\./ && $1 != k { v = $3; sub(/^initial\\./, \"\", $1); printf \"%s %s \", $1, v }'")
icname(v) = abs(v - pi) < 1e-15 ? "π" : sprintf("%g", v)
ictext = ""
do for [j = 1:words(ics) / 2] {
    ictext = ictext . sprintf(", %s = %s", keyname("initial." . word(ics, 2 * j - 1)), icname(num(word(ics, 2 * j))))
}
if (!exists("title")) {
    title = sprintf("%sLyapunov spectrum %s against %s", exists("fig") ? fig . ": " : "", \
                    nexp == 2 ? "λ_1 ≥ λ_2" : sprintf("λ_1 ≥ … ≥ λ_%d", nexp), keyname(key))
}
sub1 = sprintf("%s = %s: %d members%s", keyname(key), attr(file, "sweep_values"), members, ictext)
sub2 = sprintf("%s, T = %g s, τ = %g s; %s, %s; %s (all members)", \
               meth eq "tangent" ? "tangent-linear system (exact Jacobian, QR)" : esc(meth), \
               T, tau, esc(mname(file)), tol(file), eacc(file))
sub3 = sprintf("at %s = %g: %s 1/s", keyname(key), xmax, endtxt)
ebar = system(q(cl) . " info " . q(file) . " --attr /lyapunov/error_estimate 2>/dev/null | fold -s -w 150") . \
       sprintf(" (lyapunov.blocks = %s)", cfg(file, "lyapunov.blocks"))
xunit = unitof(file, "/lyapunov", key)
lunit = unitof(file, "/lyapunov", "lambda_1")

set terminal pngcairo enhanced size @size font "sans,11"
set encoding utf8
set output out
eval incmark(file)   # a file whose run stopped early (complete = 0) says so (lib.gp)
array COL[8] = ["#d62728", "#2ca02c", "#ff7f0e", "#1f77b4", "#9467bd", "#8c564b", "#e377c2", "#17becf"]
array PT[8] = [7, 5, 9, 11, 13, 15, 7, 5]
# the checks below the exponents need the whole spectrum of the thesis's system (four exponents)
four = nexp == 4
# failed members (sweep.on_failure = record): grey lines at their values in both panels, the lines broken there
failmarks = 1
load _dir(exists("ARG0") ? ARG0 : "") . "lib_failed.gp"
src = msrc(file, "/lyapunov", words(h) - 1)
set multiplot
# ---- upper panel: the exponents ----
set origin 0, (four ? 0.36 : 0.07)
set size 1, (four ? 0.64 : 0.93)
set lmargin 12; set rmargin 3
set tmargin 6.5; set bmargin 3
set title sprintf("{/:Bold %s}\n{/*0.9 %s}\n{/*0.9 %s}\n{/*0.9 %s}%s", title, sub1, sub2, sub3, \
                 failnote ne "" ? "\n{/*0.9 " . failnote . "}" : "") offset 0, -0.3
set grid
set xlabel ulab(keyname(key), xunit) offset 0, 0.5
set ylabel ulab("λ_i", lunit)
set key top left Left reverse box opaque title "λ_i ± error" spacing 1.1
set autoscale xfix
set offsets graph 0.02, graph 0.02, graph 0.05, graph 0.05
set xzeroaxis lt -1 lw 1
if (!four) {
    set label 2 "error bar = " . ebar at screen 0.01, screen 0.035 left font "sans,9" noenhanced
}
plot for [i = 1:nexp] src using 1:(column(c1 + i - 1)):(column(e1 + i - 1)) \
         with yerrorlines lc rgb COL[i] pt PT[i] ps 1.0 lw 1.5 title sprintf("λ_%d", i), \
     for [_k = 1:(nfail > 0)] keyentry with lines lc rgb failgrey lw 2 title failtitle
# ---- lower panel: the checks ----
if (four) {
    # With four exponents (the thesis's system: two degrees of freedom, Hamiltonian) the pair sums are tied by
    # the sum: lambda_1 + lambda_4 = -(lambda_2 + lambda_3), so one curve shows both; lambda_2 and lambda_3
    # belong to the flow direction and the energy and are 0 in the limit, like the pair sum: their finite-time
    # size is compared with ln T / T.
    unset title
    set origin 0, 0.07
    set size 1, 0.31
    set tmargin 1; set bmargin 3.5
    set logscale y
    set format y "10^{%T}"
    set ylabel ulab("|λ|", lunit)
    set xlabel ulab(keyname(key), xunit) offset 0, 0.3
    unset xzeroaxis
    set key inside center center horizontal maxrows 3 box opaque title "checks (log scale; exact zeros not drawn)" font "sans,10" spacing 1.1
    set label 1 sprintf("max |Σλ_i| = %s%s%s", sci(maxsum), usuf(lunit), \
                        zerosum > 0 ? sprintf(" (%d member%s with Σλ_i = 0 exactly)", zerosum, zerosum > 1 ? "s" : "") : "") \
        at graph 0.01, graph 0.2 left front font "sans,9"
    # footer: what the error bar is
    set label 2 "error bar = " . ebar at screen 0.01, screen 0.035 left font "sans,9" noenhanced
    pos(x) = abs(x) > 0 ? abs(x) : NaN
    stats dsrc(file, "/lyapunov") using (pos(lsum(0))) nooutput
    ymin = STATS_min
    stats dsrc(file, "/lyapunov") using (pos(lpair(1))) nooutput
    ymax = STATS_max
    do for [i = 2:3] {
        stats dsrc(file, "/lyapunov") using (pos(column(c1 + i - 1))) nooutput
        ymax = STATS_max > ymax ? STATS_max : ymax
    }
    lnT = log(T) / T
    set yrange [10**floor(log10(ymin) - 1.5):10**ceil(log10(ymax > lnT ? ymax : lnT) + 0.3)]
    set offsets graph 0.02, graph 0.02, 0, 0
    plot src using 1:(pos(lsum(0))) with linespoints lc rgb "black" pt 7 ps 0.7 lw 1.5 \
             title "|λ_1 + λ_2 + λ_3 + λ_4| = |mean trace of J|: 0 up to rounding", \
         src using 1:(pos(lpair(1))) with linespoints lc rgb "#9467bd" pt 13 ps 0.7 lw 1 \
             title "|λ_1 + λ_4| = |λ_2 + λ_3| (→ 0 as T → ∞)", \
         for [i = 2:3] src using 1:(pos(column(c1 + i - 1))) \
             with linespoints lc rgb COL[i] pt PT[i] ps 0.7 lw 1 dt 2 title sprintf("|λ_%d| (→ 0 as T → ∞)", i), \
         lnT with lines lc rgb "#7f7f7f" lw 1.5 dt 4 title sprintf("ln T / T = %.1e (T = %g s)", lnT, T)
}
unset multiplot
set output
