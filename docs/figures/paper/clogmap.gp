# Regenerate with: gnuplot clogmap.gp (run in this folder)
set terminal pngcairo size 1340,520 enhanced font 'DejaVu Sans,11'
set output 'clogmap.png'
set multiplot layout 1,3 title 'Clogging diagram (a condition clogs if any repeat clogged)'
set xlabel 'exit width W (mm)'
set ylabel 'obstacle height L (mm)'
set grid
set xrange [15:43.099999999999994]
set yrange [-5:90]
set ytics add ('{/:Italic L} = ∞' 80)
set arrow 1 from graph 0, first 70 to graph 1, first 70 nohead lc rgb '#999999'
set arrow 2 from 38.099999999999994, graph 0 to 38.099999999999994, graph 1 nohead dt 2 lc rgb '#555555'
set label 1 'W = 6D' at 38.099999999999994, graph 0.96 offset 0.5,0 font ',9'
set key outside bottom center horizontal font ',9'
set title 'circle'
plot 'clogmap.dat' using 2:(($1==0 && $4==0) ? $3 : 1/0) with points pt 6 ps 2 lc rgb '#008800' title 'no clog', \
  'clogmap.dat' using 2:(($1==0 && $4==1) ? $3 : 1/0) with points pt 9 ps 2 lc rgb '#cc0000' title 'exit arch', \
  'clogmap.dat' using 2:(($1==0 && $4==2) ? $3 : 1/0) with points pt 5 ps 1.7 lc rgb '#0044bb' title 'obstacle arch', \
  'clogmap.dat' using 2:(($1==0 && $4==3) ? $3 : 1/0) with points pt 2 ps 2 lw 2 lc rgb '#000000' title 'no flow'
set title 'inverted triangle'
plot 'clogmap.dat' using 2:(($1==1 && $4==0) ? $3 : 1/0) with points pt 6 ps 2 lc rgb '#008800' title 'no clog', \
  'clogmap.dat' using 2:(($1==1 && $4==1) ? $3 : 1/0) with points pt 9 ps 2 lc rgb '#cc0000' title 'exit arch', \
  'clogmap.dat' using 2:(($1==1 && $4==2) ? $3 : 1/0) with points pt 5 ps 1.7 lc rgb '#0044bb' title 'obstacle arch', \
  'clogmap.dat' using 2:(($1==1 && $4==3) ? $3 : 1/0) with points pt 2 ps 2 lw 2 lc rgb '#000000' title 'no flow'
set title 'bar'
plot 'clogmap.dat' using 2:(($1==2 && $4==0) ? $3 : 1/0) with points pt 6 ps 2 lc rgb '#008800' title 'no clog', \
  'clogmap.dat' using 2:(($1==2 && $4==1) ? $3 : 1/0) with points pt 9 ps 2 lc rgb '#cc0000' title 'exit arch', \
  'clogmap.dat' using 2:(($1==2 && $4==2) ? $3 : 1/0) with points pt 5 ps 1.7 lc rgb '#0044bb' title 'obstacle arch', \
  'clogmap.dat' using 2:(($1==2 && $4==3) ? $3 : 1/0) with points pt 2 ps 2 lw 2 lc rgb '#000000' title 'no flow'
unset multiplot

unset output
