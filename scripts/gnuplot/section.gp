# section.gp - Poincaré section of one chaoslab run: the crossings in /section, theta vs theta_dot
# (thesis Figs 3.7-3.9: surface gamma = 0 crossed with gamma_dot > 0), or the records of a
# stroboscopic section (/section kind = stroboscopic: the state once per section.period).
#
# One point per recorded crossing. The title names the initial state gamma(0), the surface and direction,
# the number of crossings and the time span; the subtitle says how accurate the points are: method and
# tolerance, how far the points lie from the surface (max_residual of /section) and the
# largest energy error at the crossings (root attribute max_energy_error; where effects do work, the
# balance |E - E0 - W|). An angle on the x axis (named by the variable wrap, which `chaoslab plot` passes:
# /section's attribute angle_columns, none with output.wrap_angles = off) that winds more than one turn is
# shown wrapped to (-pi, pi], the axis labelled "mod 2π"; a file written with output.wrap_angles = on holds
# them wrapped already (attribute wrapped_columns).
#
#   gnuplot -e "cl='build/chaoslab'; file='out/fig3_8_section_gamma1_4.h5'; out='out/fig3_8.png'" scripts/gnuplot/section.gp
#
# Variables: cl (chaoslab executable, default "chaoslab"), file, out (default: file's name with
# _section.png), fig (optional: prefix of the title, e.g. "Fig 3.8"), x, y (optional: the column
# names plotted, default theta and theta_dot, or as said below), title (optional: replaces the first title line),
# ps (optional: point size, default 0.35, 0.2 above 10000 points), size (optional: "W,H" in pixels,
# default "900,750"), wrap (optional: angle columns, separated by spaces, shown wrapped to (-pi, pi]). A
# sweep (first column the swept key) colours the points by the member's value.

if (!exists("cl")) cl = "chaoslab"
if (!exists("file")) {
    print "section.gp: set file='run.h5' (and cl, out) with gnuplot -e"
    exit status 2
}
if (!exists("out")) out = (strstrt(file, ".h5") ? file[1:strstrt(file, ".h5") - 1] : file) . "_section.png"
if (!exists("size")) size = "900,750"

# ---- helpers: scripts/gnuplot/lib.gp (beside this script, found through ARG0, its path) ----
_dir(s) = strstrt(s, "/") ? s[1:strstrt(s, "/")] . _dir(s[strstrt(s, "/") + 1:]) : ""
load _dir(exists("ARG0") ? ARG0 : "") . "lib.gp"
_m = clbroken("section.gp"); if (_m ne "") { print _m; exit status 1 }

h = dheader(file, "/section")
if (h eq "") {
    print sprintf("section.gp: %s has no /section (does the scene have a [section] surface?)", file)
    exit status 1
}
# default axes: theta and theta_dot (the thesis's); else the first state that is neither the variable s of
# a surface "s = c" nor its rate s_dot or momentum ps (fixed by c, the direction and the energy), and its
# own rate or momentum, or the next state (Henon-Heiles, x = 0: y and py)
swept = attr(file, "sweep_key") ne ""
_s1 = word(h, swept ? 4 : 3)
_sv = words(dattr(file, "/section", "surface")) == 3 ? word(dattr(file, "/section", "surface"), 1) : ""
_skip(w) = _sv ne "" && (w eq _sv || w eq _sv . "_dot" || w eq "p" . _sv)
if (!exists("x")) {
    x = colof(h, "theta") ? "theta" : ""
    do for [_j = (swept ? 4 : 3):words(h) - 1] { if (x eq "" && !_skip(word(h, _j))) { x = word(h, _j) } }
    x = x eq "" ? _s1 : x
}
if (!exists("y")) y = colof(h, "theta_dot") ? "theta_dot" : colof(h, x . "_dot") ? x . "_dot" : \
                      colof(h, "p" . x) ? "p" . x : word(h, colof(h, x) + 2)
cx = colof(h, x); cy = colof(h, y)
if (cx == 0 || cy == 0) {
    print sprintf("section.gp: /section of %s has no column %s or %s (columns:%s)", file, x, y, h[2:])
    exit status 1
}
# no crossing at all (an orbit that never reaches the surface, or a run stopped before it did): refused, not an
# empty frame
npts = int(real(system(q(cl) . " dump " . q(file) . " /section 2>/dev/null | grep -vc '^#'")))
if (npts == 0) {
    print sprintf("section.gp: /section of %s has no points (no orbit crossed the surface before the run ended): " . \
                  "nothing to draw", file)
    exit status 1
}
stats dsrc(file, "/section") using cx nooutput
xspan = STATS_max - STATS_min
kind = dattr(file, "/section", "kind")
strobe = kind eq "stroboscopic"
surface = dattr(file, "/section", "surface")
dir = dattr(file, "/section", "direction")
res = dattr(file, "/section", "max_residual")
res = res eq "" ? NaN : num(res)
transient = cfg(file, "time.transient")
t0 = num(cfg(file, "time.start")); t1 = num(cfg(file, "time.end"))
keyname(k) = strstrt(k, "initial.") == 1 ? greek(k[9:]) . "(0)" : esc(k)
# the initial state named in the title: gamma(0), or the sweep's key and values
s0 = word(h, swept ? 4 : 3)
ic = swept ? sprintf("%s = %s", keyname(word(h, 2)), attr(file, "sweep_values")) : \
     sprintf("%s(0) = %g%s", greek(s0), num(cfg(file, "initial." . s0)), usuf(unitof(file, "/section", s0)))
# an angle on the x axis that winds more than a turn (a driven pendulum that rotates) is shown wrapped to
# (-pi, pi] (one that swings about pi stays as integrated); without the variable wrap (by hand), an x of
# unit rad. Written wrapped (output.wrap_angles = on): the attribute wrapped_values counts the values the
# wrap changed, one per column of wrapped_columns, and the axis says "mod 2π" when it changed one.
_wc = dattr(file, "/section", "wrapped_columns"); _wn = dattr(file, "/section", "wrapped_values")
_wk = (_k = 0, sum [_j = 1:words(_wc)] (word(_wc, _j) eq x ? (_k = _j, 0) : 0), _k)
wrapx = (exists("wrap") ? wrapped(x) : unitof(file, "/section", x) eq "rad") && xspan > 2 * pi
modx = wrapx || (_wk > 0 && int(word(_wn, _wk)) > 0)
wr(v) = wrapx ? wrapto(v) : v
# the direction in words, for the thesis's surface gamma = 0: up = "dγ/dt > 0"
sname = word(surface, 1)
dword = dir eq "up" ? (words(surface) == 3 ? sprintf(", d%s/dt > 0", greek(sname)) : ", crossed upward") : \
        dir eq "down" ? (words(surface) == 3 ? sprintf(", d%s/dt < 0", greek(sname)) : ", crossed downward") : ", both directions"
if (strobe) {
    pex = dattr(file, "/section", "period_expression"); phx = dattr(file, "/section", "phase_expression")
    per = dattr(file, "/section", "period")
    pdesc = esc(pex) . (per ne "" && pex ne per ? sprintf(" = %.6g s", num(per)) : " s")
}
if (!exists("title")) {
    title = strobe ? sprintf("%sStroboscopic section at t = t_0 %sk·T, T = %s; %s", \
                             exists("fig") ? fig . ": " : "", phx eq "0" ? "+ " : "+ " . esc(phx) . " + ", pdesc, ic) : \
            sprintf("%sPoincaré section %s%s, %s", exists("fig") ? fig . ": " : "", \
                    words(surface) == 3 ? greek(sname) . " = " . word(surface, 3) : surface, dword, ic)
}
sub1 = sprintf("%d %s in t = %g … %g%s%s; %s, %s", npts, strobe ? "records" : "crossings", t0, t1, tunit(file), \
               (transient ne "" && transient ne "0") ? " (after a transient of " . transient . \
               (strstrt(transient, "%") ? ")" : " s)") : "", esc(mname(file)), tol(file))
rname = words(surface) == 3 ? "|" . greek(sname) . (word(surface, 3) eq "0" ? "" : " - " . word(surface, 3)) . "|" : "|surface(x)|"
sub2 = strobe ? sprintf("every point an exact stop of the integration; %s", eacc(file)) : \
       sprintf("every point on the surface: max %s %s (root finding + Hénon step); %s at the crossings", \
               rname, res == 0 ? "= 0 exactly" : "= " . sci(res), eacc(file))
if (!exists("ps")) ps = npts > 10000 ? 0.2 : 0.35
if (!swept && !isnan(horizon(file))) { sub2 = sub2 . sprintf("; grey: past the trust horizon t = %g s", horizon(file)) }
# a sweep's failed members (sweep.on_failure = record) have no points: the title says how many
if (swept) { load _dir(exists("ARG0") ? ARG0 : "") . "lib_failed.gp" } else { failnote = "" }

set terminal pngcairo enhanced size @size font "sans,11"
set encoding utf8
set output out
eval incmark(file)   # a file whose run stopped early (complete = 0) says so (lib.gp)
set grid
unset key
set title sprintf("{/:Bold %s}\n{/*0.9 %s}\n{/*0.9 %s}%s", title, sub1, sub2, failline("0.9")) offset 0, -0.3
set xlabel ulab(greek(x) . (modx ? " mod 2π" : ""), unitof(file, "/section", x))
set ylabel ulab(greek(y), unitof(file, "/section", y))
set offsets graph 0.03, graph 0.03, graph 0.03, graph 0.03
if (swept) {
    set palette rgbformulae 33, 13, 10
    set cblabel keyname(word(h, 2))
    plot dsrc(file, "/section") using (wr(column(cx))):cy:1 with points pt 7 ps ps lc palette
} else {
    H = horizon(file)
    if (isnan(H)) {
        plot dsrc(file, "/section") using (wr(column(cx))):cy with points pt 7 ps ps lc rgb "#1f77b4"
    } else { # a verified run: the points past its trust horizon in grey
        plot dsrc(file, "/section") using ($1 > H ? wr(column(cx)) : NaN):cy with points pt 7 ps ps lc rgb "#c4c4c4", \
             dsrc(file, "/section") using ($1 <= H ? wr(column(cx)) : NaN):cy with points pt 7 ps ps lc rgb "#1f77b4"
    }
}
set output
