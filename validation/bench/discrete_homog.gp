# gnuplot -e "csv='validation/discrete_homog.csv'; out='validation/fig/discrete_homog.png'" validation/bench/discrete_homog.gp
set terminal pngcairo size 900,600 font ",11"
set output out
set datafile separator ","
set logscale xy
set key top left
set grid
set xlabel "spacing / a_m"
set ylabel "relative error against the homogenized exact solution"
set title "Discrete array, backing none, SLP: convergence to the homogenized model (t_{end} is exact)"
f(x) = c * x
c = 0.5
fit f(x) csv using 1:11 every ::1 via c
plot csv using 1:11 every ::1 with linespoints pt 7 title "Q_{off}", \
     csv using 1:($9 > 0 ? $9 : 1/0) every ::1 with linespoints pt 5 title "t_{inc}", \
     f(x) with lines dt 2 title sprintf("%.2f s/a (first order)", c)
