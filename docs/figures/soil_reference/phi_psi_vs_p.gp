# Friction and dilation angles (burrow; render with: gnuplot phi_psi_vs_p.gp)
set datafile separator ','
set key autotitle columnhead
set grid
set key left top
set title "Friction and dilation angles"
set xlabel "p [kPa]"
set ylabel "angle [deg]"
set logscale x
set key outside right

set terminal pngcairo noenhanced size 900,600 font 'sans,11'
set output "phi_psi_vs_p.png"
plot "specimens.csv" using 1:2  with points lw 2 title "phi_p", \
     "specimens.csv" using 1:3  with points lw 2 title "phi_cv (Rowe)", \
     "specimens.csv" using 1:4  with points lw 2 title "psi_max", \
     "laws.csv" using 1:2  with lines lw 2 title "phi_p: mean (constant model)", \
     "laws.csv" using 1:3  with lines lw 2 title "phi_cv: mean (Rowe)", \
     "laws.csv" using 1:4  with lines lw 2 title "psi: mean"
set terminal svg noenhanced size 900,600 dynamic font 'sans,11'
set output "phi_psi_vs_p.svg"
replot
unset output
