# bifurcation.gp - bifurcation diagram of a chaoslab sweep: /bifurcation, the swept key against a
# recorded coordinate (thesis Fig 3.10: gamma(0) against gamma_dot at every zero of theta_dot).
#
# One dot per recorded crossing. The title names the surface, its direction, the number of points and
# members, the transient dropped; the subtitle how accurate the points are: method and tolerance, the
# distance of the points from the surface (max_residual of /bifurcation) and the
# largest energy error at the crossings of all members (root attribute max_energy_error).
#
#   gnuplot -e "cl='build/chaoslab'; file='out/fig3_10_bifurcation.h5'; out='out/fig3_10.png'" scripts/gnuplot/bifurcation.gp
#
# Variables: cl (chaoslab executable, default "chaoslab"), file, out (default: file's name with
# _bifurcation.png), fig (optional: prefix of the title, e.g. "Fig 3.10"), y (optional: the recorded
# column plotted, default the first recorded one), title (optional: replaces the first title line),
# ps (optional: point size, default 0.25), size (optional: "W,H" in pixels, default "1000,700"), wrap
# (optional: angle columns, separated by spaces; `chaoslab plot` passes /bifurcation's angle_columns): y,
# when it is one and winds more than a turn, is shown wrapped to (-pi, pi], the axis labelled "mod 2π"
# (also when /bifurcation was written wrapped, output.wrap_angles = on, and the wrap changed a value).

if (!exists("cl")) cl = "chaoslab"
if (!exists("file")) {
    print "bifurcation.gp: set file='run.h5' (and cl, out) with gnuplot -e"
    exit status 2
}
if (!exists("out")) out = (strstrt(file, ".h5") ? file[1:strstrt(file, ".h5") - 1] : file) . "_bifurcation.png"
if (!exists("size")) size = "1000,700"
if (!exists("ps")) ps = 0.25

# ---- helpers: scripts/gnuplot/lib.gp (beside this script, found through ARG0, its path) ----
_dir(s) = strstrt(s, "/") ? s[1:strstrt(s, "/")] . _dir(s[strstrt(s, "/") + 1:]) : ""
load _dir(exists("ARG0") ? ARG0 : "") . "lib.gp"
_m = clbroken("bifurcation.gp"); if (_m ne "") { print _m; exit status 1 }

h = dheader(file, "/bifurcation")
if (h eq "") {
    print sprintf("bifurcation.gp: %s has no /bifurcation (does the scene have a [bifurcation] surface and a sweep?)", file)
    exit status 1
}
key = word(h, 2)
if (!exists("y")) y = word(h, 3)
cy = colof(h, y)
if (cy == 0 || words(h) < 3) {
    print sprintf("bifurcation.gp: /bifurcation of %s has no column %s (columns:%s)", file, y, h[2:])
    exit status 1
}
# no point at all (no orbit crossed the surface, or a run stopped before one did): refused, not an empty frame
npts = int(real(system(q(cl) . " dump " . q(file) . " /bifurcation 2>/dev/null | grep -vc '^#'")))
if (npts == 0) {
    print sprintf("bifurcation.gp: /bifurcation of %s has no points (no orbit crossed the surface before the run " . \
                  "ended): nothing to draw", file)
    exit status 1
}
_wc = dattr(file, "/bifurcation", "wrapped_columns"); _wn = dattr(file, "/bifurcation", "wrapped_values")
_wk = (_k = 0, sum [_j = 1:words(_wc)] (word(_wc, _j) eq y ? (_k = _j, 0) : 0), _k)
wrapy = wrapped(y)
if (wrapy) { stats dsrc(file, "/bifurcation") using cy nooutput; wrapy = STATS_max - STATS_min > 2 * pi }
mody = wrapy || (_wk > 0 && int(word(_wn, _wk)) > 0)
wr(v) = wrapy ? wrapto(v) : v
surface = dattr(file, "/bifurcation", "surface")
dir = dattr(file, "/bifurcation", "direction")
res = dattr(file, "/bifurcation", "max_residual")
res = res eq "" ? NaN : num(res)
transient = cfg(file, "time.transient")
t0 = num(cfg(file, "time.start")); t1 = num(cfg(file, "time.end"))
members = int(num(attr(file, "members")))
sweep = attr(file, "sweep_values")
sname = word(surface, 1)
rname = words(surface) == 3 ? "|" . greek(sname) . (word(surface, 3) eq "0" ? "" : " - " . word(surface, 3)) . "|" : "|surface(x)|"
dword = dir eq "both" ? "every crossing" : dir eq "up" ? "upward crossings" : "downward crossings"
if (!exists("title")) {
    title = sprintf("%sBifurcation diagram: %s at %s of %s", exists("fig") ? fig . ": " : "", \
                    greek(y), dword, words(surface) == 3 ? greek(sname) . " = " . word(surface, 3) : surface)
}
sub1 = sprintf("%s = %s: %d members, t = %g … %g%s%s, %d points; %s, %s", keyname(key), sweep, members, t0, t1, tunit(file), \
               (transient ne "" && transient ne "0") ? sprintf(", first %s dropped", transient) : "", npts, \
               esc(mname(file)), tol(file))
sub2 = sprintf("every point on the surface: max %s = %s (root finding + Hénon step); %s at the crossings", \
               rname, res == 0 ? "0 exactly" : sci(res), eacc(file))

set terminal pngcairo enhanced size @size font "sans,11"
set encoding utf8
set output out
eval incmark(file)   # a file whose run stopped early (complete = 0) says so (lib.gp)
set grid
unset key
set title sprintf("{/:Bold %s}\n{/*0.9 %s}\n{/*0.9 %s}", title, sub1, sub2) offset 0, -0.3
set xlabel ulab(keyname(key), unitof(file, "/bifurcation", key))
set ylabel ulab(greek(y) . (mody ? " mod 2π" : ""), unitof(file, "/bifurcation", y))
set autoscale xfix
set offsets graph 0.02, graph 0.02, graph 0.03, graph 0.03
# failed members (sweep.on_failure = record): grey vertical lines at their values, named in the title
failmarks = 1
load _dir(exists("ARG0") ? ARG0 : "") . "lib_failed.gp"
set title sprintf("{/:Bold %s}\n{/*0.9 %s}\n{/*0.9 %s}%s", title, sub1, sub2, failline("0.9")) offset 0, -0.3
plot dsrc(file, "/bifurcation") using 1:(wr(column(cy))) with points pt 7 ps ps lc rgb "#1f77b4"
set output
