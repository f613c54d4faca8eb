# The test suite's campaign (tests/workflow): 2 shapes x 2 L x 1 seed on a tiny
# silo, plus the no-obstacle run; a few seconds per run. And one footage run:
# the bundled synthetic clip (30 frames) through ptv analyze, with a load cell.
#   snakemake -s workflow/Snakefile --cores 2 --configfile sample_data/campaigns/tiny.yaml
# Relative paths are relative to this file (`ptv` too), except `output`
# (relative to the working directory). docs/campaigns.md describes every key.
name: tiny
output: out/campaigns/tiny
ptv: ../../build/apps/ptv
dem:
  scene: ../scenes/campaign_tiny.toml
  grid:
    obstacle.shape: [circle, bar]
    obstacle.height_mm: [10, 20]
    seed: [1]
  runs:
    - {obstacle.shape: none, seed: 1}
  threads: 1
  runtime_min: 10
  mem_mb: 500
footage:
  - name: clip
    path: ../clip/frames
    config: ../clip/config.toml
    shape: none
    W_mm: 25
    loadcell: ../loadcell/series.csv
figures:
  W_mm: 19
  pdf_L_mm: 20
