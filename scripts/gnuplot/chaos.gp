# chaos.gp - chaos indicators of a chaoslab file (scene key chaos.indicators): for a sweep, each indicator of
# /chaos against the swept key; for one run, each indicator of /chaos_series (chaos.series = on) against t.
#
# One panel per indicator in the file: MEGNO <Y> (2: regular with shear, 0: isochronous periodic, ~ lambda t/2:
# chaotic), megno_lambda (sweep only: 2 x the slope of <Y> over the second half, an estimate of lambda_1), FLI
# (max over time of log10 |v_i|), SALI and GALI_k on log axes (-> 0 exponentially for chaotic orbits). SALI
# and GALI below 1e-16 (the deviation vectors coincide to round-off; exact 0 is common) are drawn at 1e-16.
# The subtitle names the method and tolerance, the number of deviation vectors and chaos.tau.
#
#   gnuplot -e "cl='build/chaoslab'; file='out/chaos.h5'; out='out/chaos.png'" scripts/gnuplot/chaos.gp
#
# Variables: cl (chaoslab executable, default "chaoslab"), file, out (default: file's name with _chaos.png),
# title (optional: replaces the first title line), size (optional: "W,H" in pixels, default "1200,800").

if (!exists("cl")) cl = "chaoslab"
if (!exists("file")) {
    print "chaos.gp: set file='run.h5' (and cl, out) with gnuplot -e"
    exit status 2
}
if (!exists("out")) out = (strstrt(file, ".h5") ? file[1:strstrt(file, ".h5") - 1] : file) . "_chaos.png"
if (!exists("size")) size = "1200,800"

# ---- helpers: scripts/gnuplot/lib.gp (beside this script, found through ARG0, its path) ----
_dir(s) = strstrt(s, "/") ? s[1:strstrt(s, "/")] . _dir(s[strstrt(s, "/") + 1:]) : ""
load _dir(exists("ARG0") ? ARG0 : "") . "lib.gp"
_m = clbroken("chaos.gp"); if (_m ne "") { print _m; exit status 1 }

hc = dheader(file, "/chaos")
if (hc eq "") {
    print sprintf("chaos.gp: %s has no /chaos (does the scene have [chaos] indicators?)", file)
    exit status 1
}
isind(w) = w eq "megno" || w eq "megno_lambda" || w eq "fli" || w eq "sali" || strstrt(w, "gali_") == 1
swept = !isind(word(hc, 2))
ds = swept ? "/chaos" : "/chaos_series"
h = swept ? hc : dheader(file, "/chaos_series")
if (h eq "") {
    print sprintf("chaos.gp: %s is one run without /chaos_series (set chaos.series = on for the time series)", file)
    exit status 1
}
_m = norows("chaos.gp", file, ds); if (_m ne "") { print _m; exit status 1 }
xname = word(h, 2)
xlab = swept ? ulab(keyname(xname), unitof(file, ds, xname)) : ulab("t", unitof(file, ds, xname))
# the panels: every indicator column, in the file's order
np = 0
array NAME[5]
do for [j = 3:words(h)] { if (isind(word(h, j)) && np < 5) { np = np + 1; NAME[np] = word(h, j) } }
label(n) = n eq "megno" ? "MEGNO ⟨Y⟩ (2: regular, >2: chaotic)" : \
           n eq "megno_lambda" ? "megno\\_lambda = 2 d⟨Y⟩/dt (1/s)" : \
           n eq "fli" ? "FLI = max log_{10} |v_i|" : \
           n eq "sali" ? "SALI (→ 0: chaotic)" : sprintf("GALI_{%s} (→ 0 exponentially: chaotic)", n[6:])
islog(n) = n eq "sali" || strstrt(n, "gali_") == 1
floor16(x) = x < 1e-16 ? 1e-16 : x

members = swept ? sprintf(", %s = %s: %s members", keyname(xname), attr(file, "sweep_values"), attr(file, "members")) : ""
if (!exists("title")) {
    title = sprintf("Chaos indicators of %s%s", esc(attr(file, "system")), members)
}
sub1 = sprintf("%s, %s; %s deviation vectors, chaos.tau = %g%s%s", esc(mname(file)), tol(file), \
               dattr(file, "/chaos", "vectors"), num(dattr(file, "/chaos", "tau")), tunit(file), \
               swept ? "" : sprintf(", t = %s .. %s", cfg(file, "time.start"), cfg(file, "time.end")))

# failed members of a sweep (sweep.on_failure = record): grey lines at their values, the lines broken there
failmarks = swept
load _dir(exists("ARG0") ? ARG0 : "") . "lib_failed.gp"
src = swept ? msrc(file, ds, words(h) - 1) : dsrc(file, ds)

set terminal pngcairo enhanced size @size font "sans,11"
set encoding utf8
set output out
eval incmark(file)   # a file whose run stopped early (complete = 0) says so (lib.gp)
set multiplot layout (np <= 2 ? 1 : 2), (np <= 2 ? np : int((np + 1) / 2)) \
    title sprintf("{/:Bold %s}\n{/*0.9 %s}%s", title, sub1, failline("0.9"))
set grid
set key off
set autoscale xfix
do for [i = 1:np] {
    c = colof(h, NAME[i])
    if (islog(NAME[i])) { set logscale y; set format y "10^{%L}" } else { unset logscale y; set format y "%g" }
    set xlabel xlab
    set ylabel label(NAME[i])
    if (NAME[i] eq "megno") {
        plot src using 1:(column(c)) with linespoints pt 7 ps (swept ? 1 : 0.3) lc rgb "#1f77b4", \
             2 with lines dt 2 lc rgb "#7f7f7f"
    } else {
        if (islog(NAME[i])) {
            plot src using 1:(floor16(column(c))) with linespoints pt 7 ps (swept ? 1 : 0.3) lc rgb "#d62728"
        } else {
            plot src using 1:(column(c)) with linespoints pt 7 ps (swept ? 1 : 0.3) lc rgb "#2ca02c"
        }
    }
}
unset multiplot
set output
