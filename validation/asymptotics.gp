# Renders the Section 5 figures (asymptotic formulas against converged numerics); called by
# validation/asymptotics.sh as
#   gnuplot -e "term='pngcairo'; out='validation/out/asym'; fig='validation/fig'" validation/asymptotics.gp
# Inputs: the CSVs written by setae_asymptotics (see the header of validation/asymptotics.c).

if (!exists("term")) term = 'pngcairo'
if (!exists("out")) out = 'validation/out/asym'
if (!exists("fig")) fig = 'validation/fig'

if (term eq 'pngcairo') {
  set terminal pngcairo size 1280,560 enhanced font 'Sans,13' linewidth 1.5
  E = 'ε'; TAU = 'τ'; DEL = 'δ'; PI = 'π'; INF = '∞'; RHO = 'ρ'; GAM = 'γ'; ETA = 'η'
} else {
  set terminal png size 1280,560 enhanced font 'Sans,12' linewidth 1.5
  E = 'eps'; TAU = 'tau'; DEL = 'delta'; PI = 'pi'; INF = 'inf'; RHO = 'rho'; GAM = 'gamma'; ETA = 'eta'
}
set datafile separator comma
set datafile columnheaders

set linetype 1 lc rgb '#0072B2' lw 2 pt 7 ps 1.1
set linetype 2 lc rgb '#D55E00' lw 2 pt 5 ps 1.1
set linetype 3 lc rgb '#009E73' lw 2 pt 9 ps 1.3
set linetype 4 lc rgb '#CC79A7' lw 2 pt 11 ps 1.3
set linetype 5 lc rgb '#E69F00' lw 2
set linetype 6 lc rgb '#000000' lw 1.5
set grid lc rgb '#dddddd' lw 1
set key box opaque samplen 2.5 spacing 1.15 font ',11'

sw = out.'/sweep.csv'
Pv = '0.1 1 10'
C(n) = column(n)
# rows of the eps1 sweep at t_m = 30 tau_R for (rho, P)
sel(r, p, x) = (C("rho") == r && C("pbar_over_delta00") == p && C("t_m_over_tau") == 30 ? x : NaN)
selt(r, p, tm, x) = (C("rho") == r && C("pbar_over_delta00") == p && C("t_m_over_tau") == tm ? x : NaN)
# numerical uncertainty of a formula error: max(self-convergence, error of the converged t_inc - t_m
# against the exact eq. 61)
unc(sc) = (C(sc) > C("err_eq61") ? C(sc) : C("err_eq61"))
pos(x) = (x > 0 ? x : NaN)

Xe = E.'_1 = '.DEL.'_{00}/(V'.TAU.'_R)   (fast unloading: '.E.'_1 → 0)'
set logscale xy
set format x '10^{%L}'
set format y '10^{%L}'
set xrange [5e-5:2]
set xlabel Xe
PB = 'p̄_c/'.DEL.'_{00}'
if (term ne 'pngcairo') PB = 'pbar_c/delta00'
guide = 'slope 1'

# ---- generic: one formula error against eps1, two panels (rho = 0.1, 0.5) ----
# errcol: error column; sccol: self-convergence column; ttl: title; yl: ylabel
# extra2: second error column drawn dashed ('' for none); lab1/lab2: their legend tags
array RH[2] = [0.1, 0.5]

# error figures: taller, the legend below the panels
if (term eq 'pngcairo') { set terminal pngcairo size 1280,760 enhanced font 'Sans,13' linewidth 1.5 } \
else { set terminal png size 1280,760 enhanced font 'Sans,12' linewidth 1.5 }
set key outside below center horizontal maxrows 3 box opaque width 1 samplen 5

# ===================== eq. 61 =====================
set output fig.'/asym_eq61.png'
set multiplot layout 1,2 title 'Eq. (61) by quadrature against the converged IDA run (rtol 10^{-11}), t_m = 30'.TAU.'_R' font ',14'
set ylabel 'relative error of t_{inc} - t_m'
# event times on the unloading clock (exact): the errors are at rounding level; an error of
# exactly 0 is drawn at the bottom of the frame
fl(x, lo) = (x > lo ? x : 1.2 * lo)
set yrange [1e-17:1e-10]
set title 'relative: |D_{61} - D_{IDA}|/D_{IDA},   D = t_{inc} - t_m'
uround = 2.220446e-16
plot for [r=1:2] for [j=1:3] sw using (selt(RH[r], word(Pv,j)+0, 30, C("eps1"))):(fl(C("err_eq61"), 1e-17)) \
       w lp lt j dt r title (RHO.' = '.sprintf('%g', RH[r]).(r == 1 ? ' (solid)' : ' (dashed)').', '.PB.' = '.word(Pv,j)), \
     uround w l lc rgb 'black' dt 3 title 'unit roundoff u (errors of exactly 0 at the bottom)'
set title 'absolute: |D_{61} - D_{IDA}|  [s]'
set ylabel 'absolute error of t_{inc} - t_m  [s]'
set yrange [1e-22:1e-11]
plot for [r=1:2] for [j=1:3] sw using (selt(RH[r], word(Pv,j)+0, 30, C("eps1"))):(fl(C("abs_tinc_err_vs_eq61_s"), 1e-22)) \
       w lp lt j dt r notitle, \
     uround * 16 w l lc rgb 'black' dt 2 title 'ulp(t_m) = 3.6·10^{-15} s (absolute time)'
unset multiplot

# ===================== panels for the other formulas =====================
# draws: main error (solid), optional second error (dashed), uncertainty (small open, thin dotted)
set yrange [*:*]
do for [fm in 'eq69 eq79 eq90 eq85 eq87 eq89'] {
  if (fm eq 'eq69') { e1 = 'err_eq69_eps1'; s1 = 'sc_eq69_eps1'; e2 = 'err_eq69_eps66'
    l1 = E.' = '.E.'_1 (eq. 10)'; l2 = E.' = '.ETA.DEL.'_{00}/V (eq. 66)'
    T = 'Eq. (69): t_{inc} - t_m = '.E.TAU.'_R √'.RHO.' p̄_c/'.DEL.'_{00}, read with '.E.' = '.E.'_1 (solid) or '.E.' = '.ETA.DEL.'_{00}/V (dashed)'
    YL = 'relative error of t_{inc} - t_m'; YR = '[1e-13:3]' }
  if (fm eq 'eq79') { e1 = 'e79_maxnorm'; s1 = 'sc_eq79'; e2 = ''
    T = 'Eq. (79): a^2 = a_m^2 [1 - V(t - t_{inc})/('.RHO.DEL.'_{00})] with t_{inc} from eq. (69); max over the unloading history'
    YL = 'max_t |a^2 - a^2_{79}| / a_m^2'; YR = '[1e-13:3]' }
  if (fm eq 'eq90') { e1 = 'err_eq90'; s1 = 'sc_eq90'; e2 = 'e90_maxnorm'
    l1 = GAM.' = 1/'.RHO.' vs fitted slope'; l2 = 'max_t |a^2 - a^2_{90}|/a_m^2'
    T = 'Eq. (90), Schapery: (a_m^2 - a^2)/a_m^2 = '.GAM.'V(t - t_{inc})/'.DEL.'_{00}, '.GAM.' = 1/'.RHO.', numeric t_{inc}'
    YL = 'relative error'; YR = '[1e-13:10]' }
  if (fm eq 'eq85') { e1 = 'err_eq85_Qinc'; s1 = 'sc_eq85_Qinc'; e2 = 'err_eq85_Qoff'
    l1 = 'vs Q(t_{inc})'; l2 = 'vs Q_{off} (pull-off)'
    T = 'Eqs. (85)-(86): Q(t_{inc}) = '.PI.'k_'.INF.'R'.DEL.'_{00}^2 - '.PI.'a_m^2 p_c/√'.RHO.', against Q(t_{inc}) (solid) and the pull-off force (dashed)'
    YL = 'relative error of Q'; YR = '[1e-13:100]' }
  if (fm eq 'eq87') { e1 = 'err_eq87'; s1 = 'sc_eq87'; e2 = ''
    T = 'Eq. (87): '.DEL.'_0(t_{inc}) = '.DEL.'_{00} - √'.RHO.' p̄_c'
    YL = 'relative error of '.DEL.'_0(t_{inc})'; YR = '[1e-13:3]' }
  if (fm eq 'eq89') { e1 = 'err_eq89'; s1 = 'sc_eq89'; e2 = 'err_eq89_69'
    l1 = 't_{end} - t_{inc} (eq. 89)'; l2 = 't_{end} - t_m (eqs. 89 + 69)'
    T = 'Eq. (89): t_{end} = t_{inc} + '.RHO.DEL.'_{00}/V'
    YL = 'relative error'; YR = '[1e-13:3]' }
  set output fig.'/asym_'.fm.'.png'
  set multiplot layout 1,2 title T font ',14'
  set ylabel YL
  eval('set yrange '.YR)
  do for [r=1:2] {
    set title RHO.' = '.sprintf('%g', RH[r]).',  t_m = 30'.TAU.'_R'
    if (e2 eq '') {
      plot for [j=1:3] sw using (sel(RH[r], word(Pv,j)+0, C("eps1"))):(pos(C(e1))) w lp lt j \
             title (PB.' = '.word(Pv,j)), \
           for [j=1:3] sw using (sel(RH[r], word(Pv,j)+0, C("eps1"))):(pos(unc(s1))) w lp lt j lw 0.8 dt 3 pt 6 ps 0.8 \
             title (j == 1 ? 'numerical uncertainty' : ''), \
           (x < 1e-1 ? 0.3 * x : NaN) w l lt 6 dt 2 title (guide)
    } else {
      plot for [j=1:3] sw using (sel(RH[r], word(Pv,j)+0, C("eps1"))):(pos(C(e1))) w lp lt j \
             title (PB.' = '.word(Pv,j).': '.l1), \
           for [j=1:3] sw using (sel(RH[r], word(Pv,j)+0, C("eps1"))):(pos(C(e2))) w lp lt j dt 2 pt 4 \
             title (PB.' = '.word(Pv,j).': '.l2), \
           for [j=1:3] sw using (sel(RH[r], word(Pv,j)+0, C("eps1"))):(pos(unc(s1))) w lp lt j lw 0.8 dt 3 pt 6 ps 0.8 \
             title (j == 1 ? 'numerical uncertainty' : ''), \
           (x < 1e-1 ? 0.3 * x : NaN) w l lt 6 dt 2 title (guide)
    }
  }
  unset multiplot
}

# ===================== long dwell: t_m = 10 tau_R against 30 tau_R =====================
set output fig.'/asym_dwell.png'
set multiplot layout 1,2 title 'Dwell: '.RHO.' = 0.1, '.PB.' = 1, t_m = 30'.TAU.'_R (solid) against t_m = 10'.TAU.'_R (dashed)' font ',14'
floor10 = 9 * exp(-10)
set ylabel 'relative error'
set yrange [1e-7:3]
set key inside bottom right
set title 'eqs. (79), (85), (89)'
plot for [tm in '30 10'] sw using (selt(0.1, 1, tm+0, C("eps1"))):(pos(C("e79_maxnorm"))) w lp lt 1 dt 1+(tm eq '10') \
       title ('eq. (79), t_m = '.tm.TAU.'_R'), \
     for [tm in '30 10'] sw using (selt(0.1, 1, tm+0, C("eps1"))):(pos(C("err_eq85_Qinc"))) w lp lt 2 dt 1+(tm eq '10') \
       title ('eq. (85), t_m = '.tm.TAU.'_R'), \
     for [tm in '30 10'] sw using (selt(0.1, 1, tm+0, C("eps1"))):(pos(C("err_eq89"))) w lp lt 3 dt 1+(tm eq '10') \
       title ('eq. (89), t_m = '.tm.TAU.'_R'), \
     floor10 w l lt 6 dt 3 title ('(1-'.RHO.')/'.RHO.' e^{-10} = Ψ(10'.TAU.'_R) - 1')
set title 'eq. (86): Q(t_m) = '.PI.'k_'.INF.'R'.DEL.'_{00}^2; eq. (69) (same for both t_m)'
set yrange [1e-14:3]
set key inside top left vertical maxrows 6
plot for [tm in '30 10'] sw using (selt(0.1, 1, tm+0, C("eps1"))):(pos(C("err_eq86"))) w lp lt 4 dt 1+(tm eq '10') \
       title ('eq. (86), t_m = '.tm.TAU.'_R'), \
     for [tm in '30 10'] sw using (selt(0.1, 1, tm+0, C("eps1"))):(pos(C("err_eq69_eps1"))) w lp lt 1 dt 1+(tm eq '10') \
       title ('eq. (69), t_m = '.tm.TAU.'_R'), \
     floor10 w l lt 6 dt 3 title ('(1-'.RHO.')/'.RHO.' e^{-10}'), 9 * exp(-30) w l lt 6 dt 4 title ('(1-'.RHO.')/'.RHO.' e^{-30}')
unset multiplot

# ===================== strong adhesion: pull-off against pbar_c/delta00 =====================
st = out.'/strong.csv'
Qs = pi * 0.02 * 3 * 0.05**2
sels(r, e, x) = (C("rho") == r && C("eps1") == e ? x : NaN)
set output fig.'/asym_strong.png'
set multiplot layout 1,2 title 'Pull-off under fast unloading (t_m = 30'.TAU.'_R): kink (eq. 85) above '.PB.' = √'.RHO.' (dotted), smooth minimum below' font ',14'
set xrange [0.02:150]
set xlabel PB.'   (strong adhesion: large)'
set ylabel '-Q_{off} / ('.PI.'k_'.INF.'R'.DEL.'_{00}^2)'
set yrange [1e-3:2000]
set key outside below center horizontal maxrows 3 samplen 4
set title 'IDA, '.E.'_1 = 10^{-3}: filled = kink at t_{inc}, open = smooth minimum'
set arrow 1 from sqrt(0.1), graph 0 to sqrt(0.1), graph 1 nohead lt 1 dt 3
set arrow 2 from sqrt(0.5), graph 0 to sqrt(0.5), graph 1 nohead lt 2 dt 3
plot for [r=1:2] st using (sels(RH[r], 1e-3, C("pulloff_at_kink") == 1 ? C("pbar_over_delta00") : NaN)):(-C("Q_off_num")/Qs) \
       w p lt r pt 7 ps 1.4 title (RHO.' = '.sprintf('%g', RH[r]).', kink'), \
     for [r=1:2] st using (sels(RH[r], 1e-3, C("pulloff_at_kink") == 0 ? C("pbar_over_delta00") : NaN)):(-C("Q_off_num")/Qs) \
       w p lt r pt 6 ps 1.4 title (RHO.' = '.sprintf('%g', RH[r]).', smooth'), \
     for [r=1:2] (x > sqrt(RH[r])/1.5 ? 2 * x / sqrt(RH[r]) - 1 : NaN) w l lt r dt 1 lw 1.5 \
       title (r == 1 ? 'eq. (85): 2p̄_c/(√'.RHO.DEL.'_{00}) - 1' : ''), \
     for [r=1:2] (x < 1.5 * sqrt(RH[r]) ? x**2 / RH[r] : NaN) w l lt r dt 2 lw 1.5 \
       title (r == 1 ? 'smooth minimum (derived): p̄_c^2/('.RHO.DEL.'_{00}^2)' : '')
set title 'relative error against the numeric Q_{off}'
set ylabel 'relative error of Q_{off}'
set yrange [1e-7:1e3]
set key outside below center horizontal maxrows 4 samplen 4
plot for [r=1:2] for [e in '0.01 0.001'] st using (sels(RH[r], e+0, C("pbar_over_delta00"))):(pos(C("err_eq85_Qoff"))) \
       w lp lt r dt 1+(e eq '0.01') title ('eq. (85), '.RHO.' = '.sprintf('%g', RH[r]).', '.E.'_1 = '.e), \
     for [r=1:2] for [e in '0.01 0.001'] st using (sels(RH[r], e+0, C("pbar_over_delta00"))):(pos(C("err_weak_Qoff"))) \
       w lp lt r+2 dt 1+(e eq '0.01') title ('smooth-min. formula, '.RHO.' = '.sprintf('%g', RH[r]).', '.E.'_1 = '.e)
unset arrow 1
unset arrow 2
unset multiplot

# ===================== SLP against Schapery (Section 5.4 / Section 6) =====================
set key inside vertical maxrows auto samplen 3 width 0
unset logscale
set format x '%g'
set format y '%g'
set terminal pngcairo size 1280,900 enhanced font 'Sans,13' linewidth 1.5
if (term ne 'pngcairo') set terminal png size 1280,900 enhanced font 'Sans,12' linewidth 1.5
set output fig.'/asym_slp_schapery.png'
set multiplot layout 2,2 title 'SLP (dl_{max} = p̄_c) against Schapery (p_c), '.RHO.' = 0.1, '.PB.' = 1, t_m = 30'.TAU.'_R' font ',14'
set xlabel 'V(t - t_m)/'.DEL.'_{00} = ('.DEL.'_{00} - '.DEL.'_0)/'.DEL.'_{00}'
do for [e in '100 0.1'] {
  cv = out.'/curves_eps1_'.e.'.csv'
  set title E.'_1 = '.e.(e eq '100' ? ' (slow)' : ' (fast)')
  set ylabel 'a/a_m'
  set xrange [0:2.1]
  set yrange [0:1.08]
  if (e eq '100') { set key inside left center } else { set key inside center center }
  # where the curves coincide: SLP wide and light underneath, Schapery dashed over it, eq. 6
  # dotted and black on top, so that each one named in the key stays visible
  if (e eq '100') {
    plot cv using "xi":"a_slp_over_am" w l lt 1 lw 5 title 'SLP (IDA)', \
         cv using "xi":"a_sch_over_am" w l lt 2 dt 2 lw 2 title 'Schapery (IDA)', \
         cv using "xi":"a_eq6_over_am" w l lc rgb 'black' dt 3 lw 1.5 title 'eq. (6), exact for SLP'
  } else {
    plot cv using "xi":"a_slp_over_am" w l lt 1 lw 5 title 'SLP (IDA)', \
         cv using "xi":"a_sch_over_am" w l lt 2 lw 4 title 'Schapery (IDA)', \
         cv using "xi":"a_eq6_over_am" w l lc rgb 'black' dt 3 lw 1.5 title 'eq. (6), exact for SLP', \
         cv using "xi":"a_eq79_over_am" w l lt 3 dt 2 lw 1.5 title 'eqs. (79) + (69), fast'
  }
}
do for [e in '100 0.1'] {
  cv = out.'/curves_eps1_'.e.'.csv'
  set title E.'_1 = '.e.(e eq '100' ? ' (slow)' : ' (fast)')
  set ylabel 'Q/('.PI.'k_'.INF.'R'.DEL.'_{00}^2)'
  set xrange [0:2.1]
  set yrange [*:*]
  if (e eq '100') { set key inside bottom right } else { set key inside center center }
  plot cv using "xi":"Q_slp_over_Qs" w l lt 1 lw 5 title 'SLP (IDA)', \
       cv using "xi":"Q_sch_over_Qs" w l lt 2 dt 2 lw 2 title 'Schapery (IDA)'
}
unset multiplot

# ===================== eq. 90: gamma for the two laws =====================
set terminal pngcairo size 1280,560 enhanced font 'Sans,13' linewidth 1.5
if (term ne 'pngcairo') set terminal png size 1280,560 enhanced font 'Sans,12' linewidth 1.5
set output fig.'/asym_gamma.png'
set multiplot layout 1,2 title 'Eq. (90): (a_m^2 - a^2)/a_m^2 against V(t - t_{inc})/'.DEL.'_{00} (numeric t_{inc}), '.RHO.' = 0.1, '.PB.' = 1' font ',14'
set logscale xy
set format x '10^{%L}'
set format y '10^{%L}'
set xrange [1e-4:2]
set yrange [1e-3:1.3]
set xlabel 'V(t - t_{inc})/'.DEL.'_{00}'
set ylabel '(a_m^2 - a^2)/a_m^2'
set key inside top left
do for [e in '100 0.1'] {
  cv = out.'/curves_eps1_'.e.'.csv'
  set title E.'_1 = '.e.(e eq '100' ? ' (slow)' : ' (fast)')
  plot cv using "x_slp":(C("debond_slp") < 0.9999 ? pos(C("debond_slp")) : NaN) w l lt 1 lw 6 title 'SLP (IDA)', \
       cv using "x_sch":(C("debond_sch") < 0.9999 ? pos(C("debond_sch")) : NaN) w l lt 2 lw 3 title 'Schapery (IDA)', \
       x w l lc rgb 'black' lw 1 dt 3 title (GAM.' = 1 (SLP)'), \
       10 * x w l lc rgb 'black' lw 1 dt 4 title (GAM.' = 1/'.RHO.' = 10 (Schapery, fast)')
}
unset multiplot
