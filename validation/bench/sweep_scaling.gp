# sweep_scaling.gp: scenes per second of 'setae sweep' on 1 and 2 threads and 1 and 2 MPI ranks
# (validation/bench/sweep_scaling.sh).
set terminal pngcairo size 800,500 noenhanced
set output out
set datafile separator ','
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.8 border -1
set boxwidth 0.9
set grid ytics
set key top left
set ylabel 'scenes per second (whole sweep, wall clock)'
set title 'setae sweep throughput: standard-solid Schapery scene, rtol 1e-6, summary only'
set yrange [0:*]
plot csv every ::1 using 5:xtic(sprintf('%s %d', strcol(1), $2)) title 'scenes/s' lc rgb '#1f77b4', \
     '' every ::1 using 0:5:(sprintf('%.0f', $5)) with labels offset 0,1 notitle
