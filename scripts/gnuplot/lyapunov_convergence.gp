# lyapunov_convergence.gp - convergence of the Lyapunov exponents of one chaoslab run: the running estimates
# lambda_i(t) of /lyapunov_history against t on a log time axis (left), and |lambda_i(t)| on log-log axes
# (right), where the slow ln t / t decay of the exponents that are 0 in the limit (lambda_2, lambda_3 of the
# thesis's system: the flow direction and the energy) is a straight line.
#
# Left: lambda_i(t), the final value lambda_i(T) ± error_i of /lyapunov as a band, and the time
# thesis_T (default 100 s: the thesis's Fig 3.6 span) marked. Right: |lambda_i(t)| and the reference ln t / t.
# The subtitle says how accurate the estimates are: method, tau, integrator and tolerance, the largest
# energy error, the final values; the footer what the error is (the error_estimate attribute, verbatim).
#
#   gnuplot -e "cl='build/chaoslab'; file='out/fig3_6_convergence.h5'; out='out/fig3_6_convergence.png'" scripts/gnuplot/lyapunov_convergence.gp
#
# Variables: cl (chaoslab executable, default "chaoslab"), file, out (default: file's name with
# _convergence.png), member (with a sweep: the swept value of the member drawn, default the last member),
# thesis_T (s, time marked, default 100 for the thesis's spring_pendulum, 0 = none for other systems),
# fig (optional: prefix of the title, e.g. "Fig 3.6"),
# title (optional: replaces the first title line), size (optional: "W,H" in pixels, default "1400,700").

if (!exists("cl")) cl = "chaoslab"
if (!exists("file")) {
    print "lyapunov_convergence.gp: set file='run.h5' (and cl, out) with gnuplot -e"
    exit status 2
}
if (!exists("out")) out = (strstrt(file, ".h5") ? file[1:strstrt(file, ".h5") - 1] : file) . "_convergence.png"
if (!exists("size")) size = "1400,700"

# ---- helpers: scripts/gnuplot/lib.gp (beside this script, found through ARG0, its path) ----
_dir(s) = strstrt(s, "/") ? s[1:strstrt(s, "/")] . _dir(s[strstrt(s, "/") + 1:]) : ""
load _dir(exists("ARG0") ? ARG0 : "") . "lib.gp"
_m = clbroken("lyapunov_convergence.gp"); if (_m ne "") { print _m; exit status 1 }
# the thesis's T only for the thesis's system (a system of one's own was never in the thesis)
if (!exists("thesis_T")) thesis_T = attr(file, "system") eq "spring_pendulum" ? 100 : 0

h = dheader(file, "/lyapunov_history")
hl = dheader(file, "/lyapunov")
if (h eq "" || hl eq "") {
    print sprintf("lyapunov_convergence.gp: %s has no /lyapunov_history (does the scene have [lyapunov] exponents >= 1?)", file)
    exit status 1
}
# no row (a run stopped before its first re-orthonormalisation): refused, not drawn from nothing
if (int(real(system(q(cl) . " dump " . q(file) . " /lyapunov_history 2>/dev/null | grep -vc '^#'"))) == 0 || \
    int(real(system(q(cl) . " dump " . q(file) . " /lyapunov 2>/dev/null | grep -vc '^#'"))) == 0) {
    print sprintf("lyapunov_convergence.gp: /lyapunov_history or /lyapunov of %s has no rows (the run stopped " . \
                  "before its first re-orthonormalisation): nothing to draw", file)
    exit status 1
}
swept = word(h, 2) ne "t"
key = swept ? word(h, 2) : ""
ct = colof(h, "t"); c1 = colof(h, "lambda_1")
cl1 = colof(hl, "lambda_1"); ce1 = colof(hl, "error_1")
nexp = 0
do for [j = 2:words(h)] { if (strstrt(word(h, j), "lambda_") == 1) { nexp = nexp + 1 } }
# the member: rows of both datasets whose first column is its value (awk, relative tolerance 1e-12)
if (swept && !exists("member")) {
    stats dsrc(file, "/lyapunov") using 1 nooutput
    member = STATS_max
}
sel(d) = swept ? dsrc(file, d) . sprintf(" | awk -v v=%.17g '/^#/ || ($1 - v) ^ 2 <= 1e-24 * (1 + v * v)'", member) : dsrc(file, d)
stats sel("/lyapunov_history") using ct nooutput
if (STATS_records == 0) {
    print sprintf("lyapunov_convergence.gp: %s has no member %s = %g", file, key, member)
    exit status 1
}
nrows = STATS_records
tmin = STATS_min; tmax = STATS_max
array LAM[nexp]; array ERR[nexp]
do for [i = 1:nexp] {
    stats sel("/lyapunov") using (column(cl1 + i - 1)) nooutput
    LAM[i] = STATS_max
    stats sel("/lyapunov") using (column(ce1 + i - 1)) nooutput
    ERR[i] = STATS_max
}
meth = attr(file, "/lyapunov/method")
tau = num(attr(file, "/lyapunov/tau"))
# the initial value named in the title: the scene's first (gamma of the spring pendulum), with its unit
k0 = system(q(cl) . " info " . q(file) . " --attr config 2>/dev/null | awk '/^initial[.]/ { print $1; exit }'")
u0 = k0 eq "" ? "" : system(q(cl) . " info " . q(file) . " --attr config 2>/dev/null | awk -v k=" . q(k0) . \
                            " '$1 == k { sub(/^[^#]*#? */, \"\"); print; exit }'")
# lambda_1 at the thesis's T (the history row nearest to it)
if (thesis_T > tmin && thesis_T <= tmax) {
    # (the nearest, not one within tau/2: a long run's history is thinned to log-spaced rows)
    stats sel("/lyapunov_history") using (abs(column(ct) - thesis_T)) nooutput
    _dmin = STATS_min
    stats sel("/lyapunov_history") using (abs(column(ct) - thesis_T) <= _dmin * (1 + 1e-9) ? column(c1) : NaN) nooutput
    lam_thesis = STATS_records > 0 ? STATS_mean : NaN
} else {
    lam_thesis = NaN
}
ic = swept ? sprintf("%s = %g (a member of %s = %s)", keyname(key), member, keyname(key), attr(file, "sweep_values")) : \
             (k0 eq "" ? "" : sprintf("%s = %g%s", keyname(k0), num(cfg(file, k0)), usuf(u0)))
if (!exists("title")) {
    title = sprintf("%sConvergence of the Lyapunov exponents: running estimates λ_i(t), %s", exists("fig") ? fig . ": " : "", ic)
}
sub1 = sprintf("%s, %d exponent%s, re-orthonormalised every τ = %g s (%d history rows, t = %g … %g s); %s, %s; %s", \
               meth eq "tangent" ? "tangent-linear system (exact Jacobian, QR)" : \
               meth eq "two_trajectory" ? "two trajectories" : esc(meth), nexp, nexp > 1 ? "s" : "", tau, nrows, tmin, tmax, \
               esc(mname(file)), tol(file), eacc(file))
sub2 = sprintf("λ_i(T = %g s) ± error:", tmax)
do for [i = 1:nexp] { sub2 = sub2 . sprintf("%s λ_%d = %+.4f ± %.4f", i > 1 ? "," : "", i, LAM[i], ERR[i]) }
sub2 = sub2 . " 1/s" . (isnan(lam_thesis) ? "" : sprintf("; at the thesis's T = %g s: λ_1 = %.3f 1/s", thesis_T, lam_thesis))
ebar = system(q(cl) . " info " . q(file) . " --attr /lyapunov/error_estimate 2>/dev/null | fold -s -w 190") . \
       sprintf(" (lyapunov.blocks = %s)", cfg(file, "lyapunov.blocks"))
tunit = unitof(file, "/lyapunov_history", "t")
lunit = unitof(file, "/lyapunov_history", "lambda_1")

set terminal pngcairo enhanced size @size font "sans,11"
set encoding utf8
set output out
eval incmark(file)   # a file whose run stopped early (complete = 0) says so (lib.gp)
array COL[8] = ["#d62728", "#2ca02c", "#ff7f0e", "#1f77b4", "#9467bd", "#8c564b", "#e377c2", "#17becf"]
# right panel: the last exponent dashed (with four, |lambda_4| = |lambda_1| nearly and lies on top of it)
array DTS[8] = [1, 1, 1, 1, 1, 1, 1, 1]
if (nexp > 1) { DTS[nexp] = 2 }
# a sweep's failed members (sweep.on_failure = record) have no history: the member drawn is a finished one
if (swept) { load _dir(exists("ARG0") ? ARG0 : "") . "lib_failed.gp" } else { failnote = "" }
set multiplot title sprintf("{/:Bold %s}\n{/*0.9 %s}\n{/*0.9 %s}%s", title, sub1, sub2, \
                           failnote ne "" ? "\n{/*0.9 " . failnote . "}" : "")
# ---- left: lambda_i(t), log time axis ----
set origin 0, 0.06
set size 0.5, 0.82
set lmargin 10; set rmargin 3; set tmargin 1; set bmargin 3.5
set grid
set logscale x
set format x "10^{%T}"
set xrange [tmin:tmax]
set xlabel ulab("t", tunit)
set ylabel ulab("λ_i(t)", lunit)
set key bottom right box opaque title "running estimate; band: λ_i(T) ± error" font "sans,10"
# [-2, 2] (the thesis's exponents), widened to every final lambda_i (Lorenz: lambda_3 = -14.6)
ylo = -2; yhi = 2
do for [i = 1:nexp] { ylo = LAM[i] < ylo + 0.5 ? floor(LAM[i] - 1) : ylo; yhi = LAM[i] > yhi - 0.5 ? ceil(LAM[i] + 1) : yhi }
set yrange [ylo:yhi]
if (ylo == -2 && yhi == 2) { set ytics 0.5 } else { set ytics autofreq }
set xzeroaxis lt -1 lw 1
# the marker only inside the axis (at T = t_max the subtitle says it)
mark = !isnan(lam_thesis) && thesis_T < tmax * (1 - 1e-9)
if (mark) {
    set arrow 1 from thesis_T, graph 0 to thesis_T, graph 1 nohead lc rgb "#555555" dt 3 lw 1.5 front
    # right of the line, or left of it in the right quarter of the axis (the text stays inside the panel)
    set label 1 sprintf("thesis: T = %g s", thesis_T) at thesis_T, graph 0.96 offset 0.5, 0 left font "sans,9" front
    if (log(thesis_T / tmin) > 0.75 * log(tmax / tmin)) { set label 1 offset -0.5, 0 right }
}
plot for [i = 1:nexp] '+' using 1:(LAM[i] - ERR[i]):(LAM[i] + ERR[i]) with filledcurves \
         lc rgb COL[i] fs transparent solid 0.25 noborder notitle, \
     for [i = 1:nexp] sel("/lyapunov_history") using ct:(column(c1 + i - 1)) with lines lc rgb COL[i] lw 1.5 \
         title sprintf("λ_%d(t)", i)
# ---- right: |lambda_i(t)|, log-log ----
set origin 0.5, 0.06
set size 0.5, 0.82
unset arrow 1; unset label 1
set logscale xy
set format y "10^{%T}"
# the lowest |lambda_i(T)| two decades down, and three decades of room above the largest for the key
ylo = 1e300; yhi = 0
do for [i = 1:nexp] {
    ylo = abs(LAM[i]) > 0 && abs(LAM[i]) < ylo ? abs(LAM[i]) : ylo
    yhi = abs(LAM[i]) > yhi ? abs(LAM[i]) : yhi
}
ylo = ylo > 1e299 ? 1e-6 : ylo
yhi = yhi > 0 ? yhi : 1
set yrange [10**floor(log10(ylo) - 2):10**ceil(log10(yhi) + 2.5)]
set ytics 10
set mytics 10
unset xzeroaxis
set ylabel ulab("|λ_i(t)|", lunit)
set key top right horizontal maxrows 3 box opaque title "" font "sans,10"
if (mark) {
    set arrow 1 from thesis_T, graph 0 to thesis_T, graph 1 nohead lc rgb "#555555" dt 3 lw 1.5 front
}
set label 2 "error = " . ebar at screen 0.01, screen 0.03 left font "sans,9" noenhanced
pos(x) = abs(x) > 0 ? abs(x) : NaN
plot for [i = 1:nexp] sel("/lyapunov_history") using ct:(pos(column(c1 + i - 1))) with lines lc rgb COL[i] lw 1.5 \
         dt DTS[i] title sprintf("|λ_%d(t)|%s", i, i == nexp && nexp == 4 ? " (≈ |λ_1(t)|: dashed)" : ""), \
     '+' using 1:($1 > 1 ? log($1) / $1 : NaN) with lines lc rgb "black" lw 1.5 dt 4 title "ln t / t: how a zero exponent decays"
unset multiplot
set output
