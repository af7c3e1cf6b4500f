# Renders the Section 4 figures (homogenized fibrillar surface); called by
# validation/figures_section4.sh as
#   gnuplot -e "term='pngcairo'; out='validation/out/sec4'; fig='validation/fig'; ..." validation/section4.gp
# Inputs (written by figures_section4.sh, units of the scenes: mm, s, N):
#   out/NAME.dat          t delta a Q          (history; two zero rows at t = -1, 0- before a step)
#   out/creep_eq.dat      t delta a delta_eq32 a_eq33      (sampled rows, t <= t_m)
#   out/step_eq.dat       t Q Q_eq35;  out/ramp_eq.dat  t Q Q_eq27
#   out/pressure.dat      t r p (one block per time);  out/pressure_eq.dat  t r p p_eq40
#   out/pressure_edge.dat t a(t) p(a) p(0)
#   out/table_eq.dat      t delta a delta_eq28 a_eq29
#   out/slp_marks.dat     t a delta at t_inc, at the pull-off and at t_end
# Scalars passed with -e: ptl, ptu (pressure times), a0, ainf, d0, dinf, tmax, amax, t1, tend,
# tendslp, tendramp, tendstep, tendtab, cb, cbt.

if (!exists("term")) term = 'pngcairo'
if (!exists("out")) out = 'validation/out/sec4'
if (!exists("fig")) fig = 'validation/fig'

if (term eq 'pngcairo') {
  set terminal pngcairo size 960,680 enhanced font 'Sans,13' linewidth 1.5
  DEL = 'δ'; PI = 'π'; INF = '∞'; RHO = 'ρ'; TAU = 'τ'; MU = 'µ'; PSI = 'Ψ'; PHI = 'Φ'; CB = 'c̄_0'; LE = '≤'
} else {
  set terminal png size 960,680 enhanced font 'Sans,12' linewidth 1.5
  DEL = 'delta'; PI = 'pi'; INF = 'inf'; RHO = 'rho'; TAU = 'tau'; MU = 'u'; PSI = 'Psi'; PHI = 'Phi'; CB = 'c0bar'; LE = '<='
}
# big(W, H): switch to a W x H canvas of the same terminal
big(w, h) = sprintf("set terminal %s size %d,%d enhanced font 'Sans,%d' linewidth 1.5", \
  term, w, h, term eq 'pngcairo' ? 13 : 12)

set linetype 1 lc rgb '#0072B2' lw 2
set linetype 2 lc rgb '#D55E00' lw 2
set linetype 3 lc rgb '#009E73' lw 2
set linetype 4 lc rgb '#CC79A7' lw 2
set linetype 5 lc rgb '#E69F00' lw 2
set linetype 6 lc rgb '#000000' lw 2
set linetype 7 lc rgb '#56B4E9' lw 2
set grid lc rgb '#dddddd' lw 1
set key box opaque samplen 2.5 spacing 1.2

dat(f) = out.'/'.f.'.dat'
f3(x) = sprintf('%.4g', x + 0)
a0 = a0 + 0; ainf = ainf + 0; d0 = d0 + 0; dinf = dinf + 0; tmax = tmax + 0; amax = amax + 0
t1 = t1 + 0; tend = tend + 0; tendslp = tendslp + 0; tendramp = tendramp + 0; tendstep = tendstep + 0
tendtab = tendtab + 0
Xt = 't  [s]'
Ya = 'a  [mm]'
Yd = DEL.'_0  ['.MU.'m]'
Yq = 'Q  [mN]'
SLS = RHO.' = 0.25, '.TAU.' = 2 s'

# ---------------- 1. step-force creep, eqs. 32-33 ----------------
eval big(960, 940)
set output fig.'/sec4_force_creep.png'
set multiplot layout 2,1 title 'Step-force creep, eqs. (31)-(33)  (fibrillar\_force\_creep)'."\n".\
  '{/*0.8 Q_0 = 10 mN, '.SLS.', R = 5 mm, E_{'.INF.'} = 1 MPa, '.CB.' = '.f3(cb).' mm;  retraction at V = 2 '.MU.'m/s after t_{hold} = 20 s}'."\n".\
  '{/*0.8 lines: setae;  open circles: eqs. (32), (33) with '.PHI.'(t) = 1 - (1-'.RHO.') e^{-'.RHO.'t/'.TAU.'}, every 0.5 s}'
set xrange [-1:tend + 0.6]
set xlabel Xt
set ylabel Ya
set yrange [0:0.36]
set key at graph 0.72, graph 0.05 right bottom
set arrow 1 from 20, graph 0 to 20, graph 1 nohead dt 3 lc rgb '#777777' lw 1
set label 1 sprintf('a(0+) = %.4f mm (eq. 33: ', a0).'(4R'.CB.'Q_0'.RHO.'/'.PI.'E_{'.INF.'})^{1/4})' at 0.4, a0 - 0.018 left front
set label 2 sprintf('a(%s) = %.4f mm (eq. 33)', INF, ainf) at 0.4, ainf + 0.014 left front
set label 3 't_{hold}' at 19.85, graph 0.5 right front textcolor rgb '#555555'
plot dat('fibrillar_force_creep') u 1:3 w l lt 1 t 'a(t), setae', \
     out.'/creep_eq.dat' u 1:5 w p pt 6 ps 1.3 lc 6 t 'eq. (33)', \
     ainf w l lt 6 lw 1 dt 2 t 'a('.INF.')', \
     '+' u (0):(a0) every ::0::0 w p pt 7 ps 1.8 lc 2 t 'a(0+)'
set ylabel Yd
set yrange [0:13]
set label 1 sprintf('%s_0(0+) = %.3f %sm', DEL, d0 * 1000, MU) at 0.4, d0 * 1000 - 0.65 left front
set label 2 sprintf('%s_0(%s) = %.3f %sm (eq. 32)', DEL, INF, dinf * 1000, MU) at 0.4, dinf * 1000 + 0.55 left front
plot dat('fibrillar_force_creep') u 1:($2*1000) w l lt 1 t DEL.'_0(t), setae', \
     out.'/creep_eq.dat' u 1:($4*1000) w p pt 6 ps 1.3 lc 6 t 'eq. (32)', \
     dinf * 1000 w l lt 6 lw 1 dt 2 t DEL.'_0('.INF.')', \
     '+' u (0):(d0*1000) every ::0::0 w p pt 7 ps 1.8 lc 2 t DEL.'_0(0+)'
unset multiplot
unset label
unset arrow

# ---------------- 2. Q(t) under displacement control, eqs. 35 and 27 ----------------
eval big(960, 680)
set output fig.'/sec4_force_displacement_control.png'
set title 'Contact force under displacement control ('.SLS.', R = 5 mm, '.CB.' = '.f3(cb).' mm)'."\n".\
  '{/*0.85 step: '.DEL.'_0 = 20 '.MU.'m H(t), retract at 2 '.MU.'m/s after 20 s;  ramp: 0 to 20 '.MU.'m in 4 s, hold to 20 s, unload 1.5 '.MU.'m/s}'
set xrange [-1:29]
set yrange [0:150]
set ylabel Yq
set key at graph 0.98, graph 0.75 right top
set arrow 1 from 20, graph 0 to 20, graph 1 nohead dt 3 lc rgb '#777777' lw 1
set label 3 't_m' at 20.15, graph 0.4 left front textcolor rgb '#555555'
plot dat('fibrillar_step') u 1:($4*1000) w l lt 1 t 'step (fibrillar\_step), setae', \
     out.'/step_eq.dat' u 1:($3*1000) w p pt 6 ps 1.3 lc 6 t 'eq. (35): '.PI.'RE_{'.INF.'}'.DEL.'_{00}^2'.PSI.'(t)/'.CB, \
     dat('fibrillar_ramp') u 1:($4*1000) w l lt 2 t 'ramp (fibrillar\_ramp), setae', \
     out.'/ramp_eq.dat' u 1:($3*1000) w p pt 8 ps 1.3 lc 6 t 'eq. (27), ramp and hold'
unset label
unset arrow
unset title

# ---------------- 3. pressure snapshots of the ramp, eqs. 30 and 40 ----------------
# block index of time T in the pressure file (loading times first, then unloading ones)
nl = words(ptl); nu = words(ptu)
set xlabel 'r  [mm]'
set ylabel 'p  [kPa]'
set xrange [0:0.5]
set yrange [-6:280]
set xzeroaxis lt -1 lw 1
set key right top
set output fig.'/sec4_pressure_loading.png'
set title 'Pressure p(r,t) on the ramp and hold (fibrillar\_ramp, '.DEL.'_0 = 5t '.MU.'m for t < 4 s, then 20 '.MU.'m)'."\n".\
  '{/*0.85 lines: setae;  open circles: eq. (30) (= eq. 40 for t < t_m);  filled: the edge r = a(t), where p = 0 (eq. 26)}'
plot for [i=1:nl] out.'/pressure.dat' index (i-1) u 2:($3*1000) w l lt i t 't = '.word(ptl,i).' s', \
     for [i=1:nl] out.'/pressure_eq.dat' index (i-1) u 2:($4*1000) w p pt 6 ps 1.2 lc i notitle, \
     for [i=1:nl] out.'/pressure_edge.dat' every ::(i-1)::(i-1) u 2:(0) w p pt 7 ps 1.8 lc i notitle
set output fig.'/sec4_pressure_unloading.png'
set yrange [-3:130]
set title 'Pressure p(r,t) during non-adhesive unloading (fibrillar\_ramp, t_m = 20 s, t_{end} = '.f3(tendramp).' s)'."\n".\
  '{/*0.85 lines: setae;  open circles: eq. (40);  filled: the receding edge r = a(t), where p = 0}'
plot for [i=1:nu] out.'/pressure.dat' index (nl+i-1) u 2:($3*1000) w l lt i t 't = '.word(ptu,i).' s', \
     for [i=1:nu] out.'/pressure_eq.dat' index (nl+i-1) u 2:($4*1000) w p pt 6 ps 1.2 lc i notitle, \
     for [i=1:nu] out.'/pressure_edge.dat' every ::(nl+i-1)::(nl+i-1) u 2:(0) w p pt 7 ps 1.8 lc i notitle
unset title
unset xzeroaxis

# ---------------- 4. Fig. 9: contact radius under a force step, then retraction ----------------
set output fig.'/sec4_fig9_radius.png'
set title 'Fig. 9: stepwise non-monotonic contact radius with a single maximum (fibrillar\_force\_creep)'."\n".\
  '{/*0.8 force step Q_0 = 10 mN at t = 0, creep hold to t_m = 20 s, retraction at V = 2 '.MU.'m/s;  dashed: the same with SLP adhesion}'
set xrange [-1:27]
set yrange [0:0.37]
set xlabel Xt
set ylabel Ya
set key at graph 0.68, graph 0.1 right bottom
set arrow 2 from -1, a0 to 27, a0 nohead dt 3 lc rgb '#777777' lw 1
set label 1 sprintf('a(0+) = %.4f mm', a0) at 0.5, a0 - 0.016 left front
set label 2 sprintf('max: a_m = %.4f mm at t_m = %g s', amax, tmax) at tmax - 0.5, amax + 0.018 right front
set label 3 sprintf('t_{end} = %.3f s', tend) at tend - 0.3, 0.018 right front
set label 4 sprintf("a = a(0+) again\nat t = %.3f s", t1) at t1 - 0.4, a0 - 0.022 right front
set label 5 sprintf('SLP: t_{end} = %.3f s', tendslp) at tendslp - 0.3, 0.05 right front textcolor lt 2
plot dat('fibrillar_force_creep') u 1:3 w l lt 1 lw 2.5 t 'no adhesion (fibrillar\_force\_creep)', \
     dat('fibrillar_force_slp') u 1:3 w l lt 2 dt 2 t 'SLP, dl_{max} = 2 '.MU.'m (fibrillar\_force\_slp)', \
     '+' u (0):(a0) every ::0::0 w p pt 7 ps 1.8 lc 6 t 'a(0+)', \
     '+' u (tmax):(amax) every ::0::0 w p pt 9 ps 2 lc 6 t 'single maximum', \
     '+' u (tend):(0) every ::0::0 w p pt 5 ps 1.6 lc 6 t 't_{end}', \
     '+' u (t1):(a0) every ::0::0 w p pt 4 ps 1.6 lc 6 notitle, \
     out.'/slp_marks.dat' every ::0::0 u 1:2 w p pt 4 ps 1.6 lc 2 t 'SLP: t_{inc}', \
     out.'/slp_marks.dat' every ::1::1 u 1:2 w p pt 7 ps 1.4 lc 2 t 'SLP: pull-off', \
     out.'/slp_marks.dat' every ::2::2 u 1:2 w p pt 5 ps 1.4 lc 2 notitle
unset label
unset arrow
unset title

# ---------------- 5. force table: Q, delta0, a ----------------
eval big(960, 1100)
set output fig.'/sec4_force_table.png'
set multiplot layout 3,1 title 'Force table on the fibrillar surface (fibrillar\_force\_table: '.CB.' = '.f3(cbt).\
  ' mm, '.SLS.', R = 5 mm)'."\n".\
  '{/*0.85 Q: 0 to 10 mN in 5 s, hold to 20 s, force unloading to 0 at 30 s;  open circles: eqs. (28)-(29) for t '.LE.' t_m}'
set xrange [-0.5:31]
set xlabel Xt
set key right top
set arrow 1 from 20, graph 0 to 20, graph 1 nohead dt 3 lc rgb '#777777' lw 1
set ylabel Yq
set yrange [0:11]
set key at graph 0.5, graph 0.3 center center
unset xlabel
plot dat('fibrillar_force_table') u 1:($4*1000) w l lt 3 t 'Q(t), setae (the prescribed table)'
set ylabel Yd
set yrange [0:20]
set key at graph 0.95, graph 0.3 right center
plot dat('fibrillar_force_table') u 1:($2*1000) w l lt 1 t DEL.'_0(t), setae', \
     out.'/table_eq.dat' u 1:($4*1000) w p pt 6 ps 1.2 lc 6 t 'eq. (28)'
set ylabel Ya
set xlabel Xt
set yrange [0:0.47]
set key at 24, graph 0.45 right center
set label 1 sprintf('contact lost at t = %.4f s (Q = 0)', tendtab) at tendtab - 0.3, 0.05 right front
plot dat('fibrillar_force_table') u 1:3 w l lt 2 t 'a(t), setae', \
     out.'/table_eq.dat' u 1:5 w p pt 6 ps 1.2 lc 6 t 'eq. (29): a = (2R'.DEL.'_0)^{1/2} with eq. (28)'
unset multiplot
unset label
unset arrow
