set terminal pngcairo size 800,600 font "DejaVu Sans,12"
set output "pdf_vx.png"
set key outside right top
set grid
set logscale y
set xlabel "Vx (mm/s)"
set ylabel "PDF (s/mm)"
set title "DEM, W = 25.4 mm, region A, L = 30 mm (no obstacle: the same region)"
plot "pdf_vx.dat" index 0 using 1:2 with linespoints pt 7 lc rgb "black" title "none (2 runs)", \
  "pdf_vx.dat" index 1 using 1:2 with linespoints pt 6 lc rgb "#0072b2" title "circle (2 runs)", \
  "pdf_vx.dat" index 2 using 1:2 with linespoints pt 5 lc rgb "#d55e00" title "bar (2 runs)", \
  "pdf_vx.dat" index 3 using 1:2 with linespoints pt 11 lc rgb "#cc79a7" title "inverted triangle (2 runs)"
