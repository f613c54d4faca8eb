# Snakemake 7 profile for one machine: snakemake -s workflow/Snakefile --profile workflow/profiles/local --configfile CAMPAIGN.yaml
cores: 2                  # give --cores N to use more
keep-going: true          # a failed run does not stop the others
rerun-incomplete: true    # a job interrupted (Ctrl-C, reboot) is run again; the DEM resumes from its checkpoint
printshellcmds: true
