# sensitivity.gp - sensitivity to the initial state (thesis Fig 3.2): a sweep of nearby initial states.
#
# Top panel: one state variable (default gamma) against t for every member of the sweep; bottom
# panel: the Euclidean state distance |x_i(t) - x_0(t)| to member 0 (/separation) on a log axis, with the
# threshold (sensitivity.threshold) as a dashed line and the first time each member passed it
# (/sensitivity) as a dotted vertical line. A file without /trajectory (output.trajectory = off) gets
# the distance panel alone. The title says how accurate the runs are: method,
# tolerance and the largest energy error |ΔE/E0| over the outputs of all members.
#
#   gnuplot -e "cl='build/chaoslab'; file='out/fig3_2_sensitivity.h5'; out='out/fig3_2.png'" scripts/gnuplot/sensitivity.gp
#
# Variables: cl (chaoslab executable, default "chaoslab"), file, out (default: file's name with
# _sensitivity.png), fig (optional: prefix of the title, e.g. "Fig 3.2"), y (optional: the state
# column of the top panel, default gamma, else the first state column), title (optional: replaces
# the first title line),
# size (optional: "W,H" in pixels, default "1000,750").

if (!exists("cl")) cl = "chaoslab"
if (!exists("file")) {
    print "sensitivity.gp: set file='run.h5' (and cl, out) with gnuplot -e"
    exit status 2
}
if (!exists("out")) out = (strstrt(file, ".h5") ? file[1:strstrt(file, ".h5") - 1] : file) . "_sensitivity.png"
_ygiven = exists("y")
if (!exists("y")) y = "gamma"
if (!exists("size")) size = "1000,750"

# ---- helpers: scripts/gnuplot/lib.gp (beside this script, found through ARG0, its path) ----
_dir(s) = strstrt(s, "/") ? s[1:strstrt(s, "/")] . _dir(s[strstrt(s, "/") + 1:]) : ""
load _dir(exists("ARG0") ? ARG0 : "") . "lib.gp"
_m = clbroken("sensitivity.gp"); if (_m ne "") { print _m; exit status 1 }

h = dheader(file, "/trajectory")
hs = dheader(file, "/separation")
if (hs eq "") {
    print sprintf("sensitivity.gp: %s has no /separation (a sweep with sensitivity.threshold > 0)", file)
    exit status 1
}
traj = h ne ""          # without /trajectory (output.trajectory = off): the distance panel alone
# failed members (sweep.on_failure = record) have no rows: not drawn, the title says how many; without member 0,
# the reference every separation is measured from, there is nothing to draw
load _dir(exists("ARG0") ? ARG0 : "") . "lib_failed.gp"
if (system(q(cl) . " dump " . q(file) . " /failures 2>/dev/null | awk '!/^#/ && $2 == 0 { print 1 }'") eq "1") {
    print sprintf("sensitivity.gp: %s: member 0, the reference every separation is measured from, failed " . \
                  "(sweep.on_failure = record; see /failures): no separations to draw", file)
    exit status 1
}
key = word(hs, 2)
# without gamma: the first state column (after the swept key and the time)
if (traj && !_ygiven && colof(h, y) == 0) { y = word(h, 4) }
cy = colof(h, y); ct = colof(h, "t")
if (traj && cy == 0) {
    print sprintf("sensitivity.gp: /trajectory of %s has no column %s (columns:%s)", file, y, h[2:])
    exit status 1
}
# one pass over each dataset: datablocks with one block (two blank lines) per member, and the member values
split(ds, blk, lst) = sprintf("< %s dump %s %s | awk '%s'", q(cl), q(file), ds, \
     'BEGIN { print "' . blk . ' << EOD" } /^#/ { next } ' . \
     '{ if (n == 0 || $1 != last) { if (n) print "\n"; n++; val[n] = $1; last = $1 } print } ' . \
     'END { print "EOD"; print "' . lst . ' << EOD"; for (i = 1; i <= n; i++) print val[i]; print "EOD" }')
if (traj) { load split("/trajectory", "$T", "$TM") }
load split("/separation", "$S", "$SM")
# /sensitivity: one row per compared member, $R[i] the i-th (no blank lines between them, which split() would put
# between members and so shift every row after the first)
load sprintf("< %s dump %s /sensitivity | awk '%s'", q(cl), q(file), \
             'BEGIN { print "$R << EOD" } /^#/ { next } { print } END { print "EOD" }')
ns = |$SM|; nt = ns + 1
if (ns == 0) {   # only member 0 (a run stopped before the next member, or every other member failed)
    print sprintf("sensitivity.gp: %s has no member besides member 0 (the reference): no separations to draw", file)
    exit status 1
}
# the members' values: member 0 (the reference; the config holds its value) and the compared ones
array MV[nt]
if (traj) { MV[1] = $TM[1] } else { MV[1] = cfg(file, key) }
do for [i = 1:ns] { MV[i + 1] = $SM[i] }
kunit = usuf(unitof(file, "/separation", key))   # " rad", "" for a unit of 1
thr = num(cfg(file, "sensitivity.threshold"))
thru = unitof(file, "/separation", "separation")
t0 = num(cfg(file, "time.start")); t1 = num(cfg(file, "time.end"))
# the threshold time is the first output time at or above the threshold: resolved to the output spacing
dtout = (t1 - t0) / (num(cfg(file, "time.samples")) - 1)
hr = dheader(file, "/sensitivity")
c_tt = colof(hr, "threshold_time"); c_re = colof(hr, "reached"); c_is = colof(hr, "initial_separation")
# per compared member: threshold time (NaN when never reached) and initial separation
array tt[ns]; array isep[ns]
do for [i = 1:ns] {
    tt[i] = int(real(word($R[i], c_re))) ? real(word($R[i], c_tt)) : NaN
    isep[i] = real(word($R[i], c_is))
}
vstr(v) = sprintf("%.10g", real(v))
if (!exists("title")) {
    title = sprintf("%sSensitivity to the initial state: %s for %s", exists("fig") ? fig . ": " : "", \
                    traj ? greek(y) . "(t)" : "|x_i(t) - x_0(t)|", \
                    nt == 2 ? sprintf("%s = %s and %s%s", keyname(key), vstr(MV[1]), vstr(MV[2]), kunit) : \
                    sprintf("%d values of %s", nt, keyname(key)))
}
sub1 = sprintf("t = %g … %g%s, %s, %s; %s over the outputs of all members", t0, t1, tunit(file), esc(mname(file)), \
               tol(file), eacc(file))

set terminal pngcairo enhanced size @size font "sans,11"
set encoding utf8
set output out
eval incmark(file)   # a file whose run stopped early (complete = 0) says so (lib.gp)
set linetype 1 lc rgb "#1f77b4"; set linetype 2 lc rgb "#2ca02c"; set linetype 3 lc rgb "#ff7f0e"
set linetype 4 lc rgb "#d62728"; set linetype 5 lc rgb "#9467bd"; set linetype 6 lc rgb "#8c564b"
set linetype cycle 6
set multiplot title sprintf("{/:Bold %s}\n{/*0.85 %s}%s", title, sub1, failline("0.85")) font "sans,13"
set lmargin at screen 0.09
set rmargin at screen 0.97
set grid
set xrange [t0:t1]
# top panel: the state variable of every member
if (traj) {
    set tmargin at screen 0.88
    set bmargin at screen 0.52
    set format x ""
    set ylabel ulab(greek(y), unitof(file, "/trajectory", y))
    set key top left horizontal box opaque samplen 2
    plot for [i = 1:nt] $T index (i - 1) using ct:cy with lines lw 1.3 lt i \
         title sprintf("%s = %s%s", keyname(key), vstr(MV[i]), kunit)
}
# bottom panel: separation from member 0, threshold, threshold time
set tmargin at screen (traj ? 0.47 : 0.88)
set bmargin at screen 0.10
set format x "%g"
set xlabel "t" . (tunit(file) eq "" ? "" : " (" . tunit(file)[2:] . ")") offset 0, 0.3
# the separation mixes the state's units ("state units"): name them
sunits = units(file)
su = ""
do for [j = ct + 1:words(h) - 1] { _w = word(h, j + 1); if (_w ne "energy" && !notstate(_w) && !strstrt(su, unitn(sunits, j) . ",")) { su = su . unitn(sunits, j) . ", " } }
# without /trajectory: the units of the initial values in the configuration ("initial.gamma = 1  # rad")
if (!traj) {
    su = system(q(cl) . " info " . q(file) . " --attr config 2>/dev/null | awk '/^initial\\./ && /#/ " . \
                "{ u = $0; sub(/.*# */, \"\", u); if (!(u in seen)) { seen[u] = 1; printf \"%s, \", u } }'")
}
su = strlen(su) > 2 ? su[1:strlen(su) - 2] : "state units"
set ylabel ulab("|x_i(t) - x_0(t)|", thru eq "state units" ? su : thru)
set logscale y
set format y "10^{%L}"
set key bottom right vertical box opaque samplen 2
unset arrow
do for [i = 1:ns] {
    if (!isnan(tt[i])) {
        set arrow from tt[i], graph 0 to tt[i], graph 1 nohead dt 3 lw 1.2 lc rgb "#d62728" front
        set label sprintf("t = %g s", tt[i]) at tt[i], graph 0.93 offset 0.6, 0 left front textcolor rgb "#d62728"
    }
}
plot for [i = 1:ns] $S index (i - 1) using 2:3 with lines lw 1.3 lt (i + 1) \
       title sprintf("%s = %s%s vs %s%s, |x_i(0) - x_0(0)| = %s", keyname(key), vstr($SM[i]), kunit, vstr(MV[1]), kunit, sci(isep[i])), \
     (thr > 0 ? thr : NaN) with lines dt 2 lw 1.2 lc rgb "#d62728" \
       title sprintf("%s: passed at %s", ulab(sprintf("threshold %g", thr), thru eq "state units" ? su : thru), ns == 1 ? (isnan(tt[1]) ? "never (before t_{end})" : sprintf("t = %g s (output spacing %g s)", tt[1], dtout)) : "the dotted lines")
unset multiplot
set output
