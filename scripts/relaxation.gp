# relaxation.gp - relaxation fixes the energy, not the phase: |dE/E0| (top) and the max-norm state
# error against a tight reference (bottom) over time, without and with integrator.relaxation.
# Data: the file scripts/relaxation writes (t, dE off, dE on, error off, error on, reference agreement).
#   gnuplot -e "dat='out/relaxation.dat'; out='out/relaxation.png'" scripts/relaxation.gp
if (!exists("dat")) { print "relaxation.gp: set dat='out/relaxation.dat' (run scripts/relaxation)"; exit status 2 }
if (!exists("out")) out = "relaxation.png"
set terminal pngcairo size 900,800 font ",10"
set output out
set multiplot layout 2,1 title "Spring pendulum, Fehlberg 7(8), rtol = atol = 1e-6, IC [1.82, 0, {/Symbol p}, 0]"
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
