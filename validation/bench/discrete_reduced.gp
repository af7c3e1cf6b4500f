# discrete_reduced.gp: chart of validation/discrete_reduced.csv (setae_discrete_reduced_bench):
# CPU time against N of the reduced engine (warm and cold PCG starts; cold again with the FFT
# plans of the first run, as --fft-wisdom gives) and of the IDA engine. Columns: 4 fft_threads,
# 5 wall_s, 6 cpu_s.
# Usage: gnuplot -e "csv='validation/discrete_reduced.csv'; out='validation/fig/discrete_reduced.png'" \
#          validation/bench/discrete_reduced.gp
if (!exists("csv")) csv = 'validation/discrete_reduced.csv'
if (!exists("out")) out = 'validation/fig/discrete_reduced.png'
set terminal pngcairo size 900,620 noenhanced font 'Sans,11' linewidth 1.5
set output out
set datafile separator ','
rows(m, s) = sprintf("< awk -F, 'NR > 1 && $2 == \"%s\" && $3 == \"%s\" && $5 != \"\"' %s", m, s, csv)
set logscale xy
set format x '1e%L'
set grid lc rgb '#dddddd'
set xlabel 'pillars N'
set ylabel 'CPU time of a run [s] (the machine is shared)'
set key top left
set title 'speed scene (halfspace, sphere, Schapery, step-hold-retract to detachment; rtol 1e-6)'
plot rows('reduced', 'warm') using 1:6 with linespoints pt 7 title 'reduced, warm-started PCG', \
     rows('reduced', 'cold') using 1:6 with linespoints pt 5 title 'reduced, cold PCG (the default; FFT plans measured)', \
     rows('reduced', 'cold+wisdom') using 1:6 with linespoints pt 4 title 'reduced, cold, plans from wisdom (--fft-wisdom)', \
     rows('ida', '-') using 1:6 with linespoints pt 9 title 'IDA (full coupling)'
