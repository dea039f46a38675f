# Oedometers: K0 = sigma_h / sigma_v (burrow; render with: gnuplot oedometer_K0.gp)
set datafile separator ','
set key autotitle columnhead
set grid
set key left top
set title "Oedometers: K0 = sigma_h / sigma_v"
set xlabel "sigma_v [Pa]"
set ylabel "K0"
set logscale x
set key top right

set terminal pngcairo noenhanced size 900,600 font 'sans,11'
set output "oedometer_K0.png"
plot "oed_s1.csv" using 8:(($6+$7)/2/$8)  with lines lw 2 title "s1"
set terminal svg noenhanced size 900,600 dynamic font 'sans,11'
set output "oedometer_K0.svg"
replot
unset output
