# toeplitz.gp: chart of validation/toeplitz.csv (setae_toeplitz_bench): time per product y = C x
# against N, FFT (FFTW_ESTIMATE and FFTW_MEASURE plans) and dense, log-log, with N log N and N^2
# reference lines and the plan times; DISCRETE.md's measurements as crosses.
# Usage: gnuplot -e "csv='validation/toeplitz.csv'; out='validation/fig/toeplitz.png'" \
#          validation/bench/toeplitz.gp
if (!exists("csv")) csv = 'validation/toeplitz.csv'
if (!exists("out")) out = 'validation/fig/toeplitz.png'

set terminal pngcairo size 960,680 noenhanced font 'Sans,11' linewidth 1.5
set output out
set datafile separator ','

# anchors of the reference lines: the FFT (ESTIMATE) product at the largest N, the dense product
# at the largest N where it ran
stats csv using 2 nooutput
Nmax = STATS_max
stats csv using ($2 == Nmax ? $7 : 1/0) nooutput
tmax = STATS_max
stats csv using (strlen(strcol(11)) > 0 ? $2 : 1/0) nooutput
Nd = STATS_max
stats csv using ($2 == Nd ? $11 : 1/0) nooutput
td = STATS_max
nlogn(N) = tmax * (N * log(N)) / (Nmax * log(Nmax))
n2(N) = td * (N / Nd)**2

set logscale xy
set format x '1e%L'
set format y '1e%L'
set xrange [50:8e6]
set yrange [1e-6:20]
set xlabel 'N (pillars: square lattice, circular patch)'
set ylabel 'CPU time [s], one thread'
set title 'lattice product y = C x, kernel 1/(pi d): zero-padded 2-D FFT (FFTW3) against dense'
set grid lc rgb '#dddddd'
set key bottom right box opaque samplen 4 spacing 1.1 font ',10'

plot csv using 2:7 every ::1 with linespoints lw 2 pt 7 ps 1.1 lc rgb '#0072B2' \
       title 'FFT product (FFTW_ESTIMATE plan)', \
     csv using 2:9 every ::1 with linespoints lw 2 pt 5 ps 0.9 lc rgb '#009E73' \
       title 'FFT product (FFTW_MEASURE plan)', \
     csv using 2:(strlen(strcol(11)) > 0 ? $11 : 1/0) every ::1 with linespoints lw 2 pt 9 ps 1.3 \
       lc rgb '#D55E00' title 'dense product (N <= 16384)', \
     nlogn(x) with lines dt 2 lw 1.5 lc rgb '#0072B2' title 'N log N (through the largest FFT point)', \
     (x >= 50 && x <= 3e4 ? n2(x) : 1/0) with lines dt 2 lw 1.5 lc rgb '#D55E00' \
       title 'N^2 (through the largest dense point)', \
     csv using 2:6 every ::1 with lines dt 3 lw 1.5 lc rgb '#0072B2' title 'FFT plan (ESTIMATE)', \
     csv using 2:8 every ::1 with lines dt 3 lw 1.5 lc rgb '#009E73' title 'FFT plan (MEASURE)', \
     csv using 2:(strlen(strcol(10)) > 0 ? $10 : 1/0) every ::1 with lines dt 3 lw 1.5 \
       lc rgb '#D55E00' title 'dense matrix build', \
     '-' using 1:2 with points pt 2 ps 2 lw 2 lc rgb '#0072B2' title 'DISCRETE.md: FFT product', \
     '-' using 1:2 with points pt 2 ps 2 lw 2 lc rgb '#D55E00' title 'DISCRETE.md: dense product'
1e4,4e-4
1e6,0.071
4e6,0.47
e
1e4,0.083
e
