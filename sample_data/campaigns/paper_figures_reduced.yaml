# The reduced paper-figures campaign that was run here (docs/paper_figures.md):
# the grid of paper_figures.yaml cut to what one shared core (nice 19, ~25-35 %
# of a core under the other engineers' builds) could do in about 1.5 hours:
#   W = 25 mm: none, circle, bar, inverted triangle; L = 10, 20, 30, 45, 60 mm; seeds 1, 2
#   clogging diagram: also W = 22 and 30 mm (3 and 5 floor spheres: 19.1 and 31.8 mm),
#   L = 30 mm, seed 1
# 3 s of discharge per run (the full campaign: 4 s), softened kn = 2e5, unclog kicks on.
# 40 DEM runs. Adding a seed to the grid later runs only the new runs.
#   nice -n 19 snakemake -s workflow/Snakefile --cores 1 --configfile sample_data/campaigns/paper_figures_reduced.yaml
name: paper_figures_reduced
output: out/campaigns/paper_figures_reduced
ptv: build/apps/ptv
dem:
  scene: ../scenes/silo_W25_none.toml
  set:
    discharge.max_time_s: 3.0
    output.checkpoint_every_steps: 100000
  grid:
    obstacle.shape: [none, circle, bar, inverted_triangle]
    exit.width_mm: [25]
    obstacle.height_mm: [10, 20, 30, 45, 60]
    seed: [1, 2]
  runs:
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
figures:
  pdf_L_mm: 30
beverloo:
  shape: none
