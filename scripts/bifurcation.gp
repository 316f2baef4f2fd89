# bifurcation.gp - bifurcation diagram of a chaoslab sweep: /bifurcation, the swept key against a
# recorded coordinate (thesis Fig 3.10: gamma(0) against gamma_dot at every zero of theta_dot).
#
# One dot per recorded crossing. The title names the surface, its direction, the number of points and
# members, the transient dropped; the subtitle how accurate the points are: method and tolerance, the
# distance of the points from the surface (max_residual of /bifurcation, read with h5dump) and the
# largest energy error at the crossings of all members (root attribute max_energy_error).
#
#   gnuplot -e "cl='build/chaoslab'; file='out/fig3_10_bifurcation.h5'; out='out/fig3_10.png'" scripts/bifurcation.gp
#
# Variables: cl (chaoslab executable, default "chaoslab"), file, out (default: file's name with
# _bifurcation.png), fig (optional: prefix of the title, e.g. "Fig 3.10"), y (optional: the recorded
# column plotted, default the first recorded one), title (optional: replaces the first title line),
# ps (optional: point size, default 0.25), size (optional: "W,H" in pixels, default "1000,700").

if (!exists("cl")) cl = "chaoslab"
if (!exists("file")) {
    print "bifurcation.gp: set file='run.h5' (and cl, out) with gnuplot -e"
    exit status 2
}
if (!exists("out")) out = (strstrt(file, ".h5") ? file[1:strstrt(file, ".h5") - 1] : file) . "_bifurcation.png"
if (!exists("size")) size = "1000,700"
if (!exists("ps")) ps = 0.25

# ---- helpers (the same in every chaoslab script) ----
q(s) = "'" . s . "'"
attr(f, a) = system(q(cl) . " info " . q(f) . " --attr " . a . " 2>/dev/null")
esc(s) = (_p = strstrt(s, "_")) ? s[1:_p - 1] . "\\_" . esc(s[_p + 1:]) : s
isnan(x) = (x != x)
# gnuplot 5.4 reads "1e-10" (no decimal point) as 1 plus trailing garbage: insert ".0" first
num(s) = (_k = strstrt(s, "e"), _k > 1 && !strstrt(s, ".") && s ne "none" ? real(s[1:_k - 1] . ".0" . s[_k:]) : real(s))
_e(x) = floor(log10(abs(x)) + 1e-12)
_m(x) = abs(x) / 10.0**_e(x)
sci(x) = isnan(x) ? "n/a" : (x == 0 ? "0" : (sprintf("%.1f", _m(x)) eq "10.0" ? \
         sprintf("1.0×10^{%d}", _e(x) + 1) : sprintf("%.1f×10^{%d}", _m(x), _e(x))))
nice(x) = isnan(x) ? "n/a" : (x > 0 && abs(_m(x) - 1) < 1e-9 ? sprintf("1e%d", _e(x)) : sprintf("%g", x))
mname(f) = (_a = attr(f, "method_alias"), _a ne "" ? _a : attr(f, "method"))
tol(f) = attr(f, "step_mode") eq "fixed" ? sprintf("dt = %g s", num(attr(f, "dt"))) : \
         sprintf("rtol = %s, atol = %s", nice(num(attr(f, "rtol"))), nice(num(attr(f, "atol"))))
colof(h, name) = (_c = 0, sum [_j = 2:words(h)] (word(h, _j) eq name ? (_c = _j - 1, 0) : 0), _c)
# a key of the resolved configuration (root attribute "config"), without its unit comment
cfg(f, k) = system(q(cl) . " info " . q(f) . " --attr config 2>/dev/null | awk -v k=" . q(k) . \
            " 'index($0, k \" = \") == 1 { v = substr($0, length(k) + 4); sub(/ *#.*/, \"\", v); print v; exit }'")
# an attribute of a dataset (chaoslab info shows root attributes only): h5dump, "" without it
dattr(f, d, a) = system("h5dump -m %.17g -a " . q(d . "/" . a) . " " . q(f) . " 2>/dev/null | " . \
                 "awk '/\\(0\\):/ { sub(/^[^:]*: */, \"\"); gsub(/\"/, \"\"); print; exit }'")
dheader(f, d) = system(q(cl) . " dump " . q(f) . " " . d . " 2>/dev/null | head -n 1")
dsrc(f, d) = "< " . q(cl) . " dump " . q(f) . " " . d
greek(n) = n eq "gamma" ? "γ" : n eq "theta" ? "θ" : n eq "gamma_dot" ? "dγ/dt" : n eq "theta_dot" ? "dθ/dt" : esc(n)
# initial.gamma -> γ(0)
keyname(k) = strstrt(k, "initial.") == 1 ? greek(k[9:]) . "(0)" : esc(k)
unitof(f, d, n) = (_h = dheader(f, d), _u = system(q(cl) . " info " . q(f) . " 2>/dev/null | awk -v d=" . q(d) . \
                  " '$1 == d { f = 1 } f && $1 == \"units:\" { print; exit }'"), word(_u, colof(_h, n) + 1))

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
stats dsrc(file, "/bifurcation") using 1 nooutput
npts = STATS_records
surface = dattr(file, "/bifurcation", "surface")
dir = dattr(file, "/bifurcation", "direction")
res = dattr(file, "/bifurcation", "max_residual")
res = res eq "" ? NaN : num(res)
transient = cfg(file, "time.transient")
t0 = num(cfg(file, "time.start")); t1 = num(cfg(file, "time.end"))
members = int(num(attr(file, "members")))
sweep = attr(file, "sweep_values")
eerr = num(attr(file, "max_energy_error"))
sname = word(surface, 1)
rname = words(surface) == 3 ? "|" . greek(sname) . "|" : "|surface(x)|"
dword = dir eq "both" ? "every crossing" : dir eq "up" ? "upward crossings" : "downward crossings"
if (!exists("title")) {
    title = sprintf("%sBifurcation diagram: %s at %s of %s", exists("fig") ? fig . ": " : "", \
                    greek(y), dword, words(surface) == 3 ? greek(sname) . " = " . word(surface, 3) : surface)
}
sub1 = sprintf("%s = %s: %d members, t = %g … %g s%s, %d points; %s, %s", keyname(key), sweep, members, t0, t1, \
               (transient ne "" && transient ne "0") ? sprintf(", first %s dropped", transient) : "", npts, \
               esc(mname(file)), tol(file))
sub2 = sprintf("every point on the surface: max %s = %s (root finding + Hénon step); max |ΔE/E_0| = %s at the crossings", \
               rname, res == 0 ? "0 exactly" : sci(res), sci(eerr))

set terminal pngcairo enhanced size @size font "sans,11"
set encoding utf8
set output out
set grid
unset key
set title sprintf("{/:Bold %s}\n{/*0.9 %s}\n{/*0.9 %s}", title, sub1, sub2) offset 0, -0.3
set xlabel sprintf("%s (%s)", keyname(key), unitof(file, "/bifurcation", key))
set ylabel sprintf("%s (%s)", greek(y), unitof(file, "/bifurcation", y))
set autoscale xfix
set offsets graph 0.02, graph 0.02, graph 0.03, graph 0.03
plot dsrc(file, "/bifurcation") using 1:cy with points pt 7 ps ps lc rgb "#1f77b4"
set output
