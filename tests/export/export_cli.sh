#!/bin/sh
# ptv export end to end: PTV EXE, sample clip folder, scratch folder.
set -eu
ptv=$1 clip=$2 out=$3
rm -rf "$out" && mkdir -p "$out"
"$ptv" track "$clip/frames" --config "$clip/config.toml" --frames 0:4 -q -o "$out/track"
for to in csv xyz lammps-dump vtk; do
  "$ptv" export "$out/track/tracks.h5" --to "$to" -q -o "$out/$to"
  test -s "$out/$to/export.json"
done
test -s "$out/csv/trajectories.csv"
test -s "$out/xyz/trajectories.xyz"
test -s "$out/lammps-dump/trajectories.dump"
test -s "$out/vtk/trajectories.pvd"
test "$(ls "$out/vtk/frames" | grep -c '\.vtp$')" -eq 5
test "$(ls "$out/vtk/frames" | grep -c '\.vtu$')" -eq 5   # the same frames for meshio
# --constant-count: every block of the xyz holds the run's every particle
"$ptv" export "$out/track/tracks.h5" --to xyz --constant-count -q -o "$out/xyz-constant"
ids=$(tail -n +2 "$out/csv/trajectories.csv" | cut -d, -f2 | sort -u | wc -l)
counts=$(awk 'NR == 1 || skip == 0 { n = $1; print n; skip = n + 1; next } { skip-- }' "$out/xyz-constant/trajectories.xyz" | sort -u)
test "$counts" -eq "$ids"
grep -q '"constant_count": true' "$out/xyz-constant/export.json"
# csv: one row per track point of tracks.csv (same rows, header aside)
test "$(wc -l < "$out/csv/trajectories.csv")" -eq "$(wc -l < "$out/track/tracks.csv")"
# bad input: exit status 1, message naming the problem, no output folder
set +e
"$ptv" export "$out/track/tracks.h5" --to pdb -o "$out/bad" 2> "$out/err1"; rc1=$?
"$ptv" export "$out/absent.h5" --to csv -o "$out/bad" 2> "$out/err2"; rc2=$?
"$ptv" export "$out/track/tracks.csv" --to csv -o "$out/bad" 2> "$out/err3"; rc3=$?
"$ptv" export "$out/track/tracks.h5" --to vtk --constant-count -o "$out/bad" 2> "$out/err4"; rc4=$?
"$ptv" trak "$clip/frames" 2> "$out/err5"; rc5=$?
set -e
test $rc4 -eq 1 && grep -q "ptv: error: --constant-count: applies to --to xyz and lammps-dump only (vtk)" "$out/err4"
test $rc5 -eq 1 && grep -q "ptv: error: unknown command 'trak'; did you mean 'track'?" "$out/err5"
test $rc1 -eq 1 && grep -q "ptv: error: --to: expected csv, xyz, lammps-dump or vtk (pdb)" "$out/err1"
test $rc2 -eq 1 && grep -q "absent.h5" "$out/err2"
test $rc3 -eq 1 && grep -q "tracks.csv: expected a tracks.h5 or trajectories.h5" "$out/err3"
test ! -e "$out/bad"
echo "ptv export: all formats written, bad input refused"
