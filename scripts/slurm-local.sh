#!/usr/bin/env bash
# A single-node Slurm on this machine, for testing the pipeline's LAUNCHER=srun route:
#   scripts/slurm-local.sh start   configures (in $HEARTCAL_SLURM_DIR, default
#                                  /tmp/heartcal-slurm), starts munged, slurmctld and slurmd,
#                                  and waits until the node is idle; prints the SLURM_CONF to
#                                  export
#   scripts/slurm-local.sh stop    stops them
# Needs root and Debian's slurm-wlm and munge (scripts/install-deps.sh installs them).
# proctrack/linuxproc and task/none: no cgroup plugin, so it runs in a container.
set -euo pipefail
dir=${HEARTCAL_SLURM_DIR:-/tmp/heartcal-slurm}
conf=$dir/slurm.conf
host=$(hostname -s)
stop() {
  for d in slurmd slurmctld; do
    [ -f "$dir/$d.pid" ] && kill "$(cat "$dir/$d.pid")" 2>/dev/null || true
  done
  [ -f "$dir/munged.pid" ] && kill "$(cat "$dir/munged.pid")" 2>/dev/null || true
  rm -f "$dir"/*.pid
}
case "${1:-}" in
  stop) stop; exit 0 ;;
  start) ;;
  *) echo "usage: $0 start|stop" >&2; exit 2 ;;
esac
for tool in munged slurmctld slurmd sinfo srun; do
  command -v "$tool" >/dev/null || { echo "slurm-local: $tool not installed (slurm-wlm, munge)" >&2; exit 1; }
done
[ "$(id -u)" = 0 ] || { echo "slurm-local: needs root" >&2; exit 1; }
stop
for port in 6817 6818; do
  if (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null; then
    echo "slurm-local: port $port is taken (another Slurm running here?)" >&2
    exit 1
  fi
done
mkdir -p "$dir/state" "$dir/slurmd" "$dir/munge"
cpus=$(nproc)
mem=$(awk '/MemTotal/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)
cat > "$conf" <<CONF
ClusterName=heartcal
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
ReturnToService=2
SlurmctldPort=6817
SlurmdPort=6818
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmdSpoolDir=$dir/slurmd
StateSaveLocation=$dir/state
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
# munge: its own socket and key in $dir (the key made if the system has none).
key=/etc/munge/munge.key
if [ ! -s "$key" ]; then key=$dir/munge/munge.key; dd if=/dev/urandom of="$key" bs=1024 count=1 2>/dev/null; fi
chmod 600 "$key"
munged --force --key-file="$key" --socket="$dir/munge/munge.socket" \
  --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munge/seed"
cat >> "$conf" <<CONF
AuthInfo=socket=$dir/munge/munge.socket
CONF
export SLURM_CONF=$conf
slurmctld -f "$conf"
slurmd -f "$conf"
for _ in $(seq 1 60); do
  state=$(sinfo -h -o %t 2>/dev/null | head -1 || true)
  case "$state" in idle*|mix*|alloc*)
    # Ours, not another cluster's on the same ports.
    for d in slurmctld slurmd; do
      kill -0 "$(cat "$dir/$d.pid" 2>/dev/null || echo 0)" 2>/dev/null ||
        { echo "slurm-local: $d did not stay up (another Slurm on ports 6817-6818? logs in $dir)" >&2; exit 1; }
    done
    echo "SLURM_CONF=$conf"; exit 0 ;;
  esac
  sleep 0.5
done
echo "slurm-local: the node did not come up (state '${state:-none}'; logs in $dir)" >&2
exit 1
