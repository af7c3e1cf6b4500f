# discrete_cost.gp: chart of validation/discrete_bench.csv (setae_discrete_bench): left, wall time
# of a full step-hold-retract run against N per method/linalg, with an N log N guide through the
# largest ida/fft run; right, the wall time per step and the Krylov iterations per linear solve.
# Rows that were skipped (empty N) are not drawn.
# Usage: gnuplot -e "csv='validation/discrete_bench.csv'; out='validation/fig/discrete_cost.png'" \
#          validation/bench/discrete_cost.gp
if (!exists("csv")) csv = 'validation/discrete_bench.csv'
if (!exists("out")) out = 'validation/fig/discrete_cost.png'
set terminal pngcairo size 1400,620 noenhanced font 'Sans,11' linewidth 1.5
set output out
set datafile separator ','
sel(m, l, col) = (strcol(3) eq m && strcol(4) eq l && strlen(strcol(2)) > 0) ? column(col) : 1/0
# the rows of one method/linalg that ran (a line through 1/0 rows would break at each)
rows(m, l) = sprintf("< awk -F, 'NR > 1 && $3 == \"%s\" && $4 == \"%s\" && $2 != \"\"' %s", m, l, csv)

stats csv using (sel('ida', 'fft', 2)) nooutput
Nmax = STATS_max
stats csv using ((strcol(3) eq 'ida' && strcol(4) eq 'fft' && $2 == Nmax) ? $7 : 1/0) nooutput
tmax = STATS_max
stats csv using ((strcol(3) eq 'ida' && strcol(4) eq 'fft' && $2 == Nmax) ? $18 : 1/0) nooutput
smax = STATS_max
nlogn(N) = tmax * (N * log(N)) / (Nmax * log(Nmax))
snlogn(N) = smax * (N * log(N)) / (Nmax * log(Nmax))

set multiplot layout 1,2 title 'discrete engine: speed scene (halfspace, sphere, Schapery P_c = 0.3, step-hold-retract to detachment; IDA rtol 1e-6)'
set logscale xy
set format x '1e%L'
set format y '1e%L'
set xrange [50:2e5]
set grid lc rgb '#dddddd'
set key bottom right box opaque font ',10'
set xlabel 'N (pillars)'
set ylabel 'time per run [s] (min of repeats; dashed: CPU)'
set title 'cost of a run'
set arrow 1 from 50, 30 to 2e5, 30 nohead dt 2 lc rgb '#888888'
set label 1 'target: 30 s at N = 1e4' at 60, 40 font ',9' tc rgb '#666666'
set arrow 2 from 50, 600 to 2e5, 600 nohead dt 2 lc rgb '#888888'
set label 2 'target: 10 min at N = 1e5' at 60, 800 font ',9' tc rgb '#666666'
set yrange [1e-2:3e3]
plot rows('ida','dense') using 2:7 with linespoints lw 2 pt 7 lc rgb '#0072B2' title 'ida / dense', \
     rows('ida','fft') using 2:7 with linespoints lw 2 pt 5 lc rgb '#D55E00' title 'ida / fft', \
     rows('ida','dense') using 2:8 with linespoints lw 1 dt 2 pt 6 lc rgb '#0072B2' title 'ida / dense: CPU time', \
     rows('ida','fft') using 2:8 with linespoints lw 1 dt 2 pt 4 lc rgb '#D55E00' title 'ida / fft: CPU time', \
     rows('recurrence','dense') using 2:7 with linespoints lw 2 pt 9 lc rgb '#009E73' title 'recurrence / dense', \
     rows('recurrence','fft') using 2:7 with linespoints lw 2 pt 11 lc rgb '#CC79A7' title 'recurrence / fft', \
     [100:2e5] nlogn(x) with lines dt 3 lw 1.5 lc rgb 'black' title 'N log N (through the largest ida/fft)'
unset arrow 1
unset arrow 2
unset label 1
unset label 2
set title 'cost per step, and Krylov iterations per linear solve (fft)'
set ylabel 'wall time per step [s]'
set yrange [*:*]
set y2label 'PCG iterations per linear solve'
set logscale y2
set y2tics
set format y2 '%g'
plot rows('ida','dense') using 2:18 with linespoints lw 2 pt 7 lc rgb '#0072B2' title 'ida / dense: s per step', \
     rows('ida','fft') using 2:18 with linespoints lw 2 pt 5 lc rgb '#D55E00' title 'ida / fft: s per step', \
     rows('ida','fft') using 2:($8/$10) with linespoints lw 1 dt 2 pt 4 lc rgb '#D55E00' title 'ida / fft: CPU s per step', \
     rows('recurrence','dense') using 2:18 with linespoints lw 2 pt 9 lc rgb '#009E73' title 'recurrence / dense: s per step', \
     rows('recurrence','fft') using 2:18 with linespoints lw 2 pt 11 lc rgb '#CC79A7' title 'recurrence / fft: s per step', \
     [100:2e5] snlogn(x) with lines dt 3 lw 1.5 lc rgb 'black' title 'N log N', \
     rows('ida','fft') using 2:19 axes x1y2 with linespoints lw 1.5 dt 2 pt 4 lc rgb '#D55E00' title 'ida / fft: PCG its per solve (right)', \
     rows('recurrence','fft') using 2:19 axes x1y2 with linespoints lw 1.5 dt 2 pt 10 lc rgb '#CC79A7' title 'recurrence / fft: its per solve (right)'
unset multiplot
