# geometry.gp - the geometry of a mechanical system: the system drawn at the first output of its
# trajectory, the points named, the paths of its masses over the run (light), and the parameter
# values and the state listed beside it (`chaoslab plot`, beside the phase portraits).
#
# chaoslab plot re-creates the system from the result file, writes the frame (src/system/draw.c, as for
# `chaoslab animate`: see scripts/gnuplot/animate.gp) to two temporary files beside the PNG, and runs
#
#   gnuplot -e "cl='build/chaoslab'; file='run.h5'; out='run_geometry.png'; data='F.dat'; vars='F.gp'" scripts/gnuplot/geometry.gp
#
# data defines the datablock $F0 (rods, springs, the masses' paths, pivots, masses: the blocks the
# drawing has, b_NAME their indices, -1 none); vars sets them, the view xmin .. ymax, system, lunit,
# T[1] (the time drawn), params and state (the lists beside the picture, one value per line).
# Variables: cl, file (for the title: method and tolerances), out, data, vars, title (optional).

if (!exists("cl")) cl = "chaoslab"
_dir(s) = strstrt(s, "/") ? s[1:strstrt(s, "/")] . _dir(s[strstrt(s, "/") + 1:]) : ""
load _dir(exists("ARG0") ? ARG0 : "") . "lib.gp"
_m = clbroken("geometry.gp"); if (_m ne "") { print _m; exit status 1 }
if (!exists("data") || !exists("vars") || !exists("out")) {
    print "geometry.gp: set data, vars and out (chaoslab plot writes the frame and runs this script)"
    exit status 2
}
load vars
load data
if (!exists("title")) {
    title = sprintf("Geometry of %s at t = %g s", system, T[1]) . \
            (exists("file") ? sprintf(" (paths over the run: %s, %s)", mname(file), tol(file)) : "")
}

set terminal pngcairo enhanced size 900, 600 font "sans,11"
set encoding utf8
set output out
if (exists("file")) { eval incmark(file) }   # a file whose run stopped early (complete = 0) says so
set label 3 title at screen 0.5, 0.96 center noenhanced font "sans,13"
set size ratio -1
set lmargin at screen 0.08
set rmargin at screen 0.64
set bmargin at screen 0.1
set tmargin at screen 0.9
set xrange [xmin:xmax]
set yrange [ymin:ymax]
set xlabel ulab("x", lunit)
set ylabel ulab("y", lunit)
set grid lc rgb "#e0e0e0"
unset key
set label 1 "parameters\n" . params at screen 0.69, 0.86 left noenhanced font "sans,11"
set label 2 sprintf("state at t = %g s\n", T[1]) . state at screen 0.69, 0.42 left noenhanced font "sans,11"

fr = "$F0"
cmd = ""
add(s) = cmd . (cmd eq "" ? "" : ", ") . s
if (b_trace >= 0) { cmd = add("fr index (b_trace) using 1:2:3 with lines lw 0.8 lc rgb variable") }
if (b_rods >= 0) { cmd = add("fr index (b_rods) using 1:2 with lines lw 4 lc rgb '#404040'") }
if (b_springs >= 0) { cmd = add("fr index (b_springs) using 1:2 with lines lw 1.5 lc rgb '#2f4f7f'") }
if (b_pivots >= 0) {
    cmd = add("fr index (b_pivots) using 1:2 with points pt 5 ps 1.6 lc rgb 'black'")
    cmd = add("fr index (b_pivots) using 1:2:4 with labels offset char 1.2, -0.9 left noenhanced")
}
if (b_bobs >= 0) {
    cmd = add("fr index (b_bobs) using 1:2:3 with points pt 7 ps 3 lc rgb variable")
    cmd = add("fr index (b_bobs) using 1:2 with points pt 6 ps 3 lw 1 lc rgb 'black'")
    cmd = add("fr index (b_bobs) using 1:2:4 with labels offset char 1.6, 0.9 left noenhanced")
}
plot @cmd
set output
