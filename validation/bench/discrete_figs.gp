# discrete_figs.gp: the figures of setae_discrete_figs (validation/discrete_backing.csv,
# discrete_pillars.csv, discrete_edge.csv): Q(t) and n_attached(t) for backing none, halfspace and
# layer (H = 10 b) -> validation/fig/discrete_backing.png; the pillar forces at the pull-off time,
# (x, y) coloured by P, per backing -> validation/fig/discrete_pulloff_map.png; the pillar force
# against r at t_m, halfspace and layer against the uniform sharing of the homogenized model
# (E/c0)(delta0 - f) Psi(t_m) and backing none -> validation/fig/discrete_edge.png.
# Usage: gnuplot -e "dir='validation'" validation/bench/discrete_figs.gp
if (!exists("dir")) dir = 'validation'
set datafile separator ','
bk = dir.'/discrete_backing.csv'
pl = dir.'/discrete_pillars.csv'
ed = dir.'/discrete_edge.csv'
is(b) = strcol(1) eq b
# the rows of one backing (a line through 1/0 rows would break at each)
rows(b) = sprintf("< awk -F, 'NR > 1 && $1 == \"%s\"' %s", b, bk)

set terminal pngcairo size 1300,560 noenhanced font 'Sans,11' linewidth 1.5
set output dir.'/fig/discrete_backing.png'
set multiplot layout 1,2 title 'discrete engine, one scene per backing: sphere, Schapery P_c = 0.3, step-hold-retract (delta_max = 1, t_hold = 10, V = 0.1)'
set grid lc rgb '#dddddd'
set xlabel 't'
set ylabel 'Q (compressive > 0)'
set title 'total force Q(t)'
set key top right box opaque font ',10'
plot rows('none') using 2:5 with lines lw 2 lc rgb '#009E73' title 'none', \
     rows('halfspace') using 2:5 with lines lw 2 lc rgb '#D55E00' title 'halfspace', \
     rows('layer') using 2:5 with lines lw 2 lc rgb '#0072B2' title 'layer, H = 10 b'
set title 'attached pillars n(t)'
set ylabel 'n_attached'
plot rows('none') using 2:6 with steps lw 2 lc rgb '#009E73' title 'none', \
     rows('halfspace') using 2:6 with steps lw 2 lc rgb '#D55E00' title 'halfspace', \
     rows('layer') using 2:6 with steps lw 2 lc rgb '#0072B2' title 'layer, H = 10 b'
unset multiplot

set terminal pngcairo size 1500,500 noenhanced font 'Sans,11' linewidth 1.5
set output dir.'/fig/discrete_pulloff_map.png'
set multiplot layout 1,3 title 'pillar forces P at the pull-off time t_pulloff (min of Q); grey: not attached'
set size ratio -1
set xlabel 'x'
set ylabel 'y'
set palette defined (-1 '#2166ac', 0 '#f7f7f7', 1 '#b2182b')
set cblabel 'P'
unset key
do for [b in "none halfspace layer"] {
  set title b
  stats pl using ((is(b) && strcol(2) eq 't_pulloff' && strcol(9) eq 'attached') ? abs($7) : 1/0) nooutput
  pm = STATS_max
  set cbrange [-pm:pm]
  plot pl using ((is(b) && strcol(2) eq 't_pulloff' && strcol(9) ne 'attached') ? $4 : 1/0):5 with points pt 6 ps 0.6 lc rgb '#bbbbbb', \
       pl using ((is(b) && strcol(2) eq 't_pulloff' && strcol(9) eq 'attached') ? $4 : 1/0):5:7 with points pt 7 ps 1.0 lc palette
}
unset multiplot

set terminal pngcairo size 1400,580 noenhanced font 'Sans,11' linewidth 1.5
set output dir.'/fig/discrete_edge.png'
set size noratio
unset colorbox
set multiplot layout 1,2 title 'pillar force against r = |x| (sphere, Schapery P_c = 0.3)'
set title 'at t_m (end of hold): discrete against the uniform sharing of the homogenized model'
set xlabel 'r = |x| (distance from the punch axis)'
set ylabel 'P (compressive > 0)'
set key top right box opaque font ',10'
plot ed using 1:2 every ::1 with lines lw 2.5 lc rgb 'black' title 'uniform sharing (E/c0)(delta0 - f) Psi(t_m) (homogenized)', \
     pl using ((is('none') && strcol(2) eq 't_m' && strcol(9) eq 'attached') ? $6 : 1/0):7 with points pt 6 ps 1.2 lc rgb '#009E73' title 'discrete, backing none', \
     pl using ((is('halfspace') && strcol(2) eq 't_m' && strcol(9) eq 'attached') ? $6 : 1/0):7 with points pt 7 ps 0.8 lc rgb '#D55E00' title 'discrete, halfspace', \
     pl using ((is('layer') && strcol(2) eq 't_m' && strcol(9) eq 'attached') ? $6 : 1/0):7 with points pt 5 ps 0.6 lc rgb '#0072B2' title 'discrete, layer H = 10 b'
set title 'at t_pulloff (each backing its own): tension concentrates at the contact edge'
set key bottom left box opaque font ',10'
set arrow 1 from 0, -0.3 to 45, -0.3 nohead dt 2 lc rgb '#888888'
set label 1 '-P_c' at 1, -0.285 font ',9' tc rgb '#666666'
plot pl using ((is('none') && strcol(2) eq 't_pulloff' && strcol(9) eq 'attached') ? $6 : 1/0):7 with points pt 6 ps 1.2 lc rgb '#009E73' title 'discrete, backing none', \
     pl using ((is('halfspace') && strcol(2) eq 't_pulloff' && strcol(9) eq 'attached') ? $6 : 1/0):7 with points pt 7 ps 0.8 lc rgb '#D55E00' title 'discrete, halfspace', \
     pl using ((is('layer') && strcol(2) eq 't_pulloff' && strcol(9) eq 'attached') ? $6 : 1/0):7 with points pt 5 ps 0.6 lc rgb '#0072B2' title 'discrete, layer H = 10 b'
unset multiplot
