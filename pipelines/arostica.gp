# The Arostica et al. 2025 benchmark's curves: p0 and p1, each component, steps 0A, 0B and 1,
# heartcal (lines) against CardioMechanics' published run (points, a code of the cohort).
#   gnuplot -e "dir='verification/arostica_N2'; ref='samples/verification/arostica_reference'; out='a.png'" arostica.gp
set terminal png size 1500,900 font ",10"
set output out
set datafile separator ","
set key top right font ",8"
set grid
set multiplot layout 2,3 title "Arostica et al. 2025, monoventricle: heartcal (lines) and CardioMechanics (points)"
steps = "0A 0B 1"
do for [p = 0:1] {
  do for [i = 1:3] {
    s = word(steps, i)
    set title sprintf("step %s, p%d", s, p)
    set xlabel "time (s)"
    set ylabel "displacement (mm)"
    f = sprintf("%s/arostica_step_%s.csv", dir, s)
    r = sprintf("%s/cardiomechanics_step_%s.csv", ref, s)
    c = 2 + 3 * p
    plot f u 1:c w l lw 2 lc 1 t "ux", f u 1:(column(c+1)) w l lw 2 lc 2 t "uy", \
         f u 1:(column(c+2)) w l lw 2 lc 3 t "uz", \
         r u 1:(1000*column(c)) every 2 w p pt 6 ps 0.6 lc 1 notitle, \
         r u 1:(1000*column(c+1)) every 2 w p pt 6 ps 0.6 lc 2 notitle, \
         r u 1:(1000*column(c+2)) every 2 w p pt 6 ps 0.6 lc 3 notitle
  }
}
unset multiplot
