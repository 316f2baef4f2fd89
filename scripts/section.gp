# section.gp - Poincaré section of one chaoslab run: the crossings in /section, theta vs theta_dot
# (thesis Figs 3.7-3.9: surface gamma = 0 crossed with gamma_dot > 0).
#
# One point per recorded crossing. The title names the initial state gamma(0), the surface and direction,
# the number of crossings and the time span; the subtitle says how accurate the points are: method and
# tolerance, how far the points lie from the surface (max_residual of /section) and the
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

# ---- helpers: scripts/lib.gp (beside this script, found through ARG0, its path) ----
_dir(s) = strstrt(s, "/") ? s[1:strstrt(s, "/")] . _dir(s[strstrt(s, "/") + 1:]) : ""
load _dir(exists("ARG0") ? ARG0 : "") . "lib.gp"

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
