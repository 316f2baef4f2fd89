# verify.gp - a verified chaoslab run (verify.on) against its reference: max |x - x_ref| over the
# state at every output time (log scale), the threshold verify.threshold and the trust horizon, the
# first time the difference passes it; |E - E_ref| beside it where the system has an energy.
#
#   gnuplot -e "cl='build/chaoslab'; file='run.h5'; out='run_verify.png'" scripts/gnuplot/verify.gp
#
# Variables: cl (chaoslab executable, default "chaoslab"), file, out (default: file's name with
# _verify.png), title (optional).

if (!exists("cl")) cl = "chaoslab"
if (!exists("file")) {
    print "verify.gp: set file='run.h5' (and cl, out) with gnuplot -e"
    exit status 2
}
if (!exists("out")) out = (strstrt(file, ".h5") ? file[1:strstrt(file, ".h5") - 1] : file) . "_verify.png"

# ---- helpers: scripts/gnuplot/lib.gp (beside this script, found through ARG0, its path) ----
_dir(s) = strstrt(s, "/") ? s[1:strstrt(s, "/")] . _dir(s[strstrt(s, "/") + 1:]) : ""
load _dir(exists("ARG0") ? ARG0 : "") . "lib.gp"
_m = clbroken("verify.gp"); if (_m ne "") { print _m; exit status 1 }

h = dheader(file, "/verify")
if (h eq "") {
    print sprintf("verify.gp: %s has no /verify (run the scene with --verify or verify.on = on)", file)
    exit status 1
}
if (attr(file, "sweep_key") ne "") {
    print sprintf("verify.gp: %s is a sweep: the figure draws one run", file)
    exit status 1
}
cs = colof(h, "state_difference"); ce = colof(h, "energy_difference")
thr = num(dattr(file, "/verify", "threshold"))
H = horizon(file)
rm = dattr(file, "/verify", "reference_method")
rt = num(dattr(file, "/verify", "reference_rtol"))
if (!exists("title")) {
    title = sprintf("%s, %s against %s at rtol = %s (another engine)", esc(mname(file)), tol(file), esc(rm), nice(rt))
}
sub = isnan(H) ? sprintf("no trust horizon: max |x - x_{ref}| = %s ≤ threshold %s at every output", \
                         sci(num(dattr(file, "/verify", "max_state_difference"))), nice(thr)) \
               : sprintf("trust horizon t = %g s: max |x - x_{ref}| passes the threshold %s there", H, nice(thr))

set terminal pngcairo enhanced size 900, 600 font "sans,11"
set encoding utf8
set output out
eval incmark(file)   # a file whose run stopped early (complete = 0) says so (lib.gp)
set title sprintf("{/:Bold %s}\n{/*0.9 %s}", title, sub)
set grid
set logscale y
set format y "10^{%L}"
set xlabel "t (s)"
set ylabel "difference from the reference"
set key top left Left reverse
set autoscale xfix
if (!isnan(H)) {
    set object 1 rect from first H, graph 0 to graph 1, graph 1 behind fc rgb "#e4e4e4" fs solid 1.0 noborder
    set arrow 1 from first H, graph 0 to first H, graph 1 nohead lc rgb "#d62728" dt 2
}
zero(v) = v > 0 ? v : NaN
ds = "max |x - x_{ref}| (state units)"; th = sprintf("verify.threshold = %s", nice(thr))
if (ce > 0) {
    plot dsrc(file, "/verify") using 1:(zero(column(cs))) with lines lw 1.3 lc rgb "#1f77b4" title ds, \
         dsrc(file, "/verify") using 1:(zero(column(ce))) with lines lw 1 lc rgb "#ff7f0e" \
         title ulab("|E - E_{ref}|", unitof(file, "/verify", "energy_difference")), \
         thr with lines dt 3 lw 1.2 lc rgb "#d62728" title th
} else {
    plot dsrc(file, "/verify") using 1:(zero(column(cs))) with lines lw 1.3 lc rgb "#1f77b4" title ds, \
         thr with lines dt 3 lw 1.2 lc rgb "#d62728" title th
}
set output
