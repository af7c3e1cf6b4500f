# fit_bench.gp: the time of one 3-parameter scene fit against the curve's points
# (validation/bench/fit_bench.c); the issue's target is 1 s at 500 points.
# gnuplot -e "csv='validation/fit_bench.csv'; out='validation/fig/fit_bench.png'" validation/bench/fit_bench.gp
set terminal pngcairo size 800,520 noenhanced
set output out
set datafile separator ','
set logscale xy
set grid
set key top left
set xlabel 'points in the force curve'
set ylabel 'wall time of one fit [s] (median of 5)'
set title 'setae fit: p_c, rho, tau of the Schapery scene, 1 % noise, start 1.5x off'
set yrange [0.003:3]
set xrange [80:3000]
set arrow from 500, graph 0 to 500, graph 1 nohead dt 3 lc rgb '#999999'
plot 1 with lines dt 2 lw 2 lc rgb '#d62728' title 'target: 1 s at 500 points', \
     csv using ($2 == 1e-10 ? $1 : NaN):3 every ::1 with linespoints pt 7 lw 2 title 'rtol 1e-10 (the default)', \
     csv using ($2 == 1e-08 ? $1 : NaN):3 every ::1 with linespoints pt 5 lw 2 title 'rtol 1e-8'
