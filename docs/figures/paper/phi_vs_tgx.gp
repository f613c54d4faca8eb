set terminal pngcairo size 800,600 font "DejaVu Sans,12"
set output "phi_vs_tgx.png"
set key outside right top
set grid
set xlabel "T_{gx} (mm^2/s^2)"
set ylabel "{/Symbol f}"
set title "DEM, W = 25.4 mm, one point per (shape, L)"
plot "series.dat" index 0 using 4:2:5:3 with xyerrorbars pt 6 lc rgb "#0072b2" title "circle", \
  "series.dat" index 1 using 4:2:5:3 with xyerrorbars pt 5 lc rgb "#d55e00" title "bar", \
  "series.dat" index 2 using 4:2:5:3 with xyerrorbars pt 11 lc rgb "#cc79a7" title "inverted triangle"
