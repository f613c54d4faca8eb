set terminal pngcairo size 800,600 font "DejaVu Sans,12"
set output "phi_vs_L.png"
set key outside right top
set grid
set xlabel "L (mm)"
set ylabel "packing fraction {/Symbol f} in region A"
set title "DEM, W = 25.4 mm, mean over seeds, error bars: standard error"
plot "series.dat" index 0 using 1:2:3 with yerrorlines pt 6 lc rgb "#0072b2" title "circle", \
  "series.dat" index 1 using 1:2:3 with yerrorlines pt 5 lc rgb "#d55e00" title "bar", \
  "series.dat" index 2 using 1:2:3 with yerrorlines pt 11 lc rgb "#cc79a7" title "inverted triangle", \
  0.755165467653186 with lines dt 2 lc rgb "black" title "no obstacle"
