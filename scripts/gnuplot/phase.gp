# phase.gp - phase portraits of one chaoslab run: gamma vs gamma_dot and theta vs theta_dot.
#
# Two panels side by side (multiplot). A system with other state names pairs each column NAME
# with NAME_dot; a one-dimensional system, which has no phase plane, shows its state against the
# independent variable instead. An angle (a column named by the variable wrap, which `chaoslab plot`
# passes: the angles of /trajectory, stored as integrated) that winds more than one turn (its values span
# more than 2 pi) is shown wrapped to (-pi, pi], its axis labelled "mod 2π" and its line broken where it
# passes ±pi; one that stays within a turn (a pendulum swinging about pi) is drawn as integrated. The title names the method, its tolerance (or dt) and the
# accuracy of the run, max |dE/E0| over the outputs.
#
#   gnuplot -e "cl='build/chaoslab'; file='run.h5'; out='run_phase.png'" scripts/gnuplot/phase.gp
#
# Variables: cl (chaoslab executable, default "chaoslab"), file, out (default: file's name with
# _phase.png), tmin (optional: drop the transient before tmin, as the thesis drops the first 10 %),
# title (optional), wrap (optional: the angle columns shown wrapped, separated by spaces).

if (!exists("cl")) cl = "chaoslab"
if (!exists("file")) {
    print "phase.gp: set file='run.h5' (and cl, out) with gnuplot -e"
    exit status 2
}
if (!exists("out")) out = (strstrt(file, ".h5") ? file[1:strstrt(file, ".h5") - 1] : file) . "_phase.png"

# ---- helpers: scripts/gnuplot/lib.gp (beside this script, found through ARG0, its path) ----
_dir(s) = strstrt(s, "/") ? s[1:strstrt(s, "/")] . _dir(s[strstrt(s, "/") + 1:]) : ""
load _dir(exists("ARG0") ? ARG0 : "") . "lib.gp"
_m = clbroken("phase.gp"); if (_m ne "") { print _m; exit status 1 }

h = header(file)
if (h eq "") {
    print sprintf("phase.gp: cannot read /trajectory of %s", file)
    exit status 1
}
u = units(file)
# pairs (q, q_dot) of state columns
px = ""; py = ""
do for [j = 3:words(h)] {
    w = word(h, j)
    if (!notstate(w) && strlen(w) > 4 && w[strlen(w) - 3:] ne "_dot") {
        d = colof(h, w . "_dot")
        if (d > 0) { px = px . sprintf(" %d", j - 1); py = py . sprintf(" %d", d) }
    }
}
np = words(px)
oned = 0
if (np == 0) {          # no q_dot columns: consecutive state columns, or the state against time
    ns = 0; sc = ""
    do for [j = 3:words(h)] { if (!notstate(word(h, j))) { ns = ns + 1; sc = sc . sprintf(" %d", j - 1) } }
    if (ns >= 2) {
        do for [k = 1:ns / 2] { px = px . " " . word(sc, 2 * k - 1); py = py . " " . word(sc, 2 * k) }
    } else {
        px = " 1"; py = sc; oned = 1
    }
    np = words(px)
}
if (np > 3) { np = 3 }
acc = accuracy(file, h)
# with damping or drive, E changes for real: the accuracy is the energy balance error |E - E0 - W|
_cb = colof(h, "energy_balance_error")
if (_cb > 0) {
    eval sprintf("stats src(file) using (abs(column(%d))) nooutput", _cb)
    acc = sprintf("max |E-E_0-W| = %s J", sci(STATS_max))
}
if (!exists("title")) {
    title = sprintf("%s: %s, %s%s", oned ? "State (one-dimensional: no phase plane)" : np > 1 ? "Phase portraits" : "Phase portrait", esc(mname(file)), tol(file), acc ne "" ? ", " . acc : "")
}
lname(c) = (_n = word(h, c + 1), _n eq "gamma" ? "γ" : _n eq "theta" ? "θ" : _n eq "gamma_dot" ? "dγ/dt" : \
            _n eq "theta_dot" ? "dθ/dt" : esc(_n))
alabel(c, w) = ulab(lname(c) . (w ? " mod 2π" : ""), unitn(u, c))
t0 = exists("tmin") ? tmin : -1e300
H = horizon(file)
if (!isnan(H)) { title = title . sprintf("\n{/*0.85 grey: past the trust horizon t = %g s (verify)}", H) }

# which panels' axes are angles that wind more than a turn (read before the multiplot: stats draws nothing)
array WX[np]; array WY[np]
do for [k = 1:np] {
    WX[k] = 0; WY[k] = 0
    do for [_a = 1:2] {
        _c = int(word(_a == 1 ? px : py, k))
        if (wrapped(word(h, _c + 1))) {
            eval sprintf("stats src(file) using %d nooutput", _c)
            if (_a == 1) { WX[k] = STATS_max - STATS_min > 2 * pi } else { WY[k] = STATS_max - STATS_min > 2 * pi }
        }
    }
}

set terminal pngcairo enhanced size 900, 600 font "sans,11"
set encoding utf8
set output out
eval incmark(file)   # a file whose run stopped early (complete = 0) says so (lib.gp)
set linetype 1 lc rgb "#1f77b4"; set linetype 2 lc rgb "#ff7f0e"; set linetype 3 lc rgb "#2ca02c"
set grid
unset key
set multiplot layout 1, np title title . (exists("tmin") ? sprintf(" (t ≥ %g)", tmin) : "") font "sans,13" \
    margins 0.08, 0.98, 0.11, 0.88 spacing 0.08, 0
do for [k = 1:np] {
    cx = int(word(px, k)); cy = int(word(py, k))
    wx = WX[k]; wy = WY[k]
    set xlabel alabel(cx, wx)
    set ylabel alabel(cy, wy) offset 1, 0
    if (wx) { set xrange [-pi:pi] } else { set autoscale x }
    if (wy) { set yrange [-pi:pi] } else { set autoscale y }
    fx(v) = wx ? wrapx(v) : v
    fy(v) = wy ? wrapy(v) : v
    _lx = NaN; _ly = NaN
    if (isnan(H)) {
        plot src(file) using ($1 >= t0 ? fx(column(cx)) : NaN):(fy(column(cy))) with lines lw 0.8 lt k
    } else { # past the trust horizon in grey, under the part that can be trusted
        plot src(file) using ($1 >= t0 && $1 >= H ? fx(column(cx)) : NaN):(fy(column(cy))) with lines lw 0.6 lc rgb "#c4c4c4", \
             src(file) using ($1 >= t0 && $1 <= H ? fx(column(cx)) : NaN):(fy(column(cy))) with lines lw 0.8 lt k
    }
}
unset multiplot
set output
