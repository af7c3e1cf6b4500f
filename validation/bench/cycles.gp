# The cyclic steady state's cost against t_rest/theta (validation/bench/cycles_bench.c):
#   gnuplot -e "csv='validation/cycles.csv'; out='validation/fig/cycles.png'" validation/bench/cycles.gp
# columns: pillars,t_rest_over_theta,method,converged,status,cycles,restarts,seconds,...
set terminal pngcairo size 1000,440 noenhanced
set output out
set datafile separator ','
set multiplot layout 1,2 title 'cyclic steady state: Anderson (KIN_FP, depth 5), plain cycling, Newton-Krylov (N = 61 open, 241 filled)'
set logscale xy
set grid
set key top right font ',8'
set xlabel 't_rest / theta'
sel(m, n, c) = (strcol(3) eq m && $1 == n) ? column(c) : 1/0
do for [c in "6 8"] {
  set ylabel (c eq "6" ? 'cycles of the engine' : 'wall time [s]')
  plot csv every ::1 using 2:(sel('anderson', 61, c + 0)) with linespoints pt 6 lc 1 title 'Anderson 61', \
       csv every ::1 using 2:(sel('plain', 61, c + 0)) with linespoints pt 4 lc 2 title 'plain 61', \
       csv every ::1 using 2:(sel('newton', 61, c + 0)) with linespoints pt 8 lc 3 title 'Newton-Krylov 61', \
       csv every ::1 using 2:(sel('anderson', 241, c + 0)) with linespoints pt 7 lc 1 title 'Anderson 241', \
       csv every ::1 using 2:(sel('plain', 241, c + 0)) with linespoints pt 5 lc 2 title 'plain 241', \
       csv every ::1 using 2:(sel('newton', 241, c + 0)) with linespoints pt 9 lc 3 title 'Newton-Krylov 241'
}
unset multiplot
