# formulas_map.gp: the validity maps of eqs. 69, 85 and 89 (issue 13) from setae_formulas_map's
# CSVs: log10 of the relative error against the converged solver over (eps1, pbar_c/delta00), one
# panel per material (rows) and rho (columns); solid lines: the measured 1 % and 10 % contours;
# dashed: the criterion's (setae/formulas.h; for eq. 85 only above the threshold, below which it
# says "does not apply"); dotted for eq. 85: the threshold pbar_c = sqrt(rho) delta00.
# Usage: gnuplot -e "dir='validation'" validation/bench/formulas_map.gp
if (!exists("dir")) dir = 'validation'
set terminal pngcairo size 1500,1350 font ",10"
mats = "standard_solid pdms_8term broad_20term"
mtitle(i) = i == 1 ? "standard solid" : i == 2 ? "8-term PDMS-like" : "20-term broad"
rhos = "0.01 0.1 0.5"
forms = "69 85 89"
ecol(f) = f eq "69" ? 10 : f eq "85" ? 13 : 22
pcol(f) = f eq "69" ? 11 : f eq "85" ? 14 : 23
lg(x) = log10(x > 1e-12 ? x : 1e-12)
set xlabel "log10 eps1 = log10 delta00/(V tau_R)"
set ylabel "log10 pbar_c/delta00"
set cbrange [-6:0]
set cblabel "log10 relative error"
set palette defined (-6 "#08306b", -4 "#2171b5", -2 "#c6dbef", -1 "#fdae6b", 0 "#a50f15")
set autoscale xfix
set yrange [-2:2]
set contour base
set cntrparam levels discrete -2, -1
unset surface
set view map
do for [fi = 1:3] {
  f = word(forms, fi)
  set output sprintf("%s/fig/formulas_map_eq%s.png", dir, f)
  set multiplot layout 3,3 title sprintf("eq. %s: relative error against the converged solver (solid: 1 %% and 10 %% measured; dashed: the criterion)", f)
  do for [mi = 1:3] {
    do for [ri = 1:3] {
      file = sprintf("%s/formulas_map_%s_rho%s.csv", dir, word(mats, mi), word(rhos, ri))
      set datafile separator ","
      set table $CM
      splot file skip 1 using 1:2:(lg(column(ecol(f)))) with lines
      unset table
      set table $CP
      splot file skip 1 using 1:2:(lg(f eq "85" && column(4) < sqrt(column(5)) ? 1 : column(pcol(f)))) with lines
      unset table
      unset contour
      set table $IM
      plot file skip 1 using 1:2:(lg(column(ecol(f)))) with table
      unset table
      set contour base
      set datafile separator whitespace
      set title sprintf("%s, rho = %s", mtitle(mi), word(rhos, ri))
      thr = log10(sqrt(word(rhos, ri) + 0))
      if (f eq "85") {
        set arrow 1 from graph 0, first thr to graph 1, first thr nohead dt 3 lw 2 lc rgb "black" front
      } else {
        unset arrow 1
      }
      plot $IM using 1:2:3 with image notitle, \
           $CM using 1:2 with lines lw 2 lc rgb "black" notitle, \
           $CP using 1:2 with lines lw 2 dt 2 lc rgb "white" notitle
    }
  }
  unset multiplot
}
