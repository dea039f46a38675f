# Volumetric strain (dilation up), first packing at each pressure (burrow; render with: gnuplot triaxial_eps_v.gp)
set datafile separator ','
set key autotitle columnhead
set grid
set key left top
set title "Volumetric strain (dilation up), first packing at each pressure"
set xlabel "axial strain"
set ylabel "-eps_v"
set key outside right

set terminal pngcairo noenhanced size 900,600 font 'sans,11'
set output "triaxial_eps_v.png"
plot "tx_p15.8k_s1.csv" using 4:(-$5)  with lines lw 2 title "15.8 kPa", \
     "tx_p158k_s1.csv" using 4:(-$5)  with lines lw 2 title "158 kPa", \
     "tx_p500k_s1.csv" using 4:(-$5)  with lines lw 2 title "500 kPa", \
     "tx_p50k_s1.csv" using 4:(-$5)  with lines lw 2 title "50 kPa", \
     "tx_p5k_s1.csv" using 4:(-$5)  with lines lw 2 title "5 kPa"
set terminal svg noenhanced size 900,600 dynamic font 'sans,11'
set output "triaxial_eps_v.svg"
replot
unset output
