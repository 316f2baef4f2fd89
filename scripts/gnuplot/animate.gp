# animate.gp - the motion of a mechanical system as an animated GIF (`chaoslab animate`).
#
# chaoslab animate re-creates the system from the result file, writes the frames (src/system/draw.c) to
# two temporary files beside the GIF, and runs this script:
#
#   gnuplot -e "cl='build/chaoslab'; data='F.dat'; vars='F.gp'; out='F.gif'; delay=4" scripts/gnuplot/animate.gp
#
# data defines a datablock $F<i> per frame i = 0 .. nframes - 1 (gnuplot reads each from memory,
# not the whole file for every frame) with the blocks the drawing has, in this order: rods (two
# rows each), springs (zigzags), traces (x y rgb, one per mass, fading), pivots (x y 0 name),
# masses (x y rgb name); b_rods, b_springs, b_trace, b_pivots, b_bobs in vars give each block's
# index (-1: none). vars also sets nframes, the frame times T[1..nframes], the view xmin, xmax,
# ymin, ymax (square, fixed over the animation), system and lunit (the unit of the positions).
# Variables: cl (chaoslab, checked as by every script), data, vars, out, delay (between frames, in
# 1/100 s; default 4 = 25 fps), width, height (pixels, default 480).

if (!exists("cl")) cl = "chaoslab"
_dir(s) = strstrt(s, "/") ? s[1:strstrt(s, "/")] . _dir(s[strstrt(s, "/") + 1:]) : ""
load _dir(exists("ARG0") ? ARG0 : "") . "lib.gp"
_m = clbroken("animate.gp"); if (_m ne "") { print _m; exit status 1 }
if (!exists("data") || !exists("vars") || !exists("out")) {
    print "animate.gp: set data, vars and out (chaoslab animate writes the frames and runs this script)"
    exit status 2
}
load vars
load data
if (!exists("delay")) delay = 4
if (!exists("width")) width = 480
if (!exists("height")) height = 480

set terminal gif animate delay delay loop 0 size width, height font "DejaVuSans,9"
set output out
set size ratio -1
set xrange [xmin:xmax]
set yrange [ymin:ymax]
set xlabel ulab("x", lunit)
set ylabel ulab("y", lunit)
set tics out nomirror scale 0.5
set border 3 lc rgb "#999999"
unset key

# one plot command for every frame: fr names the frame's datablock
cmd = ""
add(s) = cmd . (cmd eq "" ? "" : ", ") . s
if (b_trace >= 0) { cmd = add("fr index (b_trace) using 1:2:3 with lines lw 1.5 lc rgb variable") }
if (b_rods >= 0) { cmd = add("fr index (b_rods) using 1:2 with lines lw 3 lc rgb '#404040'") }
if (b_springs >= 0) { cmd = add("fr index (b_springs) using 1:2 with lines lw 1.2 lc rgb '#2f4f7f'") }
if (b_pivots >= 0) { cmd = add("fr index (b_pivots) using 1:2 with points pt 5 ps 1.4 lc rgb 'black'") }
if (b_bobs >= 0) {
    cmd = add("fr index (b_bobs) using 1:2:3 with points pt 7 ps 2.6 lc rgb variable")
    cmd = add("fr index (b_bobs) using 1:2 with points pt 6 ps 2.6 lw 1 lc rgb 'black'")
}
do for [i = 0:nframes - 1] {
    fr = sprintf("$F%d", i)
    set title sprintf("%s   t = %.2f s", system, T[i + 1]) noenhanced
    plot @cmd
}
set output
