#!/usr/bin/env bash
# The Slurm job-array script (scripts/cluster/slurm-encode.sbatch) on a private
# single-node Slurm (Debian's slurm-wlm, started here with its own config, state
# and ports): the joined segments equal one encode with --quality.
# Usage: slurm_test.sh MESHWAVE
set -euo pipefail
mw="$(realpath "$1")"
root="$(cd "$(dirname "$0")/.." && pwd)"
for tool in slurmctld slurmd sbatch; do
  command -v "$tool" > /dev/null || { echo "$tool is missing (scripts/install-deps.sh installs slurm-wlm)"; exit 1; }
done
work="$(mktemp -d)"
conf="$work/slurm.conf"
stop() {
  for p in "$work"/slurmd.pid "$work"/slurmctld.pid; do [ -f "$p" ] && kill "$(cat "$p")" 2> /dev/null || true; done
  sleep 1
  rm -rf "$work"
}
trap stop EXIT
mkdir -p "$work/state" "$work/spool" "$work/parts"
port=$((20000 + RANDOM % 20000))
host="$(hostname)"
cat > "$conf" <<CONF
ClusterName=meshwave-test
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/none
CredType=cred/none
ProctrackType=proctrack/pgid
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
SlurmUser=$(id -un)
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$host CPUs=$(nproc) RealMemory=2000 State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=30 State=UP
CONF
export SLURM_CONF="$conf"
slurmctld -f "$conf"
slurmd -f "$conf"
for i in $(seq 1 30); do sinfo -h -o %T 2> /dev/null | grep -q idle && break; sleep 1; done
sinfo -h -o %T | grep -q idle || { echo "the test cluster did not come up"; cat "$work"/*.log; exit 1; }

"$mw" generate "$work/t.pc2" --frames 120 --major 32 --minor 12 > /dev/null
"$mw" encode "$work/t.pc2" -o "$work/whole.mwv" --gop 16 --quality 72 --mode iv > /dev/null
# 120 frames in GOPs of 16, 2 GOPs per segment: 4 tasks.
cd "$work"
MESHWAVE="$mw" sbatch --wait --array=0-3 --cpus-per-task=1 --mem=400M --output="$work/task-%a.log" \
  "$root/scripts/cluster/slurm-encode.sbatch" "$work/t.pc2" "$work/parts" 2 --gop 16 --quality 72 --mode iv > /dev/null || {
  echo "job array failed"; cat "$work"/task-*.log; exit 1; }
sbatch --wait --mem=100M --output="$work/concat.log" --wrap "$mw concat $work/parts/part-*.mwv -o $work/joined.mwv" > /dev/null || {
  echo "concat job failed"; cat "$work/concat.log"; exit 1; }
cmp "$work/whole.mwv" "$work/joined.mwv"
echo "ok: $(ls "$work/parts" | wc -l) segments from a Slurm job array, joined stream identical to one encode"
