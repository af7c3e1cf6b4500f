# gnuplot -e "sum='validation/discrete_avalanche.csv'; sizes='validation/discrete_avalanche_sizes.csv'; out='validation/fig/discrete_avalanche.png'" validation/bench/discrete_avalanche.gp
# (validation/bench/discrete_avalanche.c writes both CSVs; one curve per strength statistics and N)
set terminal pngcairo size 1200,500 font ",11"
set output out
set datafile separator ","
set multiplot layout 1,2
set title "Avalanche sizes: flat plate on an N-pillar square sample, half-space backing, law pc"
set xlabel "size (pillars lost at one instant)"
set ylabel "events"
set logscale xy
set grid
set key top right
set xrange [0.7:2e4]
set yrange [0.7:100]
set yrange [0.7:*]
plot for [n in "100 1024 10000"] sizes using (strcol(1) eq "uniform" && strcol(2) eq n ? $3 : 1/0):4 \
       every ::1 with points pt 7 ps 1.3 title "uniform, N = ".n, \
     for [w in "weibull_m2 weibull_m5 weibull_m20"] sizes using (strcol(1) eq w && strcol(2) eq "10000" ? $3 : 1/0):4 \
       every ::1 with points pt 6 ps 0.8 title "Weibull m = ".substr(w,10,11).", N = 10000"
set title "Pull-off force per pillar against N"
set xlabel "N"
set ylabel "-Q_{pull-off} / (N P_c)"
set logscale xy
set xrange [50:2e4]
set yrange [0.1:1.2]
set key bottom left
plot sum using (strcol(1) eq "uniform" ? $2 : 1/0):(-$5) every ::1 with linespoints pt 7 lw 2 title "uniform strengths", \
     for [w in "weibull_m2 weibull_m5 weibull_m20"] sum using (strcol(1) eq w ? $2 : 1/0):(-$5) every ::1 with linespoints lw 2 title "Weibull m = ".substr(w,10,11), \
     1 with lines dt 2 title "independent pillars (equal load sharing): 1", \
     0.8033 * (x / 100) ** (-0.25) with lines dt 3 title "N^{-1/4} (flat-punch crack, through N = 100)"
unset multiplot
