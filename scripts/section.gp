# section.gp - Poincaré section of one chaoslab run: the crossings in /section, theta vs theta_dot
# (thesis Figs 3.7-3.9: surface gamma = 0 crossed with gamma_dot > 0).
#
# One point per recorded crossing. The title names the initial state gamma(0), the surface and direction,
# the number of crossings and the time span; the subtitle says how accurate the points are: method and
# tolerance, how far the points lie from the surface (max_residual of /section, read with h5dump) and the
# largest energy error at the crossings (root attribute max_energy_error).
#
#   gnuplot -e "cl='build/chaoslab'; file='out/fig3_8_section_gamma1_4.h5'; out='out/fig3_8.png'" scripts/section.gp
#
# Variables: cl (chaoslab executable, default "chaoslab"), file, out (default: file's name with
# _section.png), fig (optional: prefix of the title, e.g. "Fig 3.8"), x, y (optional: the column
# names plotted, default theta and theta_dot), title (optional: replaces the first title line),
# ps (optional: point size, default 0.35, 0.2 above 10000 points), size (optional: "W,H" in pixels,
# default "900,750"). A sweep (first column the swept key) colours the points by the member's value.

if (!exists("cl")) cl = "chaoslab"
if (!exists("file")) {
    print "section.gp: set file='run.h5' (and cl, out) with gnuplot -e"
    exit status 2
}
if (!exists("out")) out = (strstrt(file, ".h5") ? file[1:strstrt(file, ".h5") - 1] : file) . "_section.png"
if (!exists("x")) x = "theta"
if (!exists("y")) y = "theta_dot"
if (!exists("size")) size = "900,750"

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
unitof(f, d, n) = (_h = dheader(f, d), _u = system(q(cl) . " info " . q(f) . " 2>/dev/null | awk -v d=" . q(d) . \
                  " '$1 == d { f = 1 } f && $1 == \"units:\" { print; exit }'"), word(_u, colof(_h, n) + 1))

h = dheader(file, "/section")
if (h eq "") {
    print sprintf("section.gp: %s has no /section (does the scene have a [section] surface?)", file)
    exit status 1
}
cx = colof(h, x); cy = colof(h, y)
if (cx == 0 || cy == 0) {
    print sprintf("section.gp: /section of %s has no column %s or %s (columns:%s)", file, x, y, h[2:])
    exit status 1
}
swept = word(h, 2) ne "t"
stats dsrc(file, "/section") using cx nooutput
npts = STATS_records
surface = dattr(file, "/section", "surface")
dir = dattr(file, "/section", "direction")
res = dattr(file, "/section", "max_residual")
res = res eq "" ? NaN : num(res)
transient = cfg(file, "time.transient")
t0 = num(cfg(file, "time.start")); t1 = num(cfg(file, "time.end"))
g0 = num(cfg(file, "initial.gamma"))
keyname(k) = strstrt(k, "initial.") == 1 ? greek(k[9:]) . "(0)" : esc(k)
# the initial state named in the title: gamma(0), or the sweep's key and values
ic = swept ? sprintf("%s = %s", keyname(word(h, 2)), attr(file, "sweep_values")) : sprintf("γ(0) = %g rad", g0)
eerr = num(attr(file, "max_energy_error"))
# the direction in words, for the thesis's surface gamma = 0: up = "dγ/dt > 0"
sname = word(surface, 1)
dword = dir eq "up" ? (words(surface) == 3 ? sprintf(", d%s/dt > 0", greek(sname)) : ", crossed upward") : \
        dir eq "down" ? (words(surface) == 3 ? sprintf(", d%s/dt < 0", greek(sname)) : ", crossed downward") : ", both directions"
if (!exists("title")) {
    title = sprintf("%sPoincaré section %s%s, %s", exists("fig") ? fig . ": " : "", \
                    words(surface) == 3 ? greek(sname) . " = " . word(surface, 3) : surface, dword, ic)
}
sub1 = sprintf("%d crossings in t = %g … %g s%s; %s, %s", npts, t0, t1, \
               (transient ne "" && transient ne "0") ? " (after a transient of " . transient . ")" : "", esc(mname(file)), tol(file))
rname = words(surface) == 3 ? "|" . greek(sname) . "|" : "|surface(x)|"
sub2 = sprintf("every point on the surface: max %s %s (root finding + Hénon step); max |ΔE/E_0| = %s at the crossings", \
               rname, res == 0 ? "= 0 exactly" : "= " . sci(res), sci(eerr))
if (!exists("ps")) ps = npts > 10000 ? 0.2 : 0.35

set terminal pngcairo enhanced size @size font "sans,11"
set encoding utf8
set output out
set grid
unset key
set title sprintf("{/:Bold %s}\n{/*0.9 %s}\n{/*0.9 %s}", title, sub1, sub2) offset 0, -0.3
set xlabel sprintf("%s (%s)", greek(x), unitof(file, "/section", x))
set ylabel sprintf("%s (%s)", greek(y), unitof(file, "/section", y))
set offsets graph 0.03, graph 0.03, graph 0.03, graph 0.03
if (swept) {
    set palette rgbformulae 33, 13, 10
    set cblabel keyname(word(h, 2))
    plot dsrc(file, "/section") using cx:cy:1 with points pt 7 ps ps lc palette
} else {
    plot dsrc(file, "/section") using cx:cy with points pt 7 ps ps lc rgb "#1f77b4"
}
set output
