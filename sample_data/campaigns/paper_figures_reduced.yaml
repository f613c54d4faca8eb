# The reduced paper-figures campaign that was run here (docs/paper_figures.md):
# the grid of paper_figures.yaml cut to what one shared core could do in the
# time there was (nice 19 under the other engineers' builds and tests: a run
# took 1.2-4 minutes of wall time for 46 s of CPU).
#   W = 25 mm: none, circle, bar, inverted triangle; L = 10, 30, 60 mm; seeds 1, 2;
#     plus single runs at L = 20 and 45 mm
#   clogging diagram: also W = 22 and 30 mm (3 and 5 floor spheres: 19.1 and
#     31.8 mm) at L = 30 mm and without obstacle, seed 1
# 3 s of discharge per run (the full campaign: 4 s), softened kn = 2e5, unclog kicks on.
# Adding a seed or an L later runs only the new runs.
#   nice -n 19 snakemake -s workflow/Snakefile --cores 1 --configfile sample_data/campaigns/paper_figures_reduced.yaml
name: paper_figures_reduced
output: out/campaigns/paper_figures_reduced
ptv: ../../build/apps/ptv
dem:
  scene: ../scenes/silo_W25_none.toml
  set:
    discharge.max_time_s: 3.0
    output.checkpoint_every_steps: 100000
  grid:
    obstacle.shape: [none, circle, bar, inverted_triangle]
    exit.width_mm: [25]
    obstacle.height_mm: [10, 30, 60]
    seed: [1, 2]
  runs:
    # Single runs at two more heights.
    - {obstacle.shape: bar, exit.width_mm: 25, obstacle.height_mm: 45, seed: 1}
    - {obstacle.shape: circle, exit.width_mm: 25, obstacle.height_mm: 45, seed: 2}
    - {obstacle.shape: inverted_triangle, exit.width_mm: 25, obstacle.height_mm: 20, seed: 1}
    # The clogging diagram at two more widths, one seed each.
    - {obstacle.shape: none, exit.width_mm: 22, seed: 1}
    - {obstacle.shape: circle, exit.width_mm: 22, obstacle.height_mm: 30, seed: 1}
    - {obstacle.shape: bar, exit.width_mm: 22, obstacle.height_mm: 30, seed: 1}
    - {obstacle.shape: inverted_triangle, exit.width_mm: 22, obstacle.height_mm: 30, seed: 1}
    - {obstacle.shape: none, exit.width_mm: 30, seed: 1}
    - {obstacle.shape: circle, exit.width_mm: 30, obstacle.height_mm: 30, seed: 1}
    - {obstacle.shape: bar, exit.width_mm: 30, obstacle.height_mm: 30, seed: 1}
    - {obstacle.shape: inverted_triangle, exit.width_mm: 30, obstacle.height_mm: 30, seed: 1}
  threads: 1
  runtime_min: 60
  mem_mb: 2000
figures:                 # seed-averaged figures at W = 25 mm, PDFs at L = 30 mm
  W_mm: 25
  pdf_L_mm: 30
beverloo:
  shape: none
