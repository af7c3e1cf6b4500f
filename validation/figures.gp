# Renders the Fig. 2-4 reproductions; called by validation/figures.sh as
#   gnuplot -e "term='pngcairo'; out='validation/out'; fig='validation/fig'" validation/figures.gp
# Inputs (written by figures.sh, dimensionless per eq. 7):
#   out/NAME.dat        tbar sbar(=tbar-tbar_m) deltabar abar Qbar phase
#   out/markers_TAG.dat eps0 eps1 tbar_inc Qbar_inc abar_inc deltabar_inc
#                       tbar_pull Qbar_pull abar_pull deltabar_pull tbar_m tbar_end rho
#   out/summary_sweep_sorted.csv

if (!exists("term")) term = 'pngcairo'
if (!exists("out")) out = 'validation/out'
if (!exists("fig")) fig = 'validation/fig'

if (term eq 'pngcairo') {
  set terminal pngcairo size 960,680 enhanced font 'Sans,13' linewidth 1.5
  E = 'ε'; TAU = 'τ'; DEL = 'δ'; PI = 'π'; INF = '∞'; RHO = 'ρ'
} else {
  set terminal png size 960,680 enhanced font 'Sans,12' linewidth 1.5
  E = 'eps'; TAU = 'tau'; DEL = 'delta'; PI = 'pi'; INF = 'inf'; RHO = 'rho'
}

set linetype 1 lc rgb '#0072B2' lw 2
set linetype 2 lc rgb '#D55E00' lw 2
set linetype 3 lc rgb '#009E73' lw 2
set linetype 4 lc rgb '#CC79A7' lw 2
set linetype 5 lc rgb '#E69F00' lw 2
set linetype 6 lc rgb '#000000' lw 2
set grid lc rgb '#dddddd' lw 1
set key box opaque samplen 5 spacing 1.2

fig2 = 'fig2_eps1_0.1 fig2_eps1_1 fig2_eps1_5 fig2_eps1_20 fig2_eps1_100'
fig2lab = '0.1 1 5 20 100'
fig3 = 'fig3_eps0_0.5 fig3_eps0_1 fig3_eps0_1.5 fig3_eps0_3 fig3_eps0_10'
fig3lab = '0.5 1 1.5 3 10'
dat(f) = out.'/'.f.'.dat'
m2 = out.'/markers_fig2.dat'
m3 = out.'/markers_fig3.dat'
mrho = out.'/markers_rho.dat'

Xt = 't/'.TAU.'_R'
Xs = '(t - t_m)/'.TAU.'_R   (log scale)'
Ya = 'a/a_m'
Yq = 'Q/(2'.PI.'R'.DEL.'_{00}^2k_'.INF.')'
Xd = DEL.'_0/'.DEL.'_{00}'
marks = 'filled circle: pull-off;  open square: t_{inc}'

# unloading stage only (t >= t_m); 'pos' variant for the log axis
U(x) = (column(2) >= 0 ? x : NaN)
P(x) = (column(2) > 0 ? x : NaN)

# ---------------- Fig. 2: effect of the unloading rate (eps0 = 1.5) ----------------
set logscale x
set xrange [1e-3:300]
set format x '10^{%L}'

set output fig.'/fig2a_radius.png'
set title 'Fig. 2a: contact radius, unloading stage, '.E.'_0 = 1.5, '.RHO.' = 0.1, t_m = 10'.TAU.'_R'.\
  "\n{/*0.8 ".marks.'}'
set xlabel Xs
set ylabel Ya
set yrange [0:1.08]
set key left bottom
plot for [i=1:5] dat(word(fig2,i)) u (P($2)):4 w l lt i dt i lw 2 t E.'_1 = '.word(fig2lab,i), \
     for [i=1:5] m2 every ::(i-1)::(i-1) u ($3-$11):5 w p pt 4 ps 2 lc i notitle, \
     for [i=1:5] m2 every ::(i-1)::(i-1) u ($7-$11):9 w p pt 7 ps 1.6 lc i notitle

set output fig.'/fig2b_force.png'
set title 'Fig. 2b: contact force, unloading stage, '.E.'_0 = 1.5, '.RHO.' = 0.1, t_m = 10'.TAU.'_R'.\
  "\n{/*0.8 ".marks.'}'
set ylabel Yq
set yrange [*:*]
set key right bottom
plot for [i=1:5] dat(word(fig2,i)) u (P($2)):5 w l lt i dt i lw 2 t E.'_1 = '.word(fig2lab,i), \
     for [i=1:5] m2 every ::(i-1)::(i-1) u ($3-$11):4 w p pt 4 ps 2 lc i notitle, \
     for [i=1:5] m2 every ::(i-1)::(i-1) u ($7-$11):8 w p pt 7 ps 1.6 lc i notitle
unset logscale x
set format x '%g'
set xrange [*:*]

# ---------------- Fig. 3: effect of the adhesion strength (eps1 = 5) ----------------
set output fig.'/fig3a_radius.png'
set title 'Fig. 3a: contact radius, unloading stage, '.E.'_1 = 5, '.RHO.' = 0.1, t_m = 10'.TAU.'_R'.\
  "\n{/*0.8 ".marks.'}'
set xlabel Xt
set ylabel Ya
set xrange [10:25.5]
set yrange [0:1.08]
set key right top
plot for [i=1:5] dat(word(fig3,i)) u (U($1)):4 w l lt i dt i lw 2 t E.'_0 = '.word(fig3lab,i), \
     for [i=1:5] m3 every ::(i-1)::(i-1) u 3:5 w p pt 4 ps 2 lc i notitle, \
     for [i=1:5] m3 every ::(i-1)::(i-1) u 7:9 w p pt 7 ps 1.6 lc i notitle

set output fig.'/fig3b_force.png'
set title 'Fig. 3b: contact force, unloading stage, '.E.'_1 = 5, '.RHO.' = 0.1, t_m = 10'.TAU.'_R'.\
  "\n{/*0.8 ".marks.'}'
set ylabel Yq
set yrange [*:*]
set key right bottom
plot for [i=1:5] dat(word(fig3,i)) u (U($1)):5 w l lt i dt i lw 2 t E.'_0 = '.word(fig3lab,i), \
     for [i=1:5] m3 every ::(i-1)::(i-1) u 3:4 w p pt 4 ps 2 lc i notitle, \
     for [i=1:5] m3 every ::(i-1)::(i-1) u 7:8 w p pt 7 ps 1.6 lc i notitle

# ---------------- Fig. 4: force-displacement curves in the unloading stage ----------------
set output fig.'/fig4a_force_displacement.png'
set title 'Fig. 4a: force vs displacement (unloading from '.DEL.'_0 = '.DEL.'_{00}), '.E.'_0 = 1.5'.\
  "\n{/*0.8 ".marks.'}'
set xlabel Xd
set ylabel Yq
set xrange [-0.75:1.05]
set key right bottom
plot for [i=1:5] dat(word(fig2,i)) u (U($3)):5 w l lt i dt i lw 2 t E.'_1 = '.word(fig2lab,i), \
     for [i=1:5] m2 every ::(i-1)::(i-1) u 6:4 w p pt 4 ps 2 lc i notitle, \
     for [i=1:5] m2 every ::(i-1)::(i-1) u 10:8 w p pt 7 ps 1.6 lc i notitle

set output fig.'/fig4b_force_displacement.png'
set title 'Fig. 4b: force vs displacement (unloading from '.DEL.'_0 = '.DEL.'_{00}), '.E.'_1 = 5'.\
  "\n{/*0.8 ".marks.'}'
set xrange [-2.1:1.05]
set key right bottom
plot for [i=1:5] dat(word(fig3,i)) u (U($3)):5 w l lt i dt i lw 2 t E.'_0 = '.word(fig3lab,i), \
     for [i=1:5] m3 every ::(i-1)::(i-1) u 6:4 w p pt 4 ps 2 lc i notitle, \
     for [i=1:5] m3 every ::(i-1)::(i-1) u 10:8 w p pt 7 ps 1.6 lc i notitle

# ---------------- eq. (6): a(t) does not depend on rho; Q(t) does ----------------
# eq. (6) in eq. (7) variables (eps0 = 1.5, eps1 = 5): t_inc = 10 + 5/1.5, abar = sqrt(1 - (t - t_inc)/5)
tinc = 10 + 5/1.5
eq6(t) = t < 10 ? NaN : (t <= tinc ? 1 : (t <= tinc + 5 ? sqrt(1 - (t - tinc)/5) : NaN))
set terminal push
if (term eq 'pngcairo') {
  set terminal pngcairo size 1280,560 enhanced font 'Sans,13' linewidth 1.5
} else {
  set terminal png size 1280,560 enhanced font 'Sans,12' linewidth 1.5
}
set output fig.'/fig_radius_rho.png'
set multiplot layout 1,2 title 'Same V ('.E.'_0 = 1.5, '.E.'_1 = 5), different '.RHO.\
  ': radius coincides (eq. 6), force does not'
set xrange [10:18.5]
set samples 2000
set xlabel Xt
set ylabel Ya
set yrange [0:1.08]
set key left bottom
unset title
plot dat('fig2_eps1_5') u (U($1)):4 w l lt 1 lw 5 t RHO.' = 0.1', \
     dat('fig2_eps1_5_rho0.5') u (U($1)):4 w l lt 2 dt 2 lw 3 t RHO.' = 0.5', \
     eq6(x) w l lt 6 lw 1 dt 3 t 'eq. (6)'
set ylabel Yq
set yrange [*:*]
set key right bottom
plot dat('fig2_eps1_5') u (U($1)):5 w l lt 1 t RHO.' = 0.1', \
     dat('fig2_eps1_5_rho0.5') u (U($1)):5 w l lt 2 t RHO.' = 0.5', \
     for [i=1:2] mrho every ::(i-1)::(i-1) u 3:4 w p pt 4 ps 2 lc i notitle, \
     for [i=1:2] mrho every ::(i-1)::(i-1) u 7:8 w p pt 7 ps 1.6 lc i notitle
unset multiplot

# ---------------- sweep: where the pull-off is the kink at t_inc ----------------
set output fig.'/fig_kink_window.png'
set multiplot layout 1,2 title 'Pull-off position over ('.E.'_0, '.E.'_1), '.RHO.' = 0.1, t_m = 10'.TAU.'_R  '.\
  '(0 on the left = pull-off at the kink t_{inc})'
set datafile separator ','
sw = out.'/summary_sweep_sorted.csv'
e0s = '0.5 0.9 1.1 1.5 3'
set logscale x
set format x '10^{%L}'
set xrange [0.07:1500]
set xlabel E.'_1 = '.DEL.'_{00}/(V'.TAU.'_R)'
set ylabel '(t_{pulloff} - t_{inc})/(t_{end} - t_{inc})'
set yrange [-0.02:*]
set key left top
plot for [i=1:5] sw u (abs($1 - word(e0s,i)) < 1e-9 ? $2 : NaN):(($5-$3)/($8-$3)) w lp lt i pt 7 \
       t E.'_0 = '.word(e0s,i)
set ylabel '-Q/(2'.PI.'R'.DEL.'_{00}^2k_'.INF.')   (log scale)'
set title '{/*0.85 filled: pull-off force;  open squares: force at t_{inc} (where negative)}'
set yrange [*:*]
set logscale y
set format y '%g'
set key right top
plot for [i=1:5] sw u (abs($1 - word(e0s,i)) < 1e-9 ? $2 : NaN):(-$16) w lp lt i pt 7 \
       t E.'_0 = '.word(e0s,i), \
     for [i=1:5] sw u (abs($1 - word(e0s,i)) < 1e-9 ? $2 : NaN):($15 < 0 ? -$15 : NaN) w p lt i pt 4 ps 1.8 \
       notitle
unset title
unset multiplot
set datafile separator whitespace
