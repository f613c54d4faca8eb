# The paper's DEM figures in full (docs/paper_figures.md): W = 25 mm, shapes
# none, circle (8 d = 50.8 mm), bar (8 d, the paper's stand-in for the
# triangle) and inverted triangle (8 d), L from 10 to 60 mm, 3 seeds; and the
# clogging diagram over W = 22, 25, 30, 35 mm (3, 4, 5, 6 floor spheres
# removed: 19.1, 25.4, 31.8, 38.1 mm). Softened kn = 2e5 as the sample scenes,
# unclog kicks on (the diagram uses each run's first clog), 4 s of discharge.
# 4 shapes x 4 W x 12 L x 3 seeds: 444 DEM runs (the no-obstacle runs once per
# W and seed). On one core at ~1 min per run that is most of a day; on a Slurm
# cluster it is as long as its slowest run.
#   snakemake -s workflow/Snakefile --cores N --configfile sample_data/campaigns/paper_figures.yaml
#   snakemake -s workflow/Snakefile --profile workflow/profiles/slurm --configfile sample_data/campaigns/paper_figures.yaml
name: paper_figures
output: out/campaigns/paper_figures
ptv: ../../build/apps/ptv
dem:
  scene: ../scenes/silo_W25_none.toml
  set:
    discharge.max_time_s: 4.0
    output.checkpoint_every_steps: 100000
  grid:
    obstacle.shape: [none, circle, bar, inverted_triangle]
    exit.width_mm: [22, 25, 30, 35]
    obstacle.height_mm: [10, 15, 20, 25, 30, 35, 40, 45, 50, 55, 60, 70]
    seed: [1, 2, 3]
  threads: 1
  runtime_min: 60
  mem_mb: 2000
figures:                 # seed-averaged figures at W = 25 mm, PDFs at L = 30 mm
  W_mm: 25
  pdf_L_mm: 30
beverloo:
  shape: none
