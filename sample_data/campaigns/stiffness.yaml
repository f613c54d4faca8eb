# The paper's stiffness (issue #22): Tgx, phi and Q in region A at W = 25 mm, L = 30 mm
# against kn, 3 seeds per point, every shape and none; gn and dt follow kn
# (scene silo_W25_stiffness.toml: gn = 1850 (kn/2e8)^0.6, dt = t_c(v = 3)/50).
# Unclog kicks on (steady statistics over the flow windows), 4 s of discharge; kn = 2e8
# (the paper's) over 1.5 s only. NOT RUN HERE: each point fills and settles at its own kn
# (not one settled packing stiffened in stages), so the packing differs between kn.
# Cost per run ~ 45 s of one core at kn = 2e5, times (kn/2e5)^0.4 (dt ~ t_c ~ kn^-0.4):
# 6.3e5 1.6x, 2e6 2.5x, 6.3e6 4x, 2e7 6.3x, 6.3e7 10x, 2e8 16x (1.5 s: ~6x); the grid
# (4 shapes x 6 kn x 3 seeds + 12 runs at 2e8: 84 runs) ~ 5 h of one core (estimated from the
# dt ratio, not measured), i.e. ~ the stiffest run (~12 min at 6.3e7) on a cluster with a core per run.
#   snakemake -s workflow/Snakefile --profile workflow/profiles/slurm --configfile sample_data/campaigns/stiffness.yaml \
#             --default-resources slurm_account=ACCOUNT slurm_partition=PARTITION
name: stiffness
output: out/campaigns/stiffness
ptv: ../../build/apps/ptv
dem:
  scene: ../scenes/silo_W25_stiffness.toml
  set:
    obstacle.height_mm: 30
    discharge.max_time_s: 4.0
    output.checkpoint_every_steps: 200000
  grid:
    obstacle.shape: [none, circle, bar, inverted_triangle]
    contact.kn: [2e5, 6.3e5, 2e6, 6.3e6, 2e7, 6.3e7]
    seed: [1, 2, 3]
  runs:
    - {obstacle.shape: none, contact.kn: 2e8, discharge.max_time_s: 1.5, seed: 1}
    - {obstacle.shape: none, contact.kn: 2e8, discharge.max_time_s: 1.5, seed: 2}
    - {obstacle.shape: none, contact.kn: 2e8, discharge.max_time_s: 1.5, seed: 3}
    - {obstacle.shape: circle, contact.kn: 2e8, discharge.max_time_s: 1.5, seed: 1}
    - {obstacle.shape: circle, contact.kn: 2e8, discharge.max_time_s: 1.5, seed: 2}
    - {obstacle.shape: circle, contact.kn: 2e8, discharge.max_time_s: 1.5, seed: 3}
    - {obstacle.shape: bar, contact.kn: 2e8, discharge.max_time_s: 1.5, seed: 1}
    - {obstacle.shape: bar, contact.kn: 2e8, discharge.max_time_s: 1.5, seed: 2}
    - {obstacle.shape: bar, contact.kn: 2e8, discharge.max_time_s: 1.5, seed: 3}
    - {obstacle.shape: inverted_triangle, contact.kn: 2e8, discharge.max_time_s: 1.5, seed: 1}
    - {obstacle.shape: inverted_triangle, contact.kn: 2e8, discharge.max_time_s: 1.5, seed: 2}
    - {obstacle.shape: inverted_triangle, contact.kn: 2e8, discharge.max_time_s: 1.5, seed: 3}
  threads: 1
  runtime_min: 720
  mem_mb: 1000
