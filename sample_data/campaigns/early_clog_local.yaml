# The local cut of early_clog.yaml (9 seeds per point, no adaptive seeds) that one shared
# core ran in 26 CPU-minutes (docs/paper_figures.md, "Early clogs, order and alternate flow"):
#   nice -n 10 snakemake -s workflow/Snakefile --cores 1 --configfile sample_data/campaigns/early_clog_local.yaml
# Early clogs, pour against lattice (issue #22): W = 25 mm, L = 30 mm, the three
# obstacle shapes of the LAMMPS comparison, each start, whole-protocol runs
# (no unclog kicks: a run ends at its first clog) cut at 3 s (a clog formed
# before 1 s is detected by then). Adaptive seeds: 20 per point, more (up to 60)
# while the 95 % Wilson interval of P(clog) is wider than 0.3.
#   snakemake -s workflow/Snakefile --profile workflow/profiles/slurm --configfile sample_data/campaigns/early_clog.yaml \
#             --default-resources slurm_account=ACCOUNT slurm_partition=PARTITION
#   (one machine: snakemake -s workflow/Snakefile --cores N --configfile sample_data/campaigns/early_clog.yaml)
# early_clog_local.yaml is the cut of it that was run here (docs/paper_figures.md).
name: early_clog_local
output: out/campaigns/early_clog_local
ptv: ../../build/apps/ptv
dem:
  scene: ../scenes/silo_W25_bar45.toml
  set:
    unclog.enabled: false
    discharge.max_time_s: 3.0
    output.checkpoint_every_steps: 100000
  grid:
    obstacle.shape: [circle, bar, inverted_triangle]
    obstacle.height_mm: [30]
    fill.method: [pour, lattice]
  min_runs: 9
  max_runs: 9
  threads: 1
  runtime_min: 30
  mem_mb: 1000
