# discrete_reduced.gp: chart of validation/discrete_reduced.csv (setae_discrete_reduced_bench):
# CPU time against N of the reduced engine (warm and cold PCG starts) and of the IDA engine.
# Usage: gnuplot -e "csv='validation/discrete_reduced.csv'; out='validation/fig/discrete_reduced.png'" \
#          validation/bench/discrete_reduced.gp
if (!exists("csv")) csv = 'validation/discrete_reduced.csv'
if (!exists("out")) out = 'validation/fig/discrete_reduced.png'
set terminal pngcairo size 900,620 noenhanced font 'Sans,11' linewidth 1.5
set output out
set datafile separator ','
rows(m, s) = sprintf("< awk -F, 'NR > 1 && $2 == \"%s\" && $3 == \"%s\" && $4 != \"\"' %s", m, s, csv)
set logscale xy
set format x '1e%L'
set grid lc rgb '#dddddd'
set xlabel 'pillars N'
set ylabel 'CPU time of a run [s] (the machine is shared)'
set key top left
set title 'speed scene (halfspace, sphere, Schapery, step-hold-retract to detachment; rtol 1e-6)'
plot rows('reduced', 'warm') using 1:5 with linespoints pt 7 title 'reduced, warm-started PCG', \
     rows('reduced', 'cold') using 1:5 with linespoints pt 5 title 'reduced, cold PCG', \
     rows('ida', '-') using 1:5 with linespoints pt 9 title 'IDA (full coupling)'
