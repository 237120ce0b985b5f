#!/usr/bin/env bash
# felt farm on a real Slurm cluster on this machine: munged, slurmctld and slurmd started
# here with a generated slurm.conf. The strips of a render assembled on the farm must be
# the very file the single-machine render writes; a resubmitted job skips finished
# tasks; a failing task is retried and the job reports the failure.
# Usage: farm_slurm.sh FELT SCRATCH_DIR SCENE. Exits 77 (skipped) where Slurm cannot start.
set -uo pipefail
FELT=$1 D=$2 SCENE=$3
skip() { echo "SKIPPED: Slurm cannot start here: $*"; exit 77; }
fail() { echo "FAILED: $*"; for f in "$D"/work/felt-farm/*/logs/*.log; do echo "== $f"; cat "$f"; done; exit 1; }
for b in munged slurmctld slurmd sbatch sinfo; do command -v $b >/dev/null || skip "$b is not installed (scripts/install-deps.sh installs slurm-wlm and munge)"; done
[ "$(id -u)" -eq 0 ] || skip "slurmd must run as root"

rm -rf "$D" && mkdir -p "$D"/{munge,state,spool,work} || fail "cannot make $D"
cleanup() {
  for p in "$D"/slurmd.pid "$D"/slurmctld.pid "$D"/munge/munged.pid; do [ -s "$p" ] && kill "$(cat "$p")" 2>/dev/null; done
  sleep 1
}
trap cleanup EXIT
dd if=/dev/urandom of="$D/munge/munge.key" bs=1024 count=1 2>/dev/null && chmod 400 "$D/munge/munge.key"
munged --force --key-file="$D/munge/munge.key" --socket="$D/munge/socket" --pid-file="$D/munge/munged.pid" \
  --log-file="$D/munge/munged.log" --seed-file="$D/munge/seed" || skip "munged did not start"
host=$(hostname -s)
port=$((20000 + $$ % 20000))
cat > "$D/slurm.conf" <<CONF
ClusterName=felttest
SlurmctldHost=$host(127.0.0.1)
AuthType=auth/munge
AuthInfo=socket=$D/munge/socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool
SlurmctldPidFile=$D/slurmctld.pid
SlurmdPidFile=$D/slurmd.pid
SlurmctldLogFile=$D/slurmctld.log
SlurmdLogFile=$D/slurmd.log
SlurmctldPort=$port
SlurmdPort=$((port + 1))
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=felttest Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$D/slurm.conf
slurmctld -f "$SLURM_CONF" || skip "slurmctld did not start: $(tail -3 "$D/slurmctld.log" 2>/dev/null)"
slurmd -f "$SLURM_CONF" || skip "slurmd did not start: $(tail -3 "$D/slurmd.log" 2>/dev/null)"
for i in $(seq 1 30); do
  sinfo -h -o %t 2>/dev/null | grep -q idle && break
  [ "$i" -eq 30 ] && skip "the node never became idle: $(sinfo 2>&1 | tail -2)"
  sleep 1
done

cd "$D/work" || fail "no work dir"
cp "$SCENE" scene.felt
"$FELT" run scene.felt -o whole.exr 2>/dev/null || fail "the single-machine render failed"

# Strips on the farm, assembled: the same file.
"$FELT" farm scene.felt --strips 3 -o cloud.exr --wait || fail "the farm render failed"
cmp whole.exr cloud.exr || fail "the assembled strips differ from the single-machine render"

# Submitted again: every task is already done; the assembly runs again.
rm cloud.exr
"$FELT" farm scene.felt --strips 3 -o cloud.exr --wait || fail "the resubmitted farm render failed"
[ "$(grep -l "already done" felt-farm/scene/logs/task-*.log | wc -l)" -eq 3 ] || fail "a finished task ran again"
cmp whole.exr cloud.exr || fail "the resubmitted render differs"

# A wedge whose second value fails: retried, reported; the good task is done.
cat > bad.felt <<'FELT'
param float r = 1;
if (r < 0) { error("r must not be negative"); }
print(r * 2);
FELT
if "$FELT" farm bad.felt --wedge r=1,-1 --retries 1 --wait; then fail "a failing task was not reported"; fi
grep -q "task 1: attempt 2 failed" felt-farm/bad/logs/task-1.log || fail "the failing task was not retried"
grep -q "^2$" felt-farm/bad/logs/task-0.log && [ -e felt-farm/bad/done/task-0 ] && [ ! -e felt-farm/bad/done/task-1 ] ||
  fail "the good task is not done, or the failed one is"

# Frames: one task each, --frames F.
cat > frames.felt <<'FELT'
param int firstframe = 0;
param int lastframe = 0;
for (int f = firstframe; f <= lastframe; f++) { print("frame", f); }
FELT
"$FELT" farm frames.felt --frames 3-4 --wait || fail "the frame farm failed"
grep -q "^frame 3$" felt-farm/frames/logs/task-0.log && grep -q "^frame 4$" felt-farm/frames/logs/task-1.log ||
  fail "the frames were not one per task"
echo "farm on Slurm: strips assembled bit for bit, finished tasks skipped, failures retried and reported"
