# gnuplot -e "hist='validation/discrete_hertz.csv'; conv='validation/discrete_hertz_conv.csv'; out='validation/fig/discrete_hertz.png'" validation/bench/discrete_hertz.gp
set terminal pngcairo size 1200,500 font ",11"
set output out
set datafile separator ","
set multiplot layout 1,2
set title "Force step Q_0 = 45, rho = 0.1: contact growth by creep"
set xlabel "t / tau"
set ylabel "a(t) / a(0+)"
set key bottom right
set grid
plot hist using 1:8 every ::1 with points pt 7 ps 0.6 title "half-space backing, from delta_0", \
     hist using 1:2 every ::1 with steps title "half-space, sqrt(n A_e/pi)", \
     hist using 1:4 every ::1 with lines lw 2 dt 2 title "Hertz (Lee-Radok): (Phi/rho)^{1/3}", \
     hist using 1:9 every ::1 with points pt 5 ps 0.6 title "no backing, from delta_0", \
     hist using 1:3 every ::1 with steps title "no backing, sqrt(n A_e/pi)", \
     hist using 1:5 every ::1 with lines lw 2 dt 3 title "rigid base (eq. 33): (Phi/rho)^{1/4}"
set title "a(inf)/a(0+) against the lattice: rho^{-1/3} = 2.154 and rho^{-1/4} = 1.778"
set xlabel "a(0+) / spacing"
set ylabel "relative error of a(inf)/a(0+)"
set logscale xy
set key top right
plot conv using (strcol(1) eq "halfspace" ? $3 : 1/0):10 with linespoints pt 7 title "half-space, from delta_0", \
     conv using (strcol(1) eq "none" ? $3 : 1/0):10 with linespoints pt 5 title "no backing, from delta_0", \
     conv using (strcol(1) eq "halfspace" ? $3 : 1/0):9 with points pt 6 title "half-space, from the count", \
     conv using (strcol(1) eq "none" ? $3 : 1/0):9 with points pt 4 title "no backing, from the count"
unset multiplot
