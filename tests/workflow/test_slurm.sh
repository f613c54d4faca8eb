#!/usr/bin/env bash
# The Slurm profile (workflow/profiles/slurm, Snakemake 7.21's --slurm executor):
#   1. a dry run of the tiny campaign with the profile (always);
#   2. where this script can start a one-node Slurm on localhost as root
#      (slurm_localhost.sh: munge, slurmctld, slurmd from Debian's slurm-wlm),
#      the tiny campaign through it for real, each run an sbatch job;
#      where it cannot, it says why and the dry run remains.
# Usage: test_slurm.sh PTV REPO TMPDIR      (exit 77: skipped, no snakemake)
set -uo pipefail
PTV=$1 REPO=$2 T=$3
if ! command -v snakemake >/dev/null 2>&1; then
  echo "SKIP: snakemake not installed (apt-get install snakemake; scripts/install-deps.sh does)"
  exit 77
fi
here=$(cd "$(dirname "$0")" && pwd)
export USER=${USER:-$(id -un)}   # Snakemake 7.21's Slurm executor reads $USER (unset in some CI shells)
rm -rf "$T" && mkdir -p "$T"
fail=0
check() { if eval "$1"; then echo "ok: $2"; else echo "FAIL: $2"; fail=1; fi; }
SNAKE=(snakemake -s "$REPO/workflow/Snakefile" --directory "$T" --profile "$REPO/workflow/profiles/slurm"
       --configfile "$REPO/sample_data/campaigns/tiny.yaml" --config output="$T/tiny" ptv="$PTV")

"${SNAKE[@]}" -n > "$T/dry.log" 2>&1
rc=$?
check "[ $rc -eq 0 ] && grep -q 'simulate' '$T/dry.log'" "dry run with the Slurm profile (snakemake -n --profile workflow/profiles/slurm)"
[ $rc -eq 0 ] || tail -20 "$T/dry.log"

slurm=$T/slurm
if env_line=$(bash "$here/slurm_localhost.sh" start "$slurm" 2>"$T/slurm_start.err"); then
  trap 'bash "$here/slurm_localhost.sh" stop "$slurm"' EXIT   # the daemons go whatever happens
  eval "$env_line"
  echo "one-node Slurm on localhost started ($SLURM_CONF)"
  start=$(date +%s)
  # A status check per second (the executor's default is one per ~33 s, polite on a real cluster).
  "${SNAKE[@]}" --default-resources slurm_partition=debug runtime=10 mem_mb=500 --max-status-checks-per-second 1 \
    > "$T/slurm_run.log" 2>&1
  rc=$?
  echo "tiny campaign through Slurm: exit $rc after $(( $(date +%s) - start )) s (log $T/slurm_run.log)"
  [ $rc -eq 0 ] || tail -40 "$T/slurm_run.log"
  check "[ $rc -eq 0 ]" "the tiny campaign ran through Slurm"
  check "[ -s '$T/tiny/series/series.csv' ] && [ -s '$T/tiny/clogmap/clogmap.png' ] && [ -s '$T/tiny/runs.csv' ]" \
    "series.csv, clogmap.png, runs.csv made through Slurm"
  jobs=$(grep -c 'Submitted batch job\|Job .* has been submitted with SLURM jobid' "$T/slurm_run.log")
  check "[ $jobs -ge 5 ]" "each DEM run was an sbatch job ($jobs jobs submitted)"
else
  echo "NOTE: no real Slurm run here: $(tail -1 "$T/slurm_start.err"); the dry run above is the check"
fi
[ $fail -eq 0 ] && echo "workflow_slurm: all checks passed" || echo "workflow_slurm: FAILED"
exit $fail
