#!/usr/bin/env bash
# Starts a real single-node SLURM cluster (slurmctld + slurmd on this machine) for
# `bks sweep --emit-slurm` and validation/tests/sweep_slurm.rs. Debian/Ubuntu, run as root.
#
#   bash scripts/slurm/start-single-node.sh          # install if needed, configure, start, check
#   bash scripts/slurm/start-single-node.sh --stop   # stop the daemons this script started
#
# What it does (idempotent; a running, answering cluster is left alone):
#   1. apt-get install slurm-wlm munge (after apt-get update) when sbatch/munged are missing;
#   2. starts munged as user `munge` (key from the package, /etc/munge/munge.key);
#   3. writes /etc/slurm/slurm.conf for one node named after `hostname -s`, with the CPUs and
#      memory `slurmd -C` reports, SlurmUser=root, ProctrackType=proctrack/linuxproc,
#      TaskPlugin=task/none (no cgroups, no systemd needed), select/cons_tres per core;
#   4. starts slurmctld and slurmd, waits (bounded) until the node is idle, and submits a
#      `sbatch --wait` probe job that must run and exit 0.
# Exit status 0 only when that probe job ran; otherwise 1 with the reason on stderr.
set -euo pipefail

STATE=/var/lib/bks-slurm
CONF=/etc/slurm/slurm.conf
log() { echo "start-single-node: $*" >&2; }
die() { log "FAILED: $*"; exit 1; }

if [[ "${1:-}" == "--stop" ]]; then
  for d in slurmd slurmctld munged; do
    if [[ -f "$STATE/$d.pid" ]]; then
      kill "$(cat "$STATE/$d.pid")" 2>/dev/null || true
      rm -f "$STATE/$d.pid"
    fi
  done
  exit 0
fi

[[ "$(id -u)" == 0 ]] || die "must run as root (it installs packages and starts daemons)"

if ! command -v sbatch >/dev/null || ! command -v munged >/dev/null || ! command -v slurmd >/dev/null; then
  command -v apt-get >/dev/null || die "sbatch/munged missing and no apt-get to install slurm-wlm and munge"
  log "installing slurm-wlm and munge (apt-get)"
  apt-get update -qq >/dev/null || die "apt-get update failed"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null \
    || die "apt-get install slurm-wlm munge failed"
fi

mkdir -p "$STATE" /var/spool/slurmctld /var/spool/slurmd /var/log/slurm

# A cluster that already answers and runs jobs is reused.
probe() {
  local out
  out=$(timeout 60 sbatch --wait --quiet --output=/dev/null --time=1 --wrap='true' 2>&1) || { echo "$out"; return 1; }
}
if timeout 5 sinfo -h >/dev/null 2>&1 && [[ -f "$STATE/slurmctld.pid" ]] && probe >/dev/null 2>&1; then
  log "already running; probe job ran"
  exit 0
fi

# 2. munge
if ! timeout 5 munge -n </dev/null 2>/dev/null | timeout 5 unmunge >/dev/null 2>&1; then
  [[ -s /etc/munge/munge.key ]] || { mungekey --create --force 2>/dev/null || /usr/sbin/create-munge-key -f; }
  chown munge:munge /etc/munge/munge.key; chmod 400 /etc/munge/munge.key
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown munge:munge /run/munge /var/log/munge /var/lib/munge
  chmod 755 /run/munge
  runuser -u munge -- /usr/sbin/munged --force || die "munged did not start (see /var/log/munge/munged.log)"
  pgrep -u munge -x munged | head -1 >"$STATE/munged.pid" || true
  for _ in $(seq 50); do
    timeout 5 munge -n </dev/null 2>/dev/null | timeout 5 unmunge >/dev/null 2>&1 && break
    sleep 0.1
  done
  timeout 5 munge -n </dev/null | timeout 5 unmunge >/dev/null || die "munge credential round trip fails"
fi

# 3. configuration (one node, everything as root, no cgroups)
NODE=$(hostname -s)
HW=$(slurmd -C | head -1)
CPUS=$(sed -n 's/.*CPUs=\([0-9]*\).*/\1/p' <<<"$HW")
MEM=$(sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' <<<"$HW")
SOCK=$(sed -n 's/.*SocketsPerBoard=\([0-9]*\).*/\1/p' <<<"$HW")
CORES=$(sed -n 's/.*CoresPerSocket=\([0-9]*\).*/\1/p' <<<"$HW")
THREADS=$(sed -n 's/.*ThreadsPerCore=\([0-9]*\).*/\1/p' <<<"$HW")
[[ -n "$CPUS" && -n "$MEM" ]] || die "cannot read the hardware from 'slurmd -C': $HW"
mkdir -p /etc/slurm
cat >"$CONF.tmp" <<CONF
# Written by scripts/slurm/start-single-node.sh: a single-node test cluster.
ClusterName=bks
SlurmctldHost=$NODE
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=30
KillWait=5
Waittime=0
NodeName=$NODE CPUs=$CPUS Sockets=$SOCK CoresPerSocket=$CORES ThreadsPerCore=$THREADS RealMemory=$MEM State=UNKNOWN
PartitionName=main Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
CONF
mv "$CONF.tmp" "$CONF"

# 4. daemons
for d in slurmd slurmctld; do
  if [[ -f "$STATE/$d.pid" ]]; then kill "$(cat "$STATE/$d.pid")" 2>/dev/null || true; rm -f "$STATE/$d.pid"; fi
done
sleep 1
slurmctld || die "slurmctld did not start (see /var/log/slurm/slurmctld.log)"
slurmd || die "slurmd did not start (see /var/log/slurm/slurmd.log)"

ok=""
for _ in $(seq 60); do
  state=$(timeout 5 sinfo -h -N -n "$NODE" -o '%t' 2>/dev/null || true)
  case "$state" in
    idle*|mix*|alloc*) ok=1; break ;;
    down*|drain*) timeout 5 scontrol update NodeName="$NODE" State=RESUME 2>/dev/null || true ;;
  esac
  sleep 1
done
[[ -n "$ok" ]] || die "node $NODE not idle after 60 s (state '${state:-none}'); tail /var/log/slurm/slurmctld.log: $(tail -3 /var/log/slurm/slurmctld.log 2>/dev/null | tr '\n' ' ')"

out=$(probe) || die "probe job (sbatch --wait) failed: $out"
log "running: node $NODE, $CPUS CPUs; probe job ran"
