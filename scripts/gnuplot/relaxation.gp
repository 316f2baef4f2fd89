# relaxation.gp - relaxation fixes the energy, not the phase: |dE/E0| (top) and the max-norm state
# error against a tight reference (bottom) over time, without and with integrator.relaxation.
# Data: the file scripts/relaxation writes (t, dE off, dE on, error off, error on, reference agreement);
# file: the run without relaxation, whose attributes (read with cl, the chaoslab binary) name the method
# and tolerance in the title.
#   gnuplot -e "cl='build/chaoslab'; dat='out/relaxation.dat'; file='out/relax_off.h5'; out='out/relaxation.png'" \
#       scripts/gnuplot/relaxation.gp
if (!exists("cl")) cl = "chaoslab"
_dir(s) = strstrt(s, "/") ? s[1:strstrt(s, "/")] . _dir(s[strstrt(s, "/") + 1:]) : ""
load _dir(exists("ARG0") ? ARG0 : "") . "lib.gp"
_m = clbroken("relaxation.gp"); if (_m ne "") { print _m; exit status 1 }
if (!exists("dat") || !exists("file")) {
    print "relaxation.gp: set dat='out/relaxation.dat' and file='out/relax_off.h5' (run scripts/relaxation)"
    exit status 2
}
if (!exists("out")) out = "relaxation.png"
set terminal pngcairo size 900,800 font ",10"
set output out
set multiplot layout 2,1 title sprintf("%s, %s, rtol = atol = %s: relaxation fixes the energy, not the phase", \
    esc(attr(file, "system")), esc(mname(file)), nice(num(attr(file, "rtol"))))
set logscale y
set format y "10^{%L}"
set grid
set key center right
set ylabel "|E - E_0| / |E_0|"
plot dat every ::1 using 1:($2 > 0 ? $2 : 1e-17) with lines lw 1.5 title "without relaxation", \
     dat every ::1 using 1:($3 > 0 ? $3 : 1e-17) with lines lw 1.5 title "with relaxation (outputs projected onto E = E_0)"
set key bottom right
set xlabel "t [s]"
set ylabel "max_i |y_i - y_i^{ref}|"
plot dat every ::1 using 1:4 with lines lw 1.5 title "without relaxation", \
     dat every ::1 using 1:5 with lines lw 1.5 title "with relaxation", \
     dat every ::1 using 1:6 with lines dt 2 lc rgb "gray" title "reference vs Verner 9(8) 1e-13 (its own error)"
unset multiplot
