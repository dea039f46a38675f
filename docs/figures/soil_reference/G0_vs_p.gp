# Small-strain shear modulus (burrow; render with: gnuplot G0_vs_p.gp)
set datafile separator ','
set key autotitle columnhead
set grid
set key left top
set title "Small-strain shear modulus"
set xlabel "p [kPa]"
set ylabel "G0 [MPa]"
set logscale x
set logscale y
set key top left

set terminal pngcairo noenhanced size 900,600 font 'sans,11'
set output "G0_vs_p.png"
plot "specimens.csv" using 1:($5/1e6)  with points lw 2 title "tests", \
     "laws.csv" using 1:($5/1e6)  with lines lw 2 title "G_ref (p/p_ref)^n_G, n_G = 0.384"
set terminal svg noenhanced size 900,600 dynamic font 'sans,11'
set output "G0_vs_p.svg"
replot
unset output
