# Run time against error, DEM and ROM (reference: data/dem/wp/ps0.64) (burrow; render with: gnuplot engines_work_precision.gp)
set datafile separator ','
set key autotitle columnhead
set grid
set key left top
set title "Run time against error, DEM and ROM (reference: data/dem/wp/ps0.64)"
set xlabel "run time [s]"
set ylabel "largest relative error of the quantity set"
set logscale x
set logscale y
set key right top
set terminal pngcairo noenhanced size 900,600 font 'sans,11'
set output "engines_work_precision.png"
plot "engines_work_precision.csv" using 5:(strcol(2) eq "dem" ? ($14 == 1 && $13 > 0 ? $13 : 1/0) : 1/0)  with points pt 7 ps 1.5 lw 2 title "DEM", \
     "engines_work_precision.csv" using 5:(strcol(2) eq "rom" ? ($14 == 1 && $13 > 0 ? $13 : 1/0) : 1/0)  with points pt 5 ps 1.5 lw 2 title "ROM", \
     "engines_pareto.csv" using 2:3  with linespoints pt 6 ps 2.5 dt 2 lw 2 title "Pareto front", \
     "engines_work_precision.csv" using 5:(strcol(2) eq "dem" ? ($14 == 1 && $13 > 0 ? $13 : 1/0) : 1/0):1  with labels offset char 1,0.6 left font ',9' notitle
set terminal svg noenhanced size 900,600 dynamic font 'sans,11'
set output "engines_work_precision.svg"
replot
unset output
