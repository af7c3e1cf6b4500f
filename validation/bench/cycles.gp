# The cyclic steady state's cost against t_rest/theta (validation/bench/cycles_bench.c):
#   gnuplot -e "csv='validation/cycles.csv'; out='validation/fig/cycles.png'" validation/bench/cycles.gp
set terminal pngcairo size 900,420 noenhanced
set output out
set datafile separator ','
set multiplot layout 1,2 title 'cyclic steady state: Anderson (KIN_FP, depth 5), plain cycling, Newton-Krylov'
set logscale xy
set grid
set key top right
set xlabel 't_rest / theta'
set ylabel 'cycles of the engine'
plot csv every ::1 using ($2 eq 'anderson' ? $1 : 1/0):5 with linespoints pt 7 title 'Anderson', \
     csv every ::1 using ($2 eq 'plain' ? $1 : 1/0):5 with linespoints pt 5 title 'plain cycling', \
     csv every ::1 using ($2 eq 'newton' ? $1 : 1/0):5 with linespoints pt 9 title 'Newton-Krylov'
set ylabel 'wall time [s]'
plot csv every ::1 using ($2 eq 'anderson' ? $1 : 1/0):7 with linespoints pt 7 title 'Anderson', \
     csv every ::1 using ($2 eq 'plain' ? $1 : 1/0):7 with linespoints pt 5 title 'plain cycling', \
     csv every ::1 using ($2 eq 'newton' ? $1 : 1/0):7 with linespoints pt 9 title 'Newton-Krylov'
unset multiplot
