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
# of the colour scale; MEGNO: 8 by default, so that the regular/chaotic border stands out).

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
if (!exists("title")) {
    title = sprintf("%s of %s over %s and %s", meaning, esc(attr(file, "system")), keyname(kx), keyname(ky))
}
sub1 = sprintf("%s, %s; %s deviation vectors, chaos.tau = %s s, t = %s .. %s", esc(mname(file)), tol(file), \
               dattr(file, "/chaos", "vectors"), dattr(file, "/chaos", "tau"), cfg(file, "time.start"), cfg(file, "time.end"))

set terminal pngcairo enhanced size @size font "sans,11"
set encoding utf8
set output out
set title sprintf("{/:Bold %s}\n{/*0.9 %s}", title, sub1)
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
set key off
plot dsrc(file, "/chaos") using 1:2:(islog ? floor16(column(c)) : column(c)) with image
set output
