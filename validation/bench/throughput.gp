# throughput.gp: chart of validation/throughput.csv (setae_throughput): left, the cost of one
# standard-solid Schapery scene (rtol 1e-6, summary only) per engine and thread count, with the
# targets of issue 12 (50 us and the 20 us moonshot); right, the largest relative error of the
# summary values against IDA at rtol 1e-12, with the 1e-8 target.
# Usage: gnuplot -e "csv='validation/throughput.csv'; out='validation/fig/throughput.png'" \
#          validation/bench/throughput.gp
if (!exists("csv")) csv = 'validation/throughput.csv'
if (!exists("out")) out = 'validation/fig/throughput.png'

set terminal pngcairo size 1100,480 noenhanced font 'Sans,11' linewidth 1.5
set output out
set datafile separator ','
set multiplot layout 1,2

# rows: 1 direct 1 thread, 2 direct 2 threads, 3 ida 1 thread, 4 ida 2 threads (ranks 1 only)
set title 'CPU time per scene (rtol 1e-6, summary only)'
set ylabel 'us per scene (thread CPU)'
set style fill solid 0.7 border -1
set boxwidth 0.35
set logscale y
set yrange [5:2000]
set grid ytics
set key top left
set xtics ('direct' 0, 'IDA' 1)
set xrange [-0.6:1.6]
plot csv every ::1 using ($3 == 1 && $2 == 1 ? (strcol(1) eq 'direct' ? 0 : 1) - 0.2 : 1/0):8 \
       with boxes lc rgb '#4477aa' title '1 thread' , \
     csv every ::1 using ($3 == 1 && $2 == 2 ? (strcol(1) eq 'direct' ? 0 : 1) + 0.2 : 1/0):8 \
       with boxes lc rgb '#ee8866' title '2 threads', \
     50 with lines dt 2 lc rgb 'black' title 'target 50 us', \
     20 with lines dt 3 lc rgb 'gray40' title 'moonshot 20 us'

set title 'error against IDA at rtol 1e-12 (max over scenes)'
set ylabel 'relative error'
set yrange [1e-16:1e-3]
set format y '1e%L'
set xtics ('t_inc' 0, 'Q_pulloff' 1, 't_pulloff' 2, 't_end' 3)
set xrange [-0.6:3.6]
set boxwidth 0.35
floor_(x) = x > 1e-16 ? x : 1e-16 # an error of 0 is drawn at the floor
plot for [q=0:3] csv every ::1 using ($3 == 1 && $2 == 1 && strcol(1) eq 'direct' ? q - 0.2 : 1/0):(floor_(column(12 + q))) \
       with boxes lc rgb '#4477aa' title (q == 0 ? 'direct, rtol 1e-6' : ''), \
     for [q=0:3] csv every ::1 using ($3 == 1 && $2 == 1 && strcol(1) eq 'ida' ? q + 0.2 : 1/0):(floor_(column(12 + q))) \
       with boxes lc rgb '#ee8866' title (q == 0 ? 'IDA, rtol 1e-6' : ''), \
     1e-8 with lines dt 2 lc rgb 'black' title 'target 1e-8'
unset multiplot
