#!/usr/bin/env bash
# A one-node Slurm on localhost for the workflow test (Debian's slurm-wlm and
# munge, run as root, everything under one folder, no system files touched):
#   slurm_localhost.sh start DIR   -> prints "export SLURM_CONF=DIR/slurm.conf" on success
#   slurm_localhost.sh stop DIR
# Exits non-zero with the reason when it cannot start one (not root, packages
# missing, a daemon that does not come up).
set -uo pipefail
cmd=$1 D=$2
why() { echo "slurm_localhost: $*" >&2; exit 1; }
stop() {
  for p in slurmd slurmctld munged; do
    [ -f "$D/$p.pid" ] && kill "$(cat "$D/$p.pid")" 2>/dev/null
  done
  sleep 1
  for p in slurmd slurmctld munged; do
    [ -f "$D/$p.pid" ] && kill -9 "$(cat "$D/$p.pid")" 2>/dev/null
    rm -f "$D/$p.pid"
  done
  return 0
}
if [ "$cmd" = stop ]; then stop; exit 0; fi
[ "$cmd" = start ] || why "usage: slurm_localhost.sh start|stop DIR"
[ "$(id -u)" -eq 0 ] || why "not root (slurmd must start jobs as their user)"
for b in munged mungekey slurmctld slurmd sbatch scontrol; do
  command -v "$b" >/dev/null 2>&1 || why "$b not found (apt-get install slurm-wlm munge)"
done
mkdir -p "$D"/{munge,state,spool,log}
chmod 700 "$D/munge"
host=$(hostname -s)
cpus=$(nproc)
mem=$(awk '/MemTotal/ {print int($2 / 1024 * 0.8)}' /proc/meminfo)
# munge: own key, socket and files.
[ -f "$D/munge/munge.key" ] || mungekey --create --keyfile="$D/munge/munge.key" >/dev/null 2>&1 \
  || dd if=/dev/urandom of="$D/munge/munge.key" bs=1024 count=1 2>/dev/null
chmod 400 "$D/munge/munge.key"
munged --force --key-file="$D/munge/munge.key" --socket="$D/munge/munge.socket" --pid-file="$D/munged.pid" \
  --log-file="$D/log/munged.log" --seed-file="$D/munge/munge.seed" 2>"$D/log/munged.err" \
  || why "munged did not start: $(tail -1 "$D/log/munged.err" "$D/log/munged.log" 2>/dev/null | tail -1)"
cat > "$D/slurm.conf" <<CONF
ClusterName=ptvtest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$D/munge/munge.socket
SlurmctldPort=16817
SlurmdPort=16818
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool
SlurmctldPidFile=$D/slurmctld.pid
SlurmdPidFile=$D/slurmd.pid
SlurmctldLogFile=$D/log/slurmctld.log
SlurmdLogFile=$D/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
MinJobAge=300
SlurmdTimeout=60
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$D/slurm.conf
slurmctld -f "$D/slurm.conf" 2>"$D/log/slurmctld.err" || why "slurmctld did not start: $(tail -2 "$D/log/slurmctld.err" "$D/log/slurmctld.log" 2>/dev/null | tail -1)"
slurmd -f "$D/slurm.conf" 2>"$D/log/slurmd.err" || { stop; why "slurmd did not start: $(tail -1 "$D/log/slurmd.log" 2>/dev/null)"; }
for _ in $(seq 1 60); do
  state=$(scontrol show node "$host" 2>/dev/null | sed -n 's/.*State=\([A-Z+]*\).*/\1/p' | head -1)
  case "$state" in IDLE*|MIXED*|ALLOC*) echo "export SLURM_CONF=$D/slurm.conf"; exit 0 ;; esac
  sleep 1
done
stop
why "node $host did not become idle (state '${state:-?}'; $(tail -1 "$D/log/slurmd.log" 2>/dev/null))"
