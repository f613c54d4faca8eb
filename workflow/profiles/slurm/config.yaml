# Snakemake 7 profile for a Slurm cluster (Debian 12 ships Snakemake 7.21:
# its built-in `--slurm` executor, i.e. the `slurm: true` key here; Snakemake 8
# replaced it by the snakemake-executor-plugin-slurm, which 7.21 does not have).
#   snakemake -s workflow/Snakefile --profile workflow/profiles/slurm --configfile CAMPAIGN.yaml
# Each job is one sbatch job; Snakemake itself stays on the login node and
# polls the jobs (sacct, or scontrol where accounting is off).
# Site values: give your account and partition here or on the command line, e.g.
#   --default-resources slurm_account=myproj slurm_partition=compute runtime=120 mem_mb=2000
slurm: true
jobs: 100                 # jobs queued at once
keep-going: true          # a failed run does not stop the others
rerun-incomplete: true    # a job interrupted by the scheduler is run again (the DEM resumes from its checkpoint)
latency-wait: 60          # shared file systems show outputs late
printshellcmds: true
default-resources:
  - runtime=120           # minutes (sbatch -t); the DEM rule sets its own from dem.runtime_min
  - mem_mb=2000           # MiB (sbatch --mem)
