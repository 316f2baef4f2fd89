# chaos_map.gp - a chaos indicator of a two-key sweep as a heat map: /chaos whose first two columns are the two
# swept keys (one row per grid point), drawn `with image` in the plane of the two keys, the colour box
# labelled with what the indicator means (MEGNO <Y>: 2 regular, > 2 chaotic; SALI, GALI: -> 0 chaotic, log
# colour scale floored at 1e-16 where the deviation vectors coincide to round-off).
#
#   gnuplot -e "cl='build/chaoslab'; file='out/grid.h5'; ind='megno'; out='out/grid_megno.png'" scripts/gnuplot/chaos_map.gp
#
# Variables: cl (chaoslab executable, default "chaoslab"), file, ind (the indicator column: megno (default),
# megno_lambda, fli, sali or gali_k), out (default: file's name with _chaos_map_IND.png), title (optional:
# replaces the first title line), size (optional: "W,H" in pixels, default "900,750"), cbmax (optional: upper end
# of the colour scale; MEGNO: 8 by default, so that the regular/chaotic border stands out), verbose (optional: 1
# prints the plot area's pixel bounds and the axes' ranges to stderr, for tests).
#
# A sweep run with sweep.on_failure = record has no /chaos row for a failed member: /failures lists it (its keys
# and member index). The map is the complete grid all the same: the rows of /chaos fill the members that finished
# (in member order), those of /failures are cells without a value, drawn grey and named "failed member" in the key.
# A grid that neither fills (rows of /chaos and /failures not adding up to sweep_shape) is refused, not drawn.

if (!exists("cl")) cl = "chaoslab"
if (!exists("file")) {
    print "chaos_map.gp: set file='grid.h5' (and cl, ind, out) with gnuplot -e"
    exit status 2
}
if (!exists("size")) size = "900,750"

# ---- helpers: scripts/gnuplot/lib.gp (beside this script, found through ARG0, its path) ----
_dir(s) = strstrt(s, "/") ? s[1:strstrt(s, "/")] . _dir(s[strstrt(s, "/") + 1:]) : ""
load _dir(exists("ARG0") ? ARG0 : "") . "lib.gp"
_m = clbroken("chaos_map.gp"); if (_m ne "") { print _m; exit status 1 }

h = dheader(file, "/chaos")
if (h eq "") {
    print sprintf("chaos_map.gp: %s has no /chaos (does the scene have [chaos] indicators?)", file)
    exit status 1
}
if (!exists("ind")) {   # the first indicator the file has
    ind = colof(h, "megno") ? "megno" : colof(h, "fli") ? "fli" : colof(h, "sali") ? "sali" : "gali_2"
    do for [_w in "gali_2 gali_3 gali_4 gali_5 gali_6 gali_7 gali_8"] { if (ind eq "gali_2" && colof(h, _w)) { ind = _w } }
}
if (!exists("out")) out = (strstrt(file, ".h5") ? file[1:strstrt(file, ".h5") - 1] : file) . "_chaos_map_" . ind . ".png"
isind(w) = w eq "megno" || w eq "megno_lambda" || w eq "fli" || w eq "sali" || strstrt(w, "gali_") == 1
kx = word(h, 2); ky = word(h, 3)
c = colof(h, ind)
if (isind(kx) || isind(ky) || c == 0) {
    print sprintf("chaos_map.gp: /chaos of %s is not a two-key sweep with a column %s (columns:%s)", file, ind, h[2:])
    exit status 1
}
meaning = ind eq "megno" ? "MEGNO ⟨Y⟩ (2: regular, >2: chaotic, 0: isochronous periodic)" : \
          ind eq "megno_lambda" ? "megno\\_lambda = 2 d⟨Y⟩/dt ≈ λ_1 (1/s; 0: regular)" : \
          ind eq "fli" ? "FLI = max log_{10} |v_i| (~log t: regular, ~λt: chaotic)" : \
          ind eq "sali" ? "SALI (> 0: regular, → 0: chaotic)" : \
          sprintf("GALI_{%s} (→ 0 exponentially: chaotic)", ind[6:])
islog = ind eq "sali" || strstrt(ind, "gali_") == 1
floor16(x) = x < 1e-16 ? 1e-16 : x
# indicator names for the title (the meaning is the colour box's label)
short = ind eq "megno" ? "MEGNO ⟨Y⟩" : ind eq "megno_lambda" ? "megno\\_lambda" : ind eq "fli" ? "FLI" : \
        ind eq "sali" ? "SALI" : sprintf("GALI_{%s}", ind[6:])

# ---- the grid: sweep_shape NX NY, the rows of /chaos and of /failures (failed members) ----
_int(s) = (_v = real(s), _v == _v && _v >= 0 && _v < 1e9 ? int(_v) : -1)   # a count read from the file, or -1
_shape = attr(file, "sweep_shape")
nx = words(_shape) == 2 ? _int(word(_shape, 1)) : -1
ny = words(_shape) == 2 ? _int(word(_shape, 2)) : -1
nrows = _int(system(q(cl) . " dump " . q(file) . " /chaos 2>/dev/null | grep -vc '^#'"))
nfail = _int(system(q(cl) . " dump " . q(file) . " /failures 2>/dev/null | grep -vc '^#'"))
if (nx < 1 || ny < 1 || nrows < 0 || nfail < 0 || nrows + nfail != nx * ny) {
    print sprintf("chaos_map.gp: %s: /chaos has %d rows and /failures %d, the grid (sweep_shape '%s') %d x %d points: " . \
                  "the map cannot be drawn from an incomplete grid", file, nrows, nfail, _shape, nx, ny)
    exit status 1
}
# every member in member order: a /chaos row (KX KY value), or KX KY NaN for a member /failures lists (its
# third column is the member index); awk reads /failures first, then the rows after the line "#chaos"
_awk = "BEGIN { k = 0; j = 0 } /^#chaos/ { p = 1; next } /^#/ { next } " . \
       "!p { fx[$3] = $1; fy[$3] = $2; bad[$3] = 1; next } { rx[k] = $1; ry[k] = $2; rv[k] = $c; k++ } " . \
       "END { for (m = 0; m < n; m++) if (m in bad) print fx[m], fy[m], \"NaN\"; else { print rx[j], ry[j], rv[j]; j++ } }"
grid = sprintf("< { %s dump %s /failures 2>/dev/null; echo '#chaos'; %s dump %s /chaos; } | awk -v c=%d -v n=%d '%s'", \
               q(cl), q(file), q(cl), q(file), c, nx * ny, _awk)

if (!exists("title")) {
    title = sprintf("%s of %s over %s and %s", short, esc(attr(file, "system")), keyname(kx), keyname(ky))
}
sub1 = sprintf("%s, %s; %s deviation vectors, chaos.tau = %g%s, t = %s .. %s%s", esc(mname(file)), tol(file), \
               dattr(file, "/chaos", "vectors"), num(dattr(file, "/chaos", "tau")), tunit(file), \
               cfg(file, "time.start"), cfg(file, "time.end"), tunit(file))
sub2 = nfail > 0 ? sprintf("\n{/*0.9 %d of the %d members failed (sweep.on\\_failure = record): grey, no value}", \
                           nfail, nx * ny) : ""

set terminal pngcairo enhanced size @size font "sans,11"
set encoding utf8
set output out
eval incmark(file)   # a file whose run stopped early (complete = 0) says so (lib.gp)
# the title fits the canvas (it was once clipped at both sides): lines of at most W / (mean character width),
# pngcairo's sans at 11 pt being ~9.5 pixels a character in bold, ~7 at 0.9 of that size
_W = int(real(size[1:strstrt(size, ",") - 1]))
set title sprintf("{/:Bold %s}\n{/*0.9 %s}%s", wrap(title, int((_W - 40) / 9.5), "}\n{/:Bold "), \
                  wrap(sub1, int((_W - 40) / 7.0), "}\n{/*0.9 "), sub2)
set xlabel ulab(keyname(kx), unitof(file, "/chaos", kx))
set ylabel ulab(keyname(ky), unitof(file, "/chaos", ky))
set cblabel meaning
set palette rgbformulae 33, 13, 10
if (islog) { set logscale cb; set format cb "10^{%L}" }
# MEGNO: the scale ends at 8 by default (chaotic values grow like lambda t / 2 without bound and would
# squeeze the regular ~2 and the border into one colour); larger values take the top colour
if (!exists("cbmax") && ind eq "megno") { cbmax = 8 }
if (exists("cbmax")) { set cbrange [0:cbmax] }
set autoscale xfix; set autoscale yfix
# a failed member's cell is NaN, which `with image` leaves transparent: the grey behind the graph shows there
failgrey = "#a0a0a0"
set object 1 rectangle from graph 0, 0 to graph 1, 1 behind fillcolor rgb failgrey fillstyle solid noborder
if (nfail > 0) { set key outside bottom center horizontal samplen 1.5; set bmargin 5 } else { set key off }
plot grid using 1:2:(islog ? floor16($3) : $3) with image notitle, \
     (nfail > 0 ? NaN : 1/0) with boxes fillstyle solid fillcolor rgb failgrey \
         title sprintf("failed member (%d of %d): no value", nfail, nx * ny)
if (exists("verbose") && verbose) {
    # (gnuplot 5.4's pngcairo gives GPVAL_TERM_[XY]MIN/MAX in pixels, y from the bottom)
    _h = int(real(size[strstrt(size, ",") + 1:]))
    print sprintf("plot area: x %.1f .. %.1f, y %.1f .. %.1f pixels from the top left; %s %.17g .. %.17g, %s %.17g .. %.17g", \
                  GPVAL_TERM_XMIN, GPVAL_TERM_XMAX, _h - GPVAL_TERM_YMAX, _h - GPVAL_TERM_YMIN, \
                  "x", GPVAL_X_MIN, GPVAL_X_MAX, "y", GPVAL_Y_MIN, GPVAL_Y_MAX)
}
set output
