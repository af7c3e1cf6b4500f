# fit_section6.gp: the Section 6 worked example (validation/bench/fit_section6.c): one Schapery
# "experiment" at two retraction speeds, the joint Schapery fit and the SLP fit of each speed.
# gnuplot -e "csv='validation/fit_section6_curves.csv'; out='validation/fig/fit_section6.png'" validation/bench/fit_section6.gp
set terminal pngcairo size 1100,800 noenhanced
set output out
set datafile separator ','
set multiplot layout 2,2 title 'Section 6: Schapery data (noise 0.5 % of max|Q|) fitted by Schapery (p_c) and SLP (dl_max), material known'
set grid
set key top right
set xlabel 't - t_m [s]'
set ylabel 'Q [N]'
set title 'slow: V = 2e-4 mm/s (eps1 = 50)'
plot csv using ($1 == 0 ? $2 - 20 : NaN):3 every ::1 with points pt 7 ps 0.4 lc rgb '#777777' title 'data', \
     '' using ($1 == 0 ? $2 - 20 : NaN):6 every ::1 with lines lw 2 lc rgb '#1f77b4' title 'Schapery, joint fit', \
     '' using ($1 == 0 ? $2 - 20 : NaN):7 every ::1 with lines lw 2 dt 2 lc rgb '#d62728' title 'SLP, fit to this speed'
set title 'fast: V = 2e-2 mm/s (eps1 = 0.5)'
plot csv using ($1 == 1 ? $2 - 20 : NaN):3 every ::1 with points pt 7 ps 0.4 lc rgb '#777777' title 'data', \
     '' using ($1 == 1 ? $2 - 20 : NaN):6 every ::1 with lines lw 2 lc rgb '#1f77b4' title 'Schapery, joint fit', \
     '' using ($1 == 1 ? $2 - 20 : NaN):7 every ::1 with lines lw 2 dt 2 lc rgb '#d62728' title 'SLP, best fit (dl_max -> 0)'
set ylabel '(Q_fit - Q)/sigma'
set title 'slow: residuals'
set yrange [-6:6]
plot csv using ($1 == 0 ? $2 - 20 : NaN):(($6 - $3) / $4) every ::1 with points pt 7 ps 0.4 lc rgb '#1f77b4' title 'Schapery', \
     '' using ($1 == 0 ? $2 - 20 : NaN):(($7 - $3) / $4) every ::1 with points pt 6 ps 0.4 lc rgb '#d62728' title 'SLP'
set title 'fast: residuals (SLP off the scale: up to 100s of sigma)'
set autoscale y
set logscale y
set ylabel '|Q_fit - Q|/sigma'
plot csv using ($1 == 1 ? $2 - 20 : NaN):(abs($6 - $3) / $4) every ::1 with points pt 7 ps 0.4 lc rgb '#1f77b4' title 'Schapery', \
     '' using ($1 == 1 ? $2 - 20 : NaN):(abs($7 - $3) / $4) every ::1 with points pt 6 ps 0.4 lc rgb '#d62728' title 'SLP'
unset multiplot
