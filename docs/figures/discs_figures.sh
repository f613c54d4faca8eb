#!/bin/sh
# Re-makes the real-footage figures of docs/imaging.md from tests/io/data/discs.mp4:
# the detection overlays of frames 0 and 59 and the tracks drawn over frame 59.
#   docs/figures/discs_figures.sh [PTV] [OUT]     (defaults: build/apps/ptv, out/discs_figures)
# The JPEGs in docs/figures/ are these PNGs at half size.
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
ptv=${1:-$root/build/apps/ptv}
out=${2:-$root/out/discs_figures}
cfg=$root/tests/data/real/discs.toml
clip=$root/tests/io/data/discs.mp4
"$ptv" detect "$clip" --config "$cfg" -o "$out/detect" --overlay --overlay-frames 60 -q --overwrite
"$ptv" track "$clip" --config "$cfg" -o "$out/track" -q --overwrite
# One block per particle (gnuplot draws each block as its own line).
awk -F, 'NR > 1 { print $2, $1, $3, $4 }' "$out/track/tracks.csv" | sort -k1,1n -k2,2n |
  awk 'BEGIN { last = -1 } { if ($1 != last && last != -1) print ""; print; last = $1 }' > "$out/tracks_by_particle.dat"
cat > "$out/tracks.gp" <<GP
set terminal pngcairo size 1280,960 font "DejaVu Sans,14"
set output "$out/tracks_over_frame59.png"
set xrange [0:1279]; set yrange [959:0]
set size ratio -1
unset key
set xlabel "x (px)"; set ylabel "y (px)"
set title "discs.mp4: tracks of 60 frames (colour = track id) over the overlay of frame 59"
plot "$out/detect/overlay_000059.png" binary filetype=png flipy with rgbimage, \
     "$out/tracks_by_particle.dat" using 3:4:1 with lines lw 3 lc variable
GP
gnuplot "$out/tracks.gp"
echo "figures: $out/detect/overlay_000000.png $out/detect/overlay_000059.png $out/tracks_over_frame59.png"
