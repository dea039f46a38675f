# Drained triaxial compression, first packing at each pressure (G x 1) (burrow; render with: gnuplot triaxial_q_p.gp)
set datafile separator ','
set key autotitle columnhead
set grid
set key left top
set title "Drained triaxial compression, first packing at each pressure (G x 1)"
set xlabel "axial strain"
set ylabel "q/p"
set key outside right

set terminal pngcairo noenhanced size 900,600 font 'sans,11'
set output "triaxial_q_p.png"
plot "tx_p15.8k_s1.csv" using 4:11  with lines lw 2 title "15.8 kPa", \
     "tx_p158k_s1.csv" using 4:11  with lines lw 2 title "158 kPa", \
     "tx_p500k_s1.csv" using 4:11  with lines lw 2 title "500 kPa", \
     "tx_p50k_s1.csv" using 4:11  with lines lw 2 title "50 kPa", \
     "tx_p5k_s1.csv" using 4:11  with lines lw 2 title "5 kPa"
set terminal svg noenhanced size 900,600 dynamic font 'sans,11'
set output "triaxial_q_p.svg"
replot
unset output
