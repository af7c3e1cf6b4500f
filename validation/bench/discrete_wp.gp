# discrete_wp.gp: work-precision chart of validation/discrete_wp.csv (setae_discrete_wp): one panel
# per quantity (t_inc, t_end, Q_pulloff), relative error against the IDA rtol 1e-12 reference vs
# wall time, one curve per method and law; the reference's self-convergence (IDA rtol 1e-11
# against it) as a star. Errors below 1e-16 are drawn at 1e-16. Skipped runs are not drawn.
# Usage: gnuplot -e "csv='validation/discrete_wp.csv'; out='validation/fig/discrete_wp.png'" \
#          validation/bench/discrete_wp.gp
if (!exists("csv")) csv = 'validation/discrete_wp.csv'
if (!exists("out")) out = 'validation/fig/discrete_wp.png'
set terminal pngcairo size 1500,600 noenhanced font 'Sans,11' linewidth 1.5
set output out
set datafile separator ','
ok(l, m) = (strcol(1) eq l && strcol(2) eq m && strcol(15) eq 'ok')
e(c) = column(c) < 1e-16 ? 1e-16 : column(c)
stats csv using (strcol(2) eq 'recurrence' && strcol(15) eq 'ok' ? 1 : 0) every ::1 nooutput
nrec = STATS_sum
set multiplot layout 1,3 title 'discrete engine work-precision: halfspace, sphere, step-hold-retract, N ~ 200 (reference: IDA rtol 1e-12, dense)'
set logscale xy
set format x '1e%L'
set format y '1e%L'
set yrange [5e-17:1]
set grid lc rgb '#dddddd'
set xlabel 'wall time per run [s] (min of 3)'
set ylabel 'relative error'
set key top right box opaque font ',8' spacing 0.9
if (nrec == 0) { set label 1 'recurrence: no run (skipped, see the status column of the CSV)' at graph 0.02, graph 0.04 font ',9' tc rgb '#009E73' }
do for [c = 12:14] {
  q = c == 12 ? 't_inc' : (c == 13 ? 't_end' : 'Q_pulloff')
  set title q
  plot csv using (ok('pc','ida') ? $5 : 1/0):(e(c)) with linespoints lw 2 pt 7 lc rgb '#0072B2' title 'ida, law pc (rtol 1e-3..1e-10)', \
       csv using (ok('schapery','ida') ? $5 : 1/0):(e(c)) with linespoints lw 2 dt 2 pt 5 lc rgb '#D55E00' title 'ida, law schapery', \
       csv using (ok('pc','recurrence') ? $5 : 1/0):(e(c)) with linespoints lw 2 pt 9 lc rgb '#009E73' title 'recurrence, law pc (5..640 steps/scale)', \
       csv using (ok('schapery','recurrence') ? $5 : 1/0):(e(c)) with linespoints lw 2 dt 2 pt 11 lc rgb '#CC79A7' title 'recurrence, law schapery', \
       csv using (ok('pc','selfconv') ? $5 : 1/0):(e(c)) with points pt 3 ps 2.5 lw 2 lc rgb '#0072B2' title 'self-convergence pc (rtol 1e-11 vs 1e-12)', \
       csv using (ok('schapery','selfconv') ? $5 : 1/0):(e(c)) with points pt 3 ps 2.5 lw 2 lc rgb '#D55E00' title 'self-convergence schapery'
}
unset multiplot
