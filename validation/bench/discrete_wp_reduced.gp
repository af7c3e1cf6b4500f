# discrete_wp_reduced.gp: work against accuracy of the discrete engines (validation/discrete_wp_reduced.csv,
# setae_discrete_wp_reduced): the reduced engine (rtol 1e-2 .. 1e-12), IDA (rtol 1e-4 .. 1e-11) and the
# recurrence (5 .. 640 steps per scale) on the issue-10 scene (standard-solid Schapery, half-space,
# step-hold-retract to full detachment), one line per engine and N (N ~ 1e3 solid, ~3e3 dashed).
# Columns: the relative errors in Q_pulloff, t_pulloff, t_end and max |Q(t) - Q_ref(t)| / max |Q_ref|
# against IDA at rtol 1e-12; top row against CPU time, bottom row against the products with C.
# Stars: the reference's mutual difference with the reduced engine at rtol 1e-12 (filled) and IDA's
# self-convergence (rtol 1e-11 against 1e-12, open). Errors below 1e-16 are drawn at 1e-16.
# Usage: gnuplot -e "csv='validation/discrete_wp_reduced.csv'; out='validation/fig/discrete_wp_reduced.png'" \
#          validation/bench/discrete_wp_reduced.gp
if (!exists("csv")) csv = 'validation/discrete_wp_reduced.csv'
if (!exists("out")) out = 'validation/fig/discrete_wp_reduced.png'
set terminal pngcairo size 1800,900 noenhanced font 'Sans,10' linewidth 1.5
set output out
set datafile separator ','
ok(n, m) = (strcol(1) eq n && strcol(2) eq m && strcol(19) eq 'ok')
e(c) = column(c) < 1e-16 ? 1e-16 : column(c)
set multiplot layout 2,4 title 'discrete engines, work against accuracy: standard-solid Schapery, half-space, sphere, step-hold-retract to full detachment (reference: IDA rtol 1e-12, FFT path)'
set logscale xy
set format x '1e%L'
set format y '1e%L'
set yrange [5e-17:1e-2]
set grid lc rgb '#dddddd'
set ylabel 'relative error'
set key top right box opaque font ',8' spacing 0.9
do for [row = 0:1] {
  xc = row == 0 ? 5 : 9
  set xlabel (row == 0 ? 'CPU time per run [s] (min of 3)' : 'products with C per run')
  do for [c = 15:18] {
    q = c == 15 ? 'Q_pulloff' : (c == 16 ? 't_pulloff' : (c == 17 ? 't_end' : 'max |Q(t) - Q_ref(t)| / max |Q_ref|'))
    set title q
    if (c > 15 || row > 0) { unset key } else { set key }
    plot csv using (ok('1000','reduced') ? column(xc) : 1/0):(e(c)) with linespoints lw 2 pt 7 lc rgb '#009E73' title 'reduced, N ~ 1e3 (rtol 1e-2..1e-12)', \
         csv using (ok('3000','reduced') ? column(xc) : 1/0):(e(c)) with linespoints lw 2 dt 2 pt 7 lc rgb '#009E73' title 'reduced, N ~ 3e3', \
         csv using (ok('1000','ida') ? column(xc) : 1/0):(e(c)) with linespoints lw 2 pt 5 lc rgb '#0072B2' title 'ida, N ~ 1e3 (rtol 1e-4..1e-11)', \
         csv using (ok('3000','ida') ? column(xc) : 1/0):(e(c)) with linespoints lw 2 dt 2 pt 5 lc rgb '#0072B2' title 'ida, N ~ 3e3', \
         csv using (ok('1000','recurrence') ? column(xc) : 1/0):(e(c)) with linespoints lw 2 pt 9 lc rgb '#D55E00' title 'recurrence, N ~ 1e3 (5..640 steps/scale)', \
         csv using (ok('3000','recurrence') ? column(xc) : 1/0):(e(c)) with linespoints lw 2 dt 2 pt 9 lc rgb '#D55E00' title 'recurrence, N ~ 3e3', \
         csv using ((strcol(2) eq 'ref_reduced' && strcol(19) eq 'ok') ? column(xc) : 1/0):(e(c)) with points pt 3 ps 1.8 lw 2 lc rgb '#000000' title 'reduced rtol 1e-12 vs reference', \
         csv using ((strcol(2) eq 'selfconv' && strcol(19) eq 'ok') ? column(xc) : 1/0):(e(c)) with points pt 1 ps 2.5 lw 2 lc rgb '#777777' title 'IDA rtol 1e-11 vs reference'
  }
}
unset multiplot
